//! The generator: stage 1 and stage 2 together, from a walking command to the final pattern.
//!
//! ```no_run
//! use gait_core::generator::{Generator, GeneratorConfig};
//! use gait_core::robot::Robot;
//! use gait_core::stage1::WalkCommand;
//!
//! let robot = Robot::load("models/gaitbot.toml")?;
//! let mut generator = Generator::new(&robot, GeneratorConfig::default())?;
//! let mut pattern = generator.new_pattern();
//! let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
//! generator.generate_into(&command, &mut pattern)?; // allocation-free
//! println!("{:?}", pattern.passes);
//! # Ok::<(), gait_core::Error>(())
//! ```

use std::sync::Arc;

use crate::filter::{
    DynamicsFilter, FilterConfig, FilterError, FilterInput, FilterOutput, PassStats,
};
use crate::math::{Iso3, Vec3};
use crate::multibody::{
    center_of_mass, BodyReference, Data, LegChain, Pose3, Side, WholeBody, WholeBodyData,
};
use crate::preview::PreviewState;
use crate::regen::ConnectionPoint;
use crate::robot::{ModelError, Robot};
use crate::stage1::{
    Footstep, Phase, Planner, Stage1Config, Stage1Plan, StepLimits, SwingLimits, WalkCommand,
};
use crate::{Error, SizeError};
use nalgebra::{Translation3, UnitQuaternion};

mod regenerate;

/// Parameters of the generator (both stages). SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorConfig {
    /// Sampling period (s). Default 0.01.
    pub dt: f64,
    /// Height of the swing foot at mid-swing (m). Default 0.05.
    pub swing_height: f64,
    /// Double-support time of each step (s). Default 0.1.
    pub double_support: f64,
    /// Width of the ZMP reference's low-pass filter (s), at most `double_support`.
    /// Default 0.1.
    pub zmp_filter_window: f64,
    /// Standing time before the first and after the last step (s). Default 1.6, the preview
    /// horizon: a filter pass starts at rest, and whatever of the walk lies within its horizon
    /// of sample 0 it would start to answer with a jerk at sample 0, which no later pass can
    /// undo (with 1.0 s the regular walk kept a 3 to 5 mm error at t = 0.01 s).
    pub rest_time: f64,
    /// The dynamics filter.
    pub filter: FilterConfig,
    /// Longest pattern (s) the buffers are sized for. Default 40.
    pub max_duration: f64,
    /// Most steps of a command. Default 64.
    pub max_steps: usize,
    /// Whether a filter that misses its tolerance is an error
    /// ([`FilterError::NotConverged`]) rather than a pattern with `converged == false`.
    pub strict: bool,
    /// What a regenerated swing may ask of the swing foot ([`Generator::regenerate_into`]).
    pub swing_limits: SwingLimits,
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        GeneratorConfig {
            dt: 0.01,
            swing_height: 0.05,
            double_support: 0.1,
            zmp_filter_window: 0.1,
            rest_time: 1.6,
            filter: FilterConfig::default(),
            max_duration: 40.0,
            max_steps: 64,
            strict: false,
            swing_limits: SwingLimits::default(),
        }
    }
}

