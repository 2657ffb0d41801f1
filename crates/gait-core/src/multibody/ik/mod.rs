//! Inverse kinematics of a six-joint leg: base pose and sole pose in, six joint angles out.
//!
//! ## Method
//! When the three hip axes meet in one point `H` and the two ankle axes in one point `A` (as on
//! TALOS and the bundled humanoid; checked by [`LegChain::new`] to 1e-9 m), the leg is solved in
//! closed form, as a chain of Paden-Kahan subproblems (Murray, Li, Sastry, *A Mathematical
//! Introduction to Robotic Manipulation*, 1994, sec. 3.2):
//!
//! 1. **Knee.** `|H - A|` depends on the knee angle only: with `u` the ankle point in the
//!    knee's frame and `w` the hip point in the knee's joint frame,
//!    `|H - A|^2 = C0 - 2 (alpha cos q3 + beta sin q3)` (Rodrigues' formula), which gives two
//!    knee angles or none (the target is out of reach: [`IkError::Unreachable`]).
//! 2. **Ankle.** The vector from `A` to `H`, known in the sole frame from the target and in the
//!    knee frame from the knee angle, is turned by the ankle pitch and roll: subproblem 2
//!    (two rotations about intersecting axes), up to two solutions.
//! 3. **Hip.** The hip's rotation is then known; its third axis, rotated by the first two,
//!    gives subproblem 2 again, and the third angle follows from subproblem 1.
//!
//! Of the up to eight branches, those within the joint limits are kept and the one nearest the
//! seed chosen; if none is within the limits, [`IkError::JointLimit`] names the joint of the
//! least-violating branch. A branch is cut as soon as its knee, ankle or first two hip angles
//! leave the limits (by more than round-off), which cannot change the choice; the full search
//! runs only when nothing within the limits is left, to name the error. The result is
//! verified by one forward pass and, if that misses 1e-12, polished by damped Newton
//! iterations (below): FK reproduces the target to [`IK_TOLERANCE`] or
//! [`IkError::NotConverged`] is returned.
//!
//! On the common humanoid leg (joint frames unrotated; axes z, x, y at the hip, y at the knee,
//! y, x at the ankle; knee and ankle offsets in the sagittal plane; hip and ankle roll limits
//! inside `(-pi/2, pi/2)`, as on TALOS and the bundled humanoid) the same solution is computed
//! by components first (`LegChain::aligned_form`: one acos, five atan2, no subproblem 2 and no
//! candidate search, equal to the route above to 1e-12); it hands over to the route above
//! when both knee angles are within the limits (a nearly straight knee, where the seed
//! chooses) or any angle is beyond its limits (to name the error).
//!
//! Without intersecting axes the solver runs damped Newton (Levenberg-Marquardt) from the seed:
//! `dq = (J^T J + lambda^2 I)^-1 J^T e`, `e` = (position error, `log(R_target R^T)`) in the base
//! frame, `J` the geometric Jacobian at the sole origin, `lambda^2 = 1e-12 + 1e-4 |e|^2`, until
//! `|e| < 1e-12`.

// The solver walks several parallel six-element arrays (angles, limits, seeds) by joint index.
#![allow(clippy::needless_range_loop)]

mod aligned;
mod general;
mod limits;
mod newton;

use super::kinematics::{axis_right_multiply, axis_rotation_cs, FastJoint};
use super::model::{JointKind, Model};
use super::Pose3;
use crate::math::{Iso3, Mat3, Vec3};
use general::Spherical;
pub use limits::JointName;
use nalgebra::{Matrix6, Rotation3, Vector6};
use thiserror::Error;

/// Largest residual (m, rad; norm of the 6-vector) of an accepted IK solution.
pub const IK_TOLERANCE: f64 = 1e-10;

pub use crate::side::Side;

