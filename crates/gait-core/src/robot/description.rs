//! The robot description: what the generator needs to know about a robot beyond its URDF.
//!
//! A description is a TOML file beside the URDF (see `models/README.md` for the bundled
//! humanoid's), or the same values built in code for a third-party URDF. Every length is in
//! metres, every angle in radians.
//!
//! ```toml
//! name = "gaitbot"
//! urdf = "gaitbot.urdf"            # relative to the description file
//! base_link = "waist"              # the floating base; the waist the filter moves
//!
//! [feet]
//! left_sole = "l_sole"             # frames at the centre of each sole, z along the normal
//! right_sole = "r_sole"
//! sole_length = 0.22               # along the foot's x
//! sole_width = 0.13                # along the foot's y
//!
//! [legs]                           # six joints each, from the hip to the ankle
//! left = ["l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll"]
//! right = ["r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee", "r_ankle_pitch", "r_ankle_roll"]
//!
//! [hands]                          # optional: hand frames that follow the waist
//! left = "l_hand"
//! right = "r_hand"
//!
//! [nominal]                        # the walking posture, feet flat and side by side
//! foot_separation = 0.19           # lateral distance between the sole centres
//! com_height = 0.80                # CoM height above the ground in this posture
//! joints = { l_knee = 0.6, r_knee = 0.6 }   # others are zero
//!
//! [limits]                         # step workspace
//! max_stride = 0.35                # longest step along x between the two feet
//! min_step_width = 0.14            # lateral distance between the feet: legs never cross
//! max_step_width = 0.30
//!
//! [frames]                         # optional: what gait changes on the URDF's frames
//! base_rpy = [0.0, 0.0, 3.141592653589793]  # the base link's orientation in the walking
//!                                  # frame (x forward, z up) when standing
//! [frames.add.l_sole]              # a frame added to the model (a sole the URDF lacks)
//! parent = "l_foot"                # the link or frame it is fixed to
//! xyz = [0.0, 0.0, -0.05]          # its placement in the parent (m, rad; URDF <origin>)
//! rpy = [0.0, 0.0, 0.0]
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use super::ModelError;

/// Sole frames and sole size.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeetDescription {
    /// Name of the left sole frame (a link, or a frame attached by a fixed joint).
    pub left_sole: String,
    /// Name of the right sole frame.
    pub right_sole: String,
    /// Sole length along the foot's x axis (m).
    pub sole_length: f64,
    /// Sole width along the foot's y axis (m).
    pub sole_width: f64,
}

/// The two leg chains, hip first.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegsDescription {
    /// Left leg joint names, from the hip to the ankle (six revolute joints).
    pub left: Vec<String>,
    /// Right leg joint names, from the hip to the ankle.
    pub right: Vec<String>,
}

/// A left/right pair of frame names (hands).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairDescription {
    /// Left frame name.
    pub left: String,
    /// Right frame name.
    pub right: String,
}

/// Arm chains (joint names, shoulder first). Optional: arms are held in the nominal posture.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmsDescription {
    /// Left arm joint names.
    #[serde(default)]
    pub left: Vec<String>,
    /// Right arm joint names.
    #[serde(default)]
    pub right: Vec<String>,
}

/// The nominal walking posture.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NominalDescription {
    /// Lateral distance between the two sole centres when standing (m).
    pub foot_separation: f64,
    /// CoM height above the ground in the nominal posture (m): the LIPM height.
    pub com_height: f64,
    /// Joint angles of the posture (rad); joints not named are zero. The legs' angles are
    /// recomputed by inverse kinematics; they serve as the knee-bend hint and the IK seed.
    #[serde(default)]
    pub joints: BTreeMap<String, f64>,
}

/// Step workspace limits.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsDescription {
    /// Longest step along x between the two sole centres (m).
    pub max_stride: f64,
    /// Smallest lateral distance between the sole centres (m).
    pub min_step_width: f64,
    /// Largest lateral distance between the sole centres (m).
    pub max_step_width: f64,
    /// Largest `|turn|` of one step (rad): the yaw of the placed foot relative to the stance
    /// foot. Absent (the default): derived from the legs, twice the smaller hip-yaw limit of
    /// the two legs towards either side (with the waist at the feet's mean yaw each hip yaw
    /// takes half the relative yaw), at most [`crate::command::MAX_TURN`].
    #[serde(default)]
    pub max_turn: Option<f64>,
}

/// A frame added to the model, fixed to a link or frame of the URDF.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AddedFrame {
    /// The link or frame it is fixed to.
    pub parent: String,
    /// Its position in the parent (m).
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Its orientation in the parent (rad): roll about x, pitch about y, yaw about z, fixed
    /// axes, as a URDF `<origin>`.
    #[serde(default)]
    pub rpy: [f64; 3],
}

