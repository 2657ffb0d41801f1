//! # gait-core
//!
//! A two-stage walking-pattern generator for humanoid robots, after Kryczka et al.,
//! "Hybrid gait pattern generator capable of rapid and dynamically consistent pattern
//! regeneration" (URAI 2013).
//!
//! 1. **Stage 1** ([`stage1`]) plans with the Linear Inverted Pendulum: footsteps and their
//!    timing from apex velocities and step lengths (orbital energy), lateral placement onto a
//!    limit cycle, a start from standing and a stop, and the preliminary references of feet,
//!    hands, waist and ZMP.
//! 2. **Stage 2** ([`preview`], filter) is Kajita's ZMP preview control with the multibody
//!    ZMP of the whole robot ([`multibody`]) in the loop.
//! 3. **Regeneration** ([`regen`], [`generator::Generator::regenerate_into`]): a new command
//!    from a connection point in a single support of an existing pattern, joined to it
//!    seamlessly (paper section 5). [`scenario`] reads walks and regenerations from TOML.
//! 4. **Online use** ([`walker`]): a [`walker::Walker`] holds the pattern being executed and
//!    regenerates it whenever the command (a per-step walk or a [`command::VelocityCommand`])
//!    changes.
//!
//! ## Units and frames
//! SI units and radians everywhere. The world frame has `z` up, `x` the walking direction and
//! `y` to the left; the ground is the plane `z = 0`. Transforms are named `a_from_b`.
//!
//! ## Limitations
//! See the module docs (for regeneration, [`regen`]); URDF fields not used by the generator
//! (transmissions, gazebo tags, dynamics damping/friction, mimic joints, visual materials) are
//! ignored.
#![deny(missing_docs)]

pub mod command;
pub mod error;
pub mod filter;
pub mod footprint;
pub mod generator;
pub mod io;
pub mod math;
pub mod multibody;
pub mod preview;
pub mod regen;
pub mod robot;
pub mod scenario;
pub mod side;
pub mod stage1;
#[cfg(test)]
mod test_support;
pub mod walker;

pub use error::{Error, SizeError};
pub use side::Side;

/// The README's Rust example, compiled by `cargo test` so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
