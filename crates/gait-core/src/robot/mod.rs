//! Robot descriptions, the URDF loader, and [`Robot`]: a model with its description, checked
//! against each other.
//!
//! ```
//! use gait_core::robot::Robot;
//! let robot = Robot::bundled("gaitbot")?;    // other robots: Robot::load("path/to/robot.toml")
//! println!("{}: {:.1} kg, {} joints", robot.description().name, robot.mass(),
//!          robot.model().njoints());
//! # Ok::<(), gait_core::robot::ModelError>(())
//! ```
//!
//! ## What [`Robot`] checks
//! - The description's values ([`RobotDescription::validate_values`]): lengths finite and
//!   positive, `min_step_width <= foot_separation <= max_step_width`.
//! - The base link is the root of the URDF (it becomes body 1).
//! - Each leg names six distinct actuated joints, all revolute, forming a serial chain:
//!   the body of joint `k + 1` is a child of the body of joint `k` (fixed links in between
//!   are merged, so they do not break the chain). The sole frame is fixed to the body of
//!   the sixth joint. The two legs share no joint.
//! - Arm joints and hand frames exist; arm and leg joints do not overlap; no hand frame is
//!   fixed to a body a leg joint moves (such as a sole).
//! - Every joint of `nominal.joints` exists and its angle lies within its limits.
//! - `nominal.com_height` is the CoM height of the nominal posture (standing on both soles,
//!   [`Robot::nominal_configuration`]) within [`COM_HEIGHT_TOLERANCE`] (1 mm).

mod bundled;
pub mod derive;
pub mod description;
mod error;
pub mod frames;
pub mod urdf;
mod xml_scan;

pub use xml_scan::MAX_XML_DEPTH;

use std::path::Path;

pub use description::RobotDescription;
pub use error::ModelError;

use crate::multibody::{IkError, JointKind, LegChain, Model, WholeBody};
use crate::side::Side;

/// How far `nominal.com_height` may lie from the CoM height of the nominal posture (m): 1 mm,
/// far above the round-off of a height printed to 1e-6 and below what the walk would notice.
pub const COM_HEIGHT_TOLERANCE: f64 = 1e-3;

/// A robot: its [`Model`] and its [`RobotDescription`], validated against each other, with
/// the description's names resolved to indices.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    model: Model,
    description: RobotDescription,
    left_leg: [usize; 6],
    right_leg: [usize; 6],
    left_arm: Vec<usize>,
    right_arm: Vec<usize>,
    left_sole: usize,
    right_sole: usize,
    hands: Option<[usize; 2]>,
    nominal: Vec<f64>,
}

impl Robot {
    /// Loads a robot from a description file; its `urdf` key is resolved relative to the
    /// description file's directory. For the robot bundled with gait, [`Robot::bundled`]
    /// needs no file.
    pub fn load(description_path: impl AsRef<Path>) -> Result<Robot, ModelError> {
        let path = description_path.as_ref();
        let description = RobotDescription::from_file(path)?;
        let urdf = description
            .urdf
            .as_deref()
            .ok_or_else(|| ModelError::InvalidDescription {
                field: "urdf".to_owned(),
                reason: format!(
                    "missing in {}: the path of the URDF, relative to the description",
                    path.display()
                ),
            })?;
        let urdf_path = path.parent().unwrap_or(Path::new("")).join(urdf);
        Robot::from_urdf(urdf_path, description)
    }

    /// Loads a URDF file and checks `description` (given as values) against it. The
    /// description's `urdf` field is not used.
    pub fn from_urdf(
        urdf_path: impl AsRef<Path>,
        description: RobotDescription,
    ) -> Result<Robot, ModelError> {
        description.validate_values()?;
        let mut model = Model::from_urdf_file(urdf_path, Some(&description.base_link))?;
        frames::apply(&mut model, &description.frames)?;
        Robot::new(model, description)
    }

    /// Checks `description` against URDF text (see [`Robot::from_urdf`]).
    pub fn from_urdf_str(xml: &str, description: RobotDescription) -> Result<Robot, ModelError> {
        description.validate_values()?;
        let mut model = Model::from_urdf_str(xml, Some(&description.base_link))?;
        frames::apply(&mut model, &description.frames)?;
        Robot::new(model, description)
    }

