//! Velocity commands (issue 15) on the bundled gaitbot: seeded random velocities within the
//! robot's maxima always yield a pattern, whose adjustments say what was changed; the steps
//! follow the commanded twist; bad values are typed errors naming the keyword.

mod regen_support;

use gait_core::command::{Command, Side, VelocityCommand};
use gait_core::generator::GeneratorConfig;
use regen_support::*;

/// Every seeded random velocity within the robot's maxima (`|vx| <= max_stride / step_time`,
/// `|yaw_rate| <= 0.4 rad/s`, either foot first) yields a pattern from standing: what stage 1
/// refuses of the expansion is repaired, and where the filter fails or diverges the steps
/// there are slowed, each change listed in `pattern.adjustments`. The returned pass's largest
/// multibody ZMP error stays within 2 mm (the filter's 1 mm tolerance is issue 16's; the
/// count that meets it is printed), and a step no adjustment names turns by `yaw_rate T`.
#[test]
fn random_velocities_from_standing_all_yield_patterns() {
    let g = generator(GeneratorConfig::default());
    let limits = g.planner().config().limits;
    let mut rng = Rng(2026121715);
    let (mut ok, mut failed) = (0, Vec::new());
    let mut worst: f64 = 0.0;
    let mut converged = 0;
    let n = 60;
    for i in 0..n {
        let c = VelocityCommand::new(0.0, 0.0).with_steps(5);
        let vmax = c.max_speed(&limits);
        let c =
            VelocityCommand::new(rng.uniform(-vmax, vmax), rng.uniform(-0.4, 0.4)).with_steps(5);
        let side = if i % 2 == 0 { Side::Left } else { Side::Right };
        match g.generate(&Command::Velocity(c, side)) {
            Ok(p) => {
                ok += 1;
                let last = p.passes[p.returned_pass];
                worst = worst.max(last.max_error);
                converged += usize::from(p.converged);
                let fs = p.footsteps();
                for j in 0..5 {
                    if p.adjustments
                        .iter()
                        .any(|a| a.step == Some(j) && a.field == "turn")
                        || p.adjustments.iter().any(|a| a.field == "yaw_rate")
                    {
                        continue;
                    }
                    let turn = fs[j + 2].yaw - fs[j + 1].yaw;
                    assert!(
                        (turn - c.yaw_rate * c.step_time).abs() < 1e-12,
                        "{i}: step {j} turns {turn}"
                    );
                }
                println!(
                    "{i}: vx {:.3} yaw_rate {:.3}: {} samples, max {:.3} mm, {} adjustments",
                    c.vx,
                    c.yaw_rate,
                    p.len(),
                    1e3 * last.max_error,
                    p.adjustments.len()
                );
                if last.max_error > 0.01 {
                    println!(
                        "   passes {:?} returned {}",
                        p.passes.iter().map(|s| s.max_error).collect::<Vec<_>>(),
                        p.returned_pass
                    );
                }
                for a in &p.adjustments {
                    println!("    {a}");
                }
            }
            Err(e) => failed.push(format!(
                "{i}: vx {:.3} yaw_rate {:.3}: {e}",
                c.vx, c.yaw_rate
            )),
        }
    }
    println!("{ok}/{n} yield patterns, {converged} converged to 1 mm; worst ZMP error {worst:e}");
    for f in &failed {
        println!("{f}");
    }
    assert!(failed.is_empty());
    assert!(worst < 2e-3, "{worst}");
}

/// A velocity command that reverses the walk plans a turn-around step (the CoM comes to rest
/// short of the foot and returns). In the swing of that step a new velocity command is
/// refused at once with `RegenError::RestInProgress` (the step in progress is kept as
/// planned, and from rest the pendulum cannot be planned again: it used to be planned with an
/// apex velocity of round-off, a single support of about 19 s, and refused only after the
/// whole stage 1); after its touchdown the command connects.
#[test]
fn a_turn_around_step_in_progress_is_refused_at_once() {
    use gait_core::regen::{Connection, RegenError};
    use gait_core::stage1::Phase;
    use gait_core::Error;
    let g = generator(GeneratorConfig::default());
    let forward = g
        .generate(&Command::Velocity(
            VelocityCommand::new(0.1, 0.0),
            Side::Left,
        ))
        .expect("forward");
    let cp = g
        .connection_point(&forward, Connection::At(3.0))
        .expect("a swing at 3 s");
    let back = Command::Velocity(VelocityCommand::new(-0.1, 0.0), Side::Left);
    let reversed = g
        .regenerate(&forward, Connection::At(cp.time), &back)
        .expect("the reversal");
    // The first turn-around step after the connection: the footstep nearest the CoM's
    // turning point (where its velocity along x changes sign).
    let k0 = cp.sample;
    let com = &reversed.com;
    let turn = (k0 + 1..reversed.len())
        .find(|&k| com[k].x < com[k - 1].x)
        .expect("the CoM comes back");
    let t_turn = reversed.t()[turn];
    let (mut refused, mut connected) = (0, false);
    for k in (k0 + 1..reversed.len()).step_by(5) {
        let t = reversed.t()[k];
        if reversed.phase()[k] == Phase::DoubleSupport || t < t_turn - 1.5 || t > t_turn + 1.5 {
            continue;
        }
        match g.regenerate(&reversed, Connection::At(t), &back) {
            Err(Error::Regen(RegenError::RestInProgress { time })) => {
                assert!((time - t).abs() < 1e-9);
                refused += 1;
            }
            Ok(_) => connected = true,
            Err(_) => {}
        }
    }
    assert!(
        refused > 0,
        "no connection in the turn-around swing was refused as such"
    );
    assert!(
        connected,
        "no connection around the turn-around admitted the command"
    );
}
