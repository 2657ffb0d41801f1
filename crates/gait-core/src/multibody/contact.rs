//! The total contact wrench split between the two soles.
//!
//! The total contact wrench `(f, n_O)` of a state is what the multibody ZMP comes from
//! ([`super::centroidal`], `f = dP/dt - m g`, `n_O = dL_O/dt - c x m g`). About its ZMP `p`
//! (on the ground `z = 0`) it is a force `f` and a moment `n_p = n_O - p x f` with no horizontal
//! part, only a free moment `n_p,z` about the vertical.
//!
//! ## The split
//! Each foot `k` gets the share `w_k` of the force and of the free moment, applied at its
//! centre of pressure `c_k` on the ground, with `w_L + w_R = 1`, `w_k >= 0`:
//!
//! ```text
//! f_k = w_k f,    n_k = (c_k - o_k) x f_k + w_k n_p,z e_z    (about the sole origin o_k)
//! ```
//!
//! The moments sum to `n_O` when `w_L c_L + w_R c_R = p` (both `c_k` and `p` on `z = 0`, so
//! `sum c_k x w_k f = p x f`, and `p x f + n_p,z e_z = n_O`). The CoPs are the sole centres
//! `o_k` (on the ground) shifted by one common offset `e`: `c_k = o_k + e` with
//! `e(w_L) = p - o_R - w_L (o_L - o_R)`, which satisfies that sum for every `w_L`.
//!
//! - Single support: all on the stance foot (`w = 1`, its CoP the ZMP); the swing foot's
//!   wrench is zero and its CoP reported at its sole centre.
//! - Double support: the target share follows where the ZMP lies between the two soles,
//!   measured from their edges: `w_L* = d_R / (d_L + d_R)`, `d_k` the distance from `p` to sole
//!   `k`'s rectangle (zero inside it). It is continuous in `p`, equals one while the ZMP is
//!   inside the left sole and zero inside the right one, so the share of a foot about to lift
//!   off has already reached zero when the ZMP has moved onto the other sole (the reference
//!   ZMP does before lift-off) and that of a foot that has just landed starts at zero: the
//!   wrenches are continuous across the phase changes. The share is then clamped to the
//!   interval of shares for which `e(w_L)` lies inside both sole rectangles centred at the
//!   origin (the exact condition for both CoPs to be inside their soles when the soles have
//!   the same yaw, a sufficient one otherwise): eight linear inequalities in `w_L`, solved in
//!   closed form. When that interval is empty (the ZMP outside the support polygon), the
//!   target share is kept and a CoP leaves its sole, which the sole check reports.
//!
//! Normal forces are `w_k f_z >= 0` since `f_z > 0` (a state with `f_z <= 0` has no ZMP:
//! [`super::MultibodyError::NoZmp`]). Tangential forces are split in the same ratio, so each
//! foot needs the friction coefficient the whole robot needs.

use super::centroidal::Zmp;
use super::Pose3;
use crate::math::Vec3;

/// A wrench: a force and a moment, world axes, the moment about a point the field using it
/// names.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force (N).
    pub force: Vec3,
    /// Moment (N m).
    pub moment: Vec3,
}

/// Which feet carry the robot (the phase of a walking pattern, in the multibody layer's
/// terms).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Support {
    /// The left foot alone.
    Left,
    /// The right foot alone.
    Right,
    /// Both feet.
    Double,
}

/// The two soles' frames and their rectangle, for the split.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Soles {
    /// Frame index (into [`super::Model::frames`]) of the left and right sole; the sole
    /// rectangle is centred on the frame's origin, its length along the frame's `x`.
    pub frames: [usize; 2],
    /// Sole length along the sole frame's `x` (m).
    pub length: f64,
    /// Sole width along the sole frame's `y` (m).
    pub width: f64,
}

/// One foot's share of the contact wrench.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FootWrench {
    /// The wrench in world axes, the moment about the sole frame's origin (N, N m).
    pub wrench: Wrench,
    /// Centre of pressure on the ground (m, world; `z = 0`); the sole centre when the foot
    /// carries nothing in single support.
    pub cop: Vec3,
    /// The foot's share `w_k` of the total force, in `[0, 1]`.
    pub share: f64,
}

/// The total contact wrench and its split between the feet (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactWrenches {
    /// The total contact wrench and its ZMP (moment about the world origin).
    pub total: Zmp,
    /// Left and right foot.
    pub feet: [FootWrench; 2],
}

/// The CoP of a point `p` relative to a sole of centre `o`, unit ground axis `u` (length)
/// and half sizes: the point in sole coordinates.
#[inline(always)]
fn local(p: &[f64; 2], o: &[f64; 2], u: &[f64; 2]) -> [f64; 2] {
    let (dx, dy) = (p[0] - o[0], p[1] - o[1]);
    [u[0] * dx + u[1] * dy, -u[1] * dx + u[0] * dy]
}

