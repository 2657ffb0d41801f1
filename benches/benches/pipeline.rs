//! The whole generator and its parts on the regular walk (paper 6.1): full generation at
//! 10 ms and 1 ms sampling on the bundled humanoid and TALOS, with and without pass 0 and in
//! the real-time setting, stage 1 alone, the Riccati gains, one preview pass; and the sweeps
//! that show how the cost grows: pattern length (4 to 32 steps) and preview horizon (0.4 to
//! 3.2 s).
//!
//! Run: `cargo bench -p gait-benches --bench pipeline` (on a quiet core:
//! `taskset -c 1 cargo bench ...`). Throughput is in samples of pattern. Results and their
//! reading: `BENCHMARKS.md` at the repository root.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use gait_benches::multibody::{gaitbot_toml, talos_robot, Rng};
use gait_core::command::Command;
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::preview::{
    preview_track_into, CartState, PreviewConfig, PreviewGains, PreviewState, PreviewSum,
};
use gait_core::robot::Robot;
use gait_core::stage1::{Stage1Plan, WalkCommand};
use std::hint::black_box;
use std::time::Duration;

/// The regular command of the paper with `steps` steps.
fn regular(steps: usize) -> Command {
    WalkCommand::uniform(steps, 0.15, 0.19, 0.082).into()
}

/// The bench configuration: two filter passes (the paper's "two iterations").
fn config(dt: f64, horizon: f64) -> GeneratorConfig {
    let mut c = GeneratorConfig {
        dt,
        ..GeneratorConfig::default()
    };
    c.filter.max_passes = 2;
    c.filter.horizon = horizon;
    // Room for the 32-step walk of the sweep (about 45 s).
    c.max_duration = 80.0;
    c
}

fn robots() -> Vec<(&'static str, Robot)> {
    let mut out = Vec::new();
    match Robot::load(gaitbot_toml()) {
        Ok(r) => out.push(("gaitbot", r)),
        Err(e) => eprintln!("gaitbot not loaded: {e}"),
    }
    match talos_robot() {
        Some(Ok(r)) => out.push(("talos", r)),
        Some(Err(e)) => eprintln!("TALOS not loaded: {e}"),
        None => eprintln!("note: TALOS (example-robot-data) not found, its benches are skipped"),
    }
    out
}

fn generate(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(4));
    for (name, robot) in robots() {
        // With pass 0 (the default, its error reported), without (two whole-body evaluations
        // per sample instead of three), and the real-time setting: without pass 0 and with
        // pass 1 evaluated every 30 ms (`intermediate_spacing`).
        for dt in [0.01, 0.001] {
            for (pass0, spacing, label) in [
                (true, 0.0, ""),
                (false, 0.0, "_no_pass0"),
                (false, 0.03, "_real_time"),
            ] {
                let mut cfg = config(dt, 1.6);
                cfg.filter.evaluate_unfiltered = pass0;
                cfg.filter.intermediate_spacing = spacing;
                let Ok(generator) = Generator::new(&robot, cfg) else {
                    continue;
                };
                let (mut workspace, mut pattern) =
                    (generator.new_workspace(), generator.new_pattern());
                let command = regular(14);
                if generator
                    .generate_into(&mut workspace, &command, &mut pattern)
                    .is_err()
                {
                    eprintln!("{name}: the regular walk failed at dt = {dt}");
                    continue;
                }
                group.throughput(Throughput::Elements(pattern.len() as u64));
                let id = BenchmarkId::new(name, format!("dt{}ms{label}", dt * 1e3));
                group.bench_function(id, |b| {
                    b.iter(|| {
                        black_box(
                            generator
                                .generate_into(&mut workspace, &command, &mut pattern)
                                .is_ok(),
                        )
                    })
                });
            }
        }
    }
    group.finish();
}

