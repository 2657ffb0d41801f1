//! The planner and its output.

use super::config::Stage1Config;
use super::coronal::{self, LateralTarget};
use super::lipm::Lipm;
use super::references;
use super::restart::{Stage1State, SwingPolynomial};
use super::sagittal::{self, ApexSpec, Transition};
use super::start_stop;
use super::PlanError;
use crate::command::{Interval, Side, WalkCommand};
use crate::math::Vec3;
use crate::regen::RegenError;

/// Most samples a plan may have (a guard against absurd inputs, ~28 h at 10 ms).
pub const MAX_SAMPLES: usize = 10_000_000;

/// Support phase of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Only the left foot is on the ground.
    LeftSupport,
    /// Only the right foot is on the ground.
    RightSupport,
    /// Both feet are on the ground.
    DoubleSupport,
}

/// One foot placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// Which foot.
    pub side: Side,
    /// Sole centre on the ground (m, world).
    pub position: Vec3,
    /// When the foot lands here (s); 0 for the standing feet.
    pub touchdown: f64,
    /// When it lifts off (s); the pattern's duration for the final feet.
    pub liftoff: f64,
}

/// What a step is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StepKind {
    /// A step of the command.
    Command,
    /// The capture step appended by the planner: the CoM comes to rest over it.
    Capture,
    /// The closing step: the trailing foot comes beside the capture foot.
    Closing,
}

/// Which limit clamped a lateral placement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClampKind {
    /// The foot would have been closer to (or across) the stance foot than `min_step_width`.
    MinWidth,
    /// The foot would have been farther than `max_step_width`.
    MaxWidth,
}

/// A lateral placement moved to the step limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clamp {
    /// The step index.
    pub step: usize,
    /// The limit.
    pub kind: ClampKind,
    /// World `y` the limit-cycle placement asked for (m).
    pub requested: f64,
    /// World `y` used (m).
    pub applied: f64,
}

/// Per-step results. For step `j` (placing foot `j`): the transition into its apex and its
/// single support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Command, capture or closing step.
    pub kind: StepKind,
    /// Single-support time of the LIPM on this foot (s), exchange to exchange; 0 for the
    /// closing step. The foot-only single support is `t_ss - double_support`.
    pub t_ss: f64,
    /// Time of the LIPM exchange onto this foot (s).
    pub exchange_time: f64,
    /// Time of the apex over this foot (s); the instant of rest for the capture step, `None` for
    /// the closing step.
    pub apex_time: Option<f64>,
    /// Acceleration distance on the previous support before the exchange onto this foot (m).
    pub x_acc: f64,
    /// Deceleration distance from the exchange to this foot's support point (m).
    pub x_dec: f64,
    /// `r = x_acc / (x_acc + x_dec)`, eq. (15).
    pub r: f64,
    /// The lateral placement clamp, if any.
    pub clamp: Option<ClampKind>,
}

/// A constant-ZMP piece of the LIPM motion along one axis: from `start` on, the CoM follows
/// `x'' = (x - zmp) / k^2` from `(position, velocity)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PivotSegment {
    /// Start time (s).
    pub start: f64,
    /// ZMP (support point) of the piece (m, world).
    pub zmp: f64,
    /// CoM position at `start` (m, world).
    pub position: f64,
    /// CoM velocity at `start` (m/s).
    pub velocity: f64,
}

/// Per-support scratch of the planner.
#[derive(Debug, Clone, Copy, Default)]
struct SupportScratch {
    side: f64,
    x: f64,
    y: f64,
    pivot: f64,
    t_ss: f64,
    exchange: f64,
    w: f64,
    v: f64,
}

/// How support 0's motion starts.
#[derive(Debug, Clone, Copy)]
enum Origin<'a> {
    /// Standing at rest with both feet at `x = 0`: a new walk ([`Planner::plan_into`]).
    Standing,
    /// A single support in progress, leaving its support in direction `exit_dir`
    /// ([`Planner::plan_from_state_into`]).
    Moving {
        state: &'a Stage1State,
        exit_dir: f64,
    },
}

