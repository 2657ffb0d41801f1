//! 200 random connection times with random commands: every result is continuous at its
//! connection and equal to the old pattern before it, or a typed error that says why. No
//! panic. A 6-step walk with the default filter (five passes) keeps the test short (~2 s).
//!
//! What is asserted beyond that: a connection the old pattern cannot take (before the
//! start, after the end, in a double support, a step it does not have) is refused with
//! exactly the error `connection_point` gives, and a command that swings the wrong foot with
//! `SwingSide`; of the rest (a feasible connection, a random command), at least a quarter
//! succeed; and the final-pass ZMP error over the regenerated parts has the median and
//! worst case that `regen`'s documentation states (1.9 mm and 6.9 mm), true to their printed
//! digit.

mod regen_support;

use gait_core::generator::GeneratorConfig;
use gait_core::regen::{Connection, RegenError};
use gait_core::stage1::{StepCommand, WalkCommand};
use gait_core::Error;
use rand::{RngExt, SeedableRng};
use regen_support::*;
use std::collections::BTreeMap;

#[test]
fn regen_random_connections_are_continuous_or_refused_with_a_reason() {
    let g = generator(GeneratorConfig::default());
    let mut ws = g.new_workspace();
    let old = g
        .generate(&WalkCommand::uniform(6, 0.15, 0.19, 0.082).into())
        .expect("base walk");
    let duration = old.t()[old.len() - 1];
    let mut rng = rand::rngs::StdRng::seed_from_u64(6);
    let mut pattern = g.new_pattern();
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let mut worst_jump: f64 = 0.0;
    let mut zmp_errors = Vec::new();
    let mut feasible = 0;
    for case in 0..200 {
        // Mostly inside the walk, some before the start and after the end.
        let t = rng.random_range(-0.5..duration + 0.5);
        let at = if rng.random_bool(0.5) {
            Connection::At(t)
        } else {
            Connection::BeforeTouchdown {
                step: rng.random_range(0..10),
                seconds: rng.random_range(0.0..0.6),
            }
        };
        let n = rng.random_range(1..4);
        let forward = rng.random_bool(0.85);
        let mut steps: Vec<StepCommand> = (0..n)
            .map(|_| {
                let length = rng.random_range(0.05..0.25);
                let apex_velocity = rng.random_range(0.03..0.15) * if forward { 1.0 } else { -1.0 };
                let apex_offset = rng.random_range(-0.02..0.02);
                let width = rng.random_range(0.16..0.24);
                // A signed length: backward steps are negative.
                let length = if forward { length } else { -length };
                StepCommand::new(length, width, apex_velocity).with_apex_offset(apex_offset)
            })
            .collect();
        if !forward {
            // Turn around in the first step: the CoM arrives forward and leaves backward.
            steps[0].apex_velocity = 0.0;
            steps[0].apex_offset = -rng.random_range(0.005..0.04);
            steps[0].length = steps[0].length.abs();
        }
        // The swing side from the connection when there is one (else any: it must fail).
        let connection = g.connection_point(&old, at);
        let first_swing = match connection {
            Ok(cp) if rng.random_bool(0.95) => cp.swing,
            Ok(cp) => cp.swing.other(),
            Err(_) => gait_core::stage1::Side::Right,
        };
        let command = WalkCommand { first_swing, steps }.into();
        let result = g.regenerate_into(&mut ws, &old, at, &command, &mut pattern);
        // Refusals of the connection or the swing side are exactly those.
        match (connection, &result) {
            (Err(c), r) => assert_eq!(r, &Err(Error::Regen(c)), "case {case}"),
            (Ok(cp), r) if cp.swing != first_swing => assert!(
                matches!(r, Err(Error::Regen(RegenError::SwingSide { .. }))),
                "case {case}: {r:?}"
            ),
            (Ok(_), _) => feasible += 1,
        }
        match result {
            Ok(()) => {
                let k = pattern.connection.expect("regenerated").sample;
                assert_prefix_identical(&old, &pattern, k);
                let jumps = assert_continuous(&old, &pattern, k);
                worst_jump = worst_jump.max(jumps.velocity).max(jumps.acceleration);
                assert!(pattern.passes.iter().all(|p| p.max_error.is_finite()));
                if let Some(last) = pattern.passes.last() {
                    zmp_errors.push((last.max_error, last.rms_error));
                }
                *outcomes.entry("ok".into()).or_default() += 1;
            }
            Err(e) => {
                let why = e.to_string();
                assert!(!why.is_empty(), "case {case}: an error without a message");
                let kind = match e {
                    Error::Regen(RegenError::Plan(p)) => format!("plan: {p:?}")
                        .split([' ', '{', '('])
                        .take(2)
                        .collect::<Vec<_>>()
                        .join(" "),
                    Error::Regen(r) => format!("{r:?}")
                        .split([' ', '{', '('])
                        .next()
                        .unwrap_or("")
                        .to_string(),
                    Error::Filter(f) => format!(
                        "filter: {}",
                        f.to_string().split(':').nth(1).unwrap_or("").trim()
                    ),
                    other => panic!("case {case}: unexpected error kind {other:?}"),
                };
                *outcomes.entry(kind).or_default() += 1;
            }
        }
    }
    println!("outcomes of 200 random regenerations: {outcomes:#?}");
    println!("worst jump / tolerance over the successes: {worst_jump:.3}");
    zmp_errors.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let (Some(median), Some(worst)) = (zmp_errors.get(zmp_errors.len() / 2), zmp_errors.last()) {
        println!(
            "final-pass ZMP error (max, rms) over the regenerated parts: median {:.1?} mm, worst {:.1?} mm",
            (1e3 * median.0, 1e3 * median.1),
            (1e3 * worst.0, 1e3 * worst.1)
        );
    }
    // Measured with this seed: 36 of 117 feasible cases succeed (31 %); the others are
    // plans that do not exist from the state (the CoM would cross the foot, the direction
    // reverses), swings too short or abrupt, and legs that cannot reach. A quarter leaves
    // room for a few cases to change with a legitimate change of a planner limit.
    let ok = outcomes.get("ok").copied().unwrap_or(0);
    println!("{ok} of {feasible} regenerations with a feasible connection succeed");
    assert!(
        4 * ok >= feasible && feasible >= 100,
        "{ok} of {feasible}: {outcomes:?}"
    );
    let median = zmp_errors[zmp_errors.len() / 2].0;
    let worst = zmp_errors.last().expect("successes").0;
    assert!(
        median < 1.95e-3 && worst < 6.95e-3,
        "median {median} m, worst {worst} m"
    );
}
