//! Robot descriptions and the URDF loader.

pub mod description;
mod error;
pub mod urdf;

pub use description::RobotDescription;
pub use error::ModelError;
