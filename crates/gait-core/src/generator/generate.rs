//! [`Generator::generate_into`]: stage 1, then the dynamics filter, into a pattern; and the
//! filling of a pattern from the filter's output, shared with the regeneration.

use super::dynamics::support_of;
use super::feasible::{Steps, MAX_SLOWDOWNS};
use super::{
    sole_reference_turned, sole_reference_yawed, Generator, LimitError, Pattern, PatternDynamics,
    Workspace,
};
use crate::command::Command;
use crate::filter::{FilterError, FilterInput, FilterStart};
use crate::math::Vec3;
use crate::multibody::leg_torques::LegTorques;
use crate::multibody::{BodyReference, Model, Pose3, Soles, WholeBodyData};
use crate::preview::PreviewState;
use crate::regen::RegenError;
use crate::stage1::{Phase, PlanError, Stage1Plan};
use crate::Error;

impl Generator {
    /// Generates the pattern of `command` (allocating a workspace and a pattern; see
    /// [`Generator::generate_into`]).
    #[must_use = "the pattern is the result"]
    pub fn generate(&self, command: &Command) -> Result<Pattern, Error> {
        let mut ws = self.new_workspace();
        let mut pattern = self.new_pattern();
        self.generate_into(&mut ws, command, &mut pattern)?;
        Ok(pattern)
    }

    /// Runs stage 1 and stage 2 for `command` and fills `pattern`, with the buffers of `ws`.
    /// Allocation-free when `ws` and `pattern` came from [`Generator::new_workspace`] and
    /// [`Generator::new_pattern`] and the command fits [`super::GeneratorConfig::max_steps`]
    /// and [`super::GeneratorConfig::max_duration`].
    ///
    /// # Errors
    /// [`Error::Limit`] for a command longer than the buffers (with the limit to raise), the
    /// planner's and the filter's errors; with [`super::GeneratorConfig::strict`],
    /// [`FilterError::NotConverged`].
    pub fn generate_into(
        &self,
        ws: &mut Workspace,
        command: &Command,
        pattern: &mut Pattern,
    ) -> Result<(), Error> {
        self.check_workspace(ws)?;
        ws.streaming = None;
        ws.goal_origin = None;
        let steps = self.expand(ws, command, ((0.0, None), 0))?;
        ws.kept_turn = None;
        let mut slowdowns = 0;
        loop {
            self.plan_steps(
                ws,
                steps,
                |g, walk, plan| g.planner.plan_into(walk, plan).map_err(RegenError::Plan),
                |g, e| match e {
                    RegenError::Plan(p) => g.plan_error(p),
                    other => other.into(),
                },
            )?;
            let plan = std::mem::take(&mut ws.plan);
            let start = self.filter.start_at_rest(&plan.com[0]);
            let result = self.filter_plan(ws, &plan, start, pattern, None);
            ws.plan = plan;
            if let (Some(time), Steps::Expanded) = (self.failed_at(&result, pattern), steps) {
                if slowdowns < MAX_SLOWDOWNS && self.slow_down_at(ws, time) {
                    slowdowns += 1;
                    continue;
                }
            }
            pattern.adjustments.clone_from(&ws.adjustments);
            return result;
        }
    }

    /// A stage-1 error as the generator reports it: a plan longer than the buffers (the
    /// planner's sample limit is the generator's capacity) is the `max_duration` limit.
    pub(super) fn plan_error(&self, e: PlanError) -> Error {
        match e {
            PlanError::TooManySamples { samples, .. } => {
                let dt = self.config.dt;
                LimitError::Duration {
                    // Saturating: a plan of more than usize::MAX samples says usize::MAX.
                    samples: samples as usize,
                    capacity: self.capacity,
                    duration: (samples - 1.0) * dt,
                    dt,
                    max_duration: self.config.max_duration,
                }
                .into()
            }
            other => other.into(),
        }
    }

    /// `steps` fit [`super::GeneratorConfig::max_steps`].
    pub(super) fn check_steps(&self, steps: usize) -> Result<(), Error> {
        if steps > self.config.max_steps {
            return Err(LimitError::Steps {
                steps,
                max_steps: self.config.max_steps,
            }
            .into());
        }
        Ok(())
    }

