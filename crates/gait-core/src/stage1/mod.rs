//! Stage 1: the Linear Inverted Pendulum planner (paper sections 3.1 to 3.4).
//!
//! Given a [`WalkCommand`] (step lengths, apex velocities, widths, lateral targets) the
//! [`Planner`] finds the footsteps and their timing, the CoM motion of the LIPM, and samples
//! the preliminary references (CoM, feet, filtered ZMP, support phase) at a fixed `dt`.
//!
//! # How a walk is built
//! Supports are numbered `s = 0 ..= n + 2` for a command of `n` steps: `s = 0` is the standing
//! foot that carries the first single support, `s = 1 ..= n` the feet placed by the command's
//! steps, `s = n + 1` the *capture* step (the CoM comes to rest over it) and `s = n + 2` the
//! *closing* step that brings the trailing foot beside it. Errors and [`StepInfo`] use *step*
//! indices `j = s - 1`: `j < n` is a command step, `j = n` the capture, `j = n + 1` the closing.
//!
//! * **Sagittal** ([`sagittal`]): apex to apex with the orbital energy (eqs. 4-7, 15). The
//!   exchange times are closed forms ([`Lipm::time_between`]).
//! * **Coronal** ([`coronal`]): at every exchange the next two lateral placements are solved so
//!   that two steps later the CoM is on the limit cycle (eqs. 8-10, re-derived), then clamped
//!   to the step limits.
//! * **Start and stop** ([`start_stop`]): the ZMP moves inside the standing support polygon
//!   (the virtual ankle torque of eq. 11); see the module for the derivation.
//! * **References** ([`references`]): quintic feet, the ZMP of eq. (12) and its low-pass filter.
//!
//! # Limitations
//! * The lateral dead-beat placement reaches a target two steps ahead; a lateral target that
//!   jumps by more than about 5 cm at once can make the CoM cross a (clamped) support foot, which
//!   is reported as [`PlanError::CoMCrossesFoot`]: ramp such changes over several steps.
//! * The lateral stop uses two ZMP phases on the final feet centres; in rare walks whose last
//!   steps differ much from the standing width it has no solution ([`PlanError::StartStop`]).
//!
//! Straight walking on flat ground: feet orientations are the identity, the ground is `z = 0`,
//! the CoM height is constant. Hands and waist are not planned here.
//!
//! # Files
//! [`plan`] is the driver ([`Planner`]); [`sagittal`], [`timing`], [`lateral`] and [`feet`]
//! are its steps in that order, [`references`] samples the result into a [`Stage1Plan`]
//! ([`output`]). [`lipm`], [`coronal`] and [`start_stop`] are the closed forms they use.
//!
//! # Regeneration
//! A plan can also start from a single support in progress ([`Stage1State`]); the restart
//! itself (checks, the regenerated swing, its errors) is [`crate::regen`]'s
//! ([`Planner::plan_from_state_into`]). Stage 1 knows nothing of regeneration beyond that
//! state and returns only [`PlanError`]s.

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
pub mod coronal;
pub mod feet;
pub mod lateral;
pub mod lipm;
pub mod origin;
pub mod output;
pub mod plan;
pub mod references;
pub mod sagittal;
pub mod start_stop;
pub mod timing;

use crate::command::CommandError;
pub use crate::command::{Interval, Side, StepCommand, WalkCommand};
pub use config::{Stage1Config, StepLimits, SwingLimits};
pub use lipm::Lipm;
pub(crate) use origin::Origin;
pub use origin::Stage1State;
pub use output::{Clamp, ClampKind, Footstep, Phase, PivotSegment, Stage1Plan, StepInfo, StepKind};
pub use plan::{Planner, MAX_SAMPLES};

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
    /// The command has no steps.
    #[error("the walking command has no steps")]
    NoSteps,
    /// The command has more steps than [`crate::command::MAX_STEPS`].
    #[error("the walking command has {steps} steps, outside the admissible range [1, {max}]")]
    TooManySteps {
        /// The steps given.
        steps: usize,
        /// [`crate::command::MAX_STEPS`].
        max: usize,
    },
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
    /// An apex with zero velocity exactly over the support point is reached only after an
    /// infinite time.
    #[error("step {step}: zero apex velocity needs a non-zero apex offset (turn-around point)")]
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
    #[error("step {step}: the distance between consecutive support points is zero")]
    ZeroStepLength {
        /// The step index.
        step: usize,
    },
    /// The acceleration ratio of eq. (15) is outside its admissible range: the exchange would
    /// lie before the current CoM position or beyond the next apex.
    #[error(
        "step {step}: acceleration ratio r = {r} outside its admissible range [{lower}, {upper}]"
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
    },
    /// The apex cannot be reached: the orbital energy has the wrong sign and the CoM falls back
    /// before it.
    #[error("step {step}: the apex cannot be reached (the CoM falls back before it)")]
    ApexUnreachable {
        /// The step index.
        step: usize,
    },
    /// The single support is not longer than the double support, leaving no time to swing.
    #[error("step {step}: single support of {t_ss} s is not longer than the double support of {double_support} s")]
    SingleSupportTooShort {
        /// The step index of the swing.
        step: usize,
        /// The single-support time of the LIPM (s).
        t_ss: f64,
        /// The configured double-support time (s).
        double_support: f64,
    },
    /// The lateral CoM would cross the support foot.
    #[error("step {step}: the lateral CoM crosses the support foot")]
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
    /// An intermediate result is not finite (extreme inputs).
    #[error("step {step}: numerical failure in {what}")]
    Numerical {
        /// The step index.
        step: usize,
        /// What failed.
        what: &'static str,
    },
    /// The pattern would have more samples than the planner accepts.
    #[error("the pattern needs {samples} samples, more than the limit of {max}")]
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
            CommandError::NoSteps => PlanError::NoSteps,
            CommandError::TooManySteps { steps, max } => PlanError::TooManySteps { steps, max },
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
        }
    }
}
