//! Leg inverse kinematics: round trip on random reachable poses, typed errors otherwise.

mod common;

use common::{humanoid, random_quat, rng};
use gait_core::math::{Iso3, Vec3};
use gait_core::multibody::{frame_placement, IkError, LegChain, Pose3, Side};
use nalgebra::Translation3;
use rand::RngExt;

fn pose_error(a: &Pose3, b: &Pose3) -> f64 {
    let dp = (a.translation.vector - b.translation.vector).norm();
    // Not `Rotation3::angle` (an acos, which turns 1e-16 of round-off into 1e-8 rad).
    let dr = (a.rotation.matrix() - b.rotation.matrix()).norm();
    dp.max(dr)
}

/// Random joint angles within the limits, `margin` (rad) inside them (at least 1e-6 rad so
/// round-off at a limit cannot reject the reference solution).
fn random_leg(
    model: &gait_core::multibody::Model,
    joints: &[usize; 6],
    margin: f64,
    rng: &mut common::Rng,
) -> [f64; 6] {
    std::array::from_fn(|k| {
        let lim = &model.limits[joints[k]];
        rng.random_range(lim.lower + margin..lim.upper - margin)
    })
}

#[test]
fn ik_round_trip_on_random_reachable_poses() {
    let (model, legs) = humanoid();
    let mut data = model.create_data();
    let mut rng = rng(11);
    let chains = [
        (
            LegChain::new(&model, Side::Left, legs.left, legs.left_sole).expect("left"),
            legs.left,
            legs.left_sole,
        ),
        (
            LegChain::new(&model, Side::Right, legs.right, legs.right_sole).expect("right"),
            legs.right,
            legs.right_sole,
        ),
    ];
    let mut worst = 0.0f64;
    for (chain, joints, sole) in &chains {
        assert!(chain.is_analytic());
        for _ in 0..2000 {
            let (mut q, _, _) = common::random_state(&model, &mut rng);
            let truth = random_leg(&model, joints, 1e-6, &mut rng);
            for k in 0..6 {
                q[7 + joints[k]] = truth[k];
            }
            let target = frame_placement(&model, &mut data, &q, *sole).expect("fk");
            let base: Pose3 = data.world_from_body(1).copied().expect("base");
            let base_iso: Iso3 = nalgebra::convert(base);
            let target_iso: Iso3 = nalgebra::convert(target);
            // Seed: the nominal bent-knee posture.
            let seed = [0.0, 0.0, -0.4, 0.8, -0.4, 0.0];
            let sol = chain
                .solve(&model, &base_iso, &target_iso, &seed)
                .expect("reachable");
            for k in 0..6 {
                q[7 + joints[k]] = sol[k];
                let lim = &model.limits[joints[k]];
                assert!(sol[k] >= lim.lower && sol[k] <= lim.upper);
            }
            let reached = frame_placement(&model, &mut data, &q, *sole).expect("fk");
            let err = pose_error(&reached, &target);
            worst = worst.max(err);
            assert!(err < 1e-10, "round trip error {err}");
            // Seeded with the truth, the same branch comes back.
            let again = chain
                .solve(&model, &base_iso, &target_iso, &truth)
                .expect("reachable");
            for k in 0..6 {
                assert!((again[k] - truth[k]).abs() < 1e-8, "{again:?} vs {truth:?}");
            }
        }
    }
    eprintln!("worst IK round-trip error: {worst:e}");
}

#[test]
fn unreachable_target_is_a_typed_error() {
    let (model, legs) = humanoid();
    let chain = LegChain::new(&model, Side::Left, legs.left, legs.left_sole).expect("left");
    let base = Iso3::identity();
    // Straight leg: hip at z = -0.27, knee 0.38, shin 0.325 (plus a 1 cm knee offset) below.
    let far = Iso3::from_parts(Translation3::new(0.0, 0.085, -2.0), Default::default());
    match chain.solve(&model, &base, &far, &[0.0; 6]) {
        Err(IkError::Unreachable {
            leg: Side::Left,
            distance,
        }) => {
            assert!(distance > 0.9 && distance < 1.1, "distance {distance}")
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    // A foot turned in by 1 rad: the hip yaw (limit 0.6) cannot follow on any branch.
    let q = [1.0, 0.0, -0.4, 0.8, -0.4, 0.0];
    let target: Iso3 = nalgebra::convert(chain.base_from_sole(&q));
    match chain.solve(&model, &base, &target, &[0.0; 6]) {
        Err(
            e @ IkError::JointLimit {
                leg,
                joint,
                name,
                value,
                lower,
                upper,
            },
        ) => {
            assert_eq!(leg, Side::Left);
            assert!(value < lower || value > upper);
            assert!(legs.left.contains(&joint));
            // Named by its URDF name, not its index (issue 18).
            assert_eq!(name.as_str(), model.joint_names[joint]);
            let message = e.to_string();
            assert!(
                message.contains(&format!("joint '{}'", model.joint_names[joint])),
                "{message}"
            );
            assert!(!message.contains(&format!("joint {joint} ")), "{message}");
        }
        other => panic!("expected JointLimit, got {other:?}"),
    }
    // Non-finite input.
    let nan = Iso3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), Default::default());
    assert!(matches!(
        chain.solve(&model, &base, &nan, &[0.0; 6]),
        Err(IkError::NotFinite { .. })
    ));
    assert!(matches!(
        chain.solve(&model, &base, &far, &[f64::INFINITY; 6]),
        Err(IkError::NotFinite { .. })
    ));
}

#[test]
fn invalid_chains_are_refused() {
    let (model, legs) = humanoid();
    let mut swapped = legs.left;
    swapped.swap(1, 2);
    assert!(matches!(
        LegChain::new(&model, Side::Left, swapped, legs.left_sole),
        Err(IkError::InvalidChain { .. })
    ));
    assert!(matches!(
        LegChain::new(&model, Side::Left, legs.left, legs.right_sole),
        Err(IkError::InvalidChain { .. })
    ));
    assert!(LegChain::new(&model, Side::Left, [999; 6], legs.left_sole).is_err());
    assert!(LegChain::new(&model, Side::Left, legs.left, 9999).is_err());
}

/// A leg whose hip axes do not meet: the damped Newton solver takes over.
#[test]
fn newton_solves_non_spherical_legs() {
    let (mut model, legs) = humanoid();
    // Move the hip roll joint 3 cm off the yaw axis.
    let body = legs.left[1] + 2;
    model.parent_from_joint[body] =
        Iso3::from_parts(Translation3::new(0.03, 0.0, -0.02), Default::default());
    let chain = LegChain::new(&model, Side::Left, legs.left, legs.left_sole).expect("left");
    assert!(!chain.is_analytic());
    let mut rng = rng(5);
    for _ in 0..300 {
        let truth = random_leg(&model, &legs.left, 0.1, &mut rng);
        let quat = random_quat(&mut rng);
        let base = Iso3::from_parts(Translation3::new(0.1, -0.2, 0.9), quat);
        let target_in_base = chain.base_from_sole(&truth);
        let target: Iso3 = base * nalgebra::convert::<_, Iso3>(target_in_base);
        // Seed near the truth (Newton is local), truth 0.1 rad inside the limits.
        let seed: [f64; 6] = std::array::from_fn(|k| truth[k] + rng.random_range(-0.05..0.05));
        let sol = chain
            .solve(&model, &base, &target, &seed)
            .expect("converges");
        let reached = chain.base_from_sole(&sol);
        assert!(pose_error(&reached, &target_in_base) < 1e-10);
    }
    let _ = Vec3::zeros();
}