    /// Stage 2 over a stage-1 plan, from the filter state `start`, into `pattern`.
    ///
    /// With `prefix = Some((old, k0))` the plan covers samples `k0..` of a regenerated walk:
    /// samples `0..k0` of every array are copied from `old`, the filter runs over the plan's
    /// samples only and fills samples `k0..`; [`Pattern::stage1`] must already be the joined
    /// plan (the caller joins the two). [`Pattern::zmp_of_pass`]`(p)` before `k0` holds
    /// `old`'s pass `p` (its last pass if it had fewer).
    pub(super) fn filter_plan(
        &self,
        ws: &mut Workspace,
        plan: &Stage1Plan,
        start: FilterStart<'_>,
        pattern: &mut Pattern,
        prefix: Option<(&Pattern, usize)>,
    ) -> Result<(), Error> {
        ws.streaming = None;
        let k0 = self.prepare_pattern(ws, plan, pattern, prefix, false)?;
        let input = filter_input(plan, &ws.soles);
        let mut record = Recorder::new(self, pattern, k0);
        self.filter.run_into(
            &mut ws.filter,
            self.robot.model(),
            &self.whole_body,
            &mut ws.wd,
            &input,
            start,
            &mut ws.out,
            |k, wd| record.record(k, wd),
        )?;
        self.finish_dynamics(&mut ws.dynamics, pattern, k0..k0 + plan.len())?;
        self.finish_pattern(ws, plan, pattern, prefix)
    }

    /// Sizes `pattern` for `plan` (after `k0` samples of `old` with a prefix), copies the
    /// prefix's states, fills the arrays that come from the plan alone, sets the sole
    /// references, and returns `k0`.
    pub(super) fn prepare_pattern(
        &self,
        ws: &mut Workspace,
        plan: &Stage1Plan,
        pattern: &mut Pattern,
        prefix: Option<(&Pattern, usize)>,
        streamed: bool,
    ) -> Result<usize, Error> {
        let n = plan.len();
        let k0 = prefix.map_or(0, |(_, k0)| k0);
        let total = k0 + n;
        if total > self.capacity {
            let dt = self.config.dt;
            return Err(LimitError::Duration {
                samples: total,
                capacity: self.capacity,
                duration: (total - 1) as f64 * dt,
                dt,
                max_duration: self.config.max_duration,
            }
            .into());
        }
        ws.soles_ready = 0;
        if !streamed {
            sole_references(&mut ws.soles, &mut ws.soles_ready, plan, n);
        }
        let model = self.robot.model();
        let (nq, nv) = (model.nq(), model.nv());
        pattern.dt = self.config.dt;
        pattern.nq = nq;
        pattern.nv = nv;
        pattern.generator = self.identity;
        pattern.ready = 0;
        pattern.history_pending = prefix.is_some() && streamed;
        pattern.q.resize(total * nq, 0.0);
        pattern.v.resize(total * nv, 0.0);
        pattern.a.resize(total * nv, 0.0);
        pattern.com.resize(total, Vec3::zeros());
        pattern.left_hand.resize(total, Vec3::zeros());
        pattern.right_hand.resize(total, Vec3::zeros());
        pattern
            .dynamics
            .prepare(total, model.njoints(), prefix.map(|(old, _)| &old.dynamics));
        match prefix {
            Some((old, k0)) if !streamed => copy_samples(pattern, old, 0..k0),
            Some(_) => {}
            // The arrays that come from the plan alone: the plan itself.
            None => pattern.stage1.clone_from(plan),
        }
        Ok(k0)
    }

