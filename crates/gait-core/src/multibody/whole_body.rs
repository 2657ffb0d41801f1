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
//!   with [`WholeBody::from_robot`]), the IK's verification forward pass (the placements of the
//!   six leg bodies) is the only forward kinematics: the bias acceleration, the joint
//!   accelerations and the momentum rate all come from it in one recursion per leg
//!   (`multibody/leg_dynamics.rs`, equal to the general route to round-off). Otherwise the bias
//!   `J' q'` comes from [`LegChain::bias_acceleration`] and the ZMP from
//!   [`super::multibody_zmp`] on the reduced model. On both routes the Jacobian is factored
//!   once for the two solves (two 3x3 blocks at the hip point, `LegSolver`, or an LU).
//!
//! The derivatives are exact for the given references, sample by sample; no finite differences
//! and no future samples. The waist's world-frame velocities are converted to Pinocchio's
//! base-frame `v`: `v_lin = R_w^T p'_w`, `v_ang = R_w^T w_w`, and `a_lin = R_w^T p''_w - v_ang x
//! v_lin` (the derivative of `R_w^T p'_w`), `a_ang = R_w^T dw_w`.

use super::centroidal::{multibody_zmp, Zmp};
use super::data::Data;
use super::ik::{IkError, LegChain, LegKinematics, Side};
use super::leg_dynamics::{first_pass, BaseMotion, LegBodies, Sums};
use super::model::Model;
use super::reduced::ReducedModel;
use super::{MultibodyError, Pose3};
use crate::math::{Iso3, Vec3};
use crate::SizeError;
use nalgebra::{Matrix6, Vector6};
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

    /// Both legs of `robot` and its nominal posture.
    pub fn from_robot(robot: &crate::robot::Robot) -> Result<Self, IkError> {
        let left = LegChain::from_robot(robot, Side::Left)?;
        let right = LegChain::from_robot(robot, Side::Right)?;
        let nominal = robot.nominal_joint_positions();
        WholeBody::new(robot.model(), left, right, &nominal).map_err(|_| IkError::InvalidChain {
            leg: Side::Left,
            reason: "the nominal posture does not fit the model",
        })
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

/// LU factorisation with partial pivoting of a 6x6 matrix (Golub and Van Loan, *Matrix
/// Computations*, alg. 3.4.1), factored once for the two solves of a leg (rates, then
/// accelerations).
struct Lu6 {
    /// `L` below the diagonal (unit diagonal implied), `U` on and above it; rows permuted.
    lu: [[f64; 6]; 6],
    /// Row `i` of `lu` is row `perm[i]` of the matrix.
    perm: [usize; 6],
}

impl Lu6 {
    /// `None` when a pivot is below [`SINGULAR`] times the largest entry (a singular matrix).
    #[inline]
    fn new(m: &Matrix6<f64>) -> Option<Self> {
        let tiny = SINGULAR * m.amax();
        let mut a: [[f64; 6]; 6] = std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]));
        let mut perm = [0, 1, 2, 3, 4, 5];
        for k in 0..6 {
            let mut p = k;
            let mut best = a[k][k].abs();
            for (i, row) in a.iter().enumerate().skip(k + 1) {
                if row[k].abs() > best {
                    best = row[k].abs();
                    p = i;
                }
            }
            // NaN-safe: a NaN pivot is refused too.
            if best.is_nan() || best <= tiny {
                return None;
            }
            a.swap(k, p);
            perm.swap(k, p);
            let pivot_row = a[k];
            let inv = 1.0 / pivot_row[k];
            for row in a.iter_mut().skip(k + 1) {
                let f = row[k] * inv;
                row[k] = f;
                for j in k + 1..6 {
                    row[j] -= f * pivot_row[j];
                }
            }
        }
        Some(Lu6 { lu: a, perm })
    }

    /// `x` with `M x = b`.
    #[inline]
    fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        let mut x: [f64; 6] = std::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..6 {
            for j in 0..i {
                x[i] -= self.lu[i][j] * x[j];
            }
        }
        for i in (0..6).rev() {
            for j in i + 1..6 {
                x[i] -= self.lu[i][j] * x[j];
            }
            x[i] /= self.lu[i][i];
        }
        Vector6::from(x)
    }
}

/// The leg Jacobian `J` (sole origin, base axes) factored for `J x = (lin, ang)`.
///
/// When the hip axes meet at a point `H`, the hip joints move no point of the sole body at `H`:
/// at `H` the Jacobian is block triangular, `[0 M; N K]` (columns hip, then knee and ankle),
/// and `J x = (lin, ang)` splits into `M x_kneeankle = lin + ang x (H - p_sole)` and
/// `N x_hip = ang - K x_kneeankle`, two 3x3 solves (by cross products). Otherwise an LU
/// of the whole 6x6.
enum LegSolver {
    /// The two 3x3 blocks, inverted: rows of `M^-1` and `N^-1` (adjugate over determinant),
    /// the ankle-joint axes `K`, and `H - p_sole`.
    Split {
        m_inv: [Vec3; 3],
        n_inv: [Vec3; 3],
        k: [Vec3; 3],
        lever: Vec3,
    },
    Lu(Lu6),
}

