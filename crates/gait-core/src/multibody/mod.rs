//! The articulated-body model: kinematics, centroidal quantities, the multibody ZMP and leg IK.

pub mod model;

pub use model::{Frame, Inertia, JointKind, JointLimits, Model};

use thiserror::Error;

/// Inverse kinematics failed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum IkError {
    /// The sole target is out of the leg's reach.
    #[error("leg cannot reach its target: {distance} m beyond reach")]
    Unreachable {
        /// How far the target lies beyond the reachable set (m).
        distance: f64,
    },
}
