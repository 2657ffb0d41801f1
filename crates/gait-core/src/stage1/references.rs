//! Preliminary references (paper 3.4 and 4.1): swing-foot polynomials and the ZMP filter.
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
pub fn filter_zmp(raw: &[[f64; 2]], h: usize, out: &mut [[f64; 2]]) {
    let n = raw.len();
    if n == 0 {
        return;
    }
    let norm = ((h + 1) * (h + 1)) as f64;
    for (i, o) in out.iter_mut().enumerate().take(n) {
        let mut acc = [0.0; 2];
        for j in 0..=2 * h {
            let w = (h + 1 - j.abs_diff(h)) as f64;
            let idx = (i + j).saturating_sub(h).min(n - 1);
            acc[0] += w * raw[idx][0];
            acc[1] += w * raw[idx][1];
        }
        *o = [acc[0] / norm, acc[1] / norm];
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
