//! The `/tf` and `/joint_states` messages: the URDF's link tree and the joint values.

use std::collections::HashMap;

use gait_core::generator::Pattern;
use gait_core::multibody::Pose3;
use gait_core::robot::Robot;
use nalgebra::UnitQuaternion;
use serde_json::{json, Value};

use crate::json::{point3, quaternion};
use crate::{Error, WORLD_FRAME};

/// The URDF's link tree: each link's parent link (the root's parent is [`WORLD_FRAME`]), with
/// the model's frame index of both.
pub(crate) struct LinkTree {
    /// `(child frame index, child name, parent frame index or None for world, parent name)`.
    edges: Vec<(usize, String, Option<usize>, String)>,
}

impl LinkTree {
    pub(crate) fn new(robot: &Robot, urdf: &str) -> Result<Self, Error> {
        let model = robot.model();
        // The same bounds and mending as the loader's before the recursive parser sees the text.
        let urdf = gait_core::robot::urdf::mend_text(urdf, "the URDF text")
            .map_err(|e| Error::Urdf(e.to_string()))?;
        let parsed = urdf_rs::read_from_string(&urdf).map_err(|e| Error::Urdf(e.to_string()))?;
        let parent_of: HashMap<&str, &str> = parsed
            .joints
            .iter()
            .map(|j| (j.child.link.as_str(), j.parent.link.as_str()))
            .collect();
        let mut edges = Vec::with_capacity(parsed.links.len());
        for link in &parsed.links {
            let frame = model.frame_index(&link.name).ok_or_else(|| {
                Error::Urdf(format!(
                    "link '{}' of the URDF is not a frame of robot '{}': is this its URDF?",
                    link.name,
                    robot.description().name
                ))
            })?;
            let (parent, parent_name) = match parent_of.get(link.name.as_str()) {
                Some(p) => {
                    let index = model.frame_index(p).ok_or_else(|| {
                        Error::Urdf(format!(
                            "parent link '{p}' of '{}' is not a frame",
                            link.name
                        ))
                    })?;
                    (Some(index), (*p).to_owned())
                }
                None => (None, WORLD_FRAME.to_owned()),
            };
            edges.push((frame, link.name.clone(), parent, parent_name));
        }
        Ok(LinkTree { edges })
    }

    /// The `foxglove.FrameTransforms` message of one sample.
    pub(crate) fn transforms(&self, world_from_frame: &[Pose3], stamp: &Value) -> Value {
        let transforms: Vec<Value> = self
            .edges
            .iter()
            .map(|(child, child_name, parent, parent_name)| {
                let world_from_child = world_from_frame[*child];
                let parent_from_child = match parent {
                    Some(p) => world_from_frame[*p].inverse() * world_from_child,
                    None => world_from_child,
                };
                let t = parent_from_child.translation.vector;
                let r = UnitQuaternion::from_rotation_matrix(&parent_from_child.rotation);
                json!({
                    "timestamp": stamp,
                    "parent_frame_id": parent_name,
                    "child_frame_id": child_name,
                    "translation": point3(t.x, t.y, t.z),
                    "rotation": quaternion(&r),
                })
            })
            .collect();
        json!({ "transforms": transforms })
    }
}

/// The `foxglove.JointStates` message of sample `k`.
pub(crate) fn joint_states(pattern: &Pattern, robot: &Robot, k: usize, stamp: &Value) -> Value {
    let names = &robot.model().joint_names;
    let (q, v, a) = (pattern.q_at(k), pattern.v_at(k), pattern.a_at(k));
    let joints: Vec<Value> = names
        .iter()
        .enumerate()
        .map(|(j, name)| {
            json!({
                "name": name,
                "position": q[7 + j],
                "velocity": v[6 + j],
                "acceleration": a[6 + j],
            })
        })
        .collect();
    json!({ "timestamp": stamp, "joints": joints })
}