/// Changes to the URDF's frames (all optional): the base link's orientation in the walking
/// frame and frames the URDF lacks (the soles, for a robot without sole links).
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FramesDescription {
    /// Orientation of the base link in the walking frame (x forward, y left, z up) when the
    /// robot stands (rad, roll-pitch-yaw about fixed axes). Absent: the base link's own axes
    /// are the walking frame's (x forward, z up). Given: the base body is re-expressed in
    /// walking axes, so that the free-flyer orientation of an upright robot is the identity
    /// (iCub's base is yawed by pi, human's has y up).
    #[serde(default)]
    pub base_rpy: Option<[f64; 3]>,
    /// Frames added to the model, by name (a name no link or frame of the URDF has).
    #[serde(default)]
    pub add: BTreeMap<String, AddedFrame>,
}

/// Everything the generator needs to know about a robot beyond its URDF.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotDescription {
    /// Robot name.
    pub name: String,
    /// Path of the URDF, relative to the description file (absent when built in code).
    #[serde(default)]
    pub urdf: Option<String>,
    /// The floating-base link (the waist).
    pub base_link: String,
    /// Sole frames and size.
    pub feet: FeetDescription,
    /// Leg chains.
    pub legs: LegsDescription,
    /// Arm chains.
    #[serde(default)]
    pub arms: ArmsDescription,
    /// Hand frames, if any.
    #[serde(default)]
    pub hands: Option<PairDescription>,
    /// The nominal posture.
    pub nominal: NominalDescription,
    /// Step limits.
    pub limits: LimitsDescription,
    /// Frames changed or added on the URDF's (none by default).
    #[serde(default)]
    pub frames: FramesDescription,
}

impl RobotDescription {
    /// Parses a description from TOML text; `path` names the source in errors.
    pub fn from_toml_str(text: &str, path: &str) -> Result<Self, ModelError> {
        toml::from_str(text).map_err(|e| ModelError::Toml {
            path: path.to_owned(),
            reason: e.to_string(),
        })
    }

    /// Reads a description file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let text = crate::io::read_text(path, crate::io::MAX_TOML_BYTES)?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// Checks the values that need no model: every length finite and positive,
    /// `min_step_width <= foot_separation <= max_step_width`, nominal joint angles finite.
    pub fn validate_values(&self) -> Result<(), ModelError> {
        let positive = [
            ("feet.sole_length", self.feet.sole_length),
            ("feet.sole_width", self.feet.sole_width),
            ("nominal.foot_separation", self.nominal.foot_separation),
            ("nominal.com_height", self.nominal.com_height),
            ("limits.max_stride", self.limits.max_stride),
            ("limits.min_step_width", self.limits.min_step_width),
            ("limits.max_step_width", self.limits.max_step_width),
        ];
        for (field, value) in positive {
            if !value.is_finite() || value <= 0.0 {
                return Err(invalid(
                    field,
                    format!("{value} must be a finite length > 0 (m)"),
                ));
            }
        }
        let l = &self.limits;
        if let Some(t) = l.max_turn {
            let max = crate::command::MAX_TURN;
            if !(t.is_finite() && t > 0.0 && t <= max) {
                return Err(invalid(
                    "limits.max_turn",
                    format!("{t} must be an angle in (0, {max}] (rad)"),
                ));
            }
        }
        if l.min_step_width > l.max_step_width {
            return Err(invalid(
                "limits.min_step_width",
                format!(
                    "{} exceeds limits.max_step_width {}",
                    l.min_step_width, l.max_step_width
                ),
            ));
        }
        let sep = self.nominal.foot_separation;
        if sep < l.min_step_width || sep > l.max_step_width {
            return Err(invalid(
                "nominal.foot_separation",
                format!(
                    "{sep} lies outside [limits.min_step_width, limits.max_step_width] = [{}, {}]",
                    l.min_step_width, l.max_step_width
                ),
            ));
        }
        for (name, &angle) in &self.nominal.joints {
            if !angle.is_finite() {
                return Err(invalid(
                    &format!("nominal.joints.{name}"),
                    format!("{angle} is not finite"),
                ));
            }
        }
        let frames = &self.frames;
        if let Some(rpy) = frames.base_rpy {
            if !rpy.iter().all(|a| a.is_finite()) {
                return Err(invalid("frames.base_rpy", format!("{rpy:?} is not finite")));
            }
        }
        for (name, frame) in &frames.add {
            if !frame.xyz.iter().chain(&frame.rpy).all(|a| a.is_finite()) {
                return Err(invalid(
                    &format!("frames.add.{name}"),
                    format!("xyz {:?} rpy {:?} is not finite", frame.xyz, frame.rpy),
                ));
            }
        }
        for (field, value) in [
            ("name", &self.name),
            ("base_link", &self.base_link),
            ("feet.left_sole", &self.feet.left_sole),
            ("feet.right_sole", &self.feet.right_sole),
        ] {
            if value.is_empty() {
                return Err(invalid(field, "must not be empty".to_owned()));
            }
        }
        Ok(())
    }
}

fn invalid(field: &str, reason: String) -> ModelError {
    ModelError::InvalidDescription {
        field: field.to_owned(),
        reason,
    }
}
