//! The generator's parameters, their limits and the errors that name them.

use thiserror::Error;

use crate::filter::FilterConfig;
use crate::math::GRAVITY;
use crate::stage1::SwingLimits;

/// Parameters of the generator (both stages). SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorConfig {
    /// Sampling period (s), between [`GeneratorConfig::MIN_DT`] and a tenth of the robot's
    /// pendulum time constant `sqrt(z / g)` ([`GeneratorConfig::max_dt`]). Default 0.01.
    pub dt: f64,
    /// Height of the swing foot at mid-swing (m). Default 0.05.
    pub swing_height: f64,
    /// Double-support time of each step (s). Default 0.1.
    pub double_support: f64,
    /// Width of the ZMP reference's low-pass filter (s), at most `double_support`.
    /// Default 0.1.
    pub zmp_filter_window: f64,
    /// Standing time before the first and after the last step (s). Default 1.6, the preview
    /// horizon: a filter pass starts at rest, and whatever of the walk lies within its horizon
    /// of sample 0 it would start to answer with a jerk at sample 0, which no later pass can
    /// undo (docs/method.md measures a shorter rest). A shorter rest is raised to the
    /// preview horizon ([`GeneratorConfig::planned_rest_time`]): the pattern
    /// then stands that long (the walk itself is unchanged).
    pub rest_time: f64,
    /// The dynamics filter.
    pub filter: FilterConfig,
    /// Longest pattern (s) the buffers are sized for: `max_duration / dt + 1` samples, at
    /// most [`GeneratorConfig::MAX_SAMPLES`]. Default 40.
    pub max_duration: f64,
    /// Most steps of a command (of the joined walk, for a regeneration), between 1 and
    /// [`GeneratorConfig::MAX_STEPS`]. Default 64.
    pub max_steps: usize,
    /// Whether a filter that misses its tolerance is an error
    /// ([`crate::filter::FilterError::NotConverged`]) rather than a pattern with
    /// `converged == false`.
    pub strict: bool,
    /// What a regenerated swing may ask of the swing foot
    /// ([`super::Generator::regenerate_into`]).
    pub swing_limits: SwingLimits,
}

impl Default for GeneratorConfig {
    fn default() -> Self {
        GeneratorConfig {
            dt: 0.01,
            swing_height: 0.05,
            double_support: 0.1,
            zmp_filter_window: 0.1,
            rest_time: 1.6,
            filter: FilterConfig::default(),
            max_duration: 40.0,
            max_steps: 64,
            strict: false,
            swing_limits: SwingLimits::default(),
        }
    }
}

impl GeneratorConfig {
    /// Most samples a pattern may have (`max_duration / dt + 1`), the one sample limit of the
    /// generator, the binding and the scenario files. The buffers are sized for it at
    /// construction, a few kB per sample (joint trajectories, and a ZMP and two controller
    /// states per filter pass): 100 000 samples (1000 s at 10 ms) stay below about 1 GB for a
    /// 40-joint robot with [`FilterConfig::MAX_PASSES`] passes, where more would let a typo
    /// exhaust the memory.
    pub const MAX_SAMPLES: usize = 100_000;

    /// Most steps of a command ([`GeneratorConfig::max_steps`]): the command's own limit,
    /// [`crate::command::MAX_STEPS`] (a step lasts at least a double support and a swing, so
    /// [`GeneratorConfig::MAX_SAMPLES`] hold fewer).
    pub const MAX_STEPS: usize = crate::command::MAX_STEPS;

    /// Shortest sampling period (s): the preview gains span the horizon in samples (16 000
    /// for the default 1.6 s), and the pattern's length is bounded by
    /// [`GeneratorConfig::MAX_SAMPLES`].
    pub const MIN_DT: f64 = 1e-4;

    /// Samples the pendulum's time constant `sqrt(z / g)` must span at least: the LIPM's
    /// motion (eq. 1 of the paper, `exp(t / T_c)`), and a preview servo that acts on it, are
    /// only resolved with several samples per time constant (the cart-table's discretisation
    /// is exact for a constant jerk, the walk's ZMP and swing are not).
    pub const SAMPLES_PER_TIME_CONSTANT: f64 = 10.0;

    /// The longest sampling period (s) for a robot whose LIPM height is `com_height` (m):
    /// `sqrt(com_height / g) / 10` ([`GeneratorConfig::SAMPLES_PER_TIME_CONSTANT`]), 0.029 s
    /// for a CoM at 0.8 m.
    pub fn max_dt(com_height: f64) -> f64 {
        (com_height / GRAVITY).sqrt() / Self::SAMPLES_PER_TIME_CONSTANT
    }

    /// The standing time stage 1 plans (s): `rest_time`, at least the preview horizon
    /// (`filter.horizon`; a negative or NaN `rest_time` is kept, for stage 1 to refuse), with
    /// or without filter passes, so that pass 0 is the same plan either way. A filter pass
    /// starts at rest and its preview must see the walk's start no sooner than a horizon
    /// later; with less, every pass is worse than the one before (docs/method.md).
    pub fn planned_rest_time(&self) -> f64 {
        if (0.0..self.filter.horizon).contains(&self.rest_time) {
            self.filter.horizon
        } else {
            self.rest_time
        }
    }

