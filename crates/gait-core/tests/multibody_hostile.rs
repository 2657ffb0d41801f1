//! Hostile input: wrong lengths, NaN and infinities, unnormalised quaternions, bad frame
//! indices, absurd IK targets. Every case is a typed error or a valid result, never a panic.

mod common;

use common::humanoid;
use gait_core::math::{Iso3, Quat};
use gait_core::multibody::{
    center_of_mass, centroidal_momentum, centroidal_momentum_rate, forward_kinematics,
    forward_kinematics_motion, frame_placement, frame_placements, multibody_zmp, LegChain,
    MultibodyError, Side,
};
use gait_core::SizeError;
use nalgebra::{Quaternion, Translation3};
use proptest::prelude::*;

fn valid_q(nq: usize) -> Vec<f64> {
    let mut q = vec![0.0; nq];
    q[2] = 1.0;
    q[6] = 1.0;
    q
}

#[test]
fn typed_errors_for_bad_states() {
    let (model, legs) = humanoid();
    let mut d = model.create_data();
    let (nq, nv) = (model.nq(), model.nv());
    let q = valid_q(nq);
    let v = vec![0.0; nv];
    let a = vec![0.0; nv];
    assert_eq!(
        multibody_zmp(&model, &mut d, &q[..nq - 1], &v, &a),
        Err(MultibodyError::Size(SizeError {
            name: "q",
            expected: nq,
            got: nq - 1
        }))
    );
    assert_eq!(
        multibody_zmp(&model, &mut d, &q, &v[..3], &a),
        Err(MultibodyError::Size(SizeError {
            name: "v",
            expected: nv,
            got: 3
        }))
    );
    assert!(matches!(
        multibody_zmp(&model, &mut d, &q, &v, &[0.0; 1000]),
        Err(MultibodyError::Size(SizeError { name: "a", .. }))
    ));
    let mut bad = q.clone();
    bad[9] = f64::NAN;
    assert_eq!(
        forward_kinematics(&model, &mut d, &bad).err(),
        Some(MultibodyError::NotFinite {
            name: "q",
            index: 9
        })
    );
    let mut badv = v.clone();
    badv[4] = f64::INFINITY;
    assert_eq!(
        centroidal_momentum(&model, &mut d, &q, &badv).err(),
        Some(MultibodyError::NotFinite {
            name: "v",
            index: 4
        })
    );
    // Quaternion: within 1e-6 normalised, beyond refused, zero refused.
    let mut near = q.clone();
    near[6] = 1.0 + 5e-7;
    assert!(forward_kinematics(&model, &mut d, &near).is_ok());
    let r = d.world_from_body(1).expect("base").rotation;
    assert!((r.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-15);
    let mut far = q.clone();
    far[6] = 1.01;
    assert!(matches!(
        multibody_zmp(&model, &mut d, &far, &v, &a),
        Err(MultibodyError::QuaternionNorm { norm }) if (norm - 1.01).abs() < 1e-12
    ));
    let mut zero = q.clone();
    zero[6] = 0.0;
    assert!(matches!(
        forward_kinematics(&model, &mut d, &zero),
        Err(MultibodyError::QuaternionNorm { .. })
    ));
    // Frame index.
    let nframes = model.frames.len();
    assert_eq!(
        frame_placement(&model, &mut d, &q, nframes),
        Err(MultibodyError::FrameIndex {
            index: nframes,
            count: nframes
        })
    );
    assert!(model.frame_index("no_such_frame").is_none());
    // Free fall: no ZMP.
    let mut fall = a.clone();
    fall[2] = -9.81;
    assert!(matches!(
        multibody_zmp(&model, &mut d, &q, &v, &fall),
        Err(MultibodyError::NoZmp { fz }) if fz.abs() < 1e-9
    ));
    let _ = legs;
}

/// Huge but finite rates (issue 18): the momentum rate overflowed to NaN and `multibody_zmp`
/// returned `[nan, nan]`; now a typed error naming the largest input.
#[test]
fn huge_finite_rates_are_a_typed_error_not_nan() {
    let (model, _) = humanoid();
    let mut d = model.create_data();
    let (nq, nv) = (model.nq(), model.nv());
    let q = valid_q(nq);
    let mut v = vec![0.0; nv];
    let mut a = vec![0.0; nv];
    v[8] = 1.1e263;
    a[8] = 1.1e263;
    for result in [
        multibody_zmp(&model, &mut d, &q, &v, &a).map(|z| z.point.x),
        centroidal_momentum_rate(&model, &mut d, &q, &v, &a).map(|c| c.rate.linear.x),
    ] {
        match result {
            Err(MultibodyError::Overflow {
                name, index, value, ..
            }) => {
                assert_eq!((name, value), ("v", 1.1e263));
                assert_eq!(index, 8);
            }
            other => panic!("expected an overflow error, got {other:?}"),
        }
    }
    let v = vec![1e200; nv];
    let a = vec![0.0; nv];
    let err = multibody_zmp(&model, &mut d, &q, &v, &a).expect_err("overflow");
    assert!(
        matches!(err, MultibodyError::Overflow { name: "v", .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("1e200"), "{err}");
    let err = forward_kinematics_motion(&model, &mut d, &q, &v, &a).expect_err("overflow");
    assert!(
        matches!(err, MultibodyError::Overflow { name: "v", .. }),
        "{err:?}"
    );
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(1e300),
        1 => Just(-1e-300),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Any vectors of any length: a result or a typed error, never a panic.
    #[test]
    fn no_panic_on_arbitrary_states(
        q in prop::collection::vec(any_f64(), 0..60),
        v in prop::collection::vec(any_f64(), 0..60),
        a in prop::collection::vec(any_f64(), 0..60),
        frame in 0usize..200,
    ) {
        let (model, _) = humanoid();
        let mut d = model.create_data();
        let _ = forward_kinematics(&model, &mut d, &q);
        let _ = forward_kinematics_motion(&model, &mut d, &q, &v, &a);
        let _ = frame_placements(&model, &mut d, &q);
        let _ = frame_placement(&model, &mut d, &q, frame);
        let _ = center_of_mass(&model, &mut d, &q, &v, &a);
        let _ = centroidal_momentum(&model, &mut d, &q, &v);
        let _ = centroidal_momentum_rate(&model, &mut d, &q, &v, &a);
        let _ = multibody_zmp(&model, &mut d, &q, &v, &a);
    }

    /// Right-sized states with hostile entries, including huge values: typed errors or
    /// finite results.
    #[test]
    fn right_sized_hostile_states(
        seed in prop::collection::vec(any_f64(), 60),
    ) {
        let (model, _) = humanoid();
        let mut d = model.create_data();
        let (nq, nv) = (model.nq(), model.nv());
        let q = &seed[..nq];
        let v = &seed[..nv];
        let a = &seed[seed.len() - nv..];
        // An accepted state has a finite ZMP of a positive vertical force, and the point is
        // the one of the moment equation (`x = -M_y / f_z`, `y = M_x / f_z`) to round-off.
        if let Ok(z) = multibody_zmp(&model, &mut d, q, v, a) {
            prop_assert!(z.point.x.is_finite() && z.point.y.is_finite(), "{z:?}");
            prop_assert!(z.force.z > 0.0, "{z:?}");
            prop_assert!(z.point.z == 0.0);
            let scale = 1e-12 * (1.0 + z.point.x.abs() + z.point.y.abs());
            prop_assert!((z.point.x + z.moment.y / z.force.z).abs() <= scale, "{z:?}");
            prop_assert!((z.point.y - z.moment.x / z.force.z).abs() <= scale, "{z:?}");
        }
    }

    /// Arbitrary IK targets and seeds: a solution (which then reproduces the target) or a
    /// typed error.
    #[test]
    fn ik_no_panic(
        x in any_f64(), y in any_f64(), z in any_f64(),
        qx in any_f64(), qy in any_f64(), qz in any_f64(), qw in any_f64(),
        s in prop::array::uniform6(any_f64()),
    ) {
        let (model, legs) = humanoid();
        let chain = LegChain::new(&model, Side::Right, legs.right, legs.right_sole)
            .expect("leg");
        let rot = Quat::new_unchecked(Quaternion::new(qw, qx, qy, qz));
        let target = Iso3::from_parts(Translation3::new(x * 0.1, y * 0.1, z * 0.1), rot);
        let _ = chain.solve(&model, &Iso3::identity(), &target, &s);
        let unit = Quat::from_quaternion(Quaternion::new(qw.clamp(-1.0, 1.0) + 1.5, 0.1, 0.2, 0.3));
        let target = Iso3::from_parts(Translation3::new(x * 0.05, y * 0.05, -0.6 + z * 0.03), unit);
        let seed = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];
        if let Ok(sol) = chain.solve(&model, &Iso3::identity(), &target, &seed) {
            let reached = chain.base_from_sole(&sol);
            let want: gait_core::multibody::Pose3 = nalgebra::convert(target);
            prop_assert!((reached.translation.vector - want.translation.vector).norm() < 1e-10);
        }
    }
}
