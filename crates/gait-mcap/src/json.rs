//! The JSON building blocks of the messages: times, points, poses, colours, metadata.

use std::collections::BTreeMap;

use gait_core::generator::Pattern;
use nalgebra::UnitQuaternion;
use serde_json::{json, Value};

/// A Foxglove `time` from nanoseconds.
pub(crate) fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

pub(crate) fn point3(x: f64, y: f64, z: f64) -> Value {
    json!({ "x": x, "y": y, "z": z })
}

pub(crate) fn quaternion(q: &UnitQuaternion<f64>) -> Value {
    json!({ "x": q.i, "y": q.j, "z": q.k, "w": q.w })
}

pub(crate) fn pose(x: f64, y: f64, z: f64) -> Value {
    json!({ "position": point3(x, y, z), "orientation": quaternion(&UnitQuaternion::identity()) })
}

/// A pose at `(x, y, z)` turned by `yaw` (rad) about world z.
pub(crate) fn pose_yawed(x: f64, y: f64, z: f64, yaw: f64) -> Value {
    let q = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw);
    json!({ "position": point3(x, y, z), "orientation": quaternion(&q) })
}

pub(crate) fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

/// The metadata record: what the pattern is.
pub(crate) fn pattern_metadata(pattern: &Pattern, robot: &str) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("robot".into(), robot.to_owned());
    m.insert("dt".into(), pattern.dt.to_string());
    m.insert("samples".into(), pattern.len().to_string());
    m.insert("footsteps".into(), pattern.footsteps().len().to_string());
    m.insert("converged".into(), pattern.converged.to_string());
    m.insert("returned_pass".into(), pattern.returned_pass.to_string());
    for (k, p) in pattern.passes.iter().enumerate() {
        m.insert(format!("pass{k}.max_error"), p.max_error.to_string());
        m.insert(format!("pass{k}.rms_error"), p.rms_error.to_string());
    }
    m
}
