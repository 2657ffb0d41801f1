//! Stage 2 end to end: the dynamics filter on the regular walk of the paper (sec. 6.1) on the
//! bundled humanoid and on TALOS, its convergence, the support polygon, and its failures.

mod common;

use std::path::{Path, PathBuf};

use gait_core::command::CommandError;
use gait_core::filter::FilterError;
use gait_core::generator::{Generator, GeneratorConfig, LimitError, Pattern};
use gait_core::multibody::StateError;
use gait_core::robot::{Robot, RobotDescription};
use gait_core::stage1::{Phase, PlanError, WalkCommand};
use gait_core::Error;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gaitbot() -> Robot {
    Robot::load(repo().join("models/gaitbot.toml")).expect("bundled model loads")
}

/// TALOS from example-robot-data (a test dependency, installed by the test command); the test
/// command sets `GAIT_REQUIRE_TALOS` so that a missing package fails instead of skipping.
fn talos() -> Option<Robot> {
    let urdf = common::talos_urdf();
    let Some(urdf) = urdf else {
        assert!(
            std::env::var_os("GAIT_REQUIRE_TALOS").is_none(),
            "TALOS URDF (example-robot-data) not found"
        );
        eprintln!("skipped: example-robot-data's TALOS not installed");
        return None;
    };
    let description = RobotDescription::from_file(repo().join("models/talos.toml")).ok()?;
    Some(Robot::from_urdf(urdf, description).expect("TALOS loads with its description"))
}

/// The regular command of the paper: apex velocity 0.082 m/s, 0.15 m steps, 0.19 m width,
/// 14 steps.
fn regular() -> WalkCommand {
    WalkCommand::uniform(14, 0.15, 0.19, 0.082)
}

fn print_passes(name: &str, pattern: &Pattern) {
    for (k, p) in pattern.passes.iter().enumerate() {
        eprintln!(
            "{name} pass {k}: max {:.3} mm, rms {:.3} mm",
            1e3 * p.max_error,
            1e3 * p.rms_error
        );
    }
}

/// The paper's result (two iterations bring the error below 3 mm) and ours (below 1 mm within
/// five), with the unfiltered error reported beside them. The tolerances are the issue's.
fn check_convergence(name: &str, robot: &Robot) -> Pattern {
    let generator = Generator::new(robot, GeneratorConfig::default()).expect("generator");
    let pattern = generator.generate(&regular().into()).expect("regular walk");
    print_passes(name, &pattern);
    let passes = &pattern.passes;
    assert!(
        passes.len() >= 3,
        "{name}: stopped before pass 2: {passes:?}"
    );
    assert!(
        passes[2].max_error < 3e-3,
        "{name}: pass 2 max error {} m",
        passes[2].max_error
    );
    let best = passes
        .iter()
        .skip(1)
        .take(5)
        .map(|p| p.max_error)
        .fold(f64::INFINITY, f64::min);
    assert!(best < 1e-3, "{name}: best of 5 passes {best} m");
    assert!(pattern.converged);
    // The filter is worth running: the unfiltered pattern is an order of magnitude worse.
    assert!(passes[0].max_error > 10.0 * passes[2].max_error);
    pattern
}

/// Support polygon of sample `k`: the sole (single support) or the hull of both soles (double
/// support). Returns the signed distance of `p` inside it (negative outside).
fn support_margin(pattern: &Pattern, robot: &Robot, k: usize, p: [f64; 2]) -> f64 {
    let feet = &robot.description().feet;
    let (hl, hw) = (0.5 * feet.sole_length, 0.5 * feet.sole_width);
    let rect = |c: &gait_core::math::Vec3| {
        [
            [c.x - hl, c.y - hw],
            [c.x + hl, c.y - hw],
            [c.x + hl, c.y + hw],
            [c.x - hl, c.y + hw],
        ]
    };
    let mut pts: Vec<[f64; 2]> = Vec::new();
    match pattern.phase()[k] {
        Phase::LeftSupport => pts.extend(rect(&pattern.left_foot()[k])),
        Phase::RightSupport => pts.extend(rect(&pattern.right_foot()[k])),
        Phase::DoubleSupport => {
            pts.extend(rect(&pattern.left_foot()[k]));
            pts.extend(rect(&pattern.right_foot()[k]));
        }
    }
    hull_margin(&pts, p)
}

