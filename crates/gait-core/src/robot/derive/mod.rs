//! A robot from its URDF alone: [`Robot::derive`] finds what a [`RobotDescription`] says
//! (legs, soles, base orientation, nominal posture, com_height, foot separation, step limits)
//! and loads the robot through that description, so that writing it out
//! ([`Derived::to_toml`]) and loading it back gives the same robot.
//!
//! - **Legs** (`legs.rs`): the two chains of six revolute joints from the base (the URDF's
//!   root) to the feet, found in the tree (the farthest such bodies from the base on two
//!   branches) or ending at the `left_foot`/`right_foot` links given; left and right from the
//!   names (`left`, `l_`, `L...`).
//! - **Base orientation**: in the zero posture the feet hang below the hips, so the walking
//!   frame's z is the direction from the feet to the base and y from the right foot to the
//!   left; axes within 0.25 rad of a base axis snap to it. Or given (`base_rpy`).
//! - **Soles** (`sole.rs`): a horizontal `*sole*` frame of the URDF on the foot, else the
//!   lowest face of the foot's geometry, or a `sole_offset` given; the size from the geometry's
//!   footprint or `sole_size`.
//! - **Posture** (`posture.rs`): the leg IK with both soles flat, the CoM over their midpoint,
//!   the base lowered by `leg_shortening` (default 8 % of the leg) or to a given `com_height`.
//! - **Limits**: from the leg length and the leg joints' margins (`posture.rs`).

mod legs;
mod mesh;
mod posture;
mod sole;
mod toml_out;

use std::collections::BTreeMap;
use std::path::Path;

use super::description::{
    AddedFrame, ArmsDescription, FeetDescription, FramesDescription, LegsDescription,
    LimitsDescription, NominalDescription,
};
use super::frames::rotate_base;
use super::{ModelError, Robot, RobotDescription};
use crate::math::{Iso3, Mat3, Quat, Vec3};
use crate::multibody::{frame_placements, Data, LegChain, Model};
use crate::side::Side;
pub use posture::{DEFAULT_LEG_SHORTENING, FALLBACK_LEG_SHORTENINGS, MIN_PITCH_MARGIN};
pub use sole::SOLE_INSIDE_TOLERANCE;

/// What [`Robot::derive`] may be told; everything absent is derived. Lengths in metres,
/// angles in radians.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DeriveOptions {
    /// Robot name (default: the URDF's `<robot name>`).
    pub name: Option<String>,
    /// The left foot's link, when the tree does not tell (the end of the left leg).
    pub left_foot: Option<String>,
    /// The right foot's link.
    pub right_foot: Option<String>,
    /// The sole centre in each foot link's frame (m), when the foot has no sole frame and no
    /// geometry, or to override them; it must not lie inside the foot's geometry.
    pub sole_offset: Option<[f64; 3]>,
    /// Sole length and width (m), when the foot geometry does not give them.
    pub sole_size: Option<(f64, f64)>,
    /// The base link's orientation in the walking frame (roll, pitch, yaw).
    pub base_rpy: Option<[f64; 3]>,
    /// How far the base is lowered from the straight-legged zero posture (m).
    pub leg_shortening: Option<f64>,
    /// The CoM height of the nominal posture (m): sets the knee bend instead.
    pub com_height: Option<f64>,
}

/// A derived description with how each value was found (for `gait describe`).
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// The description, loadable by [`Robot::from_urdf`].
    pub description: RobotDescription,
    /// `(value, how it was found)`, in the order `gait describe` prints them.
    pub notes: Vec<(String, String)>,
    /// The leg length (m), hip to sole.
    pub leg_length: f64,
    /// The knee bend of the nominal posture (m below the straight-legged zero posture).
    pub leg_shortening: f64,
}

impl Robot {
    /// Loads a URDF and derives its description (see the [module docs](self)).
    pub fn derive(
        urdf_path: impl AsRef<Path>,
        options: &DeriveOptions,
    ) -> Result<Robot, ModelError> {
        let path = urdf_path.as_ref();
        let derived = derive(path, options)?;
        Robot::from_urdf(path, derived.description)
    }
}

