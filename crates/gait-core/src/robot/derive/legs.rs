//! The two legs found in the model's tree: the chains of six revolute joints from the base to
//! the feet, and which is the left one.

use super::super::ModelError;
use crate::math::Vec3;
use crate::multibody::{frame_placements, Data, JointKind, Model};
use crate::side::Side;

/// One leg found in the tree.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FoundLeg {
    /// The six joints, hip first, as indices into [`Model::joint_names`].
    pub joints: [usize; 6],
    /// The foot's body (the body of the sixth joint).
    pub body: usize,
    /// The link or frame that named the foot: the user's, or the body's own link.
    pub foot: String,
}

/// The moving joints from the base (body 1) to `body`, base first, as joint indices.
pub(crate) fn chain_to(model: &Model, body: usize) -> Vec<usize> {
    let mut joints = Vec::new();
    let mut b = body;
    while b > 1 {
        joints.push(b - 2);
        b = model.parents[b];
    }
    joints.reverse();
    joints
}

/// The leg ending at the link or frame `foot` (a user's name), checked to be six revolute
/// joints from the base; `field` names the option in errors.
pub(crate) fn named_leg(
    model: &Model,
    side: Side,
    foot: &str,
    field: &str,
) -> Result<FoundLeg, ModelError> {
    let frame = model
        .frame_index(foot)
        .ok_or_else(|| ModelError::UnknownLink {
            name: foot.to_owned(),
            context: format!(
                "{field}: the foot link of the {side} leg; the model's links are those of the URDF"
            ),
        })?;
    let body = model.frames[frame].body;
    let joints = chain_to(model, body);
    let names: Vec<&str> = joints
        .iter()
        .map(|&j| model.joint_names[j].as_str())
        .collect();
    let leg = match side {
        Side::Left => "left",
        Side::Right => "right",
    };
    let chain_error = |reason: String| ModelError::LegNotSerialChain { leg, reason };
    if joints.len() != 6 {
        return Err(chain_error(format!(
            "{field} '{foot}' is {} moving joint{} from the base '{}' ({}); a leg has 6 \
             (admissible: exactly 6 revolute joints from the base to the foot)",
            joints.len(),
            if joints.len() == 1 { "" } else { "s" },
            model.body_names[1],
            if names.is_empty() {
                "none: it is on the base".to_owned()
            } else {
                names.join(", ")
            }
        )));
    }
    if let Some(&j) = joints
        .iter()
        .find(|&&j| !matches!(model.joint_kinds[j + 2], JointKind::Revolute { .. }))
    {
        return Err(chain_error(format!(
            "joint '{}' on the way to {field} '{foot}' is not revolute",
            model.joint_names[j]
        )));
    }
    let mut six = [0; 6];
    six.copy_from_slice(&joints);
    Ok(FoundLeg {
        joints: six,
        body,
        foot: foot.to_owned(),
    })
}

/// The side a name says, if it says one: `left`/`right` as a word part, or an `l`/`r` (`L`/`R`)
/// prefix or infix (`l_foot`, `LAnkleRoll`, `leg_l_6`).
pub(crate) fn side_of_name(name: &str) -> Option<Side> {
    let lower = name.to_ascii_lowercase();
    let (left, right) = (lower.contains("left"), lower.contains("right"));
    if left != right {
        return Some(if left { Side::Left } else { Side::Right });
    }
    let parts: Vec<&str> = lower.split(['_', '-', '.', '/']).collect();
    let (l, r) = (parts.contains(&"l"), parts.contains(&"r"));
    if l != r {
        return Some(if l { Side::Left } else { Side::Right });
    }
    // CamelCase: "LAnkleRoll", "RHipYaw".
    let b = name.as_bytes();
    if b.len() >= 2 && b[1].is_ascii_uppercase() {
        match b[0] {
            b'L' => return Some(Side::Left),
            b'R' => return Some(Side::Right),
            _ => {}
        }
    }
    None
}

/// The side of a leg by the names of its foot and joints: the majority vote of the names
/// that say a side.
fn side_of_leg(model: &Model, leg: &FoundLeg) -> Option<Side> {
    let mut votes = [0i32; 2];
    let names = std::iter::once(model.body_names[leg.body].as_str())
        .chain(leg.joints.iter().map(|&j| model.joint_names[j].as_str()));
    for name in names {
        match side_of_name(name) {
            Some(Side::Left) => votes[0] += 1,
            Some(Side::Right) => votes[1] += 1,
            None => {}
        }
    }
    match votes[0].cmp(&votes[1]) {
        std::cmp::Ordering::Greater => Some(Side::Left),
        std::cmp::Ordering::Less => Some(Side::Right),
        std::cmp::Ordering::Equal => None,
    }
}

