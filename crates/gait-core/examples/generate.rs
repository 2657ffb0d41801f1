//! Generates the regular walk (paper 6.1) on a robot description and prints the filter passes.
//!
//! `cargo run --release -p gait-core --example generate -- [DESCRIPTION.toml [URDF]]`
//! (the URDF only for a description without an `urdf` key, e.g. `models/talos.toml`).
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::stage1::WalkCommand;
use std::time::Instant;

fn main() -> Result<(), gait_core::Error> {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "models/gaitbot.toml".into());
    let robot = match std::env::args().nth(2) {
        Some(urdf) => {
            Robot::from_urdf(urdf, gait_core::robot::RobotDescription::from_file(&path)?)?
        }
        None => Robot::load(&path)?,
    };
    let generator = Generator::new(&robot, GeneratorConfig::default())?;
    let (mut workspace, mut pattern) = (generator.new_workspace(), generator.new_pattern());
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082).into();
    let t0 = Instant::now();
    generator.generate_into(&mut workspace, &command, &mut pattern)?;
    let first = t0.elapsed();
    let t0 = Instant::now();
    let reps = 5;
    for _ in 0..reps {
        generator.generate_into(&mut workspace, &command, &mut pattern)?;
    }
    let each = t0.elapsed() / reps;
    println!(
        "{}: {} samples ({:.2} s), {} footsteps, first call {:?}, then {:?} per pattern",
        robot.description().name,
        pattern.len(),
        pattern.t().last().copied().unwrap_or(0.0) - pattern.t()[0],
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
    if let Some(path) = std::env::var_os("GAIT_CSV") {
        use std::io::Write;
        let mut f = std::fs::File::create(path).map_err(|e| gait_core::robot::ModelError::Io {
            path: "csv".into(),
            reason: e.to_string(),
        })?;
        for k in 0..pattern.len() {
            let r = pattern.zmp_reference()[k];
            let c = pattern.stage1.com[k];
            let mut line = format!("{},{},{},{},{}", pattern.t()[k], r[0], r[1], c.x, c.y);
            for pass in 0..pattern.passes.len() {
                let z = pattern.zmp_of_pass(pass)[k];
                line += &format!(",{},{}", z[0], z[1]);
            }
            let _ = writeln!(f, "{line}");
        }
    }
    if std::env::var_os("GAIT_DEBUG").is_some() {
        for pass in 0..pattern.passes.len() {
            let z = pattern.zmp_of_pass(pass);
            let (mut worst, mut at) = (0.0f64, 0);
            for (k, (p, r)) in z.iter().zip(pattern.zmp_reference()).enumerate() {
                let e = ((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2)).sqrt();
                if e > worst {
                    worst = e;
                    at = k;
                }
            }
            let r = pattern.zmp_reference()[at];
            println!(
                "pass {pass}: worst {:.2} mm at t = {:.2} s ({:?}), mb {:?} ref {:?}",
                1e3 * worst,
                pattern.t()[at],
                pattern.phase()[at],
                z[at],
                r
            );
        }
    }
    Ok(())
}
