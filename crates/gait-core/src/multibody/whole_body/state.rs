//! The whole-body state of one sample ([`whole_body_state`]) and of a trajectory of samples
//! ([`whole_body_trajectory`]); the method is in the [module docs](super).

use super::super::centroidal::multibody_zmp;
use super::super::leg_dynamics::{first_pass, BaseMotion, Sums};
use super::super::model::Model;
use super::super::Pose3;
use super::solver::LegSolver;
use super::{
    StateError, TrajectoryError, WholeBody, WholeBodyData, WholeBodyReference, WholeBodyState,
};
use crate::math::Vec3;
use crate::SizeError;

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

    // The legs. With `leg_bodies` (always from `Robot::whole_body`) the accelerations and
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
    wd.base = base;
    let base_turn = BaseTurn::of(&world_from_base);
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
                wd.passes[k] = first_pass(leg, kin, &base, &qd);
                let pass = &wd.passes[k];
                let lin = rt * sole.linear_acceleration - pass.sole_acc;
                let ang = rt * sole.angular_acceleration - pass.sole_domega;
                let qdd = solver.solve(&lin, &ang);
                let rates = &mut wd.rates[k];
                sums.add_leg(&reduced.model, &bodies.index[k], kin, pass, &qdd, rates);
                for (i, &b) in bodies.index[k].iter().enumerate() {
                    wd.data.world_from_body[b] = base_turn.place(&world_from_base, &kin.bodies[i]);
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

/// How the base is rotated in the world, for the placements of the leg bodies
/// (`world_from_base * base_from_body`): a straight walk's base is upright and unturned, a
/// turning walk's turned about the vertical only (its waist reference is a yaw: the rotation's
/// off-axis entries are exact zeros, its `zz` entry one to round-off), and either product
/// has most of its terms zero.
#[derive(Debug, Clone, Copy)]
enum BaseTurn {
    /// The identity rotation.
    Upright,
    /// A rotation about the world z axis by the angle of cosine `c` and sine `s`; `zz` is
    /// the matrix's `(2, 2)` entry (1 to round-off).
    Yaw { c: f64, s: f64, zz: f64 },
    /// Any other rotation.
    General,
}

impl BaseTurn {
    fn of(world_from_base: &Pose3) -> BaseTurn {
        let r = world_from_base.rotation.matrix();
        if r == &crate::math::Mat3::identity() {
            BaseTurn::Upright
        } else if r[(0, 2)] == 0.0 && r[(1, 2)] == 0.0 && r[(2, 0)] == 0.0 && r[(2, 1)] == 0.0 {
            BaseTurn::Yaw {
                c: r[(0, 0)],
                s: r[(1, 0)],
                zz: r[(2, 2)],
            }
        } else {
            BaseTurn::General
        }
    }

    /// `world_from_base * base_from_body`, the same numbers as the full product (the terms
    /// left out are products with exact zeros and ones).
    #[inline]
    fn place(self, world_from_base: &Pose3, base_from_body: &Pose3) -> Pose3 {
        let p = world_from_base.translation.vector;
        let (t, m) = (
            base_from_body.translation.vector,
            base_from_body.rotation.matrix(),
        );
        match self {
            BaseTurn::Upright => Pose3::from_parts((p + t).into(), base_from_body.rotation),
            BaseTurn::Yaw { c, s, zz } => {
                let turned = |j: usize| {
                    let col = m.column(j);
                    Vec3::new(c * col.x - s * col.y, s * col.x + c * col.y, zz * col.z)
                };
                let r = crate::math::Mat3::from_columns(&[turned(0), turned(1), turned(2)]);
                let moved = Vec3::new(c * t.x - s * t.y, s * t.x + c * t.y, zz * t.z);
                Pose3::from_parts(
                    (p + moved).into(),
                    nalgebra::Rotation3::from_matrix_unchecked(r),
                )
            }
            BaseTurn::General => world_from_base * base_from_body,
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Rng;
    use nalgebra::{Rotation3, Translation3};

    /// The placements by `BaseTurn` are the full product's numbers exactly for an upright, a
    /// yawed and a tilted base (the terms left out are products with exact zeros, summed in
    /// the same order), and a yaw is recognised from the matrix of a yaw quaternion.
    #[test]
    fn base_turn_places_as_the_full_product() {
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        let mut u = |a: f64| rng.uniform(-a, a);
        for _ in 0..2000 {
            let p = Translation3::new(u(2.0), u(2.0), u(1.0));
            let body = Pose3::from_parts(
                Translation3::new(u(0.5), u(0.5), u(0.8)),
                Rotation3::from_euler_angles(u(3.0), u(1.5), u(3.0)),
            );
            let bases = [
                (Pose3::from_parts(p, Rotation3::identity()), "upright"),
                (
                    Pose3::from_parts(p, crate::math::yaw_quaternion(u(7.0)).to_rotation_matrix()),
                    "yaw",
                ),
                (
                    Pose3::from_parts(p, Rotation3::from_euler_angles(u(0.3), u(0.3), u(3.0))),
                    "tilted",
                ),
            ];
            for (base, kind) in bases {
                let turn = BaseTurn::of(&base);
                let recognised = match turn {
                    BaseTurn::Upright => "upright",
                    BaseTurn::Yaw { .. } => "yaw",
                    BaseTurn::General => "tilted",
                };
                assert_eq!(recognised, kind);
                let placed = turn.place(&base, &body);
                let full = base * body;
                assert_eq!(placed.translation.vector, full.translation.vector, "{kind}");
                assert_eq!(placed.rotation.matrix(), full.rotation.matrix(), "{kind}");
            }
        }
    }
}
