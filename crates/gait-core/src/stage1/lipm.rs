//! Closed forms of the Linear Inverted Pendulum, `x'' = (x - p) / k^2` with `k = sqrt(z / g)`.
//!
//! Positions are relative to the support point (the ZMP) `p` unless a function says otherwise.
//! Besides eqs. (2)-(4) of the paper we use the divergent and convergent components
//! `xi = x + k x'` and `eta = x - k x'`, which evolve as `xi(t) = xi0 e^(t/k)` and
//! `eta(t) = eta0 e^(-t/k)`; they give the times between states as logarithms.

/// The pendulum of one CoM height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lipm {
    k: f64,
}

impl Lipm {
    /// The pendulum of CoM height `com_height` (m) under gravity `gravity` (m/s^2). Both must
    /// be positive (checked by [`super::Stage1Config::validate`]).
    pub fn new(com_height: f64, gravity: f64) -> Self {
        Self {
            k: (com_height / gravity).sqrt(),
        }
    }

    /// The time constant `k = sqrt(z / g)` (s).
    pub fn time_constant(&self) -> f64 {
        self.k
    }

    /// `(A, B, C) = (cosh(t/k), k sinh(t/k), sinh(t/k) / k)` of eqs. (9)-(10) (the printed `/k`
    /// inside the hyperbolic functions is missing), so that `x(t) = A x0 + B v0` and
    /// `x'(t) = C x0 + A v0`.
    pub fn coefficients(&self, t: f64) -> (f64, f64, f64) {
        let tau = t / self.k;
        // One exponential for both (the sampling hot path); the absolute error stays ~1e-16.
        let e = tau.exp();
        let ei = 1.0 / e;
        let (s, c) = (0.5 * (e - ei), 0.5 * (e + ei));
        (c, self.k * s, s / self.k)
    }

    /// Position and velocity after `t` from `(x0, v0)` relative to the support point, eqs. (2)
    /// and (3).
    pub fn propagate(&self, x0: f64, v0: f64, t: f64) -> (f64, f64) {
        let (a, b, c) = self.coefficients(t);
        (a * x0 + b * v0, c * x0 + a * v0)
    }

    /// Orbital energy per unit mass, eq. (4) with its missing `1/2` restored:
    /// `E = x'^2 / 2 - x^2 / (2 k^2)`, constant along a motion about a fixed support point.
    /// Multiplying `x'' = x / k^2` by `x'` and integrating gives it.
    pub fn orbital_energy(&self, x: f64, v: f64) -> f64 {
        0.5 * (v * v - x * x / (self.k * self.k))
    }

    /// Time to go from `(x0, v0)` to `(x1, v1)` on the same orbit about a fixed support point,
    /// `t = k ln(xi1 / xi0)` (or `k ln(eta0 / eta1)`, whichever is better conditioned).
    ///
    /// `None` if the two states cannot be on one motion (a component changes sign) or both
    /// components vanish. The result may be negative: `(x1, v1)` then lies in the past.
    pub fn time_between(&self, x0: f64, v0: f64, x1: f64, v1: f64) -> Option<f64> {
        let k = self.k;
        let (xi0, xi1) = (x0 + k * v0, x1 + k * v1);
        let (eta0, eta1) = (x0 - k * v0, x1 - k * v1);
        let xi_size = xi0.abs().min(xi1.abs());
        let eta_size = eta0.abs().min(eta1.abs());
        let scale = x0.abs().max(x1.abs()).max(k * v0.abs()).max(k * v1.abs());
        let tiny = 1e-12 * scale;
        // The other component must not change sign either, unless it is round-off.
        let (ratio, other_ok) = if xi_size >= eta_size {
            (xi1 / xi0, eta_size <= tiny || eta0 * eta1 > 0.0)
        } else {
            (eta0 / eta1, xi_size <= tiny || xi0 * xi1 > 0.0)
        };
        if ratio > 0.0 && ratio.is_finite() && other_ok && xi_size.max(eta_size) > 0.0 {
            Some(k * ratio.ln())
        } else {
            None
        }
    }

    /// Position and velocity in the world after `t` from world state `(x0, v0)` with the ZMP at
    /// world position `p`.
    pub fn propagate_about(&self, p: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
        let (x, v) = self.propagate(x0 - p, v0, t);
        (x + p, v)
    }

    /// World position, velocity and acceleration after `t` from `(x0, v0)`, ZMP at `p`.
    pub fn sample_about(&self, p: f64, x0: f64, v0: f64, t: f64) -> (f64, f64, f64) {
        let (x, v) = self.propagate(x0 - p, v0, t);
        (x + p, v, x / (self.k * self.k))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RK4 of `x'' = (x - p) / k^2` at step `h`.
    fn rk4(k: f64, p: f64, mut x: f64, mut v: f64, t: f64, h: f64) -> (f64, f64) {
        let n = (t / h).round() as usize;
        let h = t / n as f64;
        let f = |x: f64, v: f64| (v, (x - p) / (k * k));
        for _ in 0..n {
            let (a1, b1) = f(x, v);
            let (a2, b2) = f(x + 0.5 * h * a1, v + 0.5 * h * b1);
            let (a3, b3) = f(x + 0.5 * h * a2, v + 0.5 * h * b2);
            let (a4, b4) = f(x + h * a3, v + h * b3);
            x += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
            v += h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
        }
        (x, v)
    }

    #[test]
    fn closed_form_matches_rk4() {
        let lipm = Lipm::new(0.8, 9.81);
        let k = lipm.time_constant();
        for &(p, x0, v0, t) in &[
            (0.0, 0.0, 0.082, 0.6),
            (0.1, -0.05, 0.3, 1.1),
            (-0.02, 0.01, -0.2, 0.9),
            (0.095, 0.0, 0.3, 1.2),
        ] {
            let (x, v) = lipm.propagate_about(p, x0, v0, t);
            let (xr, vr) = rk4(k, p, x0, v0, t, 1e-4);
            assert!(
                (x - xr).abs() < 1e-9 && (v - vr).abs() < 1e-9,
                "{x} {xr} {v} {vr}"
            );
        }
    }

    #[test]
    fn energy_is_conserved_and_times_invert_propagation() {
        let lipm = Lipm::new(0.8, 9.81);
        for &(x0, v0, t) in &[(0.0, 0.082, 0.5), (-0.1, 0.5, 0.7), (0.05, 0.0, 0.4)] {
            let (x1, v1) = lipm.propagate(x0, v0, t);
            let de = lipm.orbital_energy(x1, v1) - lipm.orbital_energy(x0, v0);
            assert!(de.abs() < 1e-12);
            let back = lipm.time_between(x0, v0, x1, v1).expect("same orbit");
            assert!((back - t).abs() < 1e-10, "{back} vs {t}");
        }
        // Mirror state on the other branch is not on the same motion forward in time.
        assert!(lipm.time_between(-0.1, 0.1, 0.1, -0.5).is_none());
    }
}
