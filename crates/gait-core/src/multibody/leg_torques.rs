//! The pattern's inverse dynamics on the one-pass route: joint torques and sole wrenches of
//! the whole-body state just evaluated, from what its evaluation kept.
//!
//! The same recursive Newton-Euler algorithm as [`super::inverse_dynamics`] (RBDA Table 5.1,
//! external forces eq. 5.20), written for the structure [`super::whole_body_state`] evaluates:
//! the twelve leg joints move, every other joint is locked at the nominal posture.
//!
//! - **Legs: the backward pass only.** The one-pass route (`leg_dynamics.rs`) has each leg
//!   body's momentum rate `(m c'', m c x c'' + R (I w'_b + w_b x I w_b))` in the base's axes
//!   about its origin (a world-fixed frame that coincides with the base now) and each joint's
//!   axis `z_k` and origin `o_k`. With the gravity in base axes `g_b = R^T g` and the sole
//!   wrench `(f_s, n_s)` (moved to the base origin) on the foot, from the foot up:
//!
//!   ```text
//!   F_k = sum_{j >= k} (m_j c''_j - m_j g_b,  n_j - m_j c_j x g_b) - (f_s, n_s)
//!   tau_k = z_k . (n_k - o_k x f_k)
//!   ```
//!
//! - **Locked joints: a fixed linear form.** The subtree `S` of a locked joint (trunk, arms,
//!   head) moves rigidly with the base, so in base axes its mass `M`, first moment
//!   `h = sum m c` and rotational inertia about the base origin
//!   `J = sum (R I R^T + m (|c|^2 1 - c c^T))` are constants, and with `u = a_b - g_b` (`a_b`
//!   the classical acceleration of the base origin), `w`, `w'` the base's angular velocity and
//!   acceleration, the wrench its joint transmits is
//!
//!   ```text
//!   f = M u + w' x h + w x (w x h),    n = h x u + J w' + w x (J w)
//!   ```
//!
//!   (`sum m c x (w x (w x c)) = w x (J_c w)` with `J_c = sum m (|c|^2 1 - c c^T)`). Its
//!   torque `z . (n - o x f)` (revolute) or `z . f` (prismatic) is therefore linear in
//!   `x = (u, w', w_x^2, w_y^2, w_z^2, w_x w_y, w_x w_z, w_y w_z)`: twelve coefficients per
//!   joint, found once by evaluating the formula at unit arguments.
//!
//! - **The contact wrench** is the evaluation's total (its ZMP's force and moment) split
//!   between the soles by [`split_contact_wrench`], as [`super::inverse_dynamics`] does.
//!
//! Equal to [`super::inverse_dynamics`] on the full model to round-off (tested).

use super::contact::{split_contact_wrench, ContactWrenches, Soles, Support};
use super::data::Data;
use super::ik::Side;
use super::kinematics::placements;
use super::model::{JointKind, Model};
use super::whole_body::{WholeBody, WholeBodyData};
use super::Pose3;
use crate::math::{Mat3, Vec3};

/// One locked joint's torque as a linear form in the base's motion (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(16))]
struct LockedJoint {
    /// Coefficients of the features `x` (aligned: the products go two at a time).
    coefficients: [f64; 12],
    /// Joint index (full model).
    joint: usize,
}

/// What the one-pass inverse dynamics needs of the robot, computed once (allocates): the
/// locked joints' coefficients, the leg joints and their bodies' masses. Immutable, `Sync`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LegTorques {
    /// Every joint that is not a leg joint.
    locked: Vec<LockedJoint>,
    /// The leg joints (full model indices), per leg (left, right), hip first.
    joints: [[usize; 6]; 2],
    /// The mass of each leg body of the reduced model (kg).
    masses: [[f64; 6]; 2],
    /// Gravity (world, m/s^2).
    gravity: Vec3,
    /// Number of joints of the full model (the length of `tau`).
    njoints: usize,
}

