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

use super::kinematics::{axis_right_multiply, axis_rotation_cs, FastJoint};
use super::model::{JointKind, Model};
use super::Pose3;
use crate::math::{Iso3, Mat3, Vec3};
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

/// A joint's URDF name held inline, so that the errors raised on the hot path stay `Copy`:
/// up to [`JointName::CAPACITY`] bytes; a longer name is cut at a character boundary and
/// shown with a trailing `...`.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct JointName {
    bytes: [u8; JointName::CAPACITY],
    len: u8,
    cut: bool,
}

impl JointName {
    /// The longest name held whole (bytes).
    pub const CAPACITY: usize = 22;

    /// `name`, cut to [`JointName::CAPACITY`] bytes if longer.
    pub fn new(name: &str) -> JointName {
        let mut len = name.len().min(Self::CAPACITY);
        while !name.is_char_boundary(len) {
            len -= 1;
        }
        let mut bytes = [0; Self::CAPACITY];
        bytes[..len].copy_from_slice(&name.as_bytes()[..len]);
        JointName {
            bytes,
            len: len as u8,
            cut: len < name.len(),
        }
    }

    /// The name (its first [`JointName::CAPACITY`] bytes).
    pub fn as_str(&self) -> &str {
        // Cut at a character boundary of a `&str` in `new`.
        std::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or("?")
    }
}

impl std::fmt::Display for JointName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())?;
        if self.cut {
            f.write_str("...")?;
        }
        Ok(())
    }
}

impl std::fmt::Debug for JointName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "\"{self}\"")
    }
}

/// The intersection points that make the closed form possible.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spherical {
    /// Hip point `H` in the base frame.
    hip_in_base: Vec3,
    /// `H` in the frame of the hip's third body.
    hip_in_b2: Vec3,
    /// Ankle point `A` in the knee body's frame.
    ankle_in_b3: Vec3,
    /// `A` in the last (ankle roll) body's frame.
    ankle_in_b5: Vec3,
    /// Constants of the closed form, derived from the above and the chain once.
    pre: ClosedFormConstants,
}

/// Everything in the closed form that does not depend on the target, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ClosedFormConstants {
    /// `(C0, alpha, beta, rho)` of the knee equation.
    knee: (f64, f64, f64, f64),
    /// `atan2(beta, alpha)`.
    phi: f64,
    /// Its cosine and sine.
    phi_cs: (f64, f64),
    /// The hip point in the knee's joint frame.
    hip_in_knee_joint: Vec3,
    /// `last_from_sole^-1`.
    sole_from_last: Pose3,
    /// Third hip axis in the first hip body's frame.
    hip_w2: Vec3,
    /// A vector normal to `hip_w2`, turned by the third hip joint (subproblem 1).
    hip_n: Vec3,
    /// The ankle's subproblem 2: axes `s4` and the ankle roll axis in the ankle pitch
    /// body's frame, `X5.R s5`.
    ankle_pair: AxisPair,
    /// The hip's subproblem 2: axes `s0` and the second hip axis in the first hip body's
    /// frame, `X1.R s1`.
    hip_pair: AxisPair,
    /// `hip_m^T hip_w2` and `hip_m^T hip_n` (`hip_m = X1.R X2.R`): the two vectors the hip
    /// step turns.
    hip_m_w2: Vec3,
    hip_m_n: Vec3,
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

/// Closest point to a set of lines (point, unit direction) and its largest distance to them.
fn lines_meet(lines: &[(Vec3, Vec3)]) -> Option<(Vec3, f64)> {
    let mut m = Mat3::zeros();
    let mut b = Vec3::zeros();
    for (p, d) in lines {
        let proj = Mat3::identity() - d * d.transpose();
        m += proj;
        b += proj * p;
    }
    let x = m.try_inverse()? * b;
    let worst = lines
        .iter()
        .map(|(p, d)| {
            let r = x - p;
            (r - d * d.dot(&r)).norm()
        })
        .fold(0.0, f64::max);
    Some((x, worst))
}

