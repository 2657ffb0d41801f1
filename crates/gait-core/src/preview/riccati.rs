//! The discrete algebraic Riccati equation (DARE) of the augmented preview system, solved by
//! the structured doubling algorithm (SDA).
//!
//! The DARE is `P = A^T P A - A^T P B (R + B^T P B)^{-1} B^T P A + Q` (the convention of
//! `scipy.linalg.solve_discrete_are`). With `G = B R^{-1} B^T` it reads
//! `P = A^T P (I + G P)^{-1} A + Q`, and the SDA (Chu, Fan, Lin, Wang, "Structure-preserving
//! algorithms for periodic discrete-time algebraic Riccati equations", 2004; the doubling
//! of Anderson 1978) iterates, from `A_0 = A`, `G_0 = G`, `H_0 = Q`,
//!
//! ```text
//! W_k     = I + G_k H_k
//! A_{k+1} = A_k W_k^{-1} A_k
//! G_{k+1} = G_k + A_k W_k^{-1} G_k A_k^T
//! H_{k+1} = H_k + A_k^T H_k W_k^{-1} A_k
//! ```
//!
//! `H_k` is the solution of the Riccati difference equation after `2^k` steps, so it
//! converges quadratically to the stabilising `P` when the closed loop is stable. Up to
//! three Newton steps then polish the result (they matter only for extreme `Q / R`).
//! Everything is fixed-size ([`Matrix4`], and a 16x16 for the Newton step's Stein
//! equation); nothing allocates.

use super::PreviewError;
use nalgebra::{Matrix4, SMatrix, SVector, Vector4};
use std::cmp::Ordering;

/// Iteration cap of the doubling algorithm. Each iteration doubles the horizon of the
/// Riccati difference equation, so 64 iterations cover `2^64` samples.
pub const RICCATI_MAX_ITERATIONS: usize = 64;

/// The doubling stops when `||H_{k+1} - H_k||_F <= 1e-14 ||H_{k+1}||_F`.
const STEP_TOLERANCE: f64 = 1e-14;

/// Newton refinement steps after the doubling, at most.
const NEWTON_STEPS: usize = 3;

/// Largest relative residual ([`dare_residual`]) accepted from the solver: far above the
/// round-off a refined solution reaches and far below an error that would show in the gains
/// (the residuals measured are in `docs/method.md`, "Figures behind doc comments").
pub const RICCATI_RESIDUAL_BOUND: f64 = 1e-10;

/// The relative residual of `p` in the DARE of `(a, b, q, r)`:
/// `||A^T P A - A^T P B (R + B^T P B)^{-1} B^T P A + Q - P||_F / ||P||_F`
/// (Frobenius norms; `+inf` if `P = 0` while the residual is not zero, NaN if
/// `R + B^T P B = 0`).
pub fn dare_residual(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> f64 {
    let pa = p * a;
    let bpa = b.transpose() * pa; // 1x4
    let s = r + (b.transpose() * p * b)[(0, 0)];
    let rhs = a.transpose() * pa - bpa.transpose() * bpa / s + q;
    let res = (rhs - p).norm();
    let scale = p.norm();
    if res == 0.0 {
        0.0
    } else {
        res / scale
    }
}

/// One Newton step from `p`, or `None` if the Stein equation is singular.
fn newton_step(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> Option<Matrix4<f64>> {
    let pa = p * a;
    let bpa = b.transpose() * pa;
    let s = r + (b.transpose() * p * b)[(0, 0)];
    let k = bpa / s;
    let f = a.transpose() * pa - bpa.transpose() * bpa / s + q - p;
    let ac_t = (a - b * k).transpose();
    // vec(A_c^T X A_c) = (A_c^T kron A_c^T) vec(X), column-major vec.
    let mut m = SMatrix::<f64, 16, 16>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            let block = ac_t * ac_t[(i, j)];
            m.fixed_view_mut::<4, 4>(4 * i, 4 * j).copy_from(&block);
        }
    }
    m -= SMatrix::<f64, 16, 16>::identity();
    let rhs = SVector::<f64, 16>::from_column_slice((-f).as_slice());
    let x = m.lu().solve(&rhs)?;
    let x = Matrix4::from_column_slice(x.as_slice());
    let next = p + (x + x.transpose()) * 0.5;
    next.iter().all(|v| v.is_finite()).then_some(next)
}

