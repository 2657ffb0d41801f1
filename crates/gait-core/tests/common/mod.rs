//! Models built in code for the multibody tests: a TALOS-sized humanoid (legs with
//! intersecting hip and ankle axes, a trunk, two arms, a head) and a point mass.
#![allow(dead_code)]

use gait_core::math::{Iso3, Mat3, Quat, Vec3};
use gait_core::multibody::{Frame, Inertia, JointKind, JointLimits, Model};
use nalgebra::{Translation3, Unit};
use rand::{RngExt, SeedableRng};

pub type Rng = rand::rngs::StdRng;

/// TALOS's URDF from example-robot-data (a test dependency), found through the Python
/// installation's `sys.path`.
pub fn talos_urdf() -> Option<std::path::PathBuf> {
    example_robot("talos_data/robots/talos_reduced.urdf")
}

/// A file of example-robot-data's `robots` directory (e.g. `"icub_description/robots/icub.urdf"`),
/// found through the Python installation's `sys.path`.
pub fn example_robot(relative: &str) -> Option<std::path::PathBuf> {
    let out = std::process::Command::new("python3")
        .args(["-c", "import sys; print('\\n'.join(sys.path))"])
        .output()
        .ok()?;
    let paths = String::from_utf8(out.stdout).ok()?;
    paths
        .lines()
        .map(|p| {
            std::path::Path::new(p)
                .join("cmeel.prefix/share/example-robot-data/robots")
                .join(relative)
        })
        .find(|p| p.is_file())
}

/// [`example_robot`], or `None` after saying it is skipped; a panic when `GAIT_REQUIRE_TALOS`
/// is set (the test command installs example-robot-data).
pub fn example_robot_or_skip(relative: &str) -> Option<std::path::PathBuf> {
    let found = example_robot(relative);
    if found.is_none() {
        if std::env::var_os("GAIT_REQUIRE_TALOS").is_some() {
            panic!("example-robot-data's {relative} not found");
        }
        eprintln!("skipped: example-robot-data's {relative} not installed");
    }
    found
}

pub fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// A builder appending bodies in parent-first order.
pub struct Builder {
    pub model: Model,
}

impl Builder {
    pub fn new(name: &str, base_inertia: Inertia) -> Self {
        Builder {
            model: Model {
                name: name.into(),
                body_names: vec!["world".into(), "base".into()],
                parents: vec![0, 0],
                joint_kinds: vec![JointKind::World, JointKind::FreeFlyer],
                parent_from_joint: vec![Iso3::identity(), Iso3::identity()],
                inertias: vec![Inertia::zero(), base_inertia],
                joint_names: vec![],
                limits: vec![],
                frames: vec![Frame {
                    name: "base".into(),
                    body: 1,
                    body_from_frame: Iso3::identity(),
                }],
                gravity: Vec3::new(0.0, 0.0, -9.81),
            },
        }
    }

    /// Adds a revolute joint; returns the new body's index.
    #[allow(clippy::too_many_arguments)]
    pub fn revolute(
        &mut self,
        name: &str,
        parent: usize,
        placement: Iso3,
        axis: Vec3,
        lower: f64,
        upper: f64,
        inertia: Inertia,
    ) -> usize {
        let m = &mut self.model;
        m.body_names.push(format!("{name}_link"));
        m.parents.push(parent);
        m.joint_kinds.push(JointKind::Revolute {
            axis: Unit::new_normalize(axis),
        });
        m.parent_from_joint.push(placement);
        m.inertias.push(inertia);
        m.joint_names.push(name.into());
        m.limits.push(JointLimits {
            lower,
            upper,
            velocity: 10.0,
            effort: 100.0,
        });
        let body = m.parents.len() - 1;
        m.frames.push(Frame {
            name: format!("{name}_link"),
            body,
            body_from_frame: Iso3::identity(),
        });
        body
    }

    pub fn prismatic(&mut self, name: &str, parent: usize, placement: Iso3, axis: Vec3) -> usize {
        let body = self.revolute(name, parent, placement, axis, -0.5, 0.5, box_inertia(1.0));
        self.model.joint_kinds[body] = JointKind::Prismatic {
            axis: Unit::new_normalize(axis),
        };
        body
    }

    pub fn frame(&mut self, name: &str, body: usize, body_from_frame: Iso3) -> usize {
        self.model.frames.push(Frame {
            name: name.into(),
            body,
            body_from_frame,
        });
        self.model.frames.len() - 1
    }
}

pub fn at(x: f64, y: f64, z: f64) -> Iso3 {
    Iso3::from_parts(Translation3::new(x, y, z), Quat::identity())
}

