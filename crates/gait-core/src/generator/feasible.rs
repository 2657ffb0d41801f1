//! Commands the generator expands, and the repairs that make their plans feasible.
//!
//! A [`Command::Walk`] is planned as given: a step stage 1 cannot plan is refused with the
//! reason and what to change. A [`Command::Velocity`] is the generator's own step list
//! ([`crate::command::velocity`]), so what stage 1 refuses of it is the expansion's to mend:
//! the plan is retried with the refused step changed, at most [`MAX_REPAIRS`] times, and every
//! change is an [`Adjustment`] of the pattern:
//!
//! * the soles would overlap ([`PlanError::SolesOverlap`]): the step is widened by twice the
//!   overlap and 1 cm, up to `max_step_width`, then it turns less (0.6 times);
//! * eq. (15)'s exchange would leave the step ([`PlanError::RatioOutOfRange`]): the step the
//!   planner names gets the apex velocity (else the length) nearest to the middle of the
//!   admissible range it computed;
//! * a regeneration would turn the swing foot too fast to its new landing yaw
//!   ([`RegenError::SwingYawTooAbrupt`]): the step in progress keeps its planned turn;
//! * the swing or the single support would be too short, or the apex out of reach
//!   ([`PlanError::SwingTooShort`], [`PlanError::SingleSupportTooShort`],
//!   [`PlanError::ApexUnreachable`]): the step is slowed or shortened (0.8 times).
//!
//! When stage 2 then fails on a sample of an expanded walk (a leg out of reach, no ZMP: the
//! steps too long or fast for the robot there), the steps around it are slowed and the walk
//! re-planned, at most [`MAX_SLOWDOWNS`] times.
//!
//! Anything else is refused as for a per-step walk.

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::goal::GoalProgress;
use super::{sole_reference, Generator, Pattern, Workspace};
use crate::command::velocity::{self, Expansion};
use crate::command::{
    Adjustment, AdjustmentReason, Command, Interval, Side, StepCommand, WalkCommand,
};
use crate::filter::FilterError;
use crate::math::Vec3;
use crate::multibody::{whole_body_state, Model, WholeBody, WholeBodyData, WholeBodyReference};
use crate::regen::RegenError;
use crate::stage1::{PlanError, Stage1Plan, StepLimits};
use crate::Error;

/// Most re-plans of an expanded command.
pub const MAX_REPAIRS: usize = 12;

/// Most re-plans of an expanded command after a failure of stage 2.
pub const MAX_SLOWDOWNS: usize = 4;

/// A returned pass whose largest error exceeds this many times the filter's tolerance has
/// diverged: the regular walk's pass 1 is at 50 times, its
/// returned pass within 1; a diverged filter returns pass 1 at 75 to 120 times.
pub const DIVERGED: f64 = 10.0;

/// Most adjustments a pattern reports (further ones are not listed).
pub const MAX_ADJUSTMENTS: usize = 64;

/// Pushes `a` unless `list` is full ([`MAX_ADJUSTMENTS`]): never allocates past it.
pub(crate) fn report(list: &mut Vec<Adjustment>, a: Adjustment) {
    if list.len() < MAX_ADJUSTMENTS {
        list.push(a);
    }
}

/// How far the waist may be from the middle of the feet, along the walk, where
/// [`reach_stride`] probes a double support (m): the CoM's travel over a double support and
/// the filter's waist correction, with room to spare.
pub const REACH_MARGIN: f64 = 0.08;

