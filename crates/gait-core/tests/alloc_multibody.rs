//! The multibody hot paths allocate nothing after construction: forward kinematics, frame
//! placements, the centroidal algorithms, the ZMP, leg IK and the whole-body state and
//! trajectory. A counting global allocator counts allocation calls (not live bytes, which
//! would hide an allocate-then-free); the count must stay zero on the first call after
//! construction and on repeated calls.
//!
//! One test function only: the counter is global, and parallel tests would count each other.

mod counting_alloc;

use counting_alloc::allocations as count;

use gait_core::math::Iso3;
use gait_core::multibody::{
    center_of_mass, centroidal_momentum, centroidal_momentum_rate, forward_kinematics,
    forward_kinematics_motion, frame_placement, frame_placements, inverse_dynamics, multibody_zmp,
    whole_body_state, whole_body_trajectory, BodyReference, Side, Soles, Support, WholeBodyData,
    WholeBodyReference,
};
use gait_core::robot::Robot;

#[test]
fn multibody_hot_paths_do_not_allocate() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/gaitbot.toml");
    let robot = Robot::load(path).expect("bundled model loads");
    let model = robot.model();
    let mut data = model.create_data();
    let nominal = robot.nominal_joint_positions();
    let mut q = vec![0.0; model.nq()];
    q[2] = 0.8;
    q[6] = 1.0;
    q[7..].copy_from_slice(&nominal);
    let v: Vec<f64> = (0..model.nv()).map(|i| 0.01 * i as f64).collect();
    let a: Vec<f64> = (0..model.nv()).map(|i| 0.02 * i as f64 - 0.1).collect();
    let sole = robot.left_sole_frame();
    let chain = robot.leg_chain(Side::Left).expect("leg");
    let wb = robot.whole_body().expect("legs");
    let mut wd = WholeBodyData::new(model, &wb);
    let base = Iso3::translation(0.0, 0.0, 0.8);
    let target: Iso3 = {
        let t = frame_placement(model, &mut data, &q, sole).expect("fk");
        nalgebra::convert(t)
    };
    let seed = [0.0; 6];
    let right: Iso3 = {
        let t = frame_placement(model, &mut data, &q, robot.right_sole_frame()).expect("fk");
        nalgebra::convert(t)
    };
    let refs = WholeBodyReference {
        waist: BodyReference::at_rest(base),
        left_sole: BodyReference::at_rest(target),
        right_sole: BodyReference::at_rest(right),
    };
    let traj = vec![refs; 20];
    let (nq, nv) = (model.nq(), model.nv());
    let mut q_out = vec![0.0; 20 * nq];
    let mut v_out = vec![0.0; 20 * nv];
    let mut a_out = vec![0.0; 20 * nv];
    let mut zmp_out = vec![0.0; 40];
    // Fresh buffers, not yet used by any algorithm.
    let mut fresh = model.create_data();
    let mut fresh_wd = WholeBodyData::new(model, &wb);

    for round in 0..3 {
        let d = if round == 0 { &mut fresh } else { &mut data };
        let (n, r) = count(|| forward_kinematics(model, d, &q).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "forward_kinematics, round {round}");
        let (n, r) = count(|| forward_kinematics_motion(model, d, &q, &v, &a).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "forward_kinematics_motion");
        let (n, r) = count(|| frame_placements(model, d, &q).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "frame_placements");
        let (n, r) = count(|| frame_placement(model, d, &q, sole).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "frame_placement");
        let (n, r) = count(|| center_of_mass(model, d, &q, &v, &a).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "center_of_mass");
        let (n, r) = count(|| centroidal_momentum(model, d, &q, &v).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "centroidal_momentum");
        let (n, r) = count(|| centroidal_momentum_rate(model, d, &q, &v, &a).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "centroidal_momentum_rate");
        let (n, r) = count(|| multibody_zmp(model, d, &q, &v, &a).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "multibody_zmp");
        let soles = Soles {
            frames: [sole, robot.right_sole_frame()],
            length: 0.2,
            width: 0.1,
        };
        for support in [Support::Left, Support::Right, Support::Double] {
            let (n, r) =
                count(|| inverse_dynamics(model, d, &q, &v, &a, &soles, support).map(|_| ()));
            assert_eq!((n, r), (0, Ok(())), "inverse_dynamics {support:?}");
        }
        // Errors are Copy: refusing bad input allocates nothing either.
        let (n, r) = count(|| multibody_zmp(model, d, &q[1..], &v, &a).is_err());
        assert_eq!((n, r), (0, true), "multibody_zmp error");
        let (n, r) = count(|| chain.solve(model, &base, &target, &seed).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "LegChain::solve");
        let w = if round == 0 { &mut fresh_wd } else { &mut wd };
        let (n, r) = count(|| whole_body_state(model, &wb, w, &refs).map(|_| ()));
        assert_eq!((n, r), (0, Ok(())), "whole_body_state");
        let (n, r) = count(|| {
            whole_body_trajectory(
                model,
                &wb,
                w,
                &traj,
                0.01,
                &mut q_out,
                &mut v_out,
                &mut a_out,
                &mut zmp_out,
            )
        });
        assert_eq!((n, r), (0, Ok(())), "whole_body_trajectory");
    }
}
