//! The whole-body state `(q, v, a)` from waist and sole references, and its multibody ZMP:
//! what the stage-2 filter evaluates sample by sample.
//!
//! ## Method
//! - **Posture.** The base is the waist. The legs come from inverse kinematics
//!   ([`LegChain::solve`], seeded with the previous sample's solution); every other joint (arms,
//!   trunk, neck) stays at the nominal posture, fixed relative to the waist, so the hands follow
//!   the waist at a constant offset (sec. 3.4 of the paper).
//! - **Velocities, analytically.** With `r = p_sole - p_waist` (world), the sole's motion
//!   relative to the waist, in waist coordinates, is
//!   `p'_rel = R_w^T (r' - w_w x r)`, `w_rel = R_w^T (w_sole - w_w)`, and equals `J q'` with `J`
//!   the leg's geometric Jacobian at the sole origin in waist coordinates
//!   ([`LegChain::jacobian`]). A 6x6 solve gives the leg joint rates.
//! - **Accelerations, analytically.** Differentiating the same relations
//!   (`d/dt (R_w^T x) = R_w^T (x' - w_w x x)`),
//!   `p''_rel = R_w^T (r'' - dw_w x r - w_w x r' - w_w x (r' - w_w x r))`,
//!   `w'_rel = R_w^T (dw_sole - dw_w - w_w x (w_sole - w_w))`, and these equal
//!   `J q'' + J' q'`; the bias `J' q'` is the leg's forward kinematics with `q'' = 0`
//!   ([`LegChain::bias_acceleration`]). A second solve gives the joint accelerations.
//!
//! - **ZMP, on a reduced model.** The non-leg joints never move here, so the trunk, arms and
//!   head are one rigid body with the waist: [`WholeBody`] builds once a [`ReducedModel`] with
//!   them locked at the nominal posture and merged into the base (14 bodies instead of 32 on
//!   the bundled humanoid), and the multibody ZMP is computed on it, equal to the full
//!   model's to round-off (tested to 1e-12). `q`, `v`, `a` stay full-size.
//! - **One pass over the legs.** When the reduced model is the base and the two chains (always
//!   with [`crate::robot::Robot::whole_body`]), the IK's verification forward pass (the
//!   placements of the six leg bodies) is the only forward kinematics: the bias acceleration,
//!   the joint accelerations and the momentum rate all come from it in one recursion per leg
//!   (`multibody/leg_dynamics.rs`, equal to the general route to round-off). Otherwise the bias
//!   `J' q'` comes from [`LegChain::bias_acceleration`] and the ZMP from
//!   [`super::multibody_zmp`] on the reduced model. On both routes the Jacobian is factored
//!   once for the two solves (two 3x3 blocks at the hip point, `LegSolver`, or nalgebra's
//!   fixed-size LU; `whole_body/solver.rs`).
//!
//! The derivatives are exact for the given references, sample by sample; no finite differences
//! and no future samples. The waist's world-frame velocities are converted to Pinocchio's
//! base-frame `v`: `v_lin = R_w^T p'_w`, `v_ang = R_w^T w_w`, and `a_lin = R_w^T p''_w - v_ang x
//! v_lin` (the derivative of `R_w^T p'_w`), `a_ang = R_w^T dw_w`.

mod bias;
mod solver;
mod state;

pub use state::{whole_body_state, whole_body_trajectory};

use super::centroidal::Zmp;
use super::data::Data;
use super::ik::{IkError, LegChain, LegKinematics, Side};
use super::leg_dynamics::{BaseMotion, BodyRate, LegBodies, LegPass};
use super::model::Model;
use super::reduced::ReducedModel;
use super::MultibodyError;
use crate::math::{Iso3, Vec3};
use crate::SizeError;
use thiserror::Error;

/// Pose, velocity and acceleration of one frame (waist or sole), world frame. Velocities and
/// accelerations are those of the frame origin (classical, not spatial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyReference {
    /// `world_from_frame`.
    pub pose: Iso3,
    /// Velocity of the origin (m/s).
    pub linear_velocity: Vec3,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vec3,
    /// Acceleration of the origin (m/s^2).
    pub linear_acceleration: Vec3,
    /// Angular acceleration (rad/s^2).
    pub angular_acceleration: Vec3,
}

impl BodyReference {
    /// A frame at rest at `pose`.
    pub fn at_rest(pose: Iso3) -> Self {
        BodyReference {
            pose,
            linear_velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            linear_acceleration: Vec3::zeros(),
            angular_acceleration: Vec3::zeros(),
        }
    }

    fn is_finite(&self) -> bool {
        // One branch-free pass over the 19 numbers (this runs twice per sample and pass).
        let t = &self.pose.translation.vector;
        let q = &self.pose.rotation.coords;
        let parts: [&[f64]; 6] = [
            t.as_slice(),
            q.as_slice(),
            self.linear_velocity.as_slice(),
            self.angular_velocity.as_slice(),
            self.linear_acceleration.as_slice(),
            self.angular_acceleration.as_slice(),
        ];
        parts
            .iter()
            .flat_map(|p| p.iter())
            .fold(true, |ok, x| ok & x.is_finite())
    }
}

