//! The articulated-body model: kinematics, centroidal quantities, the multibody ZMP and leg IK.
//!
//! The split follows Pinocchio: a [`Model`] is the robot (immutable), a [`Data`] holds every
//! buffer the algorithms write (sized once by [`Data::new`], never resized), and the
//! algorithms are free functions `f(&model, &mut data, inputs) -> Result<&Output, _>`:
//!
//! | function | computes |
//! |---|---|
//! | [`forward_kinematics`] | world placement of every body |
//! | [`forward_kinematics_motion`] | placements, spatial velocities and accelerations |
//! | [`frame_placements`], [`frame_placement`] | world placement of named frames |
//! | [`center_of_mass`] | CoM position, velocity, acceleration |
//! | [`centroidal_momentum`], [`centroidal_momentum_rate`] | momentum about the CoM and its rate |
//! | [`multibody_zmp`] | the ZMP on the ground plane `z = 0` from the total contact wrench |
//! | [`inverse_dynamics()`] | joint torques and sole wrenches of a state in contact (RNEA) |
//! | [`ReducedModel::new`] | a model with joints locked and their bodies merged |
//!
//! [`LegChain`] solves the six-joint leg inverse kinematics and [`WholeBody`] turns waist and
//! sole references into a consistent `(q, v, a)` and its ZMP, sample by sample.
//!
//! ## Conventions
//! State as in Pinocchio's free-flyer (see [`model`]): `q = [base position, quaternion x y z w,
//! joints]`, `v = [base linear, base angular velocity (both in the base frame), joint rates]`,
//! `a = dv/dt`. Spatial velocities and accelerations of bodies ([`Motion`]) are expressed in
//! the body frame at the body origin, linear part first (Pinocchio's `LOCAL` convention;
//! Featherstone, RBDA ch. 2, with the halves swapped). The base quaternion must have unit norm
//! within [`QUATERNION_TOLERANCE`]; within it the algorithms normalise it, beyond it they
//! refuse.
//!
//! ## Limitations
//! Revolute and prismatic joints only (besides the free-flyer). Contacts are not modelled: the
//! ZMP is that of the total external wrench needed to produce the given motion, assumed to act
//! on the ground plane `z = 0`; [`inverse_dynamics()`] splits that wrench between the two soles
//! by a rule ([`contact`]), not by a contact model.

pub mod centroidal;
pub mod contact;
pub mod data;
pub mod ik;
pub mod inverse_dynamics;
pub mod kinematics;
mod leg_dynamics;
pub(crate) mod leg_torques;
pub mod model;
pub mod reduced;
pub mod whole_body;

pub use centroidal::{
    center_of_mass, centroidal_momentum, centroidal_momentum_rate, multibody_zmp,
    zmp_from_momentum_rate, Centroidal, Com, Momentum, Zmp,
};
pub use contact::{
    cop_margin, split_contact_wrench, ContactWrenches, FootWrench, Soles, Support, Wrench,
};
pub use data::Data;
pub use ik::{IkError, JointName, LegChain, Side};
pub use inverse_dynamics::{inverse_dynamics, InverseDynamics};
pub use kinematics::{
    forward_kinematics, forward_kinematics_motion, frame_placement, frame_placements, BodyMotions,
    Motion,
};
pub use model::{Frame, Inertia, JointKind, JointLimits, Model};
pub use reduced::ReducedModel;
pub use whole_body::{
    whole_body_state, whole_body_trajectory, BodyReference, StateError, TrajectoryError, WholeBody,
    WholeBodyData, WholeBodyReference, WholeBodyState,
};

use crate::SizeError;
use thiserror::Error;

/// A rigid transform stored with a rotation matrix: the form the recursions compose fastest.
/// Convert with [`Pose3::from`]`(iso)` / `nalgebra::convert` to the quaternion form
/// [`crate::math::Iso3`].
pub type Pose3 = nalgebra::IsometryMatrix3<f64>;

/// How far from one the norm of the base quaternion may be. Within it the quaternion is
/// normalised; beyond it the state is refused with [`MultibodyError::QuaternionNorm`].
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// A multibody algorithm was given an invalid state or index.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum MultibodyError {
    /// A vector of the wrong length.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// An entry is NaN or infinite.
    #[error("{name}[{index}] is not finite")]
    NotFinite {
        /// Which vector (`"q"`, `"v"`, `"a"`).
        name: &'static str,
        /// The offending entry.
        index: usize,
    },
    /// Finite inputs so large that the result overflows `f64` (a NaN or infinite result); the
    /// error names the input entry of largest magnitude. Physical states are many orders of
    /// magnitude below: positions of kilometres, rates of thousands of rad/s.
    #[error(
        "{quantity} is not finite: the inputs are too large for f64 (the largest is \
         {name}[{index}] = {value:e}); positions, rates and accelerations of a physical state are \
         below about 1e6"
    )]
    Overflow {
        /// What overflowed (`"placements"`, `"momentum rate"`, `"ZMP"`, ...).
        quantity: &'static str,
        /// The input vector with the largest entry (`"q"`, `"v"`, `"a"`).
        name: &'static str,
        /// Its index.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The base quaternion `q[3..7]` is too far from unit norm.
    #[error("base quaternion q[3..7] has norm {norm}, expected 1 within 1e-6")]
    QuaternionNorm {
        /// Its norm.
        norm: f64,
    },
    /// The vertical contact force is not positive: the robot is falling (or pulled up), so the
    /// contact wrench has no ZMP on the ground.
    #[error("no ZMP: the vertical contact force is {fz} N, it must be positive")]
    NoZmp {
        /// The vertical component of the total contact force (N).
        fz: f64,
    },
    /// A frame index out of range.
    #[error("frame index {index} out of range: the model has {count} frames")]
    FrameIndex {
        /// The index given.
        index: usize,
        /// Number of frames.
        count: usize,
    },
}

/// [`MultibodyError::Overflow`] for `quantity`, naming the input entry of largest magnitude
/// (the quaternion `q[3..7]`, of norm one, is skipped).
#[cold]
pub(crate) fn overflow(
    quantity: &'static str,
    inputs: &[(&'static str, &[f64])],
) -> MultibodyError {
    let mut largest = ("q", 0, 0.0f64);
    for &(name, values) in inputs {
        for (index, &value) in values.iter().enumerate() {
            if name == "q" && (3..7).contains(&index) {
                continue;
            }
            if value.abs() > largest.2.abs() {
                largest = (name, index, value);
            }
        }
    }
    MultibodyError::Overflow {
        quantity,
        name: largest.0,
        index: largest.1,
        value: largest.2,
    }
}
