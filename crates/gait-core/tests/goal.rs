//! Goal commands (issue 15) on the bundled gaitbot: seeded random goals within 10 m, any
//! heading and final yaw, yield patterns that end standing on the goal (the final soles'
//! mid-point within 1 cm, their mean heading within 1 degree), with soles that never overlap
//! and joints inside their limits; bad goals are typed errors naming the keyword, the value
//! and the range.

mod regen_support;

use std::sync::Arc;

use gait_core::command::{Command, CommandError, GoalCommand, Side, VelocityCommand};
use gait_core::footprint::{Sole, SolePose};
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::stage1::PlanError;
use gait_core::walker::Walker;
use gait_core::Error;
use regen_support::*;

/// A 10 m goal walks for about a minute at the regular step time (the legs reach 0.224 m a
/// step): the buffers are sized for 90 s and 128 steps (the defaults, 40 s and 64, hold
/// goals up to about 6 m).
fn config() -> GeneratorConfig {
    GeneratorConfig {
        max_duration: 90.0,
        max_steps: 128,
        ..GeneratorConfig::default()
    }
}

/// The final soles' mid-point and mean heading.
fn final_pose(p: &Pattern) -> [f64; 3] {
    let fs = p.footsteps();
    let (a, b) = (fs[fs.len() - 2], fs[fs.len() - 1]);
    [
        0.5 * (a.position.x + b.position.x),
        0.5 * (a.position.y + b.position.y),
        0.5 * (a.yaw + b.yaw),
    ]
}

/// `a` wrapped to `(-pi, pi]`.
fn wrap(a: f64) -> f64 {
    gait_core::command::goal::wrap(a)
}

/// What one goal's pattern shows: its position and heading miss (m, rad), the smallest gap
/// between the soles over the samples (m), the largest joint-limit excess (rad), the
/// returned pass's largest ZMP error (m) and whether the filter converged.
struct Outcome {
    miss: f64,
    yaw_miss: f64,
    gap: f64,
    excess: f64,
    zmp: f64,
    converged: bool,
    steps: usize,
}

fn check(g: &Generator, p: &Pattern, goal: &GoalCommand) -> Outcome {
    let f = final_pose(p);
    // The last sample's feet, not only the plan's footsteps: where the pattern stands.
    let k = p.len() - 1;
    let (l, r) = (p.left_foot()[k], p.right_foot()[k]);
    let mid = [0.5 * (l.x + r.x), 0.5 * (l.y + r.y)];
    assert!((mid[0] - f[0]).hypot(mid[1] - f[1]) < 1e-9);
    let sole = Sole::of(g.robot().description());
    let mut gap = f64::INFINITY;
    let mut at = 0;
    for k in 0..p.len() {
        let (l, r) = (p.left_foot()[k], p.right_foot()[k]);
        let (ly, ry) = (p.left_foot_yaw()[k][0], p.right_foot_yaw()[k][0]);
        let a = SolePose {
            x: l.x,
            y: l.y,
            yaw: ly,
        };
        let b = SolePose {
            x: r.x,
            y: r.y,
            yaw: ry,
        };
        let here = sole.gap(&a, &b);
        if here < gap {
            (gap, at) = (here, k);
        }
    }
    if gap <= 0.0 {
        println!(
            "soles overlap at {:.2} s (connections at {:?})",
            at as f64 * p.dt,
            p.connection
        );
    }
    let model = g.robot().model();
    let mut excess: f64 = 0.0;
    for k in 0..p.len() {
        let q = &p.q[k * p.nq + 7..(k + 1) * p.nq];
        for (qi, lim) in q.iter().zip(&model.limits) {
            excess = excess.max(lim.lower - qi).max(qi - lim.upper);
        }
    }
    Outcome {
        miss: (goal.x - f[0]).hypot(goal.y - f[1]),
        yaw_miss: wrap(goal.yaw - f[2]).abs(),
        gap,
        excess,
        zmp: p.passes[p.returned_pass].max_error,
        converged: p.converged,
        steps: p.footsteps().len() - 4,
    }
}

