//! The loader is as tolerant as Pinocchio where a model is physically fine (a file-less
//! `<texture/>`, inertias within round-off of valid, massless links on moving joints), still
//! refuses the truly invalid, and lists every invalid link in one error. Checked on
//! hand-written URDFs and on example-robot-data's iCub, Romeo and human.

mod common;

use gait_core::multibody::Model;
use gait_core::robot::ModelError;

/// A two-link robot whose base has the rotational inertia `inertia` (ixx iyy izz ixy ixz
/// iyz as URDF attributes) and the arm a unit inertia; `material` goes into the base's visual.
fn two_links(inertia: &str, material: &str) -> String {
    format!(
        r#"<robot name="two">
        <link name="base"><inertial><mass value="1"/><inertia {inertia}/></inertial>
          <visual><geometry><box size="0.1 0.1 0.1"/></geometry>{material}</visual></link>
        <link name="arm"><inertial><mass value="1"/>
          <inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
        <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
          <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
    )
}

const UNIT: &str = r#"ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0""#;

#[test]
fn a_texture_without_file_is_ignored_as_urdfdom_does() {
    let plain = Model::from_urdf_str(&two_links(UNIT, ""), None).expect("plain");
    for material in [
        r#"<material name="grey"><texture /><color rgba="0.5 0.5 0.5 1"/></material>"#,
        r#"<material name="grey"><texture></texture></material>"#,
    ] {
        let model = Model::from_urdf_str(&two_links(UNIT, material), None).expect(material);
        assert_eq!(model, plain, "{material}");
    }
}

#[test]
fn inertias_within_round_off_of_valid_are_accepted() {
    // iCub's point-mass links: entries of 1e-20 kg m^2 whose trace is -1.1e-19; a
    // negative principal moment and a triangle-inequality excess of 1e-12 of the trace.
    for inertia in [
        r#"ixx="-5.42101e-20" iyy="-5.42101e-20" izz="0" ixy="0" ixz="0" iyz="0""#,
        r#"ixx="-1e-12" iyy="1" izz="1" ixy="0" ixz="0" iyz="0""#,
        r#"ixx="0.5" iyy="0.5" izz="1.000000000002" ixy="0" ixz="0" iyz="0""#,
    ] {
        Model::from_urdf_str(&two_links(inertia, ""), None).expect(inertia);
    }
}

#[test]
fn inertias_beyond_round_off_are_refused_with_value_and_range() {
    let cases = [
        (
            r#"ixx="-1e-3" iyy="1" izz="1" ixy="0" ixz="0" iyz="0""#,
            "positive semi-definite",
        ),
        (
            r#"ixx="0.5" iyy="0.5" izz="1.001" ixy="0" ixz="0" iyz="0""#,
            "triangle inequality",
        ),
    ];
    for (inertia, rule) in cases {
        let err = Model::from_urdf_str(&two_links(inertia, ""), None).expect_err(inertia);
        assert!(matches!(err, ModelError::InvalidInertia { .. }), "{err:?}");
        let message = err.to_string();
        for part in ["'base'", rule, "admissible", "kg m^2"] {
            assert!(message.contains(part), "'{message}' lacks '{part}'");
        }
    }
}

#[test]
fn every_invalid_link_is_listed_in_one_error() {
    let xml = two_links(r#"ixx="-1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0""#, "").replacen(
        r#"<link name="arm"><inertial><mass value="1"/>"#,
        r#"<link name="arm"><inertial><mass value="-2"/>"#,
        1,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("two bad links");
    let ModelError::InvalidLinks(errors) = &err else {
        panic!("expected InvalidLinks, got {err:?}");
    };
    assert_eq!(errors.len(), 2, "{err}");
    assert!(matches!(errors[0], ModelError::InvalidInertia { .. }));
    assert!(matches!(errors[1], ModelError::InvalidMass { .. }));
    let message = err.to_string();
    for part in ["2 links", "'base'", "'arm'", "-2 kg", "non-negative"] {
        assert!(message.contains(part), "'{message}' lacks '{part}'");
    }
}

#[test]
fn icub_romeo_and_human_load_as_pinocchio_loads_them() {
    // Total masses and joint counts as Pinocchio loads the same files (pinocchio 3,
    // buildModelFromUrdf with a free-flyer: nq - 7 joints, no continuous joint among them).
    for (relative, mass, njoints) in [
        ("icub_description/robots/icub.urdf", 28.347, 32),
        ("icub_description/robots/icub_reduced.urdf", 28.347, 29),
        ("romeo_description/urdf/romeo.urdf", 40.529, 55),
        ("human_description/robots/human.urdf", 74.712, 36),
    ] {
        let Some(path) = common::example_robot_or_skip(relative) else {
            continue;
        };
        let model = Model::from_urdf_file(&path, None).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            (model.mass() - mass).abs() < 1e-3,
            "{relative}: {}",
            model.mass()
        );
        assert_eq!(model.njoints(), njoints, "{relative}");
    }
}

#[test]
fn romeo_small_variants_are_refused_naming_every_impossible_inertia() {
    // Not round-off: RShoulderYawLink's moments break the triangle inequality by 66 % of the
    // trace, and romeo_laas_small's 'body' has a principal moment of -0.021 kg m^2.
    for (relative, links) in [
        (
            "romeo_description/urdf/romeo_small.urdf",
            &["RShoulderYawLink", "RElbowYawLink"][..],
        ),
        (
            "romeo_description/urdf/romeo_laas_small.urdf",
            &[
                "LShoulderYaw_link",
                "LElbowYaw_link",
                "'body'",
                "LHipPitch_link",
                "RHipPitch_link",
            ][..],
        ),
    ] {
        let Some(path) = common::example_robot_or_skip(relative) else {
            continue;
        };
        let err = Model::from_urdf_file(&path, None).expect_err(relative);
        let ModelError::InvalidLinks(errors) = &err else {
            panic!("{relative}: expected InvalidLinks, got {err:?}");
        };
        assert_eq!(errors.len(), links.len(), "{err}");
        let message = err.to_string();
        for link in links {
            assert!(
                message.contains(link),
                "{relative}: '{message}' lacks {link}"
            );
        }
    }
}
