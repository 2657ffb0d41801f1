//! Regeneration on the paper's scenarios (6.2 sudden stop, 6.3 step change): the join, what
//! the new walk does, and the filter's ZMP error.

mod regen_support;

use gait_core::generator::{GeneratorConfig, Pattern};
use gait_core::regen::Connection;
use gait_core::stage1::Phase;
use regen_support::*;

struct Run {
    base: Pattern,
    regen: Pattern,
}

fn run(name: &str) -> Run {
    let g = generator(GeneratorConfig::default());
    let mut out = scenario(name).run(&g).expect("scenario runs");
    assert_eq!(out.len(), 2);
    let (_, regen) = out.pop().expect("regenerated");
    let (_, base) = out.pop().expect("base");
    Run { base, regen }
}

fn report(name: &str, p: &Pattern) {
    for (k, s) in p.passes.iter().enumerate() {
        println!(
            "{name} pass {k}: max {:.3} mm, rms {:.3} mm",
            1e3 * s.max_error,
            1e3 * s.rms_error
        );
    }
}

/// The walk ends standing: feet side by side, CoM at rest over their midpoint.
fn assert_ends_standing(p: &Pattern) {
    let n = p.len() - 1;
    let (l, r) = (p.left_foot()[n], p.right_foot()[n]);
    assert!((l.x - r.x).abs() < 1e-9, "feet side by side: {l:?} {r:?}");
    assert!(((l.y - r.y) - 0.19).abs() < 1e-9, "standing width");
    let c = &p.stage1;
    let mid = 0.5 * (l + r);
    assert!((c.com[n].x - mid.x).abs() < 1e-9 && (c.com[n].y - mid.y).abs() < 1e-9);
    assert!(c.com_vel[n].norm() < 1e-9 && c.com_acc[n].norm() < 1e-9);
    assert_eq!(c.phase[n], Phase::DoubleSupport);
    // The whole-body CoM settles over the midpoint too (the filter's waist at rest).
    assert!((p.com[n].x - mid.x).abs() < 2e-3 && (p.com[n].y - mid.y).abs() < 2e-3);
}

#[test]
fn regen_sudden_stop_reverses_and_ends_standing_behind() {
    let Run { base, regen } = run("sudden_stop");
    report("sudden_stop", &regen);
    let cp = regen.connection.expect("regenerated");
    let k = cp.sample;
    assert_eq!(cp.step, 6);
    assert_eq!(cp.swing, gait_core::stage1::Side::Right);
    // 140 ms before the old touchdown of step 6, on the sample grid.
    let td = base.footsteps()[8].touchdown;
    assert!((cp.time - (td - 0.14)).abs() <= 0.5 * base.dt + 1e-12);
    assert_prefix_identical(&base, &regen, k);
    let jumps = assert_continuous(&base, &regen, k);
    println!("sudden_stop jumps / tolerance: {jumps:?}");

    let c = &regen.stage1;
    // The CoM moves forward at the connection, stops, and walks backward.
    assert!(c.com_vel[k].x > 0.1);
    let reverse = (k..regen.len())
        .find(|&i| c.com_vel[i].x < 0.0)
        .expect("reverses");
    assert!(c.com_vel[k..reverse].iter().all(|v| v.x >= 0.0));
    assert!(
        (reverse..regen.len()).any(|i| c.com_vel[i].x < -0.05),
        "walks backward"
    );
    // The first new step: 5 cm longer, the CoM turns around 2 cm before the foot.
    let land = regen.footsteps()[cp.support_footstep + 1];
    let support = regen.footsteps()[cp.support_footstep];
    assert!((land.position.x - support.position.x - 0.20).abs() < 1e-12);
    let x_max = c.com[k..].iter().map(|p| p.x).fold(f64::MIN, f64::max);
    // Sampled: within a dt^2 / 8 of the true turn-around.
    assert!(
        (x_max - (land.position.x - 0.02)).abs() < 1e-5,
        "apex {x_max} vs foot {:?}",
        land.position
    );
    // At least two steps backward, then standing behind the stop point.
    let back = regen.footsteps()[cp.support_footstep + 2..]
        .windows(2)
        .filter(|w| w[1].position.x < w[0].position.x - 0.1)
        .count();
    assert!(back >= 2, "{back} steps backward");
    assert_ends_standing(&regen);
    assert!(c.com[regen.len() - 1].x < c.com[k].x - 0.2);
    // ZMP: RMS over the regenerated part within 3 mm; the largest error sits in the
    // samples right after the connection (see the design notes: the filter cannot act on
    // the waist before the connection, and the swing's new motion starts there).
    // The README's figure (2.7 mm after 5 passes) must stay true to its printed digit: below
    // 2.75 mm. A larger error means the README (and docs/method.md) must change with it.
    let last = regen.passes.last().expect("passes");
    assert!(last.rms_error < 3e-3, "{last:?}");
    assert!(last.max_error < 2.75e-3, "{last:?}");
    assert!(regen.passes[1].rms_error > 10.0 * last.rms_error);
}

