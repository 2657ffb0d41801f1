//! After construction, goal commands allocate nothing: their layouts, the goal solver's
//! re-plans, the detour and a goal regeneration work in the workspace (counted with a global
//! allocator; this binary holds only this test).

mod counting_alloc;
mod regen_support;

use counting_alloc::calls;

use gait_core::command::{Command, GoalCommand, Side, WalkCommand};
use gait_core::generator::GeneratorConfig;
use gait_core::regen::Connection;

#[test]
fn goals_allocate_nothing_after_construction() {
    let g = regen_support::generator(GeneratorConfig::default());
    let mut ws = g.new_workspace();
    let mut old = g.new_pattern();
    let mut new = g.new_pattern();
    let regular = Command::from(WalkCommand::uniform(14, 0.15, 0.19, 0.082));
    let goals = [
        Command::Goal(GoalCommand::new(2.0, 1.0, 1.0), Side::Left),
        // On the spot: the detour (`command::goal`).
        Command::Goal(GoalCommand::new(0.0, 0.0, 1.5), Side::Right),
        Command::Goal(GoalCommand::new(-1.0, 0.5, -2.0), Side::Left),
    ];
    let onwards = Command::Goal(GoalCommand::new(2.5, -0.5, 0.5), Side::Left);
    let at = Connection::BeforeTouchdown {
        step: 6,
        seconds: 0.14,
    };
    g.generate_into(&mut ws, &regular, &mut old)
        .expect("regular walk");
    let before = calls();
    for _ in 0..2 {
        for goal in &goals {
            g.generate_into(&mut ws, goal, &mut new).expect("goal");
        }
        g.generate_into(&mut ws, &regular, &mut old)
            .expect("regular walk");
        g.regenerate_into(&mut ws, &old, at, &onwards, &mut new)
            .expect("goal regeneration");
    }
    assert_eq!(calls() - before, 0, "goals allocated");
}