/// The two legs: the feet named, or found as the two bodies six revolute joints below the
/// base, on different branches, farthest from the base in the zero posture (a humanoid's
/// feet; arms are shorter or longer chains, or nearer). The left one by names, or by the
/// foot names given.
pub(crate) fn find_legs(
    model: &Model,
    left_foot: Option<&str>,
    right_foot: Option<&str>,
) -> Result<[FoundLeg; 2], ModelError> {
    if let (Some(l), Some(r)) = (left_foot, right_foot) {
        let left = named_leg(model, Side::Left, l, "left_foot")?;
        let right = named_leg(model, Side::Right, r, "right_foot")?;
        check_disjoint(model, &left, &right)?;
        return Ok([left, right]);
    }
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    let mut data = Data::new(model);
    let frames =
        frame_placements(model, &mut data, &q).map_err(|e| not_derivable("legs", e.to_string()))?;
    let distance = |body: usize| -> f64 {
        let f = model
            .frames
            .iter()
            .position(|f| f.body == body)
            .unwrap_or(0);
        frames[f].translation.vector.norm()
    };
    let mut candidates: Vec<(f64, FoundLeg)> = (2..model.nbodies())
        .filter(|&b| chain_to(model, b).len() == 6)
        .filter_map(|b| {
            let name = model.body_names[b].clone();
            named_leg(model, Side::Left, &name, "foot")
                .ok()
                .map(|leg| (distance(b), leg))
        })
        .collect();
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0));
    let deepest = (2..model.nbodies())
        .map(|b| chain_to(model, b).len())
        .max()
        .unwrap_or(0);
    let refuse = |reason: String| not_derivable("legs", reason);
    let given = left_foot.or(right_foot);
    let first = match given {
        Some(name) => {
            let side = if left_foot.is_some() {
                Side::Left
            } else {
                Side::Right
            };
            let field = if left_foot.is_some() {
                "left_foot"
            } else {
                "right_foot"
            };
            named_leg(model, side, name, field)?
        }
        None => match candidates.first() {
            Some((_, leg)) => leg.clone(),
            None => {
                return Err(refuse(format!(
                    "no chain of 6 revolute joints from the base '{}': its longest serial \
                     chains have {deepest} moving joints, gait's legs need 6 each (hip yaw, roll, \
                     pitch, knee, ankle pitch, roll)",
                    model.body_names[1]
                )))
            }
        },
    };
    let second = candidates
        .iter()
        .map(|(_, leg)| leg)
        .find(|leg| leg.joints[0] != first.joints[0] && leg.body != first.body)
        .cloned()
        .ok_or_else(|| {
            refuse(format!(
                "only one chain of 6 revolute joints from the base '{}' (to '{}'); a biped \
                 needs two: name the feet (left_foot, right_foot)",
                model.body_names[1], first.foot
            ))
        })?;
    let (left, right) = match (left_foot, right_foot) {
        (Some(_), None) => (first, second),
        (None, Some(_)) => (second, first),
        _ => match (side_of_leg(model, &first), side_of_leg(model, &second)) {
            (Some(Side::Left), s) if s != Some(Side::Left) => (first, second),
            (Some(Side::Right), s) if s != Some(Side::Right) => (second, first),
            (None, Some(Side::Left)) => (second, first),
            (None, Some(Side::Right)) => (first, second),
            _ => {
                return Err(refuse(format!(
                    "the two legs end at '{}' and '{}', but their names do not say which is \
                     the left one: give left_foot and right_foot",
                    first.foot, second.foot
                )))
            }
        },
    };
    check_disjoint(model, &left, &right)?;
    Ok([left, right])
}

fn check_disjoint(model: &Model, left: &FoundLeg, right: &FoundLeg) -> Result<(), ModelError> {
    if let Some(shared) = left.joints.iter().find(|j| right.joints.contains(j)) {
        return Err(ModelError::LegNotSerialChain {
            leg: "right",
            reason: format!(
                "the feet '{}' and '{}' share joint '{}': two legs branch at the base",
                left.foot, right.foot, model.joint_names[*shared]
            ),
        });
    }
    Ok(())
}

/// A value the model does not give (see [`ModelError::NotDerivable`]).
pub(crate) fn not_derivable(what: &'static str, reason: String) -> ModelError {
    ModelError::NotDerivable { what, reason }
}

/// The world pose of a body in `frames` (the world poses of the model's frames), from the
/// first frame on it.
pub(crate) fn body_pose(
    model: &Model,
    frames: &[crate::multibody::Pose3],
    body: usize,
) -> crate::multibody::Pose3 {
    let f = model
        .frames
        .iter()
        .position(|f| f.body == body)
        .unwrap_or(0);
    let body_from_frame: crate::multibody::Pose3 =
        nalgebra::convert(model.frames[f].body_from_frame);
    frames[f] * body_from_frame.inverse()
}

/// The world position of a body's origin in `frames` ([`body_pose`]).
pub(crate) fn body_origin(model: &Model, frames: &[crate::multibody::Pose3], body: usize) -> Vec3 {
    body_pose(model, frames, body).translation.vector
}
