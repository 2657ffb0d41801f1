//! The online walker (issue 15) on the bundled gaitbot: velocity commands changed at seeded
//! random moments always take effect, the samples handed out join continuously, the streamed
//! samples equal a whole regeneration's, and the walk ends standing after a stop.

mod regen_support;

use std::sync::Arc;

use gait_core::command::{Command, Side, VelocityCommand};
use gait_core::generator::{GeneratorConfig, Pattern};
use gait_core::regen::Connection;
use gait_core::walker::Walker;
use regen_support::*;

fn config() -> GeneratorConfig {
    GeneratorConfig {
        max_duration: 60.0,
        ..GeneratorConfig::default()
    }
}

/// A seeded joystick session: velocity commands changing every 1 to 3 s for 20 s (forward,
/// backward, turning), then a stop. Every command takes effect (a connection at most one
/// step and a half after it is asked); the configurations handed out are those of the final
/// pattern; the joint accelerations do not jump at any join (command changes and re-plans);
/// the walk ends standing, as still as the regular walk at its end.
#[test]
fn a_joystick_session_walks_every_command_and_stops() {
    let g = Arc::new(generator(config()));
    let limits = g.planner().config().limits;
    let vmax = VelocityCommand::default().max_speed(&limits);
    let mut rng = Rng(2026121716);
    let first = VelocityCommand::new(0.1, 0.0);
    let mut w = Walker::new(Arc::clone(&g), &Command::Velocity(first, Side::Left)).expect("start");
    let dt = g.config().dt;
    let mut t = 0.0;
    let mut handed: Vec<f64> = Vec::new();
    let nv = w.pattern().nv;
    let mut accelerations: Vec<f64> = Vec::new();
    let mut changes = 0;
    let mut next_change = 2.0;
    while t < 20.0 {
        if t >= next_change {
            let c =
                VelocityCommand::new(rng.uniform(-0.6 * vmax, 0.8 * vmax), rng.uniform(-0.3, 0.3));
            let cp = w
                .set_velocity(c)
                .unwrap_or_else(|e| panic!("t = {t}: {c:?}: {e}"));
            assert!(
                cp.time >= t - 1e-9 && cp.time < t + 1.5,
                "t = {t}: connection at {}",
                cp.time
            );
            changes += 1;
            next_change += rng.uniform(1.0, 3.0);
        }
        let s = w.advance(10).expect("advance");
        assert_eq!(s.len(), 10, "t = {t}");
        handed.extend_from_slice(s.q());
        accelerations.extend_from_slice(s.a());
        t += 10.0 * dt;
    }
    let stopped = w.stop().expect("stop");
    println!("stop: {stopped:?}");
    while !w.finished() {
        let s = w.advance(50).expect("advance");
        handed.extend_from_slice(s.q());
        accelerations.extend_from_slice(s.a());
    }
    let p: &Pattern = w.pattern();
    let nq = p.nq;
    assert_eq!(handed.len(), p.len() * nq);
    let dq = handed
        .iter()
        .zip(&p.q)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max);
    println!("{changes} changes; {} samples ({:.1} s); handed-out q vs final pattern {dq:e}; {} footsteps; returned pass max {:.3} mm",
        p.len(), p.len() as f64 * dt, p.footsteps().len(), 1e3 * p.returned_stats().max_error);
    assert!(dq == 0.0, "{dq}");
    // C2 at every join: the one-sample change of the joint accelerations across a
    // connection is of the order of the changes on either side of it (a jump would stand
    // out; the factor 3 allows the jerk to vary over three samples). A join on the first
    // sample of a single support is not compared: the swing's quintic starts there with a
    // step of its jerk (C2, not C3), which this ratio cannot tell from a jump; the join's
    // continuity at any sample is `regen_support::assert_continuous`'s, in the regeneration
    // tests.
    let step = |k: usize| {
        (6..nv)
            .map(|i| (accelerations[k * nv + i] - accelerations[(k - 1) * nv + i]).abs())
            .fold(0.0f64, f64::max)
    };
    let mut worst_ratio: f64 = 0.0;
    let mut compared = 0;
    for &k in w.connections() {
        if k < 2 || k + 1 >= p.len() || p.phase()[k - 1] != p.phase()[k] {
            continue;
        }
        compared += 1;
        let around = step(k - 1).max(step(k + 1));
        let ratio = step(k) / (around + 1e-9);
        worst_ratio = worst_ratio.max(ratio);
        assert!(ratio < 3.0, "join at {k}: {} vs {around} around", step(k));
    }
    println!(
        "{} joins, {compared} inside a single support; largest acceleration change across one / beside it {worst_ratio:.2}",
        w.connections().len()
    );
    assert!(compared >= 5, "{compared}");
    // Ends standing: the last second at rest.
    let last = p.len() - 1;
    let vmax_end = p.v_at(last).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let g2 = generator(config());
    let regular = g2
        .generate(&scenario("regular").base_command().unwrap().into())
        .unwrap();
    let vreg = regular
        .v_at(regular.len() - 1)
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "last sample |v| {vmax_end:e} (regular walk {vreg:e}), last footsteps {:?}",
        &p.footsteps()[p.footsteps().len() - 2..]
    );
    assert!(vmax_end <= 2.0 * vreg, "{vmax_end} vs {vreg}");
    assert!(changes >= 6);
}

/// The walker's streamed samples are a whole regeneration's to round-off: the same
/// connection and command through `Generator::regenerate` give the same q. The two differ
/// in how the correction passes sum their preview window (per sample against the backward
/// recursion, `tests/regen_streamed.rs`), whose round-off grows through the five passes
/// (measured 1.8e-9 rad); 1e-8 is far below anything physical.
#[test]
fn the_walkers_samples_equal_a_whole_regeneration() {
    let g = Arc::new(generator(config()));
    let first = VelocityCommand::new(0.12, 0.0);
    let mut w = Walker::new(Arc::clone(&g), &Command::Velocity(first, Side::Right)).expect("start");
    let before = w.pattern().clone();
    w.advance(230).expect("advance");
    let c = VelocityCommand::new(0.2, 0.2);
    let cp = w.set_velocity(c).expect("set");
    // Finish the stream: hand out everything up to the next re-plan only.
    let mut got = Vec::new();
    let end = w.pattern().len();
    let k = cp.sample;
    let s = w.advance(60).expect("advance");
    got.extend_from_slice(s.q());
    let whole = g
        .regenerate(
            &before,
            Connection::At(cp.time),
            &Command::Velocity(c, cp.swing),
        )
        .expect("whole");
    let nq = whole.nq;
    let d = got
        .iter()
        .zip(&whole.q[230 * nq..290 * nq])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f64, f64::max);
    println!(
        "connection sample {k}, pattern {end} samples; streamed vs whole q {d:e}; passes {} vs {}",
        w.pattern().passes.len(),
        whole.passes.len()
    );
    assert!(d < 1e-8, "{d}");
}
