//! The feet of a plan: footsteps with their touchdown and lift-off times (paper 3.4: land
//! `double_support / 2` before the exchange, lift off `double_support / 2` after it), the
//! per-step results, and the feet at a sample time (on the ground, or in a swing of
//! [`super::references::swing`]).

use super::heading;
use super::origin::Origin;
use super::output::{Footstep, Stage1Plan, StepInfo, StepKind};
use super::plan::Planner;
use super::references;
use super::PlanError;
use crate::command::WalkCommand;
use crate::footprint::{Sole, SolePose};
use crate::math::Vec3;

/// Position, velocity and acceleration of a foot (m, m/s, m/s^2).
pub(super) type FootState = (Vec3, Vec3, Vec3);

/// Yaw of a foot about world z, its rate and acceleration (rad, rad/s, rad/s^2).
pub(super) type YawState = [f64; 3];

impl Planner {
    /// Footsteps (the two standing feet, or the swing origin and the support in progress,
    /// then one per support) and the step infos.
    pub(super) fn footsteps(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) {
        let n = command.steps.len();
        let half_ds = 0.5 * self.config().double_support;
        let swing_first = command.first_swing;
        let first_support = swing_first.other();
        let sup = &plan.supports;
        let turned = heading::turns(plan);
        match origin {
            Origin::Standing => {
                let c = 0.5 * self.config().foot_separation;
                plan.footsteps.push(Footstep {
                    side: swing_first,
                    position: Vec3::new(0.0, -first_support.sign() * c, 0.0),
                    path: [0.0, -first_support.sign() * c],
                    yaw: 0.0,
                    touchdown: 0.0,
                    liftoff: sup[0].exchange + half_ds,
                });
                plan.footsteps.push(Footstep {
                    side: first_support,
                    position: Vec3::new(0.0, sup[0].y, 0.0),
                    path: [0.0, sup[0].y],
                    yaw: 0.0,
                    touchdown: 0.0,
                    liftoff: sup[1].exchange + half_ds,
                });
            }
            Origin::Moving { state, .. } => {
                plan.footsteps.push(state.swing_origin);
                plan.footsteps.push(Footstep {
                    liftoff: sup[1].exchange + half_ds,
                    ..state.support
                });
            }
        }
        for s in 1..=n + 2 {
            let side = if s % 2 == 1 {
                swing_first
            } else {
                first_support
            };
            let liftoff = if s <= n {
                sup[s + 1].exchange + half_ds
            } else {
                plan.duration
            };
            let (x, y) = if turned {
                (sup[s].world[0], sup[s].world[1])
            } else {
                (sup[s].x, sup[s].y)
            };
            plan.footsteps.push(Footstep {
                side,
                position: Vec3::new(x, y, 0.0),
                path: [sup[s].x, sup[s].y],
                yaw: sup[s].yaw,
                touchdown: sup[s].exchange - half_ds,
                liftoff,
            });
            let info = step_info(n, s, plan);
            plan.steps.push(info);
        }
    }
}

impl Planner {
    /// No swing sole overlaps its stance sole where it lands or on its way there (the ground
    /// projection of [`references::swing`] with its yaw, at 17 points of the quintic's
    /// parameter): [`PlanError::SolesOverlap`] otherwise. Footstep `f >= 2` swings from
    /// `f - 2` past the stance foot `f - 1`.
    pub(super) fn check_soles_apart(
        &self,
        command: &WalkCommand,
        plan: &Stage1Plan,
    ) -> Result<(), PlanError> {
        let sole = Sole {
            length: self.config().sole_length,
            width: self.config().sole_width,
        };
        let pose = |f: &Footstep| SolePose {
            x: f.position.x,
            y: f.position.y,
            yaw: f.yaw,
        };
        let fs = &plan.footsteps;
        for f in 2..fs.len() {
            let (from, stance, to) = (pose(&fs[f - 2]), pose(&fs[f - 1]), pose(&fs[f]));
            // Footstep f is step f - 2's (the first two are the standing feet).
            let step = f - 2;
            let turn = command.steps.get(step).map_or(0.0, |s| s.turn);
            let landing = sole.gap(&stance, &to);
            if !(landing >= 0.0) {
                return Err(PlanError::SolesOverlap {
                    step,
                    where_: "where it lands",
                    overlap: -landing,
                    turn,
                });
            }
            const POINTS: usize = 17;
            let worst = (1..POINTS - 1)
                .map(|i| {
                    let s = i as f64 / (POINTS - 1) as f64;
                    let at = SolePose {
                        x: from.x + (to.x - from.x) * s,
                        y: from.y + (to.y - from.y) * s,
                        yaw: from.yaw + (to.yaw - from.yaw) * s,
                    };
                    sole.gap(&stance, &at)
                })
                .fold(f64::INFINITY, f64::min);
            if !(worst >= 0.0) {
                return Err(PlanError::SolesOverlap {
                    step,
                    where_: "on its way",
                    overlap: -worst,
                    turn,
                });
            }
        }
        Ok(())
    }
}