    /// Checks `description` against a model already built (see the module docs), with the
    /// description's `[frames]` already applied to it ([`frames::apply`]; the loaders do).
    pub fn new(model: Model, description: RobotDescription) -> Result<Robot, ModelError> {
        let robot = Robot::resolve(model, description)?;
        robot.check_com_height()?;
        Ok(robot)
    }

    /// [`Robot::new`] without the CoM height check.
    fn resolve(model: Model, description: RobotDescription) -> Result<Robot, ModelError> {
        description.validate_values()?;
        let d = &description;
        let base = model.body_names.get(1).map(String::as_str).unwrap_or("");
        if base != d.base_link {
            return Err(ModelError::BaseNotRoot {
                base: d.base_link.clone(),
                root: base.to_owned(),
            });
        }
        let left_leg = leg(&model, "left", &d.legs.left, &d.feet.left_sole)?;
        let right_leg = leg(&model, "right", &d.legs.right, &d.feet.right_sole)?;
        if let Some(shared) = left_leg.iter().find(|j| right_leg.contains(j)) {
            return Err(ModelError::LegNotSerialChain {
                leg: "right",
                reason: format!(
                    "joint '{}' is also in the left leg",
                    model.joint_names[*shared]
                ),
            });
        }
        let left_sole = frame(&model, &d.feet.left_sole, "feet.left_sole")?;
        let right_sole = frame(&model, &d.feet.right_sole, "feet.right_sole")?;
        let left_arm = arm(&model, &d.arms.left, "arms.left", &left_leg, &right_leg)?;
        let right_arm = arm(&model, &d.arms.right, "arms.right", &left_leg, &right_leg)?;
        let hands = match &d.hands {
            None => None,
            Some(h) => Some([
                hand(&model, &h.left, "hands.left", [&left_leg, &right_leg])?,
                hand(&model, &h.right, "hands.right", [&left_leg, &right_leg])?,
            ]),
        };
        let mut nominal = vec![0.0; model.njoints()];
        for (name, &angle) in &d.nominal.joints {
            let j = model
                .joint_index(name)
                .ok_or_else(|| ModelError::UnknownJoint {
                    name: name.clone(),
                    context: "nominal.joints".to_owned(),
                })?;
            let lim = model.limits[j];
            if angle < lim.lower || angle > lim.upper {
                return Err(ModelError::InvalidDescription {
                    field: format!("nominal.joints.{name}"),
                    reason: format!(
                        "{angle} lies outside the joint limits [{}, {}]",
                        lim.lower, lim.upper
                    ),
                });
            }
            nominal[j] = angle;
        }
        let robot = Robot {
            model,
            description,
            left_leg,
            right_leg,
            left_arm,
            right_arm,
            left_sole,
            right_sole,
            hands,
            nominal,
        };
        Ok(robot)
    }

    /// The CoM height of the nominal posture (standing as in [`Robot::nominal_configuration`])
    /// against `nominal.com_height`: the LIPM the planner uses must be the robot's.
    fn check_com_height(&self) -> Result<(), ModelError> {
        let com = self.nominal_com_height()?;
        let given = self.description.nominal.com_height;
        if (com - given).abs() > COM_HEIGHT_TOLERANCE {
            return Err(ModelError::InvalidDescription {
                field: "nominal.com_height".to_owned(),
                reason: format!(
                    "{given} m, but the nominal posture (nominal.joints, with the sole frames \
                     feet.left_sole '{}' and feet.right_sole '{}' on the ground) puts the CoM \
                     at {com} m above the sole midpoint ({:+.4} m off; admissible within \
                     {COM_HEIGHT_TOLERANCE} m): give com_height = {com} or change the posture",
                    self.description.feet.left_sole,
                    self.description.feet.right_sole,
                    given - com
                ),
            });
        }
        Ok(())
    }