/// Subproblem 1 as `(x, y)`, the angle being `atan2(y, x)`: `x` and `y` are the angle's cosine
/// and sine times the same positive length.
#[inline]
fn subproblem1_xy(axis: &Vec3, p: &Vec3, q: &Vec3) -> (f64, f64) {
    let pp = p - axis * axis.dot(p);
    let qp = q - axis * axis.dot(q);
    (pp.dot(&qp), axis.dot(&pp.cross(&qp)))
}

/// An angle, its cosine and its sine from subproblem 1's `(x, y)`.
#[inline]
fn angle_of((x, y): (f64, f64)) -> Angle {
    // |x|, |y| are products of lengths of a leg (about 1e-2 to 1 m^2): no overflow.
    let h = (x * x + y * y).sqrt();
    if h > 0.0 {
        let inv = 1.0 / h;
        Angle {
            value: y.atan2(x),
            cos: x * inv,
            sin: y * inv,
        }
    } else {
        Angle::of(0.0)
    }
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

/// The two axes of a subproblem 2 and what it needs of them alone, computed once per chain.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisPair {
    w1: Vec3,
    w2: Vec3,
    /// `w1 . w2`.
    c: f64,
    /// `1 / (1 - c^2)`.
    inv_det: f64,
    /// `w1 x w2`.
    n: Vec3,
    /// `|n|^2` and its inverse.
    n2: f64,
    inv_n2: f64,
}

impl AxisPair {
    fn new(w1: Vec3, w2: Vec3) -> AxisPair {
        let c = w1.dot(&w2);
        let n = w1.cross(&w2);
        let n2 = n.norm_squared();
        AxisPair {
            w1,
            w2,
            c,
            inv_det: 1.0 / (1.0 - c * c),
            n,
            n2,
            inv_n2: 1.0 / n2,
        }
    }

    /// Subproblem 2 (Paden–Kahan): for `rot(w1, t1) rot(w2, t2) p = q` with unit axes through
    /// the origin, not parallel, the two points `z = rot(w2, t2) p = rot(w1, -t1) q` (possibly
    /// equal), or `Err(distance)` when none exists, `distance` the shortfall of the normal
    /// component. Each gives `t2 = subproblem1(w2, p, z)` and `t1 = subproblem1(w1, z, q)`.
    #[inline]
    fn points(&self, p: &Vec3, q: &Vec3) -> Result<[Vec3; 2], f64> {
        let c = self.c;
        let (w1q, w2p) = (self.w1.dot(q), self.w2.dot(p));
        let alpha = (w1q - c * w2p) * self.inv_det;
        let beta = (w2p - c * w1q) * self.inv_det;
        let p2 = p.norm_squared();
        let g2 = (p2 - alpha * alpha - beta * beta - 2.0 * alpha * beta * c) * self.inv_n2;
        let g = if g2 >= 0.0 {
            g2.sqrt()
        } else if g2 > -1e-12 * p2.max(1e-300) {
            0.0
        } else {
            return Err((-g2 * self.n2).sqrt());
        };
        let z0 = self.w1 * alpha + self.w2 * beta;
        Ok([z0 + self.n * g, z0 - self.n * g])
    }
}

/// The rotation vector (axis times angle) of the rotation matrix `r`, robust near the identity
/// (where nalgebra's `scaled_axis` can return NaN for a matrix a rounding error off
/// orthogonal) and near a half turn.
pub(crate) fn log3(r: &Mat3) -> Vec3 {
    let v = Vec3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let sin = v.norm();
    let cos = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    if sin > 1e-8 {
        return v * (sin.atan2(cos) / sin);
    }
    if cos > 0.0 {
        // Near the identity: the first-order term is exact to O(angle^3).
        return v;
    }
    let angle = sin.atan2(cos);
    // Near a half turn: r + I = 2 axis axis^T; take its largest column.
    let b = r + Mat3::identity();
    let mut best = 0;
    for k in 1..3 {
        if b.column(k).norm_squared() > b.column(best).norm_squared() {
            best = k;
        }
    }
    let axis = b.column(best).normalize();
    let axis = if axis.dot(&v) < 0.0 { -axis } else { axis };
    axis * angle
}