/// The distance from a point given in sole coordinates to the sole rectangle.
#[inline(always)]
fn distance_to_rectangle(x: &[f64; 2], half: &[f64; 2]) -> f64 {
    let dx = (x[0].abs() - half[0]).max(0.0);
    let dy = (x[1].abs() - half[1]).max(0.0);
    dx.hypot(dy)
}

/// The sole's length axis on the ground: the frame's `x` axis projected, normalised (the
/// world `x` if the sole stands on its edge).
#[inline(always)]
fn ground_axis(world_from_sole: &Pose3) -> [f64; 2] {
    let r = world_from_sole.rotation.matrix();
    let (x, y) = (r[(0, 0)], r[(1, 0)]);
    let n = x.hypot(y);
    if n > 1e-9 {
        [x / n, y / n]
    } else {
        [1.0, 0.0]
    }
}

/// Narrows `[lo, hi]` to the shares `w` with `|a - w b| <= h`.
#[inline(always)]
fn narrow(lo: &mut f64, hi: &mut f64, a: f64, b: f64, h: f64) {
    if b.abs() < 1e-12 {
        if a.abs() > h {
            *lo = f64::INFINITY;
        }
        return;
    }
    let (w1, w2) = ((a - h) / b, (a + h) / b);
    *lo = lo.max(w1.min(w2));
    *hi = hi.min(w1.max(w2));
}

/// The left foot's share in double support (module doc): the edge-distance target, clamped
/// to the shares that keep both CoPs in their soles when there are any.
fn double_support_share(
    p: &[f64; 2],
    centres: &[[f64; 2]; 2],
    axes: &[[f64; 2]; 2],
    half: &[f64; 2],
) -> f64 {
    let d_left = distance_to_rectangle(&local(p, &centres[0], &axes[0]), half);
    let d_right = distance_to_rectangle(&local(p, &centres[1], &axes[1]), half);
    let sum = d_left + d_right;
    let target = if sum > 0.0 { d_right / sum } else { 0.5 };
    // e(w) = (p - o_R) - w (o_L - o_R) inside both centred rectangles.
    let a = [p[0] - centres[1][0], p[1] - centres[1][1]];
    let b = [centres[0][0] - centres[1][0], centres[0][1] - centres[1][1]];
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for u in axes {
        let n = [-u[1], u[0]];
        narrow(
            &mut lo,
            &mut hi,
            u[0] * a[0] + u[1] * a[1],
            u[0] * b[0] + u[1] * b[1],
            half[0],
        );
        narrow(
            &mut lo,
            &mut hi,
            n[0] * a[0] + n[1] * a[1],
            n[0] * b[0] + n[1] * b[1],
            half[1],
        );
    }
    if lo <= hi {
        target.clamp(lo, hi)
    } else {
        target
    }
}

/// Splits `total` between the soles placed at `world_from_sole` (left, right) of size
/// `soles` for the support `support` (module doc).
pub fn split_contact_wrench(
    total: &Zmp,
    world_from_sole: [&Pose3; 2],
    soles: &Soles,
    support: Support,
) -> ContactWrenches {
    let p = [total.point.x, total.point.y];
    let origins = world_from_sole.map(|x| x.translation.vector);
    let centres = origins.map(|o| [o.x, o.y]);
    let axes = world_from_sole.map(ground_axis);
    let half = [0.5 * soles.length, 0.5 * soles.width];
    let left = match support {
        Support::Left => 1.0,
        Support::Right => 0.0,
        Support::Double => double_support_share(&p, &centres, &axes, &half),
    };
    let shares = [left, 1.0 - left];
    let free = total.moment.z - (total.point.x * total.force.y - total.point.y * total.force.x);
    let e = [
        p[0] - centres[1][0] - left * (centres[0][0] - centres[1][0]),
        p[1] - centres[1][1] - left * (centres[0][1] - centres[1][1]),
    ];
    let mut feet = [FootWrench::default(); 2];
    for k in 0..2 {
        let stance_alone = match support {
            Support::Left => k == 0,
            Support::Right => k == 1,
            Support::Double => false,
        };
        let cop = if stance_alone {
            Vec3::new(p[0], p[1], 0.0)
        } else if shares[k] == 0.0 && support != Support::Double {
            Vec3::new(centres[k][0], centres[k][1], 0.0)
        } else {
            Vec3::new(centres[k][0] + e[0], centres[k][1] + e[1], 0.0)
        };
        let force = total.force * shares[k];
        let moment = (cop - origins[k]).cross(&force) + Vec3::new(0.0, 0.0, shares[k] * free);
        feet[k] = FootWrench {
            wrench: Wrench { force, moment },
            cop,
            share: shares[k],
        };
    }
    ContactWrenches {
        total: *total,
        feet,
    }
}