    /// The CoM height (m) above the sole midpoint in the nominal posture, standing as in
    /// [`Robot::nominal_configuration`]: what `nominal.com_height` must equal (to 1 mm).
    pub fn nominal_com_height(&self) -> Result<f64, ModelError> {
        use crate::multibody::{center_of_mass, Data};
        let invalid = |e: crate::multibody::MultibodyError| ModelError::InvalidDescription {
            field: "nominal.joints".to_owned(),
            reason: format!("the nominal posture cannot be evaluated: {e}"),
        };
        let q = self.nominal_configuration().map_err(invalid)?;
        let zeros = vec![0.0; self.model.nv()];
        let mut data = Data::new(&self.model);
        let com = center_of_mass(&self.model, &mut data, &q, &zeros, &zeros).map_err(invalid)?;
        Ok(com.position.z)
    }

    /// [`Robot::new`] with `nominal.com_height` replaced by the nominal posture's
    /// ([`Robot::nominal_com_height`]): for a description whose other values are right.
    pub fn with_nominal_com_height(
        model: Model,
        description: RobotDescription,
    ) -> Result<Robot, ModelError> {
        description.validate_values()?;
        let mut unchecked = Robot::resolve(model, description)?;
        unchecked.description.nominal.com_height = unchecked.nominal_com_height()?;
        Robot::new(unchecked.model, unchecked.description)
    }

    /// The leg on `side` for the IK: the description's leg joints and sole frame on the
    /// model (the multibody module knows only [`Model`]s; this builds its chain once).
    pub fn leg_chain(&self, side: Side) -> Result<LegChain, IkError> {
        let (joints, sole) = match side {
            Side::Left => (self.left_leg, self.left_sole),
            Side::Right => (self.right_leg, self.right_sole),
        };
        LegChain::new(&self.model, side, joints, sole)
    }

    /// Both legs and the nominal posture, for [`crate::multibody::whole_body_state`].
    pub fn whole_body(&self) -> Result<WholeBody, IkError> {
        let left = self.leg_chain(Side::Left)?;
        let right = self.leg_chain(Side::Right)?;
        WholeBody::new(&self.model, left, right, &self.nominal).map_err(|_| IkError::InvalidChain {
            leg: Side::Left,
            reason: "the nominal posture does not fit the model",
        })
    }

    /// The multibody model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The description.
    pub fn description(&self) -> &RobotDescription {
        &self.description
    }

    /// Left leg joints, hip first, as indices into [`Model::joint_names`] (`q` index - 7).
    pub fn left_leg_joints(&self) -> [usize; 6] {
        self.left_leg
    }

    /// Right leg joints, hip first (see [`Robot::left_leg_joints`]).
    pub fn right_leg_joints(&self) -> [usize; 6] {
        self.right_leg
    }

    /// Left arm joints, shoulder first (possibly empty), as joint indices.
    pub fn left_arm_joints(&self) -> &[usize] {
        &self.left_arm
    }

    /// Right arm joints, shoulder first (possibly empty), as joint indices.
    pub fn right_arm_joints(&self) -> &[usize] {
        &self.right_arm
    }

    /// Index of the left sole frame in [`Model::frames`].
    pub fn left_sole_frame(&self) -> usize {
        self.left_sole
    }

    /// Index of the right sole frame in [`Model::frames`].
    pub fn right_sole_frame(&self) -> usize {
        self.right_sole
    }

    /// Indices of the left and right hand frames, if the description names them.
    pub fn hand_frames(&self) -> Option<[usize; 2]> {
        self.hands
    }

    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.model.mass()
    }

    /// The nominal CoM height above the ground (m): the LIPM height.
    pub fn com_height(&self) -> f64 {
        self.description.nominal.com_height
    }

    /// The nominal joint angles (rad), one per joint in [`Model::joint_names`] order; joints
    /// the description does not name are zero.
    pub fn nominal_joint_positions(&self) -> Vec<f64> {
        self.nominal.clone()
    }

    /// The nominal standing configuration `q` (free-flyer convention): the nominal joint
    /// angles, the base upright and placed so that the midpoint of the two sole frames is the
    /// world origin (the soles on the ground `z = 0`, flat when the posture keeps them flat).
    pub fn nominal_configuration(&self) -> Result<Vec<f64>, crate::multibody::MultibodyError> {
        let model = &self.model;
        let mut q = vec![0.0; model.nq()];
        q[6] = 1.0;
        q[7..].copy_from_slice(&self.nominal);
        let mut data = crate::multibody::Data::new(model);
        let frames = crate::multibody::frame_placements(model, &mut data, &q)?;
        let mid = 0.5
            * (frames[self.left_sole].translation.vector
                + frames[self.right_sole].translation.vector);
        for (qi, m) in q[..3].iter_mut().zip(mid.iter()) {
            *qi = -m;
        }
        Ok(q)
    }
}