/// Round-off the closed forms allow beyond a joint limit (the Newton polish and the final
/// check settle it).
const LIMIT_ROUND_OFF: f64 = 1e-12;

/// `x` shifted by a multiple of 2 pi into `[lower, upper]` where possible.
fn wrap_into(x: f64, lower: f64, upper: f64) -> f64 {
    use std::f64::consts::TAU;
    let mut y = x;
    if y < lower {
        y += TAU * ((lower - y) / TAU).ceil();
    } else if y > upper {
        y -= TAU * ((y - upper) / TAU).ceil();
    }
    if y >= lower && y <= upper {
        y
    } else {
        x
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

    /// `value` shifted by a multiple of 2 pi into joint `k`'s limits where possible.
    fn wrapped(&self, k: usize, value: f64) -> f64 {
        wrap_into(value, self.lower[k], self.upper[k])
    }

    /// How far `value` lies beyond joint `k`'s limits (0 within them).
    fn violation(&self, k: usize, value: f64) -> f64 {
        (self.lower[k] - value).max(0.0) + (value - self.upper[k]).max(0.0)
    }

    /// Whether the leg is axis-aligned (the `aligned` field).
    fn is_aligned(&self) -> bool {
        const TOL: f64 = 1e-12;
        let axes_ok = self.fast.iter().zip([2, 0, 1, 1, 1, 0]).all(|(f, want)| {
            matches!(f, FastJoint::Axis { axis, sign } if *axis == want && *sign == 1.0)
        });
        let t = |k: usize| self.placements[k].translation.vector;
        let at_joint = [1, 2, 5].iter().all(|&k| t(k).norm() < TOL);
        let sagittal = t(3).y.abs() < TOL && t(4).y.abs() < TOL;
        let ankle_at_joint = self
            .spherical
            .as_ref()
            .is_some_and(|s| s.ankle_in_b5.norm() < 1e-9 && (s.hip_in_base - t(0)).norm() < 1e-9);
        axes_ok
            && at_joint
            && sagittal
            && ankle_at_joint
            && self.half_plane[1]
            && self.half_plane[5]
    }

    /// The leg on `side` of `robot` (its description's leg joints and sole frame).
    pub fn from_robot(robot: &crate::robot::Robot, side: Side) -> Result<LegChain, IkError> {
        let (joints, sole) = match side {
            Side::Left => (robot.left_leg_joints(), robot.left_sole_frame()),
            Side::Right => (robot.right_leg_joints(), robot.right_sole_frame()),
        };
        LegChain::new(robot.model(), side, joints, sole)
    }

    /// The hip and ankle intersection points, when the axes meet.
    fn find_spherical(&self) -> Option<Spherical> {
        const TOL: f64 = 1e-9;
        let x = &self.placements;
        let line = |t: &Pose3, k: usize| (t.translation.vector, t.rotation * self.axes[k]);
        let t0 = x[0];
        let t1 = t0 * x[1];
        let t2 = t1 * x[2];
        let (hip_in_base, err) = lines_meet(&[line(&t0, 0), line(&t1, 1), line(&t2, 2)])?;
        if err > TOL {
            return None;
        }
        let t4 = x[4];
        let t5 = t4 * x[5];
        let (ankle_in_b3, err) = lines_meet(&[line(&t4, 4), line(&t5, 5)])?;
        if err > TOL {
            return None;
        }
        let hip_in_b2 = t2.inverse_transform_point(&hip_in_base.into()).coords;
        let ankle_in_b5 = t5.inverse_transform_point(&ankle_in_b3.into()).coords;
        // The knee must change the hip-ankle distance.
        let knee = self.knee_coefficients(&hip_in_b2, &ankle_in_b3);
        if knee.3 < TOL {
            return None;
        }
        let phi = knee.2.atan2(knee.1);
        let hip_m = x[1].rotation.matrix() * x[2].rotation.matrix();
        let hip_w2 = hip_m * self.axes[2];
        let n = hip_w2.cross(&Vec3::x());
        let hip_n = if n.norm_squared() < 1e-6 {
            hip_w2.cross(&Vec3::y())
        } else {
            n
        };
        Some(Spherical {
            hip_in_base,
            hip_in_b2,
            ankle_in_b3,
            ankle_in_b5,
            pre: ClosedFormConstants {
                knee,
                phi,
                phi_cs: (phi.cos(), phi.sin()),
                hip_in_knee_joint: x[3].inverse_transform_point(&hip_in_b2.into()).coords,
                sole_from_last: self.last_from_sole.inverse(),
                hip_w2,
                hip_n,
                ankle_pair: AxisPair::new(self.axes[4], x[5].rotation * self.axes[5]),
                hip_pair: AxisPair::new(self.axes[0], x[1].rotation * self.axes[1]),
                hip_m_w2: hip_m.transpose() * hip_w2,
                hip_m_n: hip_m.transpose() * hip_n,
            },
        })
    }

    /// `(C0, alpha, beta, rho)` of the knee equation (module doc).
    fn knee_coefficients(&self, hip_in_b2: &Vec3, ankle_in_b3: &Vec3) -> (f64, f64, f64, f64) {
        let s = self.axes[3];
        let u = *ankle_in_b3;
        let w = self.placements[3]
            .inverse_transform_point(&(*hip_in_b2).into())
            .coords;
        let (sw, su) = (s.dot(&w), s.dot(&u));
        let c0 = u.norm_squared() + w.norm_squared() - 2.0 * sw * su;
        let alpha = w.dot(&u) - sw * su;
        let beta = w.dot(&s.cross(&u));
        (c0, alpha, beta, alpha.hypot(beta))
    }

    /// Which leg.
    pub fn side(&self) -> Side {
        self.side
    }

    /// The six joint indices (into [`Model::joint_names`]), hip first.
    pub fn joints(&self) -> &[usize; 6] {
        &self.joints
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

    /// The two knee angles that put the hip and ankle points `dist` apart (module doc, step 1),
    /// or [`IkError::Unreachable`].
    fn knees(&self, sph: &Spherical, dist: f64) -> Result<[Angle; 2], IkError> {
        let (side, pre) = (self.side, &sph.pre);
        let (c0, _, _, rho) = pre.knee;
        let ratio = (c0 - dist * dist) / (2.0 * rho);
        let ratio = if ratio.abs() > 1.0 {
            if ratio.abs() - 1.0 > 1e-12 {
                let distance = if ratio < 0.0 {
                    dist - (c0 + 2.0 * rho).sqrt()
                } else {
                    (c0 - 2.0 * rho).max(0.0).sqrt() - dist
                };
                return Err(IkError::Unreachable {
                    leg: side,
                    distance,
                });
            }
            ratio.signum()
        } else {
            ratio
        };
        let half = ratio.acos();
        // cos and sin of the two knee angles `phi ± half` by the angle sum.
        let (ch, sh) = (ratio, (1.0 - ratio * ratio).max(0.0).sqrt());
        let (cp, sp) = pre.phi_cs;
        Ok([
            Angle {
                value: pre.phi + half,
                cos: cp * ch - sp * sh,
                sin: sp * ch + cp * sh,
            },
            Angle {
                value: pre.phi - half,
                cos: cp * ch + sp * sh,
                sin: sp * ch - cp * sh,
            },
        ])
    }

    /// The closed form of an axis-aligned leg (the `aligned` field), by components
    /// instead of subproblems. With `u` the hip-to-ankle vector in the ankle roll
    /// body's frame, `R` that body's orientation, `d1`, `d2` the knee's and the ankle's offsets
    /// (in the sagittal plane) and `v(q3) = Ry(-q3) d1 + d2`: `Ry(q4) Rx(q5) u = v(q3)`, so the
    /// ankle roll zeroes `u`'s y component (the root with a positive cosine: the other is
    /// beyond the half-plane limits), the ankle pitch turns what is left onto `v(q3)`, and
    /// `Rz(q0) Rx(q1) Ry(q2) = R Rx(-q5) Ry(-(q3 + q4))` gives the hip (its roll with a
    /// positive cosine, likewise). Every angle is then the only one within the limits for its
    /// knee angle, so when exactly one knee angle is within the limits this is the general
    /// closed form's choice whatever the seed; otherwise (both knee angles, or any angle
    /// beyond its limits) `Ok(None)` hands over to [`LegChain::closed_form`].
    fn aligned_form(
        &self,
        sph: &Spherical,
        base_from_sole: &Pose3,
    ) -> Result<Option<[Angle; 6]>, IkError> {
        let within = |k: usize, a: &mut Angle| {
            let v = self.wrapped(k, a.value);
            a.value = v.clamp(self.lower[k], self.upper[k]);
            self.violation(k, v) <= LIMIT_ROUND_OFF
        };
        let base_from_b5 = base_from_sole * sph.pre.sole_from_last;
        let r = base_from_b5.rotation.matrix();
        let u = r.tr_mul(&(base_from_b5.translation.vector - sph.hip_in_base));
        let mut knee = None;
        for mut a in self.knees(sph, u.norm())? {
            if within(3, &mut a) {
                if knee.is_some() {
                    return Ok(None);
                }
                knee = Some(a);
            }
        }
        let Some(a3) = knee else {
            return Ok(None);
        };
        let sign = if u.z < 0.0 { -1.0 } else { 1.0 };
        let a5 = angle_of((sign * u.z, sign * u.y));
        let (x, z) = (u.x, a5.sin * u.y + a5.cos * u.z);
        let (d1, d2) = (
            self.placements[3].translation.vector,
            self.placements[4].translation.vector,
        );
        let v = (
            a3.cos * d1.x - a3.sin * d1.z + d2.x,
            a3.sin * d1.x + a3.cos * d1.z + d2.z,
        );
        let a4 = angle_of((x * v.0 + z * v.1, z * v.0 - x * v.1));
        let (c34, s34) = (
            a3.cos * a4.cos - a3.sin * a4.sin,
            a3.sin * a4.cos + a3.cos * a4.sin,
        );
        let m = axis_right_multiply(1, c34, -s34, &axis_right_multiply(0, a5.cos, -a5.sin, r));
        let cb = m[(0, 1)].hypot(m[(1, 1)]);
        if cb < 1e-9 {
            return Ok(None);
        }
        let mut q = [
            angle_of((m[(1, 1)], -m[(0, 1)])),
            angle_of((cb, m[(2, 1)])),
            angle_of((m[(2, 2)], -m[(2, 0)])),
            a3,
            a4,
            a5,
        ];
        for k in [0, 1, 2, 4, 5] {
            if !within(k, &mut q[k]) {
                return Ok(None);
            }
        }
        Ok(Some(q))
    }

    /// The closed-form solution nearest `seed` within the limits (module doc).
    ///
    /// With `prune`, a knee, ankle or first or second hip angle beyond its limits (by more
    /// than round-off) cuts its branch short: no candidate below it can be within the limits, so the best one is
    /// the same as the full search's. Returns `Ok(None)` when the pruned search found nothing
    /// within the limits; the full search (`prune == false`) then returns the error.
    fn closed_form(
        &self,
        sph: &Spherical,
        base_from_sole: &Pose3,
        seed: &[f64; 6],
        prune: bool,
    ) -> Result<Option<[Angle; 6]>, IkError> {
        let side = self.side;
        let x = &self.placements;
        let s = &self.axes;
        let pre = &sph.pre;
        // Beyond joint k's limits by more than round-off, whatever turn is added.
        let out_of_limits =
            |k: usize, value: f64| self.violation(k, self.wrapped(k, value)) > LIMIT_ROUND_OFF;
        let base_from_b5 = base_from_sole * pre.sole_from_last;
        let ankle_in_base = base_from_b5 * nalgebra::Point3::from(sph.ankle_in_b5);
        let dist = (ankle_in_base.coords - sph.hip_in_base).norm();

        // 1. Knee.
        let knees = self.knees(sph, dist)?;
        // A candidate whose angle has a negative cosine is beyond limits inside (-pi/2, pi/2):
        // pruned before its atan2 (exact: such an angle is pi/2 or more from zero).
        let behind = |k: usize, (x, _): (f64, f64)| prune && self.half_plane[k] && x < 0.0;

        // Hip point relative to the ankle, in the last body's frame, from the target.
        let hip_in_b5 = base_from_b5
            .inverse_transform_point(&sph.hip_in_base.into())
            .coords;
        let r5 = hip_in_b5 - sph.ankle_in_b5;
        let r5_in_b4 = x[5].rotation * r5;
        let base_r_b5 = base_from_b5.rotation.matrix();
        let (hip_w1, hip_w2) = (&pre.hip_pair.w2, &pre.hip_w2);

        let mut best: Option<([Angle; 6], f64)> = None;
        let mut least_bad: Option<([f64; 6], f64)> = None;
        let mut unreachable = f64::INFINITY;
        for &a3 in &knees {
            if prune && out_of_limits(3, a3.value) {
                continue;
            }
            let r3_rot = self.joint_rotation(3, &a3);
            // 2. Ankle: rot(s4, q4) X5.R rot(s5, q5) r5 = X4.R^T r3.
            let r3 = r3_rot.transpose() * pre.hip_in_knee_joint - sph.ankle_in_b3;
            let target4 = x[4].rotation.inverse() * r3;
            let zs = match pre.ankle_pair.points(&r5_in_b4, &target4) {
                Ok(z) => z,
                Err(d) => {
                    unreachable = unreachable.min(d);
                    continue;
                }
            };
            let upper_lower_leg = self.after_placement(4, &self.placement_times(3, &r3_rot));
            for z in &zs {
                // Subproblem 2's angles: rot(s4, q4) z = target, rot(w2, q5) r5 = z.
                let xy5 = subproblem1_xy(&pre.ankle_pair.w2, &r5_in_b4, z);
                let xy4 = subproblem1_xy(&s[4], z, &target4);
                if behind(5, xy5) || behind(4, xy4) {
                    continue;
                }
                let (a4, a5) = (angle_of(xy4), angle_of(xy5));
                if prune && (out_of_limits(4, a4.value) || out_of_limits(5, a5.value)) {
                    continue;
                }
                // 3. Hip: base_R_b2 = base_R_b5 (X3.R R3 X4.R R4 X5.R R5)^T.
                let lower_leg = self.times_joint(
                    5,
                    &self.after_placement(5, &self.times_joint(4, &upper_lower_leg, &a4)),
                    &a5,
                );
                // k_rot = X0.R^T base_R_b2 hip_m^T is only ever applied to hip_w2 and hip_n.
                let k_rot = |v: &Vec3| {
                    let u = base_r_b5 * lower_leg.tr_mul(v);
                    match self.fast[0] {
                        FastJoint::Axis { .. } => u,
                        FastJoint::General => x[0].rotation.inverse_transform_vector(&u),
                    }
                };
                let target0 = k_rot(&pre.hip_m_w2);
                let hz = match pre.hip_pair.points(hip_w2, &target0) {
                    Ok(z) => z,
                    Err(d) => {
                        unreachable = unreachable.min(d);
                        continue;
                    }
                };
                for z in &hz {
                    let xy1 = subproblem1_xy(hip_w1, hip_w2, z);
                    let xy0 = subproblem1_xy(&s[0], z, &target0);
                    if behind(1, xy1) || behind(0, xy0) {
                        continue;
                    }
                    let (a0, a1) = (angle_of(xy0), angle_of(xy1));
                    if prune && (out_of_limits(0, a0.value) || out_of_limits(1, a1.value)) {
                        continue;
                    }
                    // With the second hip joint frame unrotated, `hip_w1` is its own axis.
                    let r01 = match self.fast[1] {
                        FastJoint::Axis { .. } => {
                            self.times_joint(1, &self.joint_rotation(0, &a0), &a1)
                        }
                        FastJoint::General => {
                            self.joint_rotation(0, &a0) * axis_rotation_cs(hip_w1, a1.cos, a1.sin)
                        }
                    };
                    let n = pre.hip_n;
                    let a2 = angle_of(subproblem1_xy(
                        hip_w2,
                        &n,
                        &r01.tr_mul(&k_rot(&pre.hip_m_n)),
                    ));
                    let mut cand = [a0, a1, a2, a3, a4, a5];
                    let mut violation = 0.0;
                    let mut dist_seed = 0.0;
                    for k in 0..6 {
                        let v = self.wrapped(k, cand[k].value);
                        cand[k].value = v;
                        violation += self.violation(k, v);
                        dist_seed += (v - seed[k]).powi(2);
                    }
                    // Allow round-off at a limit; the Newton polish and final check settle it.
                    if violation <= LIMIT_ROUND_OFF {
                        for (k, c) in cand.iter_mut().enumerate() {
                            c.value = c.value.clamp(self.lower[k], self.upper[k]);
                        }
                        if best.map_or(true, |(_, d)| dist_seed < d) {
                            best = Some((cand, dist_seed));
                        }
                    } else if least_bad.map_or(true, |(_, v)| violation < v) {
                        least_bad = Some((cand.map(|c| c.value), violation));
                    }
                }
            }
        }
        if let Some((q, _)) = best {
            return Ok(Some(q));
        }
        if prune {
            return Ok(None);
        }
        if let Some((q, _)) = least_bad {
            // Name the joint with the largest violation.
            let mut worst = 0;
            let mut worst_v = 0.0;
            for k in 0..6 {
                let v = self.violation(k, q[k]);
                if v > worst_v {
                    worst_v = v;
                    worst = k;
                }
            }
            return Err(IkError::JointLimit {
                leg: side,
                joint: self.joints[worst],
                name: self.names[worst],
                value: q[worst],
                lower: self.lower[worst],
                upper: self.upper[worst],
            });
        }
        Err(IkError::Unreachable {
            leg: side,
            distance: unreachable,
        })
    }

    /// Pose error `(p_target - p, log(R_target R^T))`, base frame.
    fn pose_error(target: &Pose3, pose: &Pose3) -> Vector6<f64> {
        let dp = target.translation.vector - pose.translation.vector;
        let dr = log3(&(target.rotation.matrix() * pose.rotation.matrix().transpose()));
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }

    /// Damped Newton (module doc) from `q` until the residual is below 1e-12. The first
    /// iteration is the verification of a closed-form start (one forward pass, no Jacobian
    /// unless it fails); the forward kinematics of the accepted `q` are returned with it.
    fn newton(
        &self,
        target: &Pose3,
        start: &[Angle; 6],
        kin: &mut LegKinematics,
    ) -> Result<(), IkError> {
        const MAX_ITERATIONS: usize = 100;
        let mut residual = f64::INFINITY;
        let mut q = start.map(|a| a.value);
        for iteration in 0..MAX_ITERATIONS {
            if iteration == 0 {
                // The start's cosines and sines are known: no trigonometry.
                self.forward_angles(start, kin);
            } else {
                self.forward(&q, kin);
            }
            let e = Self::pose_error(target, &kin.sole);
            residual = e.norm();
            if residual < 1e-12 {
                return Ok(());
            }
            let jac = self.jacobian_of(kin);
            let lambda2 = 1e-12 + 1e-4 * residual * residual;
            let jt = jac.transpose();
            let h = jt * jac + Matrix6::identity() * lambda2;
            let Some(chol) = h.cholesky() else {
                break;
            };
            let dq = chol.solve(&(jt * e));
            for k in 0..6 {
                q[k] += dq[k];
            }
        }
        self.forward(&q, kin);
        let final_residual = Self::pose_error(target, &kin.sole).norm();
        if final_residual <= IK_TOLERANCE {
            Ok(())
        } else {
            Err(IkError::NotConverged {
                leg: self.side,
                residual: residual.min(final_residual),
            })
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::{gaitbot, Rng};

    /// The axis-aligned closed form gives the general closed form's solution on the bundled
    /// humanoid and on a variant with TALOS's knee offset (2 cm forward of the hip-ankle line)
    /// and an ankle offset, for poses of random joint angles within the limits, seen from a
    /// random seed: every angle and its cosine and sine to 1e-12 (round-off of the two
    /// routes' different operations); it hands over (None) only where both knee angles are
    /// within the limits, so that the seed chooses.
    #[test]
    fn aligned_form_equals_the_general_closed_form() {
        let robot = gaitbot();
        let mut variant = robot.model().clone();
        for side in [Side::Left, Side::Right] {
            let joints = match side {
                Side::Left => robot.left_leg_joints(),
                Side::Right => robot.right_leg_joints(),
            };
            variant.parent_from_joint[joints[3] + 2]
                .translation
                .vector
                .x -= 0.02;
            variant.parent_from_joint[joints[4] + 2]
                .translation
                .vector
                .x += 0.01;
        }
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut worst = 0.0f64;
        for model in [robot.model(), &variant] {
            for side in [Side::Left, Side::Right] {
                let (joints, sole) = match side {
                    Side::Left => (robot.left_leg_joints(), robot.left_sole_frame()),
                    Side::Right => (robot.right_leg_joints(), robot.right_sole_frame()),
                };
                let chain = LegChain::new(model, side, joints, sole).expect("leg");
                assert!(chain.aligned, "{side:?} leg is axis-aligned");
                let sph = chain.spherical.as_ref().expect("spherical");
                let mut kin = LegKinematics::default();
                let mut handed_over = 0;
                for _ in 0..3000 {
                    let truth: [f64; 6] = std::array::from_fn(|k| {
                        rng.uniform(chain.lower[k] + 1e-3, chain.upper[k] - 1e-3)
                    });
                    let seed: [f64; 6] =
                        std::array::from_fn(|k| rng.uniform(chain.lower[k], chain.upper[k]));
                    chain.forward(&truth, &mut kin);
                    let target = chain.base_from_sole(&truth);
                    let general = chain
                        .closed_form(sph, &target, &seed, true)
                        .expect("reachable")
                        .expect("within the limits");
                    match chain.aligned_form(sph, &target).expect("reachable") {
                        Some(aligned) => {
                            for (a, g) in aligned.iter().zip(&general) {
                                worst = worst
                                    .max((a.value - g.value).abs())
                                    .max((a.cos - g.cos).abs())
                                    .max((a.sin - g.sin).abs());
                            }
                        }
                        None => {
                            // Only where both knee angles are within the limits (the seed
                            // chooses): the knee nearly straight.
                            let base_from_b5 = target * sph.pre.sole_from_last;
                            let dist = (base_from_b5.translation.vector - sph.hip_in_base).norm();
                            let both = chain.knees(sph, dist).expect("reachable").iter().all(|a| {
                                chain.violation(3, chain.wrapped(3, a.value)) <= LIMIT_ROUND_OFF
                            });
                            assert!(both, "{side:?}: handed over with one knee angle in limits");
                            handed_over += 1;
                        }
                    }
                }
                eprintln!("{side:?}: {handed_over} of 3000 poses with both knee angles in limits");
            }
        }
        assert!(worst < 1e-12, "largest difference {worst}");
    }
}
