//! Issue 18's property test of stage 1 and the scenario loader: random commands and scenario
//! files, with hostile values (NaN, infinities, huge, zero, negative) among plausible ones,
//! end in a typed error or in a plan whose arrays are finite and physically sane: every
//! sample finite, the feet never below the ground and a foot on the ground at rest, the ZMP
//! reference inside the support hull. Seeded; the counts of cases and outcome classes are
//! printed (`--nocapture`).

#[path = "stage1_support.rs"]
mod support;

use gait_core::scenario::Scenario;
use gait_core::stage1::{Phase, PlanError, Planner, Side, Stage1Config, StepCommand, WalkCommand};
use gait_core::Error;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::collections::BTreeMap;
use std::sync::Mutex;

/// Plausible values mostly, hostile ones often.
fn value(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => lo..hi,
        1 => Just(0.0),
        1 => Just(f64::NAN),
        1 => prop_oneof![Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        1 => prop_oneof![Just(1e300), Just(-1e300), Just(1e6), Just(-1.0), Just(1e-300)],
    ]
}

fn step() -> impl Strategy<Value = StepCommand> {
    (
        value(0.0, 0.3),
        value(0.14, 0.3),
        value(-0.15, 0.3),
        value(-0.03, 0.03),
        proptest::option::weighted(0.2, value(-0.05, 0.05)),
    )
        .prop_map(|(length, width, v, offset, target)| {
            StepCommand::new(length, width, v)
                .with_apex_offset(offset)
                .with_lateral_target(target)
        })
}

/// A feasible-looking step: one direction of travel, small offsets, lateral targets near the
/// walking line (many of these are still refused: short steps with large speed changes).
fn plausible_step(dir: f64) -> impl Strategy<Value = StepCommand> {
    (
        0.05..0.25f64,
        0.16..0.24f64,
        0.03..0.2f64,
        -0.02..0.02f64,
        proptest::option::weighted(0.3, -0.03..0.03f64),
    )
        .prop_map(move |(length, width, v, offset, target)| {
            StepCommand::new(length, width, dir * v)
                .with_apex_offset(offset)
                .with_lateral_target(target)
        })
}

fn command() -> impl Strategy<Value = WalkCommand> {
    let hostile = proptest::collection::vec(step(), 0..8);
    let plausible = prop_oneof![Just(1.0), Just(-1.0)]
        .prop_flat_map(|dir| proptest::collection::vec(plausible_step(dir), 1..8))
        .prop_map(|mut steps| {
            // The first two steps' lateral targets cannot be honoured (see `lateral.rs`).
            for s in steps.iter_mut().take(2) {
                s.lateral_target = None;
            }
            steps
        });
    (prop_oneof![hostile, plausible], any::<bool>()).prop_map(|(steps, left)| WalkCommand {
        first_swing: if left { Side::Left } else { Side::Right },
        steps,
    })
}

/// Tolerance of the sanity checks (m): round-off of positions of order 1 m.
const TOL: f64 = 1e-9;

/// Checks a plan: finite, feet above the ground and at rest on it, ZMP in the support hull.
fn check_plan(cfg: &Stage1Config, plan: &gait_core::stage1::Stage1Plan) -> Result<(), String> {
    let vectors = [
        &plan.com,
        &plan.com_vel,
        &plan.com_acc,
        &plan.left_foot,
        &plan.left_foot_vel,
        &plan.left_foot_acc,
        &plan.right_foot,
        &plan.right_foot_vel,
        &plan.right_foot_acc,
    ];
    for v in vectors {
        if v.len() != plan.len() || !v.iter().all(|x| x.iter().all(|c| c.is_finite())) {
            return Err("a non-finite or missing sample".into());
        }
    }
    if !plan
        .zmp_ref
        .iter()
        .all(|z| z[0].is_finite() && z[1].is_finite())
    {
        return Err("a non-finite ZMP".into());
    }
    for i in 0..plan.len() {
        let (l, r) = (plan.left_foot[i], plan.right_foot[i]);
        if l.z < -TOL || r.z < -TOL {
            return Err(format!("a foot below the ground at sample {i}"));
        }
        let down = |p: &gait_core::math::Vec3, v: &gait_core::math::Vec3| {
            p.z.abs() <= TOL && v.norm() <= TOL
        };
        let ok = match plan.phase[i] {
            Phase::LeftSupport => down(&l, &plan.left_foot_vel[i]),
            Phase::RightSupport => down(&r, &plan.right_foot_vel[i]),
            Phase::DoubleSupport => {
                down(&l, &plan.left_foot_vel[i]) && down(&r, &plan.right_foot_vel[i])
            }
        };
        if !ok {
            return Err(format!(
                "a support foot off the ground or moving at sample {i}"
            ));
        }
    }
    let (m, i) = support::zmp_margin(cfg, plan);
    if m.is_nan() || m <= -TOL {
        return Err(format!(
            "the ZMP {m} m outside the support hull at sample {i}"
        ));
    }
    Ok(())
}

/// The class of a plan error (its variant).
fn class(e: &PlanError) -> String {
    let d = format!("{e:?}");
    d.split([' ', '{', '(']).next().unwrap_or("").to_string()
}