#[test]
fn regen_step_change_reaches_the_new_length_and_adapts_laterally() {
    let Run { base, regen } = run("step_change");
    report("step_change", &regen);
    let cp = regen.connection.expect("regenerated");
    let k = cp.sample;
    assert_prefix_identical(&base, &regen, k);
    let jumps = assert_continuous(&base, &regen, k);
    println!("step_change jumps / tolerance: {jumps:?}");
    let (i_s, i_l) = (cp.support_footstep, cp.support_footstep + 1);
    let (support, land) = (regen.footsteps()[i_s], regen.footsteps()[i_l]);
    let old_land = base.footsteps()[i_l];
    // The new length is reached, where the foot lands.
    assert!((land.position.x - support.position.x - 0.22).abs() < 1e-12);
    let n_land = (land.touchdown / regen.dt).ceil() as usize;
    assert!((regen.right_foot()[n_land] - land.position).norm() < 1e-12);
    // The swing travels about 8 cm in about 250 ms (paper: 0.11 m in 230 ms).
    let travel = (land.position - regen.right_foot()[k]).norm();
    let remaining = land.touchdown - cp.time;
    println!("step_change: the foot travels {travel:.3} m in {remaining:.3} s");
    assert!(travel > 0.07 && remaining < 0.3);
    // Nothing lateral was commanded, but the longer single support moves the foot outwards.
    let (new_step, old_step) = (regen.stage1.steps[cp.step], base.stage1.steps[cp.step]);
    assert!(new_step.exchange_time > old_step.exchange_time + 0.05);
    assert!(
        land.position.y < old_land.position.y - 0.03,
        "{land:?} vs {old_land:?}"
    );
    assert!(new_step.clamp.is_none());
    // Then it walks on and ends standing.
    assert!(regen.footsteps().len() == base.footsteps().len());
    assert_ends_standing(&regen);
    // The README's figure (2.9 mm after 5 passes), true to its printed digit: below 2.95 mm.
    let last = regen.passes.last().expect("passes");
    assert!(last.rms_error < 3e-3, "{last:?}");
    assert!(last.max_error < 2.95e-3, "{last:?}");
}

#[test]
fn regen_regular_walk_filter_below_3mm() {
    let g = generator(GeneratorConfig::default());
    let out = scenario("regular").run(&g).expect("runs");
    let p = &out[0].1;
    report("regular", p);
    assert!(
        p.passes[2].max_error < 3e-3,
        "two passes: {:?}",
        p.passes[2]
    );
    assert!(p.passes.last().expect("passes").max_error <= 1e-3);
    assert_ends_standing(p);
}

/// Regenerating with the walk the old pattern was already doing reproduces it: the stage-1
/// restart, the swing polynomial and every filter pass continue the old ones exactly.
#[test]
fn regen_with_the_same_command_reproduces_the_old_pattern() {
    // The continuation itself is exact; the join's least-squares fix (on by default) changes
    // the first samples after the join on purpose, so it is off here.
    let mut config = GeneratorConfig::default();
    config.filter.join_fix = false;
    let g = generator(config);
    let sc = scenario("regular");
    let command = sc.base_command().expect("command");
    let old = g.generate(&command.clone().into()).expect("base");
    for (step, seconds) in [(6, 0.14), (6, 0.3), (3, 0.2)] {
        let at = Connection::BeforeTouchdown { step, seconds };
        let mut same = command.clone();
        same.steps.drain(..step);
        same.first_swing = g.connection_point(&old, at).expect("connection").swing;
        let new = g
            .regenerate(&old, at, &same.clone().into())
            .expect("regenerates");
        let k = new.connection.expect("regenerated").sample;
        assert_eq!(new.len(), old.len());
        assert_prefix_identical(&old, &new, k);
        let worst = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        let dq = worst(&new.q, &old.q);
        let dw = new
            .waist
            .iter()
            .zip(&old.waist)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).norm()));
        let dz = new
            .zmp_multibody
            .iter()
            .zip(&old.zmp_multibody)
            .fold(0.0f64, |m, (a, b)| {
                m.max((a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            });
        println!("step {step}, {seconds} s before touchdown: |dq| {dq:e}, |dwaist| {dw:e}, |dzmp| {dz:e}");
        assert!(dq < 1e-9 && dw < 1e-9 && dz < 1e-8);
    }
}

/// The real-time setting (two passes, no pass 0, pass 1 evaluated every 30 ms) on
/// sudden_stop: after a join pass 1 is evaluated at every sample for 0.4 s, where the new
/// swing's disturbance is too fast for the spacing, so the regenerated pattern's error is
/// that of the same two passes at every sample (measured 12.67 mm every sample, 12.57 mm
/// thinned; 15.8 mm if thinned from the join on). The bound, 0.5 mm, is five times the
/// measured change and a sixth of what thinning the join would cost. Two passes are not
/// enough after a join (three reach 2.75 mm); this checks the thinning, not the two passes.
#[test]
fn regen_sudden_stop_in_the_real_time_setting_matches_every_sample_pass_1() {
    let run = |spacing| {
        let mut config = GeneratorConfig::default();
        config.filter.max_passes = 2;
        config.filter.evaluate_unfiltered = false;
        config.filter.intermediate_spacing = spacing;
        let g = generator(config);
        let mut out = scenario("sudden_stop").run(&g).expect("scenario runs");
        out.pop().expect("regenerated").1
    };
    let (every, thinned) = (run(0.0), run(0.03));
    report("every sample", &every);
    report("pass 1 every 30 ms", &thinned);
    let (e, t) = (
        every.passes.last().expect("passes").max_error,
        thinned.passes.last().expect("passes").max_error,
    );
    assert!((t - e).abs() < 0.5e-3, "{e} m -> {t} m");
}
