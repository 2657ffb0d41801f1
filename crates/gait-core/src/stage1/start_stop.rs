//! Starting from standing and stopping (paper 3.3).
//!
//! Both use the fact that a virtual ankle torque `tau` is a moved ZMP: eq. (11)
//! `x'' = (g/z) x + tau/(m z)` equals `x'' = (g/z)(x - p)` with `p = -tau/(m g)`. The ZMP is
//! kept piecewise constant at points of the support polygon; the low-pass filter of
//! [`super::references`] smooths the reference afterwards.
//!
//! # Sagittal
//! While standing the ZMP is under the CoM. At the first exchange instant the ZMP of the first
//! support foot moves by `b` backwards (against the direction of travel) inside its sole, so the
//! CoM, at rest `b` ahead of it, starts to fall forward: relative to the shifted support point
//! this is a turn-around apex at `b`, and [`super::sagittal::transition`] takes it to the first
//! apex. `b` is chosen so that this first single support lasts as long as the symmetric limit
//! cycle of the first step ([`start_shift`], closed form). The stop is the time reverse: the
//! capture step's ZMP sits `b` ahead of its sole centre and the CoM comes to rest exactly over
//! the sole centre, when the ZMP returns under it.
//!
//! # Coronal
//! The CoM must cross the walking line at the first exchange with the limit-cycle velocity
//! towards the first support foot (the return time to the line is the first single support
//! time). From rest this takes two ZMP phases (paper 3.3 B, a swing towards the first swing
//! foot first): the ZMP on the support foot centre pushes the CoM towards the swing foot, then
//! the ZMP on the swing foot centre brings it back. [`two_pivot_to_rest`] solves the durations
//! in closed form for the time-reversed problem; the stop uses it directly.

use super::lipm::Lipm;

/// Sagittal ZMP shift `b > 0` of the start (or stop) such that the single support from rest
/// (turn-around `b` from the shifted support point) to the exchange lasts `t_target`, the next
/// apex having orbital energy `e1` and lying `l_eff` (> 0, along the direction of travel) ahead
/// of the foot.
///
/// With `L = l_eff + b` the exchange is at `X = (2 k^2 E1 + b^2 + L^2) / (2L)` from the shifted
/// point and `cosh(T/k) = X / b`, which is the quadratic
/// `2(c - 1) b^2 + 2 l_eff (c - 1) b - (2 k^2 E1 + l_eff^2) = 0` with `c = cosh(T/k)`.
/// Returns `None` when it has no positive root.
pub fn start_shift(lipm: &Lipm, l_eff: f64, e1: f64, t_target: f64) -> Option<f64> {
    let k = lipm.time_constant();
    let cm1 = (t_target / k).cosh() - 1.0;
    let qa = 2.0 * cm1;
    let qb = 2.0 * l_eff * cm1;
    let qc = -(2.0 * k * k * e1 + l_eff * l_eff);
    let disc = qb * qb - 4.0 * qa * qc;
    if !(qa > 0.0 && disc >= 0.0 && qc < 0.0) {
        return None;
    }
    // The positive root, written to avoid cancellation: b = 2 qc / (-qb - sqrt(disc)).
    let b = 2.0 * qc / (-qb - disc.sqrt());
    (b > 0.0 && b.is_finite()).then_some(b)
}

/// Durations `(ta, tb)` of two constant-ZMP phases, ZMP at `pa` for `ta` then at `pb` for `tb`,
/// that bring the CoM from `(y0, v0)` to rest at the origin (all positions relative to the rest
/// point). `None` if there is no solution with non-negative durations.
///
/// With `xi = y + k y'`, `eta = y - k y'` and a constant ZMP `p`, `xi - p` grows as `e^(t/k)`
/// and `eta - p` decays as `e^(-t/k)`. Ending at rest after phase B requires
/// `(xi_A - pb)(eta_A - pb) = pb^2`; substituting phase A gives a quadratic in `u = e^(ta/k)`:
/// `d alpha u^2 + (d^2 + alpha beta - pb^2) u + d beta = 0` with `d = pa - pb`,
/// `alpha = xi0 - pa`, `beta = eta0 - pa`; then `e^(tb/k) = pb / (pb - xi_A)`.
pub fn two_pivot_to_rest(lipm: &Lipm, y0: f64, v0: f64, pa: f64, pb: f64) -> Option<(f64, f64)> {
    let k = lipm.time_constant();
    let (xi0, eta0) = (y0 + k * v0, y0 - k * v0);
    let d = pa - pb;
    let (alpha, beta) = (xi0 - pa, eta0 - pa);
    let qa = d * alpha;
    let qb = d * d + alpha * beta - pb * pb;
    let qc = d * beta;
    let mut roots = [f64::NAN; 2];
    if qa.abs() <= 1e-300 {
        if qb != 0.0 {
            roots[0] = -qc / qb;
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return None;
        }
        let q = -0.5 * (qb + qb.signum() * disc.sqrt());
        roots = [q / qa, if q != 0.0 { qc / q } else { f64::NAN }];
        if roots[1] < roots[0] {
            roots.swap(0, 1);
        }
    }
    let scale = pa.abs().max(pb.abs()).max(xi0.abs()).max(eta0.abs());
    for u in roots {
        if !(u >= 1.0 - 1e-12 && u.is_finite()) {
            continue;
        }
        let u = u.max(1.0);
        let xi_a = pa + alpha * u;
        let eta_a = pa + beta / u;
        let w = pb / (pb - xi_a);
        if !(w >= 1.0 - 1e-12 && w.is_finite()) {
            continue;
        }
        let w = w.max(1.0);
        // The quadratic guarantees the product; check the branch of eta.
        if (eta_a - pb * (1.0 - w)).abs() > 1e-9 * scale.max(1e-3) * w {
            continue;
        }
        return Some((k * u.ln(), k * w.ln()));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_shift_gives_the_target_time() {
        let lipm = Lipm::new(0.8, 9.81);
        let k = lipm.time_constant();
        let (l_eff, v) = (0.15, 0.082);
        let t = 1.07;
        let e1 = 0.5 * v * v;
        let b = start_shift(&lipm, l_eff, e1, t).expect("root");
        let l = l_eff + b;
        let x = (2.0 * k * k * e1 + b * b + l * l) / (2.0 * l);
        assert!((k * (x / b).acosh() - t).abs() < 1e-9);
    }

    #[test]
    fn two_pivots_bring_the_state_to_rest() {
        let lipm = Lipm::new(0.8, 9.81);
        for &(y0, v0, pa, pb) in &[
            (0.0, -0.3, -0.095, 0.095),
            (0.0, 0.25, 0.095, -0.095),
            (0.01, -0.28, -0.1, 0.09),
        ] {
            let (ta, tb) = two_pivot_to_rest(&lipm, y0, v0, pa, pb).expect("solution");
            let (y1, v1) = lipm.propagate_about(pa, y0, v0, ta);
            let (y2, v2) = lipm.propagate_about(pb, y1, v1, tb);
            assert!(y2.abs() < 1e-10 && v2.abs() < 1e-10, "{y2} {v2}");
        }
    }
}
