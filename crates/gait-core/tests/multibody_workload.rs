//! A fixed multibody workload for instruction counts (callgrind) and a checksum of its
//! results, to compare two builds: `cargo test --release -p gait-core --test
//! multibody_workload -- --ignored --nocapture` prints the checksum; under
//! `valgrind --tool=callgrind --toggle-collect='*workload*'` the instruction count.

use gait_core::math::{Iso3, Vec3};
use gait_core::multibody::{
    frame_placement, multibody_zmp, whole_body_state, BodyReference, LegChain, Side, WholeBody,
    WholeBodyData, WholeBodyReference,
};
use gait_core::robot::Robot;
use std::hint::black_box;
use std::path::Path;

const SAMPLES: usize = 4000;

#[inline(never)]
fn workload(
    robot: &Robot,
    chain: &LegChain,
    wb: &WholeBody,
    wd: &mut WholeBodyData,
    left: Iso3,
    right: Iso3,
) -> [f64; 4] {
    let model = robot.model();
    let mut sums = [0.0; 4];
    let mut data = model.create_data();
    for k in 0..SAMPLES {
        let t = k as f64 * 0.005;
        let (s, c) = (2.0 * t).sin_cos();
        let base = Iso3::translation(0.02 * s, 0.03 * c, 0.74 + 0.005 * s);
        let lift = Iso3::translation(0.03 * s, 0.0, 0.02 * (1.0 + c));
        let refs = WholeBodyReference {
            waist: BodyReference {
                linear_velocity: Vec3::new(0.04 * c, -0.06 * s, 0.01 * c),
                linear_acceleration: Vec3::new(-0.08 * s, -0.12 * c, -0.02 * s),
                angular_velocity: Vec3::new(0.0, 0.0, 0.05 * c),
                ..BodyReference::at_rest(base)
            },
            left_sole: BodyReference {
                linear_velocity: Vec3::new(0.06 * c, 0.0, -0.04 * s),
                linear_acceleration: Vec3::new(-0.12 * s, 0.0, -0.08 * c),
                ..BodyReference::at_rest(lift * left)
            },
            right_sole: BodyReference::at_rest(right),
        };
        if let Ok(state) = whole_body_state(model, wb, wd, &refs) {
            sums[0] += state.zmp.point.x + state.zmp.point.y;
            sums[1] += state.v.iter().sum::<f64>() + state.a.iter().sum::<f64>();
        }
        let target = lift * left;
        if let Ok(q) = chain.solve(model, &base, &target, &[0.0, 0.0, -0.3, 0.6, -0.3, 0.0]) {
            sums[2] += q.iter().sum::<f64>();
        }
        let q = wd.q().to_vec();
        if let Ok(z) = multibody_zmp(model, &mut data, &q, wd.v(), wd.a()) {
            sums[3] += z.point.x - z.point.y;
        }
    }
    black_box(sums)
}

#[test]
#[ignore = "a workload for callgrind, run by hand"]
fn multibody_workload() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot = Robot::load(root.join("models/gaitbot.toml")).expect("gaitbot");
    let model = robot.model();
    let chain = robot.leg_chain(Side::Left).expect("leg");
    let wb = robot.whole_body().expect("legs");
    let mut wd = WholeBodyData::new(model, &wb);
    let mut q = vec![0.0; model.nq()];
    q[2] = 0.75;
    q[6] = 1.0;
    q[7..].copy_from_slice(&robot.nominal_joint_positions());
    let mut data = model.create_data();
    let left: Iso3 = nalgebra::convert(
        frame_placement(model, &mut data, &q, robot.left_sole_frame()).expect("l"),
    );
    let right: Iso3 = nalgebra::convert(
        frame_placement(model, &mut data, &q, robot.right_sole_frame()).expect("r"),
    );
    let sums = workload(&robot, &chain, &wb, &mut wd, left, right);
    println!(
        "checksum {:.17e} {:.17e} {:.17e} {:.17e}",
        sums[0], sums[1], sums[2], sums[3]
    );
}
