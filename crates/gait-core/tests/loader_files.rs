//! Hostile files given to the loaders (issue 18): deep XML, FIFOs, devices, directories,
//! non-UTF-8 text, truncated URDFs, a joint without limits, a root that is not `<robot>`,
//! a hand frame on a sole, empty and over-long paths. Each refusal is a typed error whose
//! message names the file or element, the value and the limit.

use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use gait_core::io::{ReadError, MAX_TOML_BYTES};
use gait_core::multibody::Model;
use gait_core::robot::description::PairDescription;
use gait_core::robot::{ModelError, Robot, RobotDescription, MAX_XML_DEPTH};
use gait_core::scenario::Scenario;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gaitbot_urdf() -> String {
    std::fs::read_to_string(repo_root().join("models/gaitbot.urdf")).expect("gaitbot.urdf")
}

fn gaitbot_description() -> RobotDescription {
    RobotDescription::from_file(repo_root().join("models/gaitbot.toml")).expect("gaitbot.toml")
}

/// A fresh temporary directory for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gait-loader-files-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn assert_mentions(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(
            message.contains(part),
            "'{message}' does not mention '{part}'"
        );
    }
}

/// Runs `f` on another thread and fails if it has not returned within 30 s (a load that
/// blocks on a FIFO never returns; the blocked thread dies with the test process).
fn within_30_s<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || tx.send(f()).ok());
    rx.recv_timeout(Duration::from_secs(30))
        .expect("the load blocked for 30 s (it must refuse a non-regular file at once)")
}

// ---- depth and size of the XML ----

/// A URDF whose `<robot>` holds `depth - 1` nested `<a>` elements.
fn nested(depth: usize) -> String {
    format!(
        "<robot name='r'>{}{}</robot>",
        "<a>".repeat(depth - 1),
        "</a>".repeat(depth - 1)
    )
}

#[test]
fn nesting_beyond_the_depth_limit_is_refused_naming_depth_and_limit() {
    let err = Model::from_urdf_str(&nested(MAX_XML_DEPTH + 1), None).expect_err("too deep");
    assert!(matches!(err, ModelError::Xml { .. }), "{err:?}");
    assert_mentions(&err.to_string(), &["nested 65 deep", "at most 64"]);
    // At the limit the text reaches the parser (and fails for having no link).
    let err = Model::from_urdf_str(&nested(MAX_XML_DEPTH), None).expect_err("no link");
    assert!(!err.to_string().contains("nested"), "{err}");
}

/// The child half of the test below: a URDF of 12,000 nested elements (84 KB), which
/// overflowed urdf-rs's recursive conversion and killed the process.
#[test]
#[ignore = "run as a child process by deep_urdf_does_not_kill_the_process"]
fn child_deep_urdf() {
    let xml = nested(12_000);
    assert!(xml.len() > 80_000);
    let err = Model::from_urdf_str(&xml, None).expect_err("too deep");
    assert!(err.to_string().contains("at most 64"), "{err}");
}