fn sweeps(c: &mut Criterion) {
    let Ok(robot) = Robot::load(gaitbot_toml()) else {
        return;
    };
    let mut group = c.benchmark_group("sweep_steps");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    for steps in [4, 8, 16, 32] {
        let Ok(generator) = Generator::new(&robot, config(0.01, 1.6)) else {
            return;
        };
        let (mut workspace, mut pattern) = (generator.new_workspace(), generator.new_pattern());
        let command = regular(steps);
        if generator
            .generate_into(&mut workspace, &command, &mut pattern)
            .is_err()
        {
            continue;
        }
        group.throughput(Throughput::Elements(pattern.len() as u64));
        group.bench_function(BenchmarkId::from_parameter(steps), |b| {
            b.iter(|| {
                black_box(
                    generator
                        .generate_into(&mut workspace, &command, &mut pattern)
                        .is_ok(),
                )
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("sweep_horizon");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(3));
    for horizon in [0.4, 0.8, 1.6, 3.2] {
        // The rest time follows the horizon (a pass must start at rest a horizon ahead).
        let mut cfg = config(0.01, horizon);
        cfg.rest_time = horizon.max(1.6);
        let Ok(generator) = Generator::new(&robot, cfg) else {
            return;
        };
        let (mut workspace, mut pattern) = (generator.new_workspace(), generator.new_pattern());
        let command = regular(14);
        if generator
            .generate_into(&mut workspace, &command, &mut pattern)
            .is_err()
        {
            continue;
        }
        group.throughput(Throughput::Elements(pattern.len() as u64));
        group.bench_function(BenchmarkId::from_parameter(horizon), |b| {
            b.iter(|| {
                black_box(
                    generator
                        .generate_into(&mut workspace, &command, &mut pattern)
                        .is_ok(),
                )
            })
        });
    }
    group.finish();
}

fn parts(c: &mut Criterion) {
    let Ok(robot) = Robot::load(gaitbot_toml()) else {
        return;
    };
    let mut group = c.benchmark_group("parts");
    // Stage 1 alone, 10 ms sampling.
    let gen_config = config(0.01, 1.6);
    if let Ok(generator) = Generator::new(&robot, gen_config) {
        let planner = generator.planner();
        let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
        let mut plan = Stage1Plan::with_capacity(8000, 64);
        if planner.plan_into(&command, &mut plan).is_ok() {
            group.throughput(Throughput::Elements(plan.len() as u64));
            group.bench_function("stage1/dt10ms", |b| {
                b.iter(|| black_box(planner.plan_into(&command, &mut plan).is_ok()))
            });
        }
    }
    // Riccati solution and gains (construction, once per generator).
    let preview = PreviewConfig {
        dt: 0.01,
        com_height: robot.com_height(),
        ..PreviewConfig::default()
    };
    group.throughput(Throughput::Elements(1));
    group.bench_function("riccati_gains/dt10ms_1.6s", |b| {
        b.iter(|| black_box(PreviewGains::new(black_box(&preview)).is_ok()))
    });
    // One cart-table preview pass over a seeded 2300-sample reference, per sum.
    if let Ok(gains) = PreviewGains::new(&preview) {
        let mut rng = Rng::new(5);
        let mut level = 0.0;
        let reference: Vec<f64> = (0..2300)
            .map(|k| {
                if k % 80 == 0 {
                    level += rng.uniform(-0.1, 0.1);
                }
                level
            })
            .collect();
        let mut out = vec![CartState::default(); reference.len()];
        group.throughput(Throughput::Elements(reference.len() as u64));
        for sum in [
            PreviewSum::Windowed,
            PreviewSum::Recursive,
            PreviewSum::WindowedRecursive,
        ] {
            group.bench_function(format!("preview_pass/{sum:?}"), |b| {
                b.iter(|| {
                    let start = PreviewState::at_rest(&gains, 0.0, sum);
                    black_box(preview_track_into(&gains, &reference, start, sum, &mut out).is_ok())
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, generate, sweeps, parts);
criterion_main!(benches);
