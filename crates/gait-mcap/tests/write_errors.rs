//! Write failures name the file (issue 18: a full device said `MCAP: I/O error`).

use gait_core::generator::{Generator, GeneratorConfig};
use gait_core::robot::Robot;
use gait_core::stage1::WalkCommand;
use std::path::Path;

#[test]
fn a_full_device_names_the_path() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    if !Path::new("/dev/full").exists() {
        eprintln!("no /dev/full on this system: skipped");
        return;
    }
    let robot = Robot::load(root.join("models/gaitbot.toml")).expect("gaitbot");
    let urdf = std::fs::read_to_string(root.join("models/gaitbot.urdf")).expect("urdf");
    let generator = Generator::new(&robot, GeneratorConfig::default()).expect("generator");
    let pattern = generator
        .generate(&WalkCommand::uniform(2, 0.1, 0.19, 0.08).into())
        .expect("pattern");
    let err = gait_mcap::write_pattern("/dev/full", &pattern, &robot, &urdf).expect_err("full");
    assert!(matches!(err, gait_mcap::Error::Io { .. }), "{err:?}");
    let message = err.to_string();
    assert!(message.contains("/dev/full"), "{message}");
    assert!(message.contains("No space left"), "{message}");
}
