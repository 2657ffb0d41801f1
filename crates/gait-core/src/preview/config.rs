//! Parameters of the preview controller.

use super::PreviewError;
use crate::math::GRAVITY;
use nalgebra::Matrix3;

/// Parameters of the preview controller (Kajita 2003, eq. (9)).
///
/// The performance index is `J = sum_k Qe e(k)^2 + Δx(k)^T Qx Δx(k) + R Δu(k)^2`, with `e`
/// the ZMP servo error and `Δ` the increment from one sample to the next. The defaults are
/// Kajita's: `Qe = 1`, `Qx = 0`, `R = 1e-6`, a 1.6 s preview.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreviewConfig {
    /// Sample time (s), `> 0`. Default 0.005.
    pub dt: f64,
    /// Height of the CoM above the ground (m), `> 0`. Default 0.8.
    pub com_height: f64,
    /// Gravity (m/s^2), `> 0`. Default [`GRAVITY`].
    pub gravity: f64,
    /// Weight of the squared ZMP error, `> 0` (with 0 the error integrator is not weighed
    /// and the Riccati equation has no stabilising solution). Default 1.
    pub qe: f64,
    /// Weight of the state increments `Δx = [Δc, Δc', Δc'']`, symmetric positive
    /// semidefinite. Default 0.
    pub qx: Matrix3<f64>,
    /// Weight of the squared jerk increment, `> 0`. Default 1e-6.
    pub r: f64,
    /// Preview horizon (s); the number of preview samples is `N_L = round(horizon / dt)`,
    /// which must be at least 1 (and at most [`PreviewConfig::MAX_PREVIEW_SAMPLES`]).
    /// Default 1.6.
    pub horizon: f64,
}

impl Default for PreviewConfig {
    fn default() -> Self {
        Self {
            dt: 0.005,
            com_height: 0.8,
            gravity: GRAVITY,
            qe: 1.0,
            qx: Matrix3::zeros(),
            r: 1e-6,
            horizon: 1.6,
        }
    }
}

fn bad(name: &'static str, value: f64, expected: &'static str) -> PreviewError {
    PreviewError::Parameter {
        name,
        value,
        expected,
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), PreviewError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(bad(name, value, "a finite number > 0"))
    }
}

impl PreviewConfig {
    /// Upper bound on the number of preview samples (guards against a huge allocation from a
    /// mistyped horizon). Its value is written out in [`PreviewConfig::validate`]'s message.
    pub const MAX_PREVIEW_SAMPLES: usize = 1_000_000;

    /// Admissible range of the weight ratios `qe / r` (and upper bound of `max |Qx| / r`): the
    /// Riccati equation depends on the weights only through these ratios, and
    /// `tests/preview_riccati.rs` checks the solver's residual and stability at both ends
    /// (beyond them, e.g. `qx = 1e300`, the doubling overflows). Written out in
    /// [`PreviewConfig::validate`]'s message.
    pub const WEIGHT_RATIO: (f64, f64) = (1e-12, 1e12);

    /// The default configuration with sample time `dt` (s) and CoM height `com_height` (m).
    pub fn new(dt: f64, com_height: f64) -> Self {
        Self {
            dt,
            com_height,
            ..Self::default()
        }
    }

    /// Sets `Qx = q I` (a scalar weight on every state increment).
    pub fn with_qx_scalar(mut self, q: f64) -> Self {
        self.qx = Matrix3::identity() * q;
        self
    }

    /// Checks every parameter; returns the number of preview samples `N_L`.
    pub fn validate(&self) -> Result<usize, PreviewError> {
        positive("dt", self.dt)?;
        positive("com_height", self.com_height)?;
        positive("gravity", self.gravity)?;
        positive("r", self.r)?;
        if !(self.qe.is_finite() && self.qe > 0.0) {
            return Err(bad(
                "qe",
                self.qe,
                "a finite weight > 0 of the ZMP error: with 0 nothing is tracked (no stabilising Riccati solution)",
            ));
        }
        validate_qx(&self.qx)?;
        let (low, high) = Self::WEIGHT_RATIO;
        let ratio = self.qe / self.r;
        if !(low..=high).contains(&ratio) {
            return Err(bad(
                "qe / r",
                ratio,
                "between 1e-12 and 1e12 (the weights' range over which the Riccati solver is tested)",
            ));
        }
        let ratio = self.qx.amax() / self.r;
        if ratio > high {
            return Err(bad(
                "qx / r",
                ratio,
                "at most 1e12 (largest |qx| entry over r; the weights' range over which the Riccati solver is tested)",
            ));
        }
        if !(self.horizon.is_finite() && self.horizon > 0.0) {
            return Err(bad(
                "horizon",
                self.horizon,
                "a finite number of seconds > 0",
            ));
        }
        let samples = (self.horizon / self.dt).round();
        if samples < 1.0 {
            return Err(bad(
                "horizon",
                self.horizon,
                "at least one preview sample: horizon >= dt / 2",
            ));
        }
        if samples > Self::MAX_PREVIEW_SAMPLES as f64 {
            return Err(bad(
                "horizon",
                self.horizon,
                "at most 1000000 preview samples (horizon / dt): lower the horizon or raise dt",
            ));
        }
        // `samples` is an integer in [1, MAX_PREVIEW_SAMPLES], so the cast is exact.
        Ok(samples as usize)
    }
}

/// `Qx` must be finite, symmetric and positive semidefinite.
fn validate_qx(qx: &Matrix3<f64>) -> Result<(), PreviewError> {
    if let Some(v) = qx.iter().find(|v| !v.is_finite()) {
        return Err(bad("qx", *v, "finite entries"));
    }
    let scale = qx.amax().max(f64::MIN_POSITIVE);
    let asym = (qx - qx.transpose()).amax();
    if asym > 1e-12 * scale {
        return Err(bad(
            "qx",
            asym,
            "a symmetric matrix (value: largest asymmetry)",
        ));
    }
    let sym = (qx + qx.transpose()) * 0.5;
    let min_eig = sym.symmetric_eigenvalues().min();
    if min_eig < -1e-12 * scale {
        return Err(bad(
            "qx",
            min_eig,
            "a positive semidefinite matrix (value: smallest eigenvalue)",
        ));
    }
    Ok(())
}