/// Signed distance of `p` inside the convex hull of `pts` (negative outside): the minimum
/// over the hull's edges of the distance to the edge line, counter-clockwise.
fn hull_margin(pts: &[[f64; 2]], p: [f64; 2]) -> f64 {
    let mut s: Vec<[f64; 2]> = pts.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(s.iter())
        } else {
            Box::new(s.iter().rev())
        };
        for &q in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0
            {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    let mut margin = f64::INFINITY;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        margin = margin.min(cross(a, b, p) / len);
    }
    margin
}

#[test]
fn regular_walk_converges_on_gaitbot() {
    let robot = gaitbot();
    let pattern = check_convergence("gaitbot", &robot);
    // The multibody ZMP of the final pattern stays inside the support polygon everywhere.
    let worst = (0..pattern.len())
        .map(|k| support_margin(&pattern, &robot, k, pattern.zmp_multibody[k]))
        .fold(f64::INFINITY, f64::min);
    eprintln!("gaitbot: smallest support margin {:.2} mm", 1e3 * worst);
    assert!(
        worst > 0.0,
        "multibody ZMP leaves the support polygon by {worst} m"
    );
}

/// Without pass 0 (`evaluate_unfiltered = false`, the real-time setting): pass 1 does not
/// depend on pass 0, so it is the same bit for bit; pass 2 divides by the calibrated response
/// gain instead of the one measured between passes 0 and 1, and must still meet the paper's
/// 3 mm after two iterations. Pass 0 is reported as not computed (NaN), not as a number.
#[test]
fn skipping_pass_0_keeps_pass_1_and_the_two_pass_result() {
    let robot = gaitbot();
    let two = |evaluate_unfiltered| {
        let mut config = GeneratorConfig::default();
        config.filter.max_passes = 2;
        config.filter.evaluate_unfiltered = evaluate_unfiltered;
        let generator = Generator::new(&robot, config).expect("generator");
        generator.generate(&regular().into()).expect("regular walk")
    };
    let (with, without) = (two(true), two(false));
    print_passes("with pass 0", &with);
    print_passes("without pass 0", &without);
    assert!(without.passes[0].max_error.is_nan() && without.passes[0].rms_error.is_nan());
    assert!(without.zmp_of_pass(0).iter().flatten().all(|x| x.is_nan()));
    assert_eq!(with.passes[1], without.passes[1]);
    assert_eq!(with.zmp_of_pass(1), without.zmp_of_pass(1));
    assert!(
        without.passes[2].max_error < 3e-3,
        "{:?}",
        without.passes[2]
    );
    // The final states are those of pass 2 in both (on_state's last call per sample).
    assert_eq!(without.zmp_multibody, without.zmp_of_pass(2));
}

