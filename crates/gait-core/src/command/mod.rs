//! Commands: what the robot is asked to do, before any planning.
//!
//! A [`Command`] is what the generator, the scenario loader and the bindings take: a
//! [`WalkCommand`] (a list of per-step values) or a [`VelocityCommand`] (a joystick's
//! velocity, expanded into steps by [`VelocityCommand::expand_into`] with the robot's
//! limits, [`velocity`]) or a [`GoalCommand`] (a world pose to stop at, [`goal`]). What the generator changes of a command to make it feasible is
//! reported as [`Adjustment`]s ([`adjustment`]).
//!
//! [`StepCommand`] is the one definition of a step: the scenario loader deserializes it, the
//! binding converts to and from it, and [`StepCommand::validate`] is the one check of its
//! values that needs no robot (finite numbers, a turn within a quarter turn, a length and an
//! apex velocity that agree on the direction of travel). The planner adds the checks that
//! depend on the robot's step and turn limits ([`crate::stage1::Planner`]).
//!
//! # Frames and signs
//! A step is given in the frame of the previous support foot (the foot the robot stands on
//! while this one swings): `length` along that foot's heading (negative: backward), `width`
//! across it, `turn` the yaw of the placed foot relative to it (counter-clockwise seen from
//! above, rad). The sign of `apex_velocity` is the direction the CoM travels along that
//! heading when it passes over the placed foot; it must agree with the sign of `length`:
//! a forward step (`length > 0`) has `apex_velocity >= 0`, a backward step (`length < 0`)
//! `apex_velocity <= 0`, and a step in place (`length = 0`) either. A turn-around step
//! (`apex_velocity = 0`) arrives from the side opposite to its `apex_offset`, which must then
//! agree with `length` the same way. A contradiction is [`CommandError::Contradiction`],
//! naming both fields.

pub mod adjustment;
pub mod goal;
pub mod velocity;

use serde::{Deserialize, Serialize};
use std::fmt;
use thiserror::Error;

pub use crate::side::Side;
pub use adjustment::{Adjustment, AdjustmentReason};
pub use goal::GoalCommand;
pub use velocity::VelocityCommand;

/// Most steps a walking command may have (command steps, without the capture and closing
/// steps the planner appends). At about 1 s a step this is almost three hours of walking; the
/// bound is checked before anything is allocated for the steps (scenario files, the binding's
/// `WalkCommand.uniform`), so that an absurd count is an error and never an allocation failure.
pub const MAX_STEPS: usize = 10_000;

/// An interval of admissible values, shown in messages as `a number in [min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Smallest admissible value (`-inf` for none).
    pub min: f64,
    /// Largest admissible value (`inf` for none).
    pub max: f64,
}

impl Interval {
    /// Any finite number.
    pub const FINITE: Interval = Interval {
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
    };

    /// `[min, max]`.
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// Whether `value` is finite and inside the interval (a NaN never is).
    pub fn contains(&self, value: f64) -> bool {
        value.is_finite() && value >= self.min && value <= self.max
    }
}

impl Default for Interval {
    /// [`Interval::FINITE`].
    fn default() -> Self {
        Interval::FINITE
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.min.is_finite(), self.max.is_finite()) {
            (false, false) => write!(f, "a finite number"),
            (true, false) => write!(f, "a number in [{}, inf)", self.min),
            (false, true) => write!(f, "a number in (-inf, {}]", self.max),
            (true, true) => write!(f, "a number in [{}, {}]", self.min, self.max),
        }
    }
}

