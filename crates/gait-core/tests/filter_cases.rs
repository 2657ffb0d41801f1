//! Issue 16's specific cases: each converged, repaired or refused with a message, never a
//! returned divergence. A returned pass is never worse than an exact pass before it.

mod regen_support;

use std::path::Path;

use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::robot::Robot;
use gait_core::stage1::{PlanError, Side, StepCommand, WalkCommand};
use gait_core::Error;

fn gaitbot() -> Robot {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/gaitbot.toml");
    Robot::load(dir).expect("bundled model loads")
}

/// The returned pass is the smallest largest error over the passes a walk from rest may
/// return (every pass, pass 0 included, without a spacing), and `converged` is its test.
fn assert_best_returned(p: &Pattern, tolerance: f64) {
    let r = p.returned_stats();
    for (k, s) in p.passes.iter().enumerate() {
        assert!(
            s.max_error.is_nan() || r.max_error <= s.max_error,
            "returned pass {} ({} m) worse than pass {k} ({} m)",
            p.returned_pass,
            r.max_error,
            s.max_error
        );
    }
    assert_eq!(p.converged, r.max_error <= tolerance);
}

/// A rest shorter than the preview horizon is raised to it: the pattern is the default
/// one, sample for sample (before, at rest_time = 0 every pass was worse than the one
/// before: 0.096, 0.095, 2.90, 3.78, 4.27, 4.61 m; at 0.5 s the last pass left 26.8 mm).
#[test]
fn a_short_rest_is_raised_to_the_preview_horizon() {
    let robot = gaitbot();
    let command = WalkCommand::uniform(4, 0.15, 0.19, 0.082).into();
    let default = Generator::new(&robot, GeneratorConfig::default())
        .expect("generator")
        .generate(&command)
        .expect("regular walk");
    for rest_time in [0.0, 0.5, 1.0] {
        let config = GeneratorConfig {
            rest_time,
            ..GeneratorConfig::default()
        };
        assert_eq!(config.planned_rest_time(), config.filter.horizon);
        let p = Generator::new(&robot, config)
            .expect("generator")
            .generate(&command)
            .expect("a short rest is repaired");
        assert_eq!(p.len(), default.len(), "rest_time = {rest_time}");
        assert_eq!(p.q, default.q, "rest_time = {rest_time}");
        assert_eq!(p.passes, default.passes);
        assert!(p.converged, "{:?}", p.passes);
        assert_best_returned(&p, 1e-3);
    }
    // A longer rest is kept as asked.
    let long = GeneratorConfig {
        rest_time: 2.0,
        ..GeneratorConfig::default()
    };
    assert_eq!(long.planned_rest_time(), 2.0);
}

/// The short walk (one backward step of 0.015 m, written `length = -0.015` since
/// turning made lengths signed; width 0.215 m, apex velocity -0.063 m/s) was planned with a
/// 0.135 s swing, joint accelerations up to 580 rad/s^2, and its passes
/// diverged (0.66, 2.04, 2.18, 0.28, 0.26, 0.21 m). Now refused, naming the step, the
/// swing and the shortest swing the limits admit.
#[test]
fn a_swing_too_short_for_the_foot_is_refused_with_its_numbers() {
    let robot = gaitbot();
    let g = Generator::new(&robot, GeneratorConfig::default()).expect("generator");
    let command = WalkCommand {
        first_swing: Side::Right,
        steps: vec![StepCommand::new(-0.015, 0.215, -0.063)],
    };
    let err = g.generate(&command.into()).expect_err("refused");
    match err {
        Error::Plan(PlanError::SwingTooShort {
            swing, min_swing, ..
        }) => {
            assert!(swing < min_swing, "{swing} {min_swing}");
            let msg = err.to_string();
            assert!(msg.contains("step ") && msg.contains("at least"), "{msg}");
            eprintln!("{msg}");
        }
        other => panic!("expected SwingTooShort, got {other:?}"),
    }
}

/// With one filter pass, pass 1 is sometimes worse than the unfiltered pattern (0.34 m to
/// 0.66 m were returned before); now the better of the two is returned, and says so.
#[test]
fn one_pass_never_returns_worse_than_unfiltered() {
    let robot = gaitbot();
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = 1;
    let g = Generator::new(&robot, config).expect("generator");
    let (mut unfiltered, mut total) = (0, 0);
    for (l, w, v) in [
        (0.15, 0.19, 0.082),
        (-0.04, 0.17, -0.1),
        (0.03, 0.16, 0.1),
        (0.05, 0.21, 0.125),
        (0.2, 0.16, 0.03),
    ] {
        let Ok(p) = g.generate(&WalkCommand::uniform(6, l, w, v).into()) else {
            continue;
        };
        total += 1;
        assert_best_returned(&p, 1e-3);
        if p.returned_pass == 0 {
            unfiltered += 1;
            // The pattern is the unfiltered one: its multibody ZMP is pass 0's.
            assert_eq!(p.zmp_multibody, p.zmp_of_pass(0));
        }
    }
    eprintln!("{unfiltered} of {total} walks return the unfiltered pattern with one pass");
    assert!(total >= 4);
}

/// A regeneration from a pattern that returned an earlier pass than its last continues that
/// pass: it is continuous at the join (its samples before it are the old pattern's).
#[test]
fn a_pattern_returning_an_earlier_pass_regenerates_continuously() {
    let robot = gaitbot();
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = 12;
    config.filter.tolerance = 1e-5;
    let g = Generator::new(&robot, config).expect("generator");
    let old = g
        .generate(&WalkCommand::uniform(6, 0.15, 0.19, 0.082).into())
        .expect("walk");
    assert!(
        old.returned_pass + 1 < old.passes.len(),
        "the passes stall before 12 at 1e-5: {:?}",
        old.passes
    );
    assert_best_returned(&old, 1e-5);
    let at = gait_core::regen::Connection::BeforeTouchdown {
        step: 3,
        seconds: 0.2,
    };
    let cp = g.connection_point(&old, at).expect("connection");
    let command = WalkCommand {
        first_swing: cp.swing,
        steps: vec![StepCommand::new(0.12, 0.19, 0.07); 2],
    };
    let new = g
        .regenerate(&old, at, &command.into())
        .expect("regenerated");
    let k = new.connection.expect("joined").sample;
    assert!(new.returned_pass >= old.returned_pass);
    regen_support::assert_prefix_identical(&old, &new, k);
    regen_support::assert_continuous(&old, &new, k);
}
