//! Kajita's ZMP preview control (Kajita et al. 2003, ICRA).

use thiserror::Error;

/// Invalid preview-control parameters.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum PreviewError {
    /// A parameter is out of its range.
    #[error("{name} = {value} is invalid: {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}
