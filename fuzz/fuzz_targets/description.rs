//! Robot description TOML into `RobotDescription::from_toml_str`, then checked against the
//! bundled URDF (`Robot::from_urdf_str`) and, when accepted, its nominal configuration: a robot
//! or a typed error for every input.
#![no_main]

use gait_core::robot::{Robot, RobotDescription};
use libfuzzer_sys::fuzz_target;

const GAITBOT_URDF: &str = include_str!("../../models/gaitbot.urdf");

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(description) = RobotDescription::from_toml_str(text, "fuzz.toml") else {
        return;
    };
    if let Ok(robot) = Robot::from_urdf_str(GAITBOT_URDF, description) {
        let _ = robot.nominal_configuration();
    }
});
