//! Inverse dynamics in contact: the joint torques that realise a state `(q, v, a)` with the
//! total contact wrench split between the soles.
//!
//! The recursive Newton-Euler algorithm (Featherstone, RBDA, Table 5.1) with external forces
//! (RBDA eq. 5.20). The forward pass is [`super::kinematics`]'s; each body's momentum rate
//! `I_i a_i + v_i x* I_i v_i` is the one the multibody ZMP sums ([`super::centroidal`]), kept
//! per body in world axes about the world origin. Their sum gives the total contact wrench
//! `(f, n_O)` and its ZMP; [`super::contact`] splits it between the soles. The backward pass
//! then runs in world coordinates about the world origin, where a wrench needs no transform to
//! move from a body to its parent:
//!
//! ```text
//! F_i = dh_i - (m_i g, c_i x m_i g) - f_ext,i + sum_{children j} F_j
//! tau_i = z_i . (n_i - o_i x f_i)      (revolute: axis z_i through the joint origin o_i)
//! tau_i = z_i . f_i                    (prismatic)
//! ```
//!
//! with `F_i = (f_i, n_i)` the wrench the joint transmits to body `i`'s subtree, `c_i` the
//! body's CoM and `f_ext,i` the sole wrench on the body that carries a sole frame. The base's
//! `F_1` is what the free-flyer would have to supply: zero to round-off, because the sole
//! wrenches sum to the total ([`InverseDynamics::residual`]).

use super::centroidal::{totals, zmp_of_totals};
use super::contact::{split_contact_wrench, ContactWrenches, Soles, Support, Wrench};
use super::data::Data;
use super::model::{JointKind, Model};
use super::{MultibodyError, Pose3};

/// The result of [`inverse_dynamics`].
#[derive(Debug, Clone, Copy)]
pub struct InverseDynamics<'d> {
    /// Joint torques (N m, or N for prismatic joints), in [`Model::joint_names`] order.
    pub tau: &'d [f64],
    /// The total contact wrench and the soles' shares.
    pub contact: &'d ContactWrenches,
    /// The wrench the free-flyer would have to supply (world axes, about the world origin):
    /// zero to round-off.
    pub residual: Wrench,
}

