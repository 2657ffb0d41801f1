//! Runs a scenario (base walk and regenerations, `scenarios/README.md`) and prints, per
//! pattern, its steps, duration, the ZMP error of every filter pass and the time taken.
//!
//! `cargo run --release -p gait-core --example scenario -- NAME_OR_PATH [--csv DIR] [--robot PATH]`
//!
//! `NAME_OR_PATH` is a file, or a name looked up as `scenarios/NAME.toml`. With `--csv DIR`
//! every pattern is written to `DIR/<scenario>_<label>.csv` with the columns `t`, multibody
//! CoM `com_x, com_y, com_z`, LIPM CoM `lipm_x, lipm_y`, feet `left_x .. right_z`, ZMP
//! reference `zmp_ref_x, zmp_ref_y` and the multibody ZMP of every pass `zmp_p<k>_x, _y`
//! (pass 0 unfiltered). The error statistics of a regenerated pattern cover its regenerated
//! samples only.
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::robot::Robot;
use gait_core::scenario::{Scenario, ScenarioError};
use gait_core::Error;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn io_error(path: &Path, e: std::io::Error) -> Error {
    ScenarioError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
    .into()
}

fn write_csv(path: &Path, p: &Pattern) -> Result<(), Error> {
    let file = std::fs::File::create(path).map_err(|e| io_error(path, e))?;
    let mut f = std::io::BufWriter::new(file);
    let mut header = String::from(
        "t,com_x,com_y,com_z,lipm_x,lipm_y,left_x,left_y,left_z,right_x,right_y,right_z,zmp_ref_x,zmp_ref_y",
    );
    for pass in 0..p.passes.len() {
        header += &format!(",zmp_p{pass}_x,zmp_p{pass}_y");
    }
    writeln!(f, "{header}").map_err(|e| io_error(path, e))?;
    for k in 0..p.len() {
        let (c, l, r, z) = (
            p.com[k],
            p.left_foot()[k],
            p.right_foot()[k],
            p.zmp_reference()[k],
        );
        let s = p.stage1.com[k];
        let mut line = format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            p.t()[k],
            c.x,
            c.y,
            c.z,
            s.x,
            s.y,
            l.x,
            l.y,
            l.z,
            r.x,
            r.y,
            r.z,
            z[0],
            z[1]
        );
        for pass in 0..p.passes.len() {
            let m = p.zmp_of_pass(pass)[k];
            line += &format!(",{},{}", m[0], m[1]);
        }
        writeln!(f, "{line}").map_err(|e| io_error(path, e))?;
    }
    Ok(())
}

fn report(label: &str, p: &Pattern, elapsed: std::time::Duration) {
    let from = p.connection.map_or(0, |c| c.sample);
    let duration = p.t().last().copied().unwrap_or(0.0);
    let steps = p.stage1.steps.len();
    match p.connection {
        Some(c) => println!(
            "{label}: regenerated at t = {:.2} s (sample {}, step {} in progress, {:?} foot in the air); \
             {steps} steps, {duration:.2} s, {} regenerated samples, {:.2} ms",
            c.time,
            c.sample,
            c.step,
            c.swing,
            p.len() - from,
            1e3 * elapsed.as_secs_f64()
        ),
        None => println!(
            "{label}: {steps} steps, {duration:.2} s, {} samples, {:.2} ms",
            p.len(),
            1e3 * elapsed.as_secs_f64()
        ),
    }
    for (k, s) in p.passes.iter().enumerate() {
        println!(
            "  pass {k}: max {:7.3} mm, rms {:6.3} mm",
            1e3 * s.max_error,
            1e3 * s.rms_error
        );
    }
}

fn main() -> Result<(), Error> {
    let mut args = std::env::args().skip(1);
    let mut name = None;
    let mut csv: Option<PathBuf> = None;
    let mut robot_path = PathBuf::from("models/gaitbot.toml");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--csv" => csv = args.next().map(PathBuf::from),
            "--robot" => robot_path = args.next().map(PathBuf::from).unwrap_or(robot_path),
            _ => name = Some(a),
        }
    }
    let name = name.unwrap_or_else(|| "regular".into());
    let path = if Path::new(&name).is_file() {
        PathBuf::from(&name)
    } else {
        PathBuf::from(format!("scenarios/{name}.toml"))
    };
    let scenario = Scenario::load(&path)?;
    let robot = Robot::load(&robot_path)?;
    let generator = Generator::new(&robot, GeneratorConfig::default())?;
    let mut workspace = generator.new_workspace();
    println!("scenario {}: {}", scenario.name, scenario.description);

    // The steps of Scenario::run, timed one by one.
    let mut patterns: Vec<(String, Pattern)> = Vec::new();
    let mut pattern = generator.new_pattern();
    let t0 = Instant::now();
    generator.generate_into(
        &mut workspace,
        &scenario.base_command()?.into(),
        &mut pattern,
    )?;
    report("base", &pattern, t0.elapsed());
    patterns.push(("base".into(), pattern));
    for r in &scenario.regenerate {
        let Some((_, previous)) = patterns.last() else {
            break;
        };
        let cp = generator.connection_point(previous, r.connection)?;
        let command = r.walk.command(cp.swing, &r.label)?.into();
        let mut pattern = generator.new_pattern();
        let t0 = Instant::now();
        generator.regenerate_into(
            &mut workspace,
            previous,
            r.connection,
            &command,
            &mut pattern,
        )?;
        report(&r.label, &pattern, t0.elapsed());
        patterns.push((r.label.clone(), pattern));
    }
    if let Some(dir) = csv {
        std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
        for (label, p) in &patterns {
            let file = dir.join(format!("{}_{label}.csv", scenario.name));
            write_csv(&file, p)?;
            println!("wrote {}", file.display());
        }
    }
    Ok(())
}
