//! The filter's convergence table over the seeded random sets of issue 16 (300 uniform and
//! 300 per-step walks on gaitbot, 100 walks on TALOS when it is installed, 100 random
//! regenerations on gaitbot), in the default and the real-time setting (2 passes, no pass 0,
//! pass 1 thinned to 30 ms). Prints the table of `BENCHMARKS.md` and the commands that did
//! not converge.
//!
//! ```text
//! cargo run --release -p gait-benches --example convergence [-- SCALE]
//! ```
//! `SCALE` (default 1) multiplies the set sizes (0.1 for a quick look); `GAIT_MAX_PASSES`
//! overrides the default setting's `max_passes`, `GAIT_LIST=1` lists every miss.

use gait_benches::convergence::{regenerations, walks, Kind, SetResult, HEADER};
use gait_benches::multibody::{gaitbot_toml, talos_robot};
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;

fn realtime() -> GeneratorConfig {
    let mut c = GeneratorConfig::default();
    c.filter.max_passes = 2;
    c.filter.evaluate_unfiltered = false;
    c.filter.intermediate_spacing = 0.03;
    c
}

fn list(name: &str, set: &SetResult, max: usize) {
    let missed: Vec<_> = set.outcomes.iter().filter(|(_, o)| !o.converged).collect();
    for (label, o) in missed.iter().take(max) {
        println!(
            "  {name} not converged: {:.2} mm after {} passes (best {:.2} mm): {label}",
            1e3 * o.error,
            o.passes,
            1e3 * o.best
        );
    }
    for (label, e) in set.failed.iter().take(max) {
        println!("  {name} failed: {e}: {label}");
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scale: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(1.0);
    let n = |k: usize| ((k as f64 * scale).round() as usize).max(1);
    let gaitbot = Robot::load(gaitbot_toml())?;
    let talos = talos_robot().transpose()?;
    let verbose = std::env::var_os("GAIT_LIST").is_some();
    let mut default = GeneratorConfig::default();
    if let Some(p) = std::env::var_os("GAIT_MAX_PASSES") {
        default.filter.max_passes = p.to_string_lossy().parse()?;
    }
    for (setting, config) in [("default", default), ("real time", realtime())] {
        println!("\n{setting}\n{HEADER}");
        let g = Generator::new(&gaitbot, config)?;
        let mut sets = vec![
            ("gaitbot uniform", walks(&g, Kind::Uniform, n(300), 1)),
            ("gaitbot per step", walks(&g, Kind::PerStep, n(300), 2)),
            ("gaitbot regenerations", regenerations(&g, n(100), 3)?),
        ];
        if let Some(t) = &talos {
            let g = Generator::new(t, config)?;
            sets.push(("TALOS per step", walks(&g, Kind::PerStep, n(100), 4)));
        }
        for (name, set) in &sets {
            println!("{}", set.row(name));
        }
        for (name, set) in &sets {
            list(name, set, if verbose { usize::MAX } else { 5 });
        }
    }
    Ok(())
}
