//! Forward kinematics: world placements, spatial velocities and accelerations of every body,
//! and placements of frames.
//!
//! The recursion is Featherstone's (RBDA, Table 5.1, the forward pass of the RNEA), in body
//! coordinates: for body `i` with parent `p`, joint motion subspace `S_i` and
//! `X = i_X_p` the motion transform from the parent frame to the body frame,
//!
//! ```text
//! v_i = X v_p + S_i qd_i
//! a_i = X a_p + S_i qdd_i + v_i x (S_i qd_i)
//! ```
//!
//! (`S` is constant in body coordinates for revolute and prismatic joints, so no `dS/dt`
//! term). The free-flyer's `S` is the identity in base coordinates: `v_1 = v[0..6]`,
//! `a_1 = a[0..6]`. Gravity is not folded into the accelerations; the centroidal algorithms
//! account for it explicitly.

use super::data::Data;
use super::model::{JointKind, Model};
use super::{MultibodyError, Pose3, QUATERNION_TOLERANCE};
use crate::math::{Mat3, Vec3};
use crate::SizeError;
use nalgebra::{Quaternion, Rotation3, Translation3, UnitQuaternion};

/// A spatial motion vector (velocity or acceleration of a body), expressed in the body frame
/// at the body origin: `linear` is the velocity (or the spatial-acceleration linear part) of
/// the point at the body origin, `angular` the angular velocity (acceleration).
///
/// Note that the linear part of a spatial acceleration is not the classical acceleration of
/// the origin: that is `linear + angular_velocity x linear_velocity`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Motion {
    /// Linear part (m/s or m/s^2), body axes.
    pub linear: Vec3,
    /// Angular part (rad/s or rad/s^2), body axes.
    pub angular: Vec3,
}

impl Motion {
    /// Zero motion.
    pub fn zero() -> Self {
        Motion {
            linear: Vec3::zeros(),
            angular: Vec3::zeros(),
        }
    }

    /// The motion `self` (expressed in frame `a`) expressed in frame `b`, given `a_from_b`.
    #[inline(always)]
    pub fn to_child(&self, a_from_b: &Pose3) -> Motion {
        let rt = a_from_b.rotation.matrix().transpose();
        let p = a_from_b.translation.vector;
        Motion {
            linear: rt * (self.linear + self.angular.cross(&p)),
            angular: rt * self.angular,
        }
    }

    /// Spatial cross product for motions, `self x other` (RBDA eq. 2.31, linear part first).
    #[inline(always)]
    pub fn cross(&self, other: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&other.linear) + self.linear.cross(&other.angular),
            angular: self.angular.cross(&other.angular),
        }
    }
}

/// Views of the bodies' kinematics after [`forward_kinematics_motion`].
#[derive(Debug, Clone, Copy)]
pub struct BodyMotions<'a> {
    /// World placement of every body.
    pub world_from_body: &'a [Pose3],
    /// Spatial velocity of every body, body frame.
    pub velocity: &'a [Motion],
    /// Spatial acceleration of every body, body frame.
    pub acceleration: &'a [Motion],
}

/// A revolute joint about a coordinate axis of its joint frame, whose joint frame is not
/// rotated relative to the parent (the common URDF case): the recursion then skips the 3x3
/// products. Classified once per model in [`Data::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FastJoint {
    /// Rotation about coordinate axis `axis` (0, 1, 2) with direction `sign` (+1 or -1), and
    /// `parent_from_joint` a pure translation.
    Axis {
        /// Which coordinate axis.
        axis: usize,
        /// `+1` or `-1`.
        sign: f64,
    },
    /// Anything else: the general path.
    General,
}

impl FastJoint {
    /// Classifies the joint of body `i`.
    pub(crate) fn of(kind: &JointKind, parent_from_joint: &Pose3) -> FastJoint {
        let JointKind::Revolute { axis } = kind else {
            return FastJoint::General;
        };
        if parent_from_joint.rotation.matrix() != &Mat3::identity() {
            return FastJoint::General;
        }
        for k in 0..3 {
            let others_zero = (0..3).all(|j| j == k || axis[j] == 0.0);
            if others_zero && axis[k].abs() == 1.0 {
                return FastJoint::Axis {
                    axis: k,
                    sign: axis[k],
                };
            }
        }
        FastJoint::General
    }
}