/// A walking pattern: the references and joint trajectories of every sample, with what the
/// filter did. Buffers are sized once ([`Generator::new_pattern`]) and refilled.
///
/// Positions are world-frame (m). Joint trajectories follow Pinocchio's free-flyer convention
/// ([`crate::multibody::model`]): `q` is `len * nq` row-major, `v` and `a` `len * nv`.
#[derive(Debug, Clone)]
pub struct Pattern {
    /// Sampling period (s).
    pub dt: f64,
    /// Configuration size.
    pub nq: usize,
    /// Velocity size.
    pub nv: usize,
    /// Time of each sample (s).
    pub t: Vec<f64>,
    /// Configurations.
    pub q: Vec<f64>,
    /// Velocities.
    pub v: Vec<f64>,
    /// Accelerations.
    pub a: Vec<f64>,
    /// Waist (base) position; its orientation stays the identity.
    pub waist: Vec<Vec3>,
    /// Waist velocity.
    pub waist_velocity: Vec<Vec3>,
    /// Waist acceleration.
    pub waist_acceleration: Vec<Vec3>,
    /// Centre of mass of the multibody robot.
    pub com: Vec<Vec3>,
    /// Left sole centre.
    pub left_foot: Vec<Vec3>,
    /// Right sole centre.
    pub right_foot: Vec<Vec3>,
    /// Left hand frame position (the waist's position if the robot has no hands).
    pub left_hand: Vec<Vec3>,
    /// Right hand frame position.
    pub right_hand: Vec<Vec3>,
    /// ZMP reference `x, y`.
    pub zmp_reference: Vec<[f64; 2]>,
    /// Multibody ZMP of the final pattern.
    pub zmp_multibody: Vec<[f64; 2]>,
    /// Multibody ZMP of every pass, `passes.len() * len` samples (pass 0 is unfiltered).
    pub zmp_passes: Vec<[f64; 2]>,
    /// Largest and RMS ZMP error of every pass, pass 0 the unfiltered pattern.
    pub passes: Vec<PassStats>,
    /// Whether the last pass met the filter's tolerance.
    pub converged: bool,
    /// The stage-1 plan: footsteps, phases, CoM of the pendulum.
    pub stage1: Stage1Plan,
    /// Pass-1 preview state of each sample, x axis (the start of a regeneration, paper 5.2).
    pub preview_x: Vec<PreviewState>,
    /// Same, y axis.
    pub preview_y: Vec<PreviewState>,
    /// Controller state of correction pass `p >= 2` at sample `k`, x axis, at
    /// `[(p - 2) * len + k]` (the start of a regeneration: each pass continues the old one).
    pub corrections_x: Vec<PreviewState>,
    /// Same, y axis.
    pub corrections_y: Vec<PreviewState>,
    /// Response gains `[x, y]` of every correction pass run, pass 2 first.
    pub correction_gains: Vec<[f64; 2]>,
    /// Samples final: all of them ([`Pattern::len`]) except while a streamed regeneration
    /// ([`Generator::regenerate_start`]) is under way, when only `t`, the feet, the ZMP
    /// reference, `stage1` and `connection` are whole and `q`, `v`, `a`, `com` and the hands
    /// are final for samples `..ready`.
    pub ready: usize,
    /// For a regenerated pattern ([`Generator::regenerate_into`]), where it joins the pattern
    /// it was regenerated from: samples before `connection.sample` are that pattern's, and
    /// [`Pattern::passes`] are the statistics of the regenerated samples only. `None` for a
    /// pattern generated from standing.
    pub connection: Option<ConnectionPoint>,
}

impl Pattern {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the pattern has no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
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

    /// The multibody ZMP of pass `pass`.
    pub fn zmp_of_pass(&self, pass: usize) -> &[[f64; 2]] {
        let n = self.len();
        &self.zmp_passes[pass * n..(pass + 1) * n]
    }

    fn with_capacity(capacity: usize, steps: usize, passes: usize, nq: usize, nv: usize) -> Self {
        let v3 = || Vec::with_capacity(capacity);
        Pattern {
            dt: 0.0,
            nq,
            nv,
            t: Vec::with_capacity(capacity),
            q: Vec::with_capacity(capacity * nq),
            v: Vec::with_capacity(capacity * nv),
            a: Vec::with_capacity(capacity * nv),
            waist: v3(),
            waist_velocity: v3(),
            waist_acceleration: v3(),
            com: v3(),
            left_foot: v3(),
            right_foot: v3(),
            left_hand: v3(),
            right_hand: v3(),
            zmp_reference: Vec::with_capacity(capacity),
            zmp_multibody: Vec::with_capacity(capacity),
            zmp_passes: Vec::with_capacity(capacity * (passes + 1)),
            passes: Vec::with_capacity(passes + 1),
            converged: false,
            stage1: Stage1Plan::with_capacity(capacity, steps),
            preview_x: Vec::with_capacity(capacity),
            preview_y: Vec::with_capacity(capacity),
            corrections_x: Vec::with_capacity(capacity * passes),
            corrections_y: Vec::with_capacity(capacity * passes),
            correction_gains: Vec::with_capacity(passes),
            ready: 0,
            connection: None,
        }
    }
}

