//! The coronal chain of a plan (paper 3.2 B, 3.3 B): the lateral start from rest, one foot
//! placement per exchange onto the limit cycle ([`super::coronal`], eqs. 8-10 re-derived)
//! clamped to the step limits, and the lateral stop ([`super::start_stop`]).
//!
//! At the exchange onto support `s` the placements of supports `s + 1` and `s + 2` are solved
//! so that the CoM is on the limit cycle at the exchange onto `s + 3`, at the world lateral
//! target of that support's step; only the first is committed. The last pair aims at half the
//! standing width beside the closing foot, and the capture foot is placed with one step
//! ([`super::coronal::place_one_step`]). So the target of step `j` (support `j + 1`) is first
//! used at the exchange onto support `j - 2`, and the committed placement is re-planned at
//! the next exchange towards step `j + 1`'s target: a target is reached exactly when the next
//! step keeps it. The first two steps follow the walking line from the start: a target there
//! other than 0 is refused ([`PlanError::LateralTargetTooEarly`], in [`super::Planner`]'s
//! command check).

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::coronal::{self, LateralTarget};
use super::origin::Origin;
use super::output::{Clamp, ClampKind, PivotSegment, Stage1Plan};
use super::plan::{finite_or, Planner};
use super::start_stop;
use super::PlanError;
use crate::command::WalkCommand;