/// The output of stage 1. Buffers are reused by [`Planner::plan_into`]: once they have grown to
/// a pattern's size, planning a pattern of at most that size allocates nothing.
///
/// The sampled references all have the same length `N`, sample `i` at `t[i] = i dt`.
///
/// `clone_from` reuses the destination's buffers (no allocation when they are large enough).
#[derive(Debug, Default)]
pub struct Stage1Plan {
    /// Footsteps in time order: the two standing feet (first the one that swings first), the
    /// command's feet, the capture foot and the closing foot.
    pub footsteps: Vec<Footstep>,
    /// Per step (command steps, capture, closing).
    pub steps: Vec<StepInfo>,
    /// Lateral placements moved to the limits.
    pub clamps: Vec<Clamp>,
    /// Sagittal ZMP shift at the start (m, against the direction of travel).
    pub start_zmp_shift: f64,
    /// Sagittal ZMP shift at the stop (m, along the direction of travel).
    pub stop_zmp_shift: f64,
    /// Duration of the pattern (s), the last sample's time.
    pub duration: f64,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// CoM position (m, world; `z` is the CoM height).
    pub com: Vec<Vec3>,
    /// CoM velocity (m/s).
    pub com_vel: Vec<Vec3>,
    /// CoM acceleration (m/s^2).
    pub com_acc: Vec<Vec3>,
    /// Left sole centre (m).
    pub left_foot: Vec<Vec3>,
    /// Left sole velocity (m/s).
    pub left_foot_vel: Vec<Vec3>,
    /// Left sole acceleration (m/s^2).
    pub left_foot_acc: Vec<Vec3>,
    /// Right sole centre (m).
    pub right_foot: Vec<Vec3>,
    /// Right sole velocity (m/s).
    pub right_foot_vel: Vec<Vec3>,
    /// Right sole acceleration (m/s^2).
    pub right_foot_acc: Vec<Vec3>,
    /// Filtered ZMP reference `[x, y]` (m).
    pub zmp_ref: Vec<[f64; 2]>,
    /// Support phase.
    pub phase: Vec<Phase>,
    /// Sagittal constant-ZMP pieces of the CoM motion (the LIPM schedule behind `com`).
    pub pivots_x: Vec<PivotSegment>,
    /// Lateral constant-ZMP pieces.
    pub pivots_y: Vec<PivotSegment>,
    /// Scratch: the raw ZMP of eq. (12) before filtering (used by the ZMP filter).
    zmp_raw: Vec<[f64; 2]>,
    /// Scratch: per-support state (used by the footstep planning).
    supports: Vec<SupportScratch>,
    /// Scratch: sagittal transitions between supports.
    transitions: Vec<Transition>,
    /// Scratch: apex of each support.
    apexes: Vec<ApexSpec>,
}

impl Clone for Stage1Plan {
    fn clone(&self) -> Self {
        let mut plan = Self::default();
        plan.clone_from(self);
        plan
    }

    fn clone_from(&mut self, src: &Self) {
        // Every field by name, so that a new one cannot be forgotten here.
        let Self {
            footsteps: _,
            steps: _,
            clamps: _,
            start_zmp_shift,
            stop_zmp_shift,
            duration,
            t: _,
            com: _,
            com_vel: _,
            com_acc: _,
            left_foot: _,
            left_foot_vel: _,
            left_foot_acc: _,
            right_foot: _,
            right_foot_vel: _,
            right_foot_acc: _,
            zmp_ref: _,
            phase: _,
            pivots_x: _,
            pivots_y: _,
            zmp_raw: _,
            supports: _,
            transitions: _,
            apexes: _,
        } = *src;
        macro_rules! copy {
            ($($f:ident),*) => {$(
                self.$f.clear();
                self.$f.extend_from_slice(&src.$f);
            )*};
        }
        copy!(
            footsteps,
            steps,
            clamps,
            t,
            com,
            com_vel,
            com_acc,
            left_foot,
            left_foot_vel,
            left_foot_acc,
            right_foot,
            right_foot_vel,
            right_foot_acc,
            zmp_ref,
            phase,
            pivots_x,
            pivots_y,
            zmp_raw,
            supports,
            transitions,
            apexes
        );
        self.start_zmp_shift = start_zmp_shift;
        self.stop_zmp_shift = stop_zmp_shift;
        self.duration = duration;
    }
}

