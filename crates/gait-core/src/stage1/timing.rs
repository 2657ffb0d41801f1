//! The timing of a plan: single-support times from the sagittal transitions, exchange times,
//! and the duration with its sample count.
//!
//! The single support on support `s` runs from the exchange onto it to the exchange off it:
//! `T_s = t_apex(s - 1) + t_exchange(s)` (the two halves of eq. 15's motion about that
//! support, closed forms of [`super::Lipm::time_between`]). Support 0 starts at rest, the
//! capture support ends at rest. The feet land `double_support / 2` before and lift off
//! `double_support / 2` after each exchange (paper 3.4), so every single support must be
//! longer than `double_support`.

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::origin::Origin;
use super::output::Stage1Plan;
use super::plan::{finite_or, Planner};
use super::PlanError;
use crate::command::WalkCommand;

/// Longest single support (s). A step that takes longer is not walking, and the bound keeps
/// `cosh(T / k)` of the lateral placement ([`super::coronal`]) far from overflowing for any
/// pendulum with `k >= 0.015 s` (`T / k <= 700`).
pub const MAX_SINGLE_SUPPORT: f64 = 10.0;

impl Planner {
    /// Single-support times of supports `0..=n + 1` from the transitions, each longer than
    /// `double_support` and at most [`MAX_SINGLE_SUPPORT`].
    pub(super) fn single_support_times(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let n = command.steps.len();
        let double_support = self.config().double_support;
        let trs = &plan.transitions;
        for (s, sp) in plan.supports.iter_mut().enumerate().take(n + 2) {
            let t = match s {
                0 => trs[0].time_to_exchange,
                s if s == n + 1 => trs[n].time_to_apex,
                s => trs[s - 1].time_to_apex + trs[s].time_to_exchange,
            };
            // The remaining single support of a support in progress is checked by its swing.
            let in_progress = s == 0 && matches!(origin, Origin::Moving { .. });
            if !(t > double_support || in_progress) {
                return Err(PlanError::SingleSupportTooShort {
                    step: s,
                    t_ss: t,
                    double_support,
                });
            }
            if !(t <= MAX_SINGLE_SUPPORT) {
                // Support s is step s - 1's foot; support 0's time follows from step 0.
                let step = s.saturating_sub(1).min(n - 1);
                let c = &command.steps[step];
                let k = self.lipm().time_constant();
                let min_speed =
                    c.length.abs() / (2.0 * k * (MAX_SINGLE_SUPPORT / (2.0 * k)).sinh());
                return Err(PlanError::SingleSupportTooLong {
                    step,
                    t_ss: t,
                    max: MAX_SINGLE_SUPPORT,
                    apex_velocity: c.apex_velocity,
                    length: c.length,
                    min_speed,
                });
            }
            sp.t_ss = t;
        }
        Ok(())
    }

    /// Exchange times of supports `1..=n + 2`, each one single support after the one before.
    pub(super) fn exchange_times(&self, n: usize, plan: &mut Stage1Plan) -> Result<(), PlanError> {
        let sup = &mut plan.supports;
        for s in 1..=n + 2 {
            sup[s].exchange = sup[s - 1].exchange + sup[s - 1].t_ss;
            finite_or(sup[s].exchange, s, "exchange time")?;
        }
        Ok(())
    }

    /// Sets the duration from the end of the lateral stop `end` (s) plus the rest time, refused
    /// beyond [`Planner::max_samples`] samples; step `n + 1` (the closing step) in errors.
    pub(super) fn set_duration(
        &self,
        n: usize,
        end: f64,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let cfg = self.config();
        let duration = end + cfg.rest_time;
        finite_or(duration, n + 1, "duration")?;
        let samples = (duration / cfg.dt).ceil() + 1.0;
        if !(samples <= self.max_samples() as f64) {
            return Err(PlanError::TooManySamples {
                samples,
                max: self.max_samples(),
            });
        }
        plan.duration = (samples - 1.0) * cfg.dt;
        Ok(())
    }
}