/// `R^T x` for `R` the rotation by the angle with cosine `c` and sine `s` about coordinate axis
/// `k`.
#[inline(always)]
fn axis_rt(k: usize, c: f64, s: f64, x: &Vec3) -> Vec3 {
    match k {
        0 => Vec3::new(x.x, c * x.y + s * x.z, -s * x.y + c * x.z),
        1 => Vec3::new(c * x.x - s * x.z, x.y, s * x.x + c * x.z),
        _ => Vec3::new(c * x.x + s * x.y, -s * x.x + c * x.y, x.z),
    }
}

/// `m R` for `R` as in [`axis_rt`]: only two columns change.
#[inline(always)]
pub(crate) fn axis_right_multiply(k: usize, c: f64, s: f64, m: &Mat3) -> Mat3 {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    let (a, b, keep) = match k {
        0 => (c1 * c + c2 * s, c2 * c - c1 * s, 0),
        1 => (c2 * c + c0 * s, c0 * c - c2 * s, 1),
        _ => (c0 * c + c1 * s, c1 * c - c0 * s, 2),
    };
    // Axis x: columns (keep, a, b); y: (b, keep, a); z: (a, b, keep).
    match keep {
        0 => Mat3::from_columns(&[c0.into_owned(), a, b]),
        1 => Mat3::from_columns(&[b, c1.into_owned(), a]),
        _ => Mat3::from_columns(&[a, b, c2.into_owned()]),
    }
}

/// Rotation by `angle` about the unit `axis` (Rodrigues' formula).
#[inline(always)]
pub(crate) fn axis_rotation(axis: &Vec3, angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    axis_rotation_cs(axis, c, s)
}

/// [`axis_rotation`] from the angle's cosine `c` and sine `s`.
#[inline(always)]
pub(crate) fn axis_rotation_cs(axis: &Vec3, c: f64, s: f64) -> Mat3 {
    let t = 1.0 - c;
    let (x, y, z) = (axis.x, axis.y, axis.z);
    Mat3::new(
        t * x * x + c,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        t * y * y + c,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        t * z * z + c,
    )
}

/// `parent_from_joint * joint_transform(value)` for a revolute or prismatic joint.
#[inline(always)]
pub(crate) fn joint_placement(parent_from_joint: &Pose3, kind: &JointKind, value: f64) -> Pose3 {
    match kind {
        JointKind::Revolute { axis } => {
            let r = parent_from_joint.rotation.matrix() * axis_rotation(axis, value);
            Pose3::from_parts(
                parent_from_joint.translation,
                Rotation3::from_matrix_unchecked(r),
            )
        }
        JointKind::Prismatic { axis } => {
            let t = parent_from_joint.translation.vector
                + parent_from_joint.rotation * (axis.into_inner() * value);
            Pose3::from_parts(Translation3::from(t), parent_from_joint.rotation)
        }
        JointKind::World | JointKind::FreeFlyer => *parent_from_joint,
    }
}

/// Checks the lengths and finiteness of a slice.
#[inline]
pub(crate) fn check_vector(
    name: &'static str,
    x: &[f64],
    expected: usize,
) -> Result<(), MultibodyError> {
    if x.len() != expected {
        return Err(SizeError {
            name,
            expected,
            got: x.len(),
        }
        .into());
    }
    if let Some(index) = x.iter().position(|e| !e.is_finite()) {
        return Err(MultibodyError::NotFinite { name, index });
    }
    Ok(())
}

/// Checks `q` and returns the base placement `world_from_base` (quaternion normalised).
#[inline]
pub(crate) fn check_configuration(model: &Model, q: &[f64]) -> Result<Pose3, MultibodyError> {
    check_vector("q", q, model.nq())?;
    let quat = Quaternion::new(q[6], q[3], q[4], q[5]);
    let norm = quat.norm();
    if (norm - 1.0).abs() > QUATERNION_TOLERANCE {
        return Err(MultibodyError::QuaternionNorm { norm });
    }
    let rotation = UnitQuaternion::new_unchecked(quat / norm).to_rotation_matrix();
    Ok(Pose3::from_parts(
        Translation3::new(q[0], q[1], q[2]),
        rotation,
    ))
}

