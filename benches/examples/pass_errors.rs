//! Prints the regular walk's pass errors (paper 6.1) at full precision, with a digest of the
//! final pattern's arrays, for gaitbot and TALOS in the default and the real-time setting,
//! and the paper's two regeneration scenarios on gaitbot: the figures a refactoring must
//! leave unchanged to the last digit.
//!
//! ```text
//! cargo run --release -p gait-benches --example pass_errors
//! ```

use gait_benches::multibody::{gaitbot_toml, talos_robot};
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::robot::Robot;
use gait_core::scenario::Scenario;
use gait_core::stage1::WalkCommand;

/// FNV-1a over the bits of the final joint trajectories and multibody ZMP.
fn digest(p: &Pattern) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let words = p.q.iter().chain(&p.v).chain(&p.a).copied();
    let zmp = p.zmp_multibody.iter().flatten().copied();
    for x in words.chain(zmp) {
        for b in x.to_bits().to_le_bytes() {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

fn print(name: &str, p: &Pattern) {
    for (k, s) in p.passes.iter().enumerate() {
        println!(
            "{name} pass {k}: max {:?} m, rms {:?} m",
            s.max_error, s.rms_error
        );
    }
    println!(
        "{name} samples {} converged {} digest {:016x}",
        p.len(),
        p.converged,
        digest(p)
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut robots = vec![("gaitbot", Robot::load(gaitbot_toml())?)];
    if let Some(r) = talos_robot() {
        robots.push(("talos", r?));
    }
    let command = WalkCommand::uniform(14, 0.15, 0.19, 0.082);
    for (name, robot) in &robots {
        let mut realtime = GeneratorConfig::default();
        realtime.filter.max_passes = 2;
        realtime.filter.evaluate_unfiltered = false;
        realtime.filter.intermediate_spacing = 0.03;
        for (setting, config) in [
            ("default", GeneratorConfig::default()),
            ("realtime", realtime),
        ] {
            let g = Generator::new(robot, config)?;
            let p = g.generate(&command.clone().into())?;
            print(&format!("{name} {setting}"), &p);
        }
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    for scenario in ["sudden_stop", "step_change"] {
        let g = Generator::new(&robots[0].1, GeneratorConfig::default())?;
        let s = Scenario::load(dir.join(format!("{scenario}.toml")))?;
        for (label, p) in s.run(&g)? {
            print(&format!("gaitbot {scenario} {label}"), &p);
        }
    }
    Ok(())
}
