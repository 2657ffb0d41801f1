//! The robots bundled with gait, compiled into the library: [`Robot::bundled`] loads one by
//! name without any file, so that code outside this repository (a user's crate) can start from
//! the bundled humanoid. [`Robot::load`] is for other robots (a description file and its URDF).

use super::{ModelError, Robot, RobotDescription};

/// The bundled humanoid's URDF (`models/gaitbot.urdf`).
const GAITBOT_URDF: &str = include_str!("../../../../models/gaitbot.urdf");
/// Its description (`models/gaitbot.toml`).
const GAITBOT_TOML: &str = include_str!("../../../../models/gaitbot.toml");

/// The names [`Robot::bundled`] accepts, with their URDF and description text.
const BUNDLED: &[(&str, &str, &str)] = &[("gaitbot", GAITBOT_URDF, GAITBOT_TOML)];

impl Robot {
    /// The names of the bundled robots, for [`Robot::bundled`]: `["gaitbot"]`.
    pub fn bundled_names() -> Vec<&'static str> {
        BUNDLED.iter().map(|(name, _, _)| *name).collect()
    }

    /// A robot bundled with gait, by name (see [`Robot::bundled_names`]); its URDF and
    /// description are part of the library. Other robots: [`Robot::load`].
    ///
    /// ```
    /// use gait_core::robot::Robot;
    /// let robot = Robot::bundled("gaitbot")?;
    /// assert_eq!(robot.description().name, "gaitbot");
    /// # Ok::<(), gait_core::robot::ModelError>(())
    /// ```
    pub fn bundled(name: &str) -> Result<Robot, ModelError> {
        let Some((_, urdf, toml)) = BUNDLED.iter().find(|(n, _, _)| *n == name) else {
            return Err(ModelError::Io {
                path: name.to_owned(),
                reason: format!(
                    "no bundled robot of that name (bundled: {}); load another robot from its \
                     description file with Robot::load(path)",
                    Robot::bundled_names().join(", ")
                ),
            });
        };
        let description = RobotDescription::from_toml_str(toml, &format!("bundled {name}.toml"))?;
        Robot::from_urdf_str(urdf, description)
    }

    /// The URDF text of bundled robot `name`, if there is one (for writers that embed it,
    /// such as the MCAP file's robot description).
    pub fn bundled_urdf(name: &str) -> Option<&'static str> {
        BUNDLED
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, urdf, _)| *urdf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_gaitbot_equals_the_one_loaded_from_its_files() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let from_files = Robot::load(root.join("models/gaitbot.toml")).expect("files");
        let bundled = Robot::bundled("gaitbot").expect("bundled");
        assert_eq!(bundled.model(), from_files.model());
        // The description differs only in where its URDF is: the same text, no path.
        assert_eq!(bundled.description(), from_files.description());
        assert_eq!(Robot::bundled_names(), ["gaitbot"]);
    }

    #[test]
    fn an_unknown_name_lists_the_bundled_ones() {
        let err = Robot::bundled("talos").expect_err("not bundled");
        let message = err.to_string();
        assert!(
            message.contains("talos") && message.contains("bundled: gaitbot"),
            "{message}"
        );
        assert!(message.contains("Robot::load"), "{message}");
    }
}
