//! The `/scene` messages: footprints, the support polygon (from [`gait_core::footprint`]),
//! CoM and ZMP markers.

use gait_core::footprint::{support_polygon, Sole, SolePose};
use gait_core::generator::Pattern;
use gait_core::robot::Robot;
use gait_core::stage1::Side;
use serde_json::{json, Value};

use crate::json::{color, point3, pose, pose_yawed};
use crate::WORLD_FRAME;

/// The markers of the `/scene` topic.
pub(crate) struct Scene {
    /// The footprint cubes (the same in every message).
    footprints: Vec<Value>,
    sole: Sole,
}

/// Thickness of the drawn soles (m).
const SOLE_THICKNESS: f64 = 0.004;

impl Scene {
    pub(crate) fn new(pattern: &Pattern, robot: &Robot) -> Self {
        let sole = Sole::of(robot.description());
        let footprints = pattern
            .footsteps()
            .iter()
            .map(|f| {
                let c = match f.side {
                    Side::Left => color(0.2, 0.45, 0.9, 0.45),
                    Side::Right => color(0.9, 0.3, 0.25, 0.45),
                };
                json!({
                    "pose": pose_yawed(f.position.x, f.position.y, f.position.z + 0.5 * SOLE_THICKNESS, f.yaw),
                    "size": point3(sole.length, sole.width, SOLE_THICKNESS),
                    "color": c,
                })
            })
            .collect();
        Scene { footprints, sole }
    }

    fn entity(id: &str, stamp: &Value, primitives: &[(&str, Value)]) -> Value {
        let mut e = json!({
            "timestamp": stamp,
            "frame_id": WORLD_FRAME,
            "id": id,
            "lifetime": { "sec": 0, "nsec": 0 },
            "frame_locked": false,
            "metadata": [],
            "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
            "lines": [], "triangles": [], "texts": [], "models": [],
        });
        for (kind, value) in primitives {
            e[*kind] = value.clone();
        }
        e
    }

    /// The `foxglove.SceneUpdate` message of sample `k`.
    pub(crate) fn update(&self, pattern: &Pattern, k: usize, stamp: &Value) -> Value {
        let sole_pose = |p: &gait_core::math::Vec3, yaw: &[f64; 3]| SolePose {
            x: p.x,
            y: p.y,
            yaw: yaw[0],
        };
        let support = support_polygon(
            &self.sole,
            pattern.phase()[k],
            &sole_pose(&pattern.left_foot()[k], &pattern.left_foot_yaw()[k]),
            &sole_pose(&pattern.right_foot()[k], &pattern.right_foot_yaw()[k]),
        );
        let points: Vec<Value> = support
            .vertices()
            .iter()
            .map(|p| point3(p[0], p[1], 0.001))
            .collect();
        let line = json!({
            "type": 1,
            "pose": pose(0.0, 0.0, 0.0),
            "thickness": 0.006,
            "scale_invariant": false,
            "points": points,
            "color": color(0.1, 0.7, 0.3, 1.0),
            "colors": [],
            "indices": [],
        });
        let c = pattern.com[k];
        let [zx, zy] = pattern.zmp_multibody[k];
        let [rx, ry] = pattern.zmp_reference()[k];
        let sphere = |x: f64, y: f64, z: f64, d: f64, col: Value| json!({ "pose": pose(x, y, z), "size": point3(d, d, d), "color": col });
        let com_drop = json!({
            "type": 0,
            "pose": pose(0.0, 0.0, 0.0),
            "thickness": 0.003,
            "scale_invariant": false,
            "points": [point3(c.x, c.y, c.z), point3(c.x, c.y, 0.0)],
            "color": color(0.95, 0.75, 0.1, 0.8),
            "colors": [],
            "indices": [],
        });
        json!({
            "deletions": [],
            "entities": [
                Self::entity("footprints", stamp, &[("cubes", Value::Array(self.footprints.clone()))]),
                Self::entity("support_polygon", stamp, &[("lines", json!([line]))]),
                Self::entity("com", stamp, &[
                    ("spheres", json!([sphere(c.x, c.y, c.z, 0.05, color(0.95, 0.75, 0.1, 1.0))])),
                    ("lines", json!([com_drop])),
                ]),
                Self::entity("zmp", stamp, &[("spheres", json!([
                    sphere(rx, ry, 0.0, 0.025, color(0.1, 0.1, 0.1, 0.9)),
                    sphere(zx, zy, 0.0, 0.03, color(0.6, 0.1, 0.8, 0.9)),
                ]))]),
            ],
        })
    }
}