/// A Jacobian (block) counts as singular when its determinant is below this fraction of the
/// product of its column lengths (for the knee block: a knee within about 1e-6 rad of
/// straight), where the joint rates would exceed the sole's speed by ~1e6 per metre of leg.
const SINGULAR: f64 = 1e-6;

/// Rows of the inverse of the 3x3 matrix with columns `a, b, c`, or `None` when singular
/// (relative to the columns' lengths, [`SINGULAR`]).
#[inline]
fn inverse_rows(a: &Vec3, b: &Vec3, c: &Vec3) -> Option<[Vec3; 3]> {
    let (bc, ca, ab) = (b.cross(c), c.cross(a), a.cross(b));
    let det = a.dot(&bc);
    // |det| <= SINGULAR |a| |b| |c|, squared (no square roots).
    let scale2 = a.norm_squared() * b.norm_squared() * c.norm_squared();
    if !det.is_finite() || det * det <= SINGULAR * SINGULAR * scale2 {
        return None;
    }
    let inv = 1.0 / det;
    Some([bc * inv, ca * inv, ab * inv])
}

impl LegSolver {
    #[inline]
    fn new(leg: &LegChain, kin: &LegKinematics) -> Option<LegSolver> {
        let Some(h) = leg.hip_point() else {
            return Lu6::new(&leg.jacobian_of(kin)).map(LegSolver::Lu);
        };
        let axis = |j: usize| kin.bodies[j].rotation * leg.axis(j);
        let column = |j: usize| axis(j).cross(&(h - kin.bodies[j].translation.vector));
        let m_inv = inverse_rows(&column(3), &column(4), &column(5))?;
        let n_inv = inverse_rows(&axis(0), &axis(1), &axis(2))?;
        Some(LegSolver::Split {
            m_inv,
            n_inv,
            k: [axis(3), axis(4), axis(5)],
            lever: h - kin.sole.translation.vector,
        })
    }

    /// `x` with `J x = (lin, ang)`.
    #[inline]
    fn solve(&self, lin: &Vec3, ang: &Vec3) -> [f64; 6] {
        match self {
            LegSolver::Split {
                m_inv,
                n_inv,
                k,
                lever,
            } => {
                let at_hip = lin + ang.cross(lever);
                let (x3, x4, x5) = (
                    m_inv[0].dot(&at_hip),
                    m_inv[1].dot(&at_hip),
                    m_inv[2].dot(&at_hip),
                );
                let rest = ang - k[0] * x3 - k[1] * x4 - k[2] * x5;
                [
                    n_inv[0].dot(&rest),
                    n_inv[1].dot(&rest),
                    n_inv[2].dot(&rest),
                    x3,
                    x4,
                    x5,
                ]
            }
            LegSolver::Lu(lu) => lu.solve(&to_vector6(lin, ang)).into(),
        }
    }
}

