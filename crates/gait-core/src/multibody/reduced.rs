//! A reduced model: some joints locked at fixed values and their bodies merged into their
//! parents (Pinocchio's `buildReducedModel`).
//!
//! Locking joint `j` at `q_j` makes the body it carries rigidly attached to its parent; the
//! body is merged into the nearest ancestor whose joint stays free (its *anchor*), with its
//! inertia transformed and added (composite rigid body), and every frame on it re-attached to
//! the anchor with the constant placement. Frames keep their indices, so a frame index of the
//! full model names the same frame in the reduced one. The free-flyer always stays.
//!
//! For any state of the full model whose locked joints are at their lock values with zero
//! velocity and acceleration, the reduced model's placements (of kept bodies and of all
//! frames), CoM, momentum and its rate, and multibody ZMP equal the full model's up to
//! round-off: it is the same rigid motion, summed in fewer pieces.

use super::kinematics::{check_vector, joint_placement};
use super::model::{Frame, Inertia, Model};
use super::{MultibodyError, Pose3};
use crate::math::{Iso3, Mat3, Vec3};
use crate::SizeError;

/// A reduced model and how its joints map to the full model's.
#[derive(Debug, Clone, PartialEq)]
pub struct ReducedModel {
    /// The reduced model (bodies of free joints only, locked subtrees merged).
    pub model: Model,
    /// For each joint of the reduced model, its index in the full model's joints.
    pub kept_joints: Vec<usize>,
}

impl ReducedModel {
    /// `model` with every joint not in `keep` (indices into [`Model::joint_names`]) locked at
    /// its value in `q_lock` (one per joint of `model`, `q[7..]` order; entries of kept joints
    /// are ignored). `keep` may be in any order; the reduced joints follow the full model's
    /// order. Allocates.
    pub fn new(model: &Model, keep: &[usize], q_lock: &[f64]) -> Result<Self, MultibodyError> {
        check_vector("q_lock", q_lock, model.njoints())?;
        let nb = model.nbodies();
        let mut kept_body = vec![false; nb];
        kept_body[0] = true;
        kept_body[1] = true;
        for &j in keep {
            let index = j + 2;
            if index >= nb {
                // A joint index out of range: reported as a size error on `keep`.
                return Err(SizeError {
                    name: "keep (joint index below njoints)",
                    expected: model.njoints(),
                    got: j,
                }
                .into());
            }
            kept_body[index] = true;
        }
        // New index of each kept body, the anchor of every body and its placement there.
        let mut new_index = vec![usize::MAX; nb];
        let mut anchor = vec![0usize; nb];
        let mut anchor_from_body = vec![Pose3::identity(); nb];
        let mut reduced = Model {
            name: model.name.clone(),
            body_names: Vec::new(),
            parents: Vec::new(),
            joint_kinds: Vec::new(),
            parent_from_joint: Vec::new(),
            inertias: Vec::new(),
            joint_names: Vec::new(),
            limits: Vec::new(),
            frames: Vec::with_capacity(model.frames.len()),
            gravity: model.gravity,
        };
        let mut kept_joints = Vec::new();
        for i in 0..nb {
            let parent = model.parents[i];
            if kept_body[i] {
                let n = reduced.body_names.len();
                new_index[i] = n;
                anchor[i] = n;
                reduced.body_names.push(model.body_names[i].clone());
                reduced
                    .parents
                    .push(if i == 0 { 0 } else { anchor[parent] });
                reduced.joint_kinds.push(model.joint_kinds[i]);
                let placement: Pose3 = if i == 0 {
                    Pose3::identity()
                } else {
                    anchor_from_body[parent] * pose(&model.parent_from_joint[i])
                };
                reduced.parent_from_joint.push(nalgebra::convert(placement));
                reduced.inertias.push(Inertia::zero());
                if i >= 2 {
                    reduced.joint_names.push(model.joint_names[i - 2].clone());
                    reduced.limits.push(model.limits[i - 2]);
                    kept_joints.push(i - 2);
                }
            } else {
                anchor[i] = anchor[parent];
                let local = joint_placement(
                    &pose(&model.parent_from_joint[i]),
                    &model.joint_kinds[i],
                    q_lock[i - 2],
                );
                anchor_from_body[i] = anchor_from_body[parent] * local;
            }
        }
        for i in 1..nb {
            let target = anchor[i];
            let part = transformed(&model.inertias[i], &anchor_from_body[i]);
            reduced.inertias[target] = combined(&reduced.inertias[target], &part);
        }
        for f in &model.frames {
            let body_from_frame = pose(&f.body_from_frame);
            reduced.frames.push(Frame {
                name: f.name.clone(),
                body: anchor[f.body],
                body_from_frame: if kept_body[f.body] {
                    f.body_from_frame
                } else {
                    nalgebra::convert(anchor_from_body[f.body] * body_from_frame)
                },
            });
        }
        Ok(ReducedModel {
            model: reduced,
            kept_joints,
        })
    }

