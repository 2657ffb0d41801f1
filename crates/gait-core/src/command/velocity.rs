//! A velocity command: the walk a joystick asks for, expanded into steps whose timing follows
//! the LIPM.
//!
//! # The steady step
//! A walk at a steady speed repeats one symmetric step: the apex over each foot at speed
//! `v_a`, the next foot `L` ahead. Over a step the pendulum runs from the apex to the exchange
//! at `L / 2` and on to the next apex, so with `x(t) = v_a k sinh(t / k)` (eq. 2 from the apex,
//! `k = sqrt(z / g)`) the apex-to-apex time is `T = 2 k asinh(L / (2 k v_a))` and the mean
//! speed `L / T`. [`VelocityCommand::step_time`] fixes `T`; then a speed `vx` gives
//! `L = vx T` and `v_a = L / (2 k sinh(T / (2 k)))`. The paper's regular walk (0.15 m at
//! 0.082 m/s, 1.07 s a step on the bundled gaitbot) is this step for `vx = 0.14 m/s`,
//! `T = 1.07 s`.
//!
//! # From the command to the steps
//! Per step, in the previous support foot's frame ([`super::StepCommand`]):
//! * in a regeneration the first step is the step in progress: it keeps its length and apex
//!   velocity as planned (its pendulum is on its way; a longer or faster step there would move
//!   the exchange, and with it the lateral swing, past what the support foot can hold), and
//!   takes the new turn;
//! * the speed ramps from the speed walked at the start (0 from standing) towards `vx` by at
//!   most [`MAX_SPEED_CHANGE`] a step (the orbital energy changes smoothly from step to step,
//!   so that eq. (15)'s exchange stays between the CoM and the next apex), and down by the
//!   same ramp towards the end of the horizon, so that the capture step stops from a walk
//!   no faster than the regular one;
//! * `length = v T`, at most the robot's `max_stride`; a step shorter than [`CREEP`] (a
//!   pendulum needs a distance between its support points) is made that long, along the
//!   direction of travel (forward when only turning);
//! * `turn = yaw_rate T`, at most the robot's `max_turn`;
//! * `width` the robot's standing foot separation, the lateral placement the limit cycle's.
//!
//! Whatever is changed from the command is reported as an [`Adjustment`]. A change of the
//! direction of travel (forward to backward) is walked as a slow-down by the ramp, then a
//! turn-around step (a [`CREEP`] step with zero apex velocity, on which the CoM stops
//! [`TURN_AROUND_OFFSET`] short of the foot and comes back), then the ramp up the other way.
//!
//! Not done yet: `vy` (side stepping) is refused when non-zero; the lateral placement follows
//! the walking line.

use serde::{Deserialize, Serialize};

use super::{Adjustment, AdjustmentReason, CommandError, Interval, Side, StepCommand, WalkCommand};
use crate::stage1::StepLimits;

/// Largest change of the walking speed from one step to the next (m/s).
pub const MAX_SPEED_CHANGE: f64 = 0.1;

/// Shortest step a velocity command walks (m): the creep of stepping on the spot.
pub const CREEP: f64 = 0.02;

/// How far short of the foot the CoM turns around on a turn-around step (m).
pub const TURN_AROUND_OFFSET: f64 = 0.01;

/// Admissible `step_time` (s).
pub const STEP_TIME: Interval = Interval::new(0.5, 2.0);

/// Admissible `steps` (the horizon of a velocity command).
pub const HORIZON: (usize, usize) = (1, 64);

/// A walking velocity in the robot's heading frame.
///
/// Construct with [`VelocityCommand::new`] (or `Default`: standing still) and change the
/// fields or use the `with_` methods.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct VelocityCommand {
    /// Speed along the heading (m/s; negative walks backward). Default 0.
    #[serde(default)]
    pub vx: f64,
    /// Lateral speed (m/s, to the left). Default 0; side stepping is not planned yet, so a
    /// non-zero value is refused.
    #[serde(default)]
    pub vy: f64,
    /// Turning rate (rad/s, counter-clockwise seen from above). Default 0.
    #[serde(default)]
    pub yaw_rate: f64,
    /// Apex-to-apex time of a steady step (s), in [`STEP_TIME`]. Default 1.07, the paper's
    /// regular walk.
    #[serde(default = "default_step_time")]
    pub step_time: f64,
    /// Steps planned (the horizon): a generated pattern walks these and stops; the online
    /// walker re-plans before it reaches their end. In [`HORIZON`]. Default 6.
    #[serde(default = "default_steps")]
    pub steps: usize,
}

fn default_step_time() -> f64 {
    1.07
}

fn default_steps() -> usize {
    6
}

impl Default for VelocityCommand {
    /// Standing still, the regular walk's step time, a horizon of 6 steps.
    fn default() -> Self {
        Self {
            vx: 0.0,
            vy: 0.0,
            yaw_rate: 0.0,
            step_time: default_step_time(),
            steps: default_steps(),
        }
    }
}

