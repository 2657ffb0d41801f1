//! Preliminary references (paper 3.4 and 4.1): swing-foot polynomials, the ZMP filter, and
//! the sampling of a plan at `dt` (`Planner::sample`).
//!
//! # Feet
//! A swing goes from lift-off to touchdown with one fifth-order polynomial in `x` and `y`
//! (`s(σ) = 10σ³ - 15σ⁴ + 6σ⁵`, zero velocity and acceleration at both ends) and two
//! fifth-order polynomials in `z`, rising to `swing_height` over the first half and lowering over
//! the second, each with zero velocity and acceleration at its ends. The foot is therefore C2
//! everywhere, at rest at lift-off, touchdown and between swings.
//!
//! # ZMP
//! The raw reference is eq. (12), `zmp = x - (z/g) x''`, evaluated on the sampled CoM; for the
//! LIPM it is the piecewise-constant support point. It is filtered by a zero-phase triangular
//! FIR (two cascaded centred moving averages) of half-width `H = floor(window / (2 dt))` samples.
//! A jump of the raw ZMP at an exchange becomes a C1 (piecewise quadratic) transfer within
//! `± H dt` of it.
//!
//! Why it stays in the support polygon: each filtered sample is a convex combination of raw
//! samples at most `H dt <= window / 2 <= double_support / 2` away. Every raw sample is a point
//! of a sole (or of the standing polygon) that is on the ground during its own phase extended by
//! `double_support / 2` on both sides (land early, lift off late), so every sole contributing to
//! a filtered sample is on the ground at that sample, and a convex combination of points of
//! soles on the ground lies in their convex hull.

use super::feet::{foot_at, FootState, YawState};
use super::heading;
use super::output::{Phase, Stage1Plan};
use super::plan::Planner;
use super::PlanError;
use crate::command::Side;
use crate::math::Vec3;

/// `s(σ) = 10σ³ - 15σ⁴ + 6σ⁵` and its first two derivatives, for `σ` in `[0, 1]`.
pub fn quintic(sigma: f64) -> (f64, f64, f64) {
    let s = sigma.clamp(0.0, 1.0);
    let s2 = s * s;
    (
        s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - 2.0 * s + s2),
        60.0 * s * (1.0 - 3.0 * s + 2.0 * s2),
    )
}

/// Position, velocity and acceleration at `t` of a swing from `from` (lift-off at `t0`) to `to`
/// (touchdown at `t1 > t0`) with apex height `height` above the straight line between them.
pub fn swing(from: &Vec3, to: &Vec3, height: f64, t0: f64, t1: f64, t: f64) -> (Vec3, Vec3, Vec3) {
    let d = t1 - t0;
    let (p, dp, ddp) = quintic((t - t0) / d);
    let delta = to - from;
    let mut pos = from + delta * p;
    let mut vel = delta * (dp / d);
    let mut acc = delta * (ddp / (d * d));
    let half = 0.5 * d;
    let (z, vz, az) = if t - t0 < half {
        let (q, dq, ddq) = quintic((t - t0) / half);
        (height * q, height * dq / half, height * ddq / (half * half))
    } else {
        let (q, dq, ddq) = quintic((t - t0 - half) / half);
        (
            height * (1.0 - q),
            -height * dq / half,
            -height * ddq / (half * half),
        )
    };
    pos.z += z;
    vel.z += vz;
    acc.z += az;
    (pos, vel, acc)
}

/// Yaw, rate and acceleration at `t` of a swing turning from `from` (rad, at `t0`) to `to`
/// (at `t1`) with the quintic of [`swing`] (C2, at rest at both ends); `from` before `t0`,
/// `to` after `t1`.
pub fn swing_yaw(from: f64, to: f64, t0: f64, t1: f64, t: f64) -> [f64; 3] {
    let turn = to - from;
    let d = t1 - t0;
    if turn == 0.0 || !(d > 0.0) {
        return [if t < t1 { from } else { to }, 0.0, 0.0];
    }
    let (p, dp, ddp) = quintic((t - t0) / d);
    [from + turn * p, turn * dp / d, turn * ddp / (d * d)]
}

