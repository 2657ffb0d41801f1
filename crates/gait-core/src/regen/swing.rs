//! The regenerated swing foot (paper 5.1 C): a polynomial from the swing foot's state at the
//! connection to its new landing, checked against [`SwingLimits`].
//!
//! # Swing foot (paper 5.1 C)
//! At the connection time `t0` the swing foot is at `p0` with velocity `v0` and acceleration
//! `a0`; it must land at `p1` at rest at the new touchdown `t1`. With `σ = (t - t0) / T`,
//! `T = t1 - t0`, every axis gets the unique quintic `Q(σ)` with those six end conditions
//! (paper 3.4 and 5.1 C: "the initial condition of the polynomials equal to the foot position,
//! velocity and acceleration at the pattern connection point").
//!
//! The height gets one more term: `z(σ) = Q_z(σ) + c B(σ)` with the bump
//! `B(σ) = 64 σ³ (1 - σ)³` (`B(1/2) = 1`), which vanishes with its first two derivatives at both
//! ends. Whatever `c`, the foot keeps the old position, velocity **and acceleration** at `t0`
//! (C2, where the paper changes the initial `z` acceleration, which breaks C2) and lands at rest.
//! `c >= 0` is the smallest value such that
//! * the foot stays above the ground: `z(σ) >= 0` on a grid of `σ` in `(0, 1)`, and
//! * if it must still travel more than [`SwingLimits::relift_distance`] horizontally and the
//!   quintic stays below [`SwingLimits::relift_height`], it rises again to that height at
//!   mid-swing (the paper's "in case the foot needs to be raised again").
//!
//! A foot that is high enough keeps the quintic: regenerating with the old landing point and
//! time then reproduces the old swing exactly (the old quintic restricted to `[t0, t1]` is the
//! quintic of these end conditions).
//!
//! # Feasibility
//! The swing is refused ([`RegenError`]) when less than [`SwingLimits::min_remaining`] is left
//! until the new touchdown, or when its peak speed or acceleration (checked on a grid of the
//! remaining swing) exceeds [`SwingLimits::max_speed`] or [`SwingLimits::max_acceleration`].

// The checks are written `!(x <= limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::RegenError;
use crate::math::Vec3;
use crate::stage1::references::{eval_polynomial as eval, quintic_to_rest};
use crate::stage1::SwingLimits;

/// Points of the grid on which a swing is checked (ground clearance, speed, acceleration).
const GRID: usize = 64;

/// The regenerated swing: a quintic per axis from the state at `t0` to rest at the landing at
/// `t1`, plus the bump on `z` (see the [module docs](self)). Coefficients are in `σ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwingPolynomial {
    /// Start (the connection time, s).
    pub t0: f64,
    /// Touchdown (s).
    pub t1: f64,
    /// Amplitude `c` of the bump added to the height (m): 0 when the quintic clears the ground
    /// and needs no relift.
    pub lift: f64,
    /// `p(σ) = sum_i coeffs[axis][i] σ^i`.
    coeffs: [[f64; 7]; 3],
}

/// The bump `64 σ³ (1 - σ)³ = 64 (σ³ - 3σ⁴ + 3σ⁵ - σ⁶)`.
const BUMP: [f64; 7] = [0.0, 0.0, 0.0, 64.0, -192.0, 192.0, -64.0];

