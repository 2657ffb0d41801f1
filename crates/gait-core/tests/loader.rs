//! The URDF loader and robot validation: the bundled model, TALOS, and one test per kind of
//! bad input (each asserts the typed error and that its message names the element).

mod common;

use std::path::{Path, PathBuf};

use gait_core::math::Mat3;
use gait_core::multibody::{JointKind, Model};
use gait_core::robot::description::{
    ArmsDescription, FeetDescription, LegsDescription, LimitsDescription, NominalDescription,
    PairDescription,
};
use gait_core::robot::{ModelError, Robot, RobotDescription};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 -0.1"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial>"#;

/// A small biped: a waist with two 6-joint legs (sole frames on fixed joints) and a head on
/// a fixed joint. `extra` is inserted before `</robot>`.
fn biped(extra: &str) -> String {
    let mut s = String::from(r#"<robot name="biped">"#);
    s += &format!(r#"<link name="waist">{INERTIAL}</link>"#);
    s += &format!(r#"<link name="head">{INERTIAL}</link>"#);
    s += r#"<joint name="head_fix" type="fixed"><parent link="waist"/><child link="head"/>
        <origin xyz="0 0 0.4" rpy="0 0.1 0"/></joint>"#;
    let axes = ["0 0 1", "1 0 0", "0 1 0", "0 1 0", "0 1 0", "1 0 0"];
    for (side, y) in [("l", 0.1), ("r", -0.1)] {
        let mut parent = "waist".to_owned();
        for (k, axis) in axes.iter().enumerate() {
            let link = format!("{side}_link{k}");
            let z = if k == 0 { 0.0 } else { -0.1 };
            let yy = if k == 0 { y } else { 0.0 };
            s += &format!(r#"<link name="{link}">{INERTIAL}</link>"#);
            s += &format!(
                r#"<joint name="{side}_j{k}" type="revolute"><parent link="{parent}"/>
                <child link="{link}"/><origin xyz="0 {yy} {z}"/><axis xyz="{axis}"/>
                <limit lower="-1.5" upper="1.5" effort="100" velocity="5"/></joint>"#
            );
            parent = link;
        }
        s += &format!(
            r#"<link name="{side}_sole"/><joint name="{side}_sole_fix" type="fixed">
            <parent link="{parent}"/><child link="{side}_sole"/><origin xyz="0 0 -0.05"/></joint>"#
        );
    }
    s += extra;
    s += "</robot>";
    s
}

fn biped_description() -> RobotDescription {
    let leg = |side: &str| (0..6).map(|k| format!("{side}_j{k}")).collect::<Vec<_>>();
    RobotDescription {
        name: "biped".to_owned(),
        urdf: None,
        base_link: "waist".to_owned(),
        feet: FeetDescription {
            left_sole: "l_sole".to_owned(),
            right_sole: "r_sole".to_owned(),
            sole_length: 0.2,
            sole_width: 0.1,
        },
        legs: LegsDescription {
            left: leg("l"),
            right: leg("r"),
        },
        arms: ArmsDescription::default(),
        hands: None,
        nominal: NominalDescription {
            foot_separation: 0.2,
            com_height: 0.24421, // the CoM of this posture, standing (checked to 1 mm)
            joints: [("l_j3".to_owned(), 0.5), ("r_j3".to_owned(), 0.5)].into(),
        },
        limits: LimitsDescription {
            max_stride: 0.3,
            min_step_width: 0.15,
            max_step_width: 0.3,
            max_turn: None,
        },
        frames: Default::default(),
    }
}

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Asserts that `message` mentions every string of `names`.
fn assert_names(err: &ModelError, names: &[&str]) {
    let message = err.to_string();
    for name in names {
        assert!(message.contains(name), "'{message}' does not name '{name}'");
    }
}

#[test]
fn biped_loads_with_merged_fixed_links() {
    let robot = Robot::from_urdf_str(&biped(""), biped_description()).expect("biped loads");
    let model = robot.model();
    assert_eq!(model.njoints(), 12);
    assert_eq!(model.nbodies(), 14);
    assert_eq!(model.frames.len(), 1 + 1 + 12 + 2);
    // waist + head merged into body 1; 12 leg links.
    assert!((robot.mass() - 28.0).abs() < 1e-12);
    assert!((model.inertias[1].mass - 4.0).abs() < 1e-12);
    let head = &model.frames[model.frame_index("head").expect("head frame")];
    assert_eq!(head.body, 1);
    assert_eq!(robot.left_leg_joints(), [0, 1, 2, 3, 4, 5]);
    assert_eq!(robot.right_leg_joints(), [6, 7, 8, 9, 10, 11]);
    assert_eq!(model.frames[robot.left_sole_frame()].body, 7);
    assert_eq!(robot.nominal_joint_positions()[3], 0.5);
    assert_eq!(robot.nominal_joint_positions()[0], 0.0);
    for (i, &p) in model.parents.iter().enumerate().skip(1) {
        assert!(p < i);
    }
}

#[test]
fn merged_inertia_uses_the_parallel_axis_theorem() {
    // Two unit point-like masses 1 m apart along x merged into one body: the combined CoM
    // is midway and the inertia about it gains m d^2 = 2 * 0.5^2 about y and z.
    let xml = r#"<robot name="pair">
      <link name="a"><inertial><mass value="1"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
      <link name="b"><inertial><mass value="1"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
      <joint name="fix" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="1 0 0" rpy="1.5707963267948966 0 0"/></joint>
    </robot>"#;
    let model = Model::from_urdf_str(xml, None).expect("pair loads");
    let body = &model.inertias[1];
    assert!((body.mass - 2.0).abs() < 1e-15);
    assert!((body.com - nalgebra::Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
    // b's axes are rolled by 90 degrees: its y and z moments swap in the body frame.
    let expected = nalgebra::Matrix3::new(
        0.02,
        0.0,
        0.0, //
        0.0,
        0.04 + 0.5,
        0.0, //
        0.0,
        0.0,
        0.03 + 0.5,
    );
    assert!((body.inertia - expected).norm() < 1e-12, "{}", body.inertia);
}

#[test]
fn children_are_ordered_by_joint_name() {
    // Pinocchio (urdfdom) visits a link's children in joint-name order, not file order.
    let xml = format!(
        r#"<robot name="order">
      <link name="base">{INERTIAL}</link><link name="a">{INERTIAL}</link>
      <link name="b">{INERTIAL}</link><link name="c">{INERTIAL}</link>
      <link name="d">{INERTIAL}</link>
      <joint name="zeta" type="continuous"><parent link="base"/><child link="a"/></joint>
      <joint name="alpha" type="prismatic"><parent link="base"/><child link="b"/>
        <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
      <joint name="mid_fix" type="fixed"><parent link="base"/><child link="c"/></joint>
      <joint name="beta" type="revolute"><parent link="c"/><child link="d"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"#
    );
    let model = Model::from_urdf_str(&xml, Some("base")).expect("loads");
    assert_eq!(model.joint_names, ["alpha", "beta", "zeta"]);
    assert!(matches!(model.joint_kinds[2], JointKind::Prismatic { .. }));
    assert_eq!(model.limits[2].upper, f64::INFINITY);
}

#[test]
fn bundled_gaitbot_loads() {
    let robot = Robot::load(repo_root().join("models/gaitbot.toml")).expect("gaitbot loads");
    let model = robot.model();
    assert!(model.njoints() >= 30, "{} joints", model.njoints());
    assert!((55.0..=75.0).contains(&robot.mass()), "{} kg", robot.mass());
    assert_eq!(model.body_names[1], "waist");
    assert!(robot.hand_frames().is_some());
    assert_eq!(robot.left_arm_joints().len(), 7);
    assert_eq!(robot.nominal_joint_positions().len(), model.njoints());
}

fn talos_description() -> RobotDescription {
    let leg = |side: &str| {
        (1..=6)
            .map(|k| format!("leg_{side}_{k}_joint"))
            .collect::<Vec<_>>()
    };
    let arm = |side: &str| {
        (1..=7)
            .map(|k| format!("arm_{side}_{k}_joint"))
            .collect::<Vec<_>>()
    };
    RobotDescription {
        name: "talos".to_owned(),
        urdf: None,
        base_link: "base_link".to_owned(),
        feet: FeetDescription {
            left_sole: "left_sole_link".to_owned(),
            right_sole: "right_sole_link".to_owned(),
            sole_length: 0.2,
            sole_width: 0.1,
        },
        legs: LegsDescription {
            left: leg("left"),
            right: leg("right"),
        },
        arms: ArmsDescription {
            left: arm("left"),
            right: arm("right"),
        },
        hands: Some(PairDescription {
            left: "gripper_left_base_link".to_owned(),
            right: "gripper_right_base_link".to_owned(),
        }),
        nominal: NominalDescription {
            foot_separation: 0.2,
            com_height: 0.892736, // this posture's CoM height, standing (checked to 1 mm)
            joints: [("leg_left_4_joint".to_owned(), 0.6)].into(),
        },
        limits: LimitsDescription {
            max_stride: 0.3,
            min_step_width: 0.15,
            max_step_width: 0.35,
            max_turn: None,
        },
        frames: Default::default(),
    }
}

#[test]
fn talos_loads() {
    let Some(path) = common::talos_urdf() else {
        if std::env::var_os("GAIT_REQUIRE_TALOS").is_some() {
            panic!("TALOS URDF (example-robot-data) not found");
        }
        eprintln!("skipped: example-robot-data's TALOS not installed");
        return;
    };
    let robot = Robot::from_urdf(&path, talos_description()).expect("TALOS loads");
    let model = robot.model();
    assert_eq!(model.njoints(), 32);
    assert_eq!((model.nq(), model.nv()), (39, 38));
    assert_eq!(model.frames.len(), 60);
    // pinocchio.computeTotalMass of the same URDF.
    assert!((robot.mass() - 90.272192).abs() < 1e-9, "{}", robot.mass());
    assert_eq!(model.joint_names[0], "leg_left_1_joint");
    assert_eq!(model.joint_names[12], "torso_1_joint");
    assert_eq!(robot.left_leg_joints(), [0, 1, 2, 3, 4, 5]);
}

// ---- bad input, one test each ----

#[test]
fn missing_file_is_io() {
    let err = Model::from_urdf_file("/nonexistent/robot.urdf", None).expect_err("missing");
    assert!(matches!(err, ModelError::Io { .. }), "{err:?}");
    assert_names(&err, &["/nonexistent/robot.urdf"]);
    let err = Robot::load("/nonexistent/robot.toml").expect_err("missing");
    assert!(matches!(err, ModelError::Io { .. }), "{err:?}");
    assert_names(&err, &["/nonexistent/robot.toml"]);
}

#[test]
fn urdf_beside_the_description_is_missing() {
    let dir = std::env::temp_dir().join(format!("gait-loader-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let toml_path = dir.join("robot.toml");
    let text = std::fs::read_to_string(repo_root().join("models/gaitbot.toml")).expect("toml");
    std::fs::write(&toml_path, text.replace("gaitbot.urdf", "nowhere.urdf")).expect("write");
    let err = Robot::load(&toml_path).expect_err("missing URDF");
    std::fs::remove_dir_all(&dir).ok();
    assert!(matches!(err, ModelError::Io { .. }), "{err:?}");
    assert_names(&err, &["nowhere.urdf"]);
}

#[test]
fn malformed_xml() {
    let err = Model::from_urdf_str("<robot name='x'><link name='a'></robot>", None)
        .expect_err("malformed");
    assert!(matches!(err, ModelError::Xml { .. }), "{err:?}");
    assert_names(&err, &["<string>"]);
}

#[test]
fn malformed_description_toml() {
    let err = RobotDescription::from_toml_str("name = 'x'\nbogus = 1\n", "robot.toml")
        .expect_err("malformed");
    assert!(matches!(err, ModelError::Toml { .. }), "{err:?}");
    assert_names(&err, &["robot.toml"]);
}

#[test]
fn unknown_link_in_a_joint() {
    let xml = biped(
        r#"<joint name="bad" type="fixed"><parent link="ghost"/><child link="head"/></joint>"#,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("unknown parent");
    assert!(matches!(err, ModelError::UnknownLink { .. }), "{err:?}");
    assert_names(&err, &["ghost", "bad"]);
}

#[test]
fn unknown_base_link() {
    let mut d = biped_description();
    d.base_link = "pelvis".to_owned();
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("unknown base");
    assert!(matches!(err, ModelError::UnknownLink { .. }), "{err:?}");
    assert_names(&err, &["pelvis"]);
}

#[test]
fn base_link_not_root() {
    let mut d = biped_description();
    d.base_link = "head".to_owned();
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("not root");
    assert!(matches!(err, ModelError::BaseNotRoot { .. }), "{err:?}");
    assert_names(&err, &["head", "waist"]);
}

#[test]
fn unknown_leg_joint() {
    let mut d = biped_description();
    d.legs.left[2] = "l_hip_pitch".to_owned();
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("unknown joint");
    assert!(matches!(err, ModelError::UnknownJoint { .. }), "{err:?}");
    assert_names(&err, &["l_hip_pitch", "legs.left"]);
}

#[test]
fn unknown_nominal_joint() {
    let mut d = biped_description();
    d.nominal.joints.insert("l_knee".to_owned(), 0.3);
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("unknown joint");
    assert!(matches!(err, ModelError::UnknownJoint { .. }), "{err:?}");
    assert_names(&err, &["l_knee", "nominal.joints"]);
}

#[test]
fn unknown_sole_frame() {
    let mut d = biped_description();
    d.feet.right_sole = "r_foot".to_owned();
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("unknown frame");
    assert!(matches!(err, ModelError::UnknownFrame { .. }), "{err:?}");
    assert_names(&err, &["r_foot", "feet.right_sole"]);
}

#[test]
fn unknown_hand_frame() {
    let mut d = biped_description();
    d.hands = Some(PairDescription {
        left: "head".to_owned(),
        right: "r_hand".to_owned(),
    });
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("unknown frame");
    assert!(matches!(err, ModelError::UnknownFrame { .. }), "{err:?}");
    assert_names(&err, &["r_hand", "hands.right"]);
}

#[test]
fn leg_with_five_joints() {
    let mut d = biped_description();
    d.legs.left.pop();
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("five joints");
    assert!(
        matches!(err, ModelError::LegNotSerialChain { leg: "left", .. }),
        "{err:?}"
    );
    assert_names(&err, &["left", "5 joints"]);
}

#[test]
fn leg_out_of_chain_order() {
    let mut d = biped_description();
    d.legs.right.swap(2, 3);
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("not serial");
    assert!(
        matches!(err, ModelError::LegNotSerialChain { leg: "right", .. }),
        "{err:?}"
    );
    assert_names(&err, &["r_j3", "r_j1"]);
}

#[test]
fn leg_with_a_prismatic_joint() {
    let xml = biped("").replacen(
        r#"name="l_j3" type="revolute""#,
        r#"name="l_j3" type="prismatic""#,
        1,
    );
    let err = Robot::from_urdf_str(&xml, biped_description()).expect_err("prismatic");
    assert!(
        matches!(err, ModelError::LegNotSerialChain { .. }),
        "{err:?}"
    );
    assert_names(&err, &["l_j3", "revolute"]);
}

#[test]
fn sole_not_on_the_last_leg_body() {
    let mut d = biped_description();
    d.feet.left_sole = "l_link4".to_owned();
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("sole elsewhere");
    assert!(
        matches!(err, ModelError::LegNotSerialChain { .. }),
        "{err:?}"
    );
    assert_names(&err, &["l_link4", "l_j5"]);
}

#[test]
fn negative_mass() {
    let xml = biped("").replacen(r#"<mass value="2"/>"#, r#"<mass value="-2"/>"#, 1);
    let err = Model::from_urdf_str(&xml, None).expect_err("negative mass");
    assert!(matches!(err, ModelError::InvalidMass { .. }), "{err:?}");
    assert_names(&err, &["waist", "-2"]);
}

#[test]
fn a_massless_link_on_a_moving_joint_is_a_massless_body() {
    // Pinocchio's rule: a link without mass properties on a moving joint is a body without
    // mass (a flag, a finger), so the robot's mass is unchanged.
    let plain = Model::from_urdf_str(&biped(""), None).expect("biped");
    let xml = biped(
        r#"<link name="flag"/><joint name="flag_joint" type="revolute">
        <parent link="head"/><child link="flag"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
    );
    let model = Model::from_urdf_str(&xml, None).expect("zero mass on a moving body");
    let flag = model
        .body_names
        .iter()
        .position(|n| n == "flag")
        .expect("flag body");
    assert_eq!(model.inertias[flag].mass, 0.0);
    assert_eq!(model.inertias[flag].inertia, Mat3::zeros());
    assert_eq!(model.mass(), plain.mass());
}

#[test]
fn a_massless_link_keeps_a_valid_rotational_inertia() {
    // A zero mass with a rotational inertia obeying the triangle inequality has a positive
    // semi-definite pseudo-inertia (a limit of real bodies): accepted and kept, as in
    // Pinocchio. The fixed link merges into the head, whose inertia grows by exactly 0.1.
    let plain = Model::from_urdf_str(&biped(""), None).expect("biped");
    let xml = biped(
        r#"<link name="cam"><inertial><mass value="0"/>
        <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
        <joint name="cam_fix" type="fixed"><parent link="head"/><child link="cam"/></joint>"#,
    );
    let model = Model::from_urdf_str(&xml, None).expect("massless with inertia");
    let grown = model.inertias[1].inertia - plain.inertias[1].inertia;
    assert!((grown - Mat3::identity() * 0.1).norm() < 1e-12, "{grown}");
}

#[test]
fn a_massless_link_with_an_impossible_inertia_is_refused() {
    let xml = biped(
        r#"<link name="cam"><inertial><mass value="0"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.1"/></inertial></link>
        <joint name="cam_fix" type="fixed"><parent link="head"/><child link="cam"/></joint>"#,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("massless, triangle broken");
    assert!(matches!(err, ModelError::InvalidInertia { .. }), "{err:?}");
    assert_names(&err, &["cam", "triangle", "1e-1"]);
}

#[test]
fn a_robot_without_mass_is_refused() {
    let xml = r#"<robot name="ghost"><link name="base"/><link name="arm"/>
        <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let err = Model::from_urdf_str(xml, None).expect_err("no mass");
    assert!(matches!(err, ModelError::InvalidMass { .. }), "{err:?}");
    assert_names(&err, &["base", "positive mass"]);
}

#[test]
fn inertia_breaking_the_triangle_inequality() {
    let xml = biped("").replacen(
        r#"iyy="0.02" iyz="0" izz="0.01""#,
        r#"iyy="0.02" iyz="0" izz="0.05""#,
        1,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("triangle");
    assert!(matches!(err, ModelError::InvalidInertia { .. }), "{err:?}");
    assert_names(&err, &["waist", "triangle"]);
}

#[test]
fn inertia_not_positive_definite() {
    let xml = biped("").replacen(
        r#"<inertia ixx="0.02" ixy="0""#,
        r#"<inertia ixx="0.02" ixy="0.1""#,
        1,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("indefinite");
    assert!(matches!(err, ModelError::InvalidInertia { .. }), "{err:?}");
    assert_names(&err, &["waist", "positive"]);
}

#[test]
fn nan_in_a_joint_origin() {
    let xml = biped("").replacen(
        r#"<origin xyz="0 0 0.4" rpy="0 0.1 0"/>"#,
        r#"<origin xyz="0 NaN 0.4" rpy="0 0.1 0"/>"#,
        1,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("NaN origin");
    assert!(matches!(err, ModelError::NotFinite { .. }), "{err:?}");
    assert_names(&err, &["head_fix", "origin xyz"]);
}

#[test]
fn zero_axis() {
    let xml = biped("").replacen(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#, 1);
    let err = Model::from_urdf_str(&xml, None).expect_err("zero axis");
    assert!(matches!(err, ModelError::ZeroAxis { .. }), "{err:?}");
    assert_names(&err, &["l_j2"]);
}

#[test]
fn inverted_limits() {
    let xml = biped("").replacen(
        r#"lower="-1.5" upper="1.5""#,
        r#"lower="1.5" upper="-1.5""#,
        1,
    );
    let err = Model::from_urdf_str(&xml, None).expect_err("inverted limits");
    assert!(matches!(err, ModelError::InvalidLimits { .. }), "{err:?}");
    assert_names(&err, &["l_j0"]);
}

#[test]
fn nan_in_the_description() {
    let mut d = biped_description();
    d.nominal.com_height = f64::NAN;
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("NaN com height");
    assert!(
        matches!(err, ModelError::InvalidDescription { .. }),
        "{err:?}"
    );
    assert_names(&err, &["nominal.com_height", "NaN"]);
}

#[test]
fn non_positive_sole_size() {
    let mut d = biped_description();
    d.feet.sole_width = 0.0;
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("zero sole width");
    assert!(
        matches!(err, ModelError::InvalidDescription { .. }),
        "{err:?}"
    );
    assert_names(&err, &["feet.sole_width"]);
}

#[test]
fn step_width_limits_inverted() {
    let mut d = biped_description();
    d.limits.min_step_width = 0.4;
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("min > max");
    assert!(
        matches!(err, ModelError::InvalidDescription { .. }),
        "{err:?}"
    );
    assert_names(&err, &["limits.min_step_width"]);
}

#[test]
fn nominal_joint_outside_its_limits() {
    let mut d = biped_description();
    d.nominal.joints.insert("r_j3".to_owned(), 2.0);
    let err = Robot::from_urdf_str(&biped(""), d).expect_err("out of limits");
    assert!(
        matches!(err, ModelError::InvalidDescription { .. }),
        "{err:?}"
    );
    assert_names(&err, &["nominal.joints.r_j3", "2"]);
}

#[test]
fn two_roots() {
    let xml = biped(&format!(r#"<link name="stray">{INERTIAL}</link>"#));
    let err = Model::from_urdf_str(&xml, None).expect_err("two roots");
    assert!(matches!(err, ModelError::InvalidTree { .. }), "{err:?}");
    assert_names(&err, &["waist", "stray"]);
}

#[test]
fn duplicate_joint_name() {
    let xml = biped(&format!(
        r#"<link name="extra">{INERTIAL}</link>
        <joint name="head_fix" type="fixed"><parent link="head"/><child link="extra"/></joint>"#
    ));
    let err = Model::from_urdf_str(&xml, None).expect_err("duplicate");
    assert!(
        matches!(err, ModelError::DuplicateName { kind: "joint", .. }),
        "{err:?}"
    );
    assert_names(&err, &["head_fix"]);
}

#[test]
fn floating_joint_is_unsupported() {
    let xml = biped(&format!(
        r#"<link name="ball">{INERTIAL}</link>
        <joint name="ball_joint" type="floating"><parent link="head"/><child link="ball"/></joint>"#
    ));
    let err = Model::from_urdf_str(&xml, None).expect_err("floating");
    assert!(
        matches!(err, ModelError::UnsupportedJoint { .. }),
        "{err:?}"
    );
    assert_names(&err, &["ball_joint", "floating"]);
}
