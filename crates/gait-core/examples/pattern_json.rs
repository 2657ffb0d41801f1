//! Prints a pattern's main arrays as JSON, for comparing the Python bindings with the core
//! (`tests/test_api.py`): the same command must give the same numbers, bit for bit.
//!
//! `cargo run --release -p gait-core --example pattern_json -- DESCRIPTION STEPS LENGTH WIDTH
//! APEX_VELOCITY FIRST_SWING MAX_PASSES`
//!
//! Floats are printed by `serde_json`, whose shortest round-trip form reads back to the same
//! `f64` in Python.
use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::stage1::{Side, WalkCommand};
use serde_json::json;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() != 7 {
        return Err("usage: pattern_json DESCRIPTION STEPS LENGTH WIDTH APEX_VELOCITY FIRST_SWING MAX_PASSES".into());
    }
    let robot = Robot::load(&args[0])?;
    let mut command = WalkCommand::uniform(
        args[1].parse()?,
        args[2].parse()?,
        args[3].parse()?,
        args[4].parse()?,
    );
    command.first_swing = match args[5].as_str() {
        "left" => Side::Left,
        _ => Side::Right,
    };
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = args[6].parse()?;
    let generator = Generator::new(&robot, config)?;
    let p = generator.generate(&command.into())?;
    let v3 = |v: &[gait_core::math::Vec3]| -> Vec<[f64; 3]> {
        v.iter().map(|x| [x.x, x.y, x.z]).collect()
    };
    let out = json!({
        "t": p.t(),
        "q": p.q,
        "v": p.v,
        "a": p.a,
        "com": v3(&p.com),
        "waist": v3(&p.waist),
        "left_foot": v3(p.left_foot()),
        "right_hand": v3(&p.right_hand),
        "zmp_reference": p.zmp_reference(),
        "zmp_multibody": p.zmp_multibody,
        "zmp_passes": p.zmp_passes,
        "passes": p.passes.iter().map(|s| [s.max_error, s.rms_error]).collect::<Vec<_>>(),
        "converged": p.converged,
        "footsteps": p.footsteps().iter().map(|f| json!({
            "side": if f.side == Side::Left { "left" } else { "right" },
            "position": [f.position.x, f.position.y, f.position.z],
            "touchdown": f.touchdown,
            "liftoff": f.liftoff,
        })).collect::<Vec<_>>(),
    });
    println!("{out}");
    Ok(())
}
