//! The crate's error types.
//!
//! Each module owns the error of its own concern ([`crate::robot::ModelError`] for loading,
//! [`crate::stage1::PlanError`] for the LIPM planner, [`crate::multibody::IkError`] for inverse
//! kinematics, [`crate::preview::PreviewError`] for the preview controller). Errors that can be
//! raised on a hot path are `Copy`. [`Error`] gathers them for callers that do not care which
//! stage failed.

use thiserror::Error as ThisError;

/// A buffer or vector of the wrong length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ThisError)]
#[error("{name} has length {got}, expected {expected}")]
pub struct SizeError {
    /// What was passed (e.g. `"q"`).
    pub name: &'static str,
    /// The length required.
    pub expected: usize,
    /// The length received.
    pub got: usize,
}

impl SizeError {
    /// `Ok` when `got == expected`, else the error for `name`.
    #[inline]
    pub fn check(name: &'static str, expected: usize, got: usize) -> Result<(), SizeError> {
        if expected == got {
            Ok(())
        } else {
            Err(SizeError {
                name,
                expected,
                got,
            })
        }
    }
}

/// Any error of the crate.
#[derive(Debug, Clone, PartialEq, ThisError)]
#[non_exhaustive]
pub enum Error {
    /// Loading or validating a robot model failed.
    #[error(transparent)]
    Model(#[from] crate::robot::ModelError),
    /// The walking command cannot be planned.
    #[error(transparent)]
    Plan(#[from] crate::stage1::PlanError),
    /// Inverse kinematics failed.
    #[error(transparent)]
    Ik(#[from] crate::multibody::IkError),
    /// A multibody algorithm refused its input (state, index) or found no ZMP.
    #[error(transparent)]
    Multibody(#[from] crate::multibody::MultibodyError),
    /// A whole-body state from references failed.
    #[error(transparent)]
    State(#[from] crate::multibody::StateError),
    /// A whole-body trajectory failed at a sample.
    #[error(transparent)]
    Trajectory(#[from] crate::multibody::TrajectoryError),
    /// The preview controller was given invalid parameters.
    #[error(transparent)]
    Preview(#[from] crate::preview::PreviewError),
    /// A vector of the wrong length.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// A generator parameter, a command or a walk beyond the generator's limits.
    #[error(transparent)]
    Limit(#[from] crate::generator::LimitError),
    /// The dynamics filter failed.
    #[error(transparent)]
    Filter(#[from] crate::filter::FilterError),
    /// A regeneration is infeasible (connection, swing or the plan from the connection state).
    #[error(transparent)]
    Regen(#[from] crate::regen::RegenError),
    /// A scenario file could not be read or is invalid.
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
}
