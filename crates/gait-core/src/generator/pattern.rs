//! The generator's output: a walking pattern.

use crate::command::Adjustment;
use crate::filter::PassStats;
use crate::math::Vec3;
use crate::regen::{ConnectionPoint, FilterStates};
use crate::stage1::{Footstep, Phase, Stage1Plan};

use super::{GeneratorId, PatternDynamics};

/// A walking pattern: the references and joint trajectories of every sample, with what the
/// filter did. Buffers are sized once ([`super::Generator::new_pattern`]) and refilled.
///
/// Positions are world-frame (m). Joint trajectories follow Pinocchio's free-flyer convention
/// ([`crate::multibody::model`]): `q` is `len * nq` row-major, `v` and `a` `len * nv`. Each
/// array is stored once: the stage-1 references (times, ZMP reference, feet, the LIPM CoM)
/// are [`Pattern::stage1`]'s, read through [`Pattern::t`], [`Pattern::zmp_reference`],
/// [`Pattern::left_foot`] and [`Pattern::right_foot`].
#[derive(Debug, Clone)]
pub struct Pattern {
    /// Sampling period (s).
    pub dt: f64,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
    /// Configurations.
    pub q: Vec<f64>,
    /// Velocities.
    pub v: Vec<f64>,
    /// Accelerations.
    pub a: Vec<f64>,
    /// Waist (base) position; its orientation is `q`'s (a yaw about world z,
    /// [`Pattern::waist_yaw`]).
    pub waist: Vec<Vec3>,
    /// Waist velocity.
    pub waist_velocity: Vec<Vec3>,
    /// Waist acceleration.
    pub waist_acceleration: Vec<Vec3>,
    /// Centre of mass of the multibody robot.
    pub com: Vec<Vec3>,
    /// Left hand frame position (the waist's position if the robot has no hands).
    pub left_hand: Vec<Vec3>,
    /// Right hand frame position.
    pub right_hand: Vec<Vec3>,
    /// Multibody ZMP of the final pattern.
    pub zmp_multibody: Vec<[f64; 2]>,
    /// Multibody ZMP of every pass, `passes.len() * len` samples (pass 0 is unfiltered).
    pub zmp_passes: Vec<[f64; 2]>,
    /// Largest and RMS ZMP error of every pass, pass 0 the unfiltered pattern.
    pub passes: Vec<PassStats>,
    /// The pass the pattern is: the best exact pass, never one worse than an earlier
    /// ([`crate::filter::FilterOutput::returned`]); the last one of a streamed regeneration.
    pub returned_pass: usize,
    /// Whether the returned pass met the filter's tolerance.
    pub converged: bool,
    /// The stage-1 plan: times, footsteps, phases, ZMP reference, feet, CoM of the pendulum.
    pub stage1: Stage1Plan,
    /// The filter's controller states of every pass and sample: where a regeneration from
    /// any sample starts (paper 5.2).
    pub filter_states: FilterStates,
    /// The generator that made the pattern (robot and configuration); a regeneration
    /// refuses a pattern of another ([`crate::regen::RegenError::OtherGenerator`]).
    pub generator: GeneratorId,
    /// Samples final: all of them ([`Pattern::len`]) except while a streamed regeneration
    /// ([`super::Generator::regenerate_start`]) is under way, when only [`Pattern::stage1`]
    /// and `connection` are whole and `q`, `v`, `a`, `com`, the hands and the per-sample
    /// arrays of [`Pattern::dynamics`] are final for samples `..ready` (its effort check once
    /// all are); right after `regenerate_start`, for `connection.sample..ready` only, the
    /// stage-1 samples included ([`Pattern::history_pending`]).
    pub ready: usize,
    /// Whether the samples before `connection.sample` are still to be copied from the pattern
    /// a streamed regeneration started from: [`super::Generator::regenerate_start`] returns
    /// once the first samples after the join are final and leaves this copy of the walk so
    /// far to the stream's next call ([`super::Generator::regenerate_until`], or its end), so
    /// that the first new samples do not wait for it. While true, only samples
    /// `connection.sample..ready` are final, and a regeneration from this pattern is refused
    /// ([`crate::regen::RegenError::HistoryPending`]). False otherwise.
    pub history_pending: bool,
    /// For a regenerated pattern ([`super::Generator::regenerate_into`]), where it joins the
    /// pattern it was regenerated from: samples before `connection.sample` are that
    /// pattern's, and [`Pattern::passes`] are the statistics of the regenerated samples only.
    /// `None` for a pattern generated from standing.
    pub connection: Option<ConnectionPoint>,
    /// Joint torques, the soles' wrenches and CoPs, and the effort check
    /// ([`PatternDynamics`]).
    pub dynamics: PatternDynamics,
    /// What the generator changed of the command to make it feasible (a velocity command's
    /// clamps and repairs, [`super::feasible`]); empty for a walk planned as given. For a
    /// regenerated pattern, those of the new command.
    pub adjustments: Vec<Adjustment>,
}