/// The generator of walking patterns for one robot. Construction allocates; generating does
/// not. One generator per thread (it holds its buffers); the robot is shared.
#[derive(Debug, Clone)]
pub struct Generator {
    robot: Arc<Robot>,
    config: GeneratorConfig,
    planner: Planner,
    filter: DynamicsFilter,
    whole_body: WholeBody,
    wd: WholeBodyData,
    /// Stage-1 plan of the current call.
    plan: Stage1Plan,
    /// Sole references of every sample, left then right.
    soles: [Vec<BodyReference>; 2],
    /// Filter output.
    out: FilterOutput,
    /// Hand frames (left, right), if any.
    hands: Option<[usize; 2]>,
    /// Starts of the correction passes of a regeneration.
    corrections: Vec<crate::filter::CorrectionStart>,
    /// The streamed regeneration under way ([`Generator::regenerate_start`]).
    streaming: Option<Streaming>,
    capacity: usize,
}

/// A streamed regeneration under way: where its pattern joins the old one, and the old
/// pattern's length (to recognise it).
#[derive(Debug, Clone, Copy)]
struct Streaming {
    connection: ConnectionPoint,
    old_len: usize,
}

fn sole_reference(p: &Vec3, v: &Vec3, a: &Vec3) -> BodyReference {
    BodyReference {
        pose: Iso3::from_parts(Translation3::from(*p), UnitQuaternion::identity()),
        linear_velocity: *v,
        angular_velocity: Vec3::zeros(),
        linear_acceleration: *a,
        angular_acceleration: Vec3::zeros(),
    }
}

fn bad_config(name: &'static str, value: f64, expected: &'static str) -> Error {
    FilterError::Parameter {
        name,
        value,
        expected,
    }
    .into()
}

impl Generator {
    /// A generator for `robot` (cloned into an `Arc`; see [`Generator::with_shared`]).
    pub fn new(robot: &Robot, config: GeneratorConfig) -> Result<Self, Error> {
        Self::with_shared(Arc::new(robot.clone()), config)
    }

