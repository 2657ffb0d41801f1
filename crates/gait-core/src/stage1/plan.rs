//! The planner: a validated configuration, and the driver that plans a command in the order
//! of the paper (sections 3.2 to 3.4): the sagittal chain ([`super::sagittal`], eqs. 4-7 and
//! 15), the timing ([`super::timing`]), the coronal chain ([`super::lateral`], eqs. 8-10), the
//! footsteps ([`super::feet`]) and the sampled references ([`super::references`], eq. 12).

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::config::Stage1Config;
use super::lipm::Lipm;
use super::origin::Origin;
use super::output::Stage1Plan;
use super::PlanError;
use crate::command::{Interval, WalkCommand};

/// Most samples a plan may have (a guard against absurd inputs, ~28 h at 10 ms).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Largest start/stop ZMP shift as a fraction of the sole length.
pub(super) const MAX_SHIFT_FRACTION: f64 = 0.4;

/// Smallest start/stop ZMP shift as a multiple of the pendulum's time constant `k` (s): the
/// shift, in metres, is at least `1e-3 k` so that the start from rest takes a finite time.
pub(super) const MIN_SHIFT_PER_TIME_CONSTANT: f64 = 1e-3;

/// Per-support scratch of the planner (support `s = 0 ..= n + 2`, see the [module
/// docs](super)): world positions (m), times (s), the lateral CoM state at the exchange.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct SupportScratch {
    /// `+1` for a left foot, `-1` for a right foot.
    pub(super) side: f64,
    /// Sole centre `x`.
    pub(super) x: f64,
    /// Sole centre `y`.
    pub(super) y: f64,
    /// Sagittal support point (ZMP) `x`.
    pub(super) pivot: f64,
    /// Single-support time.
    pub(super) t_ss: f64,
    /// Time of the exchange onto this support.
    pub(super) exchange: f64,
    /// Lateral CoM position at the exchange.
    pub(super) w: f64,
    /// Lateral CoM velocity at the exchange.
    pub(super) v: f64,
    /// The map from the plan's path coordinates (the walk unrolled along `x`, in which the
    /// fields above are) to the world while this foot supports: `world = R(yaw) p + shift`,
    /// with `yaw` the foot's heading (rad, [`super::heading`]).
    pub(super) yaw: f64,
    /// `yaw.sin_cos()`, set with `yaw` (the map is applied at every sample).
    pub(super) yaw_sin_cos: (f64, f64),
    /// The map's translation (m).
    pub(super) shift: [f64; 2],
    /// The sole centre in the world (m): the step from the previous support placed by
    /// [`crate::footprint::world_from_step`] of that support.
    pub(super) world: [f64; 2],
}

/// The stage-1 planner: a validated configuration. Immutable and `Sync`; one planner can fill
/// many plans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    config: Stage1Config,
    lipm: Lipm,
    /// Most samples a plan may have: [`MAX_SAMPLES`] unless lowered with
    /// [`Planner::with_max_samples`].
    max_samples: usize,
}

fn step_check(
    step: usize,
    name: &'static str,
    value: f64,
    range: Interval,
    note: &'static str,
) -> Result<(), PlanError> {
    if range.contains(value) {
        Ok(())
    } else {
        Err(PlanError::StepParameter {
            step,
            name,
            value,
            range,
            note,
        })
    }
}

/// `value` if finite, else a numerical failure of `what` at `step`.
pub(super) fn finite_or(value: f64, step: usize, what: &'static str) -> Result<f64, PlanError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlanError::Numerical { step, what })
    }
}

impl Planner {
    /// A planner for `config`, validated ([`Stage1Config::validate`]).
    pub fn new(config: Stage1Config) -> Result<Self, PlanError> {
        config.validate()?;
        Ok(Self {
            config,
            lipm: Lipm::new(config.com_height, config.gravity),
            max_samples: MAX_SAMPLES,
        })
    }