/// Derives the description of the URDF at `path` (see the [module docs](self)).
pub fn derive(path: &Path, options: &DeriveOptions) -> Result<Derived, ModelError> {
    let xml = crate::io::read_text(path, crate::io::MAX_URDF_BYTES)?;
    let source = path.display().to_string();
    let mut model = Model::from_urdf_str(&xml, None).map_err(|e| match e {
        ModelError::Xml { reason, .. } => ModelError::Xml {
            source_name: source.clone(),
            reason,
        },
        other => other,
    })?;
    let mended = super::urdf::mend_text(&xml, &source)?;
    let urdf = urdf_rs::read_from_string(&mended).map_err(|e| ModelError::Xml {
        source_name: source.clone(),
        reason: e.to_string(),
    })?;
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut notes = Vec::new();
    let [left, right] = legs::find_legs(
        &model,
        options.left_foot.as_deref(),
        options.right_foot.as_deref(),
    )?;
    let leg_names = |leg: &legs::FoundLeg| -> Vec<String> {
        leg.joints
            .iter()
            .map(|&j| model.joint_names[j].clone())
            .collect()
    };
    let (left_names, right_names) = (leg_names(&left), leg_names(&right));
    let how_feet = if options.left_foot.is_some() && options.right_foot.is_some() {
        "given"
    } else {
        "the farthest 6-joint chains from the base"
    };
    notes.push((
        format!("legs: left to '{}', right to '{}'", left.foot, right.foot),
        how_feet.to_owned(),
    ));

    // Base orientation.
    let (walking_from_base, how_base) = match options.base_rpy {
        Some(rpy) => (super::frames::rotation_of_rpy(&rpy), "given"),
        None => (
            detect_base(&model, &left, &right)?,
            "from the feet in the zero posture",
        ),
    };
    rotate_base(&mut model, &walking_from_base);
    let (roll, pitch, yaw) = walking_from_base.euler_angles();
    let base_rpy = [roll, pitch, yaw];
    notes.push((format!("base_rpy = {base_rpy:?} rad"), how_base.to_owned()));

    // Soles, in the zero posture.
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    let mut data = Data::new(&model);
    let placements: Vec<Iso3> = frame_placements(&model, &mut data, &q)
        .map_err(|e| legs::not_derivable("soles", e.to_string()))?
        .iter()
        .map(|p| nalgebra::convert(*p))
        .collect();
    let world_from_body = |body: usize| -> Iso3 {
        let f = model
            .frames
            .iter()
            .position(|f| f.body == body)
            .unwrap_or(0);
        placements[f] * model.frames[f].body_from_frame.inverse()
    };
    let mut added = BTreeMap::new();
    let mut soles = Vec::new();
    for (leg, name, field) in [
        (&left, "left_sole", "left"),
        (&right, "right_sole", "right"),
    ] {
        let frame_name = if model.frame_index(name).is_some() {
            format!("{name}_gait")
        } else {
            name.to_owned()
        };
        let s = sole::find_sole(
            &model,
            &urdf,
            dir,
            leg,
            &world_from_body(leg.body),
            options.sole_offset,
            &frame_name,
            field,
        )?;
        notes.push((
            format!("{field} sole frame '{}'", s.frame),
            s.source.clone(),
        ));
        if let Some((parent, parent_from_sole)) = &s.added {
            let (r, p, y) = parent_from_sole.rotation.euler_angles();
            let t = parent_from_sole.translation.vector;
            added.insert(
                s.frame.clone(),
                AddedFrame {
                    parent: parent.clone(),
                    xyz: [t.x, t.y, t.z],
                    rpy: [r, p, y],
                },
            );
        }
        soles.push(s);
    }
    let frames = FramesDescription {
        base_rpy: (walking_from_base != Quat::identity()).then_some(base_rpy),
        add: added,
    };
    super::frames::apply(
        &mut model,
        &FramesDescription {
            base_rpy: None,
            add: frames.add.clone(),
        },
    )?;
    let (sole_length, sole_width) = match options.sole_size {
        Some(size) => {
            notes.push((format!("sole size {size:?} m"), "given".to_owned()));
            size
        }
        None => {
            let sizes: Vec<(f64, f64)> = soles.iter().filter_map(|s| s.size).collect();
            if sizes.len() < 2 {
                return Err(legs::not_derivable(
                    "sole size",
                    format!(
                        "the feet '{}' and '{}' have no geometry to measure: give sole_size \
                         (length, width) in m",
                        left.foot, right.foot
                    ),
                ));
            }
            let size = (sizes[0].0.min(sizes[1].0), sizes[0].1.min(sizes[1].1));
            notes.push((
                format!("sole size {:.4} x {:.4} m", size.0, size.1),
                "the feet's footprint (bounding box), the smaller of the two".to_owned(),
            ));
            size
        }
    };
    if !(sole_length > 0.0 && sole_width > 0.0) {
        return Err(ModelError::InvalidDescription {
            field: "sole_size".to_owned(),
            reason: format!(
                "{sole_length} x {sole_width} m; a sole needs a positive length and width"
            ),
        });
    }

    // Posture.
    let sole_index = |s: &sole::Sole| model.frame_index(&s.frame).unwrap_or(usize::MAX);
    let chain = |side: Side, leg: &legs::FoundLeg, s: &sole::Sole| {
        LegChain::new(&model, side, leg.joints, sole_index(s))
            .map_err(|e| legs::not_derivable("legs", format!("{e}")))
    };
    let chains = [
        chain(Side::Left, &left, &soles[0])?,
        chain(Side::Right, &right, &soles[1])?,
    ];
    let others = vec![0.0; model.njoints()];
    if let Some(h) = options.com_height {
        let highest = posture::straight_com_height(&model, &chains)?;
        if !(h.is_finite() && h > 0.0 && h < highest) {
            return Err(ModelError::InvalidDescription {
                field: "com_height".to_owned(),
                reason: format!(
                    "{h} m; with straight legs the CoM stands {highest:.4} m high, so a \
                     nominal posture (knees bent) has a com_height in (0, {highest:.4}) m"
                ),
            });
        }
    }
    let mut pose = posture::solve_posture(
        &model,
        &chains,
        &others,
        options.leg_shortening,
        options.com_height,
    )?;
    let mut fraction = DEFAULT_LEG_SHORTENING;
    if options.leg_shortening.is_none() && options.com_height.is_none() {
        for smaller in posture::FALLBACK_LEG_SHORTENINGS {
            if posture::margins(&model, &chains, &pose).0 >= posture::MIN_PITCH_MARGIN {
                break;
            }
            fraction = smaller;
            pose = posture::solve_posture(
                &model,
                &chains,
                &others,
                Some(smaller * pose.leg_length),
                None,
            )?;
        }
    }
    notes.push((
        format!(
            "nominal posture: base {:.4} m below straight legs, com_height {:.6} m",
            pose.leg_shortening, pose.com_height
        ),
        match (options.com_height, options.leg_shortening) {
            (Some(_), _) => "IK for the given com_height".to_owned(),
            (None, Some(_)) => "IK for the given leg_shortening".to_owned(),
            (None, None) => format!(
                "IK, knee bend {fraction} of the leg length {:.4} m (pitch joints at least \
                 {} rad from their limits)",
                pose.leg_length,
                posture::MIN_PITCH_MARGIN
            ),
        },
    ));
    notes.push((
        format!("foot_separation = {:.6} m", pose.foot_separation),
        "the soles' distance in the zero posture".to_owned(),
    ));
    let limits = posture::step_limits(&model, &chains, &pose, sole_width);
    if limits.max_stride <= 0.0 {
        return Err(legs::not_derivable(
            "step limits",
            "a hip or ankle pitch joint is at its limit in the nominal posture: no stride is \
             possible"
                .to_owned(),
        ));
    }
    notes.push((
        format!(
            "max_stride {:.4} m, step width [{:.4}, {:.4}] m",
            limits.max_stride, limits.min_step_width, limits.max_step_width
        ),
        "leg length and hip/ankle pitch and roll margins".to_owned(),
    ));
    let mut joints = BTreeMap::new();
    for (j, &angle) in pose.joints.iter().enumerate() {
        if angle != 0.0 {
            joints.insert(model.joint_names[j].clone(), angle);
        }
    }
    let description = RobotDescription {
        name: options.name.clone().unwrap_or_else(|| urdf.name.clone()),
        urdf: Some(path.display().to_string()),
        base_link: model.body_names[1].clone(),
        feet: FeetDescription {
            left_sole: soles[0].frame.clone(),
            right_sole: soles[1].frame.clone(),
            sole_length,
            sole_width,
        },
        legs: LegsDescription {
            left: left_names,
            right: right_names,
        },
        arms: ArmsDescription::default(),
        hands: None,
        nominal: NominalDescription {
            foot_separation: pose.foot_separation,
            com_height: pose.com_height,
            joints,
        },
        limits: LimitsDescription {
            max_stride: limits.max_stride,
            min_step_width: limits.min_step_width,
            max_step_width: limits.max_step_width,
            max_turn: None,
        },
        frames,
    };
    Ok(Derived {
        description,
        notes,
        leg_length: pose.leg_length,
        leg_shortening: pose.leg_shortening,
    })
}

