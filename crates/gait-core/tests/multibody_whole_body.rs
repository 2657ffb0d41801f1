//! The whole-body state from references on the bundled humanoid: the posture reproduces the
//! references, and the analytic velocities and accelerations agree with finite differences of
//! the posture (and so do the CoM velocity and the momentum-rate CoM acceleration).

use gait_core::math::{Iso3, Quat, Vec3};
use gait_core::multibody::{
    center_of_mass, frame_placement, whole_body_state, whole_body_trajectory, BodyReference,
    StateError, TrajectoryError, WholeBodyData, WholeBodyReference,
};
use gait_core::robot::Robot;
use nalgebra::{Translation3, Unit};

fn gaitbot() -> Robot {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/gaitbot.toml");
    Robot::load(path).expect("bundled model loads")
}

/// A frame rotating about a fixed axis by `angle(t)` and translating along `pos(t)`; exact
/// derivatives.
struct Motion1 {
    axis: Unit<Vec3>,
    angle: [f64; 3], // value, first and second derivative
    pos: [Vec3; 3],
}

impl Motion1 {
    fn reference(&self) -> BodyReference {
        BodyReference {
            pose: Iso3::from_parts(
                Translation3::from(self.pos[0]),
                Quat::from_axis_angle(&self.axis, self.angle[0]),
            ),
            linear_velocity: self.pos[1],
            angular_velocity: self.axis.into_inner() * self.angle[1],
            linear_acceleration: self.pos[2],
            angular_acceleration: self.axis.into_inner() * self.angle[2],
        }
    }
}

/// `(value, d/dt, d2/dt2)` of `amp * sin(w t + phase)`.
fn sine(amp: f64, w: f64, phase: f64, t: f64) -> [f64; 3] {
    let x = w * t + phase;
    [amp * x.sin(), amp * w * x.cos(), -amp * w * w * x.sin()]
}

fn vec3s(x: [f64; 3], y: [f64; 3], z: [f64; 3]) -> [Vec3; 3] {
    std::array::from_fn(|k| Vec3::new(x[k], y[k], z[k]))
}