/// World placement of every body at configuration `q` (Pinocchio's `forwardKinematics(q)`).
pub fn forward_kinematics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
) -> Result<&'d [Pose3], MultibodyError> {
    debug_assert!(data.fits(model), "Data was made for another model");
    let world_from_base = check_configuration(model, q)?;
    placements(model, data, &world_from_base, q);
    check_placements(data, q)?;
    Ok(&data.world_from_body)
}

/// [`MultibodyError::Overflow`] when a placement is not finite (the rotations of finite
/// angles always are; a translation overflows for positions near `f64::MAX`).
#[inline]
fn check_placements(data: &Data, q: &[f64]) -> Result<(), MultibodyError> {
    let finite = data
        .world_from_body
        .iter()
        .flat_map(|x| x.translation.vector.iter())
        .fold(true, |ok, x| ok & x.is_finite());
    if finite {
        Ok(())
    } else {
        Err(super::overflow("placements", &[("q", q)]))
    }
}

/// The placement recursion, inputs checked.
#[inline]
pub(crate) fn placements(model: &Model, data: &mut Data, world_from_base: &Pose3, q: &[f64]) {
    data.world_from_body[0] = Pose3::identity();
    for i in 1..model.nbodies() {
        let parent = model.parents[i];
        let parent_from_body = if i == 1 {
            data.parent_from_joint[1] * world_from_base
        } else {
            joint_placement(&data.parent_from_joint[i], &model.joint_kinds[i], q[5 + i])
        };
        data.world_from_body[i] = data.world_from_body[parent] * parent_from_body;
    }
}

/// Placements, spatial velocities and spatial accelerations of every body (Pinocchio's
/// `forwardKinematics(q, v, a)`, `LOCAL` convention).
pub fn forward_kinematics_motion<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<BodyMotions<'d>, MultibodyError> {
    debug_assert!(data.fits(model), "Data was made for another model");
    let world_from_base = check_configuration(model, q)?;
    check_vector("v", v, model.nv())?;
    check_vector("a", a, model.nv())?;
    motions(model, data, &world_from_base, q, v, a);
    check_placements(data, q)?;
    let finite = data
        .velocity
        .iter()
        .chain(&data.acceleration)
        .flat_map(|m| m.linear.iter().chain(m.angular.iter()))
        .fold(true, |ok, x| ok & x.is_finite());
    if !finite {
        return Err(super::overflow(
            "body motions",
            &[("q", q), ("v", v), ("a", a)],
        ));
    }
    Ok(BodyMotions {
        world_from_body: &data.world_from_body,
        velocity: &data.velocity,
        acceleration: &data.acceleration,
    })
}