/// A command's values are invalid whatever the robot. `Copy`: no allocation.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum CommandError {
    /// The command has no steps.
    #[error("the walking command has no steps")]
    NoSteps,
    /// The command has more steps than [`MAX_STEPS`].
    #[error("the walking command has {steps} steps, outside the admissible range [1, {max}]")]
    TooManySteps {
        /// The steps asked for.
        steps: usize,
        /// [`MAX_STEPS`].
        max: usize,
    },
    /// A field of a step is not finite or out of its range.
    #[error("step {step}: {name} = {value} is invalid: expected {range}")]
    Step {
        /// The step index.
        step: usize,
        /// The field (the keyword of [`StepCommand`]).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is admissible.
        range: Interval,
    },
    /// A field of a velocity command is not finite or out of its range.
    #[error("velocity command: {name} = {value} is invalid: expected {range}{note}")]
    Velocity {
        /// The field (the keyword of [`VelocityCommand`]).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is admissible.
        range: Interval,
        /// Why, or what else to do (empty or starting with `" "`).
        note: &'static str,
    },
    /// A field of a goal command is not finite or out of its range.
    #[error("goal command: {name} = {value} is invalid: expected {range}{note}")]
    Goal {
        /// The field (the keyword of [`GoalCommand`]).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What is admissible.
        range: Interval,
        /// Why, or what else to do (empty or starting with `" "`).
        note: &'static str,
    },
    /// Two fields of a step contradict each other (the direction of travel of `length` and
    /// of `apex_velocity`, see the [module docs](self)).
    #[error("step {step}: {name} = {value} and {other} = {other_value} contradict: {rule}")]
    Contradiction {
        /// The step index.
        step: usize,
        /// The first field.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The field it contradicts.
        other: &'static str,
        /// Its value.
        other_value: f64,
        /// The rule, in words.
        rule: &'static str,
    },
}

/// Largest `|turn|` of one step whatever the robot (rad): a quarter turn. A robot's own
/// limits ([`crate::robot::RobotDescription`]'s `limits.max_turn`) are usually tighter.
pub const MAX_TURN: f64 = std::f64::consts::FRAC_PI_2;

/// One step: the swing that places a foot, and the CoM apex over that foot, in the frame of
/// the previous support foot (see the [module docs](self) for the signs).
///
/// Construct with [`StepCommand::new`] and the `with_` methods (or `Default`, the paper's
/// regular step); the fields stay public for reading and changing, and new fields (a yaw)
/// join with a default, so code outside this module does not change when they do. In a
/// scenario file a step is a table with these keys; `length`, `width` and `apex_velocity` are
/// required, unknown keys are refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct StepCommand {
    /// Signed distance from the previous foot to this one along the previous foot's heading
    /// (m; negative walks backward). Its sign agrees with `apex_velocity`'s (module docs).
    pub length: f64,
    /// Signed CoM velocity along the heading at the apex over this foot (m/s; negative walks
    /// backward). Zero makes a turn-around step: the CoM stops at `apex_offset` and comes back.
    pub apex_velocity: f64,
    /// Position of the apex along the heading relative to the foot (m). With a non-zero apex velocity
    /// the ZMP (the pendulum's support point) is moved by this offset inside the sole; with a
    /// zero apex velocity the ZMP stays at the sole centre and the CoM turns around here.
    /// Default 0.
    #[serde(default = "default_apex_offset")]
    pub apex_offset: f64,
    /// Lateral distance from the previous foot, across its heading (m).
    pub width: f64,
    /// Yaw of this foot relative to the previous support foot (rad, counter-clockwise seen
    /// from above; default 0), in `[-MAX_TURN, MAX_TURN]` here and within the robot's
    /// `max_turn` in the planner. The heading of the walk turns with the feet.
    #[serde(default)]
    pub turn: f64,
    /// World `y` of the CoM at the exchange onto this foot (m); `None` (the default) is the
    /// walking line `y = 0`. Each lateral placement aims two steps ahead and is re-planned at
    /// the next exchange, so a target is reached exactly when the next step keeps it (a
    /// change is best ramped over steps), and the first two steps of a walk follow the walking
    /// line: a target there other than `None` or 0 is refused
    /// ([`crate::stage1::PlanError::LateralTargetTooEarly`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_target: Option<f64>,
}

fn default_apex_offset() -> f64 {
    StepCommand::default().apex_offset
}

impl Default for StepCommand {
    /// The paper's regular step: 0.15 m long, 0.19 m wide, apex at 0.082 m/s over the foot,
    /// on the walking line.
    fn default() -> Self {
        Self {
            length: 0.15,
            apex_velocity: 0.082,
            apex_offset: 0.0,
            width: 0.19,
            turn: 0.0,
            lateral_target: None,
        }
    }
}