/// Runs `n` seeded random goals (distance uniform in [0, 10] m, bearing and yaw uniform in
/// [-pi, pi], either foot first); asserts each yields a pattern that ends on the goal within
/// 1 cm and 1 degree with soles apart and joints within limits, and returns the ZMP errors.
fn random_goals(n: usize, seed: u64) -> Vec<f64> {
    let g = generator(config());
    let mut rng = Rng(seed);
    let pi = std::f64::consts::PI;
    let mut failed = Vec::new();
    let mut zmp = Vec::new();
    let (mut converged, mut adjusted) = (0, 0);
    for i in 0..n {
        let d = rng.uniform(0.0, 10.0);
        let bearing = rng.uniform(-pi, pi);
        let goal = GoalCommand::new(d * bearing.cos(), d * bearing.sin(), rng.uniform(-pi, pi));
        let side = if i % 2 == 0 { Side::Left } else { Side::Right };
        match g.generate(&Command::Goal(goal, side)) {
            Ok(p) => {
                let o = check(&g, &p, &goal);
                println!(
                    "{i}: ({:.3}, {:.3}, {:.3}): {} steps, miss {:.2e} m {:.2e} rad, gap {:.4} m, ZMP {:.3} mm, {} adjustments",
                    goal.x, goal.y, goal.yaw, o.steps, o.miss, o.yaw_miss, o.gap, 1e3 * o.zmp, p.adjustments.len()
                );
                assert!(
                    o.miss < 0.01 && o.yaw_miss < 1f64.to_radians(),
                    "{i}: {goal:?}"
                );
                assert!(o.gap > 0.0, "{i}: soles overlap by {}", -o.gap);
                assert!(
                    o.excess <= 0.0,
                    "{i}: a joint {} rad past its limit",
                    o.excess
                );
                zmp.push(o.zmp);
                converged += usize::from(o.converged);
                adjusted += usize::from(!p.adjustments.is_empty());
            }
            Err(e) => failed.push(format!("{i}: {goal:?}: {e}")),
        }
    }
    for f in &failed {
        println!("{f}");
    }
    let mut sorted = zmp.clone();
    sorted.sort_by(f64::total_cmp);
    let q = |f: f64| sorted[((sorted.len() - 1) as f64 * f).round() as usize] * 1e3;
    println!(
        "{}/{n} yield patterns; {converged} converged to 1 mm, {adjusted} adjusted; ZMP error (mm) median {:.3}, 90 % {:.3}, worst {:.3}",
        zmp.len(),
        q(0.5),
        q(0.9),
        q(1.0)
    );
    assert!(failed.is_empty(), "{} goals failed", failed.len());
    zmp
}

/// 100 seeded random goals within the domain all yield patterns on the goal (module docs).
/// The filter's 1 mm tolerance is issue 16's: the returned pass's error stays within 2 mm
/// (as for the velocity commands) and at least 60 % converge to 1 mm; the distribution is
/// printed.
#[test]
fn random_goals_are_reached() {
    let zmp = random_goals(100, 2026121715);
    let within = zmp.iter().filter(|&&e| e <= 1e-3).count();
    assert!(within >= 60, "{within} of 100 within 1 mm");
    let worst = zmp.iter().copied().fold(0.0, f64::max);
    assert!(worst < 2e-3, "{worst}");
}

/// The same with 1000 goals (run with `--ignored`; minutes).
#[test]
#[ignore]
fn a_thousand_random_goals_are_reached() {
    random_goals(1000, 20261217);
}

