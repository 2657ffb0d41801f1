//! URDF text into `Model::from_urdf_str` and, when it loads, the bundled robot's description
//! checked against it: every input must give a model or a typed error (no panic, no abort,
//! no stack overflow, no hang).
#![no_main]

use gait_core::multibody::Model;
use gait_core::robot::{Robot, RobotDescription};
use libfuzzer_sys::fuzz_target;

const GAITBOT_TOML: &str = include_str!("../../models/gaitbot.toml");

fuzz_target!(|data: &[u8]| {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(model) = Model::from_urdf_str(xml, None) {
        // A loaded model's algorithms must run on its neutral configuration.
        let mut q = vec![0.0; model.nq()];
        q[6] = 1.0;
        let mut d = model.create_data();
        let _ = gait_core::multibody::frame_placements(&model, &mut d, &q);
        let description = RobotDescription::from_toml_str(GAITBOT_TOML, "gaitbot.toml")
            .expect("bundled description");
        let _ = Robot::new(model, description);
    }
});