/// The composite of a locked subtree in base axes at the nominal posture.
struct Composite {
    mass: f64,
    /// `sum m c` (kg m).
    first_moment: Vec3,
    /// Rotational inertia about the base origin (kg m^2).
    inertia: Mat3,
}

impl Composite {
    /// The wrench its joint transmits for `u = a_b - g_b`, `w'`, `w` (module doc).
    fn wrench(&self, u: &Vec3, dw: &Vec3, w: &Vec3) -> (Vec3, Vec3) {
        let h = &self.first_moment;
        let f = u * self.mass + dw.cross(h) + w.cross(&w.cross(h));
        let n = h.cross(u) + self.inertia * dw + w.cross(&(self.inertia * w));
        (f, n)
    }
}

impl LegTorques {
    /// For `model` and `whole_body` with the sole wrenches on `soles`: `None` unless the
    /// whole-body state takes the one-pass route, each sole frame is its leg's IK frame on
    /// the leg's last body, and no leg joint lies above or below a locked joint (then the
    /// locked subtrees move rigidly with the base).
    pub(crate) fn new(model: &Model, whole_body: &WholeBody, soles: &Soles) -> Option<LegTorques> {
        let bodies = whole_body.leg_bodies()?;
        let reduced = whole_body.reduced_model();
        let mut joints = [[0usize; 6]; 2];
        let mut masses = [[0.0; 6]; 2];
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            let leg = whole_body.leg(side);
            let frame = soles.frames[k];
            if leg.sole_frame() != frame || reduced.frames.get(frame)?.body != bodies.index[k][5] {
                return None;
            }
            joints[k] = *leg.joints();
            for (m, &b) in masses[k].iter_mut().zip(&bodies.index[k]) {
                *m = reduced.inertias[b].mass;
            }
        }
        let nb = model.nbodies();
        let mut kept = vec![false; nb];
        for &j in joints.iter().flatten() {
            *kept.get_mut(j + 2)? = true;
        }
        // Placements at the nominal posture, the base at the origin: base axes.
        let mut data = Data::new(model);
        let mut q = vec![0.0; model.nq()];
        q[6] = 1.0;
        q[7..].copy_from_slice(whole_body.nominal());
        placements(model, &mut data, &Pose3::identity(), &q);
        let x = &data.world_from_body;
        // `below(i, b)`: body `i` is in the subtree of body `b`.
        let below = |mut i: usize, b: usize| {
            while i > b {
                i = model.parents[i];
            }
            i == b
        };
        let mut locked = Vec::with_capacity(model.njoints());
        for b in 2..nb {
            if kept[b] {
                continue;
            }
            // Rigid with the base: no leg joint on the way up, none in the subtree.
            let mut up = model.parents[b];
            while up > 1 {
                if kept[up] {
                    return None;
                }
                up = model.parents[up];
            }
            let mut s = Composite {
                mass: 0.0,
                first_moment: Vec3::zeros(),
                inertia: Mat3::zeros(),
            };
            for i in (b..nb).filter(|&i| below(i, b)) {
                if kept[i] {
                    return None;
                }
                let inertia = &model.inertias[i];
                let r = x[i].rotation.matrix();
                let c = x[i].translation.vector + r * inertia.com;
                let m = inertia.mass;
                s.mass += m;
                s.first_moment += c * m;
                s.inertia += r * inertia.inertia * r.transpose()
                    + (Mat3::identity() * c.norm_squared() - c * c.transpose()) * m;
            }
            let z = x[b].rotation
                * match model.joint_kinds[b] {
                    JointKind::Revolute { axis } | JointKind::Prismatic { axis } => {
                        axis.into_inner()
                    }
                    JointKind::World | JointKind::FreeFlyer => return None,
                };
            let o = x[b].translation.vector;
            let revolute = matches!(model.joint_kinds[b], JointKind::Revolute { .. });
            let torque = |u: Vec3, dw: Vec3, w: Vec3| {
                let (f, n) = s.wrench(&u, &dw, &w);
                if revolute {
                    z.dot(&(n - o.cross(&f)))
                } else {
                    z.dot(&f)
                }
            };
            let e = [Vec3::x(), Vec3::y(), Vec3::z()];
            let zero = Vec3::zeros();
            let mut c = [0.0; 12];
            for i in 0..3 {
                c[i] = torque(e[i], zero, zero);
                c[3 + i] = torque(zero, e[i], zero);
                c[6 + i] = torque(zero, zero, e[i]);
            }
            for (slot, (i, j)) in [(9, (0, 1)), (10, (0, 2)), (11, (1, 2))] {
                c[slot] = torque(zero, zero, e[i] + e[j]) - c[6 + i] - c[6 + j];
            }
            locked.push(LockedJoint {
                coefficients: c,
                joint: b - 2,
            });
        }
        Some(LegTorques {
            locked,
            joints,
            masses,
            gravity: model.gravity,
            njoints: model.njoints(),
        })
    }

    /// The joint torques (into `tau`, [`Model::joint_names`] order, N m or N) and the sole
    /// wrenches of the state last evaluated into `wd` by [`super::whole_body_state`] on the
    /// one-pass route, with `support` feet on the ground (module doc). Allocation-free.
    ///
    /// # Panics
    /// If `tau` is not [`Model::njoints`] long (the caller's buffer).
    #[inline(never)]
    pub(crate) fn compute(
        &self,
        wd: &WholeBodyData,
        soles: &Soles,
        support: Support,
        tau: &mut [f64],
    ) -> ContactWrenches {
        assert_eq!(tau.len(), self.njoints, "tau has one entry per joint");
        let data = wd.data();
        let world_from_base = &data.world_from_body[1];
        let r = world_from_base.rotation.matrix();
        let g = r.tr_mul(&self.gravity);
        let legs = wd.legs();
        let world_from_sole = [
            world_from_base * legs[0].sole,
            world_from_base * legs[1].sole,
        ];
        let contact = split_contact_wrench(
            &data.zmp,
            [&world_from_sole[0], &world_from_sole[1]],
            soles,
            support,
        );
        let (passes, rates) = (wd.passes(), wd.rates());
        for k in 0..2 {
            let sole = &contact.feet[k].wrench;
            let f_sole = r.tr_mul(&sole.force);
            let n_sole = r.tr_mul(&sole.moment) + legs[k].sole.translation.vector.cross(&f_sole);
            let (mut f, mut n) = (-f_sole, -n_sole);
            for i in (0..6).rev() {
                let rate = &rates[k][i];
                f += rate.force - g * self.masses[k][i];
                n += rate.moment - rate.mass_com.cross(&g);
                let o = legs[k].bodies[i].translation.vector;
                tau[self.joints[k][i]] = passes[k].axis[i].dot(&(n - o.cross(&f)));
            }
        }
        let base = wd.base();
        let (u, dw, w) = (base.acc - g, base.domega, base.omega);
        let x = [
            u.x,
            u.y,
            u.z,
            dw.x,
            dw.y,
            dw.z,
            w.x * w.x,
            w.y * w.y,
            w.z * w.z,
            w.x * w.y,
            w.x * w.z,
            w.y * w.z,
        ];
        for l in &self.locked {
            tau[l.joint] = dot12(&l.coefficients, &x);
        }
        contact
    }
}