/// Goals that need only a turn, or a step to the side or back, are reached as the module
/// docs of `command::goal` say: straight ahead without turning, to the side by turning
/// there and back, backward by walking backward when that is shorter.
#[test]
fn special_goals_are_reached() {
    let g = generator(config());
    let pi = std::f64::consts::PI;
    for (x, y, yaw) in [
        (2.0, 0.0, 0.0),
        (0.0, 1.0, 0.0),
        (0.0, -1.0, pi),
        (-0.5, 0.0, 0.0),
        (-3.0, 0.0, 0.0),
        (0.0, 0.0, 1.5),
        (0.0, 0.0, -pi),
        (0.3, 0.0, 0.0),
        (0.0, 0.0, 0.0),
        (10.0, 0.0, 0.0),
    ] {
        let goal = GoalCommand::new(x, y, yaw);
        let p = g
            .generate(&Command::Goal(goal, Side::Left))
            .unwrap_or_else(|e| panic!("({x}, {y}, {yaw}): {e}"));
        let o = check(&g, &p, &goal);
        println!(
            "({x}, {y}, {yaw:.3}): {} steps, miss {:.2e} m {:.2e} rad, ZMP {:.3} mm",
            o.steps,
            o.miss,
            o.yaw_miss,
            1e3 * o.zmp
        );
        assert!(o.miss < 0.01 && o.yaw_miss < 1f64.to_radians());
        assert!(o.gap > 0.0 && o.excess <= 0.0);
    }
}

/// NaN, infinite or too far goals are refused with the keyword, the value and the range.
#[test]
fn bad_goals_are_typed_errors() {
    let g = generator(GeneratorConfig::default());
    let cases = [
        (GoalCommand::new(f64::NAN, 0.0, 0.0), "goal command: x = NaN is invalid: expected a number in [-10, 10]"),
        (GoalCommand::new(0.0, f64::INFINITY, 0.0), "goal command: y = inf is invalid: expected a number in [-10, 10]"),
        (GoalCommand::new(7.5, 7.5, 0.0), "goal command: hypot(x, y) = 10.606601717798213 is invalid: expected a number in [0, 10] (the goal's distance from the world origin, m)"),
        (GoalCommand::new(1.0, 0.0, f64::NAN), "goal command: yaw = NaN is invalid: expected a number in [-6.283185307179586, 6.283185307179586]"),
        (GoalCommand::new(1.0, 0.0, 0.0).with_step_time(0.1), "goal command: step_time = 0.1 is invalid: expected a number in [0.5, 2]"),
        (GoalCommand::new(1.0, 0.0, 0.0).with_max_speed(-1.0), "goal command: max_speed = -1 is invalid: expected a number in [0.001, inf) (m/s)"),
    ];
    for (goal, message) in cases {
        let e = g.generate(&Command::Goal(goal, Side::Left)).unwrap_err();
        assert!(
            matches!(
                e,
                Error::Plan(PlanError::Command(CommandError::Goal { .. }))
            ),
            "{e:?}"
        );
        assert_eq!(e.to_string(), message);
    }
    // Within the domain but longer than the buffers: the duration limit, naming it.
    let e = g
        .generate(&Command::Goal(GoalCommand::new(9.0, 0.0, 0.0), Side::Left))
        .unwrap_err();
    assert!(e.to_string().contains("max_duration"), "{e}");
}

/// A goal asked faster than the robot walks is held to the robot's speed and says so; a
/// slower one takes more steps.
#[test]
fn max_speed_is_held_and_reported() {
    let g = generator(config());
    let fast = GoalCommand::new(2.0, 0.0, 0.0).with_max_speed(5.0);
    let p = g.generate(&Command::Goal(fast, Side::Right)).expect("fast");
    let a = p
        .adjustments
        .iter()
        .find(|a| a.field == "max_speed")
        .expect("reported");
    assert_eq!(a.asked, 5.0);
    let slow = GoalCommand::new(2.0, 0.0, 0.0).with_max_speed(0.1);
    let q = g.generate(&Command::Goal(slow, Side::Right)).expect("slow");
    assert!(q.footsteps().len() > p.footsteps().len());
    for (p, goal) in [(&p, &fast), (&q, &slow)] {
        let o = check(&g, p, goal);
        assert!(o.miss < 0.01 && o.yaw_miss < 1f64.to_radians());
    }
    // No walking step of the slow goal is longer than 0.1 m/s * 1.07 s.
    let fs = q.footsteps();
    for w in fs.windows(3) {
        assert!((w[2].position - w[0].position).norm() <= 2.0 * 0.107 + 1e-9);
    }
}

