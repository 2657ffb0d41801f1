//! Sagittal plane: from one apex to the next with the orbital energy (paper 3.2 A, 5.1 A),
//! and the sagittal chain of a plan: feet along `x`, support points, the start and stop ZMP
//! shifts (paper 3.3 A, [`super::start_stop`]) and one transition per exchange.
//!
//! # Derivation (eqs. 5-7 and 15, corrected)
//! Let the CoM be at `(x0, v0)` relative to the current support point `p_i` and let the next
//! support point be `p_{i+1} = p_i + L`. The exchange happens at `x_acc` relative to `p_i`,
//! i.e. at `x_acc - L = -x_dec` relative to `p_{i+1}`. The orbital energy
//! `E = v^2/2 - x^2/(2k^2)` is constant about each support point and the velocity is continuous
//! at the exchange, so `E0 + x_acc^2/(2k^2) = E1 + (x_acc - L)^2/(2k^2)`, whence
//!
//! `x_acc = (2 k^2 (E1 - E0) + L^2) / (2L)`, `r = x_acc / L = k^2 (E1 - E0) / L^2 + 1/2`.
//!
//! With `E0 = v0^2/2 - x0^2/(2k^2)` and an apex `E1 = v1^2/2` this is eq. (15) with the factor
//! `z/g = k^2` (printed as `g/z`); at an apex start (`x0 = 0`) it is eq. (7).
//!
//! # Apex offset
//! The apex is where the CoM is slowest. With a point support the LIPM is slowest exactly over
//! its support point, so an apex `d` ahead of the foot with a non-zero velocity means the
//! support point (the ZMP) sits `d` ahead of the sole centre; the offset must stay inside the
//! sole. With a zero apex velocity the CoM turns around: the ZMP stays at the sole centre and the
//! turn-around point (speed zero, the slowest) is at `d`; the CoM approaches the foot from the
//! side `-sign(d)`, stops at `d` and leaves towards `sign(d)`. Zero velocity with zero offset
//! would take an infinite time and is rejected.

use super::lipm::Lipm;
use super::origin::Origin;
use super::output::{PivotSegment, Stage1Plan};
use super::plan::{
    finite_or, Planner, SupportScratch, MAX_SHIFT_FRACTION, MIN_SHIFT_PER_TIME_CONSTANT,
};
use super::start_stop;
use super::{PlanError, RatioHint};
use crate::command::{Interval, WalkCommand};

/// The apex of one step, relative to the step's foot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApexSpec {
    /// World-`x` offset of the support point (ZMP) from the sole centre (m).
    pub pivot_shift: f64,
    /// Apex position relative to the support point (m): 0 over the support point, or the
    /// turn-around point.
    pub position: f64,
    /// Velocity at the apex (m/s).
    pub velocity: f64,
    /// Direction of travel (`+1` / `-1`) when the CoM arrives on this support.
    pub entry_dir: f64,
    /// Direction of travel when it leaves.
    pub exit_dir: f64,
}

impl ApexSpec {
    /// The apex of a command step: `velocity` at world offset `offset` from the foot; the
    /// support point must stay within `max_shift` of the sole centre.
    pub fn from_command(
        step: usize,
        velocity: f64,
        offset: f64,
        max_shift: f64,
    ) -> Result<Self, PlanError> {
        if velocity != 0.0 {
            if offset.abs() > max_shift {
                return Err(PlanError::StepParameter {
                    step,
                    name: "apex_offset",
                    value: offset,
                    range: crate::command::Interval::new(-max_shift, max_shift),
                    note: " (half the sole length, when the apex velocity is not zero)",
                });
            }
            let dir = velocity.signum();
            Ok(Self {
                pivot_shift: offset,
                position: 0.0,
                velocity,
                entry_dir: dir,
                exit_dir: dir,
            })
        } else if offset != 0.0 {
            Ok(Self::turn_around(0.0, offset))
        } else {
            Err(PlanError::ZeroApex { step })
        }
    }

    /// A turn-around at `position` relative to a support point shifted by `pivot_shift`: the
    /// CoM arrives from `-sign(position)`, stops, and leaves towards `sign(position)`.
    pub fn turn_around(pivot_shift: f64, position: f64) -> Self {
        let dir = position.signum();
        Self {
            pivot_shift,
            position,
            velocity: 0.0,
            entry_dir: -dir,
            exit_dir: dir,
        }
    }

    /// Orbital energy of the apex about its support point.
    pub fn energy(&self, lipm: &Lipm) -> f64 {
        lipm.orbital_energy(self.position, self.velocity)
    }
}

