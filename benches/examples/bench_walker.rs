//! Times the online walker (issue 15): command change to first new sample ready
//! (`Walker::set_velocity`, which returns once the first regenerated sample is final), and the
//! cost per sample of `Walker::advance`, over a seeded joystick session on gaitbot. Prints one
//! JSON object (quoted in `BENCHMARKS.md`).
//!
//! ```text
//! cargo run --release -p gait-benches --example bench_walker -- [--changes 200] [--passes 5] [--seed 1] [--real-time]
//! ```
//!
//! `--real-time`: the real-time setting (pass 0 not evaluated, pass 1 every 30 ms; with
//! `--passes 2` the setting of the other benchmarks); otherwise the default filter with
//! `--passes` passes.
//!
//! The session: the walker starts walking at 0.1 m/s; every 0.3 to 1.5 s (uniform) of handed
//! out samples a new velocity (`vx` in [-0.1, 0.2] m/s, `yaw_rate` in [-0.3, 0.3] rad/s) is
//! set, until `--changes` changes have been timed; the walker's own re-plans at each new
//! single support are part of `advance`'s cost. A walk longer than the generator's buffers
//! is restarted from standing (not timed). `set` includes advancing the stream under way to
//! the connection.

use std::sync::Arc;
use std::time::Instant;

use gait_benches::multibody::{gaitbot_toml, Rng};
use gait_core::command::{Command, Side, VelocityCommand};
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::walker::Walker;

fn arg(name: &str, default: f64) -> f64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn main() -> Result<(), gait_core::Error> {
    let changes = arg("--changes", 200.0) as usize;
    let passes = arg("--passes", 5.0) as usize;
    let mut rng = Rng::new(arg("--seed", 1.0) as u64);
    let robot = Robot::load(gaitbot_toml())?;
    let mut config = GeneratorConfig {
        max_duration: 120.0,
        max_steps: 160,
        ..GeneratorConfig::default()
    };
    config.filter.max_passes = passes;
    let real_time = std::env::args().any(|a| a == "--real-time");
    if real_time {
        config.filter.evaluate_unfiltered = false;
        config.filter.intermediate_spacing = 0.03;
    }
    let g = Arc::new(Generator::new(&robot, config)?);
    let start = Command::Velocity(VelocityCommand::new(0.1, 0.0), Side::Left);
    let mut w = Walker::new(Arc::clone(&g), &start)?;
    let (mut set_times, mut refused) = (Vec::new(), 0usize);
    let (mut advance_time, mut advanced) = (0.0f64, 0usize);
    let mut next = 1.0;
    let dt = g.config().dt;
    while set_times.len() < changes {
        let t = w.cursor() as f64 * dt;
        if t > 100.0 {
            w = Walker::new(Arc::clone(&g), &start)?;
            next = 1.0;
            continue;
        }
        if t >= next {
            let c = VelocityCommand::new(rng.uniform(-0.1, 0.2), rng.uniform(-0.3, 0.3));
            let t0 = Instant::now();
            let r = w.set_velocity(c);
            let e = t0.elapsed().as_secs_f64();
            match r {
                Ok(_) => set_times.push(e),
                Err(_) => refused += 1,
            }
            next = t + rng.uniform(0.3, 1.5);
        }
        let t0 = Instant::now();
        let s = w.advance(1)?;
        let n = s.len();
        advance_time += t0.elapsed().as_secs_f64();
        advanced += n;
        if n == 0 {
            w = Walker::new(Arc::clone(&g), &start)?;
            next = 1.0;
        }
    }
    set_times.sort_by(f64::total_cmp);
    println!(
        "{{\"robot\": \"gaitbot\", \"reach_stride_m\": {:.3}, \"passes\": {passes}, \"real_time\": {real_time}, \"changes\": {}, \"refused\": {refused}, \
         \"set_median_ms\": {:.3}, \"set_p90_ms\": {:.3}, \"set_worst_ms\": {:.3}, \
         \"advance_per_sample_us\": {:.2}}}",
        g.reach_stride(),
        set_times.len(),
        1e3 * percentile(&set_times, 0.5),
        1e3 * percentile(&set_times, 0.9),
        1e3 * set_times.last().copied().unwrap_or(f64::NAN),
        1e6 * advance_time / advanced.max(1) as f64
    );
    Ok(())
}
