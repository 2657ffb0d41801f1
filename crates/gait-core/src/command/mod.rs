//! Commands: what the robot is asked to do, before any planning.
//!
//! A [`Command`] is what the generator, the scenario loader and the bindings take. Today it
//! has one kind, a [`WalkCommand`] (a list of per-step values); later kinds (a velocity, a goal
//! pose) join the enum and are expanded into steps by [`Command::walk`], the one place that
//! turns a command into the step list stage 1 plans.

use serde::{Deserialize, Serialize};

pub use crate::side::Side;

/// One step: the swing that places a foot, and the CoM apex over that foot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepCommand {
    /// Distance along `x` from the previous foot to this one (m, `>= 0`). The foot is placed in
    /// the direction the CoM travels (forward for positive apex velocities).
    pub length: f64,
    /// Signed CoM velocity along `x` at the apex over this foot (m/s; negative walks backward).
    /// Zero makes a turn-around step: the CoM stops at `apex_offset` and comes back.
    pub apex_velocity: f64,
    /// World-`x` position of the apex relative to the foot (m). With a non-zero apex velocity
    /// the ZMP (the pendulum's support point) is moved by this offset inside the sole; with a
    /// zero apex velocity the ZMP stays at the sole centre and the CoM turns around here.
    pub apex_offset: f64,
    /// Lateral distance from the previous foot (m).
    pub width: f64,
    /// World `y` of the CoM at the exchange onto this foot; `None` is the walking line `y = 0`.
    pub lateral_target: Option<f64>,
}

impl StepCommand {
    /// A step with no apex offset on the walking line.
    pub fn new(length: f64, width: f64, apex_velocity: f64) -> Self {
        Self {
            length,
            apex_velocity,
            apex_offset: 0.0,
            width,
            lateral_target: None,
        }
    }
}

/// A walk from standing to standing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WalkCommand {
    /// The foot that swings first (the other one carries the first single support).
    pub first_swing: Side,
    /// The steps, in order. The planner appends a capture and a closing step.
    pub steps: Vec<StepCommand>,
}

impl WalkCommand {
    /// `steps` identical steps on the walking line, right foot first.
    pub fn uniform(steps: usize, step_length: f64, step_width: f64, apex_velocity: f64) -> Self {
        Self {
            first_swing: Side::Right,
            steps: vec![StepCommand::new(step_length, step_width, apex_velocity); steps],
        }
    }
}

/// Everything the generator can be asked to do.
///
/// Expanded into the step list that stage 1 plans by [`Command::walk`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Command {
    /// A walk given step by step.
    Walk(WalkCommand),
}

impl Command {
    /// The steps stage 1 plans for this command.
    pub fn walk(&self) -> &WalkCommand {
        match self {
            Command::Walk(walk) => walk,
        }
    }
}

impl From<WalkCommand> for Command {
    fn from(walk: WalkCommand) -> Self {
        Command::Walk(walk)
    }
}
