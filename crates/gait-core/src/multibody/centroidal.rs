//! Centre of mass, centroidal momentum and its rate, and the multibody ZMP.
//!
//! After the forward pass ([`super::kinematics`]) every body's spatial momentum `h_i = I_i v_i`
//! and its rate `dh_i/dt = I_i a_i + v_i x* (I_i v_i)` (RBDA eq. 5.9, the RNEA's body force
//! without gravity) are computed in body coordinates and carried to world coordinates about the
//! world origin. Their sums are the total momentum `(P, L_O)` and its rate `(dP/dt, dL_O/dt)`.
//! No backward pass is needed: the rate of the total momentum is the sum of the bodies'.
//!
//! ## The multibody ZMP
//! With total mass `m`, gravity `g` (world, `[0, 0, -9.81]`) and CoM `c`, Newton and Euler for
//! the whole robot (about the world origin `O`) give the total external, i.e. contact, wrench:
//!
//! ```text
//! f   = dP/dt   - m g
//! n_O = dL_O/dt - c x (m g)
//! ```
//!
//! Its moment about a point `p` of the ground is `n_p = n_O - p x f`. The ZMP is the point of
//! the plane `z = 0` about which the horizontal moment vanishes: with `p = (p_x, p_y, 0)`,
//! `n_p,x = n_x - p_y f_z` and `n_p,y = n_y + p_x f_z`, so
//!
//! ```text
//! p_x = -n_y / f_z,    p_y = n_x / f_z,
//! ```
//!
//! defined when `f_z > 0` (the ground pushes up); otherwise [`MultibodyError::NoZmp`]. For a
//! single point mass at height `z` with `z'' = 0` this is the cart-table ZMP
//! `p_x = x - (z / g) x''` (Kajita 2003, eq. 3).

use super::contact::Wrench;
use super::data::Data;
use super::kinematics::{check_configuration, check_vector, motions};
use super::model::Model;
use super::{MultibodyError, Pose3};
use crate::math::Vec3;

/// Centre of mass of the whole robot, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Com {
    /// Position (m).
    pub position: Vec3,
    /// Velocity (m/s).
    pub velocity: Vec3,
    /// Acceleration (m/s^2).
    pub acceleration: Vec3,
}

/// Linear and angular momentum (or their rates), world axes, angular part about the CoM.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Momentum {
    /// Linear momentum `P = m c'` (kg m/s), or its rate (N).
    pub linear: Vec3,
    /// Angular momentum about the CoM `L_G` (kg m^2/s), or its rate (N m).
    pub angular: Vec3,
}

/// The centroidal state: CoM, centroidal momentum `h_G` and its rate `dh_G/dt` (Pinocchio's
/// `data.hg` and `data.dhg`, world-aligned axes at the CoM).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Centroidal {
    /// Centre of mass.
    pub com: Com,
    /// Centroidal momentum.
    pub momentum: Momentum,
    /// Its time derivative: `(m c'', dL_G/dt)` with `dL_G/dt = dL_O/dt - c x dP/dt`.
    pub rate: Momentum,
}

/// The multibody ZMP and the total contact wrench it comes from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Zmp {
    /// The ZMP on the ground, `(p_x, p_y, 0)` (m), world frame.
    pub point: Vec3,
    /// Total contact force `f = dP/dt - m g` (N), world frame.
    pub force: Vec3,
    /// Total contact moment about the world origin `n_O = dL_O/dt - c x m g` (N m).
    pub moment: Vec3,
}

/// Sums of the bodies' contributions, world frame about the world origin.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Totals {
    /// `sum m_i c_i` (kg m).
    pub(crate) mass_com: Vec3,
    /// `P` (kg m/s).
    momentum: Vec3,
    /// `L_O` (kg m^2/s).
    angular_momentum: Vec3,
    /// `dP/dt` (N).
    pub(crate) momentum_rate: Vec3,
    /// `dL_O/dt` (N m).
    pub(crate) angular_momentum_rate: Vec3,
}

