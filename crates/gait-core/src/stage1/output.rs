//! The output of stage 1: footsteps, per-step results, the LIPM schedule and the sampled
//! references, in one reusable [`Stage1Plan`].

use super::plan::SupportScratch;
use super::sagittal::{ApexSpec, Transition};
use crate::command::Side;
use crate::math::Vec3;

/// Invokes the macro `$m` with the names of [`Stage1Plan`]'s per-sample arrays.
macro_rules! with_sample_arrays {
    ($m:ident) => {
        $m!(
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
            left_foot_yaw,
            right_foot_yaw,
            waist_yaw,
            zmp_ref,
            phase,
            zmp_raw
        )
    };
}

/// Support phase of a sample (default: both feet on the ground).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Phase {
    /// Only the left foot is on the ground.
    LeftSupport,
    /// Only the right foot is on the ground.
    RightSupport,
    /// Both feet are on the ground.
    #[default]
    DoubleSupport,
}

/// One foot placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// Which foot.
    pub side: Side,
    /// Sole centre on the ground (m, world).
    pub position: Vec3,
    /// Heading of the sole about world z (rad; 0 along world x). The turns of the steps
    /// accumulate: it is not wrapped to `(-pi, pi]`.
    pub yaw: f64,
    /// The sole centre in the path coordinates of the plan that placed it (m,
    /// [`super::heading`]; `position`'s `x`, `y` for a walk without turns). With `position`
    /// and `yaw` it gives that plan's map from path coordinates to the world while the foot
    /// supports, which a regeneration from this foot continues.
    pub path: [f64; 2],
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
    /// ZMP (support point) of the piece (m, in the plan's path coordinates, one system over a
    /// regenerated walk: the world's for a walk without turns, [`super::heading`]).
    pub zmp: f64,
    /// CoM position at `start` (m, path coordinates).
    pub position: f64,
    /// CoM velocity at `start` (m/s).
    pub velocity: f64,
}

impl PivotSegment {
    /// At rest over `at` from `start` on (the ZMP under the CoM).
    pub fn rest(start: f64, at: f64) -> Self {
        Self {
            start,
            zmp: at,
            position: at,
            velocity: 0.0,
        }
    }
}

/// The output of stage 1. Buffers are reused by [`super::Planner::plan_into`]: once they have grown to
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
    /// Left sole yaw about world z, its rate and acceleration `[yaw, yaw', yaw'']` (rad,
    /// rad/s, rad/s^2): constant on the ground, the swing's quintic in the air.
    pub left_foot_yaw: Vec<[f64; 3]>,
    /// Same, right sole.
    pub right_foot_yaw: Vec<[f64; 3]>,
    /// Waist (and trunk) yaw `[yaw, yaw', yaw'']`: the mean of the feet yaws (C2 as they are).
    pub waist_yaw: Vec<[f64; 3]>,
    /// Filtered ZMP reference `[x, y]` (m).
    pub zmp_ref: Vec<[f64; 2]>,
    /// Support phase.
    pub phase: Vec<Phase>,
    /// Sagittal constant-ZMP pieces of the CoM motion (the LIPM schedule behind `com`).
    pub pivots_x: Vec<PivotSegment>,
    /// Lateral constant-ZMP pieces.
    pub pivots_y: Vec<PivotSegment>,
    /// Scratch: the raw ZMP of eq. (12) before filtering (used by the ZMP filter).
    pub(super) zmp_raw: Vec<[f64; 2]>,
    /// Scratch: per-support state (used by the footstep planning).
    pub(super) supports: Vec<SupportScratch>,
    /// Scratch: sagittal transitions between supports.
    pub(super) transitions: Vec<Transition>,
    /// Scratch: apex of each support.
    pub(super) apexes: Vec<ApexSpec>,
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
            left_foot_yaw: _,
            right_foot_yaw: _,
            waist_yaw: _,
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
            pivots_x,
            pivots_y,
            supports,
            transitions,
            apexes
        );
        with_sample_arrays!(copy);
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
            left_foot_yaw: Vec::with_capacity(samples),
            right_foot_yaw: Vec::with_capacity(samples),
            waist_yaw: Vec::with_capacity(samples),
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

    /// Writes every per-sample array over its capacity once ([`crate::math::prefault`]).
    pub(crate) fn prefault(&mut self) {
        macro_rules! prefault {
            ($($field:ident),*) => {$(
                crate::math::prefault(&mut self.$field, Default::default());
            )*};
        }
        with_sample_arrays!(prefault);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    pub(crate) fn clear(&mut self) {
        self.clear_schedule();
        macro_rules! clear {
            ($($field:ident),*) => {$(
                self.$field.clear();
            )*};
        }
        with_sample_arrays!(clear);
    }

    /// Clears everything but the per-sample arrays.
    fn clear_schedule(&mut self) {
        self.footsteps.clear();
        self.steps.clear();
        self.clamps.clear();
        self.pivots_x.clear();
        self.pivots_y.clear();
        self.supports.clear();
        self.transitions.clear();
        self.apexes.clear();
        self.start_zmp_shift = 0.0;
        self.stop_zmp_shift = 0.0;
        self.duration = 0.0;
    }
}

