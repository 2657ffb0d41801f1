//! Stage 1 on whole walks: dynamics, apexes, lateral limit cycle, feet, ZMP, end state.

#[path = "stage1_support.rs"]
mod support;

use gait_core::stage1::{
    references, Phase, Planner, Side, Stage1Config, Stage1Plan, StepCommand, StepKind, WalkCommand,
};
use support::{regular, segment_at, zmp_margin};

fn plan_of(cfg: Stage1Config, cmd: &WalkCommand) -> Stage1Plan {
    Planner::new(cfg).expect("config").plan(cmd).expect("plan")
}

/// RK4 of `x'' = (x - p) / k^2` from `(x, v)` over `t` with steps of at most `h`.
fn rk4(k: f64, p: f64, mut x: f64, mut v: f64, t: f64, h: f64) -> (f64, f64) {
    if t <= 0.0 {
        return (x, v);
    }
    let n = (t / h).ceil().max(1.0) as usize;
    let h = t / n as f64;
    let f = |x: f64, v: f64| (v, (x - p) / (k * k));
    for _ in 0..n {
        let (a1, b1) = f(x, v);
        let (a2, b2) = f(x + 0.5 * h * a1, v + 0.5 * h * b1);
        let (a3, b3) = f(x + 0.5 * h * a2, v + 0.5 * h * b2);
        let (a4, b4) = f(x + h * a3, v + h * b3);
        x += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        v += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
    }
    (x, v)
}

/// The sampled CoM equals an RK4 integration of the pivot schedule (1e-9), each piece ends
/// where the next begins (continuity), and the finite-difference acceleration satisfies
/// `x'' = (g/z)(x - p)` within the central-difference error `dt^2/12 max|x''''|`.
#[test]
fn stage1_com_follows_the_lipm_about_its_support_point() {
    let (cfg, cmd) = regular();
    let plan = plan_of(cfg, &cmd);
    let k = (cfg.com_height / cfg.gravity).sqrt();
    for axis in 0..2 {
        let segs = if axis == 0 {
            &plan.pivots_x
        } else {
            &plan.pivots_y
        };
        // Continuity of the schedule and RK4 against the samples.
        for (i, s) in segs.iter().enumerate() {
            if let Some(next) = segs.get(i + 1) {
                let (x, v) = rk4(k, s.zmp, s.position, s.velocity, next.start - s.start, 1e-4);
                assert!(
                    (x - next.position).abs() < 1e-9 && (v - next.velocity).abs() < 1e-9,
                    "axis {axis} piece {i}: {x} vs {}, {v} vs {}",
                    next.position,
                    next.velocity
                );
            }
        }
        for (i, &t) in plan.t.iter().enumerate().step_by(7) {
            let s = segs[segment_at(segs, t)];
            let (x, v) = rk4(k, s.zmp, s.position, s.velocity, t - s.start, 1e-4);
            let (xs, vs) = if axis == 0 {
                (plan.com[i].x, plan.com_vel[i].x)
            } else {
                (plan.com[i].y, plan.com_vel[i].y)
            };
            assert!((x - xs).abs() < 1e-9 && (v - vs).abs() < 1e-9, "t {t}");
        }
        // Finite differences where the stencil stays on one piece.
        let dt = cfg.dt;
        let mut max_rel: f64 = 0.0;
        let mut worst: f64 = 0.0;
        for i in 1..plan.len() - 1 {
            let (a, b, c) = (plan.t[i - 1], plan.t[i], plan.t[i + 1]);
            let j = segment_at(segs, b);
            if segment_at(segs, a) != j || segment_at(segs, c) != j {
                continue;
            }
            let x = |n: usize| {
                if axis == 0 {
                    plan.com[n].x
                } else {
                    plan.com[n].y
                }
            };
            let fd = (x(i + 1) - 2.0 * x(i) + x(i - 1)) / (dt * dt);
            let rel = x(i) - segs[j].zmp;
            max_rel = max_rel.max(rel.abs() * 1.2);
            worst = worst.max((fd - rel / (k * k)).abs());
        }
        let bound = dt * dt / 12.0 * max_rel / k.powi(4) + 1e-9;
        assert!(worst <= bound, "axis {axis}: {worst} > {bound}");
    }
}

