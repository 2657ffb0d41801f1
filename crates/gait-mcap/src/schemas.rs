//! The JSON schemas stored in the file, one per message type written.
//!
//! The `foxglove.*` schemas carry Foxglove's names, field names, types and enum values
//! (<https://docs.foxglove.dev/docs/visualization/message-schemas>), which is what Foxglove
//! matches on; they describe the fields this crate writes, so primitives never written
//! (arrows, cylinders, triangles, texts, models) are declared as arrays without item schemas.
//! `gait.Point3` is this crate's own.

use serde_json::{json, Value};

fn number(description: &str) -> Value {
    json!({ "type": "number", "description": description })
}

fn xyz(title: &str, description: &str) -> Value {
    json!({
        "title": title,
        "description": description,
        "type": "object",
        "properties": { "x": number("x (m)"), "y": number("y (m)"), "z": number("z (m)") },
        "required": ["x", "y", "z"],
    })
}

fn quaternion() -> Value {
    json!({
        "title": "foxglove.Quaternion",
        "type": "object",
        "properties": {
            "x": number("x value"), "y": number("y value"),
            "z": number("z value"), "w": number("w value"),
        },
        "required": ["x", "y", "z", "w"],
    })
}

fn time(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "description": description,
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
    })
}

fn duration() -> Value {
    json!({
        "type": "object",
        "title": "duration",
        "properties": {
            "sec": { "type": "integer" },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 },
        },
    })
}

fn color() -> Value {
    json!({
        "title": "foxglove.Color",
        "type": "object",
        "properties": {
            "r": number("red, 0 to 1"), "g": number("green, 0 to 1"),
            "b": number("blue, 0 to 1"), "a": number("alpha, 0 to 1"),
        },
        "required": ["r", "g", "b", "a"],
    })
}

fn pose() -> Value {
    json!({
        "title": "foxglove.Pose",
        "type": "object",
        "properties": {
            "position": xyz("foxglove.Vector3", "position"),
            "orientation": quaternion(),
        },
        "required": ["position", "orientation"],
    })
}

fn shape(title: &str) -> Value {
    json!({
        "title": title,
        "type": "object",
        "properties": {
            "pose": pose(),
            "size": xyz("foxglove.Vector3", "size along each axis (m)"),
            "color": color(),
        },
        "required": ["pose", "size", "color"],
    })
}

fn line() -> Value {
    json!({
        "title": "foxglove.LinePrimitive",
        "type": "object",
        "properties": {
            "type": {
                "title": "foxglove.LineType",
                "oneOf": [
                    { "title": "LINE_STRIP", "const": 0 },
                    { "title": "LINE_LOOP", "const": 1 },
                    { "title": "LINE_LIST", "const": 2 },
                ],
            },
            "pose": pose(),
            "thickness": number("line thickness (m)"),
            "scale_invariant": { "type": "boolean" },
            "points": { "type": "array", "items": xyz("foxglove.Point3", "point") },
            "color": color(),
            "colors": { "type": "array", "items": color() },
            "indices": { "type": "array", "items": { "type": "integer", "minimum": 0 } },
        },
        "required": [
            "type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices",
        ],
    })
}

fn scene_update() -> Value {
    let unused = json!({ "type": "array", "description": "not written by gait" });
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities displayed in a 3D scene",
        "type": "object",
        "properties": {
            "deletions": { "type": "array", "description": "not written by gait" },
            "entities": {
                "type": "array",
                "items": {
                    "title": "foxglove.SceneEntity",
                    "type": "object",
                    "properties": {
                        "timestamp": time("timestamp of the entity"),
                        "frame_id": { "type": "string" },
                        "id": { "type": "string" },
                        "lifetime": duration(),
                        "frame_locked": { "type": "boolean" },
                        "metadata": { "type": "array" },
                        "arrows": unused,
                        "cubes": { "type": "array", "items": shape("foxglove.CubePrimitive") },
                        "spheres": { "type": "array", "items": shape("foxglove.SpherePrimitive") },
                        "cylinders": unused,
                        "lines": { "type": "array", "items": line() },
                        "triangles": unused,
                        "texts": unused,
                        "models": unused,
                    },
                    "required": [
                        "timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata",
                        "arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts",
                        "models",
                    ],
                },
            },
        },
        "required": ["deletions", "entities"],
    })
}