    /// Writes the reduced state from a full one: `q_r = [q[..7], q[7 + kept]]`, likewise `v`
    /// and `a` (base 6 entries, then the kept joints). Sizes are the caller's to get right
    /// (debug-checked).
    #[inline]
    pub fn reduce_state(&self, full: &[f64], base: usize, reduced: &mut [f64]) {
        debug_assert_eq!(reduced.len(), base + self.kept_joints.len());
        reduced[..base].copy_from_slice(&full[..base]);
        for (r, &j) in reduced[base..].iter_mut().zip(&self.kept_joints) {
            *r = full[base + j];
        }
    }
}

fn pose(x: &Iso3) -> Pose3 {
    nalgebra::convert(*x)
}

/// `inertia` (in its body frame) expressed in the frame `a`, given `a_from_body`.
fn transformed(inertia: &Inertia, a_from_body: &Pose3) -> Inertia {
    let r = a_from_body.rotation.matrix();
    Inertia {
        mass: inertia.mass,
        com: (a_from_body * nalgebra::Point3::from(inertia.com)).coords,
        inertia: r * inertia.inertia * r.transpose(),
    }
}

/// The composite of two inertias in the same frame (parallel-axis theorem about the common
/// centre of mass).
fn combined(a: &Inertia, b: &Inertia) -> Inertia {
    let mass = a.mass + b.mass;
    if mass <= 0.0 {
        return Inertia::zero();
    }
    let com = (a.com * a.mass + b.com * b.mass) / mass;
    let shift = |x: &Inertia| -> Mat3 {
        let d: Vec3 = x.com - com;
        (Mat3::identity() * d.norm_squared() - d * d.transpose()) * x.mass
    };
    Inertia {
        mass,
        com,
        inertia: a.inertia + shift(a) + b.inertia + shift(b),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::multibody::{
        centroidal_momentum_rate, frame_placements, multibody_zmp, whole_body_state, BodyReference,
        WholeBodyData, WholeBodyReference,
    };

    use crate::test_support::{gaitbot, Rng};

    fn close(a: &Vec3, b: &Vec3, tol: f64, what: &str) {
        assert!((a - b).amax() <= tol, "{what}: {a:?} vs {b:?}");
    }

    /// Random states with the locked joints at their lock values and still: the reduced
    /// model's ZMP, centroidal rate and frame placements equal the full model's.
    #[test]
    fn reduced_model_matches_full_model() {
        let robot = gaitbot();
        let model = robot.model();
        let keep: Vec<usize> = robot
            .left_leg_joints()
            .into_iter()
            .chain(robot.right_leg_joints())
            .collect();
        let mut rng = Rng(0x1234_5678_9abc_def1);
        let lock: Vec<f64> = model
            .limits
            .iter()
            .map(|l| rng.uniform(l.lower.max(-2.0), l.upper.min(2.0)))
            .collect();
        let reduced = ReducedModel::new(model, &keep, &lock).expect("reduced");
        assert_eq!(reduced.model.nbodies(), 14);
        assert_eq!(reduced.model.frames.len(), model.frames.len());
        assert!((reduced.model.mass() - model.mass()).abs() < 1e-12);
        let (mut full_data, mut red_data) = (model.create_data(), reduced.model.create_data());
        let r = &reduced.model;
        let (mut qr, mut vr, mut ar) = (vec![0.0; r.nq()], vec![0.0; r.nv()], vec![0.0; r.nv()]);
        for _ in 0..200 {
            let mut q = vec![0.0; model.nq()];
            q[..3].copy_from_slice(&[rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 1.0]);
            let quat: [f64; 4] = std::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let norm = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            for k in 0..4 {
                q[3 + k] = quat[k] / norm;
            }
            q[7..].copy_from_slice(&lock);
            let mut v: Vec<f64> = vec![0.0; model.nv()];
            let mut a: Vec<f64> = vec![0.0; model.nv()];
            for k in 0..6 {
                v[k] = rng.uniform(-1.0, 1.0);
                a[k] = rng.uniform(-1.0, 1.0);
            }
            for &j in &keep {
                let l = &model.limits[j];
                q[7 + j] = rng.uniform(l.lower.max(-2.0), l.upper.min(2.0));
                v[6 + j] = rng.uniform(-2.0, 2.0);
                a[6 + j] = rng.uniform(-2.0, 2.0);
            }
            reduced.reduce_state(&q, 7, &mut qr);
            reduced.reduce_state(&v, 6, &mut vr);
            reduced.reduce_state(&a, 6, &mut ar);
            let full = *centroidal_momentum_rate(model, &mut full_data, &q, &v, &a).expect("full");
            let red = *centroidal_momentum_rate(r, &mut red_data, &qr, &vr, &ar).expect("reduced");
            close(&full.com.position, &red.com.position, 1e-12, "com");
            close(&full.com.velocity, &red.com.velocity, 1e-12, "com velocity");
            close(&full.rate.linear, &red.rate.linear, 1e-10, "dP/dt");
            close(&full.rate.angular, &red.rate.angular, 1e-10, "dL/dt");
            close(&full.momentum.angular, &red.momentum.angular, 1e-12, "L");
            let zf = multibody_zmp(model, &mut full_data, &q, &v, &a).map(|z| z.point);
            let zr = multibody_zmp(r, &mut red_data, &qr, &vr, &ar).map(|z| z.point);
            match (zf, zr) {
                (Ok(zf), Ok(zr)) => close(&zf, &zr, 1e-12, "zmp"),
                (zf, zr) => assert_eq!(zf.is_ok(), zr.is_ok()),
            }
            let ff = frame_placements(model, &mut full_data, &q)
                .expect("frames")
                .to_vec();
            let fr = frame_placements(r, &mut red_data, &qr).expect("frames");
            for (x, y) in ff.iter().zip(fr) {
                close(&x.translation.vector, &y.translation.vector, 1e-12, "frame");
                assert!((x.rotation.matrix() - y.rotation.matrix()).amax() < 1e-12);
            }
        }
    }

    /// The whole-body state's ZMP (on the reduced model) equals the full model's on the
    /// state it returns.
    #[test]
    fn whole_body_zmp_matches_full_model() {
        let robot = gaitbot();
        let model = robot.model();
        let wb = robot.whole_body().expect("legs");
        let mut wd = WholeBodyData::new(model, &wb);
        let general = wb.clone().general_route();
        let mut wd_general = WholeBodyData::new(model, &general);
        let mut full_data = model.create_data();
        let mut q = vec![0.0; model.nq()];
        q[6] = 1.0;
        q[7..].copy_from_slice(wb.nominal());
        let frames = frame_placements(model, &mut full_data, &q)
            .expect("frames")
            .to_vec();
        let sole = |f: usize| -> crate::math::Iso3 { nalgebra::convert(frames[f]) };
        let (l0, r0) = (
            sole(robot.left_sole_frame()),
            sole(robot.right_sole_frame()),
        );
        let mut rng = Rng(77);
        for _ in 0..100 {
            let mut waist = BodyReference::at_rest(crate::math::Iso3::translation(
                rng.uniform(-0.03, 0.03),
                rng.uniform(-0.03, 0.03),
                rng.uniform(-0.04, 0.0),
            ));
            waist.linear_velocity = Vec3::new(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), 0.0);
            waist.linear_acceleration =
                Vec3::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0), 0.1);
            waist.angular_velocity = Vec3::new(0.1, -0.2, 0.3);
            // A tilted, turning waist and a rotating swing sole: every term of the one-pass
            // accelerations (leg_dynamics) is exercised against the full model's forward pass.
            let mut tilt = || rng.uniform(-0.05, 0.05);
            waist.pose.rotation =
                nalgebra::UnitQuaternion::from_euler_angles(tilt(), tilt(), tilt());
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
            let s = whole_body_state(model, &wb, &mut wd, &refs).expect("state");
            let (zr, (q, v, a)) = (s.zmp.point, (s.q.to_vec(), s.v.to_vec(), s.a.to_vec()));
            // The general route (bias by its own pass, ZMP by the reduced model's forward
            // pass) gives the same state: the velocities and accelerations to 1e-9 (rad/s,
            // rad/s^2: two LU solves of a Jacobian with condition ~1e2 on different
            // right-hand sides), the ZMP to 1e-12 m.
            let g = whole_body_state(model, &general, &mut wd_general, &refs).expect("state");
            // The same IK solution, to the round-off of the target's two conversions
            // (quaternion products on the general route, matrix products on the one-pass
            // route): 1e-12 rad, the IK's own residual tolerance.
            for (x, y) in g.q.iter().zip(&q) {
                assert!((x - y).abs() <= 1e-12, "same IK: {x} vs {y}");
            }
            for (x, y) in g.v.iter().zip(&v).chain(g.a.iter().zip(&a)) {
                assert!(
                    (x - y).abs() <= 1e-9 * (1.0 + y.abs()),
                    "v or a: {x} vs {y}"
                );
            }
            close(&g.zmp.point, &zr, 1e-12, "general-route zmp");
            let zf = multibody_zmp(model, &mut full_data, &q, &v, &a)
                .expect("zmp")
                .point;
            close(&zf, &zr, 1e-12, "whole-body zmp");
            close(
                &full_data.com().position,
                &wd.data().com().position,
                1e-12,
                "com",
            );
            let f = robot.hand_frames().expect("hands")[0];
            let full_hand = frame_placements(model, &mut full_data, &q).expect("frames")[f];
            let hand = wd.frame_position(&wb, f).expect("frame");
            close(&full_hand.translation.vector, &hand, 1e-12, "hand");
        }
    }
}
