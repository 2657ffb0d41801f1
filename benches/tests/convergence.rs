//! Issue 16's seeded random sets with the default settings (the table of `BENCHMARKS.md`,
//! `cargo run --release -p gait-benches --example convergence`): 300 uniform and 300 per-step
//! walks on gaitbot, 100 on TALOS, 100 random regenerations. About 10 s in a release build.
//!
//! What holds by construction and is asserted exactly: no pattern returns a pass worse than
//! the best it could return. What is measured, asserted as floors a point or two under the
//! figures of this seed so that a regression fails: the share converged to 1 mm (outside a
//! join window), the share within 3 mm, and the join windows' worst error. The issue's
//! target, 99 % converged, is met on TALOS, not on gaitbot: there every walk whose passes
//! all evaluate converges, and the misses are walks where a pass fails at a sample (a leg
//! out of reach, a negative contact force) or a nearly stretched knee answers with a
//! one-sample spike (docs/method.md); they are printed with their commands.

use gait_benches::convergence::{regenerations, walks, Kind, SetResult};
use gait_benches::multibody::{gaitbot_toml, talos_robot};
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;

fn check(name: &str, set: &SetResult, converged: f64, within3: f64, min_accepted: usize) {
    println!("{}", set.row(name));
    let n = set.outcomes.len();
    for (label, o) in set.outcomes.iter().filter(|(_, o)| !o.converged) {
        println!(
            "  {name} not converged: {:.2} mm (join {:.2} mm) after {} passes: {label}",
            1e3 * o.error,
            1e3 * o.join,
            o.passes
        );
    }
    for (label, e) in &set.failed {
        println!("  {name} failed: {e}: {label}");
    }
    assert!(n >= min_accepted, "{name}: {n} accepted");
    let worse: Vec<_> = set
        .outcomes
        .iter()
        .filter(|(_, o)| o.error.max(o.join.max(0.0)) > o.best)
        .collect();
    assert!(
        worse.is_empty(),
        "{name}: returned worse than the best: {worse:?}"
    );
    let share = |f: &dyn Fn(f64, f64) -> bool| {
        set.outcomes
            .iter()
            .filter(|(_, o)| f(o.error, o.join))
            .count() as f64
            / n as f64
    };
    let c = set.outcomes.iter().filter(|(_, o)| o.converged).count() as f64 / n as f64;
    let w = share(&|e, _| e <= 3e-3);
    assert!(c >= converged, "{name}: {c} converged, floor {converged}");
    assert!(w >= within3, "{name}: {w} within 3 mm, floor {within3}");
}

#[test]
fn random_sets_converge_or_return_their_best_pass() {
    let gaitbot = Robot::load(gaitbot_toml()).expect("gaitbot");
    let g = Generator::new(&gaitbot, GeneratorConfig::default()).expect("generator");
    // Measured with these seeds (default settings): 96.6 %, 90.6 %, 93.5 % converged;
    // 96.6 %, 90.6 %, 100 % within 3 mm.
    check(
        "gaitbot uniform",
        &walks(&g, Kind::Uniform, 300, 1),
        0.95,
        0.95,
        250,
    );
    check(
        "gaitbot per step",
        &walks(&g, Kind::PerStep, 300, 2),
        0.89,
        0.89,
        140,
    );
    let regen = regenerations(&g, 100, 3).expect("base walk");
    check("gaitbot regenerations", &regen, 0.9, 0.97, 25);
    // The join windows: the worst is 5.30 mm with this seed, the paper's 3 mm for most.
    let joins: Vec<f64> = regen.outcomes.iter().map(|(_, o)| o.join).collect();
    let within = joins.iter().filter(|j| **j <= 3e-3).count();
    let worst = joins.iter().copied().fold(0.0, f64::max);
    println!(
        "join windows within 3 mm: {within} of {}; worst {:.2} mm",
        joins.len(),
        1e3 * worst
    );
    assert!(
        worst < 5.4e-3 && 10 * within >= 7 * joins.len(),
        "{joins:?}"
    );
    match talos_robot() {
        Some(t) => {
            let t = t.expect("TALOS loads");
            let g = Generator::new(&t, GeneratorConfig::default()).expect("generator");
            // Measured: 100 % converged, 100 % within 3 mm.
            check(
                "TALOS per step",
                &walks(&g, Kind::PerStep, 100, 4),
                0.99,
                0.99,
                45,
            );
        }
        None => assert!(
            std::env::var_os("GAIT_REQUIRE_TALOS").is_none(),
            "TALOS URDF (example-robot-data) not found"
        ),
    }
}