/// The forward pass of the RNEA (module doc), inputs checked.
#[inline]
pub(crate) fn motions(
    model: &Model,
    data: &mut Data,
    world_from_base: &Pose3,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) {
    data.world_from_body[0] = Pose3::identity();
    data.velocity[0] = Motion::zero();
    data.acceleration[0] = Motion::zero();
    for i in 1..model.nbodies() {
        let parent = model.parents[i];
        if i == 1 {
            let parent_from_body = data.parent_from_joint[1] * world_from_base;
            data.world_from_body[1] = data.world_from_body[parent] * parent_from_body;
            data.velocity[1] = Motion {
                linear: Vec3::new(v[0], v[1], v[2]),
                angular: Vec3::new(v[3], v[4], v[5]),
            };
            data.acceleration[1] = Motion {
                linear: Vec3::new(a[0], a[1], a[2]),
                angular: Vec3::new(a[3], a[4], a[5]),
            };
            continue;
        }
        let kind = &model.joint_kinds[i];
        if let FastJoint::Axis { axis: k, sign } = data.fast_joints[i] {
            let (s, c) = (sign * q[5 + i]).sin_cos();
            let p = data.parent_from_joint[i].translation.vector;
            let world_from_parent = data.world_from_body[parent];
            let rot = axis_right_multiply(k, c, s, world_from_parent.rotation.matrix());
            let trans = world_from_parent.translation.vector + world_from_parent.rotation * p;
            data.world_from_body[i] =
                Pose3::from_parts(trans.into(), Rotation3::from_matrix_unchecked(rot));
            let (qd, qdd) = (sign * v[4 + i], sign * a[4 + i]);
            let vp = data.velocity[parent];
            let mut vi = Motion {
                linear: axis_rt(k, c, s, &(vp.linear + vp.angular.cross(&p))),
                angular: axis_rt(k, c, s, &vp.angular),
            };
            vi.angular[k] += qd;
            let ap = data.acceleration[parent];
            let mut ai = Motion {
                linear: axis_rt(k, c, s, &(ap.linear + ap.angular.cross(&p))),
                angular: axis_rt(k, c, s, &ap.angular),
            };
            ai.angular[k] += qdd;
            // v_i x (e_k qd): angular part w x e_k qd, linear part v x e_k qd.
            let mut e = Vec3::zeros();
            e[k] = qd;
            ai.linear += vi.linear.cross(&e);
            ai.angular += vi.angular.cross(&e);
            data.velocity[i] = vi;
            data.acceleration[i] = ai;
            continue;
        }
        let parent_from_body = joint_placement(&data.parent_from_joint[i], kind, q[5 + i]);
        data.world_from_body[i] = data.world_from_body[parent] * parent_from_body;
        let (qd, qdd) = (v[4 + i], a[4 + i]);
        // S qd and S qdd: the joint's motion subspace in body coordinates.
        let (s_qd, s_qdd) = match kind {
            JointKind::Revolute { axis } => (
                Motion {
                    linear: Vec3::zeros(),
                    angular: axis.into_inner() * qd,
                },
                Motion {
                    linear: Vec3::zeros(),
                    angular: axis.into_inner() * qdd,
                },
            ),
            JointKind::Prismatic { axis } => (
                Motion {
                    linear: axis.into_inner() * qd,
                    angular: Vec3::zeros(),
                },
                Motion {
                    linear: axis.into_inner() * qdd,
                    angular: Vec3::zeros(),
                },
            ),
            JointKind::World | JointKind::FreeFlyer => (Motion::zero(), Motion::zero()),
        };
        let vp = data.velocity[parent].to_child(&parent_from_body);
        let vi = Motion {
            linear: vp.linear + s_qd.linear,
            angular: vp.angular + s_qd.angular,
        };
        let ap = data.acceleration[parent].to_child(&parent_from_body);
        let bias = vi.cross(&s_qd);
        data.acceleration[i] = Motion {
            linear: ap.linear + s_qdd.linear + bias.linear,
            angular: ap.angular + s_qdd.angular + bias.angular,
        };
        data.velocity[i] = vi;
    }
}

/// World placement of every frame at configuration `q` (forward kinematics, then Pinocchio's
/// `updateFramePlacements`).
pub fn frame_placements<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
) -> Result<&'d [Pose3], MultibodyError> {
    forward_kinematics(model, data, q)?;
    for ((out, frame), body_from_frame) in data
        .world_from_frame
        .iter_mut()
        .zip(&model.frames)
        .zip(&data.body_from_frame)
    {
        *out = data.world_from_body[frame.body] * body_from_frame;
    }
    let finite = data
        .world_from_frame
        .iter()
        .flat_map(|x| x.translation.vector.iter())
        .fold(true, |ok, x| ok & x.is_finite());
    if !finite {
        return Err(super::overflow("frame placements", &[("q", q)]));
    }
    Ok(&data.world_from_frame)
}

/// World placement of frame `frame` (an index into [`Model::frames`]; see
/// [`Model::frame_index`]) at configuration `q`.
pub fn frame_placement(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    frame: usize,
) -> Result<Pose3, MultibodyError> {
    let f = model.frames.get(frame).ok_or(MultibodyError::FrameIndex {
        index: frame,
        count: model.frames.len(),
    })?;
    forward_kinematics(model, data, q)?;
    let placement = data.world_from_body[f.body] * data.body_from_frame[frame];
    if !placement.translation.vector.iter().all(|x| x.is_finite()) {
        return Err(super::overflow("frame placement", &[("q", q)]));
    }
    Ok(placement)
}