/// Inverse kinematics failed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum IkError {
    /// The sole target is out of the leg's reach.
    #[error("{leg} leg cannot reach its target: {distance} m beyond reach")]
    Unreachable {
        /// The leg.
        leg: Side,
        /// How far the target lies beyond the reachable set (m): for the hip-ankle distance,
        /// the excess over the longest (or shortfall under the shortest) reachable distance;
        /// for a sole orientation the ankle cannot take, the distance of the nearest
        /// reachable ankle-to-hip direction at the same length.
        distance: f64,
    },
    /// Every solution puts a joint beyond its limits.
    #[error(
        "{leg} leg: the target needs joint '{name}' at {value} rad, outside its limits \
         [{lower}, {upper}]"
    )]
    JointLimit {
        /// The leg.
        leg: Side,
        /// The joint's index in [`Model::joint_names`].
        joint: usize,
        /// The joint's URDF name.
        name: JointName,
        /// The angle the target needs (rad).
        value: f64,
        /// Its lower limit (rad).
        lower: f64,
        /// Its upper limit (rad).
        upper: f64,
    },
    /// The numerical solver did not reach the tolerance.
    #[error("{leg} leg: IK did not converge, residual {residual}")]
    NotConverged {
        /// The leg.
        leg: Side,
        /// The final residual (norm of position error in m and rotation error in rad).
        residual: f64,
    },
    /// A target, base pose or seed with NaN or infinite entries.
    #[error("{leg} leg: IK input is not finite")]
    NotFinite {
        /// The leg.
        leg: Side,
    },
    /// The joints given to [`LegChain::new`] do not form a leg.
    #[error("{leg} leg: not a six-joint leg chain: {reason}")]
    InvalidChain {
        /// The leg.
        leg: Side,
        /// What is wrong.
        reason: &'static str,
    },
}

/// The geometry of one leg, precomputed from the model: six revolute joints from the base to
/// the sole, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct LegChain {
    side: Side,
    joints: [usize; 6],
    /// The joints' URDF names, for errors.
    names: [JointName; 6],
    sole_frame: usize,
    /// `parent_from_joint` of the six bodies; the first parent is the base.
    placements: [Pose3; 6],
    /// Joint axes, each in its body frame.
    axes: [Vec3; 6],
    lower: [f64; 6],
    upper: [f64; 6],
    /// Placement of the sole frame in the last body.
    last_from_sole: Pose3,
    spherical: Option<Spherical>,
    /// Each joint classified for the forward pass's fast path (coordinate axis, joint frame
    /// not rotated).
    fast: [FastJoint; 6],
    /// Whether joint `k`'s limits lie inside `(-pi/2, pi/2)`: then a closed-form candidate
    /// with a negative cosine there is out of limits.
    half_plane: [bool; 6],
    /// Whether the leg is the common humanoid one, for [`LegChain::aligned_form`]: joint
    /// frames unrotated, axes z, x, y (hip, one point), y (knee), y, x (ankle, one point),
    /// the knee and ankle offsets in the sagittal (xz) plane, hip and ankle roll limits inside
    /// `(-pi/2, pi/2)`.
    aligned: bool,
}

/// A joint angle with its cosine and sine, computed once and shared by the closed form and
/// the forward kinematics that verifies it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Angle {
    value: f64,
    cos: f64,
    sin: f64,
}

impl Angle {
    #[inline]
    fn of(value: f64) -> Angle {
        let (sin, cos) = value.sin_cos();
        Angle { value, cos, sin }
    }
}