/// `c . x`, as two interleaved sums (which the compiler vectorises).
#[inline(always)]
fn dot12(c: &[f64; 12], x: &[f64; 12]) -> f64 {
    let mut s = [0.0; 2];
    for i in 0..6 {
        s = [
            s[0] + c[2 * i] * x[2 * i],
            s[1] + c[2 * i + 1] * x[2 * i + 1],
        ];
    }
    s[0] + s[1]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::multibody::{
        frame_placements, inverse_dynamics, whole_body_state, BodyReference, WholeBodyReference,
    };
    use crate::test_support::{gaitbot, Rng};

    /// On random whole-body states (a tilted, turning, accelerating waist, a moving swing
    /// sole; every support), the one-pass torques and sole wrenches equal the general RNEA's
    /// on the full model at the state's `(q, v, a)`: to 1e-9 N m and N, the round-off of sums
    /// of terms up to ~1e3 N m taken in another order and frame.
    #[test]
    fn matches_the_full_model_rnea() {
        let robot = gaitbot();
        let model = robot.model();
        let wb = robot.whole_body().expect("legs");
        let feet = &robot.description().feet;
        let soles = Soles {
            frames: [robot.left_sole_frame(), robot.right_sole_frame()],
            length: feet.sole_length,
            width: feet.sole_width,
        };
        let torques = LegTorques::new(model, &wb, &soles).expect("the one-pass route");
        let mut wd = WholeBodyData::new(model, &wb);
        let mut full = model.create_data();
        let mut q = vec![0.0; model.nq()];
        q[6] = 1.0;
        q[7..].copy_from_slice(wb.nominal());
        let frames = frame_placements(model, &mut full, &q)
            .expect("frames")
            .to_vec();
        let sole = |f: usize| -> crate::math::Iso3 { nalgebra::convert(frames[f]) };
        let (l0, r0) = (sole(soles.frames[0]), sole(soles.frames[1]));
        let mut rng = Rng(23);
        let mut tau = vec![0.0; model.njoints()];
        for trial in 0..150 {
            let mut waist = BodyReference::at_rest(crate::math::Iso3::translation(
                rng.uniform(-0.03, 0.03),
                rng.uniform(-0.03, 0.03),
                rng.uniform(-0.04, 0.0),
            ));
            waist.linear_velocity = Vec3::new(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0);
            waist.linear_acceleration =
                Vec3::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), 0.1);
            let mut tilt = || rng.uniform(-0.05, 0.05);
            waist.pose.rotation =
                nalgebra::UnitQuaternion::from_euler_angles(tilt(), tilt(), tilt() * 10.0);
            waist.angular_velocity = Vec3::new(tilt() * 10.0, tilt() * 10.0, tilt() * 20.0);
            waist.angular_acceleration = Vec3::new(tilt() * 20.0, tilt() * 20.0, tilt() * 20.0);
            let mut left = BodyReference::at_rest(l0);
            left.linear_velocity = Vec3::new(rng.uniform(-0.5, 0.5), 0.0, 0.1);
            left.linear_acceleration = Vec3::new(rng.uniform(-3.0, 3.0), 0.0, 1.0);
            left.angular_velocity = Vec3::new(0.2, rng.uniform(-1.0, 1.0), -0.1);
            left.angular_acceleration = Vec3::new(rng.uniform(-5.0, 5.0), 2.0, 0.5);
            let refs = WholeBodyReference {
                waist,
                left_sole: left,
                right_sole: BodyReference::at_rest(r0),
            };
            let support = [Support::Left, Support::Right, Support::Double][trial % 3];
            let s = whole_body_state(model, &wb, &mut wd, &refs).expect("state");
            let (q, v, a) = (s.q.to_vec(), s.v.to_vec(), s.a.to_vec());
            let mine = torques.compute(&wd, &soles, support, &mut tau);
            let theirs = inverse_dynamics(model, &mut full, &q, &v, &a, &soles, support)
                .expect("inverse dynamics");
            for (j, (x, y)) in tau.iter().zip(theirs.tau).enumerate() {
                assert!((x - y).abs() <= 1e-9, "joint {j}: {x} vs {y} ({support:?})");
            }
            for (m, t) in mine.feet.iter().zip(&theirs.contact.feet) {
                let d = (m.wrench.force - t.wrench.force).amax()
                    + (m.wrench.moment - t.wrench.moment).amax()
                    + (m.cop - t.cop).amax();
                assert!(d <= 1e-9, "wrench or CoP differs by {d} ({support:?})");
            }
        }
    }
}