impl Planner {
    /// Sides, lateral start, exchange times, placements (with clamps) and stop. Returns the
    /// time the lateral stop comes to rest (s).
    pub(super) fn plan_coronal(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<f64, PlanError> {
        let n = command.steps.len();
        let sigma0 = command.first_swing.other().sign();
        for (s, sp) in plan.supports.iter_mut().enumerate() {
            sp.side = if s % 2 == 0 { sigma0 } else { -sigma0 };
        }
        self.lateral_start(origin, sigma0, plan)?;
        self.exchange_times(n, plan)?;
        for s in 0..=n + 1 {
            self.place_next_foot(command, s, plan)?;
        }
        self.lateral_stop(n, plan)
    }

    /// Support 0's lateral state at its exchange. From standing: from rest on the walking line
    /// to the line with the limit-cycle velocity, in two ZMP phases after the rest time. From a
    /// state: the state now; its exchange is the connection (5.1 B).
    fn lateral_start(
        &self,
        origin: Origin<'_>,
        sigma0: f64,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let lipm = self.lipm();
        let c = 0.5 * self.config().foot_separation;
        let sup = &mut plan.supports;
        match origin {
            Origin::Standing => {
                let t0 = sup[0].t_ss;
                let v_star = coronal::limit_cycle_velocity(lipm, sigma0, c, t0);
                let (ta, tb) =
                    start_stop::two_pivot_to_rest(lipm, 0.0, -v_star, -sigma0 * c, sigma0 * c)
                        .ok_or(PlanError::StartStop {
                            step: 0,
                            which: "start",
                        })?;
                let t_w = self.config().rest_time;
                let (w_mid, v_mid) = lipm.propagate_about(sigma0 * c, 0.0, 0.0, tb);
                let (w0, v0) = lipm.propagate_about(-sigma0 * c, w_mid, v_mid, ta);
                sup[0].y = sigma0 * c;
                sup[0].exchange = t_w + ta + tb;
                sup[0].w = w0;
                sup[0].v = v0;
                plan.pivots_y.push(PivotSegment::rest(0.0, 0.0));
                plan.pivots_y.push(PivotSegment {
                    start: t_w,
                    zmp: sigma0 * c,
                    position: 0.0,
                    velocity: 0.0,
                });
                plan.pivots_y.push(PivotSegment {
                    start: t_w + tb,
                    zmp: -sigma0 * c,
                    position: w_mid,
                    velocity: v_mid,
                });
            }
            Origin::Moving { state, .. } => {
                sup[0].y = state.pivot[1];
                sup[0].exchange = state.time;
                sup[0].w = state.com[1];
                sup[0].v = state.com_velocity[1];
            }
        }
        Ok(())
    }

    /// The lateral placement the limit cycle asks for at the exchange onto support `s <= n`,
    /// given the state `(w1, v1)` at the coming exchange.
    fn desired_placement(
        &self,
        command: &WalkCommand,
        s: usize,
        w1: f64,
        v1: f64,
        plan: &Stage1Plan,
    ) -> f64 {
        let lipm = self.lipm();
        let n = command.steps.len();
        let sup = &plan.supports;
        let c = 0.5 * self.config().foot_separation;
        let t_f = sup[n + 1].t_ss;
        let sf = sup[n + 2].side;
        if s == n {
            let vt = coronal::limit_cycle_velocity(lipm, sf, c, t_f);
            return coronal::place_one_step(lipm, w1, v1, sup[s + 1].t_ss, vt);
        }
        let (t1, t2) = (sup[s + 1].t_ss, sup[s + 2].t_ss);
        let target = if s + 3 <= n + 1 {
            // Support s + 3 is command step s + 2; the capture support takes the last step's
            // width and target.
            let step = &command.steps[(s + 2).min(n - 1)];
            let ts = sup[s + 3].side;
            LateralTarget::World {
                y: step.lateral_target.unwrap_or(0.0),
                velocity: coronal::limit_cycle_velocity(
                    lipm,
                    ts,
                    0.5 * step.width,
                    sup[s + 3].t_ss,
                ),
            }
        } else {
            LateralTarget::RelativeToSecond {
                offset: sf * c,
                velocity: coronal::limit_cycle_velocity(lipm, sf, c, t_f),
            }
        };
        coronal::place_two_steps(lipm, w1, v1, t1, t2, target).0
    }

    /// At the exchange onto support `s`: the state at the next exchange, the next foot's
    /// placement (clamped to the step limits for a command or capture foot, the standing width
    /// for the closing foot), and the check that the CoM stays inside the support foot.
    fn place_next_foot(
        &self,
        command: &WalkCommand,
        s: usize,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let n = command.steps.len();
        let cur = plan.supports[s];
        let (w1, v1) = coronal::step_state(self.lipm(), cur.y, cur.w, cur.v, cur.t_ss);
        plan.supports[s + 1].w = w1;
        plan.supports[s + 1].v = v1;
        let next_side = plan.supports[s + 1].side;
        if s <= n {
            let desired = self.desired_placement(command, s, w1, v1, plan);
            finite_or(desired, s, "lateral placement")?;
            let (applied, kind) = self.clamp_placement(cur.y, next_side, desired);
            if let Some(kind) = kind {
                plan.clamps.push(Clamp {
                    step: s,
                    kind,
                    requested: desired,
                    applied,
                });
            }
            plan.supports[s + 1].y = applied;
        } else {
            plan.supports[s + 1].y = cur.y + next_side * self.config().foot_separation;
        }
        // The CoM stays on the inner side of the support foot: y - Y has one zero at most over
        // a single support (a e^(t/k) + b e^(-t/k)), so the ends suffice.
        if !(cur.side * (cur.w - cur.y) < 0.0 && cur.side * (w1 - cur.y) < 0.0) {
            return Err(PlanError::CoMCrossesFoot {
                step: s.saturating_sub(1),
            });
        }
        Ok(())
    }

    /// A placement `desired` beside the foot at `y` on the side `next_side`, moved to the
    /// step limits (`min_step_width`, `max_step_width`) when outside them.
    fn clamp_placement(&self, y: f64, next_side: f64, desired: f64) -> (f64, Option<ClampKind>) {
        let lim = &self.config().limits;
        let rel = next_side * (desired - y);
        if rel < lim.min_step_width {
            (
                y + next_side * lim.min_step_width,
                Some(ClampKind::MinWidth),
            )
        } else if rel > lim.max_step_width {
            (
                y + next_side * lim.max_step_width,
                Some(ClampKind::MaxWidth),
            )
        } else {
            (desired, None)
        }
    }

    /// Stop: from the last exchange to rest over the midpoint of the final feet in two ZMP
    /// phases; the lateral pieces of the whole plan. Returns the time of rest (s).
    fn lateral_stop(&self, n: usize, plan: &mut Stage1Plan) -> Result<f64, PlanError> {
        let lipm = self.lipm();
        let sup = &plan.supports;
        let (yc, yf) = (sup[n + 1].y, sup[n + 2].y);
        let q = 0.5 * (yc + yf);
        let fin = sup[n + 2];
        let (sa, sb) = start_stop::two_pivot_to_rest(lipm, fin.w - q, fin.v, yf - q, yc - q)
            .ok_or(PlanError::StartStop {
                step: n + 1,
                which: "stop",
            })?;
        let e_f = fin.exchange;
        for sp in sup.iter().take(n + 2) {
            plan.pivots_y.push(PivotSegment {
                start: sp.exchange,
                zmp: sp.y,
                position: sp.w,
                velocity: sp.v,
            });
        }
        plan.pivots_y.push(PivotSegment {
            start: e_f,
            zmp: yf,
            position: fin.w,
            velocity: fin.v,
        });
        let (wa, va) = lipm.propagate_about(yf, fin.w, fin.v, sa);
        plan.pivots_y.push(PivotSegment {
            start: e_f + sa,
            zmp: yc,
            position: wa,
            velocity: va,
        });
        plan.pivots_y.push(PivotSegment::rest(e_f + sa + sb, q));
        Ok(e_f + sa + sb)
    }
}
