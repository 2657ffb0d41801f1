//! The total contact wrench split between the two soles.
//!
//! The total contact wrench `(f, n_O)` of a state is what the multibody ZMP comes from
//! ([`super::centroidal`], `f = dP/dt - m g`, `n_O = dL_O/dt - c x m g`). About its ZMP `p`
//! (on the ground `z = 0`) it is a force `f` and a moment `n_p = n_O - p x f` with no horizontal
//! part, only a free moment `n_p,z` about the vertical.
//!
//! ## The split
//! Single support: all on the stance foot (its CoP the ZMP); the swing foot's wrench is zero
//! and its CoP reported at its sole centre.
//!
//! Double support, in two steps.
//!
//! 1. **Shares.** The left foot's share `w_L` (and `w_R = 1 - w_L`) follows where the ZMP lies
//!    between the sole centres `o_k`: with `u` its projection on the segment from `o_R`
//!    (`u = 0`) to `o_L` (`u = 1`), `w_L = clamp(u, m, 1 - m)`, `m` = [`MIN_SHARE`]. Linear
//!    between the centres, the load moves as gently as the ZMP and is continuous in `p`
//!    within a double support. Both feet keep at least the share `m` while both are down, so
//!    at a lift-off (touchdown) the share of the lifting (landing) foot steps from `m` to zero
//!    (from zero to `m`): a step of 2 % of the load. The trade-off is measured: in MuJoCo
//!    servo playback (`docs/sim.md`) the same split with shares reaching zero inside the
//!    double support (continuous across the phase changes) gave a three times larger CoP
//!    error (64 against 19 mm RMS), the unloaded foot in contact being free to tilt.
//! 2. **Wrenches: the weighted least-norm split.** Minimise
//!    `sum_k (|f_k|^2 + |n_k|^2 / s^2) / w_k` (`s` = [`MOMENT_SCALE`], moments about `o_k`)
//!    subject to the two wrenches summing to the total. With `c` the weighted centroid
//!    `w_L o_L + w_R o_R`, `o'_k = o_k - c` and `n_c = n_O - c x f`, the Lagrange conditions
//!    give the closed form
//!
//!    ```text
//!    f_k = w_k (f + l x o'_k),   n_k = w_k s^2 l,
//!    (s^2 I + sum_k w_k (|o'_k|^2 I - o'_k o'_k^T)) l = n_c
//!    ```
//!
//!    (a 3x3 SPD solve; substitute into the two sums to check). A foot of share zero carries
//!    nothing. The small `s` makes it prefer forces to moments, so each CoP stays near its sole
//!    centre. Shares and split are those of the feed-forward `gait.sim` computed with MuJoCo
//!    before the generator gave torques (equal to 2e-12 N m over the regular walk).
//!
//!    Its normal forces and CoPs are not bounded by construction, so it is kept only when both
//!    normal forces are non-negative and each loaded foot's CoP is inside its sole; otherwise
//!    the **offset split**, which guarantees both, is used: `f_k = w_k f`,
//!    `n_k = (c_k - o_k) x f_k + w_k n_p,z e_z` with CoPs `c_k = o_k + e`, one common offset
//!    `e(w_L) = p - o_R - w_L (o_L - o_R)` (so `w_L c_L + w_R c_R = p` and the moments sum to
//!    `p x f + n_p,z e_z = n_O`), and `w_L` clamped to the interval where `e(w_L)` lies inside
//!    both sole rectangles centred at the origin (exact for soles of the same yaw, sufficient
//!    otherwise; eight linear inequalities in `w_L`). When that interval is empty (the ZMP
//!    outside the support polygon) a CoP leaves its sole, which the sole check reports.
//!
//! Normal forces of the offset split are `w_k f_z >= 0` since `f_z > 0` (a state with
//! `f_z <= 0` has no ZMP: [`super::MultibodyError::NoZmp`]).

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

/// The smallest share of either foot in double support (module doc): both feet stay loaded.
pub const MIN_SHARE: f64 = 0.02;

/// The length (m) that weighs moments against forces in the least-norm split (module doc): a
/// moment of `s` N m costs as much as a force of 1 N. Small, so that the split prefers forces
/// and each sole's CoP stays near its centre.
pub const MOMENT_SCALE: f64 = 0.1;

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