/// The stabilising solution of the DARE and how it was obtained.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DareSolution {
    pub p: Matrix4<f64>,
    pub iterations: usize,
    pub residual: f64,
}

/// Solves the DARE of `(a, b, q, r)` (with `r > 0`, `q` symmetric positive semidefinite)
/// by the doubling algorithm above.
pub(crate) fn solve_dare(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
) -> Result<DareSolution, PreviewError> {
    let mut ak = *a;
    let mut gk = b * b.transpose() / r;
    let mut hk = *q;
    let identity = Matrix4::identity();
    let mut iterations = 0;
    let mut converged = false;
    while iterations < RICCATI_MAX_ITERATIONS {
        iterations += 1;
        let lu = (identity + gk * hk).lu();
        let (Some(w_inv_a), Some(w_inv_g)) = (lu.solve(&ak), lu.solve(&gk)) else {
            break;
        };
        let g_next = gk + ak * w_inv_g * ak.transpose();
        let h_next = hk + ak.transpose() * hk * w_inv_a;
        ak *= w_inv_a;
        gk = (g_next + g_next.transpose()) * 0.5;
        let h_next = (h_next + h_next.transpose()) * 0.5;
        let change = (h_next - hk).norm();
        hk = h_next;
        if !hk.iter().all(|v| v.is_finite()) {
            break;
        }
        if change <= STEP_TOLERANCE * hk.norm() {
            converged = true;
            break;
        }
    }
    let mut residual = dare_residual(a, b, q, r, &hk);
    // Newton refinement in defect-correction form (Kleinman/Hewer): with the closed loop
    // `A_c` of the current iterate and its residual `F`, solve the Stein equation
    // `A_c^T X A_c - X = -F` and take `P + X`. Kept only while the residual drops; the
    // doubling loses a few digits when `Q / R` is extreme (e.g. 1e10).
    for _ in 0..NEWTON_STEPS {
        let Some(candidate) = newton_step(a, b, q, r, &hk) else {
            break;
        };
        let candidate_residual = dare_residual(a, b, q, r, &candidate);
        if candidate_residual.partial_cmp(&residual) != Some(Ordering::Less) {
            break;
        }
        hk = candidate;
        residual = candidate_residual;
    }
    if !converged || residual.is_nan() || residual > RICCATI_RESIDUAL_BOUND {
        return Err(PreviewError::RiccatiNotConverged {
            iterations,
            residual,
        });
    }
    Ok(DareSolution {
        p: hk,
        iterations,
        residual,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scalar DARE with a known closed form: `a = 2, b = 1, q = 1, r = 1` gives
    /// `p = 4p/(1+p) + 1`, i.e. `p^2 - 4p - 1 = 0`, `p = 2 + sqrt(5)`. Embedded in 4x4 with
    /// three decoupled stable modes of solution `q/(1 - a^2)`.
    #[test]
    fn scalar_closed_form() {
        let a = Matrix4::from_diagonal(&Vector4::new(2.0, 0.5, 0.0, 0.0));
        let b = Vector4::new(1.0, 0.0, 0.0, 0.0);
        let q = Matrix4::from_diagonal(&Vector4::new(1.0, 1.0, 0.0, 0.0));
        let sol = solve_dare(&a, &b, &q, 1.0).expect("solvable");
        assert!((sol.p[(0, 0)] - (2.0 + 5f64.sqrt())).abs() < 1e-13);
        assert!((sol.p[(1, 1)] - 1.0 / (1.0 - 0.25)).abs() < 1e-13);
        assert!(sol.residual < 1e-14);
    }

    /// An unstabilisable pair (unstable mode not reached by b, weighted by q) has no
    /// stabilising solution: the solver must say so rather than return a number.
    #[test]
    fn unstabilisable_is_an_error() {
        let a = Matrix4::from_diagonal(&Vector4::new(1.5, 0.5, 0.0, 0.0));
        let b = Vector4::new(0.0, 1.0, 0.0, 0.0);
        let q = Matrix4::identity();
        assert!(matches!(
            solve_dare(&a, &b, &q, 1.0),
            Err(PreviewError::RiccatiNotConverged { .. })
        ));
    }
}
