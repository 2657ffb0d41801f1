//! Omnidirectional walking (issue 14) on the bundled gaitbot: the turning scenarios generate
//! and the filter brings their multibody ZMP to the reference, the feet follow the planned
//! poses and stand still on the ground, the soles never overlap, the circle closes, the
//! regenerated turn joins C2, and bad turning commands are typed errors. Pinocchio's view of
//! the same patterns (FK of the soles, the ZMP from q, v, a) is `tests/test_turning.py`.

mod regen_support;

use gait_core::footprint::{Sole, SolePose};
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::stage1::{PlanError, StepCommand, WalkCommand};
use gait_core::Error;
use regen_support::*;

const TURNING: [&str; 5] = [
    "turn_in_place",
    "circle",
    "side_step",
    "walk_and_turn",
    "regen_turn",
];

fn run_with(name: &str, config: GeneratorConfig) -> Vec<(String, Pattern)> {
    let g = generator(config);
    scenario(name).run(&g).expect("scenario runs")
}

fn run(name: &str) -> Vec<(String, Pattern)> {
    run_with(name, GeneratorConfig::default())
}

fn sole() -> Sole {
    Sole::of(robot().description())
}

fn poses(p: &Pattern, k: usize) -> (SolePose, SolePose) {
    let (l, r) = (p.left_foot()[k], p.right_foot()[k]);
    let (ly, ry) = (p.left_foot_yaw()[k][0], p.right_foot_yaw()[k][0]);
    (
        SolePose {
            x: l.x,
            y: l.y,
            yaw: ly,
        },
        SolePose {
            x: r.x,
            y: r.y,
            yaw: ry,
        },
    )
}

/// Every turning scenario generates; the returned pass brings the multibody ZMP within the
/// filter's 1 mm tolerance of the reference outside a regeneration's join window, within the
/// paper's 3 mm in it (the side step, whose lateral target moves 5 cm a step, needs six
/// passes: 1.08 mm after five). The numbers are printed.
#[test]
fn turning_scenarios_generate_and_the_filter_tracks_the_reference() {
    for name in TURNING {
        for (label, p) in run(name) {
            let last = p.passes[p.returned_pass];
            println!(
                "{name}/{label}: {} samples, {} passes, returned max {:.3} mm (outside the join {:.3} mm), rms {:.3} mm",
                p.len(),
                p.passes.len(),
                1e3 * last.max_error,
                1e3 * last.outside_max_error,
                1e3 * last.rms_error
            );
            assert!(last.outside_max_error < 1e-3, "{name}/{label}: {last:?}");
            // NaN: no join.
            assert!(
                last.join_max_error.is_nan() || last.join_max_error < 3e-3,
                "{name}/{label}: {last:?}"
            );
        }
    }
}

/// On the ground a foot is exactly its footstep (position and yaw, at rest); in the air its yaw
/// stays between the lift-off and touchdown yaws. The yaw is C2: its rate and acceleration are
/// the derivatives of the sampled yaw (central differences, whose error is at most
/// `dt^2 / 6` times the third derivative for the rate and the fourth for the acceleration;
/// those are bounded from the sampled acceleration's first and second differences, with a
/// factor 2 of margin).
#[test]
fn feet_stand_on_their_footsteps_and_turn_smoothly_in_the_air() {
    for name in TURNING {
        for (label, p) in run(name) {
            let t = p.t();
            for f in p.footsteps() {
                let (pos, yaws) = match f.side {
                    gait_core::stage1::Side::Left => (p.left_foot(), p.left_foot_yaw()),
                    gait_core::stage1::Side::Right => (p.right_foot(), p.right_foot_yaw()),
                };
                for k in 0..p.len() {
                    if t[k] >= f.touchdown && t[k] <= f.liftoff {
                        assert_eq!(pos[k], f.position, "{name}/{label} at {}", t[k]);
                        assert_eq!(yaws[k], [f.yaw, 0.0, 0.0], "{name}/{label} at {}", t[k]);
                    }
                }
            }
            let dt = p.dt;
            for yaws in [p.left_foot_yaw(), p.right_foot_yaw(), p.waist_yaw()] {
                let n = p.len();
                let jerk = (1..n)
                    .map(|k| (yaws[k][2] - yaws[k - 1][2]).abs() / dt)
                    .fold(0.0, f64::max);
                let snap = (1..n - 1)
                    .map(|k| (yaws[k + 1][2] - 2.0 * yaws[k][2] + yaws[k - 1][2]).abs() / (dt * dt))
                    .fold(0.0, f64::max);
                let (tol_rate, tol_acc) =
                    (dt * dt / 3.0 * jerk + 1e-12, dt * dt / 3.0 * snap + 1e-12);
                for k in 1..n - 1 {
                    let rate = (yaws[k + 1][0] - yaws[k - 1][0]) / (2.0 * dt);
                    let acc = (yaws[k + 1][1] - yaws[k - 1][1]) / (2.0 * dt);
                    assert!((rate - yaws[k][1]).abs() <= tol_rate, "{name}/{label} {k}");
                    assert!((acc - yaws[k][2]).abs() <= tol_acc, "{name}/{label} {k}");
                }
            }
        }
    }
}

