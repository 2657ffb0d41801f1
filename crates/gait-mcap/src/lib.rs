//! # gait-mcap
//!
//! Writes a [`Pattern`] as an [MCAP](https://mcap.dev) file for [Foxglove](https://foxglove.dev):
//! the robot moving in the 3-D panel (its URDF plus every link's transform), the footsteps,
//! the support polygon, the CoM and the ZMP, and plain series for the plot panel. The core
//! crate stays free of I/O; this crate only converts.
//!
//! Every message is JSON (`message_encoding = "json"`, schemas `jsonschema`); where a Foxglove
//! schema fits, the channel uses its name and field layout (the schema text stored in the
//! file describes the fields written, a subset of Foxglove's). Log and publish times are the
//! pattern's time in nanoseconds (sample `k` at `round(t[k] * 1e9)`), and every per-sample
//! channel has exactly one message per sample.
//!
//! | topic | schema | per | content |
//! | --- | --- | --- | --- |
//! | `/tf` | `foxglove.FrameTransforms` | sample | every URDF link in its parent link (the root in `world`) |
//! | `/joint_states` | `foxglove.JointStates` | sample | joint positions, velocities, accelerations |
//! | `/scene` | `foxglove.SceneUpdate` | sample | footprints, support polygon, CoM and ZMP markers |
//! | `/com` | `gait.Point3` | sample | multibody CoM `x, y, z` (m) |
//! | `/zmp` | `gait.Point3` | sample | multibody ZMP `x, y, 0` (m) |
//! | `/zmp_reference` | `gait.Point3` | sample | ZMP reference `x, y, 0` (m) |
//! | `/joint_torques` | `gait.JointTorques` | sample | every joint's torque (N m) and URDF effort limit |
//! | `/left_wrench`, `/right_wrench` | `gait.Wrench` | sample | the sole's contact force (N), moment about the sole frame (N m), CoP (m), world axes |
//! | `/robot_description` | `foxglove.RobotDescription` | once | the URDF (base64), at the first sample |
//!
//! The URDF is also stored as an attachment (`<robot>.urdf`, `application/xml`), and a
//! metadata record `gait` holds the robot name, `dt`, the sample count and the filter passes.
//!
//! ```no_run
//! use gait_core::generator::{Generator, GeneratorConfig};
//! use gait_core::robot::Robot;
//! use gait_core::stage1::WalkCommand;
//!
//! let robot = Robot::bundled("gaitbot")?;
//! let urdf = Robot::bundled_urdf("gaitbot").unwrap_or_default();
//! let generator = Generator::new(&robot, GeneratorConfig::default())?;
//! let pattern = generator.generate(&WalkCommand::uniform(14, 0.15, 0.19, 0.082).into())?;
//! gait_mcap::write_pattern("regular.mcap", &pattern, &robot, &urdf)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Limitations
//! - Floating-point values are written with the shortest representation that reads back to
//!   the same `f64`; non-finite values (never produced by the generator) are refused.
//! - URDF meshes are not embedded: a description whose visuals use meshes needs absolute
//!   URLs to show in Foxglove (the bundled models use primitives only).
//! - Feet are drawn flat (the generator walks straight on flat ground).
#![deny(missing_docs)]

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use base64::Engine;
use gait_core::generator::Pattern;
use gait_core::multibody::{frame_placements, Data};
use gait_core::robot::Robot;
use mcap::records::{MessageHeader, Metadata};
use mcap::write::WriteOptions;
use serde_json::{json, Value};
use thiserror::Error;

mod dynamics;
mod json;
mod links;
mod scene;
mod schemas;

use json::{pattern_metadata, point3, time};
use links::{joint_states, LinkTree};
use scene::Scene;

/// The topics written, in the order their channels are created.
pub mod topics {
    /// Link transforms (`foxglove.FrameTransforms`).
    pub const TF: &str = "/tf";
    /// Joint positions, velocities, accelerations (`foxglove.JointStates`).
    pub const JOINT_STATES: &str = "/joint_states";
    /// Footprints, support polygon, CoM and ZMP markers (`foxglove.SceneUpdate`).
    pub const SCENE: &str = "/scene";
    /// Multibody CoM (`gait.Point3`).
    pub const COM: &str = "/com";
    /// Multibody ZMP (`gait.Point3`, `z = 0`).
    pub const ZMP: &str = "/zmp";
    /// ZMP reference (`gait.Point3`, `z = 0`).
    pub const ZMP_REFERENCE: &str = "/zmp_reference";
    /// The URDF (`foxglove.RobotDescription`), one message.
    pub const ROBOT_DESCRIPTION: &str = "/robot_description";
    /// Joint torques and effort limits (`gait.JointTorques`).
    pub const JOINT_TORQUES: &str = "/joint_torques";
    /// Left sole wrench and CoP (`gait.Wrench`).
    pub const LEFT_WRENCH: &str = "/left_wrench";
    /// Right sole wrench and CoP (`gait.Wrench`).
    pub const RIGHT_WRENCH: &str = "/right_wrench";
    /// The topics with one message per sample.
    pub const PER_SAMPLE: [&str; 9] = [
        TF,
        JOINT_STATES,
        SCENE,
        COM,
        ZMP,
        ZMP_REFERENCE,
        JOINT_TORQUES,
        LEFT_WRENCH,
        RIGHT_WRENCH,
    ];
}

