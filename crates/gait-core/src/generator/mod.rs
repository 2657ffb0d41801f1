//! The generator: stage 1 and stage 2 together, from a command to the final pattern.
//!
//! As the multibody algorithms split a `Model` from its `Data`, the generator splits what is
//! fixed from what is written: a [`Generator`] (the robot, the configuration, the stage-1
//! planner, the filter's gains and the robot's response model, all computed once in
//! [`Generator::new`], immutable and `Sync` after) and a [`Workspace`] (every buffer and
//! stream state a generation writes, sized once by [`Generator::new_workspace`]). The
//! algorithms are methods on `&Generator` that take the workspace and the output:
//! [`Generator::generate_into`]`(&mut workspace, &command, &mut pattern)`. They are methods
//! rather than free functions because a generator is the one type they all start from: the
//! method reads as the paper's "the generator generates", needs no import per algorithm, and
//! `Generator::generate_into(&generator, ...)` is the free-function form of the same call.
//! One generator serves any number of threads, each with its own workspace.
//!
//! ```no_run
//! use gait_core::command::WalkCommand;
//! use gait_core::generator::{Generator, GeneratorConfig};
//! use gait_core::robot::Robot;
//!
//! let robot = Robot::load("models/gaitbot.toml")?;
//! let generator = Generator::new(&robot, GeneratorConfig::default())?;
//! let (mut workspace, mut pattern) = (generator.new_workspace(), generator.new_pattern());
//! let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082).into();
//! generator.generate_into(&mut workspace, &command, &mut pattern)?; // allocation-free
//! println!("{:?}", pattern.passes);
//! # Ok::<(), gait_core::Error>(())
//! ```

use std::sync::Arc;

use crate::command::{Adjustment, WalkCommand};
use crate::filter::{
    CorrectionStart, DynamicsFilter, FilterOutput, FilterWorkspace, ResponseModel,
};
use crate::math::{Iso3, Vec3};
use crate::multibody::leg_torques::LegTorques;
use crate::multibody::{
    center_of_mass, BodyReference, Data, LegChain, Side, Soles, WholeBody, WholeBodyData,
};
use crate::regen::ConnectionPoint;
use crate::robot::{ModelError, Robot};
use crate::stage1::{Planner, Stage1Config, Stage1Plan, StepLimits};
use crate::Error;
use nalgebra::{Translation3, UnitQuaternion};

mod config;
mod dynamics;
pub mod feasible;
mod generate;
pub mod goal;
mod identity;
mod pattern;
mod regenerate;
mod streamed;

pub use config::{GeneratorConfig, LimitError};
pub use dynamics::{EffortExcess, PatternDynamics};
pub use identity::GeneratorId;
pub use pattern::Pattern;

/// The generator of walking patterns for one robot and configuration: immutable after
/// [`Generator::new`] and `Sync`, so one generator (in an `Arc`) serves a [`Workspace`] per
/// thread. Construction allocates; generating into a workspace and a pattern does not.
#[derive(Debug, Clone)]
pub struct Generator {
    robot: Arc<Robot>,
    config: GeneratorConfig,
    planner: Planner,
    filter: DynamicsFilter,
    whole_body: WholeBody,
    /// Hand frames (left, right), if any.
    hands: Option<[usize; 2]>,
    /// The soles the contact wrenches act on (the pattern's inverse dynamics).
    soles: Soles,
    /// The pattern's inverse dynamics on the one-pass route, computed as each sample is
    /// recorded; `None` when the whole-body state takes the general route (then
    /// `generator/dynamics.rs` runs [`crate::multibody::inverse_dynamics`] per sample).
    leg_torques: Option<LegTorques>,
    /// Each joint's effort limit (N m or N), [`crate::multibody::Model::limits`] in one array
    /// (the effort scan of `generator/dynamics.rs`).
    efforts: Vec<f64>,
    /// No inverse dynamics at all (the benchmarks' reference, [`Generator::without_dynamics`]).
    skip_dynamics: bool,
    capacity: usize,
    identity: GeneratorId,
    /// The longest steady stride the legs reach ([`feasible::reach_stride`]), m.
    reach_stride: f64,
}

/// Every buffer and stream state a [`Generator`]'s algorithms write, sized once by
/// [`Generator::new_workspace`] and never resized. A workspace belongs to the generator that
/// made it (checked on every call).
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Whole-body scratch of the filter's evaluations (IK seeds, kinematics).
    wd: WholeBodyData,
    /// Stage-1 plan of the current call (of the regenerated part, for a regeneration).
    plan: Stage1Plan,
    /// Sole references of every sample, left then right (the filter's input).
    soles: [Vec<BodyReference>; 2],
    /// The sole references set (`soles[..][..soles_ready]`) for the plan being filtered.
    soles_ready: usize,
    /// The filter's buffers.
    filter: FilterWorkspace,
    /// The filter's output.
    out: FilterOutput,
    /// Starts of the correction passes of a regeneration.
    corrections: Vec<CorrectionStart>,
    /// Multibody buffers of the full model for the pattern's inverse dynamics.
    dynamics: Data,
    /// The streamed regeneration under way ([`Generator::regenerate_start`]).
    streaming: Option<Streaming>,
    /// The steps of an expanded command ([`feasible`]).
    walk: WalkCommand,
    /// What the expansion and its repairs changed.
    adjustments: Vec<Adjustment>,
    /// A regeneration's step in progress: its turn as planned, which a repair restores when
    /// the new one would turn the swing foot too fast ([`feasible`]).
    kept_turn: Option<f64>,
    /// The goal being solved, when the command is a goal ([`goal`]).
    goal: Option<goal::GoalSolver>,
    /// Where a regeneration's goal starts ([`goal`]).
    goal_origin: Option<goal::GoalOrigin>,
    /// The generator it was sized for.
    generator: GeneratorId,
}