/// The longest steady stride the legs reach (m), at most `limits.max_stride`: the double
/// support of a straight walk, the feet `L` apart along the walk and `foot_separation`
/// across, the waist at its nominal height and offset from the CoM, the CoM
/// [`REACH_MARGIN`] behind and ahead of the feet's middle, either foot ahead; the longest
/// `L` (to a millimetre, by bisection up to `max_stride`) for which the whole-body state
/// (both legs' inverse kinematics, their joint limits) exists in all four; the creep where
/// none does.
pub fn reach_stride(
    model: &Model,
    whole_body: &WholeBody,
    wd: &mut WholeBodyData,
    waist_offset: &Vec3,
    limits: &StepLimits,
    foot_separation: f64,
) -> f64 {
    let half = 0.5 * foot_separation;
    let at_rest = |x: f64, y: f64, z: f64| {
        sole_reference(&Vec3::new(x, y, z), &Vec3::zeros(), &Vec3::zeros())
    };
    let reaches = |wd: &mut WholeBodyData, l: f64| {
        [-1.0, 1.0].iter().all(|&ahead: &f64| {
            [-REACH_MARGIN, REACH_MARGIN].iter().all(|&dx| {
                let refs = WholeBodyReference {
                    waist: at_rest(dx + waist_offset.x, waist_offset.y, waist_offset.z),
                    left_sole: at_rest(0.5 * ahead * l, half, 0.0),
                    right_sole: at_rest(-0.5 * ahead * l, -half, 0.0),
                };
                whole_body_state(model, whole_body, wd, &refs).is_ok()
            })
        })
    };
    // Bisection to a millimetre between the creep and max_stride (a finite number of probes
    // whatever the limit: a max_stride of 1e300 is no longer than any leg).
    let (mut lo, mut hi) = (velocity::CREEP, limits.max_stride.min(MAX_REACH_PROBE));
    if !(hi > lo) || reaches(wd, hi) {
        return hi.max(lo);
    }
    for _ in 0..64 {
        if hi - lo <= 1e-3 {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if reaches(wd, mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The longest stride [`reach_stride`] probes (m): longer than any humanoid's legs reach.
const MAX_REACH_PROBE: f64 = 5.0;

impl Generator {
    /// The longest steady stride the legs reach ([`reach_stride`]), m: a velocity command's
    /// steps are at most this long.
    pub fn reach_stride(&self) -> f64 {
        self.reach_stride
    }

    /// What an expansion of a velocity command needs: the robot's limits (the stride at most
    /// [`Generator::reach_stride`]) and pendulum, the foot that swings first, the speed
    /// walked at the start (m/s) and a regeneration's step in progress.
    pub fn expansion(
        &self,
        first_swing: Side,
        (start_speed, in_progress): (f64, Option<(f64, f64)>),
    ) -> Expansion {
        let cfg = self.planner.config();
        let mut limits = cfg.limits;
        limits.max_stride = limits.max_stride.min(self.reach_stride);
        Expansion {
            time_constant: self.planner.lipm().time_constant(),
            limits,
            foot_separation: cfg.foot_separation,
            first_swing,
            start_speed,
            in_progress,
        }
    }

    /// The steps a call plans: a per-step walk's own; a velocity command's expanded into the
    /// workspace (its clamps in `ws.adjustments`). `steps_before` counts the steps of the
    /// walk before the command's (a regeneration's), for
    /// [`super::GeneratorConfig::max_steps`]; `start` is the speed walked at the start (m/s)
    /// and the step in progress (length, apex velocity) of a regeneration.
    pub(super) fn expand<'c>(
        &self,
        ws: &mut Workspace,
        command: &'c Command,
        (start, steps_before): ((f64, Option<(f64, f64)>), usize),
    ) -> Result<Steps<'c>, Error> {
        ws.adjustments.clear();
        ws.goal = None;
        let steps = command.steps();
        self.check_steps(steps.max(steps_before + steps))?;
        match command {
            Command::Walk(walk) => Ok(Steps::Given(walk)),
            Command::Goal(goal, side) => {
                self.expand_goal(ws, goal, *side, start, steps_before)?;
                Ok(Steps::Expanded)
            }
            Command::Velocity(v, side) => {
                v.validate().map_err(PlanError::Command)?;
                v.expand_into(
                    &self.expansion(*side, start),
                    &mut ws.walk,
                    &mut ws.adjustments,
                );
                Ok(Steps::Expanded)
            }
        }
    }

    /// Plans `steps` with `plan` (stage 1 from standing or from a state) into the
    /// workspace's plan; expanded steps are repaired (module docs). `error` maps a refusal to
    /// the caller's error.
    pub(super) fn plan_steps(
        &self,
        ws: &mut Workspace,
        steps: Steps<'_>,
        mut plan: impl FnMut(&Self, &WalkCommand, &mut Stage1Plan) -> Result<(), RegenError>,
        error: impl Fn(&Self, RegenError) -> Error,
    ) -> Result<(), Error> {
        if let Steps::Given(walk) = steps {
            return plan(self, walk, &mut ws.plan).map_err(|e| error(self, e));
        }
        let mut attempt = 0;
        loop {
            let e = match plan(self, &ws.walk, &mut ws.plan) {
                // A goal's steps are moved until the plan ends on it (`super::goal`).
                Ok(()) => match self.goal_progress(ws) {
                    GoalProgress::Done => return Ok(()),
                    GoalProgress::Moved => continue,
                    GoalProgress::Expanded => {
                        attempt = 0;
                        continue;
                    }
                    GoalProgress::Failed(e) => return Err(e),
                },
                Err(e) => e,
            };
            attempt += 1;
            let limits = &self.planner.config().limits;
            let repaired = match e {
                RegenError::Plan(PlanError::SolesOverlap { .. }) if ws.goal.is_some() => {
                    // A goal turns less a step, in more steps (`super::goal`).
                    let turned = self.goal_turn_less(ws);
                    attempt = 0;
                    turned
                }
                RegenError::Plan(p) if attempt <= MAX_REPAIRS => {
                    repair(limits, &p, &mut ws.walk.steps, &mut ws.adjustments)
                }
                RegenError::SwingYawTooAbrupt { .. } => {
                    match (ws.kept_turn.take(), ws.walk.steps.first_mut()) {
                        // The step in progress keeps its planned turn; the new one starts with the next step.
                        (Some(turn), Some(s)) if s.turn != turn => {
                            report(
                                &mut ws.adjustments,
                                Adjustment::step(
                                    0,
                                    "turn",
                                    s.turn,
                                    turn,
                                    AdjustmentReason::SwingYaw,
                                ),
                            );
                            s.turn = turn;
                            true
                        }
                        _ => false,
                    }
                }
                _ => false,
            };
            if !repaired {
                let too_long = matches!(e, RegenError::Plan(PlanError::TooManySamples { .. }));
                if !too_long && self.goal_next(ws) {
                    attempt = 0;
                    continue;
                }
                return Err(error(self, e));
            }
        }
    }

    /// Where stage 2 failed on a walk (s): the sample of a failure
    /// ([`FilterError::AtSample`]), or the sample of the largest error of a pattern whose
    /// filter diverged (the returned pass more than [`DIVERGED`] times the tolerance off: the
    /// passes made the error grow, as on steps too fast for the robot); `None` otherwise.
    pub(super) fn failed_at(&self, result: &Result<(), Error>, pattern: &Pattern) -> Option<f64> {
        match result {
            Err(Error::Filter(FilterError::AtSample { time, .. })) => Some(*time),
            Ok(()) => {
                let tolerance = self.config.filter.tolerance;
                if !(pattern.returned_stats().max_error > DIVERGED * tolerance) {
                    return None;
                }
                let (reference, zmp) = (pattern.zmp_reference(), &pattern.zmp_multibody);
                let worst = (0..pattern.len())
                    .map(|k| {
                        let (r, p) = (reference[k], zmp[k]);
                        ((r[0] - p[0]).hypot(r[1] - p[1]), k)
                    })
                    .fold((0.0, 0), |m, e| if e.0 > m.0 { e } else { m });
                pattern.t().get(worst.1).copied()
            }
            Err(_) => None,
        }
    }

    /// After the filter failed at `time` (s) on an expanded walk (a leg out of reach, no
    /// ZMP: the steps are too long or fast for the robot there), slows the steps around it
    /// (the one landing next and its neighbours: length and apex velocity 0.8 times, the
    /// timing kept) for a re-plan; whether there was one to slow.
    pub(super) fn slow_down_at(&self, ws: &mut Workspace, time: f64) -> bool {
        if ws.goal.is_some() {
            // A goal's steps are shortened as a whole, more of them (`super::goal`).
            return self.goal_slow_down(ws);
        }
        let fs = &ws.plan.footsteps;
        // Footstep f >= 2 is step f - 2's.
        let Some(landing) = fs.iter().skip(2).position(|f| f.touchdown >= time) else {
            return false;
        };
        let n = ws.walk.steps.len();
        let mut slowed = false;
        for j in landing.saturating_sub(1)..(landing + 2).min(n) {
            let s = &mut ws.walk.steps[j];
            if s.length.abs() <= velocity::CREEP {
                continue;
            }
            let asked = s.length;
            s.length *= 0.8;
            s.apex_velocity *= 0.8;
            report(
                &mut ws.adjustments,
                Adjustment::step(j, "length", asked, s.length, AdjustmentReason::Reach),
            );
            slowed = true;
        }
        slowed
    }
}

/// Which steps a call plans ([`Generator::expand`]).
#[derive(Debug, Clone, Copy)]
pub(super) enum Steps<'c> {
    /// The command's own.
    Given(&'c WalkCommand),
    /// The workspace's expansion of a velocity command.
    Expanded,
}

/// `value` with its magnitude moved into the inner half of `range` (a range of magnitudes,
/// as [`crate::stage1::RatioHint`] gives them), its sign kept.
fn into_inner_half(value: f64, range: Interval) -> f64 {
    let mid = 0.5 * (range.min + range.max);
    let magnitude = value.abs().clamp(
        range.min + 0.25 * (mid - range.min),
        range.max - 0.25 * (range.max - mid),
    );
    value.signum() * magnitude
}

/// Changes the step `e` names (module docs); whether it could.
fn repair(
    limits: &StepLimits,
    e: &PlanError,
    steps: &mut [StepCommand],
    adjustments: &mut Vec<Adjustment>,
) -> bool {
    // The width of an overlapping step, read before `change` borrows the steps.
    let overlapping_width = match *e {
        PlanError::SolesOverlap { step, .. } => steps.get(step).map(|s| s.width),
        _ => None,
    };
    let mut change = |j: usize,
                      field: &'static str,
                      reason: AdjustmentReason,
                      f: &dyn Fn(&mut StepCommand) -> (f64, f64)| {
        match steps.get_mut(j) {
            Some(s) => {
                let (asked, applied) = f(s);
                if asked == applied || !applied.is_finite() {
                    return false;
                }
                report(
                    adjustments,
                    Adjustment::step(j, field, asked, applied, reason),
                );
                true
            }
            None => false,
        }
    };
    match *e {
        PlanError::SolesOverlap { step, overlap, .. } => {
            let widest = limits.max_step_width;
            if overlapping_width.is_some_and(|w| w < widest) {
                change(step, "width", AdjustmentReason::SolesOverlap, &|s| {
                    let asked = s.width;
                    s.width = (asked + 2.0 * overlap + 0.01).min(widest);
                    (asked, s.width)
                })
            } else {
                change(step, "turn", AdjustmentReason::SolesOverlap, &|s| {
                    let asked = s.turn;
                    s.turn = if asked.abs() > 1e-3 {
                        0.6 * asked
                    } else {
                        asked
                    };
                    (asked, s.turn)
                })
            }
        }
        PlanError::RatioOutOfRange { hint, .. } if hint.known => {
            let r = hint.speed_range;
            if r.min <= r.max && r.min.is_finite() && r.max.is_finite() {
                change(
                    hint.step,
                    "apex_velocity",
                    AdjustmentReason::ExchangeRatio,
                    &|s| {
                        let asked = s.apex_velocity;
                        s.apex_velocity = into_inner_half(asked, r);
                        (asked, s.apex_velocity)
                    },
                )
            } else {
                let r = hint.length_range;
                change(hint.step, "length", AdjustmentReason::ExchangeRatio, &|s| {
                    let asked = s.length;
                    s.length = into_inner_half(asked, r);
                    (asked, s.length)
                })
            }
        }
        PlanError::SwingTooShort { step, .. } | PlanError::SingleSupportTooShort { step, .. } => {
            change(
                step,
                "apex_velocity",
                AdjustmentReason::SwingTooShort,
                &|s| {
                    let asked = s.apex_velocity;
                    s.apex_velocity = 0.8 * asked;
                    (asked, s.apex_velocity)
                },
            )
        }
        PlanError::CoMCrossesFoot { step } => {
            // The CoM dwells too long on a support (a step slowed too much after a faster
            // one): the step and the next one move halfway to the one before.
            let mut changed = false;
            for j in step..(step + 2).min(steps.len()) {
                let prev = steps[j.saturating_sub(1)];
                let s = &mut steps[j];
                if j == 0 || s.apex_velocity == 0.0 || prev.apex_velocity == 0.0 {
                    continue;
                }
                let asked = s.length;
                s.length = 0.5 * (s.length + prev.length);
                s.apex_velocity = 0.5 * (s.apex_velocity + prev.apex_velocity);
                if s.length != asked {
                    report(
                        adjustments,
                        Adjustment::step(
                            j,
                            "length",
                            asked,
                            s.length,
                            AdjustmentReason::ExchangeRatio,
                        ),
                    );
                    changed = true;
                }
            }
            changed
        }
        PlanError::ApexUnreachable { step } => {
            change(step, "length", AdjustmentReason::ExchangeRatio, &|s| {
                let asked = s.length;
                s.length = 0.8 * asked;
                (asked, s.length)
            })
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generator::nominal_waist_offset;
    use crate::multibody::{LegChain, Side as Leg};

    /// The reach probe ends whatever `max_stride` (a limit of 1e300 once looped for ever):
    /// the same stride, to the bisection's millimetre, for 0.35 m and for 1e300 when the legs
    /// reach less, and a stride the legs do reach, within 1.5 mm of one they do not.
    #[test]
    fn the_reach_probe_ends_and_brackets_the_reach() {
        let robot = crate::test_support::gaitbot();
        let model = robot.model();
        let left = LegChain::new(
            model,
            Leg::Left,
            robot.left_leg_joints(),
            robot.left_sole_frame(),
        )
        .expect("left leg");
        let right = LegChain::new(
            model,
            Leg::Right,
            robot.right_leg_joints(),
            robot.right_sole_frame(),
        )
        .expect("right leg");
        let whole_body =
            WholeBody::new(model, left, right, &robot.nominal_joint_positions()).expect("posture");
        let offset = nominal_waist_offset(&robot).expect("offset");
        let mut wd = WholeBodyData::new(model, &whole_body);
        let sep = robot.description().nominal.foot_separation;
        let at = |wd: &mut WholeBodyData, max: f64| {
            let limits = StepLimits {
                max_stride: max,
                ..StepLimits::default()
            };
            reach_stride(model, &whole_body, wd, &offset, &limits, sep)
        };
        let reach = at(&mut wd, 0.35);
        assert!(reach > 0.1 && reach < 0.35, "{reach}");
        let far = at(&mut wd, 1e300);
        assert!((far - reach).abs() <= 1e-3, "{far} vs {reach}");
        let probe = |wd: &mut WholeBodyData, l: f64| at(wd, l) >= l;
        assert!(probe(&mut wd, reach) && !probe(&mut wd, reach + 1.5e-3));
    }
}
