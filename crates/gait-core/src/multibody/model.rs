//! The articulated-body model: the robot as loaded, immutable, as flat index-addressed arrays.
//!
//! Bodies are numbered so that a parent always comes before its children: body 0 is the world,
//! body 1 the floating base (a free-flyer joint to the world), and every further body is the
//! child of one actuated joint. Fixed joints are merged into their parent body: their links
//! survive as [`Frame`]s and their inertia is added to the parent's.
//!
//! ## State convention (Pinocchio's free-flyer)
//! `q = [base position in world (3), base orientation quaternion x y z w (4), joint angles]`,
//! `v = [base linear velocity (3), base angular velocity (3), joint velocities]`, the base
//! velocities both expressed in the base frame, `a = dv/dt`. Joints are in [`Model::joint_names`]
//! order: the depth-first order of the URDF tree, as Pinocchio numbers them.

use crate::math::{Iso3, Mat3, Vec3};
use nalgebra::Unit;

/// The kind of the joint that connects a body to its parent. A closed set, matched in loops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// Body 0: the world has no joint.
    World,
    /// Body 1: six degrees of freedom to the world (`nq` 7, `nv` 6).
    FreeFlyer,
    /// Rotation about a unit axis of the joint frame (URDF `revolute` and `continuous`).
    Revolute {
        /// The axis in the joint frame.
        axis: Unit<Vec3>,
    },
    /// Translation along a unit axis of the joint frame (URDF `prismatic`).
    Prismatic {
        /// The axis in the joint frame.
        axis: Unit<Vec3>,
    },
}

/// Mass properties of one body, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the body frame (m).
    pub com: Vec3,
    /// Rotational inertia about the centre of mass, in body axes (kg m^2).
    pub inertia: Mat3,
}

impl Inertia {
    /// No mass.
    pub fn zero() -> Self {
        Inertia {
            mass: 0.0,
            com: Vec3::zeros(),
            inertia: Mat3::zeros(),
        }
    }
}

/// Position, velocity and effort limits of one actuated joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (rad or m; `-inf` for a continuous joint).
    pub lower: f64,
    /// Highest position (rad or m; `+inf` for a continuous joint).
    pub upper: f64,
    /// Largest speed (rad/s or m/s).
    pub velocity: f64,
    /// Largest effort (N m or N).
    pub effort: f64,
}

/// A named frame fixed to a body: every URDF link (merged or not) has one.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The URDF link name.
    pub name: String,
    /// The body the frame is fixed to.
    pub body: usize,
    /// The frame's placement in the body frame.
    pub body_from_frame: Iso3,
}

/// The robot as loaded. Immutable after construction; one model may serve many `Data`.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Body (link) names; `body_names[0]` is `"world"`.
    pub body_names: Vec<String>,
    /// Parent of each body; `parents[0] == 0`, and `parents[i] < i`.
    pub parents: Vec<usize>,
    /// Joint of each body.
    pub joint_kinds: Vec<JointKind>,
    /// Placement of each body's joint frame in its parent's body frame (at zero joint value the
    /// body frame is the joint frame).
    pub parent_from_joint: Vec<Iso3>,
    /// Mass properties of each body, fixed children merged in.
    pub inertias: Vec<Inertia>,
    /// Names of the actuated joints, in `q[7..]` / `v[6..]` order (body `i >= 2` carries joint
    /// `i - 2`).
    pub joint_names: Vec<String>,
    /// Limits of the actuated joints, same order.
    pub limits: Vec<JointLimits>,
    /// Named frames.
    pub frames: Vec<Frame>,
    /// Gravity in the world frame (m/s^2), `[0, 0, -9.81]` by default.
    pub gravity: Vec3,
}

impl Model {
    /// Number of bodies, the world included.
    pub fn nbodies(&self) -> usize {
        self.parents.len()
    }

    /// Number of actuated joints.
    pub fn njoints(&self) -> usize {
        self.joint_names.len()
    }

    /// Length of the configuration vector `q` (7 for the base plus one per joint).
    pub fn nq(&self) -> usize {
        7 + self.njoints()
    }

    /// Length of the velocity vector `v` (6 for the base plus one per joint).
    pub fn nv(&self) -> usize {
        6 + self.njoints()
    }

    /// Total mass (kg).
    pub fn mass(&self) -> f64 {
        self.inertias.iter().map(|i| i.mass).sum()
    }

    /// Index of the frame called `name`.
    pub fn frame_index(&self, name: &str) -> Option<usize> {
        self.frames.iter().position(|f| f.name == name)
    }

    /// Index (into `q[7..]`) of the joint called `name`.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_names.iter().position(|n| n == name)
    }
}
