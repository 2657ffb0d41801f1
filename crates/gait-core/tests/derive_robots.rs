//! `Robot::derive` on example-robot-data's humanoids, from their original URDFs: what it
//! derives stands the robot as a nominal posture must (soles flat on the ground, the CoM over
//! their midpoint at `com_height`), the TOML it writes loads back to the same robot, and bad
//! inputs are typed errors naming what to change.

mod common;

use std::path::PathBuf;

use gait_core::multibody::{center_of_mass, frame_placements, Data};
use gait_core::robot::derive::{derive, DeriveOptions};
use gait_core::robot::{ModelError, Robot, RobotDescription};

/// The humanoids that load with no option (relative to example-robot-data's `robots`).
const ROBOTS: [&str; 8] = [
    "talos_data/robots/talos_reduced.urdf",
    "icub_description/robots/icub.urdf",
    "icub_description/robots/icub_reduced.urdf",
    "romeo_description/urdf/romeo.urdf",
    "g1_description/urdf/g1_29dof_rev_1_0.urdf",
    "g1_description/urdf/g1_29dof_with_hand_rev_1_0.urdf",
    "alexander_description/urdf/alexander_v1.lowerBodyOnly.urdf",
    "human_description/robots/human.urdf",
];

fn path(relative: &str) -> Option<PathBuf> {
    common::example_robot_or_skip(relative)
}

/// Soles flat (normal vertical to 1e-9), on the ground (z = 0 to 1e-9 m), side by side at
/// `foot_separation`, and the CoM over their midpoint (1e-9 m) at `com_height` (1e-9 m): the
/// posture solve's tolerance is 1e-10 m and the IK's 1e-10.
fn assert_stands(robot: &Robot, name: &str) {
    let model = robot.model();
    let q = robot.nominal_configuration().expect("nominal q");
    let mut data = Data::new(model);
    let frames = frame_placements(model, &mut data, &q).expect("frames");
    let soles = [robot.left_sole_frame(), robot.right_sole_frame()].map(|f| frames[f]);
    for sole in &soles {
        let normal = sole.rotation * nalgebra::Vector3::z();
        assert!(
            (normal.z - 1.0).abs() < 1e-9,
            "{name}: sole normal {normal:?}"
        );
        assert!(
            sole.translation.vector.z.abs() < 1e-9,
            "{name}: sole {sole:?}"
        );
    }
    let separation = soles[0].translation.vector.y - soles[1].translation.vector.y;
    let d = robot.description();
    assert!(
        (separation - d.nominal.foot_separation).abs() < 1e-9,
        "{name}: {separation}"
    );
    let zeros = vec![0.0; model.nv()];
    let com = center_of_mass(model, &mut data, &q, &zeros, &zeros)
        .expect("com")
        .position;
    assert!(
        com.x.abs() < 1e-9 && com.y.abs() < 1e-9,
        "{name}: CoM {com:?}"
    );
    assert!(
        (com.z - d.nominal.com_height).abs() < 1e-9,
        "{name}: CoM {com:?}"
    );
}

#[test]
fn every_humanoid_loads_from_its_urdf_stands_and_round_trips_through_toml() {
    for relative in ROBOTS {
        let Some(urdf) = path(relative) else { continue };
        let derived =
            derive(&urdf, &DeriveOptions::default()).unwrap_or_else(|e| panic!("{relative}: {e}"));
        let robot = Robot::from_urdf(&urdf, derived.description.clone())
            .unwrap_or_else(|e| panic!("{relative}: {e}"));
        assert_stands(&robot, relative);
        let text = derived.to_toml(&urdf.display().to_string());
        let back = RobotDescription::from_toml_str(&text, relative).expect("toml parses");
        assert_eq!(back, derived.description, "{relative}:\n{text}");
        let reloaded = Robot::from_urdf(&urdf, back).expect("reloads");
        assert_eq!(reloaded, robot, "{relative}");
    }
}

#[test]
fn icub_is_turned_and_human_is_stood_up() {
    // iCub's base link has x backwards (the feet lie at -y of the left hip); human's has y up.
    for (relative, rpy) in [
        (
            "icub_description/robots/icub.urdf",
            [0.0, 0.0, std::f64::consts::PI],
        ),
        (
            "human_description/robots/human.urdf",
            [std::f64::consts::FRAC_PI_2, 0.0, 0.0],
        ),
    ] {
        let Some(urdf) = path(relative) else { continue };
        let derived = derive(&urdf, &DeriveOptions::default()).expect(relative);
        let got = derived
            .description
            .frames
            .base_rpy
            .expect("a base rotation");
        let turn = |r: [f64; 3]| gait_core::robot::frames::rotation_of_rpy(&r);
        assert!(
            turn(got).angle_to(&turn(rpy)) < 1e-12,
            "{relative}: {got:?}"
        );
    }
}

