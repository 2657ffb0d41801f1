//! The URDF loader: builds a [`Model`] from URDF text (XML parsed by `urdf-rs`).
//!
//! ## What becomes what
//! - The root link of the URDF tree becomes body 1, joined to the world by a free-flyer.
//! - Every `revolute`, `continuous` or `prismatic` joint becomes a body (its child link).
//!   A `continuous` joint is a [`JointKind::Revolute`] with infinite position limits: one
//!   coordinate in `q`, where Pinocchio uses two (cos, sin), so `nq` differs from Pinocchio's
//!   by the number of continuous joints.
//! - A `fixed` joint merges its child link into the parent body: placements compose, and the
//!   child's inertia is added to the body's (rotated into body axes, parallel-axis theorem).
//! - Every link becomes a [`Frame`] on the body it ends up in.
//! - Joints are numbered depth first from the root, the children of a link visited in the
//!   byte order of their joint names (fixed joints included, so that a moving joint below a
//!   fixed one takes its place there). This is the order in which Pinocchio numbers them
//!   (urdfdom keeps a link's child joints sorted by name), so `joint_names` equals
//!   Pinocchio's `model.names[2:]`.
//!
//! ## Validation
//! - Every number read (origins, axes, limits, masses, inertias) must be finite, except
//!   that velocity and effort limits may be `+inf` (URDF 1.2's "no limit").
//! - A link's mass must be finite and `>= 0` (a link without `<inertial>`, which `urdf-rs`
//!   reads as mass 0, is massless). A massless link may sit on a moving joint, as in
//!   Pinocchio: the intermediate links between the axes of a hip or a wrist (human), a finger
//!   without mass properties (Romeo); its body then has no mass (a zero spatial inertia, or
//!   the rotational inertia given). The whole robot must have a positive mass.
//! - The rotational inertia of a link, with principal moments `l1 <= l2 <= l3` and trace `t`,
//!   must satisfy `l1 >= -tol` and `l1 + l2 >= l3 - tol`, with
//!   `tol = INERTIA_TOLERANCE t + INERTIA_FLOOR` (1e-6 relative plus 1e-12 kg m^2): positive
//!   semi-definite and obeying the triangle inequality, up to the rounding of printed values
//!   and round-off near zero (iCub's point-mass links print entries of 1e-20 whose trace is
//!   -1e-19). These are the conditions for the link's pseudo-inertia to be positive
//!   semi-definite (Wensing, Kim and Slotine 2017), which holds for a massless link with a
//!   rotational inertia too. A point mass (zero inertia) passes.
//! - Every invalid link is listed in one error ([`ModelError::InvalidLinks`] when there are
//!   several), each with its value and the admissible range.
//! - A `<texture>` without `filename` inside a `<material>` is cut out before parsing
//!   (urdfdom and Pinocchio ignore it; `urdf-rs` would refuse the file).
//! - The XML nests at most [`MAX_XML_DEPTH`](super::xml_scan::MAX_XML_DEPTH) (64) elements
//!   deep and has at most [`MAX_URDF_BYTES`](crate::io::MAX_URDF_BYTES) (32 MiB); the root is
//!   `<robot>`; a truncated text is named as such (`robot/xml_scan.rs`, before parsing).
//! - Revolute and prismatic joints need a `<limit>` element (as urdfdom does; without one a
//!   parser reads the limits `[0, 0]`), a non-zero axis (normalised here), finite position
//!   limits with `lower <= upper`, and non-negative velocity and effort limits.
//! - Link and joint names are unique, each joint's parent and child exist, each link has at
//!   most one parent joint, there is one root and every link is reachable from it.
//!
//! ## Ignored
//! Visuals, collisions, materials, transmissions, `<gazebo>`, dynamics (damping, friction),
//! calibration, safety controllers and mimic tags (a mimic joint is loaded as independent).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Translation3, Unit};

use crate::math::{Iso3, Mat3, Quat, Vec3, GRAVITY};
use crate::multibody::{Frame, Inertia, JointKind, JointLimits, Model};

use super::ModelError;

/// Relative tolerance (of the trace) of the inertia validity checks.
pub const INERTIA_TOLERANCE: f64 = 1e-6;

/// Absolute tolerance of the inertia validity checks (kg m^2): 1e-12, the inertia of 1 g at
/// 32 um from its centre, below what a URDF's printed digits resolve on any real link; it
/// admits the round-off of a tensor that is zero in intent (iCub's 1e-20 entries).
pub const INERTIA_FLOOR: f64 = 1e-12;