/// The references at time `t`: the waist sways and turns, the left foot swings, the right
/// foot is still. `height` is the nominal waist height over the soles.
fn references(t: f64, height: f64, half_width: f64) -> WholeBodyReference {
    let c = |v: f64| [v, 0.0, 0.0];
    let add = |a: [f64; 3], b: [f64; 3]| [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
    let waist = Motion1 {
        axis: Unit::new_normalize(Vec3::new(0.3, 0.2, 0.93)),
        angle: sine(0.1, 1.3, 0.2, t),
        pos: vec3s(
            sine(0.05, 1.1, 0.0, t),
            sine(0.03, 2.0, 0.5, t),
            add(c(height - 0.03), sine(0.01, 3.0, 0.1, t)),
        ),
    };
    let left = Motion1 {
        axis: Unit::new_normalize(Vec3::new(0.1, 1.0, 0.2)),
        angle: sine(0.15, 1.7, 0.0, t),
        pos: vec3s(
            sine(0.08, 1.5, 0.3, t),
            add(c(half_width), sine(0.01, 1.0, 0.0, t)),
            add(c(0.03), sine(0.03, 2.5, 0.0, t)),
        ),
    };
    let right = Motion1 {
        axis: Unit::new_normalize(Vec3::z()),
        angle: [0.05, 0.0, 0.0],
        pos: vec3s(c(0.0), c(-half_width), c(0.0)),
    };
    WholeBodyReference {
        waist: waist.reference(),
        left_sole: left.reference(),
        right_sole: right.reference(),
    }
}

/// Waist height over the soles and half the sole separation in the nominal posture.
fn nominal_geometry(robot: &Robot) -> (f64, f64) {
    let model = robot.model();
    let mut data = model.create_data();
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    q[7..].copy_from_slice(&robot.nominal_joint_positions());
    let sole = frame_placement(model, &mut data, &q, robot.left_sole_frame()).expect("fk");
    (-sole.translation.z, sole.translation.y)
}

#[test]
fn whole_body_state_matches_references_and_finite_differences() {
    let robot = gaitbot();
    let model = robot.model();
    let wb = robot.whole_body().expect("legs");
    assert!(wb.leg(gait_core::multibody::Side::Left).is_analytic());
    let mut wd = WholeBodyData::new(model, &wb);
    let mut data = model.create_data();
    let (height, half_width) = nominal_geometry(&robot);
    let h = 1e-5;
    for k in 0..60 {
        let t = 0.05 * k as f64;
        let state_at = |wd: &mut WholeBodyData, t: f64| {
            let s = whole_body_state(model, &wb, wd, &references(t, height, half_width))
                .expect("reachable");
            (s.q.to_vec(), s.v.to_vec(), s.a.to_vec(), s.zmp.point)
        };
        let (qm, vm, _, _) = state_at(&mut wd, t - h);
        let (qp, vp, _, _) = state_at(&mut wd, t + h);
        let (q, v, a, _zmp) = state_at(&mut wd, t);
        let refs = references(t, height, half_width);
        // The posture reproduces the sole references.
        for (frame, r) in [
            (robot.left_sole_frame(), &refs.left_sole),
            (robot.right_sole_frame(), &refs.right_sole),
        ] {
            let got = frame_placement(model, &mut data, &q, frame).expect("fk");
            let want: gait_core::multibody::Pose3 = nalgebra::convert(r.pose);
            assert!((got.translation.vector - want.translation.vector).norm() < 1e-10);
            assert!((got.rotation.matrix() - want.rotation.matrix()).norm() < 1e-10);
        }
        // Joint rates and accelerations against central differences.
        for j in 0..model.njoints() {
            let fd_v = (qp[7 + j] - qm[7 + j]) / (2.0 * h);
            assert!(
                (fd_v - v[6 + j]).abs() < 1e-6,
                "joint {j} v {} fd {fd_v}",
                v[6 + j]
            );
            let fd_a = (vp[6 + j] - vm[6 + j]) / (2.0 * h);
            assert!(
                (fd_a - a[6 + j]).abs() < 1e-5,
                "joint {j} a {} fd {fd_a}",
                a[6 + j]
            );
        }
        // CoM velocity (P / m) and acceleration (dP/dt / m) against differences of the CoM.
        let com_of = |data: &mut gait_core::multibody::Data, q: &[f64], v: &[f64]| {
            *center_of_mass(model, data, q, v, &vec![0.0; model.nv()]).expect("com")
        };
        let cm = com_of(&mut data, &qm, &vm);
        let cp = com_of(&mut data, &qp, &vp);
        let c = *center_of_mass(model, &mut data, &q, &v, &a).expect("com");
        let fd_cv = (cp.position - cm.position) / (2.0 * h);
        let fd_ca = (cp.velocity - cm.velocity) / (2.0 * h);
        assert!(
            (fd_cv - c.velocity).norm() < 1e-6,
            "{fd_cv} vs {}",
            c.velocity
        );
        assert!(
            (fd_ca - c.acceleration).norm() < 1e-5,
            "{fd_ca} vs {}",
            c.acceleration
        );
    }
}

#[test]
fn trajectory_form_matches_samples_and_reports_the_failing_sample() {
    let robot = gaitbot();
    let model = robot.model();
    let wb = robot.whole_body().expect("legs");
    let mut wd = WholeBodyData::new(model, &wb);
    let (height, half_width) = nominal_geometry(&robot);
    let dt = 0.01;
    let n = 50;
    let mut refs: Vec<_> = (0..n)
        .map(|k| references(k as f64 * dt, height, half_width))
        .collect();
    let (nq, nv) = (model.nq(), model.nv());
    let mut q = vec![0.0; n * nq];
    let mut v = vec![0.0; n * nv];
    let mut a = vec![0.0; n * nv];
    let mut zmp = vec![0.0; n * 2];
    whole_body_trajectory(
        model, &wb, &mut wd, &refs, dt, &mut q, &mut v, &mut a, &mut zmp,
    )
    .expect("reachable");
    let mut wd2 = WholeBodyData::new(model, &wb);
    for (k, r) in refs.iter().enumerate() {
        let s = whole_body_state(model, &wb, &mut wd2, r).expect("reachable");
        assert_eq!(&q[k * nq..(k + 1) * nq], s.q);
        assert_eq!(zmp[2 * k], s.zmp.point.x);
    }
    // Sample 17's left sole is far below the hip: unreachable, reported with its time.
    refs[17].left_sole.pose.translation.z = -1.0;
    match whole_body_trajectory(
        model, &wb, &mut wd, &refs, dt, &mut q, &mut v, &mut a, &mut zmp,
    ) {
        Err(TrajectoryError::AtSample {
            sample: 17,
            time,
            error: StateError::Ik(gait_core::multibody::IkError::Unreachable { leg, distance }),
        }) => {
            assert!((time - 0.17).abs() < 1e-12);
            assert_eq!(leg, gait_core::multibody::Side::Left);
            assert!(distance > 0.0);
        }
        other => panic!("expected an unreachable sample 17, got {other:?}"),
    }
    // Wrong buffer size.
    let mut short = vec![0.0; 3];
    assert!(matches!(
        whole_body_trajectory(model, &wb, &mut wd, &refs, dt, &mut short, &mut v, &mut a, &mut zmp),
        Err(TrajectoryError::Size(_))
    ));
}

/// A straight knee is a singular leg Jacobian: the sole cannot move along the leg (here: up),
/// so joint rates for that sole velocity do not exist. The state is refused with the leg
/// named, not returned with rates of 1e15 rad/s (or NaN); slightly bent, it is computed.
#[test]
fn a_stretched_knee_is_refused_as_singular() {
    let robot = gaitbot();
    let model = robot.model();
    let wb = robot.whole_body().expect("legs");
    let mut wd = WholeBodyData::new(model, &wb);
    let mut data = model.create_data();
    // Every joint at zero: both legs straight (gaitbot's knee range starts at 0).
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    q[2] = 1.0;
    let sole = |data: &mut gait_core::multibody::Data, q: &[f64], f: usize| -> Iso3 {
        nalgebra::convert(frame_placement(model, data, q, f).expect("fk"))
    };
    let waist = BodyReference::at_rest(Iso3::translation(0.0, 0.0, 1.0));
    let (l, r) = (robot.left_sole_frame(), robot.right_sole_frame());
    let mut left = BodyReference::at_rest(sole(&mut data, &q, l));
    left.linear_velocity = Vec3::new(0.0, 0.0, 0.1);
    let refs = WholeBodyReference {
        waist,
        left_sole: left,
        right_sole: BodyReference::at_rest(sole(&mut data, &q, r)),
    };
    match whole_body_state(model, &wb, &mut wd, &refs) {
        Err(StateError::Singular { leg }) => assert_eq!(leg, gait_core::multibody::Side::Left),
        Err(e) => panic!("expected a singular left leg, got {e}"),
        Ok(s) => panic!("expected a singular left leg, got v = {:?}", &s.v[..12]),
    }
    // Bent by lowering the waist 2 cm: finite, moderate rates.
    let mut lowered = refs;
    lowered.waist.pose.translation.vector.z -= 0.02;
    let s = whole_body_state(model, &wb, &mut wd, &lowered).expect("bent knees");
    assert!(
        s.v.iter().all(|x| x.is_finite() && x.abs() < 10.0),
        "{:?}",
        s.v
    );
}