/// The walking frame's orientation relative to the base, from the feet in the zero posture
/// (see the module docs): `walking_from_base`.
fn detect_base(
    model: &Model,
    left: &legs::FoundLeg,
    right: &legs::FoundLeg,
) -> Result<Quat, ModelError> {
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    let mut data = Data::new(model);
    let frames = frame_placements(model, &mut data, &q)
        .map_err(|e| legs::not_derivable("base orientation", e.to_string()))?;
    let at = |body: usize| legs::body_origin(model, frames, body);
    let (l, r) = (at(left.body), at(right.body));
    let down = 0.5 * (l + r);
    if down.norm() < 1e-6 {
        return Err(legs::not_derivable(
            "base orientation",
            "the feet's midpoint is at the base: give base_rpy".to_owned(),
        ));
    }
    let snap = |v: Vec3| -> Vec3 {
        let v = v.normalize();
        let k = v.iamax();
        let mut axis = Vec3::zeros();
        axis[k] = v[k].signum();
        if axis.dot(&v).acos() < 0.25 {
            axis
        } else {
            v
        }
    };
    let up = snap(-down);
    let lateral = l - r;
    let left_axis = snap(lateral - up * up.dot(&lateral));
    let forward = left_axis.cross(&up);
    let left_axis = up.cross(&forward).normalize();
    let base_from_walking = Mat3::from_columns(&[forward.normalize(), left_axis, up]);
    let rotation = nalgebra::Rotation3::from_matrix_unchecked(base_from_walking);
    Ok(Quat::from_rotation_matrix(&rotation).inverse())
}