/// What an expansion needs to know of the robot and of the walk it continues.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Expansion {
    /// The pendulum's time constant `sqrt(z / g)` (s).
    pub time_constant: f64,
    /// The robot's step limits.
    pub limits: StepLimits,
    /// The standing foot separation (m): the steps' width.
    pub foot_separation: f64,
    /// The foot that swings first.
    pub first_swing: Side,
    /// The mean speed walked at the start (m/s, signed; 0 from standing).
    pub start_speed: f64,
    /// In a regeneration, the step in progress as it was planned: its length (m) and apex
    /// velocity (m/s), which the first step keeps (module docs); `None` from standing.
    pub in_progress: Option<(f64, f64)>,
}

impl VelocityCommand {
    /// Walking at `vx` (m/s) and turning at `yaw_rate` (rad/s).
    pub fn new(vx: f64, yaw_rate: f64) -> Self {
        Self {
            vx,
            yaw_rate,
            ..Self::default()
        }
    }

    /// The same command with `steps` steps planned.
    #[must_use]
    pub fn with_steps(self, steps: usize) -> Self {
        Self { steps, ..self }
    }

    /// The same command with a steady step of `step_time` (s).
    #[must_use]
    pub fn with_step_time(self, step_time: f64) -> Self {
        Self { step_time, ..self }
    }

    /// Whether the command asks to stand still.
    pub fn is_stop(&self) -> bool {
        self.vx == 0.0 && self.vy == 0.0 && self.yaw_rate == 0.0
    }

    /// The values wrong whatever the robot: every field finite, `step_time` in [`STEP_TIME`],
    /// `steps` in [`HORIZON`], `vy` zero (not planned yet).
    pub fn validate(&self) -> Result<(), CommandError> {
        let fields = [
            ("vx", self.vx, Interval::FINITE, ""),
            (
                "vy",
                self.vy,
                Interval::new(0.0, 0.0),
                " (side stepping is not planned yet)",
            ),
            ("yaw_rate", self.yaw_rate, Interval::FINITE, ""),
            ("step_time", self.step_time, STEP_TIME, ""),
        ];
        for (name, value, range, note) in fields {
            if !range.contains(value) {
                return Err(CommandError::Velocity {
                    name,
                    value,
                    range,
                    note,
                });
            }
        }
        if !(HORIZON.0..=HORIZON.1).contains(&self.steps) {
            return Err(CommandError::Velocity {
                name: "steps",
                value: self.steps as f64,
                range: Interval::new(HORIZON.0 as f64, HORIZON.1 as f64),
                note: "",
            });
        }
        Ok(())
    }

    /// The largest speed the robot's limits admit at this step time (m/s): `max_stride / T`.
    pub fn max_speed(&self, limits: &StepLimits) -> f64 {
        limits.max_stride / self.step_time
    }

    /// The steady step of mean speed `speed` (m/s): its length `speed T` and apex velocity
    /// (module docs).
    pub fn steady_step(&self, time_constant: f64, speed: f64) -> (f64, f64) {
        let length = speed * self.step_time;
        let k = time_constant;
        (
            length,
            length / (2.0 * k * (self.step_time / (2.0 * k)).sinh()),
        )
    }