pub fn at_rot(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Iso3 {
    Iso3::from_parts(
        Translation3::new(x, y, z),
        Quat::from_euler_angles(roll, pitch, yaw),
    )
}

/// A body of mass `m` with an off-centre CoM and a full (non-diagonal) inertia.
pub fn box_inertia(m: f64) -> Inertia {
    let d = Mat3::new(
        0.02, 0.001, -0.002, 0.001, 0.03, 0.0015, -0.002, 0.0015, 0.025,
    );
    Inertia {
        mass: m,
        com: Vec3::new(0.01, -0.02, -0.05),
        inertia: d * m,
    }
}

/// Leg joint indices (into `joint_names`) and sole frame index of [`humanoid`].
pub struct HumanoidLegs {
    pub left: [usize; 6],
    pub right: [usize; 6],
    pub left_sole: usize,
    pub right_sole: usize,
}

/// A TALOS-sized humanoid: six-joint legs (hip yaw, roll, pitch intersecting; knee; ankle
/// pitch and roll intersecting), a two-joint trunk with a prismatic test joint, two
/// four-joint arms with tilted joint frames, a head.
pub fn humanoid() -> (Model, HumanoidLegs) {
    let mut b = Builder::new("testbot", box_inertia(15.0));
    let pi = std::f64::consts::PI;
    let mut legs = HumanoidLegs {
        left: [0; 6],
        right: [0; 6],
        left_sole: 0,
        right_sole: 0,
    };
    for (side, sign) in [("l", 1.0), ("r", -1.0)] {
        let j0 = b.revolute(
            &format!("{side}_hip_yaw"),
            1,
            at(-0.02, 0.085 * sign, -0.27),
            Vec3::z(),
            -0.6,
            0.6,
            box_inertia(1.5),
        );
        let j1 = b.revolute(
            &format!("{side}_hip_roll"),
            j0,
            at(0.0, 0.0, 0.0),
            Vec3::x(),
            -0.5,
            0.5,
            box_inertia(2.0),
        );
        let j2 = b.revolute(
            &format!("{side}_hip_pitch"),
            j1,
            at(0.0, 0.0, 0.0),
            Vec3::y(),
            -2.0,
            0.7,
            box_inertia(5.0),
        );
        let j3 = b.revolute(
            &format!("{side}_knee"),
            j2,
            at(0.0, 0.01 * sign, -0.38),
            Vec3::y(),
            0.0,
            2.6,
            box_inertia(3.0),
        );
        let j4 = b.revolute(
            &format!("{side}_ankle_pitch"),
            j3,
            at(0.0, 0.0, -0.325),
            Vec3::y(),
            -1.2,
            0.7,
            box_inertia(1.0),
        );
        let j5 = b.revolute(
            &format!("{side}_ankle_roll"),
            j4,
            at(0.0, 0.0, 0.0),
            Vec3::x(),
            -0.5,
            0.5,
            box_inertia(1.2),
        );
        let sole = b.frame(&format!("{side}_sole"), j5, at(0.02, 0.0, -0.107));
        let joints = [j0 - 2, j1 - 2, j2 - 2, j3 - 2, j4 - 2, j5 - 2];
        if side == "l" {
            legs.left = joints;
            legs.left_sole = sole;
        } else {
            legs.right = joints;
            legs.right_sole = sole;
        }
    }
    let t1 = b.revolute(
        "torso_yaw",
        1,
        at(0.0, 0.0, 0.07),
        Vec3::z(),
        -1.3,
        1.3,
        box_inertia(3.0),
    );
    let t2 = b.revolute(
        "torso_pitch",
        t1,
        at(0.0, 0.0, 0.0),
        Vec3::y(),
        -0.3,
        0.8,
        box_inertia(16.0),
    );
    let _slide = b.prismatic(
        "test_slide",
        t2,
        at(0.1, 0.0, 0.3),
        Vec3::new(1.0, 0.5, 0.2),
    );
    for (side, sign) in [("l", 1.0), ("r", -1.0)] {
        let a1 = b.revolute(
            &format!("{side}_shoulder_yaw"),
            t2,
            at_rot(0.0, 0.28 * sign, 0.23, 0.2 * sign, 0.0, 0.0),
            Vec3::z(),
            -1.5,
            1.5,
            box_inertia(1.5),
        );
        let a2 = b.revolute(
            &format!("{side}_shoulder_roll"),
            a1,
            at_rot(0.005, 0.13 * sign, 0.05, 0.0, 0.3, 0.1),
            Vec3::new(1.0, 0.1, 0.0),
            -2.8,
            2.8,
            box_inertia(1.8),
        );
        let a3 = b.revolute(
            &format!("{side}_elbow"),
            a2,
            at_rot(0.02, 0.0, -0.27, 0.0, 0.0, pi / 2.0),
            Vec3::y(),
            -2.3,
            0.0,
            box_inertia(1.3),
        );
        let a4 = b.revolute(
            &format!("{side}_wrist"),
            a3,
            at(-0.02, 0.0, -0.26),
            Vec3::z(),
            -2.5,
            2.5,
            box_inertia(0.8),
        );
        b.frame(
            &format!("{side}_hand"),
            a4,
            at_rot(0.0, 0.02, -0.12, 0.1, 0.2, 0.3),
        );
    }
    let h1 = b.revolute(
        "head_pitch",
        t2,
        at(0.0, 0.0, 0.31),
        Vec3::y(),
        -0.26,
        0.78,
        box_inertia(1.0),
    );
    b.revolute(
        "head_yaw",
        h1,
        at(0.0, 0.0, 0.0),
        Vec3::z(),
        -1.3,
        1.3,
        box_inertia(1.2),
    );
    (b.model, legs)
}

/// A random unit quaternion.
pub fn random_quat(rng: &mut Rng) -> Quat {
    let v: [f64; 4] = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
    Quat::from_quaternion(nalgebra::Quaternion::new(v[0], v[1], v[2], v[3]))
}

/// A random state: q within the limits, a random unit quaternion, v and a in [-2, 2].
pub fn random_state(model: &Model, rng: &mut Rng) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut q = vec![0.0; model.nq()];
    for x in &mut q[..3] {
        *x = rng.random_range(-1.0..1.0);
    }
    q[2] += 1.0;
    let quat = random_quat(rng);
    q[3..7].copy_from_slice(quat.coords.as_slice());
    for (j, lim) in model.limits.iter().enumerate() {
        q[7 + j] = rng.random_range(lim.lower..lim.upper);
    }
    let v = (0..model.nv())
        .map(|_| rng.random_range(-2.0..2.0))
        .collect();
    let a = (0..model.nv())
        .map(|_| rng.random_range(-2.0..2.0))
        .collect();
    (q, v, a)
}