impl Stage1Plan {
    /// A plan with room for `samples` samples and `steps` command steps.
    pub fn with_capacity(samples: usize, steps: usize) -> Self {
        let s = steps + 3;
        Self {
            footsteps: Vec::with_capacity(s + 1),
            steps: Vec::with_capacity(s),
            clamps: Vec::with_capacity(s),
            t: Vec::with_capacity(samples),
            com: Vec::with_capacity(samples),
            com_vel: Vec::with_capacity(samples),
            com_acc: Vec::with_capacity(samples),
            left_foot: Vec::with_capacity(samples),
            left_foot_vel: Vec::with_capacity(samples),
            left_foot_acc: Vec::with_capacity(samples),
            right_foot: Vec::with_capacity(samples),
            right_foot_vel: Vec::with_capacity(samples),
            right_foot_acc: Vec::with_capacity(samples),
            zmp_ref: Vec::with_capacity(samples),
            phase: Vec::with_capacity(samples),
            pivots_x: Vec::with_capacity(s + 3),
            pivots_y: Vec::with_capacity(s + 6),
            zmp_raw: Vec::with_capacity(samples),
            supports: Vec::with_capacity(s),
            transitions: Vec::with_capacity(s),
            apexes: Vec::with_capacity(s),
            ..Self::default()
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    fn clear(&mut self) {
        self.footsteps.clear();
        self.steps.clear();
        self.clamps.clear();
        self.t.clear();
        self.com.clear();
        self.com_vel.clear();
        self.com_acc.clear();
        self.left_foot.clear();
        self.left_foot_vel.clear();
        self.left_foot_acc.clear();
        self.right_foot.clear();
        self.right_foot_vel.clear();
        self.right_foot_acc.clear();
        self.zmp_ref.clear();
        self.phase.clear();
        self.pivots_x.clear();
        self.pivots_y.clear();
        self.zmp_raw.clear();
        self.supports.clear();
        self.transitions.clear();
        self.apexes.clear();
        self.start_zmp_shift = 0.0;
        self.stop_zmp_shift = 0.0;
        self.duration = 0.0;
    }
}

impl Stage1Plan {
    /// Joins `old` (kept before sample `sample`) and `new` (a plan from the state at that
    /// sample, [`Planner::plan_from_state_into`]) into `self`: the plan of the whole
    /// regenerated walk. `support_footstep` is the index in `old.footsteps` of the support
    /// foot at the connection and `step` the step in progress there (the first of `new`).
    ///
    /// Samples before `sample` and pivot segments starting before `new`'s first come from
    /// `old`; footsteps up to the support foot (its lift-off from `new`) and steps before `step`
    /// too; the rest from `new`, with its step indices shifted by `step`. Reuses the buffers.
    pub(crate) fn join_from(
        &mut self,
        old: &Stage1Plan,
        new: &Stage1Plan,
        sample: usize,
        support_footstep: usize,
        step: usize,
    ) {
        self.clear();
        self.footsteps
            .extend_from_slice(&old.footsteps[..=support_footstep]);
        if let (Some(last), Some(replanned)) = (self.footsteps.last_mut(), new.footsteps.get(1)) {
            last.liftoff = replanned.liftoff;
        }
        self.footsteps
            .extend_from_slice(new.footsteps.get(2..).unwrap_or(&[]));
        self.steps
            .extend_from_slice(&old.steps[..step.min(old.steps.len())]);
        self.steps.extend_from_slice(&new.steps);
        self.clamps
            .extend(old.clamps.iter().filter(|c| c.step < step).copied());
        self.clamps.extend(new.clamps.iter().map(|c| Clamp {
            step: c.step + step,
            ..*c
        }));
        self.start_zmp_shift = old.start_zmp_shift;
        self.stop_zmp_shift = new.stop_zmp_shift;
        self.duration = new.duration;
        let k = sample.min(old.len());
        macro_rules! join {
            ($($field:ident),*) => {$(
                self.$field.extend_from_slice(&old.$field[..k]);
                self.$field.extend_from_slice(&new.$field);
            )*};
        }
        join!(
            t,
            com,
            com_vel,
            com_acc,
            left_foot,
            left_foot_vel,
            left_foot_acc,
            right_foot,
            right_foot_vel,
            right_foot_acc,
            zmp_ref,
            phase,
            zmp_raw
        );
        let t_c = new.pivots_x.first().map_or(f64::INFINITY, |p| p.start);
        self.pivots_x
            .extend(old.pivots_x.iter().filter(|p| p.start < t_c).copied());
        self.pivots_x.extend_from_slice(&new.pivots_x);
        let t_c = new.pivots_y.first().map_or(f64::INFINITY, |p| p.start);
        self.pivots_y
            .extend(old.pivots_y.iter().filter(|p| p.start < t_c).copied());
        self.pivots_y.extend_from_slice(&new.pivots_y);
    }
}

/// The stage-1 planner: a validated configuration. Immutable and `Sync`; one planner can fill
/// many plans.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planner {
    config: Stage1Config,
    lipm: Lipm,
}

/// Largest start/stop ZMP shift as a fraction of the sole length.
const MAX_SHIFT_FRACTION: f64 = 0.4;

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

fn finite_or(value: f64, step: usize, what: &'static str) -> Result<f64, PlanError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlanError::Numerical { step, what })
    }
}

