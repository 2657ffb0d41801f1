//! Times the whole generator on the regular walk (paper 6.1) without criterion, and prints one
//! JSON object per configuration: what `benches/compare.py` reads. Optionally exports the
//! walk's stage-1 ZMP reference, footsteps and final whole-body states for the peers.
//!
//! ```text
//! cargo run --release -p gait-benches --example bench_generate -- \
//!     [--robot gaitbot|talos] [--dt 0.01] [--passes 2] [--steps 14] [--horizon 1.6] \
//!     [--reps 30] [--pass0 1] [--intermediate-spacing 0] [--export DIR]
//! ```
//!
//! Times are wall-clock per call of `Generator::generate_into` (one workspace, one pattern) (stage 1 + stage 2), after one
//! warm-up call; `median_ms` and `min_ms` over `reps` calls; `per_10s_ms` scales the median
//! to 10 s of pattern.

use std::hint::black_box;
use std::io::Write;
use std::time::Instant;

use gait_benches::multibody::{gaitbot_toml, talos_robot};
use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::multibody::multibody_zmp;
use gait_core::preview::{preview_track_into, CartState, PreviewGains, PreviewState};
use gait_core::robot::Robot;
use gait_core::stage1::{Stage1Plan, WalkCommand};

struct Options {
    robot: String,
    dt: f64,
    passes: usize,
    steps: usize,
    horizon: f64,
    reps: usize,
    pass0: bool,
    intermediate_spacing: f64,
    export: Option<std::path::PathBuf>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        robot: "gaitbot".into(),
        dt: 0.01,
        passes: 2,
        steps: 14,
        horizon: 1.6,
        reps: 30,
        pass0: true,
        intermediate_spacing: 0.0,
        export: None,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let value = args.next().ok_or(format!("{flag} needs a value"))?;
        let num = |v: &str| v.parse::<f64>().map_err(|e| format!("{flag}: {e}"));
        match flag.as_str() {
            "--robot" => o.robot = value,
            "--dt" => o.dt = num(&value)?,
            "--passes" => o.passes = num(&value)? as usize,
            "--steps" => o.steps = num(&value)? as usize,
            "--horizon" => o.horizon = num(&value)?,
            "--reps" => o.reps = (num(&value)? as usize).max(1),
            "--export" => o.export = Some(value.into()),
            "--pass0" => o.pass0 = num(&value)? != 0.0,
            "--intermediate-spacing" => o.intermediate_spacing = num(&value)?,
            _ => return Err(format!("unknown option {flag}")),
        }
    }
    Ok(o)
}

/// Whole-body evaluations of one generation: every sample of every pass run, pass 0 only if
/// evaluated; with a spacing of `stride` samples every pass but the last at every
/// `stride`-th sample and the last.
fn evaluations(pattern: &Pattern, pass0: bool, stride: usize) -> usize {
    let n = pattern.len();
    let thinned = n.div_ceil(stride) + usize::from(!(n - 1).is_multiple_of(stride));
    let run = pattern.passes.len().saturating_sub(1);
    match stride {
        1 => (usize::from(pass0) + run) * n,
        _ => usize::from(pass0) * n + run.saturating_sub(1) * thinned + n,
    }
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    if n % 2 == 1 {
        xs[n / 2]
    } else {
        0.5 * (xs[n / 2 - 1] + xs[n / 2])
    }
}

fn time_ms(reps: usize, mut f: impl FnMut()) -> (f64, f64) {
    f();
    let times: Vec<f64> = (0..reps)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    (median(times), min)
}