impl SwingPolynomial {
    /// The swing from `(p0, v0, a0)` at `t0` to rest at `p1` (on the ground) at `t1`, checked
    /// against `limits`.
    pub fn new(
        limits: &SwingLimits,
        t0: f64,
        p0: &Vec3,
        v0: &Vec3,
        a0: &Vec3,
        t1: f64,
        p1: &Vec3,
    ) -> Result<Self, RegenError> {
        let duration = t1 - t0;
        if !(duration >= limits.min_remaining) {
            return Err(RegenError::SwingTooShort {
                remaining: duration,
                minimum: limits.min_remaining,
            });
        }
        let mut coeffs = [[0.0; 7]; 3];
        for (axis, c) in coeffs.iter_mut().enumerate() {
            *c = quintic_to_rest(
                p0[axis],
                v0[axis] * duration,
                a0[axis] * duration * duration,
                p1[axis],
            );
        }
        // The bump amplitude: ground clearance on the grid, then the relift.
        let mut lift: f64 = 0.0;
        let mut highest = p0.z;
        for i in 1..GRID {
            let s = i as f64 / GRID as f64;
            let (z, _, _) = eval(&coeffs[2], s);
            let (b, _, _) = eval(&BUMP, s);
            lift = lift.max(-z / b);
            highest = highest.max(z);
        }
        let travel = ((p1.x - p0.x).powi(2) + (p1.y - p0.y).powi(2)).sqrt();
        if travel > limits.relift_distance && highest < limits.relift_height {
            let (z_mid, _, _) = eval(&coeffs[2], 0.5);
            lift = lift.max(limits.relift_height - z_mid);
        }
        for (c, b) in coeffs[2].iter_mut().zip(BUMP) {
            *c += lift * b;
        }
        let swing = Self {
            t0,
            t1,
            lift,
            coeffs,
        };
        let (mut speed, mut acceleration): (f64, f64) = (0.0, 0.0);
        for i in 0..=GRID {
            let (_, v, a) = swing.at(t0 + duration * i as f64 / GRID as f64);
            speed = speed.max(v.norm());
            acceleration = acceleration.max(a.norm());
        }
        if !(speed <= limits.max_speed) {
            return Err(RegenError::SwingTooFast {
                speed,
                limit: limits.max_speed,
            });
        }
        if !(acceleration <= limits.max_acceleration) {
            return Err(RegenError::SwingTooAbrupt {
                acceleration,
                limit: limits.max_acceleration,
            });
        }
        Ok(swing)
    }

    /// Position, velocity and acceleration at `t` (clamped to `[t0, t1]`).
    pub fn at(&self, t: f64) -> (Vec3, Vec3, Vec3) {
        let d = self.t1 - self.t0;
        let s = ((t - self.t0) / d).clamp(0.0, 1.0);
        let mut out = (Vec3::zeros(), Vec3::zeros(), Vec3::zeros());
        for (axis, c) in self.coeffs.iter().enumerate() {
            let (p, dp, ddp) = eval(c, s);
            out.0[axis] = p;
            out.1[axis] = dp / d;
            out.2[axis] = ddp / (d * d);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swing_keeps_its_start_state_and_lands_at_rest() {
        let (p0, v0, a0) = (
            Vec3::new(0.1, -0.09, 0.012),
            Vec3::new(0.4, 0.02, -0.15),
            Vec3::new(-2.0, 0.3, -1.1),
        );
        let p1 = Vec3::new(0.25, -0.1, 0.0);
        let s = SwingPolynomial::new(&SwingLimits::default(), 1.0, &p0, &v0, &a0, 1.25, &p1)
            .expect("feasible");
        let (p, v, a) = s.at(1.0);
        assert!((p - p0).norm() < 1e-14 && (v - v0).norm() < 1e-12 && (a - a0).norm() < 1e-10);
        let (p, v, a) = s.at(1.25);
        assert!((p - p1).norm() < 1e-14 && v.norm() < 1e-12 && a.norm() < 1e-10);
        // Moves 0.15 m: it rises again, and never goes below the ground.
        assert!(s.lift > 0.0);
        let (pm, _, _) = s.at(1.125);
        assert!(pm.z >= 0.02 - 1e-12, "{}", pm.z);
        for i in 0..=1000 {
            let (p, _, _) = s.at(1.0 + 0.25 * i as f64 / 1000.0);
            assert!(p.z >= -1e-12, "{}", p.z);
        }
        // Derivatives agree with finite differences.
        let h = 1e-6;
        for &t in &[1.03, 1.11, 1.2] {
            let (pp, vp, _) = s.at(t + h);
            let (pm, vm, _) = s.at(t - h);
            let (_, v, a) = s.at(t);
            assert!(((pp - pm) / (2.0 * h) - v).norm() < 1e-6);
            assert!(((vp - vm) / (2.0 * h) - a).norm() < 1e-4);
        }
    }

    #[test]
    fn swing_limits_refuse_with_reasons() {
        let l = SwingLimits::default();
        let (p0, z) = (Vec3::new(0.0, 0.0, 0.01), Vec3::zeros());
        let far = Vec3::new(0.5, 0.0, 0.0);
        assert!(matches!(
            SwingPolynomial::new(&l, 0.0, &p0, &z, &z, 0.05, &far),
            Err(RegenError::SwingTooShort { .. })
        ));
        assert!(matches!(
            SwingPolynomial::new(&l, 0.0, &p0, &z, &z, 0.3, &far),
            Err(RegenError::SwingTooFast { .. })
        ));
        let near = Vec3::new(0.06, 0.0, 0.0);
        assert!(matches!(
            SwingPolynomial::new(&l, 0.0, &p0, &z, &z, 0.1, &near),
            Err(RegenError::SwingTooAbrupt { .. })
        ));
    }
}
