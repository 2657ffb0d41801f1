//! The nominal posture by the project's own leg IK: both soles flat on the ground, side by
//! side where the zero posture puts them, the CoM over their midpoint, the base upright and
//! lowered by a knee bend (`leg_shortening`, or found to give a `com_height`); and the step
//! limits the legs' length and joint limits allow.

use nalgebra::{Matrix3, Translation3, Vector3};

use crate::math::{Iso3, Quat, Vec3};
use crate::multibody::{center_of_mass, frame_placements, Data, LegChain, Model};
use crate::robot::ModelError;

use super::legs::{body_origin, body_pose};

/// The default knee bend: the base lowered by this fraction of the leg length (hip to sole)
/// below its height in the zero posture (straight legs), 0.08, about TALOS's half-sitting
/// (0.07) and well inside every leg's reach. Where it leaves a hip or ankle pitch joint
/// less than `MIN_PITCH_MARGIN` from its limit, the next smaller of
/// `FALLBACK_LEG_SHORTENINGS` that does not is taken (Romeo's ankles, limited to -30 deg).
pub const DEFAULT_LEG_SHORTENING: f64 = 0.08;

/// The smaller knee bends tried, as fractions of the leg length (see
/// [`DEFAULT_LEG_SHORTENING`]); the last is taken if none keeps the margin.
pub const FALLBACK_LEG_SHORTENINGS: [f64; 4] = [0.06, 0.04, 0.03, 0.02];

/// The least distance (rad) a default posture keeps its hip and ankle pitch joints from their
/// limits: 0.3 (17 deg), what lifting the swing foot flat takes from the ankle of a leg
/// bent 8 % (the knee bends further and the ankle follows it).
pub const MIN_PITCH_MARGIN: f64 = 0.3;

/// The posture solve stops when the CoM lies over the sole midpoint (and at the `com_height`
/// asked) to this distance (m).
const POSTURE_TOLERANCE: f64 = 1e-10;

/// What the posture solve found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Posture {
    /// All joint angles (rad), [`Model::joint_names`] order.
    pub joints: Vec<f64>,
    /// CoM height above the soles (m).
    pub com_height: f64,
    /// Lateral distance between the sole centres (m).
    pub foot_separation: f64,
    /// Hip-to-sole distance in the zero posture, the mean of the two legs (m).
    pub leg_length: f64,
    /// How far the base was lowered from the zero posture (m).
    pub leg_shortening: f64,
}