/// The two sole rectangles (turned by their yaws) never overlap on the ground at any sample,
/// the swing foot's ground projection included (a positive gap, [`Sole::gap`]).
#[test]
fn no_two_soles_overlap_at_any_sample() {
    let sole = sole();
    for name in TURNING {
        for (label, p) in run(name) {
            let mut min_gap = f64::INFINITY;
            for k in 0..p.len() {
                let (l, r) = poses(&p, k);
                min_gap = min_gap.min(sole.gap(&l, &r));
            }
            println!("{name}/{label}: smallest gap between the soles {min_gap:.4} m");
            assert!(min_gap > 0.0, "{name}/{label}: {min_gap}");
        }
    }
}

/// The circle: after its 36 steps of 10 degrees the last command foot lands on the standing
/// foot of its side (within 2 cm and 2 degrees, the tolerance; the planner composes
/// exact rigid motions, so the residue is the start's round-off), turned by a full turn; the
/// midline's radius (the mean distance of the feet from their centroid) is 1 m within 5 cm.
#[test]
fn the_circle_closes_on_its_start() {
    let out = run("circle");
    let p = &out[0].1;
    let fs = p.footsteps();
    // Standing feet 0, 1; step j's footstep is j + 2: step 35 (the last) is footstep 37.
    let (start, end) = (fs[1], fs[37]);
    assert_eq!(start.side, end.side);
    let miss = (end.position - start.position).norm();
    let turn = end.yaw - start.yaw - std::f64::consts::TAU;
    println!(
        "circle: closes within {:.2e} m and {:.2e} deg",
        miss,
        turn.to_degrees()
    );
    assert!(miss < 0.02 && turn.abs() < 2f64.to_radians());
    let feet = &fs[2..38];
    let n = feet.len() as f64;
    let centre = feet
        .iter()
        .map(|f| f.position)
        .sum::<gait_core::math::Vec3>()
        / n;
    let radius = feet
        .iter()
        .map(|f| (f.position - centre).norm())
        .sum::<f64>()
        / n;
    println!("circle: midline radius {radius:.4} m");
    assert!((radius - 1.0).abs() < 0.05, "{radius}");
}

/// The regular walk keeps every yaw at zero (it is bit-identical to the walk before turning
/// existed: `pass_errors` compares it with the recorded figures).
#[test]
fn a_straight_walk_has_no_yaw() {
    let p = &run("regular")[0].1;
    assert!(p.footsteps().iter().all(|f| f.yaw == 0.0));
    for yaws in [p.left_foot_yaw(), p.right_foot_yaw(), p.waist_yaw()] {
        assert!(yaws.iter().all(|y| *y == [0.0; 3]));
    }
}

/// The largest one-sample change of the joint accelerations (every joint, free flyer included)
/// across the join and in the 20 samples before it, at `config`'s `dt`.
fn join_steps(config: GeneratorConfig) -> (f64, f64, f64) {
    let out = run_with("regen_turn", config);
    let p = &out[1].1;
    let k = p.connection.expect("regenerated").sample;
    let nv = p.nv;
    let step = |j: usize| {
        (0..nv)
            .map(|i| (p.a[j * nv + i] - p.a[(j - 1) * nv + i]).abs())
            .fold(0.0, f64::max)
    };
    let before = (k - 20..k).map(step).fold(0.0, f64::max);
    let yaw_step = [p.left_foot_yaw(), p.right_foot_yaw()]
        .iter()
        .map(|y| (y[k][2] - y[k - 1][2]).abs())
        .fold(0.0, f64::max);
    (step(k), before, yaw_step)
}