    /// Fills the rest of `pattern` from the filter's output once every sample is final.
    pub(super) fn finish_pattern(
        &self,
        ws: &Workspace,
        plan: &Stage1Plan,
        pattern: &mut Pattern,
        prefix: Option<(&Pattern, usize)>,
    ) -> Result<(), Error> {
        let n = plan.len();
        let k0 = prefix.map_or(0, |(_, k0)| k0);
        let out = &ws.out;
        let old = prefix.map(|(old, _)| old);
        pattern.zmp_multibody.clear();
        pattern
            .zmp_multibody
            .extend_from_slice(head(old, k0, |o| &o.zmp_multibody));
        pattern.zmp_multibody.extend_from_slice(out.zmp_final());
        pattern.zmp_passes.clear();
        for p in 0..out.passes.len() {
            if let Some(o) = old {
                let last = o.passes.len().saturating_sub(1);
                pattern
                    .zmp_passes
                    .extend_from_slice(&o.zmp_of_pass(p.min(last))[..k0]);
            }
            pattern.zmp_passes.extend_from_slice(out.zmp_of_pass(p));
        }
        pattern.passes.clear();
        pattern.passes.extend_from_slice(&out.passes);
        pattern.returned_pass = out.returned;
        pattern.converged = out.converged;
        let offset = *self.filter.waist_offset();
        pattern.waist.clear();
        pattern.waist_velocity.clear();
        pattern.waist_acceleration.clear();
        pattern.waist.extend_from_slice(head(old, k0, |o| &o.waist));
        pattern
            .waist_velocity
            .extend_from_slice(head(old, k0, |o| &o.waist_velocity));
        pattern
            .waist_acceleration
            .extend_from_slice(head(old, k0, |o| &o.waist_acceleration));
        for k in 0..n {
            let (cx, cy) = (out.cart_x[k], out.cart_y[k]);
            pattern
                .waist
                .push(Vec3::new(cx[0] + offset.x, cy[0] + offset.y, offset.z));
            pattern.waist_velocity.push(Vec3::new(cx[1], cy[1], 0.0));
            pattern
                .waist_acceleration
                .push(Vec3::new(cx[2], cy[2], 0.0));
        }
        if self.hands.is_none() {
            pattern.left_hand.copy_from_slice(&pattern.waist);
            pattern.right_hand.copy_from_slice(&pattern.waist);
        }
        let states = &mut pattern.filter_states;
        let old_states = old.map(|o| &o.filter_states);
        states.pass1_x.clear();
        states
            .pass1_x
            .extend_from_slice(old_states.map_or(&[][..], |o| &o.pass1_x[..k0]));
        states.pass1_x.extend_from_slice(&out.start_x[..n]);
        states.pass1_y.clear();
        states
            .pass1_y
            .extend_from_slice(old_states.map_or(&[][..], |o| &o.pass1_y[..k0]));
        states.pass1_y.extend_from_slice(&out.start_y[..n]);
        states.corrections_x.clear();
        states.corrections_y.clear();
        // The returned pass's correction states: what a regeneration continues.
        let corrections = out
            .returned
            .saturating_sub(1)
            .min(out.correction_gains.len());
        for q in 0..corrections {
            if let Some(o) = old {
                // Before the connection: the old pass of this rank, zero if it had none.
                let (m, os) = (o.len(), &o.filter_states);
                if q < os.correction_gains.len() {
                    let r = q * m..q * m + k0;
                    states
                        .corrections_x
                        .extend_from_slice(&os.corrections_x[r.clone()]);
                    states.corrections_y.extend_from_slice(&os.corrections_y[r]);
                } else {
                    let zero = std::iter::repeat_n(PreviewState::default(), k0);
                    states.corrections_x.extend(zero.clone());
                    states.corrections_y.extend(zero);
                }
            }
            let (cx, cy) = out.corrections_of_pass(q + 2);
            states.corrections_x.extend_from_slice(cx);
            states.corrections_y.extend_from_slice(cy);
        }
        states.correction_gains.clear();
        states
            .correction_gains
            .extend_from_slice(&out.correction_gains[..corrections]);
        self.check_efforts(pattern);
        pattern.connection = None;
        pattern.ready = k0 + n;
        if self.config.strict && !out.converged {
            let last = out.passes[out.returned];
            return Err(FilterError::NotConverged {
                passes: out.passes.len() - 1,
                max_error: last.max_error,
                tolerance: self.config.filter.tolerance,
            }
            .into());
        }
        Ok(())
    }
}

/// The sole references of samples `*ready..until` of `plan` into `soles` (those before are
/// there already; a streamed regeneration sets them as its passes reach them).
pub(super) fn sole_references(
    soles: &mut [Vec<BodyReference>; 2],
    ready: &mut usize,
    plan: &Stage1Plan,
    until: usize,
) {
    if until <= *ready {
        return;
    }
    let feet = [
        (
            &plan.left_foot,
            &plan.left_foot_vel,
            &plan.left_foot_acc,
            &plan.left_foot_yaw,
        ),
        (
            &plan.right_foot,
            &plan.right_foot_vel,
            &plan.right_foot_acc,
            &plan.right_foot_yaw,
        ),
    ];
    for (soles, (p, v, a, yaw)) in soles.iter_mut().zip(feet) {
        for k in *ready..until {
            soles[k] = if k > 0 && yaw[k][0] == yaw[k - 1][0] {
                // A stance sole: the rotation of the sample before.
                let rotation = soles[k - 1].pose.rotation;
                sole_reference_turned(&p[k], &v[k], &a[k], &yaw[k], rotation)
            } else {
                sole_reference_yawed(&p[k], &v[k], &a[k], &yaw[k])
            };
        }
    }
    *ready = until;
}

