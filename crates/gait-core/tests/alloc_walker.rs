//! After construction, the online walker allocates nothing: a velocity walk's command changes,
//! its re-plans at every single support and the samples it hands out, counted with a global
//! allocator (this binary holds only this test).

mod counting_alloc;
mod regen_support;

use std::sync::Arc;

use counting_alloc::calls;

use gait_core::command::{Command, Side, VelocityCommand};
use gait_core::generator::GeneratorConfig;
use gait_core::walker::Walker;

#[test]
fn the_walker_allocates_nothing_after_construction() {
    // Everything that may allocate happens here: robot, generator, walker (its patterns and
    // workspace, and the first pattern).
    let g = Arc::new(regen_support::generator(GeneratorConfig {
        max_duration: 60.0,
        ..GeneratorConfig::default()
    }));
    let start = Command::Velocity(VelocityCommand::new(0.1, 0.0), Side::Left);
    let mut w = Walker::new(Arc::clone(&g), &start).expect("start");
    let commands = [
        VelocityCommand::new(0.15, 0.2),
        VelocityCommand::new(0.05, -0.25),
        VelocityCommand::new(-0.08, 0.1),
        VelocityCommand::new(0.12, 0.0),
    ];
    let before = calls();
    let mut handed = 0;
    for (i, c) in commands.iter().enumerate() {
        // 2.5 s of samples, then the next command.
        for _ in 0..25 {
            handed += w.advance(10).expect("advance").len();
        }
        w.set_velocity(*c)
            .unwrap_or_else(|e| panic!("command {i}: {e}"));
    }
    w.stop().expect("stop");
    while !w.finished() {
        handed += w.advance(100).expect("advance").len();
    }
    let during = calls() - before;
    println!(
        "{handed} samples handed out, {} joins: {during} allocations",
        w.connections().len()
    );
    assert_eq!(during, 0);
    assert!(w.connections().len() >= 8);
}