impl Planner {
    /// A planner for `config`, validated.
    pub fn new(config: Stage1Config) -> Result<Self, PlanError> {
        config.validate()?;
        Ok(Self {
            config,
            lipm: Lipm::new(config.com_height, config.gravity),
        })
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
        self.plan_sagittal(command, Origin::Standing, plan)?;
        self.plan_coronal(command, Origin::Standing, plan)?;
        self.sample(plan, 0, None)
    }

    /// Plans `command` from a single support in progress (paper 5.1) into `plan`, reusing its
    /// buffers; on error `plan` holds partial results.
    ///
    /// The command's first step is the step in progress: it places the swinging foot
    /// (`command.first_swing` must be it), measured from the support foot. The support point
    /// stays where it is, so the CoM keeps its position, velocity and acceleration at
    /// `state.time`:
    /// * sagittal: the exchange onto the first step's foot follows from eq. (15) with the CoM
    ///   state relative to the support point; the ratio must put the exchange ahead of the
    ///   CoM, `r >= x0 / x_sl` ([`PlanError::RatioOutOfRange`]; the paper's `r > |x0 / x_sl|`
    ///   is this check for a CoM already past the support point). The CoM leaves the support
    ///   in the direction of its divergent component `x0 + k x0'`. The remaining single
    ///   support is the time to that exchange; later steps are planned apex to apex as in
    ///   [`Planner::plan_into`], then the capture and closing steps.
    /// * coronal: the lateral state at the coming exchange follows from eqs. (2)-(3) over the
    ///   remaining single support, and the placements from it as in a new walk (paper 5.1 B),
    ///   so the first foot's lateral position adapts by itself to the new timing.
    /// * the swing foot follows a [`SwingPolynomial`] from its state to the new landing,
    ///   refused when it would be too short, fast or abrupt ([`super::SwingLimits`]).
    ///
    /// The plan covers the samples from the first sample time at or after `state.time`
    /// (`t[0]`, absolute times) to the end; `footsteps` starts with `state.swing_origin` and
    /// `state.support` (its lift-off replaced), and step indices (in `steps`, `clamps` and
    /// errors) count from the command's first step.
    pub fn plan_from_state_into(
        &self,
        state: &Stage1State,
        command: &WalkCommand,
        plan: &mut Stage1Plan,
    ) -> Result<(), RegenError> {
        plan.clear();
        self.check_command(command)?;
        let values = [
            state.time,
            state.pivot[0],
            state.pivot[1],
            state.com[0],
            state.com[1],
            state.com_velocity[0],
            state.com_velocity[1],
            state.support.touchdown,
            state.swing_origin.liftoff,
        ];
        let vectors = [
            state.support.position,
            state.swing_origin.position,
            state.swing_position,
            state.swing_velocity,
            state.swing_acceleration,
        ];
        if !(values.iter().all(|v| v.is_finite())
            && vectors.iter().all(|v| v.iter().all(|x| x.is_finite())))
        {
            return Err(PlanError::NotFinite { name: "state" }.into());
        }
        let swing = state.support.side.other();
        if state.swing_origin.side != swing {
            return Err(PlanError::Parameter {
                name: "state.swing_origin.side",
                value: f64::NAN,
                expected: "the foot other than state.support.side",
            }
            .into());
        }
        if command.first_swing != swing {
            return Err(RegenError::SwingSide {
                expected: swing,
                got: command.first_swing,
            });
        }
        if !(state.swing_origin.liftoff < state.time && state.support.touchdown < state.time) {
            return Err(RegenError::InDoubleSupport { time: state.time });
        }
        let k = self.lipm.time_constant();
        let xi = state.com[0] - state.pivot[0] + k * state.com_velocity[0];
        if !(xi.abs() > 1e-9) {
            // The CoM comes to rest over the support point: it never leaves it.
            return Err(PlanError::ApexUnreachable { step: 0 }.into());
        }
        let origin = Origin::Moving {
            state,
            exit_dir: xi.signum(),
        };
        self.plan_sagittal(command, origin, plan)?;
        self.plan_coronal(command, origin, plan)?;
        let landing = plan.footsteps[2];
        let polynomial = SwingPolynomial::new(
            &self.config.swing_limits,
            state.time,
            &state.swing_position,
            &state.swing_velocity,
            &state.swing_acceleration,
            landing.touchdown,
            &landing.position,
        )?;
        let k0 = (state.time / self.config.dt - 1e-9).ceil().max(0.0) as usize;
        Ok(self.sample(plan, k0, Some(&polynomial))?)
    }