/// Pass 1 evaluated every 30 ms (`intermediate_spacing`, three samples at 10 ms), in the real-time
/// setting: between evaluations the multibody ZMP is the response model's plus the held
/// discrepancy, and pass 2 corrects the interpolated one. The final pass is still evaluated
/// at every sample, so its reported error is exact; it may grow by what the interpolation
/// misses. Measured: 2.636 -> 2.701 mm; the bound 0.15 mm is a little over twice that, and
/// the paper's 3 mm must still hold.
#[test]
fn a_thinned_pass_1_moves_the_final_error_by_less_than_0_15_mm() {
    let robot = gaitbot();
    let run = |spacing| {
        let mut config = GeneratorConfig::default();
        config.filter.max_passes = 2;
        config.filter.evaluate_unfiltered = false;
        config.filter.intermediate_spacing = spacing;
        let generator = Generator::new(&robot, config).expect("generator");
        generator.generate(&regular().into()).expect("regular walk")
    };
    let (every, thinned) = (run(0.0), run(0.03));
    print_passes("pass 1 at every sample", &every);
    print_passes("pass 1 every 30 ms", &thinned);
    let (e, t) = (every.passes[2].max_error, thinned.passes[2].max_error);
    assert!(t < 3e-3 && (t - e).abs() < 0.15e-3, "{e} m -> {t} m");
    // Pass 1's statistics are over its evaluated samples: of the same size.
    let (e1, t1) = (every.passes[1].max_error, thinned.passes[1].max_error);
    assert!((t1 - e1).abs() < 2e-3, "pass 1: {e1} m -> {t1} m");
    // Every sample's state is pass 2's, evaluated: the ZMP recomputed from the stored
    // (q, v, a) is the reported one, at evaluated and skipped samples of pass 1 alike.
    assert_eq!(thinned.zmp_multibody, thinned.zmp_of_pass(2));
    let model = robot.model();
    let mut data = gait_core::multibody::Data::new(model);
    for k in [300, 301, 302, 1000, 1001, 1002] {
        let zmp = gait_core::multibody::multibody_zmp(
            model,
            &mut data,
            thinned.q_at(k),
            thinned.v_at(k),
            thinned.a_at(k),
        )
        .expect("zmp");
        let p = thinned.zmp_multibody[k];
        assert!((zmp.point.x - p[0]).abs() < 1e-9 && (zmp.point.y - p[1]).abs() < 1e-9);
    }
}

/// A spacing that is negative, not finite or over 0.1 s, or one that would thin the last
/// pass, is refused by name.
#[test]
fn a_bad_pass_1_spacing_is_refused() {
    let robot = gaitbot();
    for (spacing, passes) in [(-0.01, 2), (f64::NAN, 2), (0.2, 2), (0.03, 1)] {
        let mut config = GeneratorConfig::default();
        config.filter.max_passes = passes;
        config.filter.intermediate_spacing = spacing;
        match Generator::new(&robot, config) {
            Err(Error::Filter(FilterError::Parameter { name, expected, .. })) => {
                assert_eq!(name, "intermediate_spacing");
                eprintln!("{spacing} s, {passes} passes: {expected}");
            }
            other => panic!("{spacing} s with {passes} passes: {other:?}"),
        }
    }
    // Below one sample it thins nothing, with any number of passes.
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = 1;
    config.filter.intermediate_spacing = 0.005;
    assert!(Generator::new(&robot, config).is_ok());
}

#[test]
fn regular_walk_converges_on_talos() {
    let Some(robot) = talos() else { return };
    let pattern = check_convergence("talos", &robot);
    let worst = (0..pattern.len())
        .map(|k| support_margin(&pattern, &robot, k, pattern.zmp_multibody[k]))
        .fold(f64::INFINITY, f64::min);
    eprintln!("talos: smallest support margin {:.2} mm", 1e3 * worst);
    assert!(
        worst > 0.0,
        "multibody ZMP leaves the support polygon by {worst} m"
    );
}

