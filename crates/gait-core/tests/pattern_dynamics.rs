//! The pattern's inverse dynamics on the regular walk of the paper (sec. 6.1), gaitbot and
//! TALOS, in the default and the real-time settings, and after a regeneration.
//!
//! What the physics requires of every sample:
//! - the two sole wrenches sum to the total contact wrench of the multibody momentum rate
//!   (`multibody_zmp`'s `f = dP/dt - m g`, `n_O = dL_O/dt - c x m g`): to 1e-9 N and N m,
//!   round-off on forces of ~1e3 N with moment arms of metres;
//! - in single support the swing foot's wrench is zero (exactly: it is assigned);
//! - each loaded foot's CoP is inside its sole (the sole frame's rectangle at the sample);
//! - normal forces are non-negative;
//! - the torques are the pattern's state's (recomputed on the full model with
//!   `inverse_dynamics`, equal to round-off, 1e-9 N m) and the base needs no wrench (the
//!   residual is round-off, below 1e-8);
//! - on the regular walk no torque reaches its URDF effort limit.
//!
//! Pinocchio's RNEA with the same wrenches is the independent check, in
//! `tests/test_pattern_dynamics.py`.

mod common;
mod regen_support;

use std::path::{Path, PathBuf};

use gait_core::generator::{Generator, GeneratorConfig, Pattern};
use gait_core::multibody::{
    cop_margin, frame_placement, inverse_dynamics, multibody_zmp, Soles, Support,
};
use gait_core::robot::{Robot, RobotDescription};
use gait_core::stage1::{Phase, WalkCommand};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn talos() -> Option<Robot> {
    let Some(urdf) = common::talos_urdf() else {
        assert!(
            std::env::var_os("GAIT_REQUIRE_TALOS").is_none(),
            "TALOS URDF (example-robot-data) not found"
        );
        eprintln!("skipped: example-robot-data's TALOS not installed");
        return None;
    };
    let description =
        RobotDescription::from_file(repo().join("models/talos.toml")).expect("talos.toml");
    Some(Robot::from_urdf(urdf, description).expect("TALOS loads"))
}

fn real_time() -> GeneratorConfig {
    let mut config = GeneratorConfig::default();
    config.filter.max_passes = 2;
    config.filter.evaluate_unfiltered = false;
    config.filter.intermediate_spacing = 0.03;
    config
}

fn regular() -> WalkCommand {
    WalkCommand::uniform(14, 0.15, 0.19, 0.082)
}

/// Checks every sample of `pattern` (module doc); returns the smallest CoP margin inside a
/// loaded sole (m), the largest torque over effort ratio and the largest difference from the
/// full model's RNEA (N m).
fn check(name: &str, robot: &Robot, pattern: &Pattern) -> (f64, f64, f64) {
    let model = robot.model();
    let mut data = model.create_data();
    let desc = robot.description();
    let soles = Soles {
        frames: [robot.left_sole_frame(), robot.right_sole_frame()],
        length: desc.feet.sole_length,
        width: desc.feet.sole_width,
    };
    let d = &pattern.dynamics;
    let nj = model.njoints();
    assert_eq!(d.tau.len(), pattern.len() * nj);
    let (mut inside, mut ratio, mut worst) = (f64::INFINITY, 0.0f64, 0.0f64);
    for k in 0..pattern.len() {
        let (q, v, a) = (pattern.q_at(k), pattern.v_at(k), pattern.a_at(k));
        let total = *multibody_zmp(model, &mut data, q, v, a).expect("zmp");
        let wrenches = d.wrenches_at(k);
        let mut force = nalgebra::Vector3::zeros();
        let mut moment = nalgebra::Vector3::zeros();
        let cops = [d.left_cop[k], d.right_cop[k]];
        for (side, w) in wrenches.iter().enumerate() {
            let sole = frame_placement(model, &mut data, q, soles.frames[side]).expect("fk");
            let o = sole.translation.vector;
            let f = nalgebra::Vector3::new(w[0], w[1], w[2]);
            force += f;
            moment += nalgebra::Vector3::new(w[3], w[4], w[5]) + o.cross(&f);
            assert!(f.z >= 0.0, "{name}: sample {k} normal force {} N", f.z);
            let swing = matches!(
                (pattern.phase()[k], side),
                (Phase::LeftSupport, 1) | (Phase::RightSupport, 0)
            );
            if swing {
                assert!(w.iter().all(|&x| x == 0.0), "{name}: swing wrench {w:?}");
            } else if f.z > 0.0 {
                let margin = cop_margin(&cops[side], &sole, &soles);
                assert!(
                    margin <= 1e-12,
                    "{name}: sample {k} CoP {side} outside its sole by {margin} m"
                );
                inside = inside.min(-margin);
            }
        }
        let df = (force - total.force).norm();
        let dm = (moment - total.moment).norm();
        assert!(
            df < 1e-9 && dm < 1e-9,
            "{name}: sample {k}: {df} N, {dm} N m"
        );
        let support = match pattern.phase()[k] {
            Phase::LeftSupport => Support::Left,
            Phase::RightSupport => Support::Right,
            Phase::DoubleSupport => Support::Double,
        };
        let out = inverse_dynamics(model, &mut data, q, v, a, &soles, support).expect("id");
        // The generator computes them on the one-pass route (`multibody/leg_torques.rs`):
        // the same RNEA from the filter's own momentum rates, in base axes, the locked joints
        // as a linear form; equal to the full model's pass to round-off of sums of terms up
        // to ~1e3 N m (1e-12 N m seen).
        for (j, (x, y)) in out.tau.iter().zip(pattern.tau_at(k)).enumerate() {
            worst = worst.max((x - y).abs());
            assert!(
                (x - y).abs() <= 1e-9,
                "{name}: sample {k}, joint {j}: {y} N m, the full model's RNEA {x}"
            );
        }
        let r = out.residual;
        assert!(
            r.force.norm() < 1e-8 && r.moment.norm() < 1e-8,
            "{name}: base residual {r:?}"
        );
        for (t, l) in out.tau.iter().zip(&model.limits) {
            ratio = ratio.max(t.abs() / l.effort);
        }
    }
    (inside, ratio, worst)
}

