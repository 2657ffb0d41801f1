//! A model reduced to one point mass has the cart-table ZMP (Kajita 2003, eq. 3):
//! `p = x - (z / (z'' + g)) x''`, i.e. `x - (z/g) x''` when `z'' = 0`.

mod common;

use common::{random_quat, rng};
use gait_core::math::{Mat3, Vec3};
use gait_core::multibody::{multibody_zmp, Inertia, Model};
use rand::RngExt;

fn point_mass(mass: f64, com: Vec3) -> Model {
    common::Builder::new(
        "point",
        Inertia {
            mass,
            com,
            inertia: Mat3::zeros(),
        },
    )
    .model
}

/// The base state (`q`, `v`, `a` in Pinocchio's convention) that puts the point at world
/// position `c` with world velocity `cd` and acceleration `cdd`, with a random base
/// orientation, angular velocity and angular acceleration.
fn state_for(
    com_in_base: &Vec3,
    c: Vec3,
    cd: Vec3,
    cdd: Vec3,
    rng: &mut common::Rng,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let quat = random_quat(rng);
    let r = quat.to_rotation_matrix();
    let w_world = Vec3::from_fn(|_, _| rng.random_range(-2.0..2.0));
    let dw_world = Vec3::from_fn(|_, _| rng.random_range(-2.0..2.0));
    // Base origin o with c = o + R k: o' = c' - w x Rk, o'' = c'' - dw x Rk - w x (w x Rk).
    let rk = r * com_in_base;
    let o = c - rk;
    let od = cd - w_world.cross(&rk);
    let odd = cdd - dw_world.cross(&rk) - w_world.cross(&w_world.cross(&rk));
    let rt = r.transpose();
    let v_lin = rt * od;
    let v_ang = rt * w_world;
    let a_lin = rt * odd - v_ang.cross(&v_lin);
    let a_ang = rt * dw_world;
    let mut q = vec![o.x, o.y, o.z];
    q.extend_from_slice(quat.coords.as_slice());
    let v = [v_lin.as_slice(), v_ang.as_slice()].concat();
    let a = [a_lin.as_slice(), a_ang.as_slice()].concat();
    (q, v, a)
}

#[test]
fn point_mass_zmp_is_cart_table() {
    let mut rng = rng(7);
    for _ in 0..1000 {
        let com_in_base = Vec3::from_fn(|_, _| rng.random_range(-0.3..0.3));
        let model = point_mass(rng.random_range(1.0..100.0), com_in_base);
        let mut data = model.create_data();
        let c = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(0.3..1.2),
        );
        let cd = Vec3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let mut cdd = Vec3::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let flat = rng.random_bool(0.5);
        if flat {
            cdd.z = 0.0;
        }
        let (q, v, a) = state_for(&com_in_base, c, cd, cdd, &mut rng);
        let zmp = multibody_zmp(&model, &mut data, &q, &v, &a).expect("zmp");
        let g = 9.81;
        let denom = if flat { g } else { cdd.z + g };
        let px = c.x - c.z / denom * cdd.x;
        let py = c.y - c.z / denom * cdd.y;
        let scale = 1.0 + px.abs().max(py.abs());
        assert!(
            (zmp.point.x - px).abs() < 1e-12 * scale,
            "{} vs {px}",
            zmp.point.x
        );
        assert!(
            (zmp.point.y - py).abs() < 1e-12 * scale,
            "{} vs {py}",
            zmp.point.y
        );
        assert_eq!(zmp.point.z, 0.0);
    }
}

#[test]
fn free_fall_has_no_zmp() {
    let model = point_mass(10.0, Vec3::zeros());
    let mut data = model.create_data();
    let q = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let v = [0.0; 6];
    let a = [0.0, 0.0, -9.81, 0.0, 0.0, 0.0];
    let err = multibody_zmp(&model, &mut data, &q, &v, &a).unwrap_err();
    assert!(matches!(
        err,
        gait_core::multibody::MultibodyError::NoZmp { fz } if fz.abs() < 1e-9
    ));
    let a = [0.0, 0.0, -12.0, 0.0, 0.0, 0.0];
    assert!(multibody_zmp(&model, &mut data, &q, &v, &a).is_err());
}