/// The references of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WholeBodyReference {
    /// The waist (the floating base).
    pub waist: BodyReference,
    /// The left sole frame.
    pub left_sole: BodyReference,
    /// The right sole frame.
    pub right_sole: BodyReference,
}

/// The whole-body state of one sample failed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum StateError {
    /// A leg cannot reach its sole reference.
    #[error(transparent)]
    Ik(#[from] IkError),
    /// The state has no ZMP, or the multibody algorithms refused it.
    #[error(transparent)]
    Multibody(#[from] MultibodyError),
    /// A reference with NaN or infinite entries.
    #[error("the {what} reference is not finite")]
    NotFinite {
        /// `"waist"`, `"left sole"` or `"right sole"`.
        what: &'static str,
    },
    /// Finite references so large that the state or its ZMP overflows `f64`.
    #[error(
        "the ZMP is not finite: the {what} reference is too large for f64 (largest entry \
         {value:e}); a physical reference stays below about 1e6"
    )]
    Overflow {
        /// The reference with the largest entry (`"waist"`, `"left sole"`, `"right sole"`).
        what: &'static str,
        /// That entry.
        value: f64,
    },
    /// The leg Jacobian is singular (a stretched knee): no joint rates for the sole velocity.
    #[error("{leg} leg Jacobian is singular (stretched knee?): joint rates undefined")]
    Singular {
        /// The leg.
        leg: Side,
    },
}

/// A trajectory of whole-body states failed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum TrajectoryError {
    /// An output buffer of the wrong length.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// One sample failed.
    #[error("sample {sample} (t = {time} s): {error}")]
    AtSample {
        /// Index of the sample.
        sample: usize,
        /// Its time (s), `sample * dt`.
        time: f64,
        /// What went wrong.
        error: StateError,
    },
}

/// The whole-body configuration: the two legs and the nominal posture. Immutable, like a
/// [`Model`]; pair it with a [`WholeBodyData`].
#[derive(Debug, Clone, PartialEq)]
pub struct WholeBody {
    legs: [LegChain; 2],
    /// Nominal joint angles (`q[7..]`), legs included (their entries seed the first IK).
    nominal: Vec<f64>,
    /// The model with every non-leg joint locked at the nominal posture (trunk, arms and head
    /// merged into the base): the ZMP recursion runs on it (13 bodies instead of 31 on the
    /// bundled humanoid), exactly to round-off, since those joints never move here.
    reduced: ReducedModel,
    /// The leg bodies in the reduced model, when it is the base and the two chains: then the
    /// accelerations and the ZMP come from one pass over the legs (`leg_dynamics.rs`).
    leg_bodies: Option<LegBodies>,
}

impl WholeBody {
    /// From the two legs and the nominal joint angles (length [`Model::njoints`]).
    pub fn new(
        model: &Model,
        left: LegChain,
        right: LegChain,
        nominal_joints: &[f64],
    ) -> Result<Self, MultibodyError> {
        super::kinematics::check_vector("nominal_joints", nominal_joints, model.njoints())?;
        let mut keep = [0usize; 12];
        keep[..6].copy_from_slice(left.joints());
        keep[6..].copy_from_slice(right.joints());
        let reduced = ReducedModel::new(model, &keep, nominal_joints)?;
        let legs = [left, right];
        let leg_bodies = LegBodies::find(&reduced, &legs);
        Ok(WholeBody {
            legs,
            nominal: nominal_joints.to_vec(),
            reduced,
            leg_bodies,
        })
    }

    /// The leg bodies in the reduced model, on the one-pass route.
    pub(crate) fn leg_bodies(&self) -> Option<&LegBodies> {
        self.leg_bodies.as_ref()
    }

    /// The same, always on the general route (for tests of the one-pass route).
    #[cfg(test)]
    pub(crate) fn general_route(mut self) -> Self {
        self.leg_bodies = None;
        self
    }

    /// The model the ZMP is evaluated on: the full model with every joint but the legs'
    /// locked at the nominal posture (see [`ReducedModel`]). Its frames have the full model's
    /// indices, so `frame_placement`-style lookups on [`WholeBodyData::data`] use it.
    pub fn reduced_model(&self) -> &Model {
        &self.reduced.model
    }

    /// The reduced model with its joint map.
    pub fn reduced(&self) -> &ReducedModel {
        &self.reduced
    }

    /// The leg on `side`.
    pub fn leg(&self, side: Side) -> &LegChain {
        match side {
            Side::Left => &self.legs[0],
            Side::Right => &self.legs[1],
        }
    }