impl StepCommand {
    /// The keys a step table of a scenario file must give (the others have defaults).
    pub const REQUIRED: [&'static str; 3] = ["length", "width", "apex_velocity"];

    /// A step of `length` (m) and `width` (m) with the apex over the foot at `apex_velocity`
    /// (m/s); the other fields take their defaults.
    pub fn new(length: f64, width: f64, apex_velocity: f64) -> Self {
        Self {
            length,
            apex_velocity,
            width,
            ..Self::default()
        }
    }

    /// The same step with its apex `apex_offset` (m) from the foot.
    #[must_use]
    pub fn with_apex_offset(self, apex_offset: f64) -> Self {
        Self {
            apex_offset,
            ..self
        }
    }

    /// The same step turning the placed foot by `turn` (rad) relative to the previous foot.
    #[must_use]
    pub fn with_turn(self, turn: f64) -> Self {
        Self { turn, ..self }
    }

    /// The same step with a lateral target (world `y` of the CoM at the exchange, m; `None`
    /// for the walking line).
    #[must_use]
    pub fn with_lateral_target(self, lateral_target: impl Into<Option<f64>>) -> Self {
        Self {
            lateral_target: lateral_target.into(),
            ..self
        }
    }

    /// The direction of travel (`+1`, `-1`) of the CoM as it arrives over this foot, `0` for
    /// none (a zero apex velocity and offset, refused by the planner).
    pub fn entry_direction(&self) -> f64 {
        if self.apex_velocity != 0.0 {
            self.apex_velocity.signum()
        } else if self.apex_offset != 0.0 {
            -self.apex_offset.signum()
        } else {
            0.0
        }
    }

    /// Checks the values that are wrong whatever the robot: every field finite, the turn
    /// within [`MAX_TURN`], the length's sign agreeing with the direction of travel (module
    /// docs). `step` is the step's index, for the error.
    pub fn validate(&self, step: usize) -> Result<(), CommandError> {
        let fields = [
            ("length", self.length, Interval::FINITE),
            ("turn", self.turn, Interval::new(-MAX_TURN, MAX_TURN)),
            ("apex_velocity", self.apex_velocity, Interval::FINITE),
            ("apex_offset", self.apex_offset, Interval::FINITE),
            ("width", self.width, Interval::FINITE),
            (
                "lateral_target",
                self.lateral_target.unwrap_or(0.0),
                Interval::FINITE,
            ),
        ];
        for (name, value, range) in fields {
            if !range.contains(value) {
                return Err(CommandError::Step {
                    step,
                    name,
                    value,
                    range,
                });
            }
        }
        let dir = self.entry_direction();
        if self.length != 0.0 && dir != 0.0 && dir != self.length.signum() {
            let (other, other_value) = if self.apex_velocity != 0.0 {
                ("apex_velocity", self.apex_velocity)
            } else {
                ("apex_offset", self.apex_offset)
            };
            return Err(CommandError::Contradiction {
                step,
                name: "length",
                value: self.length,
                other,
                other_value,
                rule: "a forward step (length > 0) needs apex_velocity >= 0, a backward step \
                       (length < 0) apex_velocity <= 0 (a turn-around step, apex_velocity = 0, \
                       an apex_offset of the opposite sign to length)",
            });
        }
        Ok(())
    }
}

/// Checks a step count against [`MAX_STEPS`] (at least one step, at most `MAX_STEPS`), before
/// anything is allocated for it.
pub fn check_step_count(steps: usize) -> Result<(), CommandError> {
    match steps {
        0 => Err(CommandError::NoSteps),
        n if n > MAX_STEPS => Err(CommandError::TooManySteps {
            steps: n,
            max: MAX_STEPS,
        }),
        _ => Ok(()),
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
    /// `steps` identical steps on the walking line, right foot first. Allocates `steps` steps:
    /// check a count that comes from a user with [`check_step_count`] first.
    pub fn uniform(steps: usize, step_length: f64, step_width: f64, apex_velocity: f64) -> Self {
        Self {
            first_swing: Side::Right,
            steps: vec![StepCommand::new(step_length, step_width, apex_velocity); steps],
        }
    }

    /// Checks the step count ([`check_step_count`]) and every step ([`StepCommand::validate`]).
    pub fn validate(&self) -> Result<(), CommandError> {
        check_step_count(self.steps.len())?;
        for (j, s) in self.steps.iter().enumerate() {
            s.validate(j)?;
        }
        Ok(())
    }
}

/// Everything the generator can be asked to do.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Command {
    /// A walk given step by step.
    Walk(WalkCommand),
    /// A walking velocity for [`VelocityCommand::steps`] steps, then a stop; the foot that
    /// swings first.
    Velocity(VelocityCommand, Side),
    /// A world pose to stop at ([`GoalCommand`], [`goal`]); the foot that swings first.
    Goal(GoalCommand, Side),
}

impl Command {
    /// The steps of a walk given step by step; `None` for a command the generator expands.
    pub fn walk(&self) -> Option<&WalkCommand> {
        match self {
            Command::Walk(walk) => Some(walk),
            Command::Velocity(..) | Command::Goal(..) => None,
        }
    }