/// The joint trajectories are those the filter evaluated: the multibody ZMP recomputed from
/// the stored `(q, v, a)` equals the stored one (to round-off).
#[test]
fn stored_state_reproduces_the_multibody_zmp() {
    let robot = gaitbot();
    let generator = Generator::new(&robot, GeneratorConfig::default()).expect("generator");
    let pattern = generator
        .generate(&WalkCommand::uniform(4, 0.15, 0.19, 0.082).into())
        .expect("short walk");
    let model = robot.model();
    let mut data = gait_core::multibody::Data::new(model);
    for k in (0..pattern.len()).step_by(7) {
        let zmp = gait_core::multibody::multibody_zmp(
            model,
            &mut data,
            pattern.q_at(k),
            pattern.v_at(k),
            pattern.a_at(k),
        )
        .expect("zmp");
        let stored = pattern.zmp_multibody[k];
        assert!((zmp.point.x - stored[0]).abs() < 1e-12 && (zmp.point.y - stored[1]).abs() < 1e-12);
    }
    // `v` and `a` are the time derivatives of `q`: the Hermite rule
    // `q(k+1) - q(k) = dt/2 (v(k) + v(k+1)) + dt^2/12 (a(k) - a(k+1))` is exact for a quartic
    // and errs by O(dt^5) otherwise. Within a sample the waist is the cart's cubic and the feet
    // are quintics, so the joint angles are smooth there, except where a foot's polynomial
    // piece changes inside a sample (lift-off, apex, touchdown): the largest gap seen there is
    // 2.8e-6 rad. 1e-5 rad is ~4x that and far below what a wrong sign or a missing term gives
    // (~1e-3 rad).
    let (nq, nv, dt) = (pattern.nq, pattern.nv, pattern.dt);
    let mut worst: f64 = 0.0;
    for k in 0..pattern.len() - 1 {
        for j in 0..nq - 7 {
            let dq = pattern.q[(k + 1) * nq + 7 + j] - pattern.q[k * nq + 7 + j];
            let (v0, v1) = (pattern.v[k * nv + 6 + j], pattern.v[(k + 1) * nv + 6 + j]);
            let (a0, a1) = (pattern.a[k * nv + 6 + j], pattern.a[(k + 1) * nv + 6 + j]);
            let hermite = 0.5 * dt * (v0 + v1) + dt * dt / 12.0 * (a0 - a1);
            worst = worst.max((dq - hermite).abs());
        }
    }
    eprintln!("largest Hermite gap between q and (v, a): {worst:.3e} rad");
    assert!(worst < 1e-5, "q, v and a disagree by {worst} rad");
}

#[test]
fn a_missed_tolerance_returns_the_pattern_or_an_error_when_strict() {
    let robot = gaitbot();
    let mut config = GeneratorConfig::default();
    config.filter.tolerance = 1e-9;
    config.filter.max_passes = 2;
    let generator = Generator::new(&robot, config).expect("generator");
    let command = WalkCommand::uniform(3, 0.15, 0.19, 0.082);
    let pattern = generator
        .generate(&command.clone().into())
        .expect("a pattern, not converged");
    assert!(!pattern.converged);
    assert_eq!(pattern.passes.len(), 3, "pass 0 and two filter passes");
    config.strict = true;
    let strict = Generator::new(&robot, config).expect("generator");
    match strict.generate(&command.clone().into()) {
        Err(Error::Filter(FilterError::NotConverged {
            passes, tolerance, ..
        })) => {
            assert_eq!(passes, 2);
            assert_eq!(tolerance, 1e-9);
        }
        other => panic!("expected NotConverged, got {other:?}"),
    }
    // The generator stays usable after the error.
    assert!(strict.generate(&command.clone().into()).is_err());
    config.strict = false;
    assert!(Generator::new(&robot, config)
        .expect("generator")
        .generate(&command.clone().into())
        .is_ok());
}

#[test]
fn an_unreachable_leg_pose_names_the_time_and_the_leg() {
    let robot = gaitbot();
    // A swing apex of 0.9 m lifts the foot above the hip: no leg reaches it (with swing
    // limits loose enough for the planner to admit so high a swing).
    let config = GeneratorConfig {
        swing_height: 0.9,
        swing_limits: gait_core::stage1::SwingLimits {
            max_speed: 1e3,
            max_acceleration: 1e4,
            ..Default::default()
        },
        ..GeneratorConfig::default()
    };
    let generator = Generator::new(&robot, config).expect("generator");
    let err = generator
        .generate(&WalkCommand::uniform(2, 0.15, 0.19, 0.082).into())
        .expect_err("unreachable");
    match err {
        Error::Filter(FilterError::AtSample {
            time,
            error: StateError::Ik(ik),
            ..
        }) => {
            let msg = err.to_string();
            assert!(time > 1.6, "during the first swing, after the rest: {time}");
            assert!(msg.contains("left") || msg.contains("right"), "{msg}");
            assert!(msg.contains("t = "), "{msg}");
            eprintln!("{msg} ({ik:?})");
        }
        other => panic!("expected an IK failure, got {other:?}"),
    }
}