/// The fixed frame every marker and the root link are expressed in.
pub const WORLD_FRAME: &str = "world";

/// Writing the MCAP file failed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum Error {
    /// The file cannot be created or written.
    #[error("cannot write '{path}': {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A message could not be encoded.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The URDF text cannot be parsed.
    #[error("URDF: {0}")]
    Urdf(String),
    /// The pattern does not belong to this robot, or holds a value that cannot be written.
    #[error("{0}")]
    Pattern(String),
    /// Forward kinematics refused a configuration.
    #[error(transparent)]
    Kinematics(#[from] gait_core::multibody::MultibodyError),
}

/// Writes `pattern` of `robot` (whose URDF text is `urdf`) to the file at `path`.
pub fn write_pattern(
    path: impl AsRef<Path>,
    pattern: &Pattern,
    robot: &Robot,
    urdf: &str,
) -> Result<(), Error> {
    let path = path.as_ref();
    let io_error = |source| Error::Io {
        path: path.to_owned(),
        source,
    };
    let file = File::create(path).map_err(io_error)?;
    let mut out = BufWriter::new(file);
    // A write that fails inside the MCAP writer (a full device) names the file too.
    write_pattern_to(&mut out, pattern, robot, urdf).map_err(|e| match e {
        Error::Mcap(mcap::McapError::Io(source)) => io_error(source),
        other => other,
    })?;
    out.flush().map_err(io_error)?;
    Ok(())
}

/// Writes `pattern` as MCAP into `writer` (see [`write_pattern`]).
pub fn write_pattern_to<W: Write + Seek>(
    writer: W,
    pattern: &Pattern,
    robot: &Robot,
    urdf: &str,
) -> Result<(), Error> {
    let model = robot.model();
    check_pattern(pattern, robot)?;
    let links = LinkTree::new(robot, urdf)?;
    let name = robot.description().name.clone();

    let mut mcap = WriteOptions::new()
        .profile("")
        .library(concat!("gait-mcap ", env!("CARGO_PKG_VERSION")))
        .create(writer)?;
    let mut channel = BTreeMap::new();
    for (topic, schema_name) in [
        (topics::TF, "foxglove.FrameTransforms"),
        (topics::JOINT_STATES, "foxglove.JointStates"),
        (topics::SCENE, "foxglove.SceneUpdate"),
        (topics::COM, "gait.Point3"),
        (topics::ZMP, "gait.Point3"),
        (topics::ZMP_REFERENCE, "gait.Point3"),
        (topics::ROBOT_DESCRIPTION, "foxglove.RobotDescription"),
        (topics::JOINT_TORQUES, "gait.JointTorques"),
        (topics::LEFT_WRENCH, "gait.Wrench"),
        (topics::RIGHT_WRENCH, "gait.Wrench"),
    ] {
        let schema = schemas::schema(schema_name)
            .ok_or_else(|| Error::Pattern(format!("no schema named {schema_name}")))?;
        let schema_id = mcap.add_schema(
            schema_name,
            "jsonschema",
            serde_json::to_string(&schema)?.as_bytes(),
        )?;
        let id = mcap.add_channel(schema_id, topic, "json", &BTreeMap::new())?;
        channel.insert(topic, id);
    }

    mcap.attach(&mcap::Attachment {
        log_time: 0,
        create_time: 0,
        name: format!("{name}.urdf"),
        media_type: "application/xml".into(),
        data: std::borrow::Cow::Borrowed(urdf.as_bytes()),
    })?;
    mcap.write_metadata(&Metadata {
        name: "gait".into(),
        metadata: pattern_metadata(pattern, &name),
    })?;

    let scene = Scene::new(pattern, robot);
    let feet = &robot.description().feet;
    let sole_names = [feet.left_sole.clone(), feet.right_sole.clone()];
    let mut data = Data::new(model);
    let mut write = |topic: &str, k: usize, log_time: u64, value: &Value| -> Result<(), Error> {
        let channel_id = channel
            .get(topic)
            .copied()
            .ok_or_else(|| Error::Pattern(format!("no channel for {topic}")))?;
        let bytes = serde_json::to_vec(value)?;
        mcap.write_to_known_channel(
            &MessageHeader {
                channel_id,
                sequence: u32::try_from(k).unwrap_or(u32::MAX),
                log_time,
                publish_time: log_time,
            },
            &bytes,
        )?;
        Ok(())
    };

    for k in 0..pattern.len() {
        let t = pattern.t()[k];
        let ns = nanoseconds(t)?;
        let stamp = time(ns);
        if k == 0 {
            let description = json!({
                "url": "",
                "format": "urdf",
                "data": base64::engine::general_purpose::STANDARD.encode(urdf.as_bytes()),
            });
            write(topics::ROBOT_DESCRIPTION, 0, ns, &description)?;
        }
        let world_from_frame = frame_placements(model, &mut data, pattern.q_at(k))?;
        write(
            topics::TF,
            k,
            ns,
            &links.transforms(world_from_frame, &stamp),
        )?;
        write(
            topics::JOINT_STATES,
            k,
            ns,
            &joint_states(pattern, robot, k, &stamp),
        )?;
        write(topics::SCENE, k, ns, &scene.update(pattern, k, &stamp))?;
        let c = pattern.com[k];
        write(topics::COM, k, ns, &point3(c.x, c.y, c.z))?;
        let [zx, zy] = pattern.zmp_multibody[k];
        write(topics::ZMP, k, ns, &point3(zx, zy, 0.0))?;
        let [rx, ry] = pattern.zmp_reference()[k];
        write(topics::ZMP_REFERENCE, k, ns, &point3(rx, ry, 0.0))?;
        let torques = dynamics::joint_torques(pattern, robot, k, &stamp);
        write(topics::JOINT_TORQUES, k, ns, &torques)?;
        for (side, topic) in [(0, topics::LEFT_WRENCH), (1, topics::RIGHT_WRENCH)] {
            let message = dynamics::wrench(pattern, side, &sole_names[side], k, &stamp);
            write(topic, k, ns, &message)?;
        }
    }
    mcap.finish()?;
    Ok(())
}

