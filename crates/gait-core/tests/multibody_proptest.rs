//! Property test of the multibody API on hostile states (issue 18): random `q, v, a` whose
//! entries mix physical values, huge finite values (up to 1e300), NaN, infinities, subnormals
//! and zeros, sometimes of the wrong length. Every call must return a typed error or a result
//! whose every number is finite (no panic, no silent NaN); the outcome classes are counted and
//! printed (`--nocapture`), and each expected class must occur, so that the strategy reaches
//! every refusal.

mod common;

use std::collections::BTreeMap;

use common::humanoid;
use gait_core::multibody::{
    center_of_mass, centroidal_momentum, centroidal_momentum_rate, forward_kinematics,
    forward_kinematics_motion, frame_placements, multibody_zmp, Model, MultibodyError,
};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// Cases run (about 2 s in a release build).
const CASES: u32 = 3000;

fn entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -3.0..3.0f64,
        2 => (1e100..1e300f64, any::<bool>()).prop_map(|(x, neg)| if neg { -x } else { x }),
        1 => 1e6..1e100f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(5e-324),
        1 => Just(0.0),
    ]
}

/// A vector of `n` entries, mostly physical: each entry hostile with probability about 1/4
/// (so that every class of outcome, clean states included, is reached), sometimes one short.
fn vector(n: usize) -> impl Strategy<Value = Vec<f64>> {
    (
        prop::collection::vec((any::<u8>(), -2.0..2.0f64, entry()), n),
        0u8..40,
    )
        .prop_map(move |(parts, length)| {
            let mut v: Vec<f64> = parts
                .into_iter()
                .map(|(pick, clean, hostile)| if pick < 250 { clean } else { hostile })
                .collect();
            if length == 0 {
                v.pop();
            }
            v
        })
}

/// A configuration: a unit quaternion most of the time (else the vector's own entries).
fn configuration(nq: usize) -> impl Strategy<Value = Vec<f64>> {
    (vector(nq), any::<u8>(), -1.0..1.0f64).prop_map(|(mut q, keep, angle)| {
        if keep > 25 && q.len() >= 7 {
            let half = 0.5 * angle;
            q[3..7].copy_from_slice(&[0.0, half.sin(), 0.0, half.cos()]);
        }
        q
    })
}

/// The outcome class of a call.
fn class<T>(r: &Result<T, MultibodyError>) -> &'static str {
    match r {
        Ok(_) => "ok",
        Err(MultibodyError::Size(_)) => "size",
        Err(MultibodyError::NotFinite { .. }) => "not finite",
        Err(MultibodyError::QuaternionNorm { .. }) => "quaternion norm",
        Err(MultibodyError::NoZmp { .. }) => "no ZMP",
        Err(MultibodyError::Overflow { .. }) => "overflow",
        Err(MultibodyError::FrameIndex { .. }) => "frame index",
        Err(_) => "other error",
    }
}

fn finite<'a>(xs: impl IntoIterator<Item = &'a f64>) -> bool {
    xs.into_iter().all(|x| x.is_finite())
}