/// Peak second derivative of the rest-to-rest quintic `10 s^3 - 15 s^4 + 6 s^5` over
/// `s in [0, 1]`: `10 / sqrt(3)` (at `s = 1/2 -+ sqrt(3)/6`).
const QUINTIC_PEAK_ACCELERATION: f64 = 5.773_502_691_896_258;
/// Its peak first derivative, `15 / 8` (at `s = 1/2`).
const QUINTIC_PEAK_SPEED: f64 = 1.875;

impl Planner {
    /// Refuses a swing that the swing limits ([`super::SwingLimits`], which a regenerated
    /// swing is held to) do not admit: shorter than `min_remaining`, or with a foot speed or
    /// acceleration beyond `max_speed` or `max_acceleration` on the horizontal quintic over
    /// its travel or the vertical ones (up and down in half the swing each, paper 3.4). A
    /// swing in progress at a regeneration's origin is checked by the regeneration.
    pub(crate) fn check_swings(
        &self,
        origin: Origin<'_>,
        plan: &Stage1Plan,
    ) -> Result<(), PlanError> {
        let cfg = self.config();
        let limits = &cfg.swing_limits;
        let h = cfg.swing_height;
        let first = match origin {
            Origin::Standing => 2,
            Origin::Moving { .. } => 3,
        };
        let fs = &plan.footsteps;
        for i in first..fs.len() {
            let (from, to) = (&fs[i - 2], &fs[i]);
            let swing = to.touchdown - from.liftoff;
            let travel = (to.position - from.position).xy().norm();
            // Each bound in seconds: the swing at which the peak equals the limit.
            let by_acceleration =
                |d: f64| (QUINTIC_PEAK_ACCELERATION * d / limits.max_acceleration).sqrt();
            let by_speed = |d: f64| QUINTIC_PEAK_SPEED * d / limits.max_speed;
            let min_swing = limits
                .min_remaining
                .max(by_acceleration(travel))
                .max(by_speed(travel))
                .max(2.0 * by_acceleration(h))
                .max(2.0 * by_speed(h));
            if swing.is_nan() || swing < min_swing {
                return Err(PlanError::SwingTooShort {
                    step: i - 2,
                    swing,
                    min_swing,
                    min_remaining: limits.min_remaining,
                    travel,
                    height: h,
                });
            }
        }
        Ok(())
    }
}

/// The results of step `j = s - 1` (placing support `s`).
fn step_info(n: usize, s: usize, plan: &Stage1Plan) -> StepInfo {
    let j = s - 1;
    let sp = &plan.supports[s];
    let kind = if j < n {
        StepKind::Command
    } else if j == n {
        StepKind::Capture
    } else {
        StepKind::Closing
    };
    let clamp = plan.clamps.iter().find(|c| c.step == j).map(|c| c.kind);
    if j <= n {
        let tr = &plan.transitions[j];
        StepInfo {
            kind,
            t_ss: sp.t_ss,
            exchange_time: sp.exchange,
            apex_time: Some(sp.exchange + tr.time_to_apex),
            x_acc: tr.x_acc,
            x_dec: tr.x_dec,
            r: tr.r,
            clamp,
        }
    } else {
        StepInfo {
            kind,
            t_ss: 0.0,
            exchange_time: sp.exchange,
            apex_time: None,
            x_acc: 0.0,
            x_dec: 0.0,
            r: 0.0,
            clamp,
        }
    }
}

/// The foot that stands on footstep `*idx` (same side = same parity) at time `t`: on the
/// ground, or swinging to footstep `*idx + 2`; `*idx` advances past the footsteps it has left.
/// `first_swing` replaces the swing from footstep 0 to footstep 2 (the regeneration's swing
/// from the connection on: its position and its yaw). Returns the foot state, its yaw (the
/// position's quintic from the lift-off yaw to the touchdown yaw) and whether it is on the
/// ground.
pub(super) fn foot_at<F>(
    footsteps: &[Footstep],
    idx: &mut usize,
    t: f64,
    swing_height: f64,
    first_swing: Option<&F>,
) -> (FootState, YawState, bool)
where
    F: Fn(f64) -> (FootState, YawState),
{
    loop {
        let cur = footsteps[*idx];
        if t <= cur.liftoff || *idx + 2 >= footsteps.len() {
            return (
                (cur.position, Vec3::zeros(), Vec3::zeros()),
                [cur.yaw, 0.0, 0.0],
                true,
            );
        }
        let next = footsteps[*idx + 2];
        if t < next.touchdown {
            if let (Some(swing), 0) = (first_swing, *idx) {
                let (state, yaw) = swing(t);
                return (state, yaw, false);
            }
            let state = references::swing(
                &cur.position,
                &next.position,
                swing_height,
                cur.liftoff,
                next.touchdown,
                t,
            );
            let yaw = references::swing_yaw(cur.yaw, next.yaw, cur.liftoff, next.touchdown, t);
            return (state, yaw, false);
        }
        *idx += 2;
    }
}
