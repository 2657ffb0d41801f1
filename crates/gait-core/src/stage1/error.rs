//! Why stage 1 refuses a command or a configuration: every refusal names the step, the
//! keyword, its value and, where one exists, the admissible range in numbers.

#[cfg(doc)]
use super::StepCommand;
use crate::command::{CommandError, Interval};
use std::fmt;
use thiserror::Error;

/// The walking command cannot be planned.
///
/// `step` fields are step indices: `j < n` a command step, `j = n` the capture step and
/// `j = n + 1` the closing step appended by the planner (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A parameter is not finite.
    #[error("{name} is not finite")]
    NotFinite {
        /// The parameter.
        name: &'static str,
    },
    /// A configuration parameter is out of its range.
    #[error("{name} = {value} is invalid: expected {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
    /// The command's own values are invalid whatever the robot: no steps, too many, two
    /// fields that contradict each other ([`CommandError`]; a field out of its range is
    /// [`PlanError::StepParameter`]).
    #[error(transparent)]
    Command(CommandError),
    /// A field of a step command is out of its range (or not finite).
    #[error("step {step}: {name} = {value} is invalid: expected {range}{note}")]
    StepParameter {
        /// The step index.
        step: usize,
        /// The field (the keyword of [`StepCommand`]).
        name: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range, in numbers.
        range: Interval,
        /// Where the range comes from, or what else to change (empty or starting with `" "`).
        note: &'static str,
    },
    /// A step's sole would overlap the stance sole, where it lands or on its way there (the
    /// swing's ground projection, with its yaw, at 17 points): the soles as rotated
    /// rectangles ([`crate::footprint::Sole::gap`]).
    #[error("step {step}: the swing sole {where_} overlaps the stance sole by {overlap} m (expected a gap >= 0 m between the sole rectangles): widen the step, shorten it or turn less (turn = {turn} rad)")]
    SolesOverlap {
        /// The step index.
        step: usize,
        /// `"where it lands"` or `"on its way"`.
        where_: &'static str,
        /// How far the rectangles overlap (m, > 0).
        overlap: f64,
        /// The step's turn (rad).
        turn: f64,
    },
    /// An apex with zero velocity exactly over the support point is reached only after an
    /// infinite time.
    #[error("step {step}: apex_velocity = 0 needs a non-zero apex_offset (the turn-around point, m from the foot): give an apex_offset or a non-zero apex_velocity")]
    ZeroApex {
        /// The step index.
        step: usize,
    },
    /// The step's apex would need the CoM to reverse its direction of travel without a
    /// turn-around step (zero apex velocity with an offset) in between.
    #[error("step {step}: the apex velocity reverses the direction of travel; insert a turn-around step (zero apex velocity with an offset)")]
    DirectionReversal {
        /// The step index.
        step: usize,
    },
    /// The pivot of the next step coincides with the current one.
    #[error("step {step}: the distance between consecutive support points is zero: change this step's length (or its apex_offset) so that its support point differs from the previous one")]
    ZeroStepLength {
        /// The step index.
        step: usize,
    },
    /// The acceleration ratio of eq. (15) is outside its admissible range: the exchange would
    /// lie before the current CoM position or beyond the next apex.
    #[error(
        "step {step}: acceleration ratio r = {r} of eq. (15) outside its admissible range [{lower}, {upper}]: the exchange would lie {}{hint}", if r < lower { "behind the CoM" } else { "beyond the next apex" }
    )]
    RatioOutOfRange {
        /// The step index.
        step: usize,
        /// The ratio `x_acc / x_sl`.
        r: f64,
        /// The lowest admissible value (`x0 / x_sl`).
        lower: f64,
        /// The highest admissible value (the next apex).
        upper: f64,
        /// The keywords to change and their admissible ranges (filled by the planner).
        hint: RatioHint,
    },
    /// The apex cannot be reached: the orbital energy has the wrong sign and the CoM falls back
    /// before it.
    #[error("step {step}: the apex cannot be reached (the CoM falls back before it): raise the apex_velocity before this step or shorten this step's length")]
    ApexUnreachable {
        /// The step index.
        step: usize,
    },
    /// The single support is not longer than the double support, leaving no time to swing.
    #[error("step {step}: single support of {t_ss} s is not longer than the double support of {double_support} s : this step's swing has no time; lower the apex_velocity or lengthen the steps around it, or shorten the robot's double_support")]
    SingleSupportTooShort {
        /// The step index of the swing.
        step: usize,
        /// The single-support time of the LIPM (s).
        t_ss: f64,
        /// The configured double-support time (s).
        double_support: f64,
    },
    /// A swing too short for the swing foot: its rest-to-rest quintics would exceed
    /// [`super::SwingLimits`] (the time, the speed or the acceleration a regenerated swing
    /// is held to), which the dynamics filter cannot follow.
    #[error("step {step}: swing of {swing} s is too short: expected at least {min_swing} s (swing_limits: min_remaining = {min_remaining} s, the foot's speed at most max_speed, its acceleration at most max_acceleration over {travel} m and swing_height {height} m); lower this step's apex_velocity or lengthen the steps around it")]
    SwingTooShort {
        /// The step index of the swing.
        step: usize,
        /// The swing's duration, lift-off to touchdown (s).
        swing: f64,
        /// The shortest swing the limits admit for this travel and height (s).
        min_swing: f64,
        /// [`super::SwingLimits::min_remaining`] (s).
        min_remaining: f64,
        /// The horizontal travel of the swing foot (m).
        travel: f64,
        /// The swing height (m).
        height: f64,
    },
    /// The lateral CoM would cross the support foot.
    #[error("step {step}: the lateral CoM crosses the support foot: ramp lateral_target changes over several steps (a few cm a step) or change the step widths")]
    CoMCrossesFoot {
        /// The step index of the support foot.
        step: usize,
    },
    /// No lateral ZMP schedule brings the CoM from rest to the first exchange (or from the last
    /// exchange to rest).
    #[error("step {step}: the lateral {which} motion has no solution")]
    StartStop {
        /// The step index.
        step: usize,
        /// `"start"` or `"stop"`.
        which: &'static str,
    },
    /// A configuration parameter is outside its admissible range (in numbers).
    #[error("{name} = {value} is invalid: expected {range}{note}")]
    ParameterRange {
        /// The parameter (its keyword in a robot description).
        name: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range.
        range: Interval,
        /// Why (empty or starting with `" "`).
        note: &'static str,
    },
    /// A lateral target on one of the first two steps, which the lateral placement cannot
    /// reach (it decides two steps ahead, see [`super::lateral`]).
    #[error("step {step}: lateral_target = {value} cannot be honoured on the first two steps of a walk: the lateral placement reaches a target two steps after it decides, so the CoM at these exchanges follows from the start (or the connection state); leave lateral_target unset (or 0, the walking line) on steps 0 and 1")]
    LateralTargetTooEarly {
        /// The step index (0 or 1).
        step: usize,
        /// The target given (m).
        value: f64,
    },
    /// A single support would last longer than [`super::timing::MAX_SINGLE_SUPPORT`]: the
    /// apex velocity is too slow for the step length.
    #[error("step {step}: single support of {t_ss} s is longer than {max} s: apex_velocity = {apex_velocity} m/s is too slow for this step (expected |apex_velocity| >= {min_speed} m/s for length = {length} m)")]
    SingleSupportTooLong {
        /// The step index.
        step: usize,
        /// The single-support time (s).
        t_ss: f64,
        /// [`super::timing::MAX_SINGLE_SUPPORT`] (s).
        max: f64,
        /// The step's apex velocity (m/s).
        apex_velocity: f64,
        /// The step's length (m).
        length: f64,
        /// The slowest apex speed whose symmetric single support over `length` lasts `max`.
        min_speed: f64,
    },
    /// An intermediate result is not finite (extreme inputs).
    #[error("step {step}: numerical failure in {what} (an intermediate result is not finite): reduce extreme length, apex_velocity or lateral_target values of the steps near step {step}")]
    Numerical {
        /// The step index.
        step: usize,
        /// What failed.
        what: &'static str,
    },
    /// No plan of a goal command ends on the goal (every layout was refused or its steps
    /// could not be moved onto the goal, [`crate::command::goal`]); the last plan's miss.
    #[error("the goal ({x}, {y}, yaw {yaw}) was not reached: the best plan ends {distance} m and {yaw_error} rad from it (expected within {tolerance} m and {yaw_tolerance} rad); {why}")]
    GoalNotReached {
        /// The goal's `x` (m).
        x: f64,
        /// The goal's `y` (m).
        y: f64,
        /// The goal's yaw (rad).
        yaw: f64,
        /// Distance of the final soles' mid-point from the goal (m; inf: no plan).
        distance: f64,
        /// Its heading error (rad).
        yaw_error: f64,
        /// The distance reached counts as on the goal (m).
        tolerance: f64,
        /// The heading error reached counts as on the goal (rad).
        yaw_tolerance: f64,
        /// What stopped the last layout.
        why: &'static str,
    },
    /// The pattern would have more samples than the planner accepts.
    #[error("the pattern needs {samples} samples (duration / dt), more than the limit of {max}: fewer or faster steps, or a larger dt")]
    TooManySamples {
        /// The samples needed.
        samples: f64,
        /// The limit.
        max: usize,
    },
}