/// A streamed regeneration under way: where its pattern joins the old one, and the old
/// pattern's length (to recognise it).
#[derive(Debug, Clone, Copy)]
struct Streaming {
    connection: ConnectionPoint,
    old_len: usize,
    /// Samples `..kept` of the new pattern that already are the old one's (not copied).
    kept: usize,
}

/// The default `max_turn` (rad) of a robot (`limits.max_turn` absent): twice the smaller
/// hip-yaw limit (the legs' first joint) of the two legs towards either side, since with the
/// waist at the feet's mean yaw each hip yaw takes half the feet's relative yaw; at most
/// [`crate::command::MAX_TURN`], at least 0.
fn derived_max_turn(left: &LegChain, right: &LegChain) -> f64 {
    let reach = [left, right]
        .iter()
        .map(|leg| {
            let (lo, hi) = leg.limits(0);
            (-lo).min(hi)
        })
        .fold(f64::INFINITY, f64::min);
    (2.0 * reach).clamp(0.0, crate::command::MAX_TURN)
}

fn sole_reference(p: &Vec3, v: &Vec3, a: &Vec3) -> BodyReference {
    sole_reference_yawed(p, v, a, &[0.0; 3])
}

/// A sole reference at `p` (velocity `v`, acceleration `a`) turned by `yaw = [yaw, yaw',
/// yaw'']` about world z (rad, rad/s, rad/s^2); yaw 0 is the identity exactly.
fn sole_reference_yawed(p: &Vec3, v: &Vec3, a: &Vec3, yaw: &[f64; 3]) -> BodyReference {
    let rotation = if yaw[0] == 0.0 {
        UnitQuaternion::identity()
    } else {
        crate::math::yaw_quaternion(yaw[0])
    };
    sole_reference_turned(p, v, a, yaw, rotation)
}

/// [`sole_reference_yawed`] with the rotation of `yaw[0]` given (a stance sole keeps its
/// yaw over many samples, and the rotation of the sample before).
fn sole_reference_turned(
    p: &Vec3,
    v: &Vec3,
    a: &Vec3,
    yaw: &[f64; 3],
    rotation: UnitQuaternion<f64>,
) -> BodyReference {
    BodyReference {
        pose: Iso3::from_parts(Translation3::from(*p), rotation),
        linear_velocity: *v,
        angular_velocity: Vec3::new(0.0, 0.0, yaw[1]),
        linear_acceleration: *a,
        angular_acceleration: Vec3::new(0.0, 0.0, yaw[2]),
    }
}

impl Generator {
    /// A generator for `robot` (cloned into an `Arc`; see [`Generator::with_shared`]).
    pub fn new(robot: &Robot, config: GeneratorConfig) -> Result<Self, Error> {
        Self::with_shared(Arc::new(robot.clone()), config)
    }