impl LegChain {
    /// The leg of `model` through `joints` (indices into [`Model::joint_names`], hip first,
    /// each the child of the one before, the first a child of the base; all revolute) ending
    /// at frame `sole_frame` (index into [`Model::frames`], fixed to the last joint's body).
    pub fn new(
        model: &Model,
        side: Side,
        joints: [usize; 6],
        sole_frame: usize,
    ) -> Result<LegChain, IkError> {
        let invalid = |reason| IkError::InvalidChain { leg: side, reason };
        let mut placements = [Pose3::identity(); 6];
        let mut axes = [Vec3::zeros(); 6];
        let mut lower = [0.0; 6];
        let mut upper = [0.0; 6];
        for (k, &j) in joints.iter().enumerate() {
            if j >= model.njoints() {
                return Err(invalid("joint index out of range"));
            }
            let body = j + 2;
            let expected_parent = if k == 0 { 1 } else { joints[k - 1] + 2 };
            if model.parents[body] != expected_parent {
                return Err(invalid(
                    "each joint must be the child of the one before, the first of the base",
                ));
            }
            match model.joint_kinds[body] {
                JointKind::Revolute { axis } => axes[k] = axis.into_inner(),
                _ => return Err(invalid("leg joints must be revolute")),
            }
            placements[k] = nalgebra::convert(model.parent_from_joint[body]);
            let lim = &model.limits[j];
            lower[k] = lim.lower;
            upper[k] = lim.upper;
        }
        let frame = model
            .frames
            .get(sole_frame)
            .ok_or(invalid("sole frame index out of range"))?;
        if frame.body != joints[5] + 2 {
            return Err(invalid(
                "the sole frame must be fixed to the last joint's body",
            ));
        }
        let mut chain = LegChain {
            side,
            joints,
            names: joints.map(|j| JointName::new(&model.joint_names[j])),
            sole_frame,
            placements,
            axes,
            lower,
            upper,
            last_from_sole: nalgebra::convert(frame.body_from_frame),
            spherical: None,
            half_plane: [false; 6],
            aligned: false,
            fast: std::array::from_fn(|k| {
                FastJoint::of(
                    &JointKind::Revolute {
                        axis: nalgebra::Unit::new_unchecked(axes[k]),
                    },
                    &placements[k],
                )
            }),
        };
        let margin = 1e-6;
        chain.half_plane = std::array::from_fn(|k| {
            chain.lower[k] > -std::f64::consts::FRAC_PI_2 + margin
                && chain.upper[k] < std::f64::consts::FRAC_PI_2 - margin
        });
        chain.spherical = chain.find_spherical();
        chain.aligned = chain.is_aligned();
        Ok(chain)
    }

    /// Which leg.
    pub fn side(&self) -> Side {
        self.side
    }

    /// The six joint indices (into [`Model::joint_names`]), hip first.
    pub fn joints(&self) -> &[usize; 6] {
        &self.joints
    }

    /// The limits `(lower, upper)` of joint `k` (0 the hip, rad or m).
    pub fn limits(&self, k: usize) -> (f64, f64) {
        (self.lower[k], self.upper[k])
    }

    /// The sole frame's index.
    pub fn sole_frame(&self) -> usize {
        self.sole_frame
    }

    /// The point where the three hip axes meet (base frame), when they do.
    pub(crate) fn hip_point(&self) -> Option<Vec3> {
        self.spherical.as_ref().map(|s| s.hip_in_base)
    }

    /// Whether the closed-form solver applies (hip and ankle axes intersect).
    pub fn is_analytic(&self) -> bool {
        self.spherical.is_some()
    }

    /// The rotation of joint `k` about its axis by `angle` (in its joint frame).
    #[inline]
    fn joint_rotation(&self, k: usize, angle: &Angle) -> Mat3 {
        match self.fast[k] {
            FastJoint::Axis { axis, sign } => {
                axis_right_multiply(axis, angle.cos, sign * angle.sin, &Mat3::identity())
            }
            FastJoint::General => axis_rotation_cs(&self.axes[k], angle.cos, angle.sin),
        }
    }

    /// `m R_k(angle)`: for a coordinate axis only two columns of `m` change.
    #[inline]
    fn times_joint(&self, k: usize, m: &Mat3, angle: &Angle) -> Mat3 {
        match self.fast[k] {
            FastJoint::Axis { axis, sign } => {
                axis_right_multiply(axis, angle.cos, sign * angle.sin, m)
            }
            FastJoint::General => m * axis_rotation_cs(&self.axes[k], angle.cos, angle.sin),
        }
    }