/// The left foot's share in double support (module doc): the projection target, clamped to
/// the shares that keep both CoPs in their soles when there are any.
fn double_support_share(
    p: &[f64; 2],
    centres: &[[f64; 2]; 2],
    axes: &[[f64; 2]; 2],
    half: &[f64; 2],
) -> f64 {
    // e(w) = (p - o_R) - w (o_L - o_R) inside both centred rectangles.
    let a = [p[0] - centres[1][0], p[1] - centres[1][1]];
    let b = [centres[0][0] - centres[1][0], centres[0][1] - centres[1][1]];
    let gap2 = b[0] * b[0] + b[1] * b[1];
    let target = if gap2 > 1e-12 {
        // u: the ZMP's projection between the centres, 0 at the right sole's, 1 at the left's.
        let u = (a[0] * b[0] + a[1] * b[1]) / gap2;
        u.clamp(MIN_SHARE, 1.0 - MIN_SHARE)
    } else {
        0.5
    };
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
    let half = [0.5 * soles.length, 0.5 * soles.width];
    let left = match support {
        Support::Left => 1.0,
        Support::Right => 0.0,
        Support::Double => {
            let axes = world_from_sole.map(ground_axis);
            double_support_share(&p, &centres, &axes, &half)
        }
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
    if support == Support::Double {
        if let Some(least) = least_norm_split(total, &origins, &shares) {
            let inside = least.iter().zip(world_from_sole).all(|(f, x)| {
                f.wrench.force.z >= 0.0
                    && (f.wrench.force.z == 0.0 || cop_margin(&f.cop, x, soles) <= 0.0)
            });
            if inside {
                feet = least;
            }
        }
    }
    ContactWrenches {
        total: *total,
        feet,
    }
}

/// `a x = b` for a symmetric positive-definite 3x3 `a`, by its Cholesky factor `a = L L^T`
/// written out (the generic factorisation costs several times more); `None` unless every
/// pivot is positive.
#[inline]
fn solve_spd3(a: &crate::math::Mat3, b: &Vec3) -> Option<Vec3> {
    // False for NaN too.
    let positive = |d: f64| d > 0.0;
    let d1 = a[(0, 0)];
    if !positive(d1) {
        return None;
    }
    let l11 = d1.sqrt();
    let (l21, l31) = (a[(1, 0)] / l11, a[(2, 0)] / l11);
    let d2 = a[(1, 1)] - l21 * l21;
    if !positive(d2) {
        return None;
    }
    let l22 = d2.sqrt();
    let l32 = (a[(2, 1)] - l31 * l21) / l22;
    let d3 = a[(2, 2)] - l31 * l31 - l32 * l32;
    if !positive(d3) {
        return None;
    }
    let l33 = d3.sqrt();
    // L y = b, then L^T x = y.
    let y1 = b.x / l11;
    let y2 = (b.y - l21 * y1) / l22;
    let y3 = (b.z - l31 * y1 - l32 * y2) / l33;
    let x3 = y3 / l33;
    let x2 = (y2 - l32 * x3) / l22;
    let x1 = (y1 - l21 * x2 - l31 * x3) / l11;
    Some(Vec3::new(x1, x2, x3))
}

/// The weighted least-norm split of `total` between soles at `origins` with weights
/// `shares` (module doc): `f_k = w_k (f + l x o'_k)`, `n_k = w_k s^2 l` about `o_k`, with `o'_k`
/// the sole origins about their weighted centroid and `l` solving
/// `(s^2 I + sum_k w_k (|o'_k|^2 I - o'_k o'_k^T)) l = n_c` (`n_c` the total moment about the
/// centroid). `None` if the 3x3 system is singular (never for `s > 0`).
fn least_norm_split(
    total: &Zmp,
    origins: &[Vec3; 2],
    shares: &[f64; 2],
) -> Option<[FootWrench; 2]> {
    let s2 = MOMENT_SCALE * MOMENT_SCALE;
    let centroid = origins[0] * shares[0] + origins[1] * shares[1];
    let moment = total.moment - centroid.cross(&total.force);
    let mut a = crate::math::Mat3::identity() * s2;
    let rel = origins.map(|o| o - centroid);
    for (o, w) in rel.iter().zip(shares) {
        a += (crate::math::Mat3::identity() * o.norm_squared() - o * o.transpose()) * *w;
    }
    let l = solve_spd3(&a, &moment)?;
    let mut feet = [FootWrench::default(); 2];
    for k in 0..2 {
        let w = shares[k];
        let force = (total.force + l.cross(&rel[k])) * w;
        let torque = l * (w * s2);
        let o = origins[k];
        let cop = if force.z > 0.0 {
            Vec3::new(
                o.x - (torque.y + o.z * force.x) / force.z,
                o.y + (torque.x - o.z * force.y) / force.z,
                0.0,
            )
        } else {
            Vec3::new(o.x, o.y, 0.0)
        };
        let share = if total.force.z > 0.0 {
            force.z / total.force.z
        } else {
            w
        };
        feet[k] = FootWrench {
            wrench: Wrench {
                force,
                moment: torque,
            },
            cop,
            share,
        };
    }
    Some(feet)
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

    /// The written-out 3x3 Cholesky solve against nalgebra's factorisation: random
    /// symmetric positive-definite matrices (condition numbers up to ~1e4, as the split's
    /// `s^2 I + ...` has), agreement to 1e-12 relative; indefinite or singular ones refused.
    #[test]
    fn spd3_solve_matches_cholesky() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand::rngs::StdRng::seed_from_u64(23);
        for _ in 0..1000 {
            let m = crate::math::Mat3::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let a = m * m.transpose() + crate::math::Mat3::identity() * rng.random_range(1e-4..1.0);
            let b = Vec3::from_fn(|_, _| rng.random_range(-10.0..10.0));
            let mine = solve_spd3(&a, &b).expect("positive definite");
            let theirs = a.cholesky().expect("positive definite").solve(&b);
            assert!(
                (mine - theirs).norm() <= 1e-12 * theirs.norm().max(1.0),
                "{mine} {theirs}"
            );
        }
        let indefinite = crate::math::Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0));
        assert!(solve_spd3(&indefinite, &Vec3::x()).is_none());
        assert!(solve_spd3(&crate::math::Mat3::zeros(), &Vec3::x()).is_none());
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
    /// double support with the ZMP at one sole, about `MIN_SHARE` on the other.
    #[test]
    fn a_zmp_inside_one_sole_puts_everything_on_it() {
        let (l, r) = (sole(0.15, 0.1, 0.0), sole(0.0, -0.1, 0.0));
        let total = total_at(0.17, 0.11);
        let c = split_contact_wrench(&total, [&l, &r], &SOLES, Support::Left);
        assert_eq!(c.feet[0].share, 1.0);
        assert_eq!(c.feet[1].wrench, Wrench::default());
        assert!((c.feet[0].cop - total.point).norm() < 1e-15);
        // Double support: the far foot keeps the smallest share.
        let c = split_contact_wrench(&total, [&l, &r], &SOLES, Support::Double);
        assert!((c.feet[1].wrench.force.z / total.force.z - MIN_SHARE).abs() < 0.02);
        let c = split_contact_wrench(&total, [&l, &r], &SOLES, Support::Right);
        assert_eq!(c.feet[0].wrench, Wrench::default());
        assert_eq!(c.feet[1].wrench.force, total.force);
    }

    /// The share is continuous in the ZMP: along a line from one sole to the other, steps of
    /// 1 mm change it by at most a bounded amount (no jumps).
    #[test]
    fn the_share_is_continuous() {
        let mut last = None;
        for i in 0..=1000 {
            let s = i as f64 / 1000.0;
            let total = total_at(0.15 * (1.0 - s) + 0.02, 0.1 - 0.2 * s);
            let w = double_support_share(
                &[total.point.x, total.point.y],
                &[[0.15, 0.1], [0.0, -0.1]],
                &[[1.0, 0.0], [1.0, 0.0]],
                &[0.1, 0.05],
            );
            if let Some(prev) = last {
                let dw: f64 = w - prev;
                assert!(dw.abs() < 0.02, "jump {dw} at {s}");
            }
            last = Some(w);
        }
        // The line ends near the right centre: the left foot keeps little.
        assert!(last.is_some_and(|w| (MIN_SHARE..0.05).contains(&w)));
    }
}
