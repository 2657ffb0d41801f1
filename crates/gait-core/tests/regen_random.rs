//! 200 random connection times with random commands: every result is continuous at its
//! connection and equal to the old pattern before it, or a typed error that says why. No
//! panic. A 6-step walk with the default filter (five passes) keeps the test short (~2 s).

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
    let mut g = generator(GeneratorConfig::default());
    let old = g
        .generate(&WalkCommand::uniform(6, 0.15, 0.19, 0.082))
        .expect("base walk");
    let duration = old.t[old.len() - 1];
    let mut rng = rand::rngs::StdRng::seed_from_u64(6);
    let mut pattern = g.new_pattern();
    let mut outcomes: BTreeMap<String, usize> = BTreeMap::new();
    let mut worst_jump: f64 = 0.0;
    let mut zmp_errors = Vec::new();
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
                StepCommand::new(length, width, apex_velocity).with_apex_offset(apex_offset)
            })
            .collect();
        if !forward {
            // Turn around in the first step: the CoM arrives forward and leaves backward.
            steps[0].apex_velocity = 0.0;
            steps[0].apex_offset = -rng.random_range(0.005..0.04);
        }
        // The swing side from the connection when there is one (else any: it must fail).
        let first_swing = match g.connection_point(&old, at) {
            Ok(cp) if rng.random_bool(0.95) => cp.swing,
            Ok(cp) => cp.swing.other(),
            Err(_) => gait_core::stage1::Side::Right,
        };
        let command = WalkCommand { first_swing, steps };
        match g.regenerate_into(&old, at, &command, &mut pattern) {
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
    assert!(
        outcomes.get("ok").copied().unwrap_or(0) >= 20,
        "{outcomes:?}"
    );
}