/// The regenerated turn joins C2: the acceleration step at the join is of the order of a
/// sample's change elsewhere and halves (within 40 %) when dt halves, as a continuous
/// acceleration's does (a jump would not shrink); the feet yaw's acceleration is continuous.
#[test]
fn regen_turn_joins_c2() {
    let coarse = join_steps(GeneratorConfig::default());
    let fine = join_steps(GeneratorConfig {
        dt: 0.005,
        ..GeneratorConfig::default()
    });
    println!("regen_turn join: dt 10 ms {coarse:?}, dt 5 ms {fine:?}");
    let ratio = fine.0 / coarse.0;
    assert!(ratio < 0.7, "{ratio}");
    assert!(coarse.0 < 3.0 * coarse.1.max(1e-9), "{coarse:?}");
    assert!(coarse.2 < 0.05 && fine.2 < 0.5 * coarse.2.max(1e-12) + 1e-9);
}

fn plan_error(command: WalkCommand) -> PlanError {
    let g = generator(GeneratorConfig::default());
    match g.generate(&command.into()) {
        Err(Error::Plan(e)) => e,
        other => panic!("expected a plan error, got {:?}", other.map(|p| p.len())),
    }
}

fn turning(steps: usize, turn: f64, width: f64) -> WalkCommand {
    WalkCommand {
        first_swing: gait_core::stage1::Side::Left,
        steps: vec![StepCommand::new(0.02, width, 0.018).with_turn(turn); steps],
    }
}

/// Bad turning commands are typed errors naming the step, the value and the range.
#[test]
fn bad_turns_are_typed_errors() {
    // gaitbot's hip yaw reaches 0.6 rad to either side: max_turn = 1.2 rad.
    let e = plan_error(turning(4, 1.3, 0.19));
    assert_eq!(
        e.to_string(),
        "step 0: turn = 1.3 is invalid: expected a number in [-1.2, 1.2] (the robot's max_turn either way: limits.max_turn, or twice its smaller hip-yaw limit)"
    );
    for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
        let e = plan_error(turning(4, bad, 0.19));
        assert!(
            matches!(
                e,
                PlanError::StepParameter {
                    step: 0,
                    name: "turn",
                    ..
                }
            ),
            "{e}"
        );
    }
    // Contradicting signs.
    let mut back = turning(4, 0.1, 0.19);
    back.steps[2].length = -0.1;
    let e = plan_error(back);
    assert!(
        e.to_string().starts_with(
            "step 2: length = -0.1 and apex_velocity = 0.018 contradict: a forward step"
        ),
        "{e}"
    );
    // Turning the closing foot by 1 rad at the narrowest width makes the soles overlap.
    let e = plan_error(turning(1, -1.0, 0.14));
    assert!(matches!(e, PlanError::SolesOverlap { step: 0, .. }), "{e}");
    assert!(e.to_string().contains("overlaps the stance sole by"), "{e}");
    // A generator of a robot without turning (max_turn from its description) says so.
    let mut robot_desc = robot().description().clone();
    robot_desc.limits.max_turn = Some(0.1);
    let r = gait_core::robot::Robot::from_urdf(repo_path("models/gaitbot.urdf"), robot_desc)
        .expect("robot");
    let g = Generator::new(&r, GeneratorConfig::default()).expect("generator");
    let e = g.generate(&turning(4, 0.2, 0.19).into()).unwrap_err();
    assert!(e.to_string().contains("[-0.1, 0.1]"), "{e}");
}

/// The regenerations of a turned walk: at `seconds` before each touchdown of `steps`, with
/// `command(swing)`. Returns (connection step, seconds, old, new).
fn regenerate_turned(
    config: GeneratorConfig,
    base: &Pattern,
    steps: std::ops::Range<usize>,
    seconds: &[f64],
    command: impl Fn(&Pattern, usize, gait_core::stage1::Side) -> WalkCommand,
) -> Vec<(usize, f64, Pattern)> {
    let g = generator(config);
    let mut out = Vec::new();
    for step in steps {
        for &s in seconds {
            let at = gait_core::regen::Connection::BeforeTouchdown { step, seconds: s };
            let cp = g.connection_point(base, at).expect("connection");
            let c = command(base, cp.step, cp.swing);
            let p = g
                .regenerate(base, at, &c.into())
                .unwrap_or_else(|e| panic!("step {step}, {s} s: {e}"));
            out.push((step, s, p));
        }
    }
    out
}