/// Runs every algorithm on one state; returns the classes, fails on a non-finite result.
fn check(
    model: &Model,
    data: &mut gait_core::multibody::Data,
    (q, v, a): (&[f64], &[f64], &[f64]),
    counts: &mut BTreeMap<(&'static str, &'static str), usize>,
) -> Result<(), TestCaseError> {
    let mut count = |f: &'static str, c: &'static str| *counts.entry((f, c)).or_default() += 1;
    let r = forward_kinematics(model, data, q);
    if let Ok(p) = &r {
        prop_assert!(p.iter().all(|x| finite(x.translation.vector.iter())));
    }
    count("forward_kinematics", class(&r));
    let r = frame_placements(model, data, q);
    if let Ok(p) = &r {
        prop_assert!(p.iter().all(|x| finite(x.translation.vector.iter())));
    }
    count("frame_placements", class(&r));
    let r = forward_kinematics_motion(model, data, q, v, a);
    if let Ok(m) = &r {
        prop_assert!(m
            .velocity
            .iter()
            .chain(m.acceleration)
            .all(|x| finite(x.linear.iter().chain(x.angular.iter()))));
    }
    count("forward_kinematics_motion", class(&r));
    let r = center_of_mass(model, data, q, v, a);
    if let Ok(c) = &r {
        prop_assert!(finite(
            c.position
                .iter()
                .chain(c.velocity.iter())
                .chain(c.acceleration.iter())
        ));
    }
    count("center_of_mass", class(&r));
    let r = centroidal_momentum(model, data, q, v);
    if let Ok(h) = &r {
        prop_assert!(finite(h.linear.iter().chain(h.angular.iter())));
    }
    count("centroidal_momentum", class(&r));
    let r = centroidal_momentum_rate(model, data, q, v, a);
    if let Ok(c) = &r {
        prop_assert!(finite(c.rate.linear.iter().chain(c.rate.angular.iter())));
    }
    count("centroidal_momentum_rate", class(&r));
    let r = multibody_zmp(model, data, q, v, a);
    if let Ok(z) = &r {
        prop_assert!(finite(
            z.point.iter().chain(z.force.iter()).chain(z.moment.iter())
        ));
        prop_assert!(z.force.z > 0.0);
    }
    count("multibody_zmp", class(&r));
    Ok(())
}

#[test]
fn hostile_states_give_typed_errors_or_finite_results() {
    let (model, _) = humanoid();
    let (nq, nv) = (model.nq(), model.nv());
    // `run` takes a `Fn`: the buffers sit in cells.
    let data = std::cell::RefCell::new(model.create_data());
    let counts = std::cell::RefCell::new(BTreeMap::new());
    // A fixed seed: CI sees the same 3000 states every run (change the seed to explore more).
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: CASES,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[18; 32]),
    );
    let strategy = (configuration(nq), vector(nv), vector(nv));
    let result = runner.run(&strategy, |(q, v, a)| {
        check(
            &model,
            &mut data.borrow_mut(),
            (&q, &v, &a),
            &mut counts.borrow_mut(),
        )
    });
    let counts = counts.into_inner();
    let mut classes: BTreeMap<&str, usize> = BTreeMap::new();
    println!("{CASES} cases, 7 calls each; outcomes per function:");
    for ((f, c), n) in &counts {
        println!("  {f:26} {c:16} {n}");
        *classes.entry(c).or_default() += n;
    }
    println!("totals: {classes:?}");
    result.expect("a non-finite result");
    for expected in [
        "ok",
        "size",
        "not finite",
        "quaternion norm",
        "no ZMP",
        "overflow",
    ] {
        assert!(
            classes.contains_key(expected),
            "no case reached '{expected}'"
        );
    }
}

/// A state a random run found: a joint angle of 4e99 rad and a joint acceleration of 9e299
/// rad/s^2 give finite totals whose moments about the CoM overflow. It must be an
/// [`MultibodyError::Overflow`], not a NaN momentum rate.
#[test]
fn momentum_rate_overflow_about_the_com_is_an_error() {
    let (model, _) = humanoid();
    let mut data = model.create_data();
    let (nq, nv) = (model.nq(), model.nv());
    let mut q = vec![0.0; nq];
    q[6] = 1.0;
    q[nq - 11] = 3.9639704145801505e99;
    let v = vec![0.0; nv];
    let mut a = vec![0.0; nv];
    a[nv - 3] = 9.292362974354836e299;
    let mut counts = BTreeMap::new();
    check(&model, &mut data, (&q, &v, &a), &mut counts).expect("a non-finite result");
    let r = centroidal_momentum_rate(&model, &mut data, &q, &v, &a);
    assert!(matches!(r, Err(MultibodyError::Overflow { .. })), "{r:?}");
}
