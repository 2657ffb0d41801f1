//! The pattern's inverse dynamics as messages: joint torques with their effort limits, and
//! each sole's contact wrench and centre of pressure.

use gait_core::generator::Pattern;
use gait_core::robot::Robot;
use serde_json::{json, Value};

use crate::json::point3;

/// `gait.JointTorques` of sample `k`: every joint's torque (N m) and effort limit.
pub(crate) fn joint_torques(pattern: &Pattern, robot: &Robot, k: usize, stamp: &Value) -> Value {
    let model = robot.model();
    let tau = pattern.tau_at(k);
    let joints: Vec<Value> = model
        .joint_names
        .iter()
        .zip(tau)
        .zip(&model.limits)
        .map(|((name, t), l)| {
            // An unlimited joint (URDF 1.2's inf) is written without a limit.
            if l.effort.is_finite() {
                json!({ "name": name, "effort": t, "limit": l.effort })
            } else {
                json!({ "name": name, "effort": t })
            }
        })
        .collect();
    json!({ "timestamp": stamp, "joints": joints })
}

/// `gait.Wrench` of foot `side` (0 left, 1 right) at sample `k`: world axes, the moment
/// about the sole frame `frame`'s origin, and the foot's CoP.
pub(crate) fn wrench(
    pattern: &Pattern,
    side: usize,
    frame: &str,
    k: usize,
    stamp: &Value,
) -> Value {
    let w = pattern.dynamics.wrenches_at(k)[side];
    let cop = if side == 0 {
        pattern.dynamics.left_cop[k]
    } else {
        pattern.dynamics.right_cop[k]
    };
    json!({
        "timestamp": stamp,
        "frame_id": frame,
        "force": point3(w[0], w[1], w[2]),
        "torque": point3(w[3], w[4], w[5]),
        "cop": point3(cop.x, cop.y, cop.z),
    })
}