    /// The nominal joint angles.
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    fn seeds(&self) -> [[f64; 6]; 2] {
        let mut seeds = [[0.0; 6]; 2];
        for (seed, leg) in seeds.iter_mut().zip(&self.legs) {
            for (s, &j) in seed.iter_mut().zip(leg.joints()) {
                *s = self.nominal[j];
            }
        }
        seeds
    }
}

/// Buffers of [`whole_body_state`]: sized once, never resized.
#[derive(Debug, Clone, PartialEq)]
pub struct WholeBodyData {
    /// Multibody workspace for the ZMP, on [`WholeBody::reduced_model`].
    data: Data,
    /// The reduced model's configuration (base, then the twelve leg joints).
    q_reduced: Vec<f64>,
    /// Its velocity.
    v_reduced: Vec<f64>,
    /// Its acceleration.
    a_reduced: Vec<f64>,
    /// The configuration of the last sample.
    q: Vec<f64>,
    /// Its velocity.
    v: Vec<f64>,
    /// Its acceleration.
    a: Vec<f64>,
    /// IK seeds (left, right): the last solution.
    seeds: [[f64; 6]; 2],
    /// The legs' forward kinematics at the last solution (left, right), from the IK's
    /// verification, reused by the Jacobians and the bias accelerations.
    legs: [LegKinematics; 2],
    /// On the one-pass route: the base's motion of the last sample (base axes).
    base: BaseMotion,
    /// On the one-pass route: each leg's first pass of the last sample (its joint axes).
    passes: [LegPass; 2],
    /// On the one-pass route: each leg body's momentum rate of the last sample, for the
    /// pattern's inverse dynamics (`leg_torques.rs`).
    rates: [[BodyRate; 6]; 2],
}

impl WholeBodyData {
    /// Buffers for `model` and `whole_body`, the IK seeds at the nominal posture.
    pub fn new(model: &Model, whole_body: &WholeBody) -> Self {
        let mut q = vec![0.0; model.nq()];
        q[6] = 1.0;
        q[7..].copy_from_slice(&whole_body.nominal);
        let reduced = whole_body.reduced_model();
        WholeBodyData {
            data: Data::new(reduced),
            q_reduced: vec![0.0; reduced.nq()],
            v_reduced: vec![0.0; reduced.nv()],
            a_reduced: vec![0.0; reduced.nv()],
            q,
            v: vec![0.0; model.nv()],
            a: vec![0.0; model.nv()],
            seeds: whole_body.seeds(),
            legs: [LegKinematics::default(); 2],
            base: BaseMotion::default(),
            passes: [LegPass::default(); 2],
            rates: [[BodyRate::default(); 6]; 2],
        }
    }

    /// The multibody workspace of the last sample, on [`WholeBody::reduced_model`]: its CoM
    /// position, ZMP and body placements (the bodies' spatial velocities and accelerations
    /// are not kept; run [`super::forward_kinematics_motion`] on [`WholeBodyData::q`] etc.
    /// for them). Body indices are the reduced model's; frame indices are the
    /// full model's (use [`WholeBodyData::frame_position`] or the reduced model's frames).
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// World position of frame `frame` (an index into the full model's frames) at the last
    /// sample, from the reduced model's placements; `None` out of range.
    pub fn frame_position(&self, whole_body: &WholeBody, frame: usize) -> Option<Vec3> {
        let f = whole_body.reduced_model().frames.get(frame)?;
        let origin = nalgebra::Point3::from(f.body_from_frame.translation.vector);
        let world_from_body = self.data.world_from_body(f.body)?;
        Some(world_from_body.transform_point(&origin).coords)
    }

    /// The configuration of the last sample (`nq`).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The velocity of the last sample (`nv`).
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// The acceleration of the last sample (`nv`).
    pub fn a(&self) -> &[f64] {
        &self.a
    }

    /// The legs' forward kinematics of the last sample (left, right).
    pub(crate) fn legs(&self) -> &[LegKinematics; 2] {
        &self.legs
    }

    /// The base's motion of the last sample, on the one-pass route.
    pub(crate) fn base(&self) -> &BaseMotion {
        &self.base
    }

    /// Each leg's first pass of the last sample, on the one-pass route.
    pub(crate) fn passes(&self) -> &[LegPass; 2] {
        &self.passes
    }

    /// Each leg body's momentum rate of the last sample, on the one-pass route.
    pub(crate) fn rates(&self) -> &[[BodyRate; 6]; 2] {
        &self.rates
    }

    /// Resets the IK seeds to the nominal posture.
    pub fn reset_seeds(&mut self, whole_body: &WholeBody) {
        self.seeds = whole_body.seeds();
    }
}

/// Views of the last whole-body state.
#[derive(Debug, Clone, Copy)]
pub struct WholeBodyState<'a> {
    /// Configuration (`nq`).
    pub q: &'a [f64],
    /// Velocity (`nv`), Pinocchio's convention.
    pub v: &'a [f64],
    /// Acceleration (`nv`).
    pub a: &'a [f64],
    /// Its multibody ZMP.
    pub zmp: &'a Zmp,
}