/// The CoM state at each apex time: commanded velocity at the commanded offset from the foot,
/// and no sample of the step's single support is slower.
fn check_apexes(cfg: Stage1Config, cmd: &WalkCommand) {
    let plan = plan_of(cfg, cmd);
    let k = (cfg.com_height / cfg.gravity).sqrt();
    for (j, step) in cmd.steps.iter().enumerate() {
        let info = plan.steps[j];
        let t = info.apex_time.expect("apex");
        let s = plan.pivots_x[segment_at(&plan.pivots_x, t)];
        let (x, v) = rk4(k, s.zmp, s.position, s.velocity, t - s.start, 1e-5);
        let foot = plan.footsteps[j + 2].position.x;
        assert!(
            (v - step.apex_velocity).abs() < 1e-6,
            "step {j}: {v} vs {}",
            step.apex_velocity
        );
        assert!(
            (x - foot - step.apex_offset).abs() < 1e-6,
            "step {j}: offset"
        );
        let (t0, t1) = (info.exchange_time, info.exchange_time + info.t_ss);
        for i in 0..plan.len() {
            if plan.t[i] >= t0 && plan.t[i] <= t1 {
                assert!(plan.com_vel[i].x.abs() >= step.apex_velocity.abs() - 1e-9);
            }
        }
    }
}

#[test]
fn stage1_apexes_of_the_regular_walk() {
    let (cfg, cmd) = regular();
    check_apexes(cfg, &cmd);
}

#[test]
fn stage1_apexes_with_changing_velocities_offsets_and_backward() {
    let cfg = Stage1Config::default();
    let mut cmd = WalkCommand::uniform(6, 0.15, 0.19, 0.082);
    let vs = [0.1, 0.15, 0.12, 0.08, 0.06, 0.09];
    let offs = [0.0, 0.02, -0.02, 0.01, 0.0, -0.03];
    for (i, s) in cmd.steps.iter_mut().enumerate() {
        s.apex_velocity = vs[i];
        s.apex_offset = offs[i];
        s.length = 0.12 + 0.01 * i as f64;
    }
    check_apexes(cfg, &cmd);
    let back = WalkCommand::uniform(5, -0.12, 0.19, -0.08);
    check_apexes(cfg, &back);
    let plan = plan_of(cfg, &back);
    assert!(plan.footsteps.last().expect("feet").position.x < -0.5);
}

/// A forward step, a turn-around 2 cm before the foot (zero apex velocity), then backward.
#[test]
fn stage1_turn_around_step_reverses_the_walk() {
    let cfg = Stage1Config::default();
    let mut steps = vec![StepCommand::new(0.15, 0.19, 0.1); 2];
    let mut turn = StepCommand::new(0.2, 0.19, 0.0);
    turn.apex_offset = -0.02;
    steps.push(turn);
    steps.extend([StepCommand::new(-0.15, 0.19, -0.1); 3]);
    let cmd = WalkCommand {
        first_swing: Side::Left,
        steps,
    };
    check_apexes(cfg, &cmd);
    let plan = plan_of(cfg, &cmd);
    assert!(plan.footsteps[5].position.x < plan.footsteps[4].position.x);
}

/// Between `from_step` and `to_step`, each exchange is on the limit cycle: the CoM is half a step width
/// from the new support foot, at the lateral target, with the limit-cycle velocity.
fn check_lateral(cfg: Stage1Config, cmd: &WalkCommand, from_step: usize, to_step: usize) {
    let plan = plan_of(cfg, cmd);
    let k = (cfg.com_height / cfg.gravity).sqrt();
    let n = cmd.steps.len();
    for j in from_step..=to_step {
        let info = plan.steps[j];
        let s = plan.pivots_y[segment_at(&plan.pivots_y, info.exchange_time)];
        assert!((s.start - info.exchange_time).abs() < 1e-12);
        let foot = plan.footsteps[j + 2];
        let c = cmd.steps[j.min(n - 1)];
        let target = c.lateral_target.unwrap_or(0.0);
        assert!(
            (s.position - target).abs() < 1e-6,
            "step {j}: {} vs {target}",
            s.position
        );
        assert!(
            ((foot.position.y - s.position).abs() - 0.5 * c.width).abs() < 1e-6,
            "step {j}: half width"
        );
        let v_lc = foot.side.sign() * 0.5 * c.width / k * (info.t_ss / (2.0 * k)).tanh();
        assert!((s.velocity - v_lc).abs() < 1e-6, "step {j}: velocity");
    }
    // Never across the support foot in single support.
    for i in 0..plan.len() {
        let (y, l, r) = (plan.com[i].y, plan.left_foot[i].y, plan.right_foot[i].y);
        match plan.phase[i] {
            Phase::LeftSupport => assert!(y < l, "sample {i}"),
            Phase::RightSupport => assert!(y > r, "sample {i}"),
            Phase::DoubleSupport => {}
        }
    }
}

