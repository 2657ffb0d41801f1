//! Parameters of the stage-1 planner, independent of any robot model.

use super::plan::{MAX_SHIFT_FRACTION, MIN_SHIFT_PER_TIME_CONSTANT};
use super::PlanError;
use crate::command::Interval;
use crate::math::GRAVITY;
use serde::{Deserialize, Serialize};

/// Limits on the footstep placement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StepLimits {
    /// Longest sagittal step (m). A longer commanded step is an error (it cannot be clamped
    /// without changing the timing of the whole walk).
    pub max_stride: f64,
    /// Smallest lateral distance between consecutive feet (m). The swing foot always stays on
    /// its own side of the stance foot by at least this much: legs never cross.
    pub min_step_width: f64,
    /// Largest lateral distance between consecutive feet (m).
    pub max_step_width: f64,
    /// Largest `|turn|` of a step (rad). Default [`crate::command::MAX_TURN`]; a generator
    /// takes the robot's (`limits.max_turn`, or derived from its hip-yaw limits).
    #[serde(default = "default_max_turn")]
    pub max_turn: f64,
}

fn default_max_turn() -> f64 {
    crate::command::MAX_TURN
}

impl Default for StepLimits {
    fn default() -> Self {
        Self {
            max_stride: 0.4,
            min_step_width: 0.14,
            max_step_width: 0.35,
            max_turn: default_max_turn(),
        }
    }
}

/// What a regenerated swing may ask of the swing foot.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SwingLimits {
    /// Shortest time from the connection to the new touchdown (s). Default 0.1.
    pub min_remaining: f64,
    /// Largest speed of the swing foot (m/s). Default 1.5 (the paper's foot moved 0.11 m in
    /// 230 ms: a rest-to-rest quintic peaks at 0.9 m/s for that).
    pub max_speed: f64,
    /// Largest acceleration of the swing foot (m/s^2). Default 25 (the same move peaks at
    /// 12 m/s^2).
    pub max_acceleration: f64,
    /// Horizontal distance still to travel beyond which the foot rises again (m). Default 0.02.
    pub relift_distance: f64,
    /// Height the foot rises to at mid-swing when it must travel farther than
    /// `relift_distance` (m). Default 0.02.
    pub relift_height: f64,
    /// Largest yaw acceleration of a regenerated swing foot (rad/s^2). Default 60: a new
    /// landing yaw asked late in a swing turns the foot fast, and the reaction on the stance
    /// sole's friction (which the ZMP does not see) spins it. The bundled `regen_turn` (10
    /// degrees from 140 ms before touchdown) needs 51 and plays back in MuJoCo without a
    /// slip; figures in `docs/method.md`.
    #[serde(default = "default_max_yaw_acceleration")]
    pub max_yaw_acceleration: f64,
}

fn default_max_yaw_acceleration() -> f64 {
    SwingLimits::default().max_yaw_acceleration
}

impl Default for SwingLimits {
    fn default() -> Self {
        Self {
            min_remaining: 0.1,
            max_speed: 1.5,
            max_acceleration: 25.0,
            relift_distance: 0.02,
            relift_height: 0.02,
            max_yaw_acceleration: 60.0,
        }
    }
}

impl SwingLimits {
    /// Checks that every limit is finite and positive (the relift values may be zero).
    pub fn validate(&self) -> Result<(), PlanError> {
        let items = [
            ("swing_limits.min_remaining", self.min_remaining, false),
            ("swing_limits.max_speed", self.max_speed, false),
            (
                "swing_limits.max_yaw_acceleration",
                self.max_yaw_acceleration,
                false,
            ),
            (
                "swing_limits.max_acceleration",
                self.max_acceleration,
                false,
            ),
            ("swing_limits.relift_distance", self.relift_distance, true),
            ("swing_limits.relift_height", self.relift_height, true),
        ];
        for (name, value, zero_ok) in items {
            if !value.is_finite() {
                return Err(PlanError::NotFinite { name });
            }
            if value < 0.0 || (!zero_ok && value == 0.0) {
                return Err(PlanError::Parameter {
                    name,
                    value,
                    expected: if zero_ok { ">= 0" } else { "> 0" },
                });
            }
        }
        Ok(())
    }
}