    /// `X_k.R m`, skipping the product when joint `k`'s frame is not rotated.
    #[inline]
    fn placement_times(&self, k: usize, m: &Mat3) -> Mat3 {
        match self.fast[k] {
            FastJoint::Axis { .. } => *m,
            FastJoint::General => self.placements[k].rotation.matrix() * m,
        }
    }

    /// `m X_k.R`, skipping the product when joint `k`'s frame is not rotated.
    #[inline]
    fn after_placement(&self, k: usize, m: &Mat3) -> Mat3 {
        match self.fast[k] {
            FastJoint::Axis { .. } => *m,
            FastJoint::General => m * self.placements[k].rotation.matrix(),
        }
    }

    /// Axis of leg joint `k` in its body frame.
    pub(crate) fn axis(&self, k: usize) -> Vec3 {
        self.axes[k]
    }

    /// `parent_from_joint` of leg body `k` (the first parent is the base).
    pub(crate) fn placement(&self, k: usize) -> &Pose3 {
        &self.placements[k]
    }

    /// Placement of the sole frame in the last leg body.
    pub(crate) fn last_from_sole(&self) -> &Pose3 {
        &self.last_from_sole
    }

    /// Placements of the six leg bodies in the base frame at joint angles `q`.
    pub fn base_from_bodies(&self, q: &[f64; 6]) -> [Pose3; 6] {
        let mut kin = LegKinematics::default();
        self.forward(q, &mut kin);
        kin.bodies
    }

    /// Placement of the sole in the base frame at joint angles `q` (`base_from_sole`).
    pub fn base_from_sole(&self, q: &[f64; 6]) -> Pose3 {
        self.base_from_bodies(q)[5] * self.last_from_sole
    }

    /// `base_from_sole` and the geometric Jacobian of the sole origin in base coordinates
    /// (rows: linear velocity, angular velocity): `[p'; w] = J q'`.
    pub fn jacobian(&self, q: &[f64; 6]) -> (Pose3, Matrix6<f64>) {
        let mut kin = LegKinematics::default();
        self.forward(q, &mut kin);
        (kin.sole, self.jacobian_of(&kin))
    }

    /// Joint angles that put the sole at `sole_target` (`world_from_sole`) with the base at
    /// `base_pose` (`world_from_base`). `seed` picks the branch (nearest within the limits) and
    /// starts the numerical solver. See the module doc for the method and the errors.
    pub fn solve(
        &self,
        model: &Model,
        base_pose: &Iso3,
        sole_target: &Iso3,
        seed: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        let mut kin = LegKinematics::default();
        self.solve_world(model, base_pose, sole_target, seed, &mut kin)?;
        Ok(kin.q)
    }

    /// [`LegChain::solve`] with the leg's forward kinematics at the solution.
    pub(crate) fn solve_world(
        &self,
        model: &Model,
        base_pose: &Iso3,
        sole_target: &Iso3,
        seed: &[f64; 6],
        kin: &mut LegKinematics,
    ) -> Result<(), IkError> {
        debug_assert!(self.joints.iter().all(|&j| j < model.njoints()));
        let finite_iso = |t: &Iso3| {
            t.translation.vector.iter().all(|x| x.is_finite())
                && t.rotation.coords.iter().all(|x| x.is_finite())
        };
        if !finite_iso(base_pose) || !finite_iso(sole_target) || !seed.iter().all(|x| x.is_finite())
        {
            return Err(IkError::NotFinite { leg: self.side });
        }
        let base_from_sole: Pose3 = nalgebra::convert(base_pose.inverse() * sole_target);
        self.solve_kinematics(&base_from_sole, seed, kin)
    }

    /// [`LegChain::solve`] with the target given relative to the base (`base_from_sole`).
    pub fn solve_in_base(
        &self,
        base_from_sole: &Pose3,
        seed: &[f64; 6],
    ) -> Result<[f64; 6], IkError> {
        let mut kin = LegKinematics::default();
        self.solve_kinematics(base_from_sole, seed, &mut kin)?;
        Ok(kin.q)
    }