    /// The checks of [`WalkCommand::validate`], then the step limits of the robot.
    fn check_command(&self, command: &WalkCommand) -> Result<(), PlanError> {
        command.validate()?;
        let lim = &self.config.limits;
        for (j, s) in command.steps.iter().enumerate() {
            step_check(
                j,
                "length",
                s.length,
                Interval::new(0.0, lim.max_stride),
                " (0 to the robot's max_stride)",
            )?;
            step_check(
                j,
                "width",
                s.width,
                Interval::new(lim.min_step_width, lim.max_step_width),
                " (the robot's min_step_width to max_step_width)",
            )?;
        }
        Ok(())
    }

    /// Sagittal chain: foot `x`, support points, transitions and single-support times.
    fn plan_sagittal(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let cfg = &self.config;
        let lipm = &self.lipm;
        let n = command.steps.len();
        let max_shift = 0.5 * cfg.sole_length;
        let sup = &mut plan.supports;
        let apexes = &mut plan.apexes;
        let trs = &mut plan.transitions;

        // Apexes of the command steps (supports 1..=n) and the feet along x.
        let mut first_dir = 0.0;
        let mut x_prev = match origin {
            Origin::Standing => 0.0,
            Origin::Moving { state, .. } => state.support.position.x,
        };
        let mut exit_prev = 0.0;
        sup.push(SupportScratch::default()); // support 0, filled below
        apexes.push(ApexSpec::turn_around(0.0, 0.0)); // placeholder for support 0
        for (j, s) in command.steps.iter().enumerate() {
            let apex = ApexSpec::from_command(j, s.apex_velocity, s.apex_offset, max_shift)?;
            if j == 0 {
                first_dir = apex.entry_dir;
            } else if apex.entry_dir != exit_prev {
                return Err(PlanError::DirectionReversal { step: j });
            }
            let x = x_prev + apex.entry_dir * s.length;
            sup.push(SupportScratch {
                x,
                pivot: x + apex.pivot_shift,
                ..SupportScratch::default()
            });
            apexes.push(apex);
            x_prev = x;
            exit_prev = apex.exit_dir;
        }
        let last = command.steps[n - 1];
        let k = lipm.time_constant();
        let shift_cap = MAX_SHIFT_FRACTION * cfg.sole_length;
        let default_shift = 0.25 * cfg.sole_length;
        let choose_shift = |l_eff: f64, apex: &ApexSpec| -> f64 {
            if apex.velocity == 0.0 || !(l_eff > 0.0) {
                return default_shift;
            }
            let t_nom = sagittal::nominal_single_support(lipm, l_eff, apex.velocity);
            start_stop::start_shift(lipm, l_eff, apex.energy(lipm), t_nom)
                .map_or(default_shift, |b| b.clamp(1e-3 * k, shift_cap))
        };

        // Support 0: the standing foot, its ZMP shifted back by b0; or the support in progress.
        let b0 = match origin {
            Origin::Standing => {
                let a1 = apexes[1];
                let b0 = choose_shift(first_dir * sup[1].pivot, &a1);
                sup[0].pivot = -first_dir * b0;
                plan.start_zmp_shift = b0;
                b0
            }
            Origin::Moving { state, .. } => {
                sup[0].x = state.support.position.x;
                sup[0].pivot = state.pivot[0];
                0.0
            }
        };

        // Capture support n + 1: foot one more step ahead, ZMP shifted forward by b1.
        let dir_c = exit_prev;
        let xc = x_prev + dir_c * last.length;
        let an = apexes[n];
        let b1 = choose_shift(dir_c * (xc - sup[n].pivot), &an);
        apexes.push(ApexSpec::turn_around(dir_c * b1, -dir_c * b1));
        sup.push(SupportScratch {
            x: xc,
            pivot: xc + dir_c * b1,
            ..SupportScratch::default()
        });
        plan.stop_zmp_shift = b1;
        // Closing support n + 2: beside the capture foot.
        sup.push(SupportScratch {
            x: xc,
            pivot: xc,
            ..SupportScratch::default()
        });

        // Transitions s -> s + 1 for s = 0..=n; transition s targets step s.
        for s in 0..=n {
            let (x0, v0, exit) = if s == 0 {
                match origin {
                    Origin::Standing => (first_dir * b0, 0.0, first_dir),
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
            let tr = sagittal::transition(lipm, x0, v0, exit, l, &apexes[s + 1], s)?;
            finite_or(tr.time_to_exchange + tr.time_to_apex, s, "exchange time")?;
            trs.push(tr);
        }
        // Single-support times of supports 0..=n+1.
        for (s, sp) in sup.iter_mut().enumerate().take(n + 2) {
            let t = match s {
                0 => trs[0].time_to_exchange,
                s if s == n + 1 => trs[n].time_to_apex,
                s => trs[s - 1].time_to_apex + trs[s].time_to_exchange,
            };
            // The remaining single support of a support in progress is checked by its swing.
            let in_progress = s == 0 && matches!(origin, Origin::Moving { .. });
            if !(t > cfg.double_support || in_progress) {
                return Err(PlanError::SingleSupportTooShort {
                    step: s,
                    t_ss: t,
                    double_support: cfg.double_support,
                });
            }
            sp.t_ss = t;
        }
        Ok(())
    }

    /// Lateral start, placements (with clamps), stop, footsteps and step infos.
    fn plan_coronal(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) -> Result<(), PlanError> {
        let cfg = &self.config;
        let lipm = &self.lipm;
        let n = command.steps.len();
        let lim = &cfg.limits;
        let c = 0.5 * cfg.foot_separation;
        let first_support = command.first_swing.other();
        let sigma0 = first_support.sign();
        let sup = &mut plan.supports;
        for (s, sp) in sup.iter_mut().enumerate() {
            sp.side = if s % 2 == 0 { sigma0 } else { -sigma0 };
        }
        let width = |s: usize| -> f64 {
            if s == 0 || s == n + 2 {
                cfg.foot_separation
            } else {
                command.steps[(s - 1).min(n - 1)].width
            }
        };
        let target_y = |s: usize| -> f64 {
            command.steps[(s - 1).min(n - 1)]
                .lateral_target
                .unwrap_or(0.0)
        };

        match origin {
            Origin::Standing => {
                // Start: from rest on the walking line to the line with the limit-cycle
                // velocity.
                let t0 = sup[0].t_ss;
                let v_star = coronal::limit_cycle_velocity(lipm, sigma0, c, t0);
                let (ta, tb) =
                    start_stop::two_pivot_to_rest(lipm, 0.0, -v_star, -sigma0 * c, sigma0 * c)
                        .ok_or(PlanError::StartStop {
                            step: 0,
                            which: "start",
                        })?;
                let t_w = cfg.rest_time;
                let (w_mid, v_mid) = lipm.propagate_about(sigma0 * c, 0.0, 0.0, tb);
                let (w0, v0) = lipm.propagate_about(-sigma0 * c, w_mid, v_mid, ta);
                sup[0].y = sigma0 * c;
                sup[0].exchange = t_w + ta + tb;
                sup[0].w = w0;
                sup[0].v = v0;
                plan.pivots_y.push(PivotSegment {
                    start: 0.0,
                    zmp: 0.0,
                    position: 0.0,
                    velocity: 0.0,
                });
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
                // The state now; its exchange is the connection (5.1 B).
                sup[0].y = state.pivot[1];
                sup[0].exchange = state.time;
                sup[0].w = state.com[1];
                sup[0].v = state.com_velocity[1];
            }
        }
        for s in 1..=n + 2 {
            sup[s].exchange = sup[s - 1].exchange + sup[s - 1].t_ss;
            finite_or(sup[s].exchange, s, "exchange time")?;
        }

        // Placements: at each exchange the next two feet, the first of them committed.
        let t_f = sup[n + 1].t_ss;
        for s in 0..=n + 1 {
            let cur = sup[s];
            let (w1, v1) = coronal::step_state(lipm, cur.y, cur.w, cur.v, cur.t_ss);
            sup[s + 1].w = w1;
            sup[s + 1].v = v1;
            let next_side = sup[s + 1].side;
            if s <= n {
                let desired = if s < n {
                    let (t1, t2) = (sup[s + 1].t_ss, sup[s + 2].t_ss);
                    let target = if s + 3 <= n + 1 {
                        let ts = sup[s + 3].side;
                        LateralTarget::World {
                            y: target_y(s + 3),
                            velocity: coronal::limit_cycle_velocity(
                                lipm,
                                ts,
                                0.5 * width(s + 3),
                                sup[s + 3].t_ss,
                            ),
                        }
                    } else {
                        let sf = sup[n + 2].side;
                        LateralTarget::RelativeToSecond {
                            offset: sf * c,
                            velocity: coronal::limit_cycle_velocity(lipm, sf, c, t_f),
                        }
                    };
                    coronal::place_two_steps(lipm, w1, v1, t1, t2, target).0
                } else {
                    let sf = sup[n + 2].side;
                    let vt = coronal::limit_cycle_velocity(lipm, sf, c, t_f);
                    coronal::place_one_step(lipm, w1, v1, sup[s + 1].t_ss, vt)
                };
                finite_or(desired, s, "lateral placement")?;
                let rel = next_side * (desired - cur.y);
                let (applied, kind) = if rel < lim.min_step_width {
                    (
                        cur.y + next_side * lim.min_step_width,
                        Some(super::ClampKind::MinWidth),
                    )
                } else if rel > lim.max_step_width {
                    (
                        cur.y + next_side * lim.max_step_width,
                        Some(super::ClampKind::MaxWidth),
                    )
                } else {
                    (desired, None)
                };
                if let Some(kind) = kind {
                    plan.clamps.push(Clamp {
                        step: s,
                        kind,
                        requested: desired,
                        applied,
                    });
                }
                sup[s + 1].y = applied;
            } else {
                sup[s + 1].y = cur.y + next_side * cfg.foot_separation;
            }
            // The CoM stays on the inner side of the support foot: y - Y has one zero at most
            // over a single support (a e^(t/k) + b e^(-t/k)), so the ends suffice.
            if !(cur.side * (cur.w - cur.y) < 0.0 && cur.side * (w1 - cur.y) < 0.0) {
                return Err(PlanError::CoMCrossesFoot {
                    step: s.saturating_sub(1),
                });
            }
        }

        // Stop: from the last exchange to rest over the midpoint of the final feet.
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
        plan.pivots_y.push(PivotSegment {
            start: e_f + sa + sb,
            zmp: q,
            position: q,
            velocity: 0.0,
        });
        let duration = e_f + sa + sb + cfg.rest_time;
        finite_or(duration, n + 1, "duration")?;
        let samples = (duration / cfg.dt).ceil() + 1.0;
        if !(samples <= MAX_SAMPLES as f64) {
            return Err(PlanError::TooManySamples {
                samples,
                max: MAX_SAMPLES,
            });
        }
        plan.duration = (samples - 1.0) * cfg.dt;

        // Sagittal pieces.
        let trs = &plan.transitions;
        match origin {
            Origin::Standing => {
                plan.pivots_x.push(PivotSegment {
                    start: 0.0,
                    zmp: 0.0,
                    position: 0.0,
                    velocity: 0.0,
                });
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
        plan.pivots_x.push(PivotSegment {
            start: e_f,
            zmp: sup[n + 1].x,
            position: sup[n + 1].x,
            velocity: 0.0,
        });

        // Footsteps and step infos.
        let half_ds = 0.5 * cfg.double_support;
        let swing_first = command.first_swing;
        match origin {
            Origin::Standing => {
                plan.footsteps.push(Footstep {
                    side: swing_first,
                    position: Vec3::new(0.0, -sigma0 * c, 0.0),
                    touchdown: 0.0,
                    liftoff: sup[0].exchange + half_ds,
                });
                plan.footsteps.push(Footstep {
                    side: first_support,
                    position: Vec3::new(0.0, sup[0].y, 0.0),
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
            plan.footsteps.push(Footstep {
                side,
                position: Vec3::new(sup[s].x, sup[s].y, 0.0),
                touchdown: sup[s].exchange - half_ds,
                liftoff,
            });
            let j = s - 1;
            let kind = if j < n {
                StepKind::Command
            } else if j == n {
                StepKind::Capture
            } else {
                StepKind::Closing
            };
            let clamp = plan.clamps.iter().find(|c| c.step == j).map(|c| c.kind);
            let info = if j <= n {
                let tr = &trs[j];
                StepInfo {
                    kind,
                    t_ss: sup[s].t_ss,
                    exchange_time: sup[s].exchange,
                    apex_time: Some(sup[s].exchange + tr.time_to_apex),
                    x_acc: tr.x_acc,
                    x_dec: tr.x_dec,
                    r: tr.r,
                    clamp,
                }
            } else {
                StepInfo {
                    kind,
                    t_ss: 0.0,
                    exchange_time: sup[s].exchange,
                    apex_time: None,
                    x_acc: 0.0,
                    x_dec: 0.0,
                    r: 0.0,
                    clamp,
                }
            };
            plan.steps.push(info);
        }
        Ok(())
    }

    /// Samples CoM, feet, phase and ZMP at `dt`, from sample `k0` (time `k0 dt`) to the end.
    /// `first_swing` replaces the rest-to-rest swing from `footsteps[0]` to `footsteps[2]`.
    fn sample(
        &self,
        plan: &mut Stage1Plan,
        k0: usize,
        first_swing: Option<&SwingPolynomial>,
    ) -> Result<(), PlanError> {
        let cfg = &self.config;
        let lipm = &self.lipm;
        let k2 = lipm.time_constant().powi(2);
        let count = (plan.duration / cfg.dt).round() as usize + 1;
        let (mut ix, mut iy) = (0usize, 0usize);
        // Per side: index of the footstep the foot stands on (same side = same parity).
        let mut foot_idx = [0usize, 1usize];
        let nf = plan.footsteps.len();
        for i in k0..count {
            let t = i as f64 * cfg.dt;
            while ix + 1 < plan.pivots_x.len() && plan.pivots_x[ix + 1].start <= t {
                ix += 1;
            }
            while iy + 1 < plan.pivots_y.len() && plan.pivots_y[iy + 1].start <= t {
                iy += 1;
            }
            let sx = plan.pivots_x[ix];
            let sy = plan.pivots_y[iy];
            let (x, vx, ax) = lipm.sample_about(sx.zmp, sx.position, sx.velocity, t - sx.start);
            let (y, vy, ay) = lipm.sample_about(sy.zmp, sy.position, sy.velocity, t - sy.start);
            plan.t.push(t);
            plan.com.push(Vec3::new(x, y, cfg.com_height));
            plan.com_vel.push(Vec3::new(vx, vy, 0.0));
            plan.com_acc.push(Vec3::new(ax, ay, 0.0));
            // Eq. (12).
            plan.zmp_raw.push([x - k2 * ax, y - k2 * ay]);

            let mut on_ground = [true; 2];
            let mut feet = [(Vec3::zeros(), Vec3::zeros(), Vec3::zeros()); 2];
            for (f, idx) in foot_idx.iter_mut().enumerate() {
                loop {
                    let cur = plan.footsteps[*idx];
                    if t <= cur.liftoff || *idx + 2 >= nf {
                        feet[f] = (cur.position, Vec3::zeros(), Vec3::zeros());
                        break;
                    }
                    let next = plan.footsteps[*idx + 2];
                    if t < next.touchdown {
                        feet[f] = match first_swing {
                            Some(swing) if *idx == 0 => swing.at(t),
                            _ => references::swing(
                                &cur.position,
                                &next.position,
                                cfg.swing_height,
                                cur.liftoff,
                                next.touchdown,
                                t,
                            ),
                        };
                        on_ground[f] = false;
                        break;
                    }
                    *idx += 2;
                }
            }
            // foot_idx[0] follows the first swing foot.
            let (first, second) = (feet[0], feet[1]);
            let (left, right, left_down, right_down) = match plan.footsteps[0].side {
                Side::Left => (first, second, on_ground[0], on_ground[1]),
                Side::Right => (second, first, on_ground[1], on_ground[0]),
            };
            plan.left_foot.push(left.0);
            plan.left_foot_vel.push(left.1);
            plan.left_foot_acc.push(left.2);
            plan.right_foot.push(right.0);
            plan.right_foot_vel.push(right.1);
            plan.right_foot_acc.push(right.2);
            plan.phase.push(match (left_down, right_down) {
                (true, false) => Phase::LeftSupport,
                (false, true) => Phase::RightSupport,
                _ => Phase::DoubleSupport,
            });
        }
        let h = references::filter_half_width(cfg.zmp_filter_window, cfg.dt);
        plan.zmp_ref.resize(plan.zmp_raw.len(), [0.0; 2]);
        references::filter_zmp(&plan.zmp_raw, h, &mut plan.zmp_ref);
        Ok(())
    }
}
