//! The multibody ZMP per sample (forward kinematics with velocities and accelerations, the
//! total momentum rate, the ZMP) from `(q, v, a)`, for the bundled humanoid and TALOS; also
//! the CoM/momentum-rate form, leg IK and the whole-body state from references.
//!
//! Run: `cargo bench -p gait-benches --bench multibody`. Compare with Pinocchio:
//! `python benches/compare_pinocchio_zmp.py`.
//!
//! ## Results
//! See `BENCHMARKS.md` at the repository root.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use gait_benches::multibody::{gaitbot_toml, random_states, talos_urdf};
use gait_core::math::Iso3;
use gait_core::multibody::{
    centroidal_momentum_rate, frame_placement, multibody_zmp, whole_body_state, BodyReference,
    Model, Side, WholeBodyData, WholeBodyReference,
};
use gait_core::robot::Robot;
use std::hint::black_box;

const STATES: usize = 256;

/// The full models, and their reduced forms as the whole-body state evaluates them (legs
/// free, the rest locked at the nominal posture).
fn models() -> Vec<(&'static str, Model)> {
    let mut out = Vec::new();
    match Robot::load(gaitbot_toml()) {
        Ok(r) => out.push(("gaitbot", r.model().clone())),
        Err(e) => eprintln!("gaitbot not loaded: {e}"),
    }
    match talos_urdf().map(|p| Model::from_urdf_file(p, None)) {
        Some(Ok(m)) => out.push(("talos", m)),
        Some(Err(e)) => eprintln!("TALOS not loaded: {e}"),
        None => eprintln!("TALOS (example-robot-data) not found: its benches are skipped"),
    }
    if let Ok(robot) = Robot::load(gaitbot_toml()) {
        if let Ok(wb) = robot.whole_body() {
            out.push(("gaitbot_reduced", wb.reduced_model().clone()));
        }
    }
    if let Some(Ok(robot)) = gait_benches::multibody::talos_robot() {
        if let Ok(wb) = robot.whole_body() {
            out.push(("talos_reduced", wb.reduced_model().clone()));
        }
    }
    out
}

fn zmp(c: &mut Criterion) {
    let mut group = c.benchmark_group("multibody_zmp");
    group.throughput(Throughput::Elements(1));
    for (name, model) in models() {
        let states = random_states(&model, STATES, 42);
        let mut data = model.create_data();
        let mut k = 0;
        group.bench_function(BenchmarkId::new("zmp", name), |b| {
            b.iter(|| {
                let (q, v, a) = &states[k % STATES];
                k += 1;
                black_box(multibody_zmp(&model, &mut data, q, v, a).map(|z| z.point))
            })
        });
        let mut k = 0;
        group.bench_function(BenchmarkId::new("centroidal_rate", name), |b| {
            b.iter(|| {
                let (q, v, a) = &states[k % STATES];
                k += 1;
                black_box(centroidal_momentum_rate(&model, &mut data, q, v, a).map(|c| c.rate))
            })
        });
    }
    group.finish();
}

fn ik(c: &mut Criterion) {
    let Ok(robot) = Robot::load(gaitbot_toml()) else {
        return;
    };
    let model = robot.model();
    let Ok(chain) = robot.leg_chain(Side::Left) else {
        return;
    };
    let Ok(wb) = robot.whole_body() else {
        return;
    };
    let mut data = model.create_data();
    let mut q = vec![0.0; model.nq()];
    q[2] = 0.75;
    q[6] = 1.0;
    q[7..].copy_from_slice(&robot.nominal_joint_positions());
    let pose = |data: &mut gait_core::multibody::Data, frame| -> Iso3 {
        frame_placement(model, data, &q, frame)
            .map(nalgebra::convert)
            .unwrap_or_else(|_| Iso3::identity())
    };
    let left = pose(&mut data, robot.left_sole_frame());
    let right = pose(&mut data, robot.right_sole_frame());
    let base = Iso3::translation(0.01, 0.0, 0.75);
    let mut group = c.benchmark_group("multibody_ik");
    group.throughput(Throughput::Elements(1));
    group.bench_function("leg_solve/gaitbot", |b| {
        b.iter(|| black_box(chain.solve(model, &base, &left, &[0.0; 6])))
    });
    let refs = WholeBodyReference {
        waist: BodyReference {
            linear_velocity: nalgebra::Vector3::new(0.2, 0.05, 0.0),
            linear_acceleration: nalgebra::Vector3::new(0.3, -0.4, 0.1),
            ..BodyReference::at_rest(base)
        },
        left_sole: BodyReference::at_rest(left),
        right_sole: BodyReference::at_rest(right),
    };
    let mut wd = WholeBodyData::new(model, &wb);
    group.bench_function("whole_body_state/gaitbot", |b| {
        b.iter(|| black_box(whole_body_state(model, &wb, &mut wd, &refs).map(|s| s.zmp.point)))
    });
    group.finish();
}

criterion_group!(benches, zmp, ik);
criterion_main!(benches);