impl Stage1Plan {
    /// Step `j` (the one placing footstep `j + 2`): its length along the previous support
    /// foot's heading (m, path coordinates) and its mean speed, that length over the step's
    /// single support (m/s); `None` for a step the plan does not have or one without a single
    /// support (the closing step).
    pub fn step_length_and_speed(&self, j: usize) -> Option<(f64, f64)> {
        let (from, to) = (self.footsteps.get(j + 1)?, self.footsteps.get(j + 2)?);
        let t_ss = self.steps.get(j).map(|s| s.t_ss).filter(|t| *t > 0.0)?;
        let length = to.path[0] - from.path[0];
        Some((length, length / t_ss))
    }

    /// Joins `old` (kept before sample `sample`) and `new` (a plan from the state at that
    /// sample, [`super::Planner::plan_from_state_into`]) into `self`: the plan of the whole
    /// regenerated walk. `support_footstep` is the index in `old.footsteps` of the support
    /// foot at the connection and `step` the step in progress there (the first of `new`).
    ///
    /// Samples before `sample` and pivot segments starting before `new`'s first come from
    /// `old`; footsteps up to the support foot (its lift-off from `new`) and steps before `step`
    /// too; the rest from `new`, with its step indices shifted by `step`. Reuses the buffers.
    ///
    /// With `history` false the samples before `sample` are left to
    /// [`Stage1Plan::copy_history`] (a streamed regeneration copies them after its first
    /// samples are final): only those beyond what the buffers already hold are copied now,
    /// so that every array has its length.
    pub(crate) fn join_from(
        &mut self,
        old: &Stage1Plan,
        new: &Stage1Plan,
        sample: usize,
        support_footstep: usize,
        step: usize,
        history: bool,
    ) {
        let k = sample.min(old.len());
        macro_rules! join {
            ($($field:ident),*) => {$(
                if history {
                    self.$field.clear();
                } else {
                    self.$field.truncate(k);
                }
                let have = self.$field.len();
                self.$field.extend_from_slice(&old.$field[have..k]);
                self.$field.extend_from_slice(&new.$field);
            )*};
        }
        with_sample_arrays!(join);
        self.clear_schedule();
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
        let t_c = new.pivots_x.first().map_or(f64::INFINITY, |p| p.start);
        self.pivots_x
            .extend(old.pivots_x.iter().filter(|p| p.start < t_c).copied());
        self.pivots_x.extend_from_slice(&new.pivots_x);
        let t_c = new.pivots_y.first().map_or(f64::INFINITY, |p| p.start);
        self.pivots_y
            .extend(old.pivots_y.iter().filter(|p| p.start < t_c).copied());
        self.pivots_y.extend_from_slice(&new.pivots_y);
    }

    /// Copies the samples `samples` of `old` that [`Stage1Plan::join_from`] without its
    /// history left out (before the connection).
    pub(crate) fn copy_history(&mut self, old: &Stage1Plan, samples: std::ops::Range<usize>) {
        let h = samples.start..samples.end.min(old.len());
        macro_rules! copy {
            ($($field:ident),*) => {$(
                self.$field[h.clone()].copy_from_slice(&old.$field[h.clone()]);
            )*};
        }
        with_sample_arrays!(copy);
    }
}