impl From<CommandError> for PlanError {
    fn from(e: CommandError) -> Self {
        match e {
            CommandError::Step {
                step,
                name,
                value,
                range,
            } => PlanError::StepParameter {
                step,
                name,
                value,
                range,
                note: "",
            },
            other => PlanError::Command(other),
        }
    }
}

/// What to change when the exchange of eq. (15) is out of reach: the step whose keywords set
/// the transition, and the ranges of its `length` and `|apex_velocity|` that bring the ratio
/// into its range with the other values unchanged (the start and stop ZMP shifts follow the
/// first and last steps, so there the ranges are close, not exact). Empty when not known.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RatioHint {
    /// Whether the hint is filled in.
    pub known: bool,
    /// The step whose keywords to change.
    pub step: usize,
    /// Its `length` (m).
    pub length: f64,
    /// The admissible `length` (m).
    pub length_range: Interval,
    /// Its `|apex_velocity|` (m/s).
    pub speed: f64,
    /// The admissible `|apex_velocity|` (m/s); `min > max` when no speed reaches it.
    pub speed_range: Interval,
}

impl fmt::Display for RatioHint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if !self.known {
            return Ok(());
        }
        let range = |r: Interval| format!("[{:.4}, {:.4}]", r.min, r.max);
        write!(
            f,
            "; with the other values unchanged, step {} needs a length in about {} m (it is {} m)",
            self.step,
            range(self.length_range),
            self.length
        )?;
        if self.speed_range.min <= self.speed_range.max {
            write!(
                f,
                " or |apex_velocity| in about {} m/s (it is {} m/s)",
                range(self.speed_range),
                self.speed
            )
        } else {
            write!(f, "; no apex_velocity reaches it with this length")
        }
    }
}