/// The motion from a state on one support to the apex of the next (one application of eq. 15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// Acceleration distance: exchange position relative to the current support point (m).
    pub x_acc: f64,
    /// Deceleration distance: next support point minus exchange position (m), `x_acc + x_dec = L`.
    pub x_dec: f64,
    /// The ratio `x_acc / L` of eqs. (5), (7), (15).
    pub r: f64,
    /// CoM velocity at the exchange (m/s).
    pub exchange_velocity: f64,
    /// Time from the initial state to the exchange (s), closed form.
    pub time_to_exchange: f64,
    /// Time from the exchange to the next apex (s), closed form.
    pub time_to_apex: f64,
}

/// Tolerance on `r` and on times at the boundary of the admissible range.
const TOL: f64 = 1e-12;

/// Plans the exchange from `(x0, v0)` (relative to the current support point) to the apex
/// `to` of the next support, whose support point lies `pivot_distance` ahead (signed, world
/// `x`). `exit_dir` is the direction the CoM leaves the current support in. Errors name `step`.
///
/// This takes any initial state, so it serves the start of a walk, apex-to-apex steps and the
/// regeneration from a moving state (paper 5.1, eq. 15).
pub fn transition(
    lipm: &Lipm,
    x0: f64,
    v0: f64,
    exit_dir: f64,
    pivot_distance: f64,
    to: &ApexSpec,
    step: usize,
) -> Result<Transition, PlanError> {
    let k = lipm.time_constant();
    let l = pivot_distance;
    if exit_dir != to.entry_dir {
        return Err(PlanError::DirectionReversal { step });
    }
    if l.abs() < 1e-9 {
        return Err(PlanError::ZeroStepLength { step });
    }
    let e0 = lipm.orbital_energy(x0, v0);
    let e1 = to.energy(lipm);
    let x_acc = (2.0 * k * k * (e1 - e0) + l * l) / (2.0 * l);
    let r = x_acc / l;
    let lower = x0 / l + 0.0; // + 0.0: no "-0" in messages
    let upper = (l + to.position) / l;
    let ordered = exit_dir * l > 0.0;
    if !(ordered && r >= lower - TOL && r <= upper + TOL) {
        return Err(PlanError::RatioOutOfRange {
            step,
            r,
            lower,
            upper,
            hint: RatioHint::default(),
        });
    }
    let u2 = v0 * v0 + (x_acc * x_acc - x0 * x0) / (k * k);
    if !(u2 >= 0.0) {
        return Err(PlanError::ApexUnreachable { step });
    }
    let u = exit_dir * u2.sqrt();
    let t1 = lipm
        .time_between(x0, v0, x_acc, u)
        .ok_or(PlanError::ApexUnreachable { step })?;
    let t2 = lipm
        .time_between(x_acc - l, u, to.position, to.velocity)
        .ok_or(PlanError::ApexUnreachable { step })?;
    let scale = k.max(1e-3);
    if t1 < -TOL * scale * 1e3 || t2 < -TOL * scale * 1e3 {
        return Err(PlanError::ApexUnreachable { step });
    }
    Ok(Transition {
        x_acc,
        x_dec: l - x_acc,
        r,
        exchange_velocity: u,
        time_to_exchange: t1.max(0.0),
        time_to_apex: t2.max(0.0),
    })
}

/// Single-support time of the symmetric limit cycle with step `length` (between support points)
/// and apex speed `|velocity|`: `T = 2 k asinh(L / (2 k |v|))` (apex at the middle, `r = 1/2`).
pub fn nominal_single_support(lipm: &Lipm, length: f64, velocity: f64) -> f64 {
    let k = lipm.time_constant();
    2.0 * k * (length.abs() / (2.0 * k * velocity.abs())).asinh()
}

/// Where the sagittal feet loop ends: the direction of the first step, the direction the CoM
/// leaves the last command foot in, and that foot's `x`.
struct ChainEnd {
    first_dir: f64,
    exit_dir: f64,
    x: f64,
}

impl Planner {
    /// Sagittal chain: foot `x`, support points, transitions and single-support times.
    pub(super) fn plan_sagittal(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let end = self.place_feet_x(command, origin, plan)?;
        self.place_start_and_capture(command, origin, &end, plan);
        self.plan_transitions(command, origin, end.first_dir, plan)?;
        self.single_support_times(command, origin, plan)
    }