/// Solves the nominal posture (see the module docs). `others` are the non-leg joint angles
/// (rad, model order; the leg entries are ignored). `shortening` (m) or `com_height` (m) sets
/// the knee bend; neither: [`DEFAULT_LEG_SHORTENING`] of the leg length.
pub(crate) fn solve_posture(
    model: &Model,
    legs: &[LegChain; 2],
    others: &[f64],
    shortening: Option<f64>,
    com_height: Option<f64>,
) -> Result<Posture, ModelError> {
    let fail = |reason: String| ModelError::NotDerivable {
        what: "nominal posture",
        reason,
    };
    let mut data = Data::new(model);
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    q[7..].copy_from_slice(others);
    for leg in legs {
        for &j in leg.joints() {
            q[7 + j] = 0.0;
        }
    }
    let frames = frame_placements(model, &mut data, &q).map_err(|e| fail(e.to_string()))?;
    let sole = |leg: &LegChain| frames[leg.sole_frame()].translation.vector;
    let (left, right) = (sole(&legs[0]), sole(&legs[1]));
    let foot_separation = left.y - right.y;
    if foot_separation <= 0.0 {
        return Err(fail(format!(
            "in the zero posture the left sole lies {:.4} m to the right of the right sole: \
             the base orientation (base_rpy) or the feet (left_foot, right_foot) are swapped",
            -foot_separation
        )));
    }
    let hip = |leg: &LegChain| body_origin(model, frames, leg.joints()[0] + 2);
    let leg_length = 0.5 * ((hip(&legs[0]) - left).norm() + (hip(&legs[1]) - right).norm());
    let straight = -0.5 * (left.z + right.z);
    if straight <= 0.0 {
        return Err(fail(format!(
            "in the zero posture the soles lie {:.4} m above the base: the base orientation \
             (base_rpy) does not put z up",
            -straight
        )));
    }
    let mid = 0.5 * (left + right);
    let sole_pose =
        |y: f64| Iso3::from_parts(Translation3::new(mid.x, mid.y + y, 0.0), Quat::identity());
    let targets = [
        sole_pose(0.5 * foot_separation),
        sole_pose(-0.5 * foot_separation),
    ];
    // Seeds with the knee (the 4th joint) bent towards its wider side, so that the numerical
    // IK (legs without intersecting axes) leaves the straight-leg singularity on the branch
    // the knee's limits allow.
    let mut seeds = [[0.0; 6]; 2];
    for (seed, leg) in seeds.iter_mut().zip(legs) {
        let (lower, upper) = leg.limits(3);
        seed[3] = if upper >= -lower {
            0.5_f64.min(0.5 * upper)
        } else {
            (-0.5_f64).max(0.5 * lower)
        };
    }
    // The CoM (x, y, z) with the base at (bx, by, h) over the soles; the legs by IK.
    let mut com_of = |u: &Vector3<f64>, q: &mut Vec<f64>| -> Result<Vec3, ModelError> {
        let base = Iso3::from_parts(Translation3::new(u.x, u.y, u.z), Quat::identity());
        for (k, leg) in legs.iter().enumerate() {
            let angles = leg
                .solve(model, &base, &targets[k], &seeds[k])
                .map_err(|e| {
                    fail(format!(
                        "the legs cannot stand the base {:.4} m over the soles: {e}",
                        u.z
                    ))
                })?;
            seeds[k] = angles;
            for (a, &j) in angles.iter().zip(leg.joints()) {
                q[7 + j] = *a;
            }
        }
        q[..3].copy_from_slice(u.as_slice());
        let zeros = vec![0.0; model.nv()];
        let c =
            center_of_mass(model, &mut data, q, &zeros, &zeros).map_err(|e| fail(e.to_string()))?;
        Ok(c.position)
    };
    let given_shortening = shortening.unwrap_or(DEFAULT_LEG_SHORTENING * leg_length);
    if !(given_shortening.is_finite() && given_shortening >= 0.0 && given_shortening < leg_length) {
        return Err(ModelError::InvalidDescription {
            field: "leg_shortening".to_owned(),
            reason: format!(
                "{given_shortening} m; admissible [0, {leg_length:.4}) m (the leg length)"
            ),
        });
    }
    let residual = |u: &Vector3<f64>, c: &Vec3| {
        let z = match com_height {
            Some(h) => c.z - h,
            None => u.z - (straight - given_shortening),
        };
        Vector3::new(c.x - mid.x, c.y - mid.y, z)
    };
    let mut u = Vector3::new(0.0, 0.0, straight - given_shortening);
    let mut c = com_of(&u, &mut q)?;
    let mut r = residual(&u, &c);
    for _ in 0..40 {
        if r.norm() < POSTURE_TOLERANCE {
            break;
        }
        // Newton with a forward-difference Jacobian of the residual in (bx, by, h).
        let step = 1e-6;
        let mut jac = Matrix3::zeros();
        for k in 0..3 {
            let mut du = u;
            du[k] += step;
            let dc = com_of(&du, &mut q)?;
            jac.set_column(k, &((residual(&du, &dc) - r) / step));
        }
        let delta = jac
            .lu()
            .solve(&r)
            .ok_or_else(|| fail("the CoM does not move with the base".to_owned()))?;
        // At most 2 cm per iteration: the IK stays on its branch.
        let scale = (0.02 / delta.norm()).min(1.0);
        u -= delta * scale;
        c = com_of(&u, &mut q)?;
        r = residual(&u, &c);
    }
    if r.norm() >= 1e-9 {
        return Err(fail(format!(
            "the CoM could not be put over the sole midpoint{}: residual {:.3e} m",
            com_height.map(|h| format!(" at {h} m")).unwrap_or_default(),
            r.norm()
        )));
    }
    Ok(Posture {
        joints: q[7..].to_vec(),
        com_height: c.z,
        foot_separation,
        leg_length,
        leg_shortening: straight - u.z,
    })
}

