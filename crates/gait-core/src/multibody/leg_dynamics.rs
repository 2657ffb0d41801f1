//! The whole-body state's accelerations and multibody ZMP in one pass over the legs.
//!
//! [`super::whole_body_state`] evaluates a robot whose only moving joints are the twelve leg
//! joints: the trunk, arms and head are locked into the base (the [`ReducedModel`]). The
//! general route runs the leg's forward kinematics three times per sample (IK verification,
//! the bias acceleration `J' q'`, the ZMP's forward pass of the reduced model). Here the IK's
//! forward kinematics (`base_from_body` of the six leg bodies) is the only one, and the rest
//! is done on it, in the base's axes at the sample's instant (a world-fixed frame that
//! coincides with the base now: the formulas are those of a world frame).
//!
//! Per leg, with `ω_k`, `ω'_k` the angular velocity and acceleration of body `k`, `o_k` its
//! origin (on its joint axis), `z_k` the joint axis, and `a_k` the classical acceleration of
//! `o_k`, parent `p`, `d = o_k - o_p` (Featherstone's recursion written for points):
//!
//! ```text
//! ω_k  = ω_p + z_k q'_k
//! ω'_k = ω'_p + ω_p x z_k q'_k + z_k q''_k
//! a_k  = a_p + ω'_p x d + ω_p x (ω_p x d)
//! ```
//!
//! 1. A first pass with `q'' = 0` gives the sole's acceleration `a_s^0, ω'_s^0`; the joint
//!    accelerations solve `J q'' = (a_sole - a_s^0, ω'_sole - ω'_s^0)` (`J` the leg's
//!    geometric Jacobian at the sole, base axes): the bias `J' q'` and the base's motion are
//!    both in `a_s^0`.
//! 2. The accelerations are linear in `q''`: with `W_k = sum_{j<=k} z_j q''_j` and
//!    `U_k = sum_{j<=k} q''_j z_j x o_j`, body `k` gets `ω'_k += W_k` and, for any point `x`
//!    fixed to it, `x'' += W_k x x - U_k`. No second pass.
//! 3. Each body's centre of mass `c = o + R com` has `c'' = a + ω' x r + ω x (ω x r)`
//!    (`r = R com`); its momentum rate is `m c''` and, about the base origin,
//!    `m c x c'' + R (I ω'_b + ω_b x I ω_b)` with `ω_b = R^T ω` (Euler's equations about the
//!    body's CoM, inertia `I` in body axes). The sums are carried to the world (about its
//!    origin) and give the ZMP as in [`super::centroidal`].
//!
//! Equal to [`super::multibody_zmp`] on the reduced model to round-off (tested).

use super::centroidal::{zmp_from_momentum_rate, Zmp};
use super::ik::{LegChain, LegKinematics};
use super::model::{Inertia, Model};
use super::reduced::ReducedModel;
use super::{MultibodyError, Pose3};
use crate::math::{Mat3, Vec3};

/// Where the leg bodies sit in the reduced model, found once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LegBodies {
    /// Reduced-model body index of each leg body, hip first, per leg (left, right).
    pub(crate) index: [[usize; 6]; 2],
}

impl LegBodies {
    /// The leg bodies of `legs` in `reduced`, when the reduced model is exactly the base and
    /// the two chains (parents, placements, axes as the legs have them); `None` otherwise
    /// (then the general route is used).
    pub(crate) fn find(reduced: &ReducedModel, legs: &[LegChain; 2]) -> Option<LegBodies> {
        let model = &reduced.model;
        if model.nbodies() != 14 {
            return None;
        }
        let mut index = [[0usize; 6]; 2];
        for (leg, out) in legs.iter().zip(index.iter_mut()) {
            for (k, &joint) in leg.joints().iter().enumerate() {
                let r = reduced.kept_joints.iter().position(|&j| j == joint)?;
                let body = r + 2;
                let parent = if k == 0 { 1 } else { out[k - 1] };
                if model.parents[body] != parent {
                    return None;
                }
                let placement: Pose3 = nalgebra::convert(model.parent_from_joint[body]);
                let same = (placement.translation.vector - leg.placement(k).translation.vector)
                    .norm()
                    < 1e-12
                    && (placement.rotation.matrix() - leg.placement(k).rotation.matrix()).norm()
                        < 1e-12;
                let axis_same = match model.joint_kinds[body] {
                    super::JointKind::Revolute { axis } => {
                        (axis.into_inner() - leg.axis(k)).norm() < 1e-12
                    }
                    _ => false,
                };
                if !(same && axis_same) {
                    return None;
                }
                out[k] = body;
            }
        }
        Some(LegBodies { index })
    }
}

/// The base's motion, in its own axes at this instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct BaseMotion {
    /// Angular velocity.
    pub(crate) omega: Vec3,
    /// Angular acceleration.
    pub(crate) domega: Vec3,
    /// Classical acceleration of the base origin.
    pub(crate) acc: Vec3,
}

/// One leg's bodies after the first pass (`q'' = 0`), base axes, relative to the base origin.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct LegPass {
    omega: [Vec3; 6],
    domega: [Vec3; 6],
    acc: [Vec3; 6],
    /// Each joint's axis `z_k`.
    pub(crate) axis: [Vec3; 6],
    /// The sole's classical acceleration with `q'' = 0`.
    pub(crate) sole_acc: Vec3,
    /// The sole's angular acceleration with `q'' = 0`.
    pub(crate) sole_domega: Vec3,
}

