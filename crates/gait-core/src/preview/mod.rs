//! Kajita's ZMP preview control (Kajita et al. 2003, ICRA, "Biped walking pattern
//! generation by using preview control of zero-moment point"), the engine of stage 2.
//!
//! # Model
//! One horizontal axis of the cart-table model ([`CartTable`]): state
//! `x = [c, c', c'']` (CoM position m, velocity m/s, acceleration m/s^2), input the jerk
//! `u` (m/s^3) held over one sample, output the ZMP `p = c - (z/g) c''` (Kajita 2003,
//! eqs. (5)-(6)).
//!
//! # Controller and sign convention
//! [`PreviewGains`] solves the Riccati equation of the augmented system of Katayama et al.
//! (Kajita 2003, eqs. (9)-(11)) once; [`PreviewState::step`] then applies, per sample `k`,
//!
//! ```text
//! u(k) = -G_i * sum_{i<=k} e(i) - G_x x(k) - sum_{j=1}^{N_L} G_p(j) p_ref(k+j)
//! ```
//!
//! with **Kajita's servo error `e(i) = p(i) - p_ref(i)`** (measured/model ZMP minus
//! reference, *not* reference minus measured). With this convention `G_i > 0`,
//! `G_p(1) = -G_i` and the preview gains are negative and decay to zero. A caller that has
//! `p_ref - p` must negate it. [`PreviewState::step_measured`] takes the two ZMPs instead of
//! their difference and cannot get the sign wrong.
//!
//! # Stage 2 of the paper
//! * First pass (paper eq. 13): the reference is the ZMP reference, and the error at sample
//!   `k` is `p_multibody(k) - p_ref(k)`, computed by the caller from the robot posed with
//!   the waist at [`PreviewState::x`] (the multibody model is in the loop). Use
//!   [`PreviewState::step`] or [`PreviewState::step_measured`] per sample, with
//!   [`preview_window`] to cut the window out of the whole reference.
//! * Later passes (paper eq. 14): the same machinery with other signals. The "reference" to
//!   preview is the ZMP shift still needed, `target = p_ref - p_achieved_prev`
//!   ([`zmp_shift_target_into`]), the state is the waist correction `Δx` (start from
//!   [`PreviewState::default`]), and the error is `shift_achieved(k) - target(k)`, where
//!   `shift_achieved = p_multibody(waist + Δx) - p_achieved_prev` with the multibody model in
//!   the loop, or `C Δx` off-line ([`preview_track_into`]). The paper writes the preview of
//!   eq. 14 on `e^prev`; with our sign convention that is `-target`, so previewing `target`
//!   with the minus sign of the law is the same thing.
//!
//! # Whole trajectories
//! [`preview_track_into`] runs the plain (cart-table output) controller over a known
//! reference. Its preview sum is either the FIR window of `N_L` samples
//! ([`PreviewSum::Windowed`], cost `O(N N_L)`) or a backward recursion over the whole
//! reference ([`PreviewSum::Recursive`], cost `O(N)` independent of the horizon) that computes
//! the *infinite*-horizon sum; the two differ by the tail of the gains beyond `N_L`, which
//! [`PreviewGains::tail_abs_sum`] bounds. [`PreviewSum::WindowedRecursive`] is the finite
//! window again, by a backward recursion: Kajita's sum to round-off at `O(N)`. [`preview_feedforward_into`] gives the preview
//! terms alone, for a per-sample loop with the multibody model in it.
//!
//! # Allocation
//! Only [`PreviewGains::new`] allocates (the preview gains). Stepping and the `_into`
//! functions allocate nothing (proven by `tests/alloc_preview.rs`).
//!
//! # Limitations
//! * One axis at a time: the sagittal and lateral axes share the gains and use one
//!   [`PreviewState`] each.
//! * Inputs on the hot path are not checked for NaN (sizes are); a NaN reference gives NaN
//!   output.
//! * Beyond the end of a reference the reference is held at its last value.
//! * The controller starts from the state it is given. If the reference (or, in a
//!   correction pass, the ZMP shift target) changes within the first preview window, the
//!   window sees that change at once and the start needs a violent transient (a ZMP dip of
//!   centimetres; `docs/method.md`, "Figures behind doc comments"). Start with at least one horizon of
//!   standing, or from the state of a previous pattern (regeneration, paper section 5.2).
//!   The recursive sum sees every future change, with weight `~exp(-sqrt(g/z) t)`.
//! * The windowed law is not invariant to a shift of the reference: `G_x[0] + sum G_p` is
//!   the truncated tail, not 0, so far from the origin the integral carries an offset
//!   (handled by [`PreviewState::at_rest`]; the recursive sum has no such offset).

mod config;
mod controller;
mod gains;
mod model;
mod riccati;
mod track;

pub use config::PreviewConfig;
pub use controller::{preview_window, CartState, PreviewState};
pub use gains::PreviewGains;
pub use model::CartTable;
pub use riccati::{dare_residual, RICCATI_MAX_ITERATIONS, RICCATI_RESIDUAL_BOUND};
pub(crate) use track::windowed_preview;
pub use track::{preview_feedforward_into, preview_track_into, zmp_shift_target_into, PreviewSum};

use crate::SizeError;
use thiserror::Error;

/// Invalid preview-control parameters, or a Riccati solution that could not be obtained.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum PreviewError {
    /// A parameter is out of its range.
    #[error("{name} = {value} is invalid: {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value (for a matrix, the offending entry or eigenvalue).
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// The doubling iteration for the Riccati equation did not reach its tolerance, or
    /// its result does not satisfy the equation to [`RICCATI_RESIDUAL_BOUND`].
    #[error(
        "Riccati equation not solved: relative residual {residual:e} after {iterations} iterations"
    )]
    RiccatiNotConverged {
        /// Doubling iterations performed.
        iterations: usize,
        /// Relative residual of the last iterate (see [`dare_residual`]).
        residual: f64,
    },
    /// The Riccati solution does not stabilise the closed loop (for example with
    /// `Qe = 0`, when nothing asks the ZMP to track the reference).
    #[error("closed loop is not stable: spectral radius {spectral_radius}")]
    NotStabilizing {
        /// Largest eigenvalue modulus of the closed-loop matrix (`>= 1`, or NaN if the
        /// eigenvalues could not be computed).
        spectral_radius: f64,
    },
    /// A buffer of the wrong length.
    #[error(transparent)]
    Size(#[from] SizeError),
}
