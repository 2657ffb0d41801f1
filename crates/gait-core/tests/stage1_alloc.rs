//! Planning into a plan that has grown (or was made with enough capacity) allocates nothing.
//! Counts allocation calls with a global allocator; this binary holds only this test.

use gait_core::stage1::{Planner, Stage1Config, Stage1Plan, WalkCommand};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static CALLS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        CALLS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        CALLS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stage1_plan_into_allocates_nothing_once_sized() {
    let planner = Planner::new(Stage1Config::default()).expect("config");
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
    let shorter = WalkCommand::uniform(9, 0.12, 0.2, 0.1);

    // A plan with enough capacity: the first call allocates nothing.
    let mut sized = Stage1Plan::with_capacity(2100, 14);
    let before = CALLS.load(Ordering::SeqCst);
    planner.plan_into(&command, &mut sized).expect("plan");
    assert_eq!(
        CALLS.load(Ordering::SeqCst) - before,
        0,
        "first call with capacity"
    );
    assert_eq!(sized.len(), 2057);

    // A default plan grows on the first call; later calls of at most that size reuse it.
    let mut grown = Stage1Plan::default();
    planner.plan_into(&command, &mut grown).expect("plan");
    let before = CALLS.load(Ordering::SeqCst);
    for cmd in [&command, &shorter, &command] {
        planner.plan_into(cmd, &mut grown).expect("plan");
    }
    assert_eq!(CALLS.load(Ordering::SeqCst) - before, 0, "repeated calls");
}