impl Pattern {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.stage1.t.len()
    }

    /// Whether the pattern has no samples.
    pub fn is_empty(&self) -> bool {
        self.stage1.t.is_empty()
    }

    /// Time of each sample (s).
    pub fn t(&self) -> &[f64] {
        &self.stage1.t
    }

    /// ZMP reference `x, y` of each sample (m).
    pub fn zmp_reference(&self) -> &[[f64; 2]] {
        &self.stage1.zmp_ref
    }

    /// Left sole centre of each sample (m).
    pub fn left_foot(&self) -> &[Vec3] {
        &self.stage1.left_foot
    }

    /// Right sole centre of each sample (m).
    pub fn right_foot(&self) -> &[Vec3] {
        &self.stage1.right_foot
    }

    /// Left sole yaw about world z `[yaw, yaw', yaw'']` of each sample (rad, rad/s, rad/s^2).
    pub fn left_foot_yaw(&self) -> &[[f64; 3]] {
        &self.stage1.left_foot_yaw
    }

    /// Right sole yaw `[yaw, yaw', yaw'']` of each sample.
    pub fn right_foot_yaw(&self) -> &[[f64; 3]] {
        &self.stage1.right_foot_yaw
    }

    /// Waist (and trunk) yaw `[yaw, yaw', yaw'']` of each sample: the mean of the feet yaws.
    pub fn waist_yaw(&self) -> &[[f64; 3]] {
        &self.stage1.waist_yaw
    }

    /// The footsteps, the two standing feet first.
    pub fn footsteps(&self) -> &[Footstep] {
        &self.stage1.footsteps
    }

    /// The support phase of each sample.
    pub fn phase(&self) -> &[Phase] {
        &self.stage1.phase
    }

    /// Configuration of sample `k`.
    pub fn q_at(&self, k: usize) -> &[f64] {
        &self.q[k * self.nq..(k + 1) * self.nq]
    }

    /// Velocity of sample `k`.
    pub fn v_at(&self, k: usize) -> &[f64] {
        &self.v[k * self.nv..(k + 1) * self.nv]
    }

    /// Acceleration of sample `k`.
    pub fn a_at(&self, k: usize) -> &[f64] {
        &self.a[k * self.nv..(k + 1) * self.nv]
    }

    /// The statistics of the returned pass ([`Pattern::returned_pass`]).
    pub fn returned_stats(&self) -> PassStats {
        self.passes
            .get(self.returned_pass)
            .copied()
            .unwrap_or_default()
    }

    /// The multibody ZMP of pass `pass`.
    pub fn zmp_of_pass(&self, pass: usize) -> &[[f64; 2]] {
        let n = self.len();
        &self.zmp_passes[pass * n..(pass + 1) * n]
    }

    /// Writes every per-sample buffer over its whole capacity once and leaves the pattern as
    /// it was. The operating system maps a buffer's memory at its first write, a page fault
    /// per 4 KiB page; a pattern whose buffers are first written in a control loop, as a
    /// walk grows longer than any before it, pays for that there (about a millisecond per
    /// few MB). A real-time user calls this once after [`super::Generator::new_pattern`]
    /// (the online walker does for its buffers); it writes the capacity's megabytes once.
    pub fn prefault(&mut self) {
        use crate::math::prefault;
        let p = self;
        for b in [&mut p.q, &mut p.v, &mut p.a] {
            prefault(b, 0.0);
        }
        for b in [
            &mut p.waist,
            &mut p.waist_velocity,
            &mut p.waist_acceleration,
            &mut p.com,
            &mut p.left_hand,
            &mut p.right_hand,
        ] {
            prefault(b, Vec3::zeros());
        }
        prefault(&mut p.zmp_multibody, [0.0; 2]);
        prefault(&mut p.zmp_passes, [0.0; 2]);
        let fs = &mut p.filter_states;
        for b in [
            &mut fs.pass1_x,
            &mut fs.pass1_y,
            &mut fs.corrections_x,
            &mut fs.corrections_y,
        ] {
            prefault(b, Default::default());
        }
        let d = &mut p.dynamics;
        for b in [&mut d.tau, &mut d.left_wrench, &mut d.right_wrench] {
            prefault(b, 0.0);
        }
        prefault(&mut d.left_cop, Vec3::zeros());
        prefault(&mut d.right_cop, Vec3::zeros());
        p.stage1.prefault();
    }

    pub(super) fn with_capacity(
        capacity: usize,
        steps: usize,
        passes: usize,
        (nq, nv): (usize, usize),
        generator: GeneratorId,
    ) -> Self {
        let v3 = || Vec::with_capacity(capacity);
        Pattern {
            dt: 0.0,
            nq,
            nv,
            q: Vec::with_capacity(capacity * nq),
            v: Vec::with_capacity(capacity * nv),
            a: Vec::with_capacity(capacity * nv),
            waist: v3(),
            waist_velocity: v3(),
            waist_acceleration: v3(),
            com: v3(),
            left_hand: v3(),
            right_hand: v3(),
            zmp_multibody: Vec::with_capacity(capacity),
            zmp_passes: Vec::with_capacity(capacity * (passes + 1)),
            passes: Vec::with_capacity(passes + 1),
            returned_pass: 0,
            converged: false,
            stage1: Stage1Plan::with_capacity(capacity, steps),
            filter_states: FilterStates::with_capacity(capacity, passes),
            generator,
            ready: 0,
            history_pending: false,
            connection: None,
            dynamics: PatternDynamics::with_capacity(capacity, nv - 6),
            adjustments: Vec::with_capacity(super::feasible::MAX_ADJUSTMENTS),
        }
    }

    /// Whether every array has the length of [`Pattern::len`] (for a pattern handed back to
    /// a regeneration).
    pub(super) fn is_whole(&self) -> bool {
        let n = self.len();
        let plan = &self.stage1;
        n > 0
            && plan.zmp_ref.len() == n
            && plan.left_foot.len() == n
            && plan.right_foot.len() == n
            && plan.com.len() == n
            && plan.com_vel.len() == n
            && plan.left_foot_vel.len() == n
            && plan.left_foot_acc.len() == n
            && plan.right_foot_vel.len() == n
            && plan.right_foot_acc.len() == n
            && plan.phase.len() == n
            && self.q.len() == n * self.nq
            && self.v.len() == n * self.nv
            && self.a.len() == n * self.nv
            && self.waist.len() == n
            && self.waist_velocity.len() == n
            && self.waist_acceleration.len() == n
            && self.com.len() == n
            && self.left_hand.len() == n
            && self.right_hand.len() == n
            && self.zmp_multibody.len() == n
            && !self.passes.is_empty()
            && self.zmp_passes.len() == n * self.passes.len()
            && self.filter_states.fits(n)
            && self.dynamics.fits(n)
    }
}