#[test]
fn nan_anywhere_is_refused() {
    let robot = gaitbot();
    for config in [
        GeneratorConfig {
            dt: f64::NAN,
            ..GeneratorConfig::default()
        },
        GeneratorConfig {
            dt: -0.01,
            ..GeneratorConfig::default()
        },
        GeneratorConfig {
            swing_height: f64::NAN,
            ..GeneratorConfig::default()
        },
        GeneratorConfig {
            max_duration: f64::INFINITY,
            ..GeneratorConfig::default()
        },
    ] {
        assert!(Generator::new(&robot, config).is_err(), "{config:?}");
    }
    let mut config = GeneratorConfig::default();
    config.filter.tolerance = f64::NAN;
    assert!(Generator::new(&robot, config).is_err());
    config.filter.tolerance = 1e-3;
    config.filter.r = f64::NAN;
    assert!(Generator::new(&robot, config).is_err());

    let generator = Generator::new(&robot, GeneratorConfig::default()).expect("generator");
    let mut command = WalkCommand::uniform(3, 0.15, 0.19, 0.082);
    command.steps[1].apex_velocity = f64::NAN;
    assert!(matches!(
        generator.generate(&command.clone().into()),
        Err(Error::Plan(_))
    ));
    command.steps[1].apex_velocity = 0.082;
    command.steps[2].width = f64::INFINITY;
    assert!(matches!(
        generator.generate(&command.clone().into()),
        Err(Error::Plan(_))
    ));
    let empty = WalkCommand::uniform(0, 0.15, 0.19, 0.082);
    assert!(matches!(
        generator.generate(&empty.clone().into()),
        Err(Error::Plan(PlanError::Command(CommandError::NoSteps)))
    ));
}

#[test]
fn a_pattern_longer_than_the_buffers_is_a_size_error() {
    let robot = gaitbot();
    let config = GeneratorConfig {
        max_duration: 5.0,
        ..GeneratorConfig::default()
    };
    let generator = Generator::new(&robot, config).expect("generator");
    let err = generator
        .generate(&regular().into())
        .expect_err("20 s in 5 s of buffers");
    assert!(
        matches!(err, Error::Limit(LimitError::Duration { .. })),
        "{err:?}"
    );
    // The message names the keyword and what to raise it to (the walk lasts 22.67 s).
    let msg = err.to_string();
    assert!(
        msg.contains("max_duration = 5 s") && msg.contains("at least 22.67"),
        "{msg}"
    );
}

/// One generator serves several threads at once (Model/Data: the generator is immutable, each
/// thread has its own workspace): the patterns are bit-identical to a single thread's.
#[test]
fn one_generator_serves_two_threads_with_identical_results() {
    let robot = gaitbot();
    let generator = Generator::new(&robot, GeneratorConfig::default()).expect("generator");
    let command = regular().into();
    let alone = generator.generate(&command).expect("regular walk");
    let patterns: Vec<Pattern> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    let mut ws = generator.new_workspace();
                    let mut p = generator.new_pattern();
                    for _ in 0..2 {
                        generator
                            .generate_into(&mut ws, &command, &mut p)
                            .expect("regular walk");
                    }
                    p
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|w| w.join().expect("no panic"))
            .collect()
    });
    for p in &patterns {
        assert_eq!(p.q, alone.q);
        assert_eq!(p.zmp_multibody, alone.zmp_multibody);
        assert_eq!(p.passes, alone.passes);
    }
}