/// A regeneration from a turned support foot (walk_and_turn stands at 45 degrees after its
/// step 9; its steps 4 to 9 turn, so connections there fall inside a turning swing and inside
/// the CoM's turn window) is planned in that foot's frame: the new steps are measured along
/// its heading (the first new footstep is `R(yaw) (length, width)` from the support foot,
/// with the new turn), and everything joins C2 as a straight regeneration does
/// ([`assert_continuous`]: waist, LIPM CoM, feet and joints equal at the join, finite
/// differences within the discretisation bound), with the feet yaw, rate and acceleration
/// equal at the join to 1e-9. The multibody ZMP after the join window stays within the
/// filter's 1 mm tolerance of the reference, within 3 mm in it (the bound of
/// `PassStats::converged`). The numbers are printed.
#[test]
fn regenerating_from_a_turned_foot_joins_c2_in_its_frame() {
    let base = &run("walk_and_turn")[0].1;
    let turn = 0.1;
    let cases = regenerate_turned(
        GeneratorConfig::default(),
        base,
        5..12,
        &[0.25, 0.4],
        |_, _, swing| WalkCommand {
            first_swing: swing,
            steps: vec![StepCommand::new(0.13, 0.19, 0.075).with_turn(turn); 4],
        },
    );
    let (mut worst_outside, mut worst_join) = (0.0f64, 0.0f64);
    for (step, s, p) in &cases {
        let cp = p.connection.expect("regenerated");
        let k = cp.sample;
        let jumps = assert_continuous(base, p, k);
        for (a, b) in [
            (base.left_foot_yaw(), p.left_foot_yaw()),
            (base.right_foot_yaw(), p.right_foot_yaw()),
        ] {
            for c in 0..3 {
                assert!(
                    (a[k][c] - b[k][c]).abs() < 1e-9,
                    "step {step}, {s} s: yaw {c} {} vs {}",
                    a[k][c],
                    b[k][c]
                );
            }
        }
        // The first new footstep, in the support foot's frame.
        let fs = &p.stage1.footsteps;
        let (support, landing) = (fs[cp.support_footstep], fs[cp.support_footstep + 1]);
        let d = landing.position - support.position;
        let (sn, cs) = support.yaw.sin_cos();
        let along = cs * d.x + sn * d.y;
        let across = -sn * d.x + cs * d.y;
        assert!((along - 0.13).abs() < 1e-9, "step {step}: along {along}");
        assert!(
            (across.abs() - 0.19).abs() < 0.05,
            "step {step}: across {across}"
        );
        assert!((landing.yaw - support.yaw - turn).abs() < 1e-12);
        let last = p.passes[p.returned_pass];
        println!(
            "walk_and_turn from step {step}, {s} s before touchdown (support yaw {:.3}): \
             outside {:.3} mm, join {:.3} mm, jumps {:.2}/{:.2}",
            support.yaw,
            1e3 * last.outside_max_error,
            1e3 * last.join_max_error,
            jumps.velocity,
            jumps.acceleration
        );
        worst_outside = worst_outside.max(last.outside_max_error);
        worst_join = worst_join.max(last.join_max_error);
    }
    println!("worst: outside {worst_outside:e}, join {worst_join:e}");
    assert!(worst_outside < 1e-3, "{worst_outside}");
    assert!(worst_join < 3e-3, "{worst_join}");
}

/// Regenerating a turned walk with its own remaining steps from a connection inside its turns
/// gives the same motion: the ZMP reference and the feet are the same points of the same soles
/// whatever the path coordinates, so q, v and a are those of the old pattern (the filter
/// continues every pass from its state) to 1e-9, the sample count the same. The join's
/// least-squares fix, which changes the first samples after a join on purpose, is off (as in
/// the straight walk's `regen_with_the_same_command_reproduces_the_old_pattern`).
#[test]
fn regenerating_a_turned_walk_with_its_own_steps_reproduces_it() {
    let sc = scenario("walk_and_turn");
    let command = sc.base_command().expect("command");
    let mut config = GeneratorConfig::default();
    config.filter.join_fix = false;
    let base = &run_with("walk_and_turn", config)[0].1;
    let cases = regenerate_turned(config, base, 1..10, &[0.14], |_, step, swing| WalkCommand {
        first_swing: swing,
        steps: command.steps[step..].to_vec(),
    });
    for (step, _, p) in &cases {
        assert_eq!(p.len(), base.len(), "step {step}");
        let worst = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
                .fold(0.0f64, f64::max)
        };
        let (dq, dv, da) = (
            worst(&p.q, &base.q),
            worst(&p.v, &base.v),
            worst(&p.a, &base.a),
        );
        println!(
            "walk_and_turn regenerated as itself from step {step}: q {dq:e}, v {dv:e}, a {da:e}"
        );
        assert!(
            dq < 1e-9 && dv < 1e-9 && da < 1e-8,
            "step {step}: {dq:e} {dv:e} {da:e}"
        );
    }
}