/// The swing yaw of a regenerated swing: from the state `from = [yaw, yaw', yaw'']` at `t0`
/// (the connection) to rest at `to` at the touchdown `t1`, the unique quintic with those six
/// end conditions (C2 at the join, as the swing's position). From rest it is [`swing_yaw`]
/// from `t0` exactly.
pub fn swing_yaw_from(from: [f64; 3], to: f64, t0: f64, t1: f64, t: f64) -> [f64; 3] {
    if from[1] == 0.0 && from[2] == 0.0 {
        return swing_yaw(from[0], to, t0, t1, t);
    }
    let d = t1 - t0;
    if !(d > 0.0) || t >= t1 {
        return [to, 0.0, 0.0];
    }
    let c = quintic_to_rest(from[0], from[1] * d, from[2] * d * d, to);
    let (p, dp, ddp) = eval_polynomial(&c, ((t - t0) / d).max(0.0));
    [p, dp / d, ddp / (d * d)]
}

/// The largest `|yaw''|` (rad/s^2) of [`swing_yaw_from`] over `[t0, t1]`, on a grid of 64.
pub fn swing_yaw_peak_acceleration(from: [f64; 3], to: f64, t0: f64, t1: f64) -> f64 {
    (0..=64)
        .map(|i| swing_yaw_from(from, to, t0, t1, t0 + (t1 - t0) * i as f64 / 64.0)[2].abs())
        .fold(0.0, f64::max)
}

/// The quintic in `σ` with `p(0) = p0`, `p'(0) = d0`, `p''(0) = dd0`, `p(1) = p1`,
/// `p'(1) = p''(1) = 0` (derivatives with respect to `σ`), as the coefficients of a degree-6
/// polynomial (the last 0) for [`eval_polynomial`].
pub(crate) fn quintic_to_rest(p0: f64, d0: f64, dd0: f64, p1: f64) -> [f64; 7] {
    let h = p1 - p0;
    [
        p0,
        d0,
        0.5 * dd0,
        10.0 * h - 6.0 * d0 - 1.5 * dd0,
        -15.0 * h + 8.0 * d0 + 1.5 * dd0,
        6.0 * h - 3.0 * d0 - 0.5 * dd0,
        0.0,
    ]
}

/// Value and first two derivatives (in `σ`) of the degree-6 polynomial `sum_i c[i] σ^i`.
#[inline]
pub(crate) fn eval_polynomial(c: &[f64; 7], s: f64) -> (f64, f64, f64) {
    let mut p = c[6];
    let mut d = 6.0 * c[6];
    let mut dd = 30.0 * c[6];
    for i in (0..6).rev() {
        p = p * s + c[i];
        if i >= 1 {
            d = d * s + i as f64 * c[i];
        }
        if i >= 2 {
            dd = dd * s + (i * (i - 1)) as f64 * c[i];
        }
    }
    (p, d, dd)
}

/// Half-width (samples) of the triangular ZMP filter of total width `window` at period `dt`.
pub fn filter_half_width(window: f64, dt: f64) -> usize {
    let h = (window / (2.0 * dt) + 1e-9).floor();
    if h.is_finite() && h > 0.0 {
        h as usize
    } else {
        0
    }
}

/// Filters `raw` into `out` (same length) with the zero-phase triangular kernel of half-width
/// `h`, weights `(h + 1 - |j|) / (h + 1)^2`; the ends are padded with the first and last values.
///
/// `O(1)` per sample whatever `h`: the kernel is two cascaded boxes of `h + 1` samples, so
/// with the box sums `S(m) = sum_{a=0}^{h} raw[m + a]` (indices clamped to the ends) the
/// output is `T(i) / (h + 1)^2` with `T(i) = sum_{c=0}^{h} S(i - c)`, and both sums slide:
/// `S(m + 1) = S(m) - raw[m] + raw[m + h + 1]`, `T(i) = T(i - 1) + S(i) - S(i - h - 1)`. The
/// direct sum costs `2h + 1` products per sample (101 at 1 ms sampling); the sliding sums
/// equal it to round-off (a test checks 1e-12 m).
pub fn filter_zmp(raw: &[[f64; 2]], h: usize, out: &mut [[f64; 2]]) {
    let n = raw.len().min(out.len());
    if n == 0 {
        return;
    }
    let at = |m: isize| raw[m.clamp(0, n as isize - 1) as usize];
    let h = h as isize;
    // The box sum S(m), and S(m + 1) from it.
    let box_sum = |m: isize| {
        (0..=h).fold([0.0; 2], |s, a| {
            let r = at(m + a);
            [s[0] + r[0], s[1] + r[1]]
        })
    };
    let slide = |s: [f64; 2], m: isize| {
        let (leaving, entering) = (at(m), at(m + h + 1));
        [
            s[0] - leaving[0] + entering[0],
            s[1] - leaving[1] + entering[1],
        ]
    };
    // T(0) = S(-h) + ... + S(0).
    let mut lag = box_sum(-h);
    let mut lead = lag;
    let mut total = lag;
    for m in -h..0 {
        lead = slide(lead, m);
        total = [total[0] + lead[0], total[1] + lead[1]];
    }
    let norm = ((h + 1) * (h + 1)) as f64;
    out[0] = [total[0] / norm, total[1] / norm];
    for i in 1..n as isize {
        lead = slide(lead, i - 1);
        total = [total[0] + lead[0] - lag[0], total[1] + lead[1] - lag[1]];
        lag = slide(lag, i - h - 1);
        out[i as usize] = [total[0] / norm, total[1] / norm];
    }
}

