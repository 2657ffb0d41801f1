//! The dynamics filter's parameters and their admissible ranges.

use super::FilterError;
use crate::preview::{PreviewConfig, PreviewSum};

/// Parameters of the dynamics filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterConfig {
    /// Weight of the squared ZMP error (Kajita 2003), finite and `> 0` (without it the servo
    /// does not track the reference: the error integrator is not weighed and the Riccati
    /// equation has no stabilising solution). Default 1.
    pub qe: f64,
    /// Weight of the squared state increments, times the identity, finite and `>= 0`.
    /// Default 0.
    pub qx: f64,
    /// Weight of the squared jerk increment of pass 1, finite and `> 0`. Default 1e-6.
    pub r: f64,
    /// Weight of the squared jerk increment of the correction passes (eq. 14), finite and
    /// `> 0`. Default 1e-8. A correction's fixed point (the multibody ZMP on the reference)
    /// does not depend on it, only how much of the residual one pass removes: most of what
    /// pass 2 leaves is the swing leg's ZMP at lift-off and touchdown, a few samples wide,
    /// which a servo weighing the jerk as pass 1 does tracks to a tenth per pass
    /// (docs/method.md, "Correction weight").
    pub correction_r: f64,
    /// Preview horizon (s). Default 1.6.
    pub horizon: f64,
    /// Largest multibody ZMP error (m) at which the passes stop. Default 1e-3.
    pub tolerance: f64,
    /// Most filter passes (pass 0, the unfiltered pattern, not counted), at most
    /// [`FilterConfig::MAX_PASSES`]. Default 10; 0 stops after pass 0 (stage 1 only: the
    /// waist on the LIPM CoM, for comparison).
    pub max_passes: usize,
    /// How the preview sum is evaluated. Default [`PreviewSum::WindowedRecursive`] (Kajita's
    /// window of `horizon`, at a cost independent of the horizon).
    pub preview_sum: PreviewSum,
    /// Whether correction passes get the least-squares fix of their first samples
    /// ([`crate::regen::join`]): after a regenerated pattern's join and after the start of a
    /// walk from rest. Default true. Without it a regeneration with the old command
    /// reproduces the old pattern to round-off; with it, the join's ZMP transient is several
    /// times smaller, and the start's spike at sample 1 is spread over the fix's window
    /// (docs/method.md).
    pub join_fix: bool,
    /// Whether pass 0 (the unfiltered pattern: the waist on the LIPM CoM) is evaluated on the
    /// multibody model. Default true: its error is reported (`passes[0]`) and its ZMP gives
    /// pass 2 its measured response gain. False saves one whole-body evaluation per sample
    /// (for a real-time controller): `passes[0]` and the pass-0 ZMP are then NaN (not
    /// computed) and pass 2 divides by the measured [`super::ResponseModel`]'s gain instead.
    pub evaluate_unfiltered: bool,
    /// Spacing (s) of the multibody evaluations of every pass but the last
    /// (`max_passes`), between 0 and [`FilterConfig::MAX_INTERMEDIATE_SPACING`]. Default 0:
    /// every sample, as the paper. A spacing of `m` samples
    /// (`floor(intermediate_spacing / dt)`, at least 1) evaluates those passes on the
    /// multibody model at every `m`-th sample and the last (and at every sample over the
    /// first 0.4 s after a regeneration's join). In between, a pass's multibody ZMP is taken
    /// as the [`super::ResponseModel`]'s ZMP of its waist plus the discrepancy at its last
    /// evaluation (for pass 1's error integral, eq. 13), and the discrepancy is interpolated
    /// (cubic Hermite) for the ZMP that the next pass corrects. Holding pass 1's error itself
    /// instead puts a ripple of period `m` into its waist (the integral gain acts at once on
    /// the jerk). The last pass is evaluated at every sample, so the error reported for the
    /// pattern is exact; the thinned passes' statistics are over their evaluated samples and
    /// none of them ends the passes early: with a spacing the filter always runs
    /// `max_passes` (which must be at least 2). What a spacing costs in accuracy is measured in
    /// docs/method.md, what it saves in time in BENCHMARKS.md.
    pub intermediate_spacing: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        FilterConfig {
            qe: 1.0,
            qx: 0.0,
            r: 1e-6,
            correction_r: 1e-8,
            horizon: 1.6,
            tolerance: 1e-3,
            max_passes: 10,
            preview_sum: PreviewSum::WindowedRecursive,
            join_fix: true,
            evaluate_unfiltered: true,
            intermediate_spacing: 0.0,
        }
    }
}

fn bad(name: &'static str, value: f64, expected: &'static str) -> FilterError {
    FilterError::Parameter {
        name,
        value,
        expected,
    }
}

