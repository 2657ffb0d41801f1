//! The error of loading and validating a robot model.

use thiserror::Error;

/// Loading or validating a robot model failed. The message names the offending element (link,
/// joint, frame, description field or file).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A file could not be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The path.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A file that is not a regular file (a directory, FIFO or device), too large, or not
    /// UTF-8 text (see [`crate::io::read_text`]).
    #[error("{0}")]
    File(crate::io::ReadError),
    /// The URDF is not well-formed XML or does not follow the URDF schema.
    #[error("malformed URDF ({source_name}): {reason}")]
    Xml {
        /// The file path, or `"<string>"` for URDF text.
        source_name: String,
        /// The parser's reason.
        reason: String,
    },
    /// The description TOML is malformed or has unknown or missing keys.
    #[error("malformed robot description {path}: {reason}")]
    Toml {
        /// The file path.
        path: String,
        /// The parser's reason.
        reason: String,
    },
    /// A link named in the URDF or the description does not exist.
    #[error("unknown link '{name}' ({context})")]
    UnknownLink {
        /// The name looked up.
        name: String,
        /// Where it was named (e.g. "parent of joint 'knee'").
        context: String,
    },
    /// A joint named in the description does not exist or is not actuated.
    #[error("unknown joint '{name}' ({context})")]
    UnknownJoint {
        /// The name looked up.
        name: String,
        /// Where it was named.
        context: String,
    },
    /// A frame named in the description does not exist.
    #[error("unknown frame '{name}' ({context})")]
    UnknownFrame {
        /// The name looked up.
        name: String,
        /// Where it was named.
        context: String,
    },
    /// Two links or two joints share a name.
    #[error("duplicate {kind} name '{name}'")]
    DuplicateName {
        /// `"link"` or `"joint"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// The links and joints do not form one tree.
    #[error("URDF is not a tree: {reason}")]
    InvalidTree {
        /// What is wrong.
        reason: String,
    },
    /// The requested base link is not the root of the URDF tree.
    #[error("base link '{base}' is not the root of the URDF tree (the root is '{root}')")]
    BaseNotRoot {
        /// The requested base link.
        base: String,
        /// The tree's root link.
        root: String,
    },
    /// A joint type the model does not support (floating, planar, spherical).
    #[error("joint '{joint}' has unsupported type {kind} (supported: revolute, continuous, prismatic, fixed)")]
    UnsupportedJoint {
        /// The joint name.
        joint: String,
        /// The URDF type.
        kind: String,
    },
    /// A mass that is negative, not finite, or zero on a moving body.
    #[error("link '{link}' has invalid mass {mass} kg: {reason}")]
    InvalidMass {
        /// The link name.
        link: String,
        /// The mass read (kg); for a body, the mass of the link with its fixed children.
        mass: f64,
        /// The rule broken.
        reason: &'static str,
    },
    /// A rotational inertia that is not physically valid.
    #[error("link '{link}' has an invalid inertia: {reason}")]
    InvalidInertia {
        /// The link name.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// Several links with an invalid mass or inertia, each error in the list (one link
    /// alone gives its own error).
    #[error("{} links have invalid mass properties:\n{}", .0.len(), list(.0))]
    InvalidLinks(Vec<ModelError>),
    /// A NaN or infinite number.
    #[error("{element}: {field} is not finite")]
    NotFinite {
        /// The element (e.g. "joint 'knee'").
        element: String,
        /// The field (e.g. "origin xyz").
        field: String,
    },
    /// A revolute or prismatic joint without a `<limit>` element (the URDF requires one; a
    /// parser would read its limits as `[0, 0]`).
    #[error(
        "joint '{joint}' is {kind} but has no <limit> element: add <limit lower=\"...\" \
         upper=\"...\" effort=\"...\" velocity=\"...\"/> ({unit}), or make it continuous"
    )]
    MissingLimit {
        /// The joint name.
        joint: String,
        /// `"revolute"` or `"prismatic"`.
        kind: &'static str,
        /// The unit of its position limits (`"rad"` or `"m"`).
        unit: &'static str,
    },
    /// A revolute or prismatic joint axis of zero length.
    #[error("joint '{joint}' has a zero axis")]
    ZeroAxis {
        /// The joint name.
        joint: String,
    },
    /// Joint limits with `lower > upper`, or a negative velocity or effort limit.
    #[error("joint '{joint}' has invalid limits: {reason}")]
    InvalidLimits {
        /// The joint name.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// A leg of the description is not a serial chain of six revolute joints.
    #[error("{leg} leg is not a 6-joint serial chain: {reason}")]
    LegNotSerialChain {
        /// `"left"` or `"right"`.
        leg: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A value [`crate::robot::Robot::derive`] cannot take from the URDF alone (no two legs,
    /// no sole geometry, legs whose names do not say the side): the reason says what to give.
    #[error("cannot derive the {what} from the URDF: {reason}")]
    NotDerivable {
        /// What was to be derived (`"legs"`, `"sole"`, `"posture"`, ...).
        what: &'static str,
        /// Why, and what to give instead.
        reason: String,
    },
    /// A value of the description is out of range.
    #[error("invalid robot description: {field}: {reason}")]
    InvalidDescription {
        /// The description field (e.g. `"nominal.com_height"`).
        field: String,
        /// What is wrong and what is expected.
        reason: String,
    },
}

impl From<crate::io::ReadError> for ModelError {
    /// The operating system's refusals stay [`ModelError::Io`] (a file not found); the file
    /// type, size and encoding become [`ModelError::File`].
    fn from(e: crate::io::ReadError) -> Self {
        match e {
            crate::io::ReadError::Io { path, reason } => ModelError::Io { path, reason },
            other => ModelError::File(other),
        }
    }
}

/// One error per line, indented.
fn list(errors: &[ModelError]) -> String {
    errors
        .iter()
        .map(|e| format!("  {e}"))
        .collect::<Vec<_>>()
        .join("\n")
}