fn to_vector6(lin: &Vec3, ang: &Vec3) -> Vector6<f64> {
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

/// The state `(q, v, a)` matching the references `refs` and its multibody ZMP (module doc).
pub fn whole_body_state<'d>(
    model: &Model,
    whole_body: &WholeBody,
    wd: &'d mut WholeBodyData,
    refs: &WholeBodyReference,
) -> Result<WholeBodyState<'d>, StateError> {
    debug_assert!(
        wd.data.fits(whole_body.reduced_model()) && wd.q.len() == model.nq(),
        "WholeBodyData was made for another model"
    );
    for (r, what) in [
        (&refs.waist, "waist"),
        (&refs.left_sole, "left sole"),
        (&refs.right_sole, "right sole"),
    ] {
        if !r.is_finite() {
            return Err(StateError::NotFinite { what });
        }
    }
    let waist = &refs.waist;
    let world_from_base: Pose3 = nalgebra::convert(waist.pose);
    let rt = world_from_base.rotation.matrix().transpose();
    let (wb, vb) = (waist.angular_velocity, waist.linear_velocity);

    // Base.
    let p = waist.pose.translation.vector;
    let quat = waist.pose.rotation.coords; // x y z w
    wd.q[..3].copy_from_slice(p.as_slice());
    wd.q[3..7].copy_from_slice(quat.as_slice());
    let v_lin = rt * vb;
    let v_ang = rt * wb;
    let a_lin = rt * waist.linear_acceleration - v_ang.cross(&v_lin);
    let a_ang = rt * waist.angular_acceleration;
    wd.v[..3].copy_from_slice(v_lin.as_slice());
    wd.v[3..6].copy_from_slice(v_ang.as_slice());
    wd.a[..3].copy_from_slice(a_lin.as_slice());
    wd.a[3..6].copy_from_slice(a_ang.as_slice());
    // Everything but the legs: nominal and still.
    wd.q[7..].copy_from_slice(&whole_body.nominal);
    wd.v[6..].fill(0.0);
    wd.a[6..].fill(0.0);

    // The legs. With `leg_bodies` (always from `WholeBody::from_robot`) the accelerations and
    // the momentum rate come from one pass over each leg (`leg_dynamics.rs`); otherwise the
    // bias `J' q'` has its own pass and the ZMP the reduced model's forward pass.
    let reduced = &whole_body.reduced;
    let one_pass = whole_body.leg_bodies.as_ref();
    let base = BaseMotion {
        omega: v_ang,
        domega: a_ang,
        acc: rt * waist.linear_acceleration,
    };
    let mut sums = Sums::of_base(&reduced.model.inertias[1], &base);
    let upright = world_from_base.rotation.matrix() == &crate::math::Mat3::identity();
    wd.data.world_from_body[1] = world_from_base;
    for (k, (leg, sole)) in whole_body
        .legs
        .iter()
        .zip([&refs.left_sole, &refs.right_sole])
        .enumerate()
    {
        let kin = &mut wd.legs[k];
        // The references were checked finite above and the seeds are the last solution.
        let world_from_sole: Pose3 = nalgebra::convert(sole.pose);
        let base_from_sole = world_from_base.inv_mul(&world_from_sole);
        leg.solve_kinematics(&base_from_sole, &wd.seeds[k], kin)?;
        let solver = LegSolver::new(leg, kin).ok_or(StateError::Singular { leg: leg.side() })?;
        // Joint rates from the sole's twist relative to the base (module doc).
        let r = sole.pose.translation.vector - p;
        let r_dot = sole.linear_velocity - vb;
        let x = r_dot - wb.cross(&r);
        let w_rel_world = sole.angular_velocity - wb;
        let qd = solver.solve(&(rt * x), &(rt * w_rel_world));
        let qdd = match one_pass {
            Some(bodies) => {
                let pass = first_pass(leg, kin, &base, &qd);
                let lin = rt * sole.linear_acceleration - pass.sole_acc;
                let ang = rt * sole.angular_acceleration - pass.sole_domega;
                let qdd = solver.solve(&lin, &ang);
                sums.add_leg(&reduced.model, &bodies.index[k], kin, &pass, &qdd);
                for (i, &b) in bodies.index[k].iter().enumerate() {
                    wd.data.world_from_body[b] = if upright {
                        // The same numbers as the product with an identity rotation, for less.
                        let body = &kin.bodies[i];
                        Pose3::from_parts((p + body.translation.vector).into(), body.rotation)
                    } else {
                        world_from_base * kin.bodies[i]
                    };
                }
                qdd
            }
            None => {
                let lin = rt
                    * (sole.linear_acceleration
                        - waist.linear_acceleration
                        - waist.angular_acceleration.cross(&r)
                        - wb.cross(&r_dot)
                        - wb.cross(&x));
                let ang = rt
                    * (sole.angular_acceleration
                        - waist.angular_acceleration
                        - wb.cross(&w_rel_world));
                let bias = leg.bias_acceleration_of(kin, &qd);
                let bias_lin = Vec3::new(bias[0], bias[1], bias[2]);
                let bias_ang = Vec3::new(bias[3], bias[4], bias[5]);
                solver.solve(&(lin - bias_lin), &(ang - bias_ang))
            }
        };
        for (i, &j) in leg.joints().iter().enumerate() {
            wd.q[7 + j] = kin.q[i];
            wd.v[6 + j] = qd[i];
            wd.a[6 + j] = qdd[i];
        }
        wd.seeds[k] = kin.q;
    }
    let zmp = if one_pass.is_some() {
        let (com, zmp) = sums.zmp(wd.data.mass, &reduced.model.gravity, &world_from_base)?;
        wd.data.com.position = com;
        wd.data.zmp = zmp;
        &wd.data.zmp
    } else {
        reduced.reduce_state(&wd.q, 7, &mut wd.q_reduced);
        reduced.reduce_state(&wd.v, 6, &mut wd.v_reduced);
        reduced.reduce_state(&wd.a, 6, &mut wd.a_reduced);
        multibody_zmp(
            &reduced.model,
            &mut wd.data,
            &wd.q_reduced,
            &wd.v_reduced,
            &wd.a_reduced,
        )?
    };
    if !(zmp.point.x.is_finite() && zmp.point.y.is_finite()) {
        return Err(overflow(refs));
    }
    Ok(WholeBodyState {
        q: &wd.q,
        v: &wd.v,
        a: &wd.a,
        zmp,
    })
}

