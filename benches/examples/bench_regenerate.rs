//! Times `Generator::regenerate_into` without criterion: from the `sudden_stop` connection
//! point (paper 6.2) and from many random connection points of the regular walk, and prints
//! one JSON object (read by `benches/compare.py` and quoted in `BENCHMARKS.md`).
//!
//! ```text
//! cargo run --release -p gait-benches --example bench_regenerate -- \
//!     [--passes 2] [--pass0 0] [--intermediate-spacing 0] [--stream 0] [--points 1000] [--reps 20] [--seed 1]
//! ```
//!
//! The random points: connection times uniform over the regular walk, each with the sudden
//! stop's command (stop the step in progress 2 cm short of its foot, three steps back, come to
//! rest), its first swing the foot in the air there. Points the generator refuses (a double
//! support, a swing too close to its touchdown, a stop that cannot catch the CoM) are counted
//! by reason and not timed: a refusal returns in microseconds. Each accepted point is timed
//! five times and keeps its fastest call, so that the spread over points is the algorithm's
//! (how many samples the new pattern has, how many passes), not the machine's preemptions; the
//! slowest single call over all points is printed beside it.

use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;

use gait_benches::multibody::{gaitbot_toml, Rng};
use gait_benches::sudden_stop_command;
use gait_core::command::Command;
use gait_core::generator::{Generator, GeneratorConfig, Pattern, Workspace};
use gait_core::regen::Connection;
use gait_core::robot::Robot;
use gait_core::stage1::{Side, WalkCommand};

