//! The per-sample preview controller of one axis.

use super::{PreviewError, PreviewGains, PreviewSum};
use crate::SizeError;
use nalgebra::Vector3;

/// One sample of a cart-table trajectory, as recorded by [`PreviewState::step`] and
/// [`super::preview_track_into`]: the state at sample `k` and what the controller did there.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CartState {
    /// `x(k) = [c, c', c'']` (m, m/s, m/s^2).
    pub x: Vector3<f64>,
    /// Cart-table ZMP `C x(k)` (m).
    pub zmp: f64,
    /// Servo error `e(k)` used at this sample (m), Kajita's sign: output minus reference.
    pub error: f64,
    /// Preview term `sum_j G_p(j) p_ref(k + j)` of the law (m/s^3).
    pub preview: f64,
    /// Jerk `u(k)` applied from sample `k` to `k + 1` (m/s^3).
    pub jerk: f64,
}

/// The state of the preview controller on one axis: the cart-table state and the integral
/// of the servo error.
///
/// `Default` is at rest at the origin with a zero integral, the right start for a waist
/// correction (paper eq. 14) and for a reference that starts at 0. For a reference that
/// starts elsewhere use [`PreviewState::at_rest`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PreviewState {
    /// `x(k) = [c, c', c'']` (m, m/s, m/s^2).
    pub x: Vector3<f64>,
    /// `sum_{i < k} e(i)` (m), the errors of the samples already stepped.
    pub error_sum: f64,
}

/// The preview window `p_ref(k+1..)` of sample `k` of a whole `reference`: the samples
/// after `k`, or at the last sample the last value (held beyond the end). Empty only if
/// `reference` is.
#[inline]
pub fn preview_window(reference: &[f64], k: usize) -> &[f64] {
    let start = (k + 1).min(reference.len().saturating_sub(1));
    reference.get(start..).unwrap_or(&[])
}

impl PreviewState {
    /// A state with CoM state `x` and error integral `error_sum`.
    pub fn new(x: Vector3<f64>, error_sum: f64) -> Self {
        Self { x, error_sum }
    }

    /// At rest at `position` (m) with the integral that makes the law apply zero jerk while
    /// the reference stays at `position`: `G_i S + (G_x[0] + sum_j G_p(j)) position = 0`,
    /// the sum of the preview gains taken as `sum` evaluates it.
    ///
    /// Kajita's law is the summed form of the optimal increment law; summing drops the
    /// terms `G_x x(-1) + sum_j G_p(j) p_ref(j-1)`, which vanish for a start at the origin.
    /// This initial integral puts them back, so that the controller starts exactly as the
    /// increment law would from rest. For the infinite-horizon sum
    /// ([`super::PreviewSum::Recursive`]) `G_x[0] + sum_j G_p(j) = 0` (to round-off) and the
    /// integral is ~0; for the window of `N_L` samples the bracket is the truncated tail of
    /// the gains, [`PreviewGains::tail_abs_sum`].
    pub fn at_rest(gains: &PreviewGains, position: f64, sum: PreviewSum) -> Self {
        let g_p_sum = match sum {
            PreviewSum::Windowed | PreviewSum::WindowedRecursive => gains.g_p_sum(),
            PreviewSum::Recursive => gains.g_p_sum_infinite(),
        };
        let offset = (gains.g_x()[0] + g_p_sum) * position;
        Self {
            x: Vector3::new(position, 0.0, 0.0),
            error_sum: -offset / gains.g_i(),
        }
    }

    /// Cart-table ZMP `C x` of the current state (m).
    #[inline]
    pub fn zmp(&self, gains: &PreviewGains) -> f64 {
        gains.model().zmp(&self.x)
    }

    /// One sample of the preview servo (Kajita 2003, eq. (10); paper eqs. 13 and 14):
    ///
    /// `u(k) = -G_i (error_sum + e(k)) - G_x x(k) - sum_{j=1}^{N_L} G_p(j) p_ref(k+j)`
    ///
    /// then `x(k+1) = A x(k) + B u(k)`. `preview_window[j-1]` is `p_ref(k+j)`; a window
    /// shorter than `N_L` is held at its last value, entries beyond `N_L` are ignored
    /// ([`preview_window`] cuts it out of a whole reference). `error_now` is
    /// `e(k) = p(k) - p_ref(k)`, **output minus reference**, with `p(k)` from whatever model
    /// is in the loop (multibody ZMP in stage 2) at the current state [`Self::x`].
    ///
    /// Returns sample `k` (the state before the update). Allocation-free.
    ///
    /// # Errors
    /// [`PreviewError::Size`] if `preview_window` is empty.
    #[inline]
    pub fn step(
        &mut self,
        gains: &PreviewGains,
        preview_window: &[f64],
        error_now: f64,
    ) -> Result<CartState, PreviewError> {
        if preview_window.is_empty() {
            return Err(SizeError {
                name: "preview_window",
                expected: gains.n_preview(),
                got: 0,
            }
            .into());
        }
        let preview = gains.windowed_sum(preview_window, 0.0);
        Ok(self.step_feedforward(gains, preview, error_now))
    }

    /// [`Self::step`] with the error formed here: `e(k) = zmp_now - reference_now`, where
    /// `zmp_now` is the ZMP of the model in the loop at [`Self::x`] and `reference_now` is
    /// `p_ref(k)`.
    ///
    /// # Errors
    /// As [`Self::step`].
    #[inline]
    pub fn step_measured(
        &mut self,
        gains: &PreviewGains,
        preview_window: &[f64],
        reference_now: f64,
        zmp_now: f64,
    ) -> Result<CartState, PreviewError> {
        self.step(gains, preview_window, zmp_now - reference_now)
    }

    /// The plain controller of Kajita 2003: [`Self::step`] with the error from the
    /// cart-table output, `e(k) = C x(k) - reference_now`.
    ///
    /// # Errors
    /// As [`Self::step`].
    #[inline]
    pub fn step_cart_table(
        &mut self,
        gains: &PreviewGains,
        preview_window: &[f64],
        reference_now: f64,
    ) -> Result<CartState, PreviewError> {
        let e = self.zmp(gains) - reference_now;
        self.step(gains, preview_window, e)
    }

    /// One step of the plain preview servo tracking `target` at this sample (Kajita 2003:
    /// the error from the cart-table output) with the preview term `preview`.
    #[inline]
    pub fn step_tracking(&mut self, gains: &PreviewGains, preview: f64, target: f64) -> CartState {
        let e = gains.model().zmp(&self.x) - target;
        self.step_feedforward(gains, preview, e)
    }

    /// [`Self::step`] with the preview term `sum_j G_p(j) p_ref(k+j)` already computed
    /// (by [`super::preview_feedforward_into`], windowed or recursive).
    #[inline]
    pub fn step_feedforward(
        &mut self,
        gains: &PreviewGains,
        preview: f64,
        error_now: f64,
    ) -> CartState {
        let x = self.x;
        self.error_sum += error_now;
        let jerk = -gains.g_i() * self.error_sum - gains.g_x().dot(&x.transpose()) - preview;
        let model = gains.model();
        self.x = model.advance(&x, jerk);
        CartState {
            x,
            zmp: model.zmp(&x),
            error: error_now,
            preview,
            jerk,
        }
    }
}
