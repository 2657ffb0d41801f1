//! Robot descriptions and the URDF loader.

pub mod description;

pub use description::RobotDescription;

use thiserror::Error;

/// Loading or validating a robot model failed. The message names the offending element.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A file could not be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
}