impl Planner {
    /// Samples CoM, feet, phase and ZMP at `dt`, from sample `k0` (time `k0 dt`) to the end.
    /// `first_swing` replaces the rest-to-rest swing from `footsteps[0]` to `footsteps[2]`
    /// (a regenerated swing, [`crate::regen::SwingPolynomial`], with its yaw); `blend` is
    /// added to the CoM (a regeneration from a turning walk, [`heading::ComBlend`]).
    pub(crate) fn sample<F>(
        &self,
        plan: &mut Stage1Plan,
        k0: usize,
        first_swing: Option<&F>,
        blend: Option<&heading::ComBlend>,
    ) -> Result<(), PlanError>
    where
        F: Fn(f64) -> (FootState, YawState),
    {
        let cfg = self.config();
        let lipm = self.lipm();
        let k2 = lipm.time_constant().powi(2);
        let count = (plan.duration / cfg.dt).round() as usize + 1;
        let (mut ix, mut iy) = (0usize, 0usize);
        let turned = heading::turns(plan);
        // The support in contact (for the ZMP's map) and the turn window (for the CoM's).
        let (mut sc, mut sw) = (0usize, 0usize);
        // Per side: index of the footstep the foot stands on (same side = same parity).
        let mut foot_idx = [0usize, 1usize];
        for i in k0..count {
            let t = i as f64 * cfg.dt;
            while ix + 1 < plan.pivots_x.len() && plan.pivots_x[ix + 1].start <= t {
                ix += 1;
            }
            while iy + 1 < plan.pivots_y.len() && plan.pivots_y[iy + 1].start <= t {
                iy += 1;
            }
            let sx = plan.pivots_x[ix];
            let sy = plan.pivots_y[iy];
            let (x, vx, ax) = lipm.sample_about(sx.zmp, sx.position, sx.velocity, t - sx.start);
            let (y, vy, ay) = lipm.sample_about(sy.zmp, sy.position, sy.velocity, t - sy.start);
            plan.t.push(t);
            // Eq. (12).
            let zmp = [x - k2 * ax, y - k2 * ay];
            if turned {
                // Path coordinates to the world (`heading`).
                let sup = &plan.supports;
                while sc + 1 < sup.len() && sup[sc + 1].exchange <= t {
                    sc += 1;
                }
                while sw + 1 < sup.len() && heading::turn_window(sup, sw + 1).0 <= t {
                    sw += 1;
                }
                let path = ([x, y], [vx, vy], [ax, ay]);
                let (c, v, a) = if sw == 0 {
                    heading::turning_map(
                        (sup[0].yaw, 0.0, 0.0),
                        [0.0; 2],
                        heading::to_world(&sup[0], [0.0; 2]),
                        path,
                    )
                } else {
                    let (yaw, pivot, pivot_world) = heading::window_map(sup, sw, t);
                    heading::turning_map(yaw, pivot, pivot_world, path)
                };
                let (c, v, a) = match blend {
                    Some(b) => b.add(t, (c, v, a)),
                    None => (c, v, a),
                };
                plan.com.push(Vec3::new(c[0], c[1], cfg.com_height));
                plan.com_vel.push(Vec3::new(v[0], v[1], 0.0));
                plan.com_acc.push(Vec3::new(a[0], a[1], 0.0));
                plan.zmp_raw.push(heading::to_world(&sup[sc], zmp));
            } else {
                let (c, v, a) = match blend {
                    Some(b) => b.add(t, ([x, y], [vx, vy], [ax, ay])),
                    None => ([x, y], [vx, vy], [ax, ay]),
                };
                plan.com.push(Vec3::new(c[0], c[1], cfg.com_height));
                plan.com_vel.push(Vec3::new(v[0], v[1], 0.0));
                plan.com_acc.push(Vec3::new(a[0], a[1], 0.0));
                plan.zmp_raw.push(zmp);
            }

            // foot_idx[0] follows the first swing foot.
            let h = cfg.swing_height;
            let (first, first_yaw, first_down) =
                foot_at(&plan.footsteps, &mut foot_idx[0], t, h, first_swing);
            let (second, second_yaw, second_down) =
                foot_at(&plan.footsteps, &mut foot_idx[1], t, h, first_swing);
            let (left, right, left_down, right_down) = match plan.footsteps[0].side {
                Side::Left => (first, second, first_down, second_down),
                Side::Right => (second, first, second_down, first_down),
            };
            let (left_yaw, right_yaw) = match plan.footsteps[0].side {
                Side::Left => (first_yaw, second_yaw),
                Side::Right => (second_yaw, first_yaw),
            };
            plan.left_foot_yaw.push(left_yaw);
            plan.right_foot_yaw.push(right_yaw);
            plan.waist_yaw.push([
                0.5 * (left_yaw[0] + right_yaw[0]),
                0.5 * (left_yaw[1] + right_yaw[1]),
                0.5 * (left_yaw[2] + right_yaw[2]),
            ]);
            plan.left_foot.push(left.0);
            plan.left_foot_vel.push(left.1);
            plan.left_foot_acc.push(left.2);
            plan.right_foot.push(right.0);
            plan.right_foot_vel.push(right.1);
            plan.right_foot_acc.push(right.2);
            plan.phase.push(match (left_down, right_down) {
                (true, false) => Phase::LeftSupport,
                (false, true) => Phase::RightSupport,
                _ => Phase::DoubleSupport,
            });
        }
        let h = filter_half_width(cfg.zmp_filter_window, cfg.dt);
        plan.zmp_ref.resize(plan.zmp_raw.len(), [0.0; 2]);
        filter_zmp(&plan.zmp_raw, h, &mut plan.zmp_ref);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_ends_at_rest() {
        assert_eq!(quintic(0.0), (0.0, 0.0, 0.0));
        let (p, dp, ddp) = quintic(1.0);
        assert!((p - 1.0).abs() < 1e-15 && dp.abs() < 1e-12 && ddp.abs() < 1e-12);
    }

    /// The sliding sums against the direct sum of the kernel's weights, on a walk-like raw
    /// reference (steps and ramps) of 3 m, for the half-widths of 10 ms and 1 ms sampling and
    /// the short cases: 1e-12 m is a thousand times the round-off of sums of ~100 terms.
    #[test]
    fn sliding_sums_equal_the_direct_kernel() {
        for (n, h) in [
            (1, 0),
            (1, 3),
            (2, 5),
            (7, 3),
            (300, 5),
            (3000, 50),
            (40, 50),
        ] {
            let raw: Vec<[f64; 2]> = (0..n)
                .map(|k| {
                    let t = k as f64 / n as f64;
                    [
                        3.0 * t + 0.1 * ((k / 37) % 2) as f64,
                        0.095 * if (k / 53) % 2 == 0 { 1.0 } else { -1.0 },
                    ]
                })
                .collect();
            let mut out = vec![[0.0; 2]; n];
            filter_zmp(&raw, h, &mut out);
            let norm = ((h + 1) * (h + 1)) as f64;
            for (i, o) in out.iter().enumerate() {
                let mut direct = [0.0; 2];
                for j in 0..=2 * h {
                    let w = (h + 1 - j.abs_diff(h)) as f64 / norm;
                    let r = raw[(i + j).saturating_sub(h).min(n - 1)];
                    direct = [direct[0] + w * r[0], direct[1] + w * r[1]];
                }
                assert!(
                    (o[0] - direct[0]).abs() < 1e-12 && (o[1] - direct[1]).abs() < 1e-12,
                    "n {n}, h {h}, sample {i}: {o:?} vs {direct:?}"
                );
            }
        }
    }

    #[test]
    fn triangular_kernel_sums_to_one() {
        let raw = vec![[1.0, -2.0]; 30];
        let mut out = vec![[0.0; 2]; 30];
        filter_zmp(&raw, 5, &mut out);
        for o in &out {
            assert!((o[0] - 1.0).abs() < 1e-15 && (o[1] + 2.0).abs() < 1e-15);
        }
    }
}