    /// [`LegChain::solve_in_base`], returning the leg's forward kinematics at the solution
    /// with it (what the verification computed), for the Jacobian and the bias acceleration.
    pub(crate) fn solve_kinematics(
        &self,
        base_from_sole: &Pose3,
        seed: &[f64; 6],
        kin: &mut LegKinematics,
    ) -> Result<(), IkError> {
        let aligned = match &self.spherical {
            Some(sph) if self.aligned => self.aligned_form(sph, base_from_sole)?,
            _ => None,
        };
        let start = match (&self.spherical, aligned) {
            (_, Some(q)) => q,
            (Some(sph), None) => match self.closed_form(sph, base_from_sole, seed, true)? {
                Some(q) => q,
                // No branch within the limits: the full search names the error.
                None => self
                    .closed_form(sph, base_from_sole, seed, false)?
                    .unwrap_or(seed.map(Angle::of)),
            },
            (None, None) => seed.map(Angle::of),
        };
        self.newton(base_from_sole, &start, kin)?;
        let q = &kin.q;
        for k in 0..6 {
            if q[k] < self.lower[k] || q[k] > self.upper[k] {
                return Err(IkError::JointLimit {
                    leg: self.side,
                    joint: self.joints[k],
                    name: self.names[k],
                    value: q[k],
                    lower: self.lower[k],
                    upper: self.upper[k],
                });
            }
        }
        Ok(())
    }
}

/// The leg's forward kinematics at one configuration, kept for reuse by the velocity and
/// acceleration solves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegKinematics {
    /// Joint angles.
    pub(crate) q: [f64; 6],
    /// `parent_from_body` of each leg body.
    pub(crate) local: [Pose3; 6],
    /// `base_from_body` of each leg body.
    pub(crate) bodies: [Pose3; 6],
    /// `base_from_sole`.
    pub(crate) sole: Pose3,
}

impl Default for LegKinematics {
    fn default() -> Self {
        LegKinematics {
            q: [0.0; 6],
            local: [Pose3::identity(); 6],
            bodies: [Pose3::identity(); 6],
            sole: Pose3::identity(),
        }
    }
}

impl LegChain {
    /// Forward kinematics of the leg at `q` (the same products as [`LegChain::jacobian`]).
    #[inline]
    pub(crate) fn forward(&self, q: &[f64; 6], kin: &mut LegKinematics) {
        self.forward_angles(&q.map(Angle::of), kin);
    }

    /// [`LegChain::forward`] from the angles with their cosines and sines.
    #[inline]
    fn forward_angles(&self, angles: &[Angle; 6], kin: &mut LegKinematics) {
        kin.q = angles.map(|a| a.value);
        let mut acc = Pose3::identity();
        for (k, a) in angles.iter().enumerate() {
            let t = self.placements[k].translation;
            let local = self.placement_times(k, &self.joint_rotation(k, a));
            kin.local[k] = Pose3::from_parts(t, Rotation3::from_matrix_unchecked(local));
            acc = match self.fast[k] {
                // A rotation about a coordinate axis: only two columns of the product change.
                FastJoint::Axis { .. } => Pose3::from_parts(
                    (acc.translation.vector + acc.rotation * t.vector).into(),
                    Rotation3::from_matrix_unchecked(self.times_joint(k, acc.rotation.matrix(), a)),
                ),
                FastJoint::General => acc * kin.local[k],
            };
            kin.bodies[k] = acc;
        }
        kin.sole = acc * self.last_from_sole;
    }

    /// The geometric Jacobian of [`LegChain::jacobian`] from forward kinematics already done.
    #[inline]
    pub(crate) fn jacobian_of(&self, kin: &LegKinematics) -> Matrix6<f64> {
        let p = kin.sole.translation.vector;
        let mut jac = Matrix6::zeros();
        for k in 0..6 {
            let z = kin.bodies[k].rotation * self.axes[k];
            let lin = z.cross(&(p - kin.bodies[k].translation.vector));
            jac.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, k).copy_from(&z);
        }
        jac
    }
}