    /// Apexes of the command steps (supports `1..=n`) and the feet along `x`; support 0 is a
    /// placeholder filled by [`Planner::place_start_and_capture`].
    fn place_feet_x(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<ChainEnd, PlanError> {
        let max_shift = 0.5 * self.config().sole_length;
        let mut first_dir = 0.0;
        let mut x_prev = match origin {
            Origin::Standing => 0.0,
            Origin::Moving { state, .. } => state.support.path[0],
        };
        let mut exit_prev = 0.0;
        plan.supports.push(SupportScratch::default());
        plan.apexes.push(ApexSpec::turn_around(0.0, 0.0));
        for (j, s) in command.steps.iter().enumerate() {
            let apex = ApexSpec::from_command(j, s.apex_velocity, s.apex_offset, max_shift)?;
            if j == 0 {
                first_dir = apex.entry_dir;
            } else if apex.entry_dir != exit_prev {
                return Err(PlanError::DirectionReversal { step: j });
            }
            // `length` is signed and agrees with the direction of travel (checked by
            // `StepCommand::validate`): `entry_dir * |length|`.
            let x = x_prev + apex.entry_dir * s.length.abs();
            plan.supports.push(SupportScratch {
                x,
                pivot: x + apex.pivot_shift,
                ..SupportScratch::default()
            });
            plan.apexes.push(apex);
            x_prev = x;
            exit_prev = apex.exit_dir;
        }
        Ok(ChainEnd {
            first_dir,
            exit_dir: exit_prev,
            x: x_prev,
        })
    }

    /// The start or stop ZMP shift `b` (paper 3.3 A): the one that makes the single support
    /// from rest as long as the limit cycle of the neighbouring step ([`start_stop::start_shift`]),
    /// kept within `[1e-3 k, 0.4 sole_length]` (a range [`Planner::new`] checks is not
    /// empty); a quarter of the sole where there is no such step.
    fn zmp_shift(&self, l_eff: f64, apex: &ApexSpec) -> f64 {
        let cfg = self.config();
        let lipm = self.lipm();
        let default_shift = 0.25 * cfg.sole_length;
        if apex.velocity == 0.0 || !(l_eff > 0.0) {
            return default_shift;
        }
        let (lo, hi) = (
            MIN_SHIFT_PER_TIME_CONSTANT * lipm.time_constant(),
            MAX_SHIFT_FRACTION * cfg.sole_length,
        );
        let t_nom = nominal_single_support(lipm, l_eff, apex.velocity);
        // max/min rather than clamp: equal for lo <= hi, and never a panic.
        start_stop::start_shift(lipm, l_eff, apex.energy(lipm), t_nom)
            .map_or(default_shift, |b| b.max(lo).min(hi))
    }

    /// Support 0 (the standing foot with its ZMP shifted back by `b0`, or the support in
    /// progress), the capture support `n + 1` (one more step ahead, ZMP shifted forward by
    /// `b1`) and the closing support `n + 2` beside it.
    fn place_start_and_capture(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        end: &ChainEnd,
        plan: &mut Stage1Plan,
    ) {
        let n = command.steps.len();
        let last = command.steps[n - 1];
        match origin {
            Origin::Standing => {
                let a1 = plan.apexes[1];
                let b0 = self.zmp_shift(end.first_dir * plan.supports[1].pivot, &a1);
                plan.supports[0].pivot = -end.first_dir * b0;
                plan.start_zmp_shift = b0;
            }
            Origin::Moving { state, .. } => {
                plan.supports[0].x = state.support.path[0];
                plan.supports[0].pivot = state.pivot[0];
            }
        }
        let dir_c = end.exit_dir;
        let xc = end.x + dir_c * last.length.abs();
        let an = plan.apexes[n];
        let b1 = self.zmp_shift(dir_c * (xc - plan.supports[n].pivot), &an);
        plan.apexes
            .push(ApexSpec::turn_around(dir_c * b1, -dir_c * b1));
        plan.supports.push(SupportScratch {
            x: xc,
            pivot: xc + dir_c * b1,
            ..SupportScratch::default()
        });
        plan.stop_zmp_shift = b1;
        plan.supports.push(SupportScratch {
            x: xc,
            pivot: xc,
            ..SupportScratch::default()
        });
    }

    /// Transitions `s -> s + 1` for `s = 0..=n` (eq. 15); transition `s` targets step `s`.
    fn plan_transitions(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        first_dir: f64,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let n = command.steps.len();
        let (sup, apexes) = (&plan.supports, &plan.apexes);
        for s in 0..=n {
            let (x0, v0, exit) = if s == 0 {
                match origin {
                    Origin::Standing => (first_dir * plan.start_zmp_shift, 0.0, first_dir),
                    Origin::Moving { state, exit_dir } => (
                        state.com[0] - state.pivot[0],
                        state.com_velocity[0],
                        exit_dir,
                    ),
                }
            } else {
                let a = apexes[s];
                (a.position, a.velocity, a.exit_dir)
            };
            let l = sup[s + 1].pivot - sup[s].pivot;
            let to = &apexes[s + 1];
            let tr = transition(self.lipm(), x0, v0, exit, l, to, s).map_err(|e| match e {
                PlanError::RatioOutOfRange {
                    step,
                    r,
                    lower,
                    upper,
                    ..
                } => PlanError::RatioOutOfRange {
                    step,
                    r,
                    lower,
                    upper,
                    hint: self.ratio_hint(command, s, (x0, v0), (exit, l), to),
                },
                e => e,
            })?;
            finite_or(tr.time_to_exchange + tr.time_to_apex, s, "exchange time")?;
            plan.transitions.push(tr);
        }
        Ok(())
    }

    /// The ranges of the keywords behind transition `s` that bring eq. (15)'s exchange `x_acc`
    /// into `[x0, L + p1]` (along the direction of travel `dir`, `L = dir l > 0` the pivot
    /// distance, `p1` the
    /// next apex's position): with `x_acc = k^2 dE / L + L / 2`, `dE = E1 - E0`,
    /// * `x_acc >= x0` holds for `L >= x0 + sqrt(x0^2 - 2 k^2 dE)` (always if the root is
    ///   imaginary), `x_acc <= L + p1` for `L >= -p1 + sqrt(p1^2 + 2 k^2 dE)`;
    /// * for a fixed `L`, `dE` in `[L (x0 - L/2), L (p1 + L/2)] / k^2`, whence the apex speed
    ///   of the step's apex (or, for the capture transition, of the last step's apex).
    ///
    /// The step's `length` moves `L` one for one (the start and stop shifts aside).
    fn ratio_hint(
        &self,
        command: &WalkCommand,
        s: usize,
        (x0, v0): (f64, f64),
        (dir, l): (f64, f64),
        to: &ApexSpec,
    ) -> RatioHint {
        let lipm = self.lipm();
        let k2 = lipm.time_constant().powi(2);
        let n = command.steps.len();
        let j = s.min(n - 1);
        let step = &command.steps[j];
        let lp = dir * l;
        let (x0p, p1p) = (dir * x0, dir * to.position);
        let (e0, e1) = (lipm.orbital_energy(x0, v0), to.energy(lipm));
        let de = e1 - e0;
        let root = |a: f64, disc: f64| if disc >= 0.0 { a + disc.sqrt() } else { 0.0 };
        let l_min = root(x0p, x0p * x0p - 2.0 * k2 * de)
            .max(root(-p1p, p1p * p1p + 2.0 * k2 * de))
            .max(0.0);
        let length_min = (l_min - (lp - step.length.abs())).max(0.0);
        let (lo, hi) = (lp * (x0p - 0.5 * lp) / k2, lp * (p1p + 0.5 * lp) / k2);
        // v^2 = 2 E + x^2 / k^2 at the apex position x.
        let speeds = |e_min: f64, e_max: f64, x: f64| {
            let (a, b) = (2.0 * e_min + x * x / k2, 2.0 * e_max + x * x / k2);
            if b > 1e-12 && step.apex_velocity != 0.0 {
                Interval::new(a.max(0.0).sqrt(), b.sqrt())
            } else {
                Interval::new(1.0, 0.0)
            }
        };
        let speed_range = if s < n {
            speeds(e0 + lo, e0 + hi, to.position)
        } else {
            speeds(e1 - hi, e1 - lo, x0)
        };
        RatioHint {
            known: lp > 0.0 && de.is_finite(),
            step: j,
            length: step.length.abs(),
            length_range: Interval::new(length_min, self.config().limits.max_stride),
            speed: step.apex_velocity.abs(),
            speed_range,
        }
    }

    /// The sagittal constant-ZMP pieces of the plan: rest, then one per support from its
    /// exchange, and rest over the capture foot from the final exchange `e_f`.
    pub(super) fn sagittal_pivots(&self, n: usize, origin: Origin<'_>, plan: &mut Stage1Plan) {
        let sup = &plan.supports;
        let trs = &plan.transitions;
        let e_f = sup[n + 2].exchange;
        match origin {
            Origin::Standing => {
                plan.pivots_x.push(PivotSegment::rest(0.0, 0.0));
                plan.pivots_x.push(PivotSegment {
                    start: sup[0].exchange,
                    zmp: sup[0].pivot,
                    position: 0.0,
                    velocity: 0.0,
                });
            }
            Origin::Moving { state, .. } => plan.pivots_x.push(PivotSegment {
                start: state.time,
                zmp: sup[0].pivot,
                position: state.com[0],
                velocity: state.com_velocity[0],
            }),
        }
        for s in 1..=n + 1 {
            plan.pivots_x.push(PivotSegment {
                start: sup[s].exchange,
                zmp: sup[s].pivot,
                position: sup[s - 1].pivot + trs[s - 1].x_acc,
                velocity: trs[s - 1].exchange_velocity,
            });
        }
        plan.pivots_x.push(PivotSegment::rest(e_f, sup[n + 1].x));
    }
}
