//! The cart-table model, discretised exactly for a jerk held over one sample.

use nalgebra::{Matrix3, RowVector3, Vector3};

/// One horizontal axis of the cart-table model (Kajita 2003, eqs. (5)-(6)).
///
/// `x(k+1) = A x(k) + B u(k)`, `p(k) = C x(k)` with `x = [c, c', c'']`, `u` the jerk held
/// constant over `dt` (so the discretisation is exact), and `p` the ZMP.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartTable {
    /// `A = [[1, dt, dt^2/2], [0, 1, dt], [0, 0, 1]]`.
    pub a: Matrix3<f64>,
    /// `B = [dt^3/6, dt^2/2, dt]^T`.
    pub b: Vector3<f64>,
    /// `C = [1, 0, -z/g]`.
    pub c: RowVector3<f64>,
}

impl CartTable {
    /// The model for sample time `dt` (s), CoM height `com_height` (m) and `gravity` (m/s^2).
    /// The arguments are not validated here; [`super::PreviewConfig::validate`] does that.
    pub fn new(dt: f64, com_height: f64, gravity: f64) -> Self {
        let dt2 = dt * dt;
        Self {
            a: Matrix3::new(1.0, dt, 0.5 * dt2, 0.0, 1.0, dt, 0.0, 0.0, 1.0),
            b: Vector3::new(dt2 * dt / 6.0, 0.5 * dt2, dt),
            c: RowVector3::new(1.0, 0.0, -com_height / gravity),
        }
    }

    /// The ZMP `C x` of state `x`.
    #[inline]
    pub fn zmp(&self, x: &Vector3<f64>) -> f64 {
        self.c.dot(&x.transpose())
    }

    /// The next state `A x + B u`.
    #[inline]
    pub fn advance(&self, x: &Vector3<f64>, u: f64) -> Vector3<f64> {
        self.a * x + self.b * u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The discretisation is exact: a constant jerk integrates to the cubic polynomial.
    #[test]
    fn exact_for_constant_jerk() {
        let dt = 0.01;
        let m = CartTable::new(dt, 0.8, 9.81);
        let (c0, v0, a0, u) = (0.1, -0.2, 0.3, 1.7);
        let mut x = Vector3::new(c0, v0, a0);
        for _ in 0..100 {
            x = m.advance(&x, u);
        }
        let t: f64 = 1.0;
        let c = c0 + v0 * t + a0 * t * t / 2.0 + u * t * t * t / 6.0;
        let v = v0 + a0 * t + u * t * t / 2.0;
        let a = a0 + u * t;
        assert!((x[0] - c).abs() < 1e-12, "{} vs {}", x[0], c);
        assert!((x[1] - v).abs() < 1e-12);
        assert!((x[2] - a).abs() < 1e-12);
        assert!((m.zmp(&x) - (x[0] - 0.8 / 9.81 * x[2])).abs() < 1e-15);
    }
}
