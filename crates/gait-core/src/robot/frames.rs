//! The description's `[frames]` applied to a model: the base body re-expressed in walking
//! axes, and frames the URDF lacks added (see [`FramesDescription`]).

use nalgebra::{Translation3, UnitQuaternion};

use super::description::FramesDescription;
use super::ModelError;
use crate::math::{Iso3, Quat};
use crate::multibody::{Frame, Model};

/// The rotation of an `rpy` triple: roll about x, then pitch about y, then yaw about z, all
/// about fixed axes (`R = Rz(yaw) Ry(pitch) Rx(roll)`, as a URDF `<origin>`).
pub fn rotation_of_rpy(rpy: &[f64; 3]) -> Quat {
    UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2])
}

/// Re-expresses body 1 (the base) in the axes `walking_from_base` turns it to: the new body
/// frame `W` has `W_from_base = walking_from_base` and the same origin. Every placement on the
/// base (its children's joints, its frames, its inertia) is rotated accordingly, so the
/// model's kinematics and dynamics are unchanged up to the base's free-flyer coordinates:
/// `world_from_W = world_from_base * walking_from_base^-1`.
pub fn rotate_base(model: &mut Model, walking_from_base: &Quat) {
    if *walking_from_base == Quat::identity() || model.nbodies() < 2 {
        return;
    }
    let turn = Iso3::from_parts(Translation3::identity(), *walking_from_base);
    for body in 2..model.nbodies() {
        if model.parents[body] == 1 {
            model.parent_from_joint[body] = turn * model.parent_from_joint[body];
        }
    }
    for frame in model.frames.iter_mut().filter(|f| f.body == 1) {
        frame.body_from_frame = turn * frame.body_from_frame;
    }
    let r = walking_from_base.to_rotation_matrix();
    let inertia = &mut model.inertias[1];
    inertia.com = r * inertia.com;
    inertia.inertia = r.matrix() * inertia.inertia * r.matrix().transpose();
}

/// Applies `frames` to a freshly loaded `model` (once: the base rotation is not idempotent).
pub fn apply(model: &mut Model, frames: &FramesDescription) -> Result<(), ModelError> {
    if let Some(rpy) = frames.base_rpy {
        rotate_base(model, &rotation_of_rpy(&rpy));
    }
    for (name, added) in &frames.add {
        let field = format!("frames.add.{name}");
        if model.frame_index(name).is_some() {
            return Err(ModelError::InvalidDescription {
                field,
                reason: format!("the model already has a frame '{name}': choose another name"),
            });
        }
        let parent = model
            .frame_index(&added.parent)
            .ok_or_else(|| ModelError::UnknownFrame {
                name: added.parent.clone(),
                context: format!("{field}.parent"),
            })?;
        let [x, y, z] = added.xyz;
        let parent_from_frame =
            Iso3::from_parts(Translation3::new(x, y, z), rotation_of_rpy(&added.rpy));
        let parent = &model.frames[parent];
        let frame = Frame {
            name: name.clone(),
            body: parent.body,
            body_from_frame: parent.body_from_frame * parent_from_frame,
        };
        model.frames.push(frame);
    }
    Ok(())
}