fn check_walk(name: &str, robot: &Robot) {
    for (setting, config) in [
        ("default", GeneratorConfig::default()),
        ("real time", real_time()),
    ] {
        let g = Generator::new(robot, config).expect("generator");
        let pattern = g.generate(&regular().into()).expect("regular walk");
        let (inside, ratio, worst) = check(name, robot, &pattern);
        eprintln!(
            "{name} {setting}: CoPs at least {:.1} mm inside the soles; largest |tau|/effort \
             {ratio:.3}; |tau - full-model RNEA| <= {worst:.1e} N m",
            1e3 * inside,
        );
        assert!(
            !pattern.dynamics.effort_exceeded(),
            "{name}: {:?}",
            pattern.dynamics.effort_excesses
        );
        assert!(ratio < 1.0);
    }
}

#[test]
fn the_regular_walk_has_consistent_wrenches_and_torques_on_gaitbot() {
    let robot = Robot::load(repo().join("models/gaitbot.toml")).expect("gaitbot");
    check_walk("gaitbot", &robot);
}

#[test]
fn the_regular_walk_has_consistent_wrenches_and_torques_on_talos() {
    let Some(robot) = talos() else { return };
    check_walk("talos", &robot);
}

/// A regenerated pattern (a stop from mid-walk) keeps the old torques before the join and
/// has the new state's after it.
#[test]
fn a_regenerated_pattern_has_the_torques_of_its_state() {
    let robot = Robot::load(repo().join("models/gaitbot.toml")).expect("gaitbot");
    let g = Generator::new(&robot, real_time()).expect("generator");
    let sc = regen_support::scenario("sudden_stop");
    let old = g
        .generate(&sc.base_command().expect("command").into())
        .expect("walk");
    let r = &sc.regenerate[0];
    let cp = g.connection_point(&old, r.connection).expect("connection");
    let command = r.walk.command(cp.swing, &r.label).expect("command");
    let new = g
        .regenerate(&old, r.connection, &command.into())
        .expect("regeneration");
    let k0 = new.connection.expect("joined").sample;
    let nj = robot.model().njoints();
    assert_eq!(new.dynamics.tau[..k0 * nj], old.dynamics.tau[..k0 * nj]);
    check("gaitbot regenerated", &robot, &new);
}

/// A torque over its limit is reported, not refused: with the effort limits cut to a tenth
/// of the largest torque, every joint that exceeds it is listed with its peak.
#[test]
fn a_torque_over_its_limit_is_reported() {
    let robot = Robot::load(repo().join("models/gaitbot.toml")).expect("gaitbot");
    let g = Generator::new(&robot, real_time()).expect("generator");
    let pattern = g.generate(&regular().into()).expect("walk");
    let nj = robot.model().njoints();
    let peak = |j: usize| {
        (0..pattern.len())
            .map(|k| pattern.dynamics.tau[k * nj + j].abs())
            .fold(0.0, f64::max)
    };
    let largest = (0..nj).map(peak).fold(0.0, f64::max);
    let mut model = robot.model().clone();
    for l in &mut model.limits {
        l.effort = 0.1 * largest;
    }
    let weak = Robot::new(model, robot.description().clone()).expect("robot");
    let g = Generator::new(&weak, real_time()).expect("generator");
    let pattern = g.generate(&regular().into()).expect("walk, not an error");
    assert!(pattern.dynamics.effort_exceeded());
    let over: Vec<usize> = (0..nj).filter(|&j| peak(j) > 0.1 * largest).collect();
    let listed: Vec<usize> = pattern
        .dynamics
        .effort_excesses
        .iter()
        .map(|e| e.joint)
        .collect();
    assert_eq!(listed, over);
    for e in &pattern.dynamics.effort_excesses {
        assert!((e.excess - (peak(e.joint) - 0.1 * largest)).abs() < 1e-12);
        assert_eq!(e.torque.abs(), peak(e.joint));
        assert!(e.samples.0 <= e.peak_sample && e.peak_sample <= e.samples.1);
        assert!(e.count >= 1 && e.count <= e.samples.1 - e.samples.0 + 1);
    }
}
