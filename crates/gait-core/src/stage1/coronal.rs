//! Coronal plane: lateral foot placement onto the limit cycle (paper 3.2 B, eqs. 8-10
//! re-derived).
//!
//! # Limit cycle (eq. 8)
//! The CoM leaves the exchange at `y0` relative to the new support foot and must be back at
//! `y0` after `T`: by symmetry its velocity vanishes at `T/2`, so from eq. (3)
//! `y0/k sinh(T/2k) + y0' cosh(T/2k) = 0`, i.e. `y0' = -(y0/k) tanh(T/(2k))` (the printed form
//! has the `k` on the wrong side).
//!
//! # Two-step placement (eqs. 9-10)
//! In world coordinates one single support of length `T` about the foot at `Y` maps the state
//! `(W, V)` at its start to `W' = A W + B V + (1 - A) Y`, `V' = C W + A V - C Y` with
//! `A = cosh(T/k)`, `B = k sinh(T/k)`, `C = sinh(T/k)/k` (eqs. 2-3). The state at the coming
//! exchange `(W1, V1)` no longer depends on where the next foot goes (only the relative position
//! does), so the next two placements `Y1`, `Y2` are two unknowns of two linear conditions on the
//! state after two steps: its velocity is the limit cycle's and its world position is the
//! target (or, for the last pair, its position relative to `Y2` is fixed). The determinant is
//! `C2 (A1 - 1) + C1 (A2 - 1) > 0` for the world target and `C1` for the relative one, so the
//! system is always solvable.

use super::lipm::Lipm;

/// Velocity at the exchange of the lateral limit cycle, eq. (8): the CoM is `half_width` from
/// the new support foot on the side `-side`, moving towards `side`:
/// `side * (half_width / k) tanh(T / (2k))`.
pub fn limit_cycle_velocity(lipm: &Lipm, side: f64, half_width: f64, t_ss: f64) -> f64 {
    let k = lipm.time_constant();
    side * half_width / k * (t_ss / (2.0 * k)).tanh()
}

/// What the CoM must satisfy at the exchange two steps ahead.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LateralTarget {
    /// World lateral position `y` (m) and velocity `velocity` (m/s).
    World {
        /// World `y` of the CoM.
        y: f64,
        /// Lateral CoM velocity.
        velocity: f64,
    },
    /// Position `offset` relative to the second placed foot and velocity `velocity`: used when
    /// the foot after it is constrained (the closing step beside it).
    RelativeToSecond {
        /// CoM minus second foot (m).
        offset: f64,
        /// Lateral CoM velocity.
        velocity: f64,
    },
}

/// World state after a single support of `t` about the foot at `y_foot`.
pub fn step_state(lipm: &Lipm, y_foot: f64, w: f64, v: f64, t: f64) -> (f64, f64) {
    lipm.propagate_about(y_foot, w, v, t)
}

/// The two lateral placements `(Y1, Y2)` (world) such that, starting from the world state
/// `(w1, v1)` at the exchange onto the first of them, after single supports of `t1` on `Y1` and
/// `t2` on `Y2` the CoM meets `target`. Eq. (10), re-derived (see the module docs).
pub fn place_two_steps(
    lipm: &Lipm,
    w1: f64,
    v1: f64,
    t1: f64,
    t2: f64,
    target: LateralTarget,
) -> (f64, f64) {
    let (a1, b1, c1) = lipm.coefficients(t1);
    let (a2, b2, c2) = lipm.coefficients(t2);
    // W2 = w2c + a Y1, V2 = v2c + b Y1.
    let (w2c, v2c) = (a1 * w1 + b1 * v1, c1 * w1 + a1 * v1);
    let (a, b) = (1.0 - a1, -c1);
    let (beta, gamma, vt) = match target {
        LateralTarget::World { y, velocity } => (0.0, y, velocity),
        LateralTarget::RelativeToSecond { offset, velocity } => (1.0, offset, velocity),
    };
    // Rows: W3 - beta Y2 = gamma, V3 = vt.
    let m11 = a2 * a + b2 * b;
    let m12 = 1.0 - a2 - beta;
    let m21 = c2 * a + a2 * b;
    let m22 = -c2;
    let r1 = gamma - a2 * w2c - b2 * v2c;
    let r2 = vt - c2 * w2c - a2 * v2c;
    let det = m11 * m22 - m12 * m21;
    ((r1 * m22 - m12 * r2) / det, (m11 * r2 - m21 * r1) / det)
}

/// The one placement `Y1` such that after a single support of `t1` on it, from `(w1, v1)`, the
/// CoM has lateral velocity `velocity`: used for the last free foot.
pub fn place_one_step(lipm: &Lipm, w1: f64, v1: f64, t1: f64, velocity: f64) -> f64 {
    let (a1, _, c1) = lipm.coefficients(t1);
    w1 - (velocity - a1 * v1) / c1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limit_cycle_returns_to_its_start() {
        let lipm = Lipm::new(0.8, 9.81);
        let (y0, t) = (-0.095, 1.07);
        let v0 = limit_cycle_velocity(&lipm, 1.0, 0.095, t);
        let (y, v) = lipm.propagate(y0, v0, t);
        assert!((y - y0).abs() < 1e-12 && (v + v0).abs() < 1e-12);
        let (_, vm) = lipm.propagate(y0, v0, t / 2.0);
        assert!(vm.abs() < 1e-12);
    }

    #[test]
    fn two_steps_hit_both_targets() {
        let lipm = Lipm::new(0.8, 9.81);
        let (w1, v1, t1, t2) = (0.03, 0.1, 0.9, 1.2);
        for target in [
            LateralTarget::World {
                y: 0.05,
                velocity: -0.3,
            },
            LateralTarget::RelativeToSecond {
                offset: 0.095,
                velocity: -0.3,
            },
        ] {
            let (y1, y2) = place_two_steps(&lipm, w1, v1, t1, t2, target);
            let (w2, v2) = step_state(&lipm, y1, w1, v1, t1);
            let (w3, v3) = step_state(&lipm, y2, w2, v2, t2);
            match target {
                LateralTarget::World { y, velocity } => {
                    assert!((w3 - y).abs() < 1e-9 && (v3 - velocity).abs() < 1e-9)
                }
                LateralTarget::RelativeToSecond { offset, velocity } => {
                    assert!(
                        (w3 - y2 - offset).abs() < 1e-9 && (v3 - velocity).abs() < 1e-9,
                        "{} {}",
                        w3 - y2 - offset,
                        v3 - velocity
                    )
                }
            }
        }
    }
}