impl FilterConfig {
    /// Most filter passes. The filter converges in 2 to 5 passes where it converges at all
    /// (docs/method.md); 50 leaves room for experiments while bounding the buffers, which
    /// hold a multibody ZMP and two controller states per pass and sample.
    pub const MAX_PASSES: usize = 50;

    /// Largest [`FilterConfig::intermediate_spacing`] (s): beyond it the discrepancy
    /// between evaluations is no longer smooth over a step's double support (0.1 s).
    pub const MAX_INTERMEDIATE_SPACING: f64 = 0.1;

    /// Checks every parameter for sampling period `dt` (s, checked by the generator);
    /// returns the samples between the thinned passes' evaluations.
    pub fn validate(&self, dt: f64) -> Result<usize, FilterError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(bad("tolerance", self.tolerance, "a finite number > 0 (m)"));
        }
        if self.max_passes > Self::MAX_PASSES {
            return Err(bad(
                "max_passes",
                self.max_passes as f64,
                "between 0 (stage 1 only) and 50 filter passes",
            ));
        }
        if !(self.qe.is_finite() && self.qe > 0.0) {
            return Err(bad(
                "qe",
                self.qe,
                "a finite weight > 0 of the ZMP error (default 1): without it the servo does not track",
            ));
        }
        if !(self.r.is_finite() && self.r > 0.0) {
            return Err(bad(
                "r",
                self.r,
                "a finite weight > 0 of the jerk increment (default 1e-6)",
            ));
        }
        if !(self.correction_r.is_finite() && self.correction_r > 0.0) {
            return Err(bad(
                "correction_r",
                self.correction_r,
                "a finite weight > 0 of the correction passes' jerk increment (default 1e-8)",
            ));
        }
        if !(self.qx.is_finite() && self.qx >= 0.0) {
            return Err(bad(
                "qx",
                self.qx,
                "a finite weight >= 0 of the state increments (default 0)",
            ));
        }
        // The correction passes' Riccati equation sees the weights through these ratios
        // (pass 1's are checked by its preview gains, naming `r`).
        let (low, high) = PreviewConfig::WEIGHT_RATIO;
        let ratio = self.qe / self.correction_r;
        if !(low..=high).contains(&ratio) {
            return Err(bad(
                "qe / correction_r",
                ratio,
                "between 1e-12 and 1e12 (the weights' range over which the Riccati solver is tested)",
            ));
        }
        let ratio = self.qx / self.correction_r;
        if ratio > high {
            return Err(bad(
                "qx / correction_r",
                ratio,
                "at most 1e12 (the weights' range over which the Riccati solver is tested)",
            ));
        }
        if !(self.intermediate_spacing.is_finite()
            && (0.0..=Self::MAX_INTERMEDIATE_SPACING).contains(&self.intermediate_spacing))
        {
            return Err(bad(
                "intermediate_spacing",
                self.intermediate_spacing,
                "between 0 (every sample) and 0.1 s",
            ));
        }
        // Samples between pass 1's evaluations (dt is checked by the preview gains).
        let stride = if dt > 0.0 {
            ((self.intermediate_spacing / dt + 1e-9).floor() as usize).max(1)
        } else {
            1
        };
        if stride > 1 && self.max_passes < 2 {
            return Err(bad(
                "intermediate_spacing",
                self.intermediate_spacing,
                "0 when max_passes < 2: only a pass that is not the last is thinned",
            ));
        }
        Ok(stride)
    }

    /// The preview controller's parameters of pass 1 for sampling period `dt` (s) and LIPM
    /// height `com_height` (m); the correction passes use them with
    /// [`FilterConfig::correction_r`] and the response model's height.
    pub fn preview(&self, dt: f64, com_height: f64) -> PreviewConfig {
        PreviewConfig {
            dt,
            com_height,
            qe: self.qe,
            r: self.r,
            horizon: self.horizon,
            ..PreviewConfig::default()
        }
        .with_qx_scalar(self.qx)
    }
}

#[cfg(test)]
mod tests {
    use super::FilterConfig;

    /// The limit a message states is the constant the check uses.
    #[test]
    fn the_pass_limit_in_the_message_is_the_constant() {
        let too_many = FilterConfig {
            max_passes: FilterConfig::MAX_PASSES + 1,
            ..FilterConfig::default()
        };
        let msg = too_many.validate(0.01).unwrap_err().to_string();
        assert!(
            msg.contains(&format!("and {} filter passes", FilterConfig::MAX_PASSES)),
            "{msg}"
        );
        let most = FilterConfig {
            max_passes: FilterConfig::MAX_PASSES,
            ..FilterConfig::default()
        };
        assert!(most.validate(0.01).is_ok());
    }
}