impl Model {
    /// Builds a model from URDF text.
    ///
    /// `base_link`, if given, must be the root link of the tree; it becomes body 1. See the
    /// [module docs](crate::robot::urdf) for the conversion and the validation rules.
    pub fn from_urdf_str(xml: &str, base_link: Option<&str>) -> Result<Model, ModelError> {
        build(xml, base_link, "<string>")
    }

    /// Reads and builds a model from a URDF file (see [`Model::from_urdf_str`]).
    pub fn from_urdf_file(
        path: impl AsRef<Path>,
        base_link: Option<&str>,
    ) -> Result<Model, ModelError> {
        let path = path.as_ref();
        let xml = crate::io::read_text(path, crate::io::MAX_URDF_BYTES)?;
        build(&xml, base_link, &path.display().to_string())
    }
}

/// Checks URDF text the way the loader does before parsing it (depth, size, a `<robot>` root,
/// not truncated; `robot/xml_scan.rs`), for code that parses the same text again (the MCAP
/// writer reads the link tree). `source` names the text in errors.
pub fn check_text(xml: &str, source: &str) -> Result<(), ModelError> {
    super::xml_scan::scan(xml, source).map(|_| ())
}

/// Checks URDF text as [`check_text`] does and returns it as the loader parses it: without
/// the file-less `<texture>` elements of materials (see the module docs).
pub fn mend_text<'a>(xml: &'a str, source: &str) -> Result<std::borrow::Cow<'a, str>, ModelError> {
    Ok(super::xml_scan::scan(xml, source)?.mended(xml))
}

/// Placement of a URDF `<origin>`: `rpy` is roll about x, then pitch about y, then yaw about
/// z, all about fixed axes (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
fn pose_to_iso(pose: &urdf_rs::Pose) -> Iso3 {
    let [x, y, z] = pose.xyz.0;
    let [roll, pitch, yaw] = pose.rpy.0;
    Iso3::from_parts(
        Translation3::new(x, y, z),
        Quat::from_euler_angles(roll, pitch, yaw),
    )
}

fn check_finite(values: &[f64], element: &str, field: &str) -> Result<(), ModelError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ModelError::NotFinite {
            element: element.to_owned(),
            field: field.to_owned(),
        })
    }
}

fn check_pose(pose: &urdf_rs::Pose, element: &str, what: &str) -> Result<(), ModelError> {
    check_finite(&pose.xyz.0, element, &format!("{what} xyz"))?;
    check_finite(&pose.rpy.0, element, &format!("{what} rpy"))
}

/// A link's mass properties in the link frame, validated.
fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia, ModelError> {
    let element = format!("link '{}'", link.name);
    let inertial = &link.inertial;
    check_pose(&inertial.origin, &element, "inertial origin")?;
    let mass = inertial.mass.value;
    if !mass.is_finite() || mass < 0.0 {
        return Err(ModelError::InvalidMass {
            link: link.name.clone(),
            mass,
            reason: "a mass must be finite and non-negative",
        });
    }
    let i = &inertial.inertia;
    let entries = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    check_finite(&entries, &element, "inertia")?;
    let inertia_in_inertial = Mat3::new(
        i.ixx, i.ixy, i.ixz, //
        i.ixy, i.iyy, i.iyz, //
        i.ixz, i.iyz, i.izz,
    );
    check_rotational_inertia(&link.name, &inertia_in_inertial)?;
    let link_from_inertial = pose_to_iso(&inertial.origin);
    let rot = link_from_inertial.rotation.to_rotation_matrix();
    Ok(Inertia {
        mass,
        com: link_from_inertial.translation.vector,
        inertia: rot.matrix() * inertia_in_inertial * rot.matrix().transpose(),
    })
}