/// Runs the forward pass and sums the bodies' momentum rates (and, with `MOMENTUM`, their
/// momenta; with `STORE`, each body's rate in world axes about the world origin in
/// `Data::body_rate`, for [`super::inverse_dynamics()`]). Inputs are checked here.
#[inline]
pub(crate) fn totals<const MOMENTUM: bool, const STORE: bool>(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<Totals, MultibodyError> {
    debug_assert!(data.fits(model), "Data was made for another model");
    let world_from_base = check_configuration(model, q)?;
    check_vector("v", v, model.nv())?;
    check_vector("a", a, model.nv())?;
    motions(model, data, &world_from_base, q, v, a);
    let mut t = Totals {
        mass_com: Vec3::zeros(),
        momentum: Vec3::zeros(),
        angular_momentum: Vec3::zeros(),
        momentum_rate: Vec3::zeros(),
        angular_momentum_rate: Vec3::zeros(),
    };
    for i in 1..model.nbodies() {
        let inertia = &model.inertias[i];
        let m = inertia.mass;
        let c = inertia.com;
        let vel = &data.velocity[i];
        let acc = &data.acceleration[i];
        let (w, lin) = (vel.angular, vel.linear);
        // h = I v about the body origin, body axes.
        let h_lin = (lin + w.cross(&c)) * m;
        let h_ang = inertia.inertia * w + c.cross(&h_lin);
        // I a.
        let ia_lin = (acc.linear + acc.angular.cross(&c)) * m;
        let ia_ang = inertia.inertia * acc.angular + c.cross(&ia_lin);
        // dh/dt = I a + v x* (I v).
        let f_lin = ia_lin + w.cross(&h_lin);
        let f_ang = ia_ang + w.cross(&h_ang) + lin.cross(&h_lin);
        let world_from_body: &Pose3 = &data.world_from_body[i];
        let r = world_from_body.rotation.matrix();
        let p = world_from_body.translation.vector;
        let f_world = r * f_lin;
        let moment_world = r * f_ang + p.cross(&f_world);
        t.momentum_rate += f_world;
        t.angular_momentum_rate += moment_world;
        if STORE {
            data.body_rate[i] = Wrench {
                force: f_world,
                moment: moment_world,
            };
        }
        t.mass_com += (p + r * c) * m;
        if MOMENTUM {
            let h_world = r * h_lin;
            t.momentum += h_world;
            t.angular_momentum += r * h_ang + p.cross(&h_world);
        }
    }
    let finite = [
        t.mass_com,
        t.momentum,
        t.angular_momentum,
        t.momentum_rate,
        t.angular_momentum_rate,
    ]
    .iter()
    .flat_map(|x| x.iter())
    .fold(true, |ok, x| ok & x.is_finite());
    if !finite {
        let quantity = if MOMENTUM {
            "momentum"
        } else {
            "momentum rate"
        };
        return Err(super::overflow(quantity, &[("q", q), ("v", v), ("a", a)]));
    }
    Ok(t)
}

/// Writes the centroidal quantities from the totals; an overflow error if the moments about
/// the CoM overflow (finite totals of order 1e300 whose cross products with the CoM do not fit
/// in `f64`).
fn store_centroidal(
    data: &mut Data,
    t: &Totals,
    inputs: &[(&'static str, &[f64])],
) -> Result<(), MultibodyError> {
    let m = data.mass;
    let com = t.mass_com / m;
    data.com = Com {
        position: com,
        velocity: t.momentum / m,
        acceleration: t.momentum_rate / m,
    };
    data.centroidal = Centroidal {
        com: data.com,
        momentum: Momentum {
            linear: t.momentum,
            angular: t.angular_momentum - com.cross(&t.momentum),
        },
        rate: Momentum {
            linear: t.momentum_rate,
            // d/dt (L_O - c x P) = dL_O - c' x P - c x dP, and c' x P = c' x m c' = 0.
            angular: t.angular_momentum_rate - com.cross(&t.momentum_rate),
        },
    };
    let c = &data.centroidal;
    let finite = [
        c.com.velocity,
        c.com.acceleration,
        c.momentum.angular,
        c.rate.angular,
    ]
    .iter()
    .flat_map(|x| x.iter())
    .fold(true, |ok, x| ok & x.is_finite());
    if finite {
        Ok(())
    } else {
        Err(super::overflow("centroidal momentum", inputs))
    }
}

/// CoM position, velocity and acceleration (Pinocchio's `centerOfMass(q, v, a)`).
pub fn center_of_mass<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'d Com, MultibodyError> {
    let t = totals::<true, false>(model, data, q, v, a)?;
    store_centroidal(data, &t, &[("q", q), ("v", v), ("a", a)])?;
    Ok(&data.com)
}

/// Centroidal momentum `h_G = (P, L_G)` at `(q, v)` (Pinocchio's `computeCentroidalMomentum`).
/// The accelerations are taken as zero; [`Data::centroidal`] also holds the rate at `a = 0`.
pub fn centroidal_momentum<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'d Momentum, MultibodyError> {
    check_vector("v", v, model.nv())?;
    // Accelerations zero: a zero-length slice would fail the size check, so run the pass with
    // `v` as `a` and discard the rate; the momentum does not depend on `a`.
    let t = totals::<true, false>(model, data, q, v, v)?;
    store_centroidal(data, &t, &[("q", q), ("v", v)])?;
    data.centroidal.rate = Momentum::default();
    Ok(&data.centroidal.momentum)
}

/// CoM, centroidal momentum and its rate `dh_G/dt` (Pinocchio's
/// `computeCentroidalMomentumTimeVariation(q, v, a)`: `data.hg`, `data.dhg`).
pub fn centroidal_momentum_rate<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'d Centroidal, MultibodyError> {
    let t = totals::<true, false>(model, data, q, v, a)?;
    store_centroidal(data, &t, &[("q", q), ("v", v), ("a", a)])?;
    Ok(&data.centroidal)
}

