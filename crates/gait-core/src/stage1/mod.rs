//! Stage 1: the Linear Inverted Pendulum planner (paper sections 3.1 to 3.4).

use thiserror::Error;

/// The walking command cannot be planned.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A parameter is not finite.
    #[error("{name} is not finite")]
    NotFinite {
        /// The parameter.
        name: &'static str,
    },
}