#[test]
fn deep_urdf_does_not_kill_the_process() {
    let exe = std::env::current_exe().expect("test binary");
    let out = std::process::Command::new(exe)
        .args([
            "--ignored",
            "--exact",
            "child_deep_urdf",
            "--test-threads=1",
        ])
        .output()
        .expect("run the child");
    assert!(
        out.status.success(),
        "the child died: {:?}\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

// ---- file types, sizes, encodings ----

fn mkfifo(path: &Path) {
    let status = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo");
    assert!(status.success(), "mkfifo failed");
}

#[test]
fn a_fifo_is_refused_at_once_by_every_loader() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("pipe.urdf");
    mkfifo(&fifo);
    let f = fifo.clone();
    let err = within_30_s(move || Model::from_urdf_file(&f, None)).expect_err("a FIFO");
    assert!(
        matches!(err, ModelError::File(ReadError::NotRegular { .. })),
        "{err:?}"
    );
    assert_mentions(
        &err.to_string(),
        &["pipe.urdf", "FIFO", "not a regular file"],
    );
    let f = fifo.clone();
    let err = within_30_s(move || Robot::load(&f)).expect_err("a FIFO");
    assert!(
        matches!(err, ModelError::File(ReadError::NotRegular { .. })),
        "{err:?}"
    );
    let f = fifo.clone();
    let err = within_30_s(move || Robot::from_urdf(&f, gaitbot_description())).expect_err("FIFO");
    assert!(
        matches!(err, ModelError::File(ReadError::NotRegular { .. })),
        "{err:?}"
    );
    let f = fifo.clone();
    let err = within_30_s(move || Scenario::load(&f)).expect_err("a FIFO");
    assert_mentions(&err.to_string(), &["pipe.urdf", "FIFO"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_endless_device_is_refused_without_reading_it() {
    let err = within_30_s(|| Robot::load("/dev/zero")).expect_err("a device");
    assert!(
        matches!(err, ModelError::File(ReadError::NotRegular { .. })),
        "{err:?}"
    );
    assert_mentions(&err.to_string(), &["/dev/zero", "character device"]);
    let err = within_30_s(|| Model::from_urdf_file("/dev/urandom", None)).expect_err("device");
    assert_mentions(&err.to_string(), &["/dev/urandom", "character device"]);
    let err = within_30_s(|| Scenario::load("/dev/zero")).expect_err("a device");
    assert_mentions(&err.to_string(), &["/dev/zero", "character device"]);
}

#[test]
fn a_directory_is_named_as_a_directory_not_as_missing() {
    let dir = temp_dir("dir");
    let err = Robot::load(&dir).expect_err("a directory");
    assert!(
        matches!(err, ModelError::File(ReadError::NotRegular { .. })),
        "{err:?}"
    );
    assert_mentions(
        &err.to_string(),
        &[&dir.display().to_string(), "a directory"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_non_utf8_file_is_named_as_such() {
    let dir = temp_dir("latin1");
    let path = dir.join("robot.toml");
    std::fs::write(&path, b"name = \"caf\xe9\"\n").expect("write");
    let err = Robot::load(&path).expect_err("not UTF-8");
    assert!(
        matches!(err, ModelError::File(ReadError::NotUtf8 { .. })),
        "{err:?}"
    );
    assert_mentions(&err.to_string(), &["robot.toml", "not UTF-8", "byte 11"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_description_over_the_size_limit_names_size_and_limit() {
    let dir = temp_dir("big");
    let path = dir.join("robot.toml");
    let size = MAX_TOML_BYTES + 1;
    std::fs::write(&path, vec![b'#'; size as usize]).expect("write");
    let err = Robot::load(&path).expect_err("too large");
    assert_mentions(
        &err.to_string(),
        &[
            "robot.toml",
            &format!("{size} bytes"),
            &format!("{MAX_TOML_BYTES} bytes"),
        ],
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_empty_path_says_it_is_empty() {
    let err = Robot::load("").expect_err("empty");
    assert!(matches!(err, ModelError::Io { .. }), "{err:?}");
    assert_mentions(&err.to_string(), &["the path is empty"]);
}

#[test]
fn a_name_too_long_gives_its_length() {
    let long = "x".repeat(5000);
    let err = Robot::load(&long).expect_err("too long");
    assert!(matches!(err, ModelError::Io { .. }), "{err:?}");
    assert_mentions(&err.to_string(), &["5000 bytes", "255 bytes per name"]);
}

// ---- URDF content ----

#[test]
fn a_truncated_urdf_names_the_file_and_the_open_element() {
    let dir = temp_dir("truncated");
    let path = dir.join("cut.urdf");
    let urdf = gaitbot_urdf();
    // Cut inside the knee joint's element, after its <parent> line.
    let cut = urdf.find("<child link=\"l_shank\"/>").expect("knee");
    std::fs::write(&path, &urdf[..cut]).expect("write");
    let err = Model::from_urdf_file(&path, None).expect_err("truncated");
    assert!(matches!(err, ModelError::Xml { .. }), "{err:?}");
    assert_mentions(
        &err.to_string(),
        &["cut.urdf", "<joint> begun at line", "truncated"],
    );
    // Cut in the middle of a tag.
    std::fs::write(&path, &urdf[..cut + 8]).expect("write");
    let err = Model::from_urdf_file(&path, None).expect_err("truncated");
    assert_mentions(&err.to_string(), &["cut.urdf", "inside a tag", "truncated"]);
    // Nothing but the XML declaration.
    std::fs::write(&path, "<?xml version=\"1.0\"?>\n").expect("write");
    let err = Model::from_urdf_file(&path, None).expect_err("empty");
    assert_mentions(&err.to_string(), &["cut.urdf", "no <robot> element"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_revolute_joint_without_limit_says_what_to_add() {
    let urdf = gaitbot_urdf().replace(
        "<limit lower=\"0.0\" upper=\"2.4\" effort=\"300.0\" velocity=\"8.0\"/>",
        "",
    );
    let err = Robot::from_urdf_str(&urdf, gaitbot_description()).expect_err("no limit");
    assert!(
        matches!(&err, ModelError::MissingLimit { joint, .. } if joint == "l_knee"),
        "{err:?}"
    );
    assert_mentions(
        &err.to_string(),
        &["'l_knee'", "no <limit> element", "add <limit lower="],
    );
}

#[test]
fn a_root_other_than_robot_is_refused() {
    let urdf = gaitbot_urdf()
        .replace("<robot ", "<model ")
        .replace("</robot>", "</model>");
    let err = Model::from_urdf_str(&urdf, None).expect_err("not a robot");
    assert!(matches!(err, ModelError::Xml { .. }), "{err:?}");
    assert_mentions(
        &err.to_string(),
        &["root element is <model>", "expected <robot>"],
    );
}

#[test]
fn a_hand_frame_on_a_sole_is_refused() {
    let mut d = gaitbot_description();
    d.hands = Some(PairDescription {
        left: "l_sole".to_owned(),
        right: "r_hand".to_owned(),
    });
    let err = Robot::from_urdf_str(&gaitbot_urdf(), d).expect_err("sole as hand");
    assert!(
        matches!(&err, ModelError::InvalidDescription { field, .. } if field == "hands.left"),
        "{err:?}"
    );
    assert_mentions(
        &err.to_string(),
        &["hands.left", "'l_sole'", "l_ankle_roll"],
    );
}
