//! The cost the pattern's inverse dynamics (joint torques, sole wrenches, CoPs, effort check)
//! adds to the generator, timed in the same run as the whole generation: the regular walk
//! (paper 6.1) in the real-time setting (two passes, no pass 0, pass 1 evaluated every 30 ms).
//!
//! ```text
//! cargo run --release -p gait-benches --example bench_dynamics -- [--robot gaitbot|talos] \
//!     [--dt 0.01] [--reps 30]
//! ```
//!
//! In alternating rounds: `Generator::generate_into` (which includes the inverse dynamics) and
//! the inverse dynamics alone, `multibody::inverse_dynamics` over every sample of the pattern
//! with the results written out as the generator writes them, plus the effort scan. Prints the
//! medians, the cost per sample and per 10 s of pattern, and the share of the pipeline
//! without it (`added = dynamics / (generate - dynamics)`), as one JSON object.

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

/// The generator's per-sample work of `generator/dynamics.rs`, with public functions.
fn dynamics(robot: &Robot, soles: &Soles, data: &mut Data, p: &Pattern, out: &mut [f64]) -> f64 {
    let model = robot.model();
    let nj = model.njoints();
    let mut wrenches = [0.0f64; 12];
    for k in 0..p.len() {
        let support = match p.phase()[k] {
            Phase::LeftSupport => Support::Left,
            Phase::RightSupport => Support::Right,
            Phase::DoubleSupport => Support::Double,
        };
        let r = inverse_dynamics(model, data, p.q_at(k), p.v_at(k), p.a_at(k), soles, support)
            .expect("inverse dynamics");
        out[k * nj..(k + 1) * nj].copy_from_slice(r.tau);
        for (s, f) in r.contact.feet.iter().enumerate() {
            wrenches[6 * s..6 * s + 3].copy_from_slice(f.wrench.force.as_slice());
            wrenches[6 * s + 3..6 * s + 6].copy_from_slice(f.wrench.moment.as_slice());
        }
        black_box(&wrenches);
    }
    // The effort scan.
    let mut worst = 0.0f64;
    for (j, l) in model.limits.iter().enumerate() {
        for k in 0..p.len() {
            worst = worst.max(out[k * nj + j].abs() - l.effort);
        }
    }
    worst
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (mut name, mut dt, mut reps) = ("gaitbot".to_string(), 0.01, 30usize);
    while let Some(flag) = args.next() {
        let value = args.next().expect("a value");
        match flag.as_str() {
            "--robot" => name = value,
            "--dt" => dt = value.parse().expect("--dt"),
            "--reps" => reps = value.parse().expect("--reps"),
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
    dynamics(&robot, &soles, &mut data, &pattern, &mut tau);
    assert_eq!(
        tau, pattern.dynamics.tau,
        "the bench computes what the generator does"
    );
    let (mut whole, mut part) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        let t = Instant::now();
        black_box(g.generate_into(&mut ws, &command, &mut pattern).is_ok());
        whole.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        black_box(dynamics(&robot, &soles, &mut data, &pattern, &mut tau));
        part.push(t.elapsed().as_secs_f64());
    }
    let (whole, part) = (median(whole), median(part));
    let n = pattern.len();
    let duration = (n - 1) as f64 * dt;
    println!(
        "{{\"robot\": \"{name}\", \"dt\": {dt}, \"samples\": {n}, \"reps\": {reps}, \
         \"generate_ms\": {:.4}, \"dynamics_ms\": {:.4}, \"dynamics_us_per_sample\": {:.4}, \
         \"dynamics_ms_per_10s\": {:.4}, \"generate_ms_per_10s\": {:.4}, \"added\": {:.4}}}",
        1e3 * whole,
        1e3 * part,
        1e6 * part / n as f64,
        1e3 * part * 10.0 / duration,
        1e3 * whole * 10.0 / duration,
        part / (whole - part)
    );
}