/// Joint torques and sole wrenches of the state `(q, v, a)` with `support` feet on the
/// ground (module doc). One forward and one backward pass, allocation-free; also writes the
/// CoM position to [`Data::com`].
///
/// # Errors
/// Invalid inputs (sizes, non-finite entries, the quaternion's norm), a frame index out of
/// range in `soles`, [`MultibodyError::NoZmp`] when the contact force does not push up, and
/// [`MultibodyError::Overflow`].
pub fn inverse_dynamics<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    soles: &Soles,
    support: Support,
) -> Result<InverseDynamics<'d>, MultibodyError> {
    let count = model.frames.len();
    if let Some(&index) = soles.frames.iter().find(|&&f| f >= count) {
        return Err(MultibodyError::FrameIndex { index, count });
    }
    let t = totals::<false, true>(model, data, q, v, a)?;
    let zmp = zmp_of_totals(model, data, &t, (q, v, a))?;
    let sole_placement = |k: usize| -> Pose3 {
        let f = soles.frames[k];
        data.world_from_body[model.frames[f].body] * data.body_from_frame[f]
    };
    let world_from_sole = [sole_placement(0), sole_placement(1)];
    let contact = split_contact_wrench(
        &zmp,
        [&world_from_sole[0], &world_from_sole[1]],
        soles,
        support,
    );
    data.contact = contact;
    let g = model.gravity;
    // Each body's own term, world axes about the world origin.
    for i in 1..model.nbodies() {
        let inertia = &model.inertias[i];
        let x = &data.world_from_body[i];
        let c = x.translation.vector + x.rotation * inertia.com;
        let weight = g * inertia.mass;
        let rate = &mut data.body_rate[i];
        rate.force -= weight;
        rate.moment -= c.cross(&weight);
    }
    for (k, foot) in contact.feet.iter().enumerate() {
        let body = model.frames[soles.frames[k]].body;
        let o = world_from_sole[k].translation.vector;
        let w = &foot.wrench;
        let rate = &mut data.body_rate[body];
        rate.force -= w.force;
        rate.moment -= w.moment + o.cross(&w.force);
    }
    for i in (2..model.nbodies()).rev() {
        let subtree = data.body_rate[i];
        let x = &data.world_from_body[i];
        data.tau[i - 2] = match model.joint_kinds[i] {
            JointKind::Revolute { axis } => {
                let z = x.rotation * axis.into_inner();
                let o = x.translation.vector;
                z.dot(&(subtree.moment - o.cross(&subtree.force)))
            }
            JointKind::Prismatic { axis } => (x.rotation * axis.into_inner()).dot(&subtree.force),
            JointKind::World | JointKind::FreeFlyer => 0.0,
        };
        let parent = &mut data.body_rate[model.parents[i]];
        parent.force += subtree.force;
        parent.moment += subtree.moment;
    }
    let residual = data.body_rate[1];
    if !data.tau.iter().fold(true, |ok, x| ok & x.is_finite()) {
        return Err(super::overflow("torques", &[("q", q), ("v", v), ("a", a)]));
    }
    Ok(InverseDynamics {
        tau: &data.tau,
        contact: &data.contact,
        residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{Iso3, Mat3, Vec3};
    use crate::multibody::{Frame, Inertia};
    use nalgebra::{Translation3, Unit};

    /// A point mass on a massless prismatic leg standing on one sole: the leg's force is the
    /// weight plus `m a`, the base residual zero, and the whole contact force on the sole.
    #[test]
    fn a_point_mass_on_a_prismatic_leg() {
        let mass = 10.0;
        let model = Model {
            name: "pogo".into(),
            body_names: vec!["world".into(), "base".into(), "foot".into()],
            parents: vec![0, 0, 1],
            joint_kinds: vec![
                JointKind::World,
                JointKind::FreeFlyer,
                JointKind::Prismatic {
                    axis: Unit::new_normalize(Vec3::new(0.0, 0.0, -1.0)),
                },
            ],
            parent_from_joint: vec![Iso3::identity(); 3],
            inertias: vec![
                Inertia::zero(),
                Inertia {
                    mass,
                    com: Vec3::zeros(),
                    inertia: Mat3::identity() * 0.1,
                },
                Inertia {
                    mass: 1e-9,
                    com: Vec3::zeros(),
                    inertia: Mat3::identity() * 1e-12,
                },
            ],
            joint_names: vec!["leg".into()],
            limits: vec![],
            frames: vec![Frame {
                name: "sole".into(),
                body: 2,
                body_from_frame: Iso3::from_parts(
                    Translation3::identity(),
                    nalgebra::UnitQuaternion::identity(),
                ),
            }],
            gravity: Vec3::new(0.0, 0.0, -9.81),
        };
        let mut data = Data::new(&model);
        // Base at 1 m, leg extended 1 m: the sole at the origin. The base accelerates up.
        let q = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0];
        let v = [0.0; 7];
        let a = [0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.0];
        let soles = Soles {
            frames: [0, 0],
            length: 0.1,
            width: 0.1,
        };
        let out = inverse_dynamics(&model, &mut data, &q, &v, &a, &soles, Support::Left).unwrap();
        // The joint transmits to the foot's subtree the (negligible) foot's own terms minus
        // the ground force, -m (g + a) e_z; along the axis -e_z that is +m (g + a).
        assert!(
            (out.tau[0] - mass * (9.81 + 2.0)).abs() < 1e-6,
            "{}",
            out.tau[0]
        );
        assert!(out.residual.force.norm() < 1e-9 && out.residual.moment.norm() < 1e-9);
        assert!((out.contact.feet[0].wrench.force.z - (mass * 11.81 + 1e-9 * 9.81)).abs() < 1e-9);
    }
}