/// Pass 1 of the module doc for one leg at joint rates `qd`.
#[inline]
pub(crate) fn first_pass(
    leg: &LegChain,
    kin: &LegKinematics,
    base: &BaseMotion,
    qd: &[f64; 6],
) -> LegPass {
    let mut out = LegPass::default();
    let (mut omega, mut domega, mut acc, mut origin) =
        (base.omega, base.domega, base.acc, Vec3::zeros());
    for (k, (body, &rate)) in kin.bodies.iter().zip(qd).enumerate() {
        let o = body.translation.vector;
        let d = o - origin;
        acc += domega.cross(&d) + omega.cross(&omega.cross(&d));
        let z = body.rotation * leg.axis(k);
        let spin = z * rate;
        domega += omega.cross(&spin);
        omega += spin;
        out.omega[k] = omega;
        out.domega[k] = domega;
        out.acc[k] = acc;
        out.axis[k] = z;
        origin = o;
    }
    let d = kin.sole.translation.vector - origin;
    out.sole_acc = acc + domega.cross(&d) + omega.cross(&omega.cross(&d));
    out.sole_domega = domega;
    out
}

/// One leg body's momentum rate (gravity not included), base axes about the base origin,
/// kept by [`Sums::add_leg`] for the backward pass of the pattern's inverse dynamics
/// (`leg_torques.rs`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct BodyRate {
    /// `m c''` (N).
    pub(crate) force: Vec3,
    /// `m c x c'' + R (I w'_b + w_b x I w_b)` (N m).
    pub(crate) moment: Vec3,
    /// `m c` (kg m), for the moment of the body's weight.
    pub(crate) mass_com: Vec3,
}

/// Momentum-rate sums about the base origin, base axes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sums {
    /// `sum m c` (kg m).
    mass_com: Vec3,
    /// `dP/dt` (N).
    momentum_rate: Vec3,
    /// `dL/dt` about the base origin (N m).
    angular_momentum_rate: Vec3,
}

impl Sums {
    /// The base body's share (its own and everything locked into it).
    pub(crate) fn of_base(inertia: &Inertia, base: &BaseMotion) -> Sums {
        let mut s = Sums {
            mass_com: Vec3::zeros(),
            momentum_rate: Vec3::zeros(),
            angular_momentum_rate: Vec3::zeros(),
        };
        s.add_body(
            inertia,
            &Mat3::identity(),
            &Vec3::zeros(),
            &base.omega,
            &base.domega,
            &base.acc,
        );
        s
    }

    /// Adds one body: rotation `r` and origin `o` (base axes), angular velocity and
    /// acceleration, classical acceleration of its origin; returns its momentum rate.
    #[inline(always)]
    fn add_body(
        &mut self,
        inertia: &Inertia,
        r: &Mat3,
        o: &Vec3,
        omega: &Vec3,
        domega: &Vec3,
        acc_origin: &Vec3,
    ) -> BodyRate {
        let m = inertia.mass;
        let rc = r * inertia.com;
        let c = o + rc;
        let ddc = acc_origin + domega.cross(&rc) + omega.cross(&omega.cross(&rc));
        let wb = r.tr_mul(omega);
        let dwb = r.tr_mul(domega);
        let iw = inertia.inertia * wb;
        let torque = r * (inertia.inertia * dwb + wb.cross(&iw));
        let f = ddc * m;
        let mass_com = c * m;
        let moment = c.cross(&f) + torque;
        self.mass_com += mass_com;
        self.momentum_rate += f;
        self.angular_momentum_rate += moment;
        BodyRate {
            force: f,
            moment,
            mass_com,
        }
    }

    /// Pass 2 and the momentum of one leg (module doc) with joint accelerations `qdd`; each
    /// body's momentum rate into `rates`.
    #[inline]
    pub(crate) fn add_leg(
        &mut self,
        model: &Model,
        bodies: &[usize; 6],
        kin: &LegKinematics,
        pass: &LegPass,
        qdd: &[f64; 6],
        rates: &mut [BodyRate; 6],
    ) {
        let (mut w, mut u) = (Vec3::zeros(), Vec3::zeros());
        for k in 0..6 {
            let body = &kin.bodies[k];
            let o = body.translation.vector;
            let zq = pass.axis[k] * qdd[k];
            w += zq;
            u += zq.cross(&o);
            let domega = pass.domega[k] + w;
            let acc = pass.acc[k] + w.cross(&o) - u;
            rates[k] = self.add_body(
                &model.inertias[bodies[k]],
                body.rotation.matrix(),
                &o,
                &pass.omega[k],
                &domega,
                &acc,
            );
        }
    }

    /// The CoM (world) and the ZMP, with the base at `world_from_base`.
    pub(crate) fn zmp(
        &self,
        mass: f64,
        gravity: &Vec3,
        world_from_base: &Pose3,
    ) -> Result<(Vec3, Zmp), MultibodyError> {
        let r = world_from_base.rotation.matrix();
        let p = world_from_base.translation.vector;
        let com = p + r * (self.mass_com / mass);
        let dp = r * self.momentum_rate;
        let dl = r * self.angular_momentum_rate + p.cross(&dp);
        Ok((com, zmp_from_momentum_rate(mass, gravity, &com, &dp, &dl)?))
    }
}
