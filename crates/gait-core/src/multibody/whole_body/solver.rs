//! The two linear solves of a leg per sample (joint rates, then accelerations): the leg
//! Jacobian factored once, by blocks where the hip axes meet, else by LU.

use super::super::ik::{LegChain, LegKinematics};
use crate::math::Vec3;
use nalgebra::{Matrix6, Vector6};

/// The LU factorisation with partial pivoting of a 6x6 leg Jacobian (nalgebra's fixed-size
/// `LU`, allocation-free), factored once for the two solves of a leg (rates, then
/// accelerations).
pub(super) struct Lu6(nalgebra::LU<f64, nalgebra::U6, nalgebra::U6>);

impl Lu6 {
    /// `None` when a pivot is below [`SINGULAR`] times the largest entry (a singular matrix),
    /// or not a number.
    #[inline]
    fn new(m: &Matrix6<f64>) -> Option<Self> {
        let tiny = SINGULAR * m.amax();
        let lu = m.lu();
        // The pivots are U's diagonal, which the packed factorisation holds on its diagonal.
        // NaN-safe: a NaN pivot (or a NaN entry, making `tiny` NaN) fails the comparison.
        if lu.u().diagonal().iter().all(|p| p.abs() > tiny) {
            Some(Lu6(lu))
        } else {
            None
        }
    }

    /// `x` with `M x = b`.
    #[inline]
    fn solve(&self, b: &Vector6<f64>) -> Vector6<f64> {
        // Non-singular by construction; a failure would give zeros, never a panic.
        self.0.solve(b).unwrap_or_else(Vector6::zeros)
    }
}

/// The leg Jacobian `J` (sole origin, base axes) factored for `J x = (lin, ang)`.
///
/// When the hip axes meet at a point `H`, the hip joints move no point of the sole body at `H`:
/// at `H` the Jacobian is block triangular, `[0 M; N K]` (columns hip, then knee and ankle),
/// and `J x = (lin, ang)` splits into `M x_kneeankle = lin + ang x (H - p_sole)` and
/// `N x_hip = ang - K x_kneeankle`, two 3x3 solves (by cross products). Otherwise an LU
/// of the whole 6x6.
pub(super) enum LegSolver {
    /// The two 3x3 blocks, inverted: rows of `M^-1` and `N^-1` (adjugate over determinant),
    /// the ankle-joint axes `K`, and `H - p_sole`.
    Split {
        m_inv: [Vec3; 3],
        n_inv: [Vec3; 3],
        k: [Vec3; 3],
        lever: Vec3,
    },
    Lu(Lu6),
}

/// A Jacobian (block) counts as singular when its determinant is below this fraction of the
/// product of its column lengths (for the knee block: a knee within about 1e-6 rad of
/// straight), where the joint rates would exceed the sole's speed by ~1e6 per metre of leg.
pub(super) const SINGULAR: f64 = 1e-6;

/// Rows of the inverse of the 3x3 matrix with columns `a, b, c`, or `None` when singular
/// (relative to the columns' lengths, [`SINGULAR`]).
#[inline]
fn inverse_rows(a: &Vec3, b: &Vec3, c: &Vec3) -> Option<[Vec3; 3]> {
    let (bc, ca, ab) = (b.cross(c), c.cross(a), a.cross(b));
    let det = a.dot(&bc);
    // |det| <= SINGULAR |a| |b| |c|, squared (no square roots).
    let scale2 = a.norm_squared() * b.norm_squared() * c.norm_squared();
    if !det.is_finite() || det * det <= SINGULAR * SINGULAR * scale2 {
        return None;
    }
    let inv = 1.0 / det;
    Some([bc * inv, ca * inv, ab * inv])
}

impl LegSolver {
    #[inline]
    pub(super) fn new(leg: &LegChain, kin: &LegKinematics) -> Option<LegSolver> {
        let Some(h) = leg.hip_point() else {
            return Lu6::new(&leg.jacobian_of(kin)).map(LegSolver::Lu);
        };
        let axis = |j: usize| kin.bodies[j].rotation * leg.axis(j);
        let column = |j: usize| axis(j).cross(&(h - kin.bodies[j].translation.vector));
        let m_inv = inverse_rows(&column(3), &column(4), &column(5))?;
        let n_inv = inverse_rows(&axis(0), &axis(1), &axis(2))?;
        Some(LegSolver::Split {
            m_inv,
            n_inv,
            k: [axis(3), axis(4), axis(5)],
            lever: h - kin.sole.translation.vector,
        })
    }

    /// `x` with `J x = (lin, ang)`.
    #[inline]
    pub(super) fn solve(&self, lin: &Vec3, ang: &Vec3) -> [f64; 6] {
        match self {
            LegSolver::Split {
                m_inv,
                n_inv,
                k,
                lever,
            } => {
                let at_hip = lin + ang.cross(lever);
                let (x3, x4, x5) = (
                    m_inv[0].dot(&at_hip),
                    m_inv[1].dot(&at_hip),
                    m_inv[2].dot(&at_hip),
                );
                let rest = ang - k[0] * x3 - k[1] * x4 - k[2] * x5;
                [
                    n_inv[0].dot(&rest),
                    n_inv[1].dot(&rest),
                    n_inv[2].dot(&rest),
                    x3,
                    x4,
                    x5,
                ]
            }
            LegSolver::Lu(lu) => lu.solve(&to_vector6(lin, ang)).into(),
        }
    }
}

pub(super) fn to_vector6(lin: &Vec3, ang: &Vec3) -> Vector6<f64> {
    Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The LU solves a well-conditioned system to round-off and refuses a singular one with
    /// the same rule as before (a pivot at most SINGULAR times the largest entry).
    #[test]
    fn lu_solves_and_refuses_singular_matrices() {
        let m = Matrix6::from_fn(|i, j| {
            let (i, j) = (i as f64, j as f64);
            if i == j {
                4.0 + i
            } else {
                ((i + 2.0) * (j + 1.0)).sin()
            }
        });
        let b = Vector6::new(1.0, -2.0, 0.5, 3.0, -1.5, 0.25);
        let x = Lu6::new(&m).expect("regular").solve(&b);
        // Residual of a unit-sized system: a few ulps times the condition number (~10).
        assert!((m * x - b).norm() < 1e-13, "{}", (m * x - b).norm());
        let mut singular = m;
        let row = singular.row(0).into_owned();
        singular.set_row(5, &(row * 2.0));
        assert!(Lu6::new(&singular).is_none());
        let mut nearly = Matrix6::identity();
        nearly[(5, 5)] = 0.5 * SINGULAR;
        assert!(Lu6::new(&nearly).is_none());
        nearly[(5, 5)] = 2.0 * SINGULAR;
        assert!(Lu6::new(&nearly).is_some());
        let mut nan = m;
        nan[(2, 3)] = f64::NAN;
        assert!(Lu6::new(&nan).is_none());
    }
}