    /// Expands the command into `out` (its steps replaced; allocation-free once `out.steps`
    /// has room for [`VelocityCommand::steps`]), pushing what it changed onto `adjustments`.
    /// The command must have been validated ([`VelocityCommand::validate`]).
    pub fn expand_into(
        &self,
        at: &Expansion,
        out: &mut WalkCommand,
        adjustments: &mut Vec<Adjustment>,
    ) {
        out.first_swing = at.first_swing;
        out.steps.clear();
        let lim = &at.limits;
        let v_max = self.max_speed(lim);
        let mut target = self.vx;
        if target.abs() > v_max {
            let applied = target.signum() * v_max;
            adjustments.push(Adjustment::command(
                "vx",
                target,
                applied,
                AdjustmentReason::Limit("max_stride / step_time"),
            ));
            target = applied;
        }
        let mut turn = self.yaw_rate * self.step_time;
        if turn.abs() > lim.max_turn {
            let applied = turn.signum() * lim.max_turn;
            adjustments.push(Adjustment::command(
                "yaw_rate",
                self.yaw_rate,
                applied / self.step_time,
                AdjustmentReason::Limit("max_turn / step_time"),
            ));
            turn = applied;
        }
        let creep_speed = CREEP / self.step_time;
        let mut speed = at.start_speed;
        let mut creep_reported = false;
        // The direction of travel so far (0 standing).
        let mut travel = at.start_speed.signum() * f64::from(at.start_speed != 0.0);
        for j in 0..self.steps {
            // From standing the first step ramps up; in a regeneration it is the step in
            // progress, whose pendulum is already on its way: it keeps the speed walked.
            if j > 0 || at.start_speed == 0.0 {
                speed += (target - speed).clamp(-MAX_SPEED_CHANGE, MAX_SPEED_CHANGE);
            }
            // Slow enough to stop at the end of the horizon by the same ramp.
            let stop = MAX_SPEED_CHANGE * (self.steps - j) as f64;
            let mut walked = speed.clamp(-stop, stop);
            if walked.abs() < creep_speed {
                // Along the direction of travel so far; along the target from a standstill.
                let dir = if travel != 0.0 {
                    travel
                } else if target != 0.0 {
                    target.signum()
                } else {
                    1.0
                };
                walked = dir * creep_speed;
                if target.abs() < creep_speed && !creep_reported {
                    creep_reported = true;
                    adjustments.push(Adjustment::command(
                        "vx",
                        self.vx,
                        walked,
                        AdjustmentReason::Creep,
                    ));
                }
            }
            if travel != 0.0 && walked.signum() != travel {
                // The direction of travel reverses: a turn-around step, on which the CoM
                // stops short of the foot and comes back (module docs).
                out.steps.push(
                    StepCommand::new(travel * CREEP, at.foot_separation, 0.0)
                        .with_apex_offset(-travel * TURN_AROUND_OFFSET)
                        .with_turn(turn),
                );
                travel = walked.signum();
                speed = 0.0;
                continue;
            }
            travel = walked.signum();
            let (length, apex_velocity) = match (j, at.in_progress) {
                (0, Some(step)) => step,
                _ => self.steady_step(at.time_constant, walked),
            };
            out.steps
                .push(StepCommand::new(length, at.foot_separation, apex_velocity).with_turn(turn));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_regular_walk_is_a_steady_step() {
        // gaitbot: z = 0.7843525 m.
        let k = (0.784_352_514_455_133f64 / 9.81).sqrt();
        let c = VelocityCommand::new(0.15 / 1.07, 0.0);
        let (l, v) = c.steady_step(k, 0.15 / 1.07);
        assert!((l - 0.15).abs() < 1e-12);
        // The paper's 0.082 m/s to its two digits.
        assert!((v - 0.082).abs() < 5e-4, "{v}");
        // And back: T = 2 k asinh(L / (2 k v)).
        let t = 2.0 * k * (l / (2.0 * k * v)).asinh();
        assert!((t - 1.07).abs() < 1e-12);
    }

    #[test]
    fn expansion_ramps_clamps_and_reports() {
        let at = Expansion {
            time_constant: 0.28,
            limits: StepLimits::default(),
            foot_separation: 0.19,
            first_swing: Side::Left,
            start_speed: 0.0,
            in_progress: None,
        };
        let c = VelocityCommand::new(1.0, 2.0).with_steps(8);
        assert!(c.validate().is_ok());
        let mut out = WalkCommand::uniform(0, 0.0, 0.0, 0.0);
        let mut adj = Vec::new();
        c.expand_into(&at, &mut out, &mut adj);
        assert_eq!(out.steps.len(), 8);
        assert_eq!(out.first_swing, Side::Left);
        // 0.1 m/s more a step, up to max_stride / T, and down by as much to the end.
        let v_max = 0.4 / 1.07;
        for (j, s) in out.steps.iter().enumerate() {
            let v = (0.1 * (j + 1) as f64).min(v_max).min(0.1 * (8 - j) as f64);
            assert!((s.length - v * 1.07).abs() < 1e-12, "{j}: {}", s.length);
            assert!((s.turn - at.limits.max_turn).abs() < 1e-12);
        }
        assert_eq!(adj.len(), 2);
        assert_eq!(adj[0].field, "vx");
        assert!((adj[0].applied - v_max).abs() < 1e-12);
        assert_eq!(adj[1].field, "yaw_rate");
        // Turning on the spot creeps forward.
        let mut adj = Vec::new();
        VelocityCommand::new(0.0, 0.2).expand_into(&at, &mut out, &mut adj);
        assert!(out.steps.iter().all(|s| (s.length - CREEP).abs() < 1e-12));
        assert_eq!(adj.len(), 1);
        assert_eq!(adj[0].reason, AdjustmentReason::Creep);
        // Bad values name the field and the range.
        let e = VelocityCommand {
            vy: 0.1,
            ..VelocityCommand::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "velocity command: vy = 0.1 is invalid: expected a number in [0, 0] (side stepping is not planned yet)"
        );
        let e = VelocityCommand::new(f64::NAN, 0.0).validate().unwrap_err();
        assert!(e.to_string().contains("vx = NaN"), "{e}");
        let e = VelocityCommand::new(0.1, 0.0)
            .with_steps(0)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("steps = 0"), "{e}");
    }
}
