//! The sole of a foot: its frame and size from the foot's geometry (the lowest face of its
//! collision boxes, spheres, cylinders or mesh bounding boxes; the visual geometry when the
//! foot has no collision), a sole frame the URDF already has, or an offset the user gives.
//!
//! The geometry is read in the zero posture, which for every humanoid tried stands the feet
//! flat under the hips: the sole is the horizontal plane through the lowest point, centred on
//! the footprint's bounding box (along the walking frame's x and y), axes the walking frame's.

use std::path::Path;

use super::legs::FoundLeg;
use super::mesh;
use crate::math::{Iso3, Vec3};
use crate::multibody::Model;
use crate::robot::frames::rotation_of_rpy;
use crate::robot::ModelError;
use nalgebra::{Point3, Translation3};

/// How far above the foot's lowest point a given sole may lie (m): 1 mm, the printing
/// resolution of a foot mesh; higher, the sole is inside the foot.
pub const SOLE_INSIDE_TOLERANCE: f64 = 1e-3;

/// A sole frame found or made.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Sole {
    /// The sole frame's name.
    pub frame: String,
    /// `Some((parent, parent_from_sole))` when the frame is to be added to the model.
    pub added: Option<(String, Iso3)>,
    /// Sole length along the walking x and width along y (m), if the geometry gives them.
    pub size: Option<(f64, f64)>,
    /// Where the frame came from, for `gait describe`.
    pub source: String,
}

/// The foot's geometry in the world (the base at the origin in walking axes, zero posture):
/// points, and the reasons geometry could not be read.
struct FootPoints {
    points: Vec<Vec3>,
    unread: Vec<String>,
    kind: &'static str,
}

fn foot_points(
    model: &Model,
    urdf: &urdf_rs::Robot,
    urdf_dir: &Path,
    body: usize,
    world_from_body: &Iso3,
) -> FootPoints {
    let links: Vec<(&urdf_rs::Link, Iso3)> = model
        .frames
        .iter()
        .filter(|f| f.body == body)
        .filter_map(|f| {
            urdf.links
                .iter()
                .find(|l| l.name == f.name)
                .map(|l| (l, f.body_from_frame))
        })
        .collect();
    let has_collision = links.iter().any(|(l, _)| !l.collision.is_empty());
    let mut out = FootPoints {
        points: Vec::new(),
        unread: Vec::new(),
        kind: if has_collision { "collision" } else { "visual" },
    };
    for (link, body_from_link) in &links {
        let geometries: Vec<(&urdf_rs::Pose, &urdf_rs::Geometry)> = if has_collision {
            link.collision
                .iter()
                .map(|c| (&c.origin, &c.geometry))
                .collect()
        } else {
            link.visual
                .iter()
                .map(|v| (&v.origin, &v.geometry))
                .collect()
        };
        for (origin, geometry) in geometries {
            let [x, y, z] = origin.xyz.0;
            let link_from_geom =
                Iso3::from_parts(Translation3::new(x, y, z), rotation_of_rpy(&origin.rpy.0));
            let world_from_geom = world_from_body * body_from_link * link_from_geom;
            let at = |p: Vec3| (world_from_geom * Point3::from(p)).coords;
            use urdf_rs::Geometry as G;
            match geometry {
                G::Box { size } => {
                    let h = Vec3::from(size.0) * 0.5;
                    for k in 0..8 {
                        let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                        out.points
                            .push(at(Vec3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z)));
                    }
                }
                G::Sphere { radius } => {
                    let c = at(Vec3::zeros());
                    for e in [Vec3::x(), Vec3::y(), Vec3::z()] {
                        out.points.push(c + e * *radius);
                        out.points.push(c - e * *radius);
                    }
                }
                G::Cylinder { radius, length } | G::Capsule { radius, length } => {
                    let cap = if matches!(geometry, G::Capsule { .. }) {
                        *radius
                    } else {
                        0.0
                    };
                    for k in 0..16 {
                        let a = k as f64 * std::f64::consts::PI / 8.0;
                        for z in [-0.5 * length - cap, 0.5 * length + cap] {
                            out.points
                                .push(at(Vec3::new(radius * a.cos(), radius * a.sin(), z)));
                        }
                    }
                }
                G::Mesh { filename, scale } => {
                    let scale = scale.map(|s| Vec3::from(s.0)).unwrap_or(Vec3::repeat(1.0));
                    match mesh::resolve(filename, urdf_dir)
                        .ok_or_else(|| "not found".to_owned())
                        .and_then(|p| mesh::vertices(&p))
                    {
                        Ok(vertices) => out
                            .points
                            .extend(vertices.iter().map(|v| at(v.component_mul(&scale)))),
                        Err(reason) => out.unread.push(format!("{filename}: {reason}")),
                    }
                }
            }
        }
    }
    out
}