/// Physical validity of a rotational inertia about the centre of mass (see the module docs).
fn check_rotational_inertia(link: &str, inertia: &Mat3) -> Result<(), ModelError> {
    let invalid = |reason: String| ModelError::InvalidInertia {
        link: link.to_owned(),
        reason,
    };
    let trace = inertia.trace();
    let tol = INERTIA_TOLERANCE * trace.max(0.0) + INERTIA_FLOOR;
    let mut moments: Vec<f64> = inertia.symmetric_eigenvalues().iter().copied().collect();
    moments.sort_by(f64::total_cmp);
    let (l1, l2, l3) = (moments[0], moments[1], moments[2]);
    if l1 < -tol {
        return Err(invalid(format!(
            "not positive semi-definite: principal moments {l1:e}, {l2:e}, {l3:e} kg m^2, \
             admissible each >= {:e} (-{INERTIA_TOLERANCE:e} trace - {INERTIA_FLOOR:e})",
            -tol
        )));
    }
    // With l1 <= l2 <= l3 only one of the three triangle inequalities can fail.
    if l1 + l2 < l3 - tol {
        return Err(invalid(format!(
            "principal moments {l1:e}, {l2:e}, {l3:e} kg m^2 break the triangle inequality: \
             {l1:e} + {l2:e} = {:e} < {l3:e}, admissible l1 + l2 >= l3 - {tol:e}",
            l1 + l2
        )));
    }
    Ok(())
}

/// Mass properties accumulated about a body's origin, in body axes.
#[derive(Clone, Copy)]
struct MassSum {
    mass: f64,
    /// Sum of `m c`.
    first_moment: Vec3,
    /// Rotational inertia about the body origin.
    inertia_about_origin: Mat3,
}

impl MassSum {
    fn zero() -> Self {
        MassSum {
            mass: 0.0,
            first_moment: Vec3::zeros(),
            inertia_about_origin: Mat3::zeros(),
        }
    }

    /// Adds a link's inertia (given in the link frame) placed at `body_from_link`.
    fn add(&mut self, body_from_link: &Iso3, link: &Inertia) {
        let rot = body_from_link.rotation.to_rotation_matrix();
        let com = body_from_link * nalgebra::Point3::from(link.com);
        let c = com.coords;
        self.mass += link.mass;
        self.first_moment += link.mass * c;
        self.inertia_about_origin += rot.matrix() * link.inertia * rot.matrix().transpose()
            + link.mass * (Mat3::identity() * c.norm_squared() - c * c.transpose());
    }

    /// The body inertia about its centre of mass (parallel-axis theorem in reverse); a
    /// massless body keeps its rotational inertia, with the centre of mass at its origin.
    fn finish(&self) -> Inertia {
        if self.mass <= 0.0 {
            return Inertia {
                mass: 0.0,
                com: Vec3::zeros(),
                inertia: self.inertia_about_origin,
            };
        }
        let c = self.first_moment / self.mass;
        let inertia = self.inertia_about_origin
            - self.mass * (Mat3::identity() * c.norm_squared() - c * c.transpose());
        Inertia {
            mass: self.mass,
            com: c,
            // Symmetrise away the round-off of the subtraction.
            inertia: 0.5 * (inertia + inertia.transpose()),
        }
    }
}

/// The kind and limits of a moving joint, validated; `None` for a fixed joint.
fn moving_joint(joint: &urdf_rs::Joint) -> Result<Option<(JointKind, JointLimits)>, ModelError> {
    use urdf_rs::JointType as T;
    let name = &joint.name;
    let element = format!("joint '{name}'");
    let continuous = match joint.joint_type {
        T::Fixed => return Ok(None),
        T::Revolute | T::Prismatic => false,
        T::Continuous => true,
        T::Floating | T::Planar | T::Spherical => {
            return Err(ModelError::UnsupportedJoint {
                joint: name.clone(),
                kind: format!("{:?}", joint.joint_type).to_lowercase(),
            })
        }
    };
    check_finite(&joint.axis.xyz.0, &element, "axis")?;
    let axis =
        Unit::try_new(Vec3::from(joint.axis.xyz.0), 1e-12).ok_or_else(|| ModelError::ZeroAxis {
            joint: name.clone(),
        })?;
    let l = &joint.limit;
    for (value, field) in [(l.velocity, "limit velocity"), (l.effort, "limit effort")] {
        if value.is_nan() || value == f64::NEG_INFINITY {
            return Err(ModelError::NotFinite {
                element: element.clone(),
                field: field.to_owned(),
            });
        }
        if value < 0.0 {
            return Err(ModelError::InvalidLimits {
                joint: name.clone(),
                reason: format!("{field} {value} is negative"),
            });
        }
    }
    let (lower, upper) = if continuous {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        check_finite(&[l.lower], &element, "limit lower")?;
        check_finite(&[l.upper], &element, "limit upper")?;
        if l.lower > l.upper {
            return Err(ModelError::InvalidLimits {
                joint: name.clone(),
                reason: format!("lower {} > upper {}", l.lower, l.upper),
            });
        }
        (l.lower, l.upper)
    };
    let kind = if matches!(joint.joint_type, T::Prismatic) {
        JointKind::Prismatic { axis }
    } else {
        JointKind::Revolute { axis }
    };
    let limits = JointLimits {
        lower,
        upper,
        velocity: l.velocity,
        effort: l.effort,
    };
    Ok(Some((kind, limits)))
}