/// Index of frame `name`, named in description field `context`.
fn frame(model: &Model, name: &str, context: &str) -> Result<usize, ModelError> {
    model
        .frame_index(name)
        .ok_or_else(|| ModelError::UnknownFrame {
            name: name.to_owned(),
            context: context.to_owned(),
        })
}

/// Index of hand frame `name` (description field `context`): a frame that does not move with
/// a leg (a sole frame given as a hand would make the hands follow the feet).
fn hand(
    model: &Model,
    name: &str,
    context: &str,
    legs: [&[usize; 6]; 2],
) -> Result<usize, ModelError> {
    let f = frame(model, name, context)?;
    let body = model.frames[f].body;
    for (leg, side) in legs.iter().zip(["left", "right"]) {
        if let Some(k) = leg.iter().position(|&j| j + 2 == body) {
            return Err(ModelError::InvalidDescription {
                field: context.to_owned(),
                reason: format!(
                    "frame '{name}' is fixed to body '{}', which the {side} leg joint '{}' \
                     moves; a hand frame must be on the trunk or an arm (e.g. a hand link)",
                    model.body_names[body], model.joint_names[leg[k]]
                ),
            });
        }
    }
    Ok(f)
}

/// Resolves and checks one leg (see the module docs).
fn leg(
    model: &Model,
    side: &'static str,
    names: &[String],
    sole: &str,
) -> Result<[usize; 6], ModelError> {
    let chain_error = |reason: String| ModelError::LegNotSerialChain { leg: side, reason };
    if names.len() != 6 {
        return Err(chain_error(format!(
            "legs.{side} names {} joints, expected 6",
            names.len()
        )));
    }
    let mut joints = [0; 6];
    for (k, name) in names.iter().enumerate() {
        let j = model
            .joint_index(name)
            .ok_or_else(|| ModelError::UnknownJoint {
                name: name.clone(),
                context: format!("legs.{side}"),
            })?;
        if joints[..k].contains(&j) {
            return Err(chain_error(format!("joint '{name}' is named twice")));
        }
        let body = j + 2;
        if !matches!(model.joint_kinds[body], JointKind::Revolute { .. }) {
            return Err(chain_error(format!("joint '{name}' is not revolute")));
        }
        if k > 0 {
            let previous = joints[k - 1] + 2;
            if model.parents[body] != previous {
                return Err(chain_error(format!(
                    "joint '{name}' is not a child of joint '{}' (its parent body is '{}')",
                    names[k - 1],
                    model.body_names[model.parents[body]]
                )));
            }
        }
        joints[k] = j;
    }
    let field = format!("feet.{side}_sole");
    let sole_frame = frame(model, sole, &field)?;
    let last = joints[5] + 2;
    let sole_body = model.frames[sole_frame].body;
    if sole_body != last {
        return Err(chain_error(format!(
            "sole frame '{sole}' is fixed to body '{}', not to the body of the last leg joint '{}'",
            model.body_names[sole_body], names[5]
        )));
    }
    Ok(joints)
}

/// Resolves one arm: joints must exist and not belong to a leg.
fn arm(
    model: &Model,
    names: &[String],
    context: &str,
    left_leg: &[usize; 6],
    right_leg: &[usize; 6],
) -> Result<Vec<usize>, ModelError> {
    names
        .iter()
        .map(|name| {
            let j = model
                .joint_index(name)
                .ok_or_else(|| ModelError::UnknownJoint {
                    name: name.clone(),
                    context: context.to_owned(),
                })?;
            if left_leg.contains(&j) || right_leg.contains(&j) {
                return Err(ModelError::InvalidDescription {
                    field: context.to_owned(),
                    reason: format!("joint '{name}' is a leg joint"),
                });
            }
            Ok(j)
        })
        .collect()
}