/// [`StateError::Overflow`] naming the reference with the entry of largest magnitude.
#[cold]
fn overflow(refs: &WholeBodyReference) -> StateError {
    let mut largest = ("waist", 0.0f64);
    for (r, what) in [
        (&refs.waist, "waist"),
        (&refs.left_sole, "left sole"),
        (&refs.right_sole, "right sole"),
    ] {
        let t = &r.pose.translation.vector;
        for x in t
            .iter()
            .chain(r.linear_velocity.iter())
            .chain(r.angular_velocity.iter())
            .chain(r.linear_acceleration.iter())
            .chain(r.angular_acceleration.iter())
        {
            if x.abs() > largest.1.abs() {
                largest = (what, *x);
            }
        }
    }
    StateError::Overflow {
        what: largest.0,
        value: largest.1,
    }
}

/// [`whole_body_state`] for `refs.len()` samples `dt` seconds apart, into caller buffers:
/// `q_out` (`N nq`, row-major), `v_out` and `a_out` (`N nv`), `zmp_out` (`N 2`, the ZMP's
/// `x, y`). The IK seeds start at the nominal posture and follow the solution. Allocates
/// nothing.
#[allow(clippy::too_many_arguments)]
pub fn whole_body_trajectory(
    model: &Model,
    whole_body: &WholeBody,
    wd: &mut WholeBodyData,
    refs: &[WholeBodyReference],
    dt: f64,
    q_out: &mut [f64],
    v_out: &mut [f64],
    a_out: &mut [f64],
    zmp_out: &mut [f64],
) -> Result<(), TrajectoryError> {
    let n = refs.len();
    let (nq, nv) = (model.nq(), model.nv());
    for (name, buf, width) in [
        ("q_out", &*q_out, nq),
        ("v_out", &*v_out, nv),
        ("a_out", &*a_out, nv),
        ("zmp_out", &*zmp_out, 2),
    ] {
        if buf.len() != n * width {
            return Err(SizeError {
                name,
                expected: n * width,
                got: buf.len(),
            }
            .into());
        }
    }
    wd.reset_seeds(whole_body);
    for (k, r) in refs.iter().enumerate() {
        let s = whole_body_state(model, whole_body, wd, r).map_err(|error| {
            TrajectoryError::AtSample {
                sample: k,
                time: k as f64 * dt,
                error,
            }
        })?;
        q_out[k * nq..(k + 1) * nq].copy_from_slice(s.q);
        v_out[k * nv..(k + 1) * nv].copy_from_slice(s.v);
        a_out[k * nv..(k + 1) * nv].copy_from_slice(s.a);
        zmp_out[2 * k] = s.zmp.point.x;
        zmp_out[2 * k + 1] = s.zmp.point.y;
    }
    Ok(())
}

impl LegChain {
    /// `J' q'`: the sole's acceleration relative to the base with `q'' = 0` (rows: classical
    /// linear acceleration of the sole origin, angular acceleration; base coordinates). The
    /// leg's forward pass (see [`super::kinematics`]) from a base at rest.
    pub fn bias_acceleration(&self, q: &[f64; 6], qd: &[f64; 6]) -> Vector6<f64> {
        let mut kin = LegKinematics::default();
        self.forward(q, &mut kin);
        self.bias_acceleration_of(&kin, qd)
    }

    /// [`LegChain::bias_acceleration`] from the leg's forward kinematics.
    pub(crate) fn bias_acceleration_of(&self, kin: &LegKinematics, qd: &[f64; 6]) -> Vector6<f64> {
        use super::kinematics::Motion;
        let mut vel = Motion::zero();
        let mut acc = Motion::zero();
        for (k, parent_from_body) in kin.local.iter().enumerate() {
            let s_qd = Motion {
                linear: Vec3::zeros(),
                angular: self.axis(k) * qd[k],
            };
            let vp = vel.to_child(parent_from_body);
            vel = Motion {
                linear: vp.linear,
                angular: vp.angular + s_qd.angular,
            };
            let ap = acc.to_child(parent_from_body);
            let bias = vel.cross(&s_qd);
            acc = Motion {
                linear: ap.linear + bias.linear,
                angular: ap.angular + bias.angular,
            };
        }
        let last_from_sole = self.last_from_sole();
        let vs = vel.to_child(last_from_sole);
        let as_ = acc.to_child(last_from_sole);
        let base_r_sole = kin.bodies[5].rotation * last_from_sole.rotation;
        let classical = as_.linear + vs.angular.cross(&vs.linear);
        to_vector6(&(base_r_sole * classical), &(base_r_sole * as_.angular))
    }
}