fn frame_transforms() -> Value {
    json!({
        "title": "foxglove.FrameTransforms",
        "description": "An array of FrameTransform messages",
        "type": "object",
        "properties": {
            "transforms": {
                "type": "array",
                "items": {
                    "title": "foxglove.FrameTransform",
                    "description": "The child frame's pose in the parent frame",
                    "type": "object",
                    "properties": {
                        "timestamp": time("timestamp of the transform"),
                        "parent_frame_id": { "type": "string" },
                        "child_frame_id": { "type": "string" },
                        "translation": xyz("foxglove.Vector3", "child origin in the parent (m)"),
                        "rotation": quaternion(),
                    },
                    "required": [
                        "timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation",
                    ],
                },
            },
        },
        "required": ["transforms"],
    })
}

fn joint_states() -> Value {
    json!({
        "title": "foxglove.JointStates",
        "description": "The state of a set of joints at a given time",
        "type": "object",
        "properties": {
            "timestamp": time("timestamp of the joint states"),
            "joints": {
                "type": "array",
                "items": {
                    "title": "foxglove.JointState",
                    "type": "object",
                    "properties": {
                        "name": { "type": "string" },
                        "position": number("rad (revolute) or m (prismatic)"),
                        "velocity": number("rad/s or m/s"),
                        "acceleration": number("rad/s^2 or m/s^2"),
                    },
                    "required": ["name"],
                },
            },
        },
        "required": ["timestamp", "joints"],
    })
}

fn joint_torques() -> Value {
    json!({
        "title": "gait.JointTorques",
        "description": "The feed-forward torques of the pattern (inverse dynamics with the sole wrenches)",
        "type": "object",
        "properties": {
            "timestamp": time("timestamp of the sample"),
            "joints": {
                "type": "array",
                "items": {
                    "type": "object",
                    "properties": {
                        "name": { "type": "string" },
                        "effort": number("N m (revolute) or N (prismatic)"),
                        "limit": number("the URDF effort limit; absent when unlimited"),
                    },
                    "required": ["name", "effort"],
                },
            },
        },
        "required": ["timestamp", "joints"],
    })
}

fn wrench() -> Value {
    json!({
        "title": "gait.Wrench",
        "description": "A sole's contact wrench: world axes, moment about the sole frame's origin",
        "type": "object",
        "properties": {
            "timestamp": time("timestamp of the sample"),
            "frame_id": { "type": "string" },
            "force": xyz("gait.Point3", "force (N)"),
            "torque": xyz("gait.Point3", "moment about the sole frame's origin (N m)"),
            "cop": xyz("gait.Point3", "centre of pressure on the ground (m, world)"),
        },
        "required": ["timestamp", "frame_id", "force", "torque", "cop"],
    })
}

fn robot_description() -> Value {
    json!({
        "title": "foxglove.RobotDescription",
        "description": "A robot description (URDF) to visualise an articulated 3D model",
        "type": "object",
        "properties": {
            "url": { "type": "string" },
            "format": { "type": "string" },
            "data": { "type": "string", "contentEncoding": "base64" },
        },
        "required": ["url", "format", "data"],
    })
}

/// The schema named `name`, if this crate writes it.
pub(crate) fn schema(name: &str) -> Option<Value> {
    Some(match name {
        "foxglove.FrameTransforms" => frame_transforms(),
        "foxglove.JointStates" => joint_states(),
        "foxglove.SceneUpdate" => scene_update(),
        "foxglove.RobotDescription" => robot_description(),
        "gait.Point3" => xyz("gait.Point3", "a point in the world frame (m)"),
        "gait.JointTorques" => joint_torques(),
        "gait.Wrench" => wrench(),
        _ => return None,
    })
}
