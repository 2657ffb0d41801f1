//! Shared helpers of the criterion benches (seeded inputs).

pub mod convergence;
pub mod multibody;

use gait_core::stage1::{Side, StepCommand, WalkCommand};

/// The sudden stop's command (`scenarios/sudden_stop.toml`, paper 6.2) with its first swing
/// `side`: the step in progress lengthened to 0.20 m with its apex a turn-around 2 cm short of
/// the foot, then three steps back at -0.082 m/s (the planner adds the capture and closing
/// steps).
pub fn sudden_stop_command(side: Side) -> WalkCommand {
    let mut steps = vec![StepCommand::new(-0.15, 0.19, -0.082); 4];
    steps[0] = StepCommand::new(0.20, 0.19, 0.0).with_apex_offset(-0.02);
    WalkCommand {
        first_swing: side,
        steps,
    }
}