/// The sole of `leg` (see the module docs). `world_from_body` is the foot body in the zero
/// posture; `offset`, if given, the sole's position in the foot link (`leg.foot`'s frame).
#[allow(clippy::too_many_arguments)]
pub(crate) fn find_sole(
    model: &Model,
    urdf: &urdf_rs::Robot,
    urdf_dir: &Path,
    leg: &FoundLeg,
    world_from_body: &Iso3,
    offset: Option<[f64; 3]>,
    frame_name: &str,
    field: &str,
) -> Result<Sole, ModelError> {
    let geometry = foot_points(model, urdf, urdf_dir, leg.body, world_from_body);
    let pts = &geometry.points;
    let bounds = (!pts.is_empty()).then(|| {
        let min = pts
            .iter()
            .fold(Vec3::repeat(f64::INFINITY), |m, p| m.inf(p));
        let max = pts
            .iter()
            .fold(Vec3::repeat(f64::NEG_INFINITY), |m, p| m.sup(p));
        (min, max)
    });
    let size = bounds.map(|(min, max)| (max.x - min.x, max.y - min.y));
    let foot_frame = model
        .frame_index(&leg.foot)
        .ok_or_else(|| ModelError::UnknownLink {
            name: leg.foot.clone(),
            context: field.to_owned(),
        })?;
    let body_from_foot = model.frames[foot_frame].body_from_frame;
    let world_from_foot = world_from_body * body_from_foot;
    // The sole's axes are the walking frame's in the zero posture.
    let foot_from_world_rotation = world_from_foot.rotation.inverse();
    let added = |position_in_world: Vec3| {
        let foot_from_sole = Iso3::from_parts(
            Translation3::from(world_from_foot.inverse() * Point3::from(position_in_world)),
            foot_from_world_rotation,
        );
        Some((leg.foot.clone(), foot_from_sole))
    };
    if let Some(xyz) = offset {
        if !xyz.iter().all(|x| x.is_finite()) {
            return Err(ModelError::InvalidDescription {
                field: format!("{field}_sole_offset"),
                reason: format!("{xyz:?} is not finite"),
            });
        }
        let p = (world_from_foot * Point3::from(Vec3::from(xyz))).coords;
        if let Some((min, _)) = bounds {
            if p.z > min.z + SOLE_INSIDE_TOLERANCE {
                return Err(ModelError::InvalidDescription {
                    field: "sole_offset".to_owned(),
                    reason: format!(
                        "{xyz:?} m in '{}' puts the sole {:.1} mm above the lowest point of \
                         the foot's {} geometry, inside the foot (admissible: at most \
                         {SOLE_INSIDE_TOLERANCE} m above it, i.e. a sole height <= {:.4} m \
                         below the hip in the zero posture)",
                        leg.foot,
                        (p.z - min.z) * 1e3,
                        geometry.kind,
                        -min.z - SOLE_INSIDE_TOLERANCE
                    ),
                });
            }
        }
        return Ok(Sole {
            frame: frame_name.to_owned(),
            added: added(p),
            size,
            source: format!("the given sole_offset {xyz:?} in '{}'", leg.foot),
        });
    }
    // A sole frame of the URDF on the foot, horizontal in the zero posture.
    let named = model.frames.iter().find(|f| {
        f.body == leg.body && f.name.to_ascii_lowercase().contains("sole") && {
            let z = (world_from_body * f.body_from_frame).rotation * Vec3::z();
            z.z > 0.995
        }
    });
    if let Some(f) = named {
        return Ok(Sole {
            frame: f.name.clone(),
            added: None,
            size,
            source: format!("the URDF's frame '{}'", f.name),
        });
    }
    let Some((min, max)) = bounds else {
        let unread = if geometry.unread.is_empty() {
            "it has none".to_owned()
        } else {
            format!("unreadable: {}", geometry.unread.join("; "))
        };
        return Err(ModelError::NotDerivable {
            what: "sole",
            reason: format!(
                "the foot '{}' has no sole frame and no geometry to find it ({unread}): give \
                 the sole's position in the foot link (sole_offset) and its size (sole_size)",
                leg.foot
            ),
        });
    };
    let centre = Vec3::new(0.5 * (min.x + max.x), 0.5 * (min.y + max.y), min.z);
    Ok(Sole {
        frame: frame_name.to_owned(),
        added: added(centre),
        size,
        source: format!(
            "the lowest face of the {} geometry of '{}' ({} points)",
            geometry.kind,
            leg.foot,
            pts.len()
        ),
    })
}