/// The CoM height (m) over the soles in the zero posture (straight legs): the highest
/// nominal posture.
pub(crate) fn straight_com_height(model: &Model, legs: &[LegChain; 2]) -> Result<f64, ModelError> {
    let mut data = Data::new(model);
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    let fail = |e: crate::multibody::MultibodyError| ModelError::NotDerivable {
        what: "nominal posture",
        reason: e.to_string(),
    };
    let frames = frame_placements(model, &mut data, &q).map_err(fail)?;
    let soles = legs
        .iter()
        .map(|leg| frames[leg.sole_frame()].translation.vector.z)
        .sum::<f64>()
        / 2.0;
    let zeros = vec![0.0; model.nv()];
    let com = center_of_mass(model, &mut data, &q, &zeros, &zeros).map_err(fail)?;
    Ok(com.position.z - soles)
}

/// Step limits (m) from the leg length `l` and the leg joints' margins in the posture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepLimits {
    pub max_stride: f64,
    pub min_step_width: f64,
    pub max_step_width: f64,
}

/// The step limits the legs allow (heuristic, stated here, overridable in the TOML):
/// `max_stride = min(0.4 l, 1.6 l sin(theta))` with `theta` the smallest margin (rad) of the
/// hip and ankle pitch joints from their nominal angles to their limits (a stride `s` pitches
/// each leg by about `asin(s / 2l)`, 20 % kept for the swing and the waist);
/// `max_step_width = foot_separation + min(0.3 l, 1.6 l sin(phi))` with `phi` the margin of
/// the hip and ankle roll joints; `min_step_width` the sole width plus 2 cm (the feet never
/// touch), at most the foot separation. The pitch (roll) joint of the hip (the first three
/// joints) and of the ankle (the last two) is the one whose axis is nearest the walking
/// frame's y (x) in the zero posture.
pub(crate) fn step_limits(
    model: &Model,
    legs: &[LegChain; 2],
    posture: &Posture,
    sole_width: f64,
) -> StepLimits {
    let (theta, phi) = margins(model, legs, posture);
    let l = posture.leg_length;
    let sep = posture.foot_separation;
    StepLimits {
        max_stride: (0.4 * l).min(1.6 * l * theta.sin()),
        min_step_width: (sole_width + 0.02).min(sep),
        max_step_width: sep + (0.3 * l).min(1.6 * l * phi.sin()),
    }
}

/// The smallest margins (rad) of the legs' pitch joints (`theta`) and roll joints (`phi`),
/// hip and ankle, from their angles in `posture` to their limits (see [`step_limits`]).
pub(crate) fn margins(model: &Model, legs: &[LegChain; 2], posture: &Posture) -> (f64, f64) {
    let mut data = Data::new(model);
    let mut q = vec![0.0; model.nq()];
    q[6] = 1.0;
    let axes: Vec<Vec3> = match frame_placements(model, &mut data, &q) {
        Ok(frames) => (0..model.njoints())
            .map(|j| {
                let body = j + 2;
                let axis = match model.joint_kinds[body] {
                    crate::multibody::JointKind::Revolute { axis } => axis.into_inner(),
                    _ => Vec3::zeros(),
                };
                body_pose(model, frames, body).rotation * axis
            })
            .collect(),
        Err(_) => vec![Vec3::zeros(); model.njoints()],
    };
    // The joint of `ks` (leg positions) most aligned with `direction`, per leg.
    let pick = |leg: &LegChain, ks: std::ops::Range<usize>, direction: Vec3| -> usize {
        ks.map(|k| leg.joints()[k])
            .max_by(|&a, &b| {
                axes[a]
                    .dot(&direction)
                    .abs()
                    .total_cmp(&axes[b].dot(&direction).abs())
            })
            .unwrap_or(leg.joints()[0])
    };
    let margin = |direction: Vec3| -> f64 {
        legs.iter()
            .flat_map(|leg| [pick(leg, 0..3, direction), pick(leg, 4..6, direction)])
            .map(|j| {
                let lim = &model.limits[j];
                let q = posture.joints[j];
                (lim.upper - q).min(q - lim.lower)
            })
            .fold(f64::INFINITY, f64::min)
            .clamp(0.0, std::f64::consts::FRAC_PI_2)
    };
    (margin(Vec3::y()), margin(Vec3::x()))
}