/// Parameters of the planner. SI units.
///
/// `Default` gives the paper's regular walk on a robot with the CoM at 0.8 m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stage1Config {
    /// Height of the CoM above the ground (m), constant.
    pub com_height: f64,
    /// Sampling period of the references (s).
    pub dt: f64,
    /// Gravitational acceleration (m/s^2).
    pub gravity: f64,
    /// Length of a sole along `x` (m); the sole centre is the foot position.
    pub sole_length: f64,
    /// Width of a sole along `y` (m).
    pub sole_width: f64,
    /// Lateral distance between the feet when standing, at the start and the end (m).
    pub foot_separation: f64,
    /// Height of the swing foot at mid-swing (m).
    pub swing_height: f64,
    /// Double-support time (s): the swing foot lands `double_support / 2` before the LIPM foot
    /// exchange and the old support lifts off `double_support / 2` after it (paper 3.4: "land
    /// early, lift off late"), so each single support loses `double_support`.
    pub double_support: f64,
    /// Width of the ZMP low-pass filter (s): a zero-phase triangular FIR (two cascaded moving
    /// averages) of total support `zmp_filter_window`. Must not exceed `double_support`, which
    /// keeps the filtered ZMP in the support polygon (see [`super::references`]).
    pub zmp_filter_window: f64,
    /// Time at rest before the start and after the stop (s).
    pub rest_time: f64,
    /// Step limits.
    pub limits: StepLimits,
    /// What a regenerated swing may ask of the swing foot
    /// ([`crate::regen::SwingPolynomial`]).
    #[serde(default)]
    pub swing_limits: SwingLimits,
}

impl Default for Stage1Config {
    fn default() -> Self {
        Self {
            com_height: 0.8,
            dt: 0.01,
            gravity: GRAVITY,
            sole_length: 0.22,
            sole_width: 0.13,
            foot_separation: 0.19,
            swing_height: 0.05,
            double_support: 0.1,
            zmp_filter_window: 0.1,
            rest_time: 0.5,
            limits: StepLimits::default(),
            swing_limits: SwingLimits::default(),
        }
    }
}

fn finite(name: &'static str, value: f64) -> Result<f64, PlanError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlanError::NotFinite { name })
    }
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<(), PlanError> {
    finite(name, value)?;
    if ok {
        Ok(())
    } else {
        Err(PlanError::Parameter {
            name,
            value,
            expected,
        })
    }
}

impl Stage1Config {
    /// Checks every parameter: finite, positive where needed, limits consistent.
    pub fn validate(&self) -> Result<(), PlanError> {
        let c = self;
        check("com_height", c.com_height, c.com_height > 0.0, "> 0")?;
        check("dt", c.dt, c.dt > 0.0, "> 0")?;
        check("gravity", c.gravity, c.gravity > 0.0, "> 0")?;
        check("sole_length", c.sole_length, c.sole_length > 0.0, "> 0")?;
        // The start and stop shift the ZMP by b in [1e-3 k, 0.4 sole_length] (see
        // `Planner::zmp_shift`): the range must not be empty.
        let k = (c.com_height / c.gravity).sqrt();
        let min_sole = MIN_SHIFT_PER_TIME_CONSTANT * k / MAX_SHIFT_FRACTION;
        if !(c.sole_length >= min_sole) {
            return Err(PlanError::ParameterRange {
                name: "sole_length",
                value: c.sole_length,
                range: Interval::new(min_sole, f64::INFINITY),
                note: " (the start and stop move the ZMP by up to 0.4 sole_length, which must reach 1e-3 sqrt(com_height / gravity))",
            });
        }
        check("sole_width", c.sole_width, c.sole_width > 0.0, "> 0")?;
        check(
            "swing_height",
            c.swing_height,
            c.swing_height >= 0.0,
            ">= 0",
        )?;
        check(
            "double_support",
            c.double_support,
            c.double_support >= 0.0,
            ">= 0",
        )?;
        check(
            "zmp_filter_window",
            c.zmp_filter_window,
            c.zmp_filter_window >= 0.0 && c.zmp_filter_window <= c.double_support,
            "in [0, double_support]",
        )?;
        check("rest_time", c.rest_time, c.rest_time >= 0.0, ">= 0")?;
        let l = &c.limits;
        check("max_stride", l.max_stride, l.max_stride > 0.0, "> 0")?;
        check(
            "min_step_width",
            l.min_step_width,
            l.min_step_width >= 0.0,
            ">= 0",
        )?;
        check(
            "max_step_width",
            l.max_step_width,
            l.max_step_width >= l.min_step_width,
            ">= min_step_width",
        )?;
        check(
            "max_turn",
            l.max_turn,
            l.max_turn >= 0.0 && l.max_turn <= crate::command::MAX_TURN,
            "in [0, pi/2]",
        )?;
        check(
            "foot_separation",
            c.foot_separation,
            c.foot_separation > 0.0
                && c.foot_separation >= l.min_step_width
                && c.foot_separation <= l.max_step_width,
            "> 0 and within [min_step_width, max_step_width]",
        )?;
        c.swing_limits.validate()
    }
}