/// A walker walking a seeded random velocity is given a seeded random goal at a random
/// moment (the goal within 4 m of where it is, any yaw): the regeneration connects, and the
/// walk ends standing on the goal (1 cm, 1 degree), soles apart, joints within limits. The
/// goal starts after the step in progress and the ramp down to the creep (`command::goal`).
#[test]
fn a_walker_reaches_goals_set_while_walking() {
    let g = Arc::new(generator(config()));
    let limits = g.planner().config().limits;
    let vmax = VelocityCommand::default().max_speed(&limits);
    let mut rng = Rng(2026121718);
    let pi = std::f64::consts::PI;
    let n = 12;
    let mut zmp = Vec::new();
    for i in 0..n {
        let v = VelocityCommand::new(rng.uniform(-0.5 * vmax, vmax), rng.uniform(-0.3, 0.3));
        let mut w = Walker::new(Arc::clone(&g), &Command::Velocity(v, Side::Left)).expect("start");
        let samples = (rng.uniform(1.5, 5.0) / g.config().dt) as usize;
        w.advance(samples).expect("advance");
        let k = w.cursor();
        let here = w.pattern().com[k];
        let (d, bearing) = (rng.uniform(0.0, 4.0), rng.uniform(-pi, pi));
        let goal = GoalCommand::new(
            here.x + d * bearing.cos(),
            here.y + d * bearing.sin(),
            rng.uniform(-pi, pi),
        );
        let cp = w
            .set_command(&Command::Goal(goal, Side::Left))
            .unwrap_or_else(|e| panic!("{i}: {v:?} at sample {k}: {goal:?}: {e}"));
        while !w.finished() {
            w.advance(100).expect("advance");
        }
        let p = w.pattern();
        let o = check(&g, p, &goal);
        println!(
            "{i}: vx {:.3} yaw_rate {:.3}, goal at {:.2} s ({:.3}, {:.3}, {:.3}) connected at {:.2} s: {} steps, miss {:.2e} m {:.2e} rad, gap {:.4} m, ZMP {:.3} mm, {} adjustments",
            v.vx, v.yaw_rate, k as f64 * g.config().dt, goal.x, goal.y, goal.yaw, cp.time,
            o.steps, o.miss, o.yaw_miss, o.gap, 1e3 * o.zmp, p.adjustments.len()
        );
        for a in &p.adjustments {
            println!("    {a}");
        }
        assert!(o.miss < 0.01 && o.yaw_miss < 1f64.to_radians(), "{i}");
        assert!(o.gap > 0.0 && o.excess <= 0.0, "{i}");
        // The multibody ZMP against the reference away from the joins (0.2 s after each).
        let joins = w.connections();
        let after = (0.2 / g.config().dt) as usize;
        let (reference, actual) = (p.zmp_reference(), &p.zmp_multibody);
        let (mut away, mut near) = (0.0f64, 0.0f64);
        for k in 0..p.len() {
            let e = (reference[k][0] - actual[k][0]).hypot(reference[k][1] - actual[k][1]);
            if joins.iter().any(|&j| k >= j && k < j + after) {
                near = near.max(e);
            } else {
                away = away.max(e);
            }
        }
        println!(
            "    ZMP error away from the joins {:.3} mm, within 0.2 s after them {:.3} mm",
            1e3 * away,
            1e3 * near
        );
        zmp.push(away);
    }
    let worst = zmp.iter().copied().fold(0.0, f64::max);
    let within = zmp.iter().filter(|&&e| e <= 1e-3).count();
    println!(
        "{n} goals from a walk: away from the joins {within} within 1 mm, worst {:.3} mm",
        1e3 * worst
    );
    assert!(worst < 2e-3, "{worst}");
}
