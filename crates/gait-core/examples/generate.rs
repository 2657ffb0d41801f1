//! Generates the regular walk (paper 6.1) on a robot description and prints the filter passes.
//!
//! `cargo run --release -p gait-core --example generate -- [models/gaitbot.toml]`
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::stage1::WalkCommand;
use std::time::Instant;

fn main() -> Result<(), gait_core::Error> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "models/gaitbot.toml".into());
    let robot = Robot::load(&path)?;
    let mut generator = Generator::new(&robot, GeneratorConfig::default())?;
    let mut pattern = generator.new_pattern();
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
    let t0 = Instant::now();
    generator.generate_into(&command, &mut pattern)?;
    let first = t0.elapsed();
    let t0 = Instant::now();
    let reps = 5;
    for _ in 0..reps {
        generator.generate_into(&command, &mut pattern)?;
    }
    let each = t0.elapsed() / reps;
    println!(
        "{}: {} samples ({:.2} s), {} footsteps, first call {:?}, then {:?} per pattern",
        robot.description().name,
        pattern.len(),
        pattern.t.last().copied().unwrap_or(0.0) - pattern.t[0],
        pattern.footsteps().len(),
        first,
        each
    );
    for (k, p) in pattern.passes.iter().enumerate() {
        println!(
            "pass {k}: max {:.3} mm, rms {:.3} mm",
            1e3 * p.max_error,
            1e3 * p.rms_error
        );
    }
    println!("converged: {}", pattern.converged);
    Ok(())
}