fn build(xml: &str, base_link: Option<&str>, source_name: &str) -> Result<Model, ModelError> {
    // Bounds the depth and size before the recursive parser sees the text (xml_scan.rs).
    let scan = super::xml_scan::scan(xml, source_name)?;
    let urdf = urdf_rs::read_from_string(&scan.mended(xml)).map_err(|e| ModelError::Xml {
        source_name: source_name.to_owned(),
        reason: e.to_string(),
    })?;
    if urdf.links.is_empty() {
        return Err(ModelError::InvalidTree {
            reason: "the URDF has no link".to_owned(),
        });
    }

    // Links: names, validated inertias.
    let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(urdf.links.len());
    let mut link_inertias = Vec::with_capacity(urdf.links.len());
    let mut invalid_links = Vec::new();
    for (i, link) in urdf.links.iter().enumerate() {
        if link_index.insert(link.name.as_str(), i).is_some() {
            return Err(ModelError::DuplicateName {
                kind: "link",
                name: link.name.clone(),
            });
        }
        match link_inertia(link) {
            Ok(inertia) => link_inertias.push(inertia),
            Err(e) => {
                invalid_links.push(e);
                link_inertias.push(Inertia::zero());
            }
        }
    }
    if invalid_links.len() == 1 {
        return Err(invalid_links.remove(0));
    }
    if !invalid_links.is_empty() {
        return Err(ModelError::InvalidLinks(invalid_links));
    }

    // Joints: names, endpoints, numbers; the tree's edges.
    let mut joint_names_seen: HashMap<&str, usize> = HashMap::with_capacity(urdf.joints.len());
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut child_joints: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    let mut joint_ends = Vec::with_capacity(urdf.joints.len());
    let mut joint_moving = Vec::with_capacity(urdf.joints.len());
    for (j, joint) in urdf.joints.iter().enumerate() {
        if joint_names_seen.insert(joint.name.as_str(), j).is_some() {
            return Err(ModelError::DuplicateName {
                kind: "joint",
                name: joint.name.clone(),
            });
        }
        let find = |name: &str, role: &str| {
            link_index
                .get(name)
                .copied()
                .ok_or_else(|| ModelError::UnknownLink {
                    name: name.to_owned(),
                    context: format!("{role} of joint '{}'", joint.name),
                })
        };
        let parent = find(&joint.parent.link, "parent")?;
        let child = find(&joint.child.link, "child")?;
        if let Some(other) = parent_joint[child] {
            return Err(ModelError::InvalidTree {
                reason: format!(
                    "link '{}' is the child of both joint '{}' and joint '{}'",
                    joint.child.link, urdf.joints[other].name, joint.name
                ),
            });
        }
        parent_joint[child] = Some(j);
        child_joints[parent].push(j);
        check_pose(&joint.origin, &format!("joint '{}'", joint.name), "origin")?;
        joint_ends.push((parent, child));
        if let Some((kind, unit)) = match joint.joint_type {
            urdf_rs::JointType::Revolute => Some(("revolute", "rad")),
            urdf_rs::JointType::Prismatic => Some(("prismatic", "m")),
            _ => None,
        } {
            if scan.joints_without_limit.contains(&joint.name) {
                return Err(ModelError::MissingLimit {
                    joint: joint.name.clone(),
                    kind,
                    unit,
                });
            }
        }
        joint_moving.push(moving_joint(joint)?);
    }

    // The root.
    let roots: Vec<usize> = (0..urdf.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => {
            return Err(ModelError::InvalidTree {
                reason: "no root link (the joints form a cycle)".to_owned(),
            })
        }
        many => {
            let names: Vec<&str> = many.iter().map(|&l| urdf.links[l].name.as_str()).collect();
            return Err(ModelError::InvalidTree {
                reason: format!("several root links: {}", names.join(", ")),
            });
        }
    };
    let root_name = &urdf.links[root].name;
    if let Some(base) = base_link {
        if !link_index.contains_key(base) {
            return Err(ModelError::UnknownLink {
                name: base.to_owned(),
                context: "base link".to_owned(),
            });
        }
        if base != root_name {
            return Err(ModelError::BaseNotRoot {
                base: base.to_owned(),
                root: root_name.clone(),
            });
        }
    }
    for children in &mut child_joints {
        children.sort_by(|&a, &b| urdf.joints[a].name.cmp(&urdf.joints[b].name));
    }

    // Depth-first walk: (link, body, body_from_link).
    let nmoving = joint_moving.iter().filter(|m| m.is_some()).count();
    let nbodies = 2 + nmoving;
    let mut model = Model {
        name: urdf.name.clone(),
        body_names: Vec::with_capacity(nbodies),
        parents: Vec::with_capacity(nbodies),
        joint_kinds: Vec::with_capacity(nbodies),
        parent_from_joint: Vec::with_capacity(nbodies),
        inertias: Vec::with_capacity(nbodies),
        joint_names: Vec::with_capacity(nmoving),
        limits: Vec::with_capacity(nmoving),
        frames: Vec::with_capacity(urdf.links.len()),
        gravity: Vec3::new(0.0, 0.0, -GRAVITY),
    };
    model
        .body_names
        .extend(["world".to_owned(), root_name.clone()]);
    model.parents.extend([0, 0]);
    model
        .joint_kinds
        .extend([JointKind::World, JointKind::FreeFlyer]);
    model
        .parent_from_joint
        .extend([Iso3::identity(), Iso3::identity()]);
    let mut sums = vec![MassSum::zero(); nbodies];
    // Depth-first, pre-order: a moving joint's body is numbered when its child link is
    // popped, so bodies come out in the same order as the walk.
    let mut stack = vec![Visit {
        link: root,
        body: 1,
        from: Iso3::identity(),
        joint: None,
    }];
    let mut visited = 0;
    while let Some(visit) = stack.pop() {
        visited += 1;
        let link = visit.link;
        let (body, body_from_link) = match visit.joint {
            None => (visit.body, visit.from),
            Some(j) => {
                let (kind, limits) = joint_moving[j].ok_or_else(|| ModelError::InvalidTree {
                    reason: format!(
                        "joint '{}' is fixed but was walked as moving",
                        urdf.joints[j].name
                    ),
                })?;
                let body = model.parents.len();
                model.body_names.push(urdf.links[link].name.clone());
                model.parents.push(visit.body);
                model.joint_kinds.push(kind);
                model.parent_from_joint.push(visit.from);
                model.joint_names.push(urdf.joints[j].name.clone());
                model.limits.push(limits);
                (body, Iso3::identity())
            }
        };
        model.frames.push(Frame {
            name: urdf.links[link].name.clone(),
            body,
            body_from_frame: body_from_link,
        });
        sums[body].add(&body_from_link, &link_inertias[link]);
        // Reversed, so that the smallest joint name is popped first.
        for &j in child_joints[link].iter().rev() {
            stack.push(Visit {
                link: joint_ends[j].1,
                body,
                from: body_from_link * pose_to_iso(&urdf.joints[j].origin),
                joint: joint_moving[j].map(|_| j),
            });
        }
    }
    if visited != urdf.links.len() {
        let unreached: Vec<&str> = (0..urdf.links.len())
            .filter(|&l| !model.frames.iter().any(|f| f.name == urdf.links[l].name))
            .map(|l| urdf.links[l].name.as_str())
            .collect();
        return Err(ModelError::InvalidTree {
            reason: format!(
                "links not connected to the root '{root_name}' (a cycle): {}",
                unreached.join(", ")
            ),
        });
    }

    model.inertias.push(Inertia::zero());
    model
        .inertias
        .extend(sums.iter().skip(1).map(MassSum::finish));
    let mass = model.mass();
    if mass <= 0.0 {
        return Err(ModelError::InvalidMass {
            link: root_name.clone(),
            mass,
            reason: "the robot (the root link and everything below it) needs a positive mass",
        });
    }
    Ok(model)
}

/// One step of the depth-first walk.
struct Visit {
    /// The link reached.
    link: usize,
    /// For a fixed joint (or the root) the body the link belongs to, for a moving joint the
    /// parent body.
    body: usize,
    /// For a fixed joint `body_from_link`, for a moving joint `parent_from_joint`.
    from: Iso3,
    /// The moving joint that leads to the link, if any.
    joint: Option<usize>,
}
