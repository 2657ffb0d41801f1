//! Planning into a plan that has grown (or was made with enough capacity) allocates nothing.
//! Counts allocation calls with a global allocator; this binary holds only this test.

use gait_core::stage1::{Planner, Stage1Config, Stage1Plan, WalkCommand};
mod counting_alloc;

use counting_alloc::calls;

#[test]
fn stage1_plan_into_allocates_nothing_once_sized() {
    let planner = Planner::new(Stage1Config::default()).expect("config");
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
    let shorter = WalkCommand::uniform(9, 0.12, 0.2, 0.1);

    // A plan with enough capacity: the first call allocates nothing.
    let mut sized = Stage1Plan::with_capacity(2100, 14);
    let before = calls();
    planner.plan_into(&command, &mut sized).expect("plan");
    assert_eq!(calls() - before, 0, "first call with capacity");
    assert_eq!(sized.len(), 2057);

    // A default plan grows on the first call; later calls of at most that size reuse it.
    let mut grown = Stage1Plan::default();
    planner.plan_into(&command, &mut grown).expect("plan");
    let before = calls();
    for cmd in [&command, &shorter, &command] {
        planner.plan_into(cmd, &mut grown).expect("plan");
    }
    assert_eq!(calls() - before, 0, "repeated calls");
}