#[test]
fn stage1_lateral_limit_cycle_regular_and_varied() {
    let (cfg, cmd) = regular();
    check_lateral(cfg, &cmd, 2, cmd.steps.len());
    // Varying velocities, widths and targets over the first four steps, then steady: a limit
    // cycle exists only while the single-support time and width stay constant, and two steps
    // after they settle the CoM is on it.
    let mut varied = WalkCommand::uniform(12, 0.15, 0.19, 0.082);
    for (i, s) in varied.steps.iter_mut().enumerate() {
        if i < 4 {
            s.apex_velocity = 0.07 + 0.01 * (i % 3) as f64;
            s.width = 0.17 + 0.01 * i as f64;
        }
        s.width = if i < 4 { 0.17 + 0.01 * i as f64 } else { 0.2 };
        // The first two steps cannot have a target (the placement decides two steps ahead).
        s.lateral_target = (i >= 2).then_some(if i < 4 { 0.01 * i as f64 } else { 0.03 });
    }
    // The last two steps already steer towards the feet-together stance (width 0.19).
    check_lateral(cfg, &varied, 4 + 2, varied.steps.len() - 2);
}

/// A sudden 5 cm shift of the walking line exceeds the step limits: the placements are clamped,
/// reported, and the following steps recover the target.
#[test]
fn stage1_clamped_steps_recover_the_target() {
    let cfg = Stage1Config::default();
    let mut cmd = WalkCommand::uniform(12, 0.15, 0.19, 0.082);
    for s in cmd.steps.iter_mut().skip(3) {
        s.lateral_target = Some(0.05);
    }
    let plan = plan_of(cfg, &cmd);
    assert!(!plan.clamps.is_empty());
    for c in &plan.clamps {
        assert_eq!(plan.steps[c.step].clamp, Some(c.kind));
        let prev = plan.footsteps[c.step + 1].position.y;
        let w = (c.applied - prev).abs();
        assert!(w <= cfg.limits.max_step_width + 1e-12 && w >= cfg.limits.min_step_width - 1e-12);
    }
    let last_clamp = plan.clamps.iter().map(|c| c.step).max().unwrap_or(0);
    check_lateral(cfg, &cmd, last_clamp + 3, cmd.steps.len());
}