    /// Checks the generator's own parameters for a robot of LIPM height `com_height` (m)
    /// (the stages check theirs); returns the buffers' capacity in samples.
    pub fn validate(&self, com_height: f64) -> Result<usize, LimitError> {
        let max_dt = Self::max_dt(com_height);
        if !(self.dt.is_finite() && (Self::MIN_DT..=max_dt).contains(&self.dt)) {
            return Err(LimitError::SamplingPeriod {
                value: self.dt,
                min: Self::MIN_DT,
                max: max_dt,
                com_height,
            });
        }
        let max_duration = (Self::MAX_SAMPLES - 1) as f64 * self.dt;
        let samples = (self.max_duration / self.dt).ceil() + 1.0;
        if !(self.max_duration.is_finite()
            && self.max_duration > 0.0
            && samples <= Self::MAX_SAMPLES as f64)
        {
            return Err(LimitError::Range {
                name: "max_duration",
                value: self.max_duration,
                min: self.dt,
                max: max_duration,
                unit: "s",
                why: "the buffers hold at most 100000 samples (max_duration / dt); lower \
                      max_duration or raise dt",
            });
        }
        if !(1..=Self::MAX_STEPS).contains(&self.max_steps) {
            return Err(LimitError::Range {
                name: "max_steps",
                value: self.max_steps as f64,
                min: 1.0,
                max: Self::MAX_STEPS as f64,
                unit: "steps",
                why: "the buffers hold max_steps steps of a command",
            });
        }
        // `samples` is an integer in [2, MAX_SAMPLES], so the cast is exact.
        Ok(samples as usize)
    }
}

/// A parameter, a command or a walk outside what the generator admits, with the range in
/// numbers and what to change. `Copy`: raised on the hot path.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum LimitError {
    /// A parameter out of its range.
    #[error("{name} = {value} {unit} is out of range: expected {min} to {max} {unit} ({why})")]
    Range {
        /// The parameter (the user's keyword).
        name: &'static str,
        /// Its value.
        value: f64,
        /// Smallest admissible value.
        min: f64,
        /// Largest admissible value.
        max: f64,
        /// Unit.
        unit: &'static str,
        /// Why, and what to change.
        why: &'static str,
    },
    /// The sampling period `dt` out of its range, whose upper end depends on the robot's CoM
    /// height (so a robot option can put the default `dt` out of range).
    #[error(
        "dt = {value} s is out of range: expected {min} to {max} s, at most a tenth of the \
         pendulum's time constant sqrt(z/g) for the robot's com_height z = {com_height} m, so \
         that the walk is resolved: lower dt (or check com_height)"
    )]
    SamplingPeriod {
        /// The value of `dt` (s).
        value: f64,
        /// Smallest admissible value (s).
        min: f64,
        /// Largest admissible value (s) for this robot.
        max: f64,
        /// The robot's CoM height (m) that sets `max`.
        com_height: f64,
    },
    /// The walk is longer than the buffers (`max_duration`).
    #[error(
        "the walk lasts {duration} s ({samples} samples at dt = {dt} s), longer than \
         max_duration = {max_duration} s ({capacity} samples): raise max_duration to at least \
         {duration} s (at most 100000 samples), or shorten the command"
    )]
    Duration {
        /// Samples the walk needs.
        samples: usize,
        /// Samples the buffers hold.
        capacity: usize,
        /// Its duration (s).
        duration: f64,
        /// The sampling period (s).
        dt: f64,
        /// The configured `max_duration` (s).
        max_duration: f64,
    },
    /// The command has more steps than the buffers (`max_steps`).
    #[error(
        "the walk has {steps} steps (a regeneration counts the old walk's steps before the \
         connection), more than max_steps = {max_steps}: raise max_steps (1 to 10000) or \
         shorten the command"
    )]
    Steps {
        /// Steps of the walk.
        steps: usize,
        /// The configured `max_steps`.
        max_steps: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The limits the messages state are the constants the checks use.
    #[test]
    fn the_limits_in_the_messages_are_the_constants() {
        let c = GeneratorConfig {
            max_duration: 1e9,
            ..GeneratorConfig::default()
        };
        let msg = c.validate(0.8).unwrap_err().to_string();
        assert!(
            msg.contains(&format!("{}", GeneratorConfig::MAX_SAMPLES)),
            "{msg}"
        );
        let steps = LimitError::Steps {
            steps: 1,
            max_steps: 0,
        };
        assert!(steps
            .to_string()
            .contains(&format!("1 to {}", GeneratorConfig::MAX_STEPS)));
        let d = LimitError::Duration {
            samples: 1,
            capacity: 1,
            duration: 1.0,
            dt: 0.01,
            max_duration: 1.0,
        };
        assert!(d
            .to_string()
            .contains(&format!("{}", GeneratorConfig::MAX_SAMPLES)));
    }
}