#[test]
fn a_given_com_height_sets_the_knee_bend() {
    let Some(urdf) = path("talos_data/robots/talos_reduced.urdf") else {
        return;
    };
    let options = DeriveOptions {
        com_height: Some(0.85),
        ..DeriveOptions::default()
    };
    let robot = Robot::derive(&urdf, &options).expect("TALOS at 0.85 m");
    assert_stands(&robot, "talos 0.85");
    assert!((robot.com_height() - 0.85).abs() < 1e-9);
    // Out of reach (above the straight-legged CoM): refused with the range.
    let too_high = DeriveOptions {
        com_height: Some(1.2),
        ..DeriveOptions::default()
    };
    let err = Robot::derive(&urdf, &too_high).expect_err("too high");
    assert!(
        matches!(&err, ModelError::InvalidDescription { field, .. } if field == "com_height"),
        "{err:?}"
    );
    assert!(err.to_string().contains("1.2 m"), "{err}");
}

#[test]
fn a_com_height_that_disagrees_with_the_posture_is_refused() {
    // TALOS's own description with com_height 5 cm off: the LIPM would not be the robot's.
    let Some(urdf) = path("talos_data/robots/talos_reduced.urdf") else {
        return;
    };
    let toml = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/talos.toml"),
    )
    .expect("talos.toml");
    let mut description = RobotDescription::from_toml_str(&toml, "talos.toml").expect("parses");
    Robot::from_urdf(&urdf, description.clone()).expect("TALOS as described");
    description.nominal.com_height += 0.05;
    let err = Robot::from_urdf(&urdf, description).expect_err("5 cm off");
    assert!(
        matches!(&err, ModelError::InvalidDescription { field, .. } if field == "nominal.com_height"),
        "{err:?}"
    );
    let message = err.to_string();
    for part in ["0.926", "0.876", "+0.0500 m off", "0.001 m"] {
        assert!(message.contains(part), "'{message}' lacks '{part}'");
    }
}

#[test]
fn bolt_is_refused_because_its_legs_have_three_joints() {
    let Some(urdf) = path("bolt_description/robots/bolt.urdf") else {
        return;
    };
    let err = Robot::derive(&urdf, &DeriveOptions::default()).expect_err("bolt");
    assert!(
        matches!(err, ModelError::NotDerivable { what: "legs", .. }),
        "{err:?}"
    );
    let message = err.to_string();
    for part in ["3 moving joints", "need 6"] {
        assert!(message.contains(part), "'{message}' lacks '{part}'");
    }
}

#[test]
fn a_foot_without_geometry_needs_a_sole_offset_and_size() {
    let Some(urdf) = path("simple_humanoid_description/urdf/simple_humanoid.urdf") else {
        return;
    };
    let err = Robot::derive(&urdf, &DeriveOptions::default()).expect_err("no sole");
    assert!(
        matches!(err, ModelError::NotDerivable { what: "sole", .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("sole_offset"), "{err}");
    let options = DeriveOptions {
        sole_offset: Some([0.0, 0.0, -0.05]),
        sole_size: Some((0.2, 0.1)),
        ..DeriveOptions::default()
    };
    // With a sole, the posture is reached and refused: simple_humanoid's ankle pitch limits
    // are [0, 2.618] rad on both legs, and a bent knee over a flat sole needs it negative.
    let err = Robot::derive(&urdf, &options).expect_err("ankle limits");
    assert!(
        matches!(
            err,
            ModelError::NotDerivable {
                what: "nominal posture",
                ..
            }
        ),
        "{err:?}"
    );
    let message = err.to_string();
    for part in ["LEG_ANKLE_P", "outside its limits [0, 2.618]"] {
        assert!(message.contains(part), "'{message}' lacks '{part}'");
    }
}

#[test]
fn bad_feet_and_soles_are_typed_errors_naming_them() {
    let Some(urdf) = path("talos_data/robots/talos_reduced.urdf") else {
        return;
    };
    let with = |left: &str, right: &str| DeriveOptions {
        left_foot: Some(left.to_owned()),
        right_foot: Some(right.to_owned()),
        ..DeriveOptions::default()
    };
    // A foot name the URDF does not have.
    let err = Robot::derive(&urdf, &with("left_foot_link", "leg_right_6_link")).expect_err("name");
    assert!(matches!(err, ModelError::UnknownLink { .. }), "{err:?}");
    assert!(err.to_string().contains("left_foot_link"), "{err}");
    // A leg of five joints (the foot named at the ankle pitch) and of seven (a gripper is
    // 7 arm joints below the torso's 2: nine).
    for (foot, count) in [
        ("leg_left_5_link", "5 moving joints"),
        ("arm_left_5_link", "7 moving joints"),
    ] {
        let err = Robot::derive(&urdf, &with(foot, "leg_right_6_link")).expect_err(foot);
        assert!(
            matches!(err, ModelError::LegNotSerialChain { leg: "left", .. }),
            "{err:?}"
        );
        let message = err.to_string();
        assert!(
            message.contains(count) && message.contains(foot),
            "{message}"
        );
    }
    // A sole offset at the ankle axis: inside the foot, whose collision mesh reaches about
    // 10 cm below it.
    let inside = DeriveOptions {
        sole_offset: Some([0.0, 0.0, 0.0]),
        ..DeriveOptions::default()
    };
    let err = Robot::derive(&urdf, &inside).expect_err("inside");
    assert!(
        matches!(&err, ModelError::InvalidDescription { field, .. } if field == "sole_offset"),
        "{err:?}"
    );
    assert!(err.to_string().contains("inside the foot"), "{err}");
}