/// Copies the joint trajectories, the CoM, the hands and the dynamics of samples `h` from
/// `old` into `pattern` (sized for them): the history a regeneration keeps.
pub(super) fn copy_samples(pattern: &mut Pattern, old: &Pattern, h: std::ops::Range<usize>) {
    let (nq, nv) = (pattern.nq, pattern.nv);
    let (rq, rv) = (h.start * nq..h.end * nq, h.start * nv..h.end * nv);
    pattern.q[rq.clone()].copy_from_slice(&old.q[rq]);
    pattern.v[rv.clone()].copy_from_slice(&old.v[rv.clone()]);
    pattern.a[rv.clone()].copy_from_slice(&old.a[rv]);
    pattern.com[h.clone()].copy_from_slice(&old.com[h.clone()]);
    pattern.left_hand[h.clone()].copy_from_slice(&old.left_hand[h.clone()]);
    pattern.right_hand[h.clone()].copy_from_slice(&old.right_hand[h.clone()]);
    pattern.dynamics.copy_history(&old.dynamics, h);
}

/// The first `k0` entries of an `old` array (none without a prefix).
fn head<'a, T>(old: Option<&'a Pattern>, k0: usize, f: impl Fn(&'a Pattern) -> &'a [T]) -> &'a [T] {
    old.map_or(&[], |o| &f(o)[..k0])
}

/// The filter's input for `plan` with the sole references `soles`.
pub(super) fn filter_input<'a>(
    plan: &'a Stage1Plan,
    soles: &'a [Vec<BodyReference>; 2],
) -> FilterInput<'a> {
    let n = plan.len();
    FilterInput {
        t0: plan.t.first().copied().unwrap_or(0.0),
        zmp_reference: &plan.zmp_ref,
        com: &plan.com,
        com_velocity: &plan.com_vel,
        com_acceleration: &plan.com_acc,
        waist_yaw: &plan.waist_yaw,
        left_sole: &soles[0][..n],
        right_sole: &soles[1][..n],
    }
}

/// Writes a sample's whole-body state into a pattern (`q`, `v`, `a`, CoM, hands), at sample
/// `k0 + k` for the filter's sample `k`; on the one-pass route also its torques, sole wrenches
/// and CoPs (`generator/dynamics.rs`).
pub(super) struct Recorder<'a> {
    q: &'a mut [f64],
    v: &'a mut [f64],
    a: &'a mut [f64],
    com: &'a mut [Vec3],
    left_hand: &'a mut [Vec3],
    right_hand: &'a mut [Vec3],
    k0: usize,
    hands: Option<[usize; 2]>,
    reduced: &'a Model,
    /// The inverse dynamics on the one-pass route, with the soles it splits the wrench on.
    torques: Option<(&'a LegTorques, &'a Soles)>,
    /// The pattern's phases (which feet carry the robot).
    phase: &'a [Phase],
    /// Where the torques and wrenches go.
    dynamics: &'a mut PatternDynamics,
}

impl<'a> Recorder<'a> {
    pub(super) fn new(generator: &'a Generator, pattern: &'a mut Pattern, k0: usize) -> Self {
        let torques = match (&generator.leg_torques, generator.skip_dynamics) {
            (Some(t), false) => Some((t, &generator.soles)),
            _ => None,
        };
        Recorder {
            q: &mut pattern.q,
            v: &mut pattern.v,
            a: &mut pattern.a,
            com: &mut pattern.com,
            left_hand: &mut pattern.left_hand,
            right_hand: &mut pattern.right_hand,
            k0,
            hands: generator.hands,
            reduced: generator.whole_body.reduced_model(),
            torques,
            phase: &pattern.stage1.phase,
            dynamics: &mut pattern.dynamics,
        }
    }

    pub(super) fn record(&mut self, k: usize, wd: &WholeBodyData) {
        let k = self.k0 + k;
        let (q, v, a) = (wd.q(), wd.v(), wd.a());
        let (nq, nv) = (q.len(), v.len());
        self.q[k * nq..(k + 1) * nq].copy_from_slice(q);
        self.v[k * nv..(k + 1) * nv].copy_from_slice(v);
        self.a[k * nv..(k + 1) * nv].copy_from_slice(a);
        let data = wd.data();
        self.com[k] = data.com().position;
        if let Some([l, r]) = self.hands {
            self.left_hand[k] = frame_position(self.reduced, data.world_from_bodies(), l);
            self.right_hand[k] = frame_position(self.reduced, data.world_from_bodies(), r);
        }
        if let Some((torques, soles)) = self.torques {
            let d = &mut *self.dynamics;
            let nj = d.nj;
            let support = support_of(self.phase[k]);
            let contact = torques.compute(wd, soles, support, &mut d.tau[k * nj..(k + 1) * nj]);
            d.put_contact(k, &contact);
        }
    }
}

fn frame_position(model: &Model, world_from_body: &[Pose3], frame: usize) -> Vec3 {
    let f = &model.frames[frame];
    let origin = nalgebra::Point3::from(f.body_from_frame.translation.vector);
    world_from_body[f.body].transform_point(&origin).coords
}