    /// Checks the command's values that are wrong whatever the robot
    /// ([`WalkCommand::validate`], [`VelocityCommand::validate`], [`GoalCommand::validate`]).
    pub fn validate(&self) -> Result<(), CommandError> {
        match self {
            Command::Walk(walk) => walk.validate(),
            Command::Velocity(v, _) => v.validate(),
            Command::Goal(g, _) => g.validate(),
        }
    }

    /// Steps of the walk the command asks for (a velocity command's horizon; 0 for a goal,
    /// whose steps are known once the generator has planned them).
    pub fn steps(&self) -> usize {
        match self {
            Command::Walk(walk) => walk.steps.len(),
            Command::Velocity(v, _) => v.steps,
            Command::Goal(..) => 0,
        }
    }

    /// The foot that swings first.
    pub fn first_swing(&self) -> Side {
        match self {
            Command::Walk(walk) => walk.first_swing,
            Command::Velocity(_, side) | Command::Goal(_, side) => *side,
        }
    }
}

impl From<WalkCommand> for Command {
    fn from(walk: WalkCommand) -> Self {
        Command::Walk(walk)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builders_keep_the_other_fields() {
        let s = StepCommand::new(-0.2, 0.18, -0.05)
            .with_apex_offset(0.01)
            .with_lateral_target(0.02);
        assert_eq!(
            (s.length, s.width, s.apex_velocity, s.apex_offset),
            (-0.2, 0.18, -0.05, 0.01)
        );
        assert_eq!(s.lateral_target, Some(0.02));
        assert_eq!(s.with_lateral_target(None).lateral_target, None);
    }

    #[test]
    fn validation_names_the_field_value_and_range() {
        let e = StepCommand::new(-0.15, 0.19, 0.1).validate(3).unwrap_err();
        assert!(
            e.to_string().starts_with(
                "step 3: length = -0.15 and apex_velocity = 0.1 contradict: a forward step"
            ),
            "{e}"
        );
        // Backward with a backward apex, a step in place either way, a turn-around arriving
        // from behind the foot.
        assert!(StepCommand::new(-0.15, 0.19, -0.1).validate(0).is_ok());
        assert!(StepCommand::new(0.0, 0.19, -0.1).validate(0).is_ok());
        assert!(StepCommand::new(0.2, 0.19, 0.0)
            .with_apex_offset(-0.02)
            .validate(0)
            .is_ok());
        let e = StepCommand::new(0.2, 0.19, 0.0)
            .with_apex_offset(0.02)
            .validate(1)
            .unwrap_err();
        assert!(matches!(
            e,
            CommandError::Contradiction {
                step: 1,
                other: "apex_offset",
                ..
            }
        ));
        for turn in [f64::NAN, f64::INFINITY, 1.6, -1.6] {
            let e = StepCommand::default()
                .with_turn(turn)
                .validate(2)
                .unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("step 2: turn = {turn} is invalid: expected a number in [-1.5707963267948966, 1.5707963267948966]")
            );
        }
        assert!(StepCommand::default()
            .with_turn(-MAX_TURN)
            .validate(0)
            .is_ok());
        let e = StepCommand::default()
            .with_lateral_target(f64::NAN)
            .validate(0)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "step 0: lateral_target = NaN is invalid: expected a finite number"
        );
        assert_eq!(check_step_count(0), Err(CommandError::NoSteps));
        assert!(check_step_count(MAX_STEPS).is_ok());
        assert_eq!(
            check_step_count(MAX_STEPS + 1).unwrap_err().to_string(),
            "the walking command has 10001 steps, outside the admissible range [1, 10000]"
        );
    }
}
