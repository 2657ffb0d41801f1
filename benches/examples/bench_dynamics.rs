//! The cost the pattern's inverse dynamics (joint torques, sole wrenches, CoPs, effort check)
//! adds to the generator, timed in the same run as the whole generation: the regular walk
//! (paper 6.1) in the real-time setting (two passes, no pass 0, pass 1 evaluated every 30 ms).
//!
//! ```text
//! cargo run --release -p gait-benches --example bench_dynamics -- [--robot gaitbot|talos] \
//!     [--dt 0.01] [--reps 30] [--only with|without]
//! ```
//!
//! `--only` times one of the two generators alone (for instruction counts under callgrind:
//! every run also makes one `generate_into` call with the dynamics first, for the checks).
//!
//! In alternating rounds: `Generator::generate_into` (which includes the inverse dynamics,
//! computed as each sample is recorded) and the same with a copy of the generator that
//! computes none (`Generator::without_dynamics`). Prints the medians, the cost per sample and
//! per 10 s of pattern, and the share of the pipeline without it
//! (`added = (with - without) / without`), as one JSON object; also the largest difference of
//! the pattern's torques from `multibody::inverse_dynamics` on the full model at the
//! pattern's `(q, v, a)` (the general route), and of the sole wrenches.

use std::hint::black_box;
use std::time::Instant;

use gait_benches::multibody::{gaitbot_toml, talos_robot};
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::multibody::{inverse_dynamics, Data, Soles, Support};
use gait_core::robot::Robot;
use gait_core::stage1::{Phase, WalkCommand};

fn median(mut x: Vec<f64>) -> f64 {
    x.sort_by(|a, b| a.total_cmp(b));
    x[x.len() / 2]
}

/// The general route: `multibody::inverse_dynamics` on the full model at every sample of `p`,
/// torques into `out`; returns the largest difference of the sole wrenches from `p`'s.
fn dynamics(robot: &Robot, soles: &Soles, data: &mut Data, p: &Pattern, out: &mut [f64]) -> f64 {
    let model = robot.model();
    let nj = model.njoints();
    let mut worst = 0.0f64;
    for k in 0..p.len() {
        let support = match p.phase()[k] {
            Phase::LeftSupport => Support::Left,
            Phase::RightSupport => Support::Right,
            Phase::DoubleSupport => Support::Double,
        };
        let r = inverse_dynamics(model, data, p.q_at(k), p.v_at(k), p.a_at(k), soles, support)
            .expect("inverse dynamics");
        out[k * nj..(k + 1) * nj].copy_from_slice(r.tau);
        let [left, right] = p.dynamics.wrenches_at(k);
        for (f, mine) in r.contact.feet.iter().zip([left, right]) {
            let theirs = f.wrench.force.iter().chain(f.wrench.moment.iter());
            for (a, b) in theirs.zip(mine) {
                worst = worst.max((a - b).abs());
            }
        }
    }
    worst
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut name, mut dt, mut reps) = ("gaitbot".to_string(), 0.01, 30usize);
    let mut only = String::new();
    while let Some(flag) = args.next() {
        let value = args.next().expect("a value");
        match flag.as_str() {
            "--robot" => name = value,
            "--dt" => dt = value.parse().expect("--dt"),
            "--reps" => reps = value.parse().expect("--reps"),
            "--only" => only = value,
            _ => panic!("unknown option {flag}"),
        }
    }
    let robot = match name.as_str() {
        "talos" => talos_robot().expect("TALOS found").expect("TALOS loads"),
        _ => Robot::load(gaitbot_toml()).expect("gaitbot"),
    };
    let mut config = GeneratorConfig {
        dt,
        ..GeneratorConfig::default()
    };
    config.filter.max_passes = 2;
    config.filter.evaluate_unfiltered = false;
    config.filter.intermediate_spacing = 0.03;
    let g = Generator::new(&robot, config).expect("generator");
    let (mut ws, mut pattern) = (g.new_workspace(), g.new_pattern());
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082).into();
    g.generate_into(&mut ws, &command, &mut pattern)
        .expect("walk");
    let desc = robot.description();
    let soles = Soles {
        frames: [robot.left_sole_frame(), robot.right_sole_frame()],
        length: desc.feet.sole_length,
        width: desc.feet.sole_width,
    };
    let mut data = robot.model().create_data();
    let mut tau = vec![0.0; pattern.len() * robot.model().njoints()];
    let wrench_diff = dynamics(&robot, &soles, &mut data, &pattern, &mut tau);
    let tau_diff = tau
        .iter()
        .zip(&pattern.dynamics.tau)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let bare = g.without_dynamics();
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        for (gen, times, skip) in [(&g, &mut with, "without"), (&bare, &mut without, "with")] {
            if only == skip {
                times.push(f64::NAN);
                continue;
            }
            let t = Instant::now();
            black_box(gen.generate_into(&mut ws, &command, &mut pattern).is_ok());
            times.push(t.elapsed().as_secs_f64());
        }
    }
    let (whole, rest) = (median(with), median(without));
    let part = whole - rest;
    let n = pattern.len();
    let duration = (n - 1) as f64 * dt;
    println!(
        "{{\"robot\": \"{name}\", \"dt\": {dt}, \"samples\": {n}, \"reps\": {reps}, \
         \"generate_ms\": {:.4}, \"dynamics_ms\": {:.4}, \"dynamics_us_per_sample\": {:.4}, \
         \"dynamics_ms_per_10s\": {:.4}, \"generate_ms_per_10s\": {:.4}, \"added\": {:.4}, \
         \"max_tau_diff_from_full_rnea\": {:.3e}, \"max_wrench_diff\": {:.3e}}}",
        1e3 * whole,
        1e3 * part,
        1e6 * part / n as f64,
        1e3 * part * 10.0 / duration,
        1e3 * whole * 10.0 / duration,
        part / rest,
        tau_diff,
        wrench_diff
    );
}