    /// The planner refusing plans of more than `max_samples` samples
    /// ([`PlanError::TooManySamples`]) before it samples them, so that a plan never grows past
    /// buffers sized for `max_samples` (the generator passes its capacity). At most
    /// [`MAX_SAMPLES`]; a larger value keeps that.
    #[must_use]
    pub fn with_max_samples(mut self, max_samples: usize) -> Self {
        self.max_samples = max_samples.min(MAX_SAMPLES);
        self
    }

    /// Most samples a plan may have ([`Planner::with_max_samples`]).
    pub fn max_samples(&self) -> usize {
        self.max_samples
    }

    /// The configuration.
    pub fn config(&self) -> &Stage1Config {
        &self.config
    }

    /// The pendulum.
    pub fn lipm(&self) -> &Lipm {
        &self.lipm
    }

    /// Plans `command` into a new plan (allocates it; see [`Planner::plan_into`]).
    pub fn plan(&self, command: &WalkCommand) -> Result<Stage1Plan, PlanError> {
        let mut plan = Stage1Plan::default();
        self.plan_into(command, &mut plan)?;
        Ok(plan)
    }

    /// Plans `command` into `plan`, reusing its buffers. On error `plan` holds partial results.
    pub fn plan_into(&self, command: &WalkCommand, plan: &mut Stage1Plan) -> Result<(), PlanError> {
        plan.clear();
        self.check_command(command)?;
        self.plan_steps(command, Origin::Standing, plan)?;
        self.check_swings(Origin::Standing, plan)?;
        self.sample::<fn(f64) -> (super::feet::FootState, super::feet::YawState)>(
            plan, 0, None, None,
        )
    }

    /// The checks of [`WalkCommand::validate`], then those that depend on the robot (the step
    /// limits) and on planning (no lateral target on the first two steps, see
    /// [`super::lateral`]).
    pub(crate) fn check_command(&self, command: &WalkCommand) -> Result<(), PlanError> {
        command.validate()?;
        let lim = &self.config.limits;
        for (j, s) in command.steps.iter().enumerate() {
            step_check(
                j,
                "length",
                s.length,
                Interval::new(-lim.max_stride, lim.max_stride),
                " (the robot's max_stride either way)",
            )?;
            step_check(
                j,
                "turn",
                s.turn,
                Interval::new(-lim.max_turn, lim.max_turn),
                " (the robot's max_turn either way: limits.max_turn, or twice its smaller hip-yaw limit)",
            )?;
            step_check(
                j,
                "width",
                s.width,
                Interval::new(lim.min_step_width, lim.max_step_width),
                " (the robot's min_step_width to max_step_width)",
            )?;
            match s.lateral_target {
                // 0 is the walking line, which the start aims at (the same as `None`).
                Some(value) if j < 2 && value != 0.0 => {
                    return Err(PlanError::LateralTargetTooEarly { step: j, value })
                }
                Some(y) => {
                    // The CoM stays between the feet, and the feet move at most
                    // max_step_width a step from the standing feet.
                    let reach =
                        0.5 * self.config.foot_separation + (j + 1) as f64 * lim.max_step_width;
                    step_check(
                        j,
                        "lateral_target",
                        y,
                        Interval::new(-reach, reach),
                        " (half the foot separation plus max_step_width per step so far)",
                    )?;
                }
                None => {}
            }
        }
        Ok(())
    }

    /// Everything but the sampling: the sagittal chain, the coronal chain, the duration, the
    /// sagittal pieces and the footsteps, from `origin`.
    pub(crate) fn plan_steps(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let n = command.steps.len();
        self.plan_sagittal(command, origin, plan)?;
        let rest = self.plan_coronal(command, origin, plan)?;
        self.set_duration(n, rest, plan)?;
        self.sagittal_pivots(n, origin, plan);
        self.headings(command, origin, plan);
        self.footsteps(command, origin, plan);
        self.check_soles_apart(command, plan)
    }
}