    /// A generator for a shared `robot`. Computes the preview gains and the nominal posture's
    /// waist offset, and sizes every buffer for [`GeneratorConfig::max_duration`].
    pub fn with_shared(robot: Arc<Robot>, config: GeneratorConfig) -> Result<Self, Error> {
        if !(config.dt.is_finite() && config.dt > 0.0) {
            return Err(bad_config("dt", config.dt, "a finite number > 0 (s)"));
        }
        if !(config.max_duration.is_finite() && config.max_duration > 0.0)
            || config.max_duration / config.dt > 5e6
        {
            return Err(bad_config(
                "max_duration",
                config.max_duration,
                "a finite number > 0 (s), at most 5e6 samples",
            ));
        }
        let model = robot.model();
        let desc = robot.description();
        let stage1 = Stage1Config {
            com_height: desc.nominal.com_height,
            dt: config.dt,
            sole_length: desc.feet.sole_length,
            sole_width: desc.feet.sole_width,
            foot_separation: desc.nominal.foot_separation,
            swing_height: config.swing_height,
            double_support: config.double_support,
            zmp_filter_window: config.zmp_filter_window,
            rest_time: config.rest_time,
            swing_limits: config.swing_limits,
            limits: StepLimits {
                max_stride: desc.limits.max_stride,
                min_step_width: desc.limits.min_step_width,
                max_step_width: desc.limits.max_step_width,
            },
            ..Stage1Config::default()
        };
        let planner = Planner::new(stage1)?;
        let left = LegChain::new(
            model,
            Side::Left,
            robot.left_leg_joints(),
            robot.left_sole_frame(),
        )?;
        let right = LegChain::new(
            model,
            Side::Right,
            robot.right_leg_joints(),
            robot.right_sole_frame(),
        )?;
        let nominal = robot.nominal_joint_positions();
        let whole_body = WholeBody::new(model, left, right, &nominal).map_err(invalid_nominal)?;
        let waist_offset = nominal_waist_offset(&robot)?;
        let capacity = (config.max_duration / config.dt).ceil() as usize + 1;
        let filter = DynamicsFilter::new(
            config.filter,
            config.dt,
            desc.nominal.com_height,
            waist_offset,
            capacity,
        )?;
        let mut wd = WholeBodyData::new(model, &whole_body);
        let half = 0.5 * desc.nominal.foot_separation;
        let standing =
            |y: f64| sole_reference(&Vec3::new(0.0, y, 0.0), &Vec3::zeros(), &Vec3::zeros());
        let mut filter = filter;
        filter.calibrate(
            model,
            &whole_body,
            &mut wd,
            &standing(half),
            &standing(-half),
        )?;
        let hands = robot.hand_frames();
        Ok(Generator {
            config,
            planner,
            filter,
            whole_body,
            wd,
            plan: Stage1Plan::with_capacity(capacity, config.max_steps + 4),
            soles: [
                vec![sole_reference(&Vec3::zeros(), &Vec3::zeros(), &Vec3::zeros()); capacity],
                vec![sole_reference(&Vec3::zeros(), &Vec3::zeros(), &Vec3::zeros()); capacity],
            ],
            out: FilterOutput::new(capacity, config.filter.max_passes),
            hands,
            corrections: Vec::with_capacity(config.filter.max_passes),
            streaming: None,
            capacity,
            robot,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The shared robot.
    pub fn shared_robot(&self) -> &Arc<Robot> {
        &self.robot
    }

    /// The configuration.
    pub fn config(&self) -> &GeneratorConfig {
        &self.config
    }

    /// The dynamics filter (its gains and waist offset).
    pub fn filter(&self) -> &DynamicsFilter {
        &self.filter
    }

    /// Samples a pattern may have at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// A pattern with buffers sized for this generator (allocates).
    pub fn new_pattern(&self) -> Pattern {
        let m = self.robot.model();
        Pattern::with_capacity(
            self.capacity,
            self.config.max_steps + 4,
            self.config.filter.max_passes,
            m.nq(),
            m.nv(),
        )
    }

    /// Generates the pattern of `command` (allocating a new pattern).
    pub fn generate(&mut self, command: &WalkCommand) -> Result<Pattern, Error> {
        let mut pattern = self.new_pattern();
        self.generate_into(command, &mut pattern)?;
        Ok(pattern)
    }

    /// Runs stage 1 and stage 2 for `command` and fills `pattern`. Allocation-free when
    /// `pattern` came from [`Generator::new_pattern`] and the command fits
    /// [`GeneratorConfig::max_steps`] and [`GeneratorConfig::max_duration`].
    pub fn generate_into(
        &mut self,
        command: &WalkCommand,
        pattern: &mut Pattern,
    ) -> Result<(), Error> {
        if command.steps.len() > self.config.max_steps {
            return Err(SizeError {
                name: "command steps (GeneratorConfig::max_steps)",
                expected: self.config.max_steps,
                got: command.steps.len(),
            }
            .into());
        }
        let mut plan = std::mem::take(&mut self.plan);
        let result = self.planner.plan_into(command, &mut plan);
        let result = result.map_err(Error::from).and_then(|_| {
            let start = self.filter.start_at_rest(&plan.com[0]);
            self.filter_plan(&plan, start, pattern, None)
        });
        self.plan = plan;
        result
    }

    /// Stage 2 over a stage-1 plan, from the filter state `start`, into `pattern`.
    ///
    /// With `prefix = Some((old, k0))` the plan covers samples `k0..` of a regenerated walk:
    /// samples `0..k0` of every array are copied from `old`, the filter runs over the plan's
    /// samples only and fills samples `k0..`; [`Pattern::stage1`] is left to the caller (it
    /// joins the two plans). [`Pattern::zmp_of_pass`]`(p)` before `k0` holds `old`'s pass `p`
    /// (its last pass if it had fewer).
    pub(crate) fn filter_plan(
        &mut self,
        plan: &Stage1Plan,
        start: crate::filter::FilterStart<'_>,
        pattern: &mut Pattern,
        prefix: Option<(&Pattern, usize)>,
    ) -> Result<(), Error> {
        self.streaming = None;
        let k0 = self.prepare_pattern(plan, pattern, prefix)?;
        let input = filter_input(plan, &self.soles);
        let mut record = Recorder::new(pattern, k0, self.hands, self.whole_body.reduced_model());
        self.filter.run_into(
            self.robot.model(),
            &self.whole_body,
            &mut self.wd,
            &input,
            start,
            &mut self.out,
            |k, wd| record.record(k, wd),
        )?;
        self.finish_pattern(plan, pattern, prefix)
    }

    /// Sizes `pattern` for `plan` (after `k0` samples of `old` with a prefix), copies the
    /// prefix's states, fills the arrays that come from the plan alone, sets the sole
    /// references, and returns `k0`.
    fn prepare_pattern(
        &mut self,
        plan: &Stage1Plan,
        pattern: &mut Pattern,
        prefix: Option<(&Pattern, usize)>,
    ) -> Result<usize, Error> {
        let n = plan.len();
        let k0 = prefix.map_or(0, |(_, k0)| k0);
        let total = k0 + n;
        if total > self.capacity {
            return Err(SizeError {
                name: "pattern samples (GeneratorConfig::max_duration / dt)",
                expected: self.capacity,
                got: total,
            }
            .into());
        }
        for k in 0..n {
            self.soles[0][k] = sole_reference(
                &plan.left_foot[k],
                &plan.left_foot_vel[k],
                &plan.left_foot_acc[k],
            );
            self.soles[1][k] = sole_reference(
                &plan.right_foot[k],
                &plan.right_foot_vel[k],
                &plan.right_foot_acc[k],
            );
        }
        let model = self.robot.model();
        let (nq, nv) = (model.nq(), model.nv());
        pattern.dt = self.config.dt;
        pattern.nq = nq;
        pattern.nv = nv;
        pattern.ready = 0;
        pattern.q.resize(total * nq, 0.0);
        pattern.v.resize(total * nv, 0.0);
        pattern.a.resize(total * nv, 0.0);
        pattern.com.resize(total, Vec3::zeros());
        pattern.left_hand.resize(total, Vec3::zeros());
        pattern.right_hand.resize(total, Vec3::zeros());
        if let Some((old, k0)) = prefix {
            pattern.q[..k0 * nq].copy_from_slice(&old.q[..k0 * nq]);
            pattern.v[..k0 * nv].copy_from_slice(&old.v[..k0 * nv]);
            pattern.a[..k0 * nv].copy_from_slice(&old.a[..k0 * nv]);
            pattern.com[..k0].copy_from_slice(&old.com[..k0]);
            pattern.left_hand[..k0].copy_from_slice(&old.left_hand[..k0]);
            pattern.right_hand[..k0].copy_from_slice(&old.right_hand[..k0]);
        }
        fill_plan_arrays(plan, pattern, prefix);
        Ok(k0)
    }

    /// Fills the rest of `pattern` from the filter's output once every sample is final.
    fn finish_pattern(
        &mut self,
        plan: &Stage1Plan,
        pattern: &mut Pattern,
        prefix: Option<(&Pattern, usize)>,
    ) -> Result<(), Error> {
        let n = plan.len();
        let k0 = prefix.map_or(0, |(_, k0)| k0);
        let hands = self.hands;
        let out = &self.out;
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
        if hands.is_none() {
            pattern.left_hand.copy_from_slice(&pattern.waist);
            pattern.right_hand.copy_from_slice(&pattern.waist);
        }
        pattern.preview_x.clear();
        pattern
            .preview_x
            .extend_from_slice(head(old, k0, |o| &o.preview_x));
        pattern.preview_x.extend_from_slice(&out.start_x[..n]);
        pattern.preview_y.clear();
        pattern
            .preview_y
            .extend_from_slice(head(old, k0, |o| &o.preview_y));
        pattern.preview_y.extend_from_slice(&out.start_y[..n]);
        pattern.corrections_x.clear();
        pattern.corrections_y.clear();
        for q in 0..out.correction_gains.len() {
            if let Some(o) = old {
                // Before the connection: the old pass of this rank, zero if it had none.
                let m = o.len();
                if q < o.correction_gains.len() {
                    let r = q * m..q * m + k0;
                    pattern
                        .corrections_x
                        .extend_from_slice(&o.corrections_x[r.clone()]);
                    pattern.corrections_y.extend_from_slice(&o.corrections_y[r]);
                } else {
                    let zero = std::iter::repeat(PreviewState::default()).take(k0);
                    pattern.corrections_x.extend(zero.clone());
                    pattern.corrections_y.extend(zero);
                }
            }
            let (cx, cy) = out.corrections_of_pass(q + 2);
            pattern.corrections_x.extend_from_slice(cx);
            pattern.corrections_y.extend_from_slice(cy);
        }
        pattern.correction_gains.clear();
        pattern
            .correction_gains
            .extend_from_slice(&out.correction_gains);
        pattern.connection = None;
        pattern.ready = pattern.len();
        if self.config.strict && !out.converged {
            let last = out.passes.last().copied().unwrap_or_default();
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

/// The first `k0` entries of an `old` array (none without a prefix).
fn head<'a, T>(old: Option<&'a Pattern>, k0: usize, f: impl Fn(&'a Pattern) -> &'a [T]) -> &'a [T] {
    old.map_or(&[], |o| &f(o)[..k0])
}

/// The arrays of `pattern` that come from the plan alone (after `old`'s first `k0` samples
/// with a prefix): times, the stage-1 plan without a prefix, the ZMP reference, the feet.
fn fill_plan_arrays(plan: &Stage1Plan, pattern: &mut Pattern, prefix: Option<(&Pattern, usize)>) {
    let k0 = prefix.map_or(0, |(_, k0)| k0);
    let old = prefix.map(|(old, _)| old);
    pattern.t.clear();
    pattern.t.extend_from_slice(head(old, k0, |o| &o.t));
    pattern.t.extend_from_slice(&plan.t);
    if prefix.is_none() {
        pattern.stage1.clone_from(plan);
    }
    pattern.zmp_reference.clear();
    pattern
        .zmp_reference
        .extend_from_slice(head(old, k0, |o| &o.zmp_reference));
    pattern.zmp_reference.extend_from_slice(&plan.zmp_ref);
    pattern.left_foot.clear();
    pattern
        .left_foot
        .extend_from_slice(head(old, k0, |o| &o.left_foot));
    pattern.left_foot.extend_from_slice(&plan.left_foot);
    pattern.right_foot.clear();
    pattern
        .right_foot
        .extend_from_slice(head(old, k0, |o| &o.right_foot));
    pattern.right_foot.extend_from_slice(&plan.right_foot);
}

/// The filter's input for `plan` with the sole references `soles`.
fn filter_input<'a>(plan: &'a Stage1Plan, soles: &'a [Vec<BodyReference>; 2]) -> FilterInput<'a> {
    let n = plan.len();
    FilterInput {
        t0: plan.t.first().copied().unwrap_or(0.0),
        zmp_reference: &plan.zmp_ref,
        com: &plan.com,
        com_velocity: &plan.com_vel,
        com_acceleration: &plan.com_acc,
        left_sole: &soles[0][..n],
        right_sole: &soles[1][..n],
    }
}

/// Writes a sample's whole-body state into a pattern (`q`, `v`, `a`, CoM, hands), at sample
/// `k0 + k` for the filter's sample `k`.
struct Recorder<'a> {
    q: &'a mut [f64],
    v: &'a mut [f64],
    a: &'a mut [f64],
    com: &'a mut [Vec3],
    left_hand: &'a mut [Vec3],
    right_hand: &'a mut [Vec3],
    k0: usize,
    hands: Option<[usize; 2]>,
    reduced: &'a crate::multibody::Model,
}

impl<'a> Recorder<'a> {
    fn new(
        pattern: &'a mut Pattern,
        k0: usize,
        hands: Option<[usize; 2]>,
        reduced: &'a crate::multibody::Model,
    ) -> Self {
        Recorder {
            q: &mut pattern.q,
            v: &mut pattern.v,
            a: &mut pattern.a,
            com: &mut pattern.com,
            left_hand: &mut pattern.left_hand,
            right_hand: &mut pattern.right_hand,
            k0,
            hands,
            reduced,
        }
    }

    fn record(&mut self, k: usize, wd: &crate::multibody::WholeBodyData) {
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
    }
}

fn frame_position(
    model: &crate::multibody::Model,
    world_from_body: &[Pose3],
    frame: usize,
) -> Vec3 {
    let f = &model.frames[frame];
    let origin = nalgebra::Point3::from(f.body_from_frame.translation.vector);
    world_from_body[f.body].transform_point(&origin).coords
}

fn invalid_nominal(e: crate::multibody::MultibodyError) -> Error {
    Error::Model(ModelError::InvalidDescription {
        field: "nominal.joints".into(),
        reason: e.to_string(),
    })
}

/// The waist's offset from the CoM in the nominal posture (horizontal), with the waist height
/// above the soles as `z`: [`Robot::nominal_configuration`] stands the robot with the sole
/// midpoint at the origin, so the base position there is that offset plus the CoM.
fn nominal_waist_offset(robot: &Robot) -> Result<Vec3, Error> {
    let model = robot.model();
    let q = robot.nominal_configuration().map_err(invalid_nominal)?;
    let zeros = vec![0.0; model.nv()];
    let mut data = Data::new(model);
    let com = center_of_mass(model, &mut data, &q, &zeros, &zeros)
        .map_err(invalid_nominal)?
        .position;
    Ok(Vec3::new(q[0] - com.x, q[1] - com.y, q[2]))
}