/// Whether `cop` (world) lies inside the sole rectangle at `world_from_sole`, within `slack`
/// (m): the largest of its distances outside the rectangle's two axes, negative inside.
pub fn cop_margin(cop: &Vec3, world_from_sole: &Pose3, soles: &Soles) -> f64 {
    let o = world_from_sole.translation.vector;
    let x = local(&[cop.x, cop.y], &[o.x, o.y], &ground_axis(world_from_sole));
    (x[0].abs() - 0.5 * soles.length).max(x[1].abs() - 0.5 * soles.width)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Translation3};

    fn sole(x: f64, y: f64, yaw: f64) -> Pose3 {
        Pose3::from_parts(
            Translation3::new(x, y, 0.0),
            Rotation3::from_euler_angles(0.0, 0.0, yaw),
        )
    }

    fn total_at(px: f64, py: f64) -> Zmp {
        // A force with tangential parts and a free moment, its ZMP at (px, py).
        let force = Vec3::new(12.0, -7.0, 500.0);
        let point = Vec3::new(px, py, 0.0);
        let moment = point.cross(&force) + Vec3::new(0.0, 0.0, 3.0);
        Zmp {
            point,
            force,
            moment,
        }
    }

    const SOLES: Soles = Soles {
        frames: [0, 0],
        length: 0.2,
        width: 0.1,
    };

    /// Over a grid of ZMPs between two soles (one ahead, yawed alike and not), the two
    /// wrenches sum to the total (about the world origin), the shares are in [0, 1], and
    /// where the ZMP is in the support polygon of same-yaw soles both CoPs are in their soles.
    #[test]
    fn the_split_sums_to_the_total_and_keeps_the_cops_in_the_soles() {
        for yaw in [0.0, 0.3] {
            let (l, r) = (sole(0.15, 0.1, yaw), sole(0.0, -0.1, yaw));
            for i in 0..=40 {
                for j in 0..=40 {
                    let px = -0.12 + 0.4 * i as f64 / 40.0;
                    let py = -0.17 + 0.34 * j as f64 / 40.0;
                    let total = total_at(px, py);
                    let c = split_contact_wrench(&total, [&l, &r], &SOLES, Support::Double);
                    let mut force = Vec3::zeros();
                    let mut moment = Vec3::zeros();
                    for (f, x) in c.feet.iter().zip([&l, &r]) {
                        assert!((0.0..=1.0).contains(&f.share));
                        assert!(f.wrench.force.z >= 0.0);
                        force += f.wrench.force;
                        moment += f.wrench.moment + x.translation.vector.cross(&f.wrench.force);
                    }
                    assert!((force - total.force).norm() < 1e-12);
                    assert!((moment - total.moment).norm() < 1e-12, "{px} {py}");
                    // In the hull of two same-yaw rectangles: the sole Minkowski-summed with
                    // the segment between centres. Check by the split itself being feasible.
                    let inside_hull = (0..=200).any(|s| {
                        let w = s as f64 / 200.0;
                        let o = l.translation.vector * w + r.translation.vector * (1.0 - w);
                        let x = Pose3::from_parts(o.into(), l.rotation);
                        cop_margin(&total.point, &x, &SOLES) < -1e-3
                    });
                    if inside_hull {
                        for (f, x) in c.feet.iter().zip([&l, &r]) {
                            assert!(cop_margin(&f.cop, x, &SOLES) < 1e-12, "{yaw} {px} {py}");
                        }
                    }
                }
            }
        }
    }

    /// Single support: everything on the stance foot at the ZMP, nothing on the other; in
    /// double support with the ZMP inside one sole, all on that sole (continuity at the
    /// phase changes).
    #[test]
    fn a_zmp_inside_one_sole_puts_everything_on_it() {
        let (l, r) = (sole(0.15, 0.1, 0.0), sole(0.0, -0.1, 0.0));
        let total = total_at(0.17, 0.11);
        for support in [Support::Left, Support::Double] {
            let c = split_contact_wrench(&total, [&l, &r], &SOLES, support);
            assert_eq!(c.feet[0].share, 1.0);
            assert_eq!(c.feet[1].wrench, Wrench::default());
            assert!((c.feet[0].cop - total.point).norm() < 1e-15);
        }
        let c = split_contact_wrench(&total, [&l, &r], &SOLES, Support::Right);
        assert_eq!(c.feet[0].wrench, Wrench::default());
        assert_eq!(c.feet[1].wrench.force, total.force);
    }

    /// The share is continuous in the ZMP: along a line from one sole to the other, steps of
    /// 1 mm change it by at most a bounded amount (no jumps).
    #[test]
    fn the_share_is_continuous() {
        let (l, r) = (sole(0.15, 0.1, 0.0), sole(0.0, -0.1, 0.0));
        let mut last = None;
        for i in 0..=1000 {
            let s = i as f64 / 1000.0;
            let total = total_at(0.15 * (1.0 - s) + 0.02, 0.1 - 0.2 * s);
            let w = split_contact_wrench(&total, [&l, &r], &SOLES, Support::Double).feet[0].share;
            if let Some(prev) = last {
                let dw: f64 = w - prev;
                assert!(dw.abs() < 0.02, "jump {dw} at {s}");
            }
            last = Some(w);
        }
        assert_eq!(last, Some(0.0));
    }
}