#[test]
fn stage1_feet_are_smooth_at_rest_on_the_ground_and_clear_it() {
    let (cfg, cmd) = regular();
    let plan = plan_of(cfg, &cmd);
    let dt = cfg.dt;
    for (pos, vel, acc) in [
        (&plan.left_foot, &plan.left_foot_vel, &plan.left_foot_acc),
        (&plan.right_foot, &plan.right_foot_vel, &plan.right_foot_acc),
    ] {
        for i in 1..plan.len() - 1 {
            // Velocity and acceleration are the derivatives of the sampled curves (C2: no jumps
            // larger than what the bounded jerk allows over one sample).
            let fd_v = (pos[i + 1] - pos[i - 1]) / (2.0 * dt);
            let fd_a = (vel[i + 1] - vel[i - 1]) / (2.0 * dt);
            assert!((fd_v - vel[i]).norm() < 2e-3, "sample {i}");
            // The jerk jumps at mid-swing (the two z polynomials meet with zero velocity and
            // acceleration, not jerk), which costs the central difference ~ jerk dt / 4.
            assert!((fd_a - acc[i]).norm() < 0.2, "sample {i}");
            assert!((acc[i + 1] - acc[i]).norm() < 0.6, "acc jump at {i}");
        }
    }
    // Stance feet never move; feet on the ground are at their footstep, at rest.
    for i in 0..plan.len() {
        let (l, r) = (
            plan.phase[i] != Phase::RightSupport,
            plan.phase[i] != Phase::LeftSupport,
        );
        if l {
            assert!(plan.left_foot_vel[i].norm() == 0.0 && plan.left_foot[i].z == 0.0);
        }
        if r {
            assert!(plan.right_foot_vel[i].norm() == 0.0 && plan.right_foot[i].z == 0.0);
        }
    }
    // Each swing: at rest at lift-off and touchdown, apex at the swing height.
    for f in 2..plan.footsteps.len() {
        let (a, b) = (plan.footsteps[f - 2], plan.footsteps[f]);
        let (t0, t1) = (a.liftoff, b.touchdown);
        for t in [t0, t1] {
            let (_, v, acc) =
                references::swing(&a.position, &b.position, cfg.swing_height, t0, t1, t);
            assert!(v.norm() < 1e-12 && acc.norm() < 1e-9);
        }
        let (p, v, _) = references::swing(
            &a.position,
            &b.position,
            cfg.swing_height,
            t0,
            t1,
            0.5 * (t0 + t1),
        );
        assert!((p.z - cfg.swing_height).abs() < 1e-12 && v.z.abs() < 1e-12);
        // The foot is off the ground only strictly between lift-off and touchdown.
        assert!(t1 - t0 > 0.0);
    }
    let max_z = plan.left_foot.iter().map(|p| p.z).fold(0.0, f64::max);
    assert!(max_z <= cfg.swing_height + 1e-12 && max_z > 0.95 * cfg.swing_height);
}

#[test]
fn stage1_zmp_stays_in_the_support_polygon() {
    let (cfg, cmd) = regular();
    let plan = plan_of(cfg, &cmd);
    let (m, i) = zmp_margin(&cfg, &plan);
    assert!(
        m > -1e-9,
        "ZMP leaves the support polygon by {m} at sample {i}"
    );
}

#[test]
fn stage1_walk_ends_standing_at_rest() {
    let (cfg, cmd) = regular();
    let plan = plan_of(cfg, &cmd);
    let n = plan.len();
    let settle = (cfg.rest_time / cfg.dt) as usize;
    let (l, r) = (plan.left_foot[n - 1], plan.right_foot[n - 1]);
    assert!((l.x - r.x).abs() < 1e-12);
    assert!(((l.y - r.y) - cfg.foot_separation).abs() < 1e-12);
    for i in n - settle..n {
        assert!(plan.com_vel[i].norm() < 1e-9 && plan.com_acc[i].norm() < 1e-9);
        assert!((plan.com[i].x - l.x).abs() < 1e-9);
        assert!((plan.com[i].y - 0.5 * (l.y + r.y)).abs() < 1e-9);
        assert_eq!(plan.phase[i], Phase::DoubleSupport);
    }
    // It also starts at rest, and the step kinds are as documented.
    assert!(plan.com_vel[0].norm() == 0.0);
    assert_eq!(plan.steps.len(), cmd.steps.len() + 2);
    assert_eq!(plan.steps[cmd.steps.len()].kind, StepKind::Capture);
    assert_eq!(plan.footsteps.len(), cmd.steps.len() + 4);
}

#[test]
fn stage1_regular_walk_numbers() {
    let (cfg, cmd) = regular();
    let plan = plan_of(cfg, &cmd);
    let k = (cfg.com_height / cfg.gravity).sqrt();
    // Symmetric limit cycle: r = 1/2 and T = 2 k asinh(L / (2 k v)).
    let t_lc = 2.0 * k * (0.15 / (2.0 * k * 0.082)).asinh();
    for s in &plan.steps[1..cmd.steps.len()] {
        assert!((s.r - 0.5).abs() < 1e-12 && (s.t_ss - t_lc).abs() < 1e-12);
    }
    assert_eq!(plan.len(), plan.t.len());
    assert_eq!(plan.len(), plan.zmp_ref.len());
    assert!((plan.t[plan.len() - 1] - plan.duration).abs() < 1e-9);
}