/// The pattern must fit the robot and hold finite values only.
fn check_pattern(pattern: &Pattern, robot: &Robot) -> Result<(), Error> {
    let model = robot.model();
    let n = pattern.len();
    if pattern.nq != model.nq() || pattern.nv != model.nv() {
        return Err(Error::Pattern(format!(
            "the pattern has nq = {}, nv = {} but robot '{}' has nq = {}, nv = {}",
            pattern.nq,
            pattern.nv,
            robot.description().name,
            model.nq(),
            model.nv()
        )));
    }
    let sizes = [
        ("q", pattern.q.len(), n * model.nq()),
        ("v", pattern.v.len(), n * model.nv()),
        ("a", pattern.a.len(), n * model.nv()),
        ("com", pattern.com.len(), n),
        ("zmp_reference", pattern.zmp_reference().len(), n),
        ("zmp_multibody", pattern.zmp_multibody.len(), n),
        ("left_foot", pattern.left_foot().len(), n),
        ("right_foot", pattern.right_foot().len(), n),
        ("phase", pattern.phase().len(), n),
        ("tau", pattern.dynamics.tau.len(), n * model.njoints()),
        ("left_wrench", pattern.dynamics.left_wrench.len(), 6 * n),
        ("right_wrench", pattern.dynamics.right_wrench.len(), 6 * n),
        ("left_cop", pattern.dynamics.left_cop.len(), n),
        ("right_cop", pattern.dynamics.right_cop.len(), n),
    ];
    for (name, got, expected) in sizes {
        if got != expected {
            return Err(Error::Pattern(format!(
                "pattern.{name} has {got} entries, expected {expected}"
            )));
        }
    }
    let finite = pattern.t().iter().all(|x| x.is_finite())
        && pattern.q.iter().all(|x| x.is_finite())
        && pattern.v.iter().all(|x| x.is_finite())
        && pattern.a.iter().all(|x| x.is_finite())
        && pattern.com.iter().all(|c| c.iter().all(|x| x.is_finite()))
        && pattern
            .zmp_reference()
            .iter()
            .flatten()
            .all(|x| x.is_finite())
        && pattern
            .zmp_multibody
            .iter()
            .flatten()
            .all(|x| x.is_finite())
        && pattern.dynamics.tau.iter().all(|x| x.is_finite());
    if !finite {
        return Err(Error::Pattern(
            "the pattern holds non-finite values; JSON cannot carry them".into(),
        ));
    }
    Ok(())
}

/// `t` seconds as nanoseconds (`t >= 0`).
fn nanoseconds(t: f64) -> Result<u64, Error> {
    let ns = (t * 1e9).round();
    if !(0.0..1.8e19).contains(&ns) {
        return Err(Error::Pattern(format!(
            "sample time {t} s cannot be an MCAP timestamp (expected 0 <= t < 1.8e10 s)"
        )));
    }
    Ok(ns as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_and_non_finite_times_are_refused() {
        assert!(nanoseconds(-1.0).is_err());
        assert!(nanoseconds(f64::NAN).is_err());
        assert_eq!(nanoseconds(1.25).ok(), Some(1_250_000_000));
    }
}
