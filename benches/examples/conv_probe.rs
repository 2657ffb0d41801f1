//! Where a walk's filter passes leave their error (issue 16's analysis, docs/method.md,
//! "Correction weight"): per pass the largest error, where (time, phase, axis) and the
//! response gains; then the error of the last two passes along the walk, with the
//! reference and the errors of passes 0 and 1.
//!
//! ```text
//! cargo run --release -p gait-benches --example conv_probe -- "LABEL" [PASSES] [EVERY]
//! cargo run --release -p gait-benches --example conv_probe -- scen sudden_stop [TOLERANCE]
//! cargo run --release -p gait-benches --example conv_probe -- regen
//! ```
//! `LABEL` as the convergence example prints it (`Right 7 x (0.0440, 0.2000, -0.1040,
//! 0.0000)` or `Left [(..), (..)]`); the passes run to `PASSES` (default 10) with a tolerance
//! of 1e-9 m, so only two passes in a row without a gain stop them; every `EVERY`-th sample
//! is printed (default 5). `scen` prints a bundled scenario's passes with their join window
//! apart, `regen` every random regeneration of the convergence set. `GAIT_CORR_R` sets
//! `FilterConfig::correction_r`.

use gait_benches::multibody::gaitbot_toml;
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::stage1::{Phase, Side, StepCommand, WalkCommand};

fn parse(label: &str) -> WalkCommand {
    let side = if label.trim_start().starts_with("Left") {
        Side::Left
    } else {
        Side::Right
    };
    let mut tuples = Vec::new();
    let mut rest = label;
    while let Some(a) = rest.find('(') {
        let b = rest[a..].find(')').unwrap() + a;
        let nums: Vec<f64> = rest[a + 1..b]
            .split(',')
            .map(|s| s.trim().parse().unwrap())
            .collect();
        tuples.push(StepCommand::new(nums[0], nums[1], nums[2]).with_apex_offset(nums[3]));
        rest = &rest[b + 1..];
    }
    let steps = if let Some(x) = label.find(" x ") {
        let n: usize = label[..x]
            .split_whitespace()
            .last()
            .unwrap()
            .parse()
            .unwrap();
        vec![tuples[0]; n]
    } else {
        tuples
    };
    WalkCommand {
        first_swing: side,
        steps,
    }
}

fn phase(p: Phase) -> &'static str {
    match p {
        Phase::LeftSupport => "L",
        Phase::RightSupport => "R",
        Phase::DoubleSupport => "D",
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mut base = GeneratorConfig::default();
    if let Some(r) = std::env::var_os("GAIT_CORR_R") {
        base.filter.correction_r = r.to_string_lossy().parse()?;
    }
    if args[1] == "regen" {
        let robot = Robot::load(gaitbot_toml())?;
        let g = Generator::new(&robot, base)?;
        let set = gait_benches::convergence::regenerations(&g, 100, 3)?;
        for (label, o) in &set.outcomes {
            println!(
                "join {:6.3} outside {:6.3} passes {} conv {}: {label}",
                1e3 * o.join,
                1e3 * o.error,
                o.passes,
                o.converged
            );
        }
        return Ok(());
    }
    if args[1] == "scen" {
        let robot = Robot::load(gaitbot_toml())?;
        let mut c = base;
        c.filter.tolerance = args.get(3).map_or(Ok(1e-3), |s| s.parse())?;
        let g = Generator::new(&robot, c)?;
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
        let sc = gait_core::scenario::Scenario::load(dir.join(format!("{}.toml", args[2])))?;
        for (label, p) in sc.run(&g)? {
            for (i, s) in p.passes.iter().enumerate() {
                println!(
                    "{label} pass {i}: max {:.3} join {:.3} outside {:.3} rms {:.4}",
                    1e3 * s.max_error,
                    1e3 * s.join_max_error,
                    1e3 * s.outside_max_error,
                    1e3 * s.rms_error
                );
            }
            println!(
                "{label} returned {} converged {}",
                p.returned_pass, p.converged
            );
        }
        return Ok(());
    }
    let command = parse(&args[1]);
    let passes: usize = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let every: usize = args.get(3).map_or(Ok(5), |s| s.parse())?;
    let robot = Robot::load(gaitbot_toml())?;
    let mut config = base;
    config.filter.max_passes = passes;
    config.filter.tolerance = 1e-9;
    let g = Generator::new(&robot, config)?;
    let p = g.generate(&command.into())?;
    let n = p.len();
    let t = p.t();
    let r = p.zmp_reference();
    let ph = p.phase();
    let gains = &p.filter_states.correction_gains;
    println!("samples {n}, duration {:.3} s", t[n - 1]);
    for (i, s) in p.passes.iter().enumerate() {
        let z = p.zmp_of_pass(i);
        let (mut kx, mut ky, mut ex, mut ey) = (0, 0, 0.0f64, 0.0f64);
        for k in 0..n {
            let (dx, dy) = ((r[k][0] - z[k][0]).abs(), (r[k][1] - z[k][1]).abs());
            if dx > ex {
                (ex, kx) = (dx, k);
            }
            if dy > ey {
                (ey, ky) = (dy, k);
            }
        }
        let gain = if i >= 2 {
            gains.get(i - 2).copied().unwrap_or([f64::NAN; 2])
        } else {
            [f64::NAN; 2]
        };
        println!(
            "pass {i:2}: max {:7.3} rms {:6.3} mm | x {:7.3} at {:.3} s {} | y {:7.3} at {:.3} s {} | gain {:.3} {:.3}",
            1e3 * s.max_error,
            1e3 * s.rms_error,
            1e3 * ex,
            t[kx],
            phase(ph[kx]),
            1e3 * ey,
            t[ky],
            phase(ph[ky]),
            gain[0],
            gain[1]
        );
    }
    let last = p.passes.len() - 1;
    let a = p.zmp_of_pass(last - 1);
    let b = p.zmp_of_pass(last);
    let z0 = p.zmp_of_pass(0);
    let z1 = p.zmp_of_pass(1);
    println!(
        "t phase  e_x(p-1) e_x(p)  e_y(p-1) e_y(p)  (mm, error = ref - zmp) | ref_x e0_x e1_x"
    );
    for k in (0..n).step_by(every) {
        println!(
            "{:.3} {} {:8.3} {:8.3} {:8.3} {:8.3}",
            t[k],
            phase(ph[k]),
            1e3 * (r[k][0] - a[k][0]),
            1e3 * (r[k][0] - b[k][0]),
            1e3 * (r[k][1] - a[k][1]),
            1e3 * (r[k][1] - b[k][1]),
        );
        println!(
            "      ref {:9.3} e0 {:8.3} e1 {:8.3} e0y {:8.3} e1y {:8.3} ref_y {:8.3}",
            1e3 * r[k][0],
            1e3 * (r[k][0] - z0[k][0]),
            1e3 * (r[k][0] - z1[k][0]),
            1e3 * (r[k][1] - z0[k][1]),
            1e3 * (r[k][1] - z1[k][1]),
            1e3 * r[k][1]
        );
    }
    Ok(())
}