    /// A generator for a shared `robot`: checks the configuration, computes the stage-1
    /// planner, the nominal posture's waist offset, the robot's response model and the
    /// filter's gains. Allocates; nothing is computed or changed after.
    ///
    /// # Errors
    /// [`Error::Limit`] for a parameter out of the generator's range (named, with the range
    /// in numbers), the stages' parameter errors, and [`Error::Model`] for a nominal posture
    /// the legs cannot take.
    pub fn with_shared(robot: Arc<Robot>, config: GeneratorConfig) -> Result<Self, Error> {
        let model = robot.model();
        let desc = robot.description();
        let capacity = config.validate(desc.nominal.com_height)?;
        config.filter.validate(config.dt)?;
        let mut stage1 = Stage1Config {
            com_height: desc.nominal.com_height,
            dt: config.dt,
            sole_length: desc.feet.sole_length,
            sole_width: desc.feet.sole_width,
            foot_separation: desc.nominal.foot_separation,
            swing_height: config.swing_height,
            double_support: config.double_support,
            zmp_filter_window: config.zmp_filter_window,
            rest_time: config.planned_rest_time(),
            swing_limits: config.swing_limits,
            limits: StepLimits {
                max_stride: desc.limits.max_stride,
                min_step_width: desc.limits.min_step_width,
                max_step_width: desc.limits.max_step_width,
                max_turn: desc.limits.max_turn.unwrap_or(0.0),
            },
            ..Stage1Config::default()
        };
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
        if desc.limits.max_turn.is_none() {
            stage1.limits.max_turn = derived_max_turn(&left, &right);
        }
        // Stage 1 refuses a plan longer than the buffers before it samples it.
        let planner = Planner::new(stage1)?.with_max_samples(capacity);
        let nominal = robot.nominal_joint_positions();
        let whole_body = WholeBody::new(model, left, right, &nominal).map_err(invalid_nominal)?;
        let waist_offset = nominal_waist_offset(&robot)?;
        let preview = config.filter.preview(config.dt, desc.nominal.com_height);
        // The response model about the standing posture (the soles at rest, side by side).
        let mut wd = WholeBodyData::new(model, &whole_body);
        let half = 0.5 * desc.nominal.foot_separation;
        let standing =
            |y: f64| sole_reference(&Vec3::new(0.0, y, 0.0), &Vec3::zeros(), &Vec3::zeros());
        let response = ResponseModel::measure(
            model,
            &whole_body,
            &mut wd,
            &waist_offset,
            preview.gravity,
            &standing(half),
            &standing(-half),
        )?;
        let filter = DynamicsFilter::new(
            config.filter,
            config.dt,
            desc.nominal.com_height,
            waist_offset,
            capacity,
            response,
        )?;
        let hands = robot.hand_frames();
        let soles = Soles {
            frames: [robot.left_sole_frame(), robot.right_sole_frame()],
            length: desc.feet.sole_length,
            width: desc.feet.sole_width,
        };
        let identity = GeneratorId::of(&robot, &config);
        let reach_stride = feasible::reach_stride(
            model,
            &whole_body,
            &mut wd,
            &waist_offset,
            &planner.config().limits,
            desc.nominal.foot_separation,
        );
        let leg_torques = LegTorques::new(model, &whole_body, &soles);
        Ok(Generator {
            config,
            planner,
            filter,
            whole_body,
            hands,
            soles,
            leg_torques,
            efforts: model.limits.iter().map(|l| l.effort).collect(),
            skip_dynamics: false,
            capacity,
            identity,
            reach_stride,
            robot,
        })
    }

    /// A workspace sized for this generator (allocates).
    #[must_use]
    pub fn new_workspace(&self) -> Workspace {
        let model = self.robot.model();
        let capacity = self.capacity;
        let standing = sole_reference(&Vec3::zeros(), &Vec3::zeros(), &Vec3::zeros());
        let passes = self.config.filter.max_passes;
        // Workspaces are made once (a pool, a controller's own): their memory mapped then.
        let mut plan = Stage1Plan::with_capacity(capacity, self.config.max_steps + 4);
        plan.prefault();
        Workspace {
            wd: WholeBodyData::new(model, &self.whole_body),
            plan,
            soles: [vec![standing; capacity], vec![standing; capacity]],
            soles_ready: 0,
            filter: self.filter.new_workspace(),
            out: FilterOutput::new(capacity, passes),
            corrections: Vec::with_capacity(passes),
            dynamics: Data::new(model),
            streaming: None,
            walk: WalkCommand {
                first_swing: crate::command::Side::Right,
                steps: Vec::with_capacity(self.config.max_steps),
            },
            adjustments: Vec::with_capacity(feasible::MAX_ADJUSTMENTS),
            kept_turn: None,
            goal: None,
            goal_origin: None,
            generator: self.identity,
        }
    }

    /// A pattern with buffers sized for this generator (allocates).
    #[must_use]
    pub fn new_pattern(&self) -> Pattern {
        let m = self.robot.model();
        Pattern::with_capacity(
            self.capacity,
            self.config.max_steps + 4,
            self.config.filter.max_passes,
            (m.nq(), m.nv()),
            self.identity,
        )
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

    /// The stage-1 planner the generator plans with (its configuration built from the robot
    /// and this generator's parameters, the turn limit derived from the legs, the sample limit
    /// the buffers' capacity): stage 1 exactly as [`Generator::generate_into`] runs it.
    pub fn planner(&self) -> &Planner {
        &self.planner
    }

    /// The dynamics filter (its gains, response model and waist offset).
    pub fn filter(&self) -> &DynamicsFilter {
        &self.filter
    }

    /// Samples a pattern may have at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The generator's identity: its robot and configuration ([`GeneratorId`]).
    pub fn identity(&self) -> GeneratorId {
        self.identity
    }

    /// `ws` is this generator's (made by [`Generator::new_workspace`] of this or an equal
    /// generator).
    fn check_workspace(&self, ws: &Workspace) -> Result<(), Error> {
        if ws.generator != self.identity {
            return Err(crate::regen::RegenError::Incompatible {
                what: "the workspace was made by another generator (Generator::new_workspace)",
            }
            .into());
        }
        Ok(())
    }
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

#[cfg(test)]
mod tests {
    use super::Generator;

    /// One generator serves several threads: it is `Sync` (and `Send`), with nothing a
    /// generation writes inside it.
    #[test]
    fn the_generator_is_sync() {
        fn sync<T: Sync + Send>() {}
        sync::<Generator>();
        sync::<super::Workspace>();
    }
}