struct Options {
    passes: usize,
    pass0: bool,
    intermediate_spacing: f64,
    stream: usize,
    points: usize,
    reps: usize,
    seed: u64,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        passes: 2,
        pass0: false,
        intermediate_spacing: 0.0,
        stream: 0,
        points: 1000,
        reps: 20,
        seed: 1,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or(format!("{flag} needs a value"))?;
        let num = |v: &str| v.parse::<f64>().map_err(|e| format!("{flag}: {e}"));
        match flag.as_str() {
            "--passes" => o.passes = num(&value)? as usize,
            "--pass0" => o.pass0 = num(&value)? != 0.0,
            "--intermediate-spacing" => o.intermediate_spacing = num(&value)?,
            "--stream" => o.stream = num(&value)? as usize,
            "--points" => o.points = num(&value)? as usize,
            "--reps" => o.reps = (num(&value)? as usize).max(1),
            "--seed" => o.seed = num(&value)? as u64,
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    Ok(o)
}

/// An error's message without its numbers: the kind of refusal.
fn reason(e: &dyn std::fmt::Display) -> String {
    let words: Vec<String> = e
        .to_string()
        .split_whitespace()
        .filter(|w| !w.chars().any(|c| c.is_ascii_digit()))
        .map(|w| w.replace('"', "'"))
        .collect();
    words.join(" ").chars().take(60).collect()
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn seconds_ms(f: impl FnOnce()) -> f64 {
    let t0 = Instant::now();
    f();
    t0.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = options()?;
    let robot = Robot::load(gaitbot_toml())?;
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = o.passes;
    config.filter.evaluate_unfiltered = o.pass0;
    config.filter.intermediate_spacing = o.intermediate_spacing;
    let g = Generator::new(&robot, config)?;
    let regular = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
    let old = g.generate(&regular.into())?;
    let (mut ws, mut new) = (g.new_workspace(), g.new_pattern());

    // The scenario's point: 140 ms before the right foot lands at step 6.
    let at = Connection::BeforeTouchdown {
        step: 6,
        seconds: 0.14,
    };
    let stop: Command = sudden_stop_command(Side::Right).into();
    // What is timed: the whole regeneration, or with `--stream N` a streamed one until its
    // first N samples are final.
    let stream = o.stream;
    let regenerate = |ws: &mut Workspace, at, command: &Command, new: &mut Pattern| {
        if stream == 0 {
            g.regenerate_into(ws, &old, at, command, new)
        } else {
            let k_c = g.connection_point(&old, at)?.sample;
            g.regenerate_start(ws, &old, at, command, new, k_c + stream)
                .map(|_| ())
        }
    };
    g.regenerate_into(&mut ws, &old, at, &stop, &mut new)?;
    let k_c = new.connection.map_or(0, |c| c.sample);
    let scenario_samples = new.len() - k_c;
    let mut times: Vec<f64> = (0..o.reps)
        .map(|_| {
            seconds_ms(|| regenerate(&mut ws, at, black_box(&stop), &mut new).expect("sudden stop"))
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let scenario_median = quantile(&times, 0.5);
    // Streamed: the rest of the sudden stop after its first samples, per sample.
    let rest_us_per_sample = if stream == 0 {
        f64::NAN
    } else {
        let ready = new.ready;
        let t = seconds_ms(|| {
            g.regenerate_until(&mut ws, &old, &mut new, usize::MAX)
                .expect("the rest");
        });
        t * 1e3 / (new.len() - ready) as f64
    };
    g.regenerate_into(&mut ws, &old, at, &stop, &mut new)?;
    let scenario_passes = new.passes.len() - 1;
    let scenario_error = new.passes.last().map_or(f64::NAN, |p| p.max_error);

    // Random points.
    let duration = old.t()[old.len() - 1];
    let mut rng = Rng::new(o.seed);
    let mut accepted: Vec<(f64, usize)> = Vec::with_capacity(o.points);
    let mut refused: BTreeMap<String, usize> = BTreeMap::new();
    let mut slowest_call: f64 = 0.0;
    let mut attempts = 0;
    while accepted.len() < o.points && attempts < 50 * o.points {
        attempts += 1;
        let at = Connection::At(rng.uniform(0.0, duration));
        let side = match g.connection_point(&old, at) {
            Ok(cp) => cp.swing,
            Err(e) => {
                *refused.entry(reason(&e)).or_default() += 1;
                continue;
            }
        };
        let command: Command = sudden_stop_command(side).into();
        let first = Instant::now();
        match regenerate(&mut ws, at, &command, &mut new) {
            Ok(()) => {
                let mut best = first.elapsed().as_secs_f64() * 1e3;
                slowest_call = slowest_call.max(best);
                for _ in 0..4 {
                    let t = seconds_ms(|| {
                        regenerate(&mut ws, at, &command, &mut new).expect("accepted once")
                    });
                    slowest_call = slowest_call.max(t);
                    best = best.min(t);
                }
                let samples = new.len() - new.connection.map_or(0, |c| c.sample);
                accepted.push((best, samples));
            }
            Err(e) => *refused.entry(reason(&e)).or_default() += 1,
        }
    }
    let mut best: Vec<f64> = accepted.iter().map(|a| a.0).collect();
    best.sort_by(f64::total_cmp);
    let median = quantile(&best, 0.5);
    let worst = best.last().copied().unwrap_or(f64::NAN);
    let samples: Vec<usize> = accepted.iter().map(|a| a.1).collect();
    let per_sample: Vec<f64> = accepted.iter().map(|a| a.0 / a.1 as f64 * 1e3).collect();
    let (smin, smax) = (
        samples.iter().min().copied().unwrap_or(0),
        samples.iter().max().copied().unwrap_or(0),
    );
    let refusals: Vec<String> = refused
        .iter()
        .map(|(k, v)| format!("\"{k}\": {v}"))
        .collect();
    println!(
        "{{\"robot\": \"{}\", \"max_passes\": {}, \"evaluate_unfiltered\": {}, \"intermediate_spacing\": {}, \
         \"stream\": {stream}, \"sudden_stop\": {{\"samples\": {}, \"passes\": {}, \
         \"median_ms\": {:.4}, \"min_ms\": {:.4}, \"max_error_mm\": {:.3}, \
         \"rest_us_per_sample\": {rest_us_per_sample:.3}}}, \
         \"random\": {{\"points\": {}, \"attempts\": {}, \"median_ms\": {:.4}, \"p99_ms\": {:.4}, \
         \"worst_ms\": {:.4}, \"worst_over_median\": {:.3}, \"slowest_single_call_ms\": {:.4}, \
         \"samples_min\": {smin}, \"samples_max\": {smax}, \"us_per_sample_median\": {:.3}, \
         \"refused\": {{{}}}}}}}",
        robot.description().name,
        o.passes,
        o.pass0,
        o.intermediate_spacing,
        scenario_samples,
        scenario_passes,
        scenario_median,
        times[0],
        1e3 * scenario_error,
        accepted.len(),
        attempts,
        median,
        quantile(&best, 0.99),
        worst,
        worst / median,
        slowest_call,
        {
            let mut p = per_sample.clone();
            p.sort_by(f64::total_cmp);
            quantile(&p, 0.5)
        },
        refusals.join(", ")
    );
    Ok(())
}