fn runner(cases: u32, seed: u8) -> TestRunner {
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

fn print_counts(what: &str, counts: &BTreeMap<String, usize>) {
    let total: usize = counts.values().sum();
    println!("{what}: {total} cases");
    for (k, n) in counts {
        println!("  {k}: {n}");
    }
}

#[test]
fn random_commands_give_a_typed_error_or_a_sane_plan() {
    let cfg = Stage1Config::default();
    let planner = Planner::new(cfg).expect("config");
    let counts = Mutex::new(BTreeMap::<String, usize>::new());
    runner(10_000, 18)
        .run(&command(), |cmd| {
            let outcome = match planner.plan(&cmd) {
                Ok(plan) => {
                    check_plan(&cfg, &plan).map_err(TestCaseError::fail)?;
                    "plan".to_string()
                }
                Err(e) => {
                    prop_assert!(!e.to_string().is_empty());
                    format!("error {}", class(&e))
                }
            };
            *counts.lock().unwrap().entry(outcome).or_default() += 1;
            Ok(())
        })
        .unwrap();
    let counts = counts.into_inner().unwrap();
    print_counts("planner", &counts);
    assert!(
        counts.get("plan").copied().unwrap_or(0) >= 2000,
        "{counts:?}"
    );
}

/// A scenario value: a number as TOML writes it, hostile ones included.
fn toml_number(lo: f64, hi: f64) -> impl Strategy<Value = String> {
    prop_oneof![
        6 => (lo..hi).prop_map(|x| format!("{x}")),
        1 => prop_oneof![Just("nan"), Just("inf"), Just("-inf"), Just("0"), Just("-1.0"), Just("1e300")]
            .prop_map(String::from),
    ]
}

fn walk_table() -> impl Strategy<Value = String> {
    let count = prop_oneof![
        4 => (0i64..6).prop_map(|n| n.to_string()),
        1 => prop_oneof![
            Just("1000000000"),
            Just("4611686018427387904"),
            Just("-1"),
            Just("10001"),
            Just("2.5"),
        ]
        .prop_map(String::from),
    ];
    (
        count,
        toml_number(0.0, 0.3),
        toml_number(0.14, 0.3),
        toml_number(-0.15, 0.3),
        proptest::option::weighted(0.2, toml_number(-0.03, 0.03)),
    )
        .prop_map(|(n, length, width, v, offset)| {
            let offset = offset.map_or(String::new(), |o| format!(", apex_offset = {o}"));
            format!("{{ steps = {n}, length = {length}, width = {width}, apex_velocity = {v}{offset} }}")
        })
}

fn scenario_text() -> impl Strategy<Value = String> {
    let label = prop_oneof![Just("a"), Just("b"), Just("base")];
    let connection = prop_oneof![
        toml_number(0.0, 20.0).prop_map(|t| format!("{{ at = {t} }}")),
        ((0usize..20), toml_number(0.0, 0.3)).prop_map(|(s, t)| {
            format!("{{ before_touchdown = {{ step = {s}, seconds = {t} }} }}")
        }),
    ];
    let regen = (label, connection, walk_table()).prop_map(|(l, c, w)| {
        format!("[[regenerate]]\nlabel = \"{l}\"\nconnection = {c}\nwalk = {w}\n")
    });
    (walk_table(), proptest::collection::vec(regen, 0..3))
        .prop_map(|(w, r)| format!("name = \"fuzz\"\nwalk = {w}\n{}", r.join("")))
}

#[test]
fn random_scenario_files_give_a_typed_error_or_valid_commands() {
    let cfg = Stage1Config::default();
    let planner = Planner::new(cfg).expect("config");
    let counts = Mutex::new(BTreeMap::<String, usize>::new());
    runner(5_000, 21)
        .run(&scenario_text(), |text| {
            let outcome = match Scenario::from_toml_str(&text) {
                Err(Error::Scenario(e)) => {
                    let d = format!("{e:?}");
                    format!(
                        "scenario error {}",
                        d.split([' ', '{', '(']).next().unwrap_or("")
                    )
                }
                Err(e) => return Err(TestCaseError::fail(format!("not a scenario error: {e}"))),
                Ok(s) => {
                    // Valid: every command is within the limits and plans or is refused.
                    let base = s
                        .base_command()
                        .map_err(|e| TestCaseError::fail(e.to_string()))?;
                    prop_assert!(base.validate().is_ok());
                    for i in 0..s.regenerate.len() {
                        let c = s
                            .regeneration_command(i)
                            .map_err(|e| TestCaseError::fail(e.to_string()))?;
                        prop_assert!(c.validate().is_ok());
                    }
                    match planner.plan(&base) {
                        Ok(plan) => {
                            check_plan(&cfg, &plan).map_err(TestCaseError::fail)?;
                            "valid, base plans".to_string()
                        }
                        Err(e) => format!("valid, base refused: {}", class(&e)),
                    }
                }
            };
            *counts.lock().unwrap().entry(outcome).or_default() += 1;
            Ok(())
        })
        .unwrap();
    let counts = counts.into_inner().unwrap();
    print_counts("scenario loader", &counts);
    assert!(
        counts.get("valid, base plans").copied().unwrap_or(0) >= 200,
        "{counts:?}"
    );
}