/// The multibody ZMP on the ground plane `z = 0` of the state `(q, v, a)` (module doc).
///
/// One forward pass; the momentum itself is not formed. Fails on invalid inputs and with
/// [`MultibodyError::NoZmp`] when the vertical contact force is not positive. Also writes the
/// CoM position (not its derivatives) to [`Data::com`].
pub fn multibody_zmp<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'d Zmp, MultibodyError> {
    let t = totals::<false, false>(model, data, q, v, a)?;
    data.zmp = zmp_of_totals(model, data, &t, (q, v, a))?;
    Ok(&data.zmp)
}

/// The ZMP of the totals `t` of the state `(q, v, a)` (one forward pass of [`totals`]), with
/// the CoM position written to [`Data::com`]; [`MultibodyError::Overflow`] naming the largest
/// input when the point is not finite. Shared by [`multibody_zmp`] and the inverse dynamics.
pub(crate) fn zmp_of_totals(
    model: &Model,
    data: &mut Data,
    t: &Totals,
    (q, v, a): (&[f64], &[f64], &[f64]),
) -> Result<Zmp, MultibodyError> {
    let com = t.mass_com / data.mass;
    data.com.position = com;
    let zmp = zmp_from_momentum_rate(
        data.mass,
        &model.gravity,
        &com,
        &t.momentum_rate,
        &t.angular_momentum_rate,
    )?;
    if !(zmp.point.x.is_finite() && zmp.point.y.is_finite()) {
        return Err(super::overflow("ZMP", &[("q", q), ("v", v), ("a", a)]));
    }
    Ok(zmp)
}

/// The ZMP on `z = 0` from the rate of the total momentum about the world origin (module doc):
/// `mass` (kg), `gravity` (world), `com` (world), `momentum_rate = dP/dt`,
/// `angular_momentum_rate = dL_O/dt` (about the world origin, not the CoM).
pub fn zmp_from_momentum_rate(
    mass: f64,
    gravity: &Vec3,
    com: &Vec3,
    momentum_rate: &Vec3,
    angular_momentum_rate: &Vec3,
) -> Result<Zmp, MultibodyError> {
    let weight = gravity * mass;
    let force = momentum_rate - weight;
    let moment = angular_momentum_rate - com.cross(&weight);
    if force.z.is_nan() || force.z <= 0.0 {
        return Err(MultibodyError::NoZmp { fz: force.z });
    }
    Ok(Zmp {
        point: Vec3::new(-moment.y / force.z, moment.x / force.z, 0.0),
        force,
        moment,
    })
}
