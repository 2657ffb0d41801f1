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
//! let robot = Robot::load("models/gaitbot.toml")?;
//! let urdf = std::fs::read_to_string("models/gaitbot.urdf")?;
//! let mut generator = Generator::new(&robot, GeneratorConfig::default())?;
//! let pattern = generator.generate(&WalkCommand::uniform(14, 0.15, 0.19, 0.082))?;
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

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use gait_core::generator::Pattern;
use gait_core::multibody::{frame_placements, Data, Pose3};
use gait_core::robot::Robot;
use gait_core::stage1::{Phase, Side};
use mcap::records::{MessageHeader, Metadata};
use mcap::write::WriteOptions;
use nalgebra::UnitQuaternion;
use serde_json::{json, Value};
use thiserror::Error;

mod schemas;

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
    /// The topics with one message per sample.
    pub const PER_SAMPLE: [&str; 6] = [TF, JOINT_STATES, SCENE, COM, ZMP, ZMP_REFERENCE];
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
        let t = pattern.t[k];
        let ns = nanoseconds(t)?;
        let stamp = time(ns);
        if k == 0 {
            let description = json!({
                "url": "",
                "format": "urdf",
                "data": base64(urdf.as_bytes()),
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
        let [rx, ry] = pattern.zmp_reference[k];
        write(topics::ZMP_REFERENCE, k, ns, &point3(rx, ry, 0.0))?;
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
        ("zmp_reference", pattern.zmp_reference.len(), n),
        ("zmp_multibody", pattern.zmp_multibody.len(), n),
        ("left_foot", pattern.left_foot.len(), n),
        ("right_foot", pattern.right_foot.len(), n),
        ("phase", pattern.phase().len(), n),
    ];
    for (name, got, expected) in sizes {
        if got != expected {
            return Err(Error::Pattern(format!(
                "pattern.{name} has {got} entries, expected {expected}"
            )));
        }
    }
    let finite = pattern.t.iter().all(|x| x.is_finite())
        && pattern.q.iter().all(|x| x.is_finite())
        && pattern.v.iter().all(|x| x.is_finite())
        && pattern.a.iter().all(|x| x.is_finite())
        && pattern.com.iter().all(|c| c.iter().all(|x| x.is_finite()))
        && pattern
            .zmp_reference
            .iter()
            .flatten()
            .all(|x| x.is_finite())
        && pattern
            .zmp_multibody
            .iter()
            .flatten()
            .all(|x| x.is_finite());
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

/// A Foxglove `time` from nanoseconds.
fn time(ns: u64) -> Value {
    json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

fn point3(x: f64, y: f64, z: f64) -> Value {
    json!({ "x": x, "y": y, "z": z })
}

fn quaternion(q: &UnitQuaternion<f64>) -> Value {
    json!({ "x": q.i, "y": q.j, "z": q.k, "w": q.w })
}

fn pose(x: f64, y: f64, z: f64) -> Value {
    json!({ "position": point3(x, y, z), "orientation": quaternion(&UnitQuaternion::identity()) })
}

fn color(r: f64, g: f64, b: f64, a: f64) -> Value {
    json!({ "r": r, "g": g, "b": b, "a": a })
}

/// The metadata record: what the pattern is.
fn pattern_metadata(pattern: &Pattern, robot: &str) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("robot".into(), robot.to_owned());
    m.insert("dt".into(), pattern.dt.to_string());
    m.insert("samples".into(), pattern.len().to_string());
    m.insert("footsteps".into(), pattern.footsteps().len().to_string());
    m.insert("converged".into(), pattern.converged.to_string());
    for (k, p) in pattern.passes.iter().enumerate() {
        m.insert(format!("pass{k}.max_error"), p.max_error.to_string());
        m.insert(format!("pass{k}.rms_error"), p.rms_error.to_string());
    }
    m
}

/// The URDF's link tree: each link's parent link (the root's parent is [`WORLD_FRAME`]), with
/// the model's frame index of both.
struct LinkTree {
    /// `(child frame index, child name, parent frame index or None for world, parent name)`.
    edges: Vec<(usize, String, Option<usize>, String)>,
}

impl LinkTree {
    fn new(robot: &Robot, urdf: &str) -> Result<Self, Error> {
        let model = robot.model();
        let parsed = urdf_rs::read_from_string(urdf).map_err(|e| Error::Urdf(e.to_string()))?;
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
    fn transforms(&self, world_from_frame: &[Pose3], stamp: &Value) -> Value {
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
fn joint_states(pattern: &Pattern, robot: &Robot, k: usize, stamp: &Value) -> Value {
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

/// The markers of the `/scene` topic.
struct Scene {
    /// The footprint cubes (the same in every message).
    footprints: Vec<Value>,
    sole: (f64, f64),
}

/// Thickness of the drawn soles (m).
const SOLE_THICKNESS: f64 = 0.004;

impl Scene {
    fn new(pattern: &Pattern, robot: &Robot) -> Self {
        let feet = &robot.description().feet;
        let sole = (feet.sole_length, feet.sole_width);
        let footprints = pattern
            .footsteps()
            .iter()
            .map(|f| {
                let c = match f.side {
                    Side::Left => color(0.2, 0.45, 0.9, 0.45),
                    Side::Right => color(0.9, 0.3, 0.25, 0.45),
                };
                json!({
                    "pose": pose(f.position.x, f.position.y, f.position.z + 0.5 * SOLE_THICKNESS),
                    "size": point3(sole.0, sole.1, SOLE_THICKNESS),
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
    fn update(&self, pattern: &Pattern, k: usize, stamp: &Value) -> Value {
        let support = support_polygon(pattern, k, self.sole);
        let points: Vec<Value> = support.iter().map(|p| point3(p[0], p[1], 0.001)).collect();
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
        let [rx, ry] = pattern.zmp_reference[k];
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

/// The support polygon of sample `k`: the sole of the supporting foot, or the convex hull of
/// both soles in double support (counter-clockwise).
fn support_polygon(pattern: &Pattern, k: usize, (length, width): (f64, f64)) -> Vec<[f64; 2]> {
    let corners = |c: &gait_core::math::Vec3| {
        let (hx, hy) = (0.5 * length, 0.5 * width);
        [
            [c.x - hx, c.y - hy],
            [c.x + hx, c.y - hy],
            [c.x + hx, c.y + hy],
            [c.x - hx, c.y + hy],
        ]
    };
    let (l, r) = (
        corners(&pattern.left_foot[k]),
        corners(&pattern.right_foot[k]),
    );
    match pattern.phase()[k] {
        Phase::LeftSupport => l.to_vec(),
        Phase::RightSupport => r.to_vec(),
        Phase::DoubleSupport => convex_hull(l.iter().chain(r.iter()).copied().collect()),
    }
}

/// Andrew's monotone chain; counter-clockwise, no repeated first point.
fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(points.len() + 1);
    half_hull(&mut hull, points.iter());
    half_hull(&mut hull, points.iter().rev());
    hull
}

/// Appends the lower (points left to right) or upper (right to left) chain to `hull`, without
/// its last point (the first of the other chain).
fn half_hull<'a>(hull: &mut Vec<[f64; 2]>, points: impl Iterator<Item = &'a [f64; 2]>) {
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let start = hull.len();
    for &p in points {
        while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
        {
            hull.pop();
        }
        hull.push(p);
    }
    hull.pop();
}

/// Standard base64 (RFC 4648, with padding).
fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for (i, shift) in [18u32, 12, 6, 0].into_iter().enumerate() {
            if i <= chunk.len() {
                out.push(char::from(ALPHABET[((n >> shift) & 63) as usize]));
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc_4648_vectors() {
        let cases = [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ];
        for (plain, encoded) in cases {
            assert_eq!(base64(plain.as_bytes()), encoded);
        }
    }

    #[test]
    fn hull_of_two_soles_side_by_side_is_the_outer_rectangle() {
        // Binary-exact coordinates: soles 0.5 x 0.25 centred at y = +-0.25.
        let mut pts = vec![];
        for y in [0.25, -0.25] {
            for (dx, dy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                pts.push([0.25 * dx, y + 0.125 * dy]);
            }
        }
        let hull = convex_hull(pts);
        assert_eq!(hull.len(), 4, "{hull:?}");
        for corner in [
            [-0.25, -0.375],
            [0.25, -0.375],
            [0.25, 0.375],
            [-0.25, 0.375],
        ] {
            assert!(hull.contains(&corner), "{corner:?} missing from {hull:?}");
        }
    }

    #[test]
    fn negative_and_non_finite_times_are_refused() {
        assert!(nanoseconds(-1.0).is_err());
        assert!(nanoseconds(f64::NAN).is_err());
        assert_eq!(nanoseconds(1.25).ok(), Some(1_250_000_000));
    }
}