fn export(dir: &std::path::Path, robot: &Robot, pattern: &Pattern) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut f = std::fs::File::create(dir.join("reference.csv"))?;
    writeln!(f, "t,zmp_x,zmp_y,com_x,com_y,com_z,mb_zmp_x,mb_zmp_y")?;
    for k in 0..pattern.len() {
        let (r, c, z) = (
            pattern.zmp_reference()[k],
            pattern.stage1.com[k],
            pattern.zmp_multibody[k],
        );
        writeln!(
            f,
            "{},{},{},{},{},{},{},{}",
            pattern.t()[k],
            r[0],
            r[1],
            c.x,
            c.y,
            c.z,
            z[0],
            z[1]
        )?;
    }
    let mut f = std::fs::File::create(dir.join("footsteps.csv"))?;
    writeln!(f, "x,y,side,touchdown,liftoff")?;
    for s in pattern.footsteps() {
        let side = match s.side {
            gait_core::stage1::Side::Left => "left",
            gait_core::stage1::Side::Right => "right",
        };
        writeln!(
            f,
            "{},{},{side},{},{}",
            s.position.x, s.position.y, s.touchdown, s.liftoff
        )?;
    }
    for (name, data, width) in [
        ("q.csv", &pattern.q, pattern.nq),
        ("v.csv", &pattern.v, pattern.nv),
        ("a.csv", &pattern.a, pattern.nv),
    ] {
        let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join(name))?);
        for row in data.chunks(width) {
            let line: Vec<String> = row.iter().map(|x| format!("{x:e}")).collect();
            writeln!(f, "{}", line.join(","))?;
        }
    }
    let mut f = std::fs::File::create(dir.join("robot.txt"))?;
    writeln!(f, "{}", robot.description().name)?;
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = options()?;
    let robot = match o.robot.as_str() {
        "gaitbot" => Robot::load(gaitbot_toml())?,
        "talos" => match talos_robot() {
            Some(r) => r?,
            None => {
                println!("{{\"robot\": \"talos\", \"skipped\": \"example-robot-data not found\"}}");
                return Ok(());
            }
        },
        other => return Err(format!("unknown robot {other}").into()),
    };
    let mut config = GeneratorConfig {
        dt: o.dt,
        ..GeneratorConfig::default()
    };
    config.filter.max_passes = o.passes;
    config.filter.horizon = o.horizon;
    config.filter.evaluate_unfiltered = o.pass0;
    config.filter.intermediate_spacing = o.intermediate_spacing;
    // A pass starts at rest a horizon ahead of the walk; room for long walks.
    config.rest_time = config.rest_time.max(o.horizon);
    config.max_duration = config.max_duration.max(1.5 * o.steps as f64 + 10.0);
    config.max_steps = config.max_steps.max(o.steps);
    let generator = Generator::new(&robot, config)?;
    let mut workspace = generator.new_workspace();
    let mut pattern = generator.new_pattern();
    let walk = WalkCommand::uniform(o.steps, 0.15, 0.19, 0.082);
    let command = walk.clone().into();
    let mut result = Ok(());
    let (median_ms, min_ms) = time_ms(o.reps, || {
        if let Err(e) = generator.generate_into(&mut workspace, &command, &mut pattern) {
            result = Err(e);
        }
    });
    result?;
    let planner = generator.planner();
    let mut plan = Stage1Plan::with_capacity(generator.capacity(), o.steps + 8);
    let mut result = Ok(());
    let (stage1_ms, _) = time_ms(o.reps, || {
        if let Err(e) = planner.plan_into(&walk, &mut plan) {
            result = Err(e);
        }
    });
    result?;
    // The cart-table preview pass alone (both axes) on the stage-1 ZMP reference: the part a
    // LIPM planner does.
    let gains = generator.filter().gains();
    let sum = config.filter.preview_sum;
    let n = pattern.len();
    let (rx, ry): (Vec<f64>, Vec<f64>) =
        pattern.zmp_reference().iter().map(|r| (r[0], r[1])).unzip();
    let mut out = vec![CartState::default(); n];
    let (preview_ms, _) = time_ms(o.reps, || {
        for r in [&rx, &ry] {
            let start = PreviewState::at_rest(gains, r[0], sum);
            let _ = black_box(preview_track_into(gains, r, start, sum, &mut out));
        }
    });
    let preview_gains_ms = time_ms(o.reps, || {
        let _ = black_box(PreviewGains::new(gains.config()));
    })
    .0;
    // The multibody ZMP of every final state, on the full and on the reduced model.
    let model = robot.model();
    let whole_body = robot.whole_body()?;
    let reduced = whole_body.reduced();
    let (nq, nv) = (model.nq(), model.nv());
    let mut data = model.create_data();
    let (zmp_full_ms, _) = time_ms(o.reps, || {
        for k in 0..n {
            let (q, v, a) = (pattern.q_at(k), pattern.v_at(k), pattern.a_at(k));
            let _ = black_box(multibody_zmp(model, &mut data, q, v, a).map(|z| z.point));
        }
    });
    let r = &reduced.model;
    let mut data_r = r.create_data();
    let (mut qr, mut vr, mut ar) = (vec![0.0; r.nq()], vec![0.0; r.nv()], vec![0.0; r.nv()]);
    let (zmp_reduced_ms, _) = time_ms(o.reps, || {
        for k in 0..n {
            reduced.reduce_state(&pattern.q[k * nq..(k + 1) * nq], 7, &mut qr);
            reduced.reduce_state(&pattern.v[k * nv..(k + 1) * nv], 6, &mut vr);
            reduced.reduce_state(&pattern.a[k * nv..(k + 1) * nv], 6, &mut ar);
            let _ = black_box(multibody_zmp(r, &mut data_r, &qr, &vr, &ar).map(|z| z.point));
        }
    });
    let duration = pattern.len() as f64 * o.dt;
    let passes: Vec<String> = pattern
        .passes
        .iter()
        .map(|p| match p.max_error.is_nan() {
            true => "null".to_string(),
            false => format!("[{:.6}, {:.6}]", 1e3 * p.max_error, 1e3 * p.rms_error),
        })
        .collect();
    println!(
        "{{\"robot\": \"{}\", \"joints\": {}, \"dt\": {}, \"horizon\": {}, \"steps\": {}, \
         \"max_passes\": {}, \"samples\": {}, \"duration_s\": {:.3}, \"median_ms\": {:.4}, \
         \"min_ms\": {:.4}, \"per_10s_ms\": {:.4}, \"stage1_ms\": {:.4}, \
         \"preview_pass_ms\": {:.4}, \"preview_gains_ms\": {:.4}, \
         \"zmp_full_us\": {:.4}, \"zmp_reduced_us\": {:.4}, \
         \"evaluations\": {}, \"passes_mm\": [{}]}}",
        robot.description().name,
        robot.model().njoints(),
        o.dt,
        o.horizon,
        o.steps,
        o.passes,
        pattern.len(),
        duration,
        median_ms,
        min_ms,
        median_ms * 10.0 / duration,
        stage1_ms,
        preview_ms,
        preview_gains_ms,
        zmp_full_ms * 1e3 / n as f64,
        zmp_reduced_ms * 1e3 / n as f64,
        evaluations(&pattern, o.pass0, generator.filter().intermediate_stride()),
        passes.join(", ")
    );
    if let Some(dir) = &o.export {
        export(dir, &robot, &pattern)?;
    }
    Ok(())
}
