//! After construction, generating and regenerating allocate nothing: counts allocation
//! *calls* with a global allocator (this binary holds only this test), on the first and on
//! repeated calls of `generate_into`, `regenerate_into` and the streamed regeneration.

mod counting_alloc;
mod regen_support;

use counting_alloc::calls;

use gait_core::command::Command;
use gait_core::generator::GeneratorConfig;
use gait_core::regen::Connection;
use gait_core::stage1::{Side, StepCommand, WalkCommand};

#[test]
fn generate_and_regenerate_allocate_nothing_after_construction() {
    check(GeneratorConfig::default(), "default");
    // The real-time setting: no pass 0, two passes, pass 1 evaluated every 30 ms.
    let mut real_time = GeneratorConfig::default();
    real_time.filter.max_passes = 2;
    real_time.filter.evaluate_unfiltered = false;
    real_time.filter.intermediate_spacing = 0.03;
    check(real_time, "real time");
}

fn check(config: GeneratorConfig, label: &str) {
    // Everything that may allocate happens here: robot, generator, workspace, pattern
    // buffers, commands.
    let g = regen_support::generator(config);
    let mut ws = g.new_workspace();
    let mut old = g.new_pattern();
    let mut new = g.new_pattern();
    let mut again = g.new_pattern();
    let regular = Command::from(WalkCommand::uniform(14, 0.15, 0.19, 0.082));
    let shorter = Command::from(WalkCommand::uniform(9, 0.12, 0.2, 0.1));
    let mut stop = WalkCommand {
        first_swing: Side::Right,
        steps: vec![StepCommand::new(-0.15, 0.19, -0.082); 4],
    };
    stop.steps[0] = StepCommand::new(0.20, 0.19, 0.0).with_apex_offset(-0.02);
    let stop = Command::from(stop);
    let mut change = WalkCommand::uniform(8, 0.15, 0.19, 0.082);
    change.steps[0].length = 0.22;
    let change = Command::from(change);
    let at = Connection::BeforeTouchdown {
        step: 6,
        seconds: 0.14,
    };
    let late = Connection::At(14.0);
    let tail = |first_swing| {
        Command::from(WalkCommand {
            first_swing,
            ..WalkCommand::uniform(2, -0.15, 0.19, -0.082)
        })
    };
    let tails = [tail(Side::Left), tail(Side::Right)];

    let before = calls();
    g.generate_into(&mut ws, &regular, &mut old)
        .expect("regular walk");
    assert_eq!(calls() - before, 0, "{label}: first generate_into");
    // The counted call filled the pattern's inverse dynamics (torques, sole wrenches, CoPs,
    // the effort check): they are part of what allocates nothing.
    let nj = old.dynamics.nj;
    assert_eq!(old.dynamics.tau.len(), old.len() * nj);
    assert!(
        old.dynamics.tau.iter().any(|t| t.abs() > 1.0),
        "{label}: no torques"
    );
    assert!(old.dynamics.left_wrench.iter().any(|&f| f > 100.0));

    let before = calls();
    g.regenerate_into(&mut ws, &old, at, &stop, &mut new)
        .expect("sudden stop");
    assert_eq!(calls() - before, 0, "{label}: first regenerate_into");

    let before = calls();
    for _ in 0..2 {
        g.generate_into(&mut ws, &shorter, &mut again)
            .expect("shorter walk");
        g.generate_into(&mut ws, &regular, &mut old)
            .expect("regular walk");
        g.regenerate_into(&mut ws, &old, at, &change, &mut new)
            .expect("step change");
        g.regenerate_into(&mut ws, &old, at, &stop, &mut new)
            .expect("sudden stop");
        // A chained regeneration, and a refused one.
        let cp = g.connection_point(&new, late).expect("connection");
        let tail = &tails[usize::from(cp.swing == Side::Right)];
        g.regenerate_into(&mut ws, &new, late, tail, &mut again)
            .expect("chained regeneration");
        assert!(g
            .regenerate_into(&mut ws, &old, Connection::At(-1.0), &stop, &mut again)
            .is_err());
        // Streamed: the first samples, then the rest in chunks.
        let mut ready = g
            .regenerate_start(&mut ws, &old, at, &stop, &mut new, 0)
            .expect("streamed sudden stop");
        while ready < new.len() {
            ready = g
                .regenerate_until(&mut ws, &old, &mut new, ready + 25)
                .expect("streamed continuation");
        }
    }
    assert_eq!(calls() - before, 0, "{label}: repeated calls");
    assert_eq!(new.dynamics.tau.len(), new.len() * new.dynamics.nj);
    assert!(new.dynamics.right_wrench.iter().any(|&f| f > 100.0));
}

/// A walk longer than the buffers (`max_duration`) is refused by stage 1 before it samples the
/// plan (the planner's sample limit is the generator's capacity), as the generator's
/// `max_duration` limit, and without allocating: before, stage 1 sampled up to its own limit
/// of 10^7 samples into the workspace's plan (gigabytes) and the generator refused afterwards.
#[test]
fn a_walk_longer_than_the_buffers_is_refused_before_it_is_sampled() {
    let config = GeneratorConfig {
        max_duration: 8.0,
        ..GeneratorConfig::default()
    };
    let g = regen_support::generator(config);
    let mut ws = g.new_workspace();
    let mut pattern = g.new_pattern();
    // 40 steps of about 0.6 s: some 26 s of walking against 8 s of buffers.
    let long = Command::from(WalkCommand::uniform(40, 0.15, 0.19, 0.082));
    let before = calls();
    let e = g
        .generate_into(&mut ws, &long, &mut pattern)
        .expect_err("longer than max_duration");
    assert_eq!(calls() - before, 0, "the refused walk allocated");
    assert!(
        matches!(
            e,
            gait_core::Error::Limit(gait_core::generator::LimitError::Duration { .. })
        ),
        "{e:?}"
    );
    let message = e.to_string();
    assert!(message.contains("max_duration = 8 s"), "{message}");
}
