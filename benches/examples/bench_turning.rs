//! Times turning walks against the straight one in the real-time setting (two passes, pass 0
//! not evaluated, pass 1 evaluated every 30 ms), issue 14's benchmarks: `generate_into` of the
//! bundled `regular`, `walk_and_turn` and `circle` scenarios per 10 s of pattern (median over
//! rounds that alternate the three, so that a change of the machine's load hits all alike),
//! and the streamed `regen_turn` until its first 100 ms after the join are final
//! (`regenerate_start`), with the `step_change` regeneration of the same connection beside it.
//!
//! ```text
//! cargo run --release -p gait-benches --example bench_turning -- [ROUNDS]
//! ```

use std::hint::black_box;
use std::time::Instant;

use gait_core::command::Command;
use gait_core::filter::FilterConfig;
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::scenario::Scenario;

fn path(rel: &str) -> String {
    format!("{}/../{rel}", env!("CARGO_MANIFEST_DIR"))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(15);
    let robot = Robot::load(path("models/gaitbot.toml")).expect("gaitbot");
    let config = GeneratorConfig {
        filter: FilterConfig {
            max_passes: 2,
            evaluate_unfiltered: false,
            intermediate_spacing: 0.03,
            ..FilterConfig::default()
        },
        ..GeneratorConfig::default()
    };
    let g = Generator::new(&robot, config).expect("generator");
    let mut ws = g.new_workspace();
    let mut out = g.new_pattern();
    let walks: Vec<(&str, Command)> = ["regular", "walk_and_turn", "circle"]
        .iter()
        .map(|name| {
            let s = Scenario::load(path(&format!("scenarios/{name}.toml"))).expect("scenario");
            (*name, s.base_command().expect("command").into())
        })
        .collect();
    let mut times = vec![Vec::new(); walks.len()];
    let mut durations = vec![0.0; walks.len()];
    for _ in 0..rounds {
        for (i, (_, command)) in walks.iter().enumerate() {
            let t0 = Instant::now();
            g.generate_into(&mut ws, black_box(command), &mut out)
                .expect("walk");
            times[i].push(t0.elapsed().as_secs_f64());
            durations[i] = out.t().last().copied().unwrap_or(0.0);
        }
    }
    let straight = median(times[0].clone()) / durations[0] * 10.0;
    for (i, (name, _)) in walks.iter().enumerate() {
        let per_10s = median(times[i].clone()) / durations[i] * 10.0;
        println!(
            "{name}: {:.1} s of pattern, {:.2} ms per 10 s of pattern (median of {rounds}), {:+.1} % against regular",
            durations[i],
            1e3 * per_10s,
            100.0 * (per_10s / straight - 1.0)
        );
    }
    // Streamed regenerations: the first 10 samples (100 ms) after the join final.
    for name in ["regen_turn", "step_change"] {
        let s = Scenario::load(path(&format!("scenarios/{name}.toml"))).expect("scenario");
        let old = g
            .generate(&s.base_command().expect("base").into())
            .expect("base");
        let r = &s.regenerate[0];
        let cp = g.connection_point(&old, r.connection).expect("connection");
        let command: Command = r
            .walk
            .command(cp.swing, "regenerate[0].walk")
            .expect("walk")
            .into();
        let mut new = g.new_pattern();
        let mut t = Vec::new();
        for _ in 0..rounds.max(5) * 4 {
            let t0 = Instant::now();
            g.regenerate_start(
                &mut ws,
                black_box(&old),
                r.connection,
                &command,
                &mut new,
                cp.sample + 10,
            )
            .expect("regenerate");
            t.push(t0.elapsed().as_secs_f64());
        }
        println!(
            "{name}: streamed, first 100 ms after the join ready in {:.3} ms (median of {})",
            1e3 * median(t.clone()),
            t.len()
        );
    }
}
