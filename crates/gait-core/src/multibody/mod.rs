//! The articulated-body model: kinematics, centroidal quantities, the multibody ZMP and leg IK.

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
