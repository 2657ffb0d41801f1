//! Regeneration from the sudden-stop connection point (paper 6.2): 140 ms before the right
//! foot lands at step 6 of the regular walk, stop and back out. Measures
//! `Generator::regenerate_into` (stage 1 from the state, stage 2 over the regenerated samples
//! with the default five filter passes, and in the real-time settings), with `generate_into`
//! of the whole walk for scale, and the streamed regeneration (`Generator::regenerate_start`)
//! until its first 10 samples are final.
//!
//! `cargo bench -p gait-benches --bench regenerate`
//!
//! # Results
//! Medians of criterion (20 samples), release profile, gaitbot, 10 ms sampling.
//!
//! | date | machine | regenerate, 5 passes + pass 0 (855 samples) | regenerate, 2 passes, no pass 0 | generate (2268 samples, 5 passes + pass 0) |
//! |---|---|---|---|---|
//! | 2026-12-13 | 2 cores shared with other builds (load 4) | 39.9 ms | 19.7 ms (with pass 0) | 103.5 ms |
//! | 2026-12-13, round 2 | the same, load ~0.9 | 10.0 ms | 3.54 ms | 26.3 ms |
//! | 2026-12-14, round 3 | the same, load ~1 | 10.7 ms | 3.59 ms | 27.0 ms |
//! | 2026-12-14, round 3, IK by components | the same, load ~0.8 | 7.87 ms | 2.71 ms | 21.3 ms |
//!
//! Round 3, the real-time setting (intermediate passes every 30 ms), with the IK by
//! components: whole 2.09 ms (2 passes), 2.48 ms (3); streamed until the first 10 samples
//! are final 0.433 ms (2), 0.780 ms (3).
//!
//! Stage 1 is a few microseconds of it; the cost is the whole-body state and multibody ZMP of
//! every regenerated sample in every pass (about 2 us each in round 2: 855 samples x 2 to 6
//! evaluations), so it scales with the regenerated samples and the passes, like `generate`.
//! The spread over random connection points: `examples/bench_regenerate.rs`.
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gait_benches::sudden_stop_command;
use gait_core::command::Command;
use gait_core::filter::FilterConfig;
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::regen::Connection;
use gait_core::robot::Robot;
use gait_core::stage1::{Side, WalkCommand};
use std::hint::black_box;

fn robot() -> Robot {
    let path = format!("{}/../models/gaitbot.toml", env!("CARGO_MANIFEST_DIR"));
    Robot::load(path).expect("bundled robot")
}

fn bench(c: &mut Criterion) {
    let robot = robot();
    let regular: Command = WalkCommand::uniform(14, 0.15, 0.19, 0.082).into();
    let stop: Command = sudden_stop_command(Side::Right).into();
    let at = Connection::BeforeTouchdown {
        step: 6,
        seconds: 0.14,
    };
    let mut group = c.benchmark_group("regenerate");
    group.sample_size(20);
    // The default (five passes, pass 0 evaluated), two passes without pass 0, and the
    // real-time setting (the same with pass 1 evaluated every 30 ms), with three passes too;
    // whole, and streamed until the first 10 samples (100 ms) after the join are final.
    for (passes, pass0, spacing, label) in [
        (5, true, 0.0, ""),
        (2, false, 0.0, "_no_pass0"),
        (2, false, 0.03, "_real_time"),
        (3, false, 0.03, "_real_time"),
    ] {
        let config = GeneratorConfig {
            filter: FilterConfig {
                max_passes: passes,
                evaluate_unfiltered: pass0,
                intermediate_spacing: spacing,
                ..FilterConfig::default()
            },
            ..GeneratorConfig::default()
        };
        let g = Generator::new(&robot, config).expect("generator");
        let (mut ws, mut old) = (g.new_workspace(), g.new_pattern());
        g.generate_into(&mut ws, &regular, &mut old)
            .expect("regular walk");
        let mut new = g.new_pattern();
        g.regenerate_into(&mut ws, &old, at, &stop, &mut new)
            .expect("stop");
        let samples = new.len() - new.connection.map_or(0, |c| c.sample);
        group.throughput(Throughput::Elements(samples as u64));
        group.bench_function(format!("sudden_stop_{passes}_passes{label}"), |b| {
            b.iter(|| {
                g.regenerate_into(&mut ws, black_box(&old), at, black_box(&stop), &mut new)
                    .expect("stop")
            })
        });
        if spacing > 0.0 {
            let k_c = g.connection_point(&old, at).expect("connection").sample;
            group.throughput(Throughput::Elements(10));
            group.bench_function(
                format!("sudden_stop_{passes}_passes{label}_streamed_first_10"),
                |b| {
                    b.iter(|| {
                        g.regenerate_start(
                            &mut ws,
                            black_box(&old),
                            at,
                            black_box(&stop),
                            &mut new,
                            k_c + 10,
                        )
                        .expect("stop")
                    })
                },
            );
        }
        if passes == 5 {
            group.throughput(Throughput::Elements(old.len() as u64));
            group.bench_function("generate_regular", |b| {
                b.iter(|| {
                    g.generate_into(&mut ws, black_box(&regular), &mut old)
                        .expect("walk")
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
