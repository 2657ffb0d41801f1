//! What the generator changed of a command to make it feasible, reported in the pattern
//! ([`crate::generator::Pattern::adjustments`]): what was asked, what was done, and why.

use std::fmt;

/// Why a value was changed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum AdjustmentReason {
    /// Held to a limit of the robot (named: `max_stride`, `max_turn`, ...).
    Limit(&'static str),
    /// Made a short step: the pendulum needs a distance between its support points, so a
    /// walk on the spot creeps along its heading ([`super::velocity::CREEP`]).
    Creep,
    /// The swing sole would have overlapped the stance sole ([`crate::stage1::PlanError::SolesOverlap`]).
    SolesOverlap,
    /// Eq. (15)'s exchange would have fallen behind the CoM or beyond the next apex
    /// ([`crate::stage1::PlanError::RatioOutOfRange`]): the value was moved into the range
    /// the planner computed.
    ExchangeRatio,
    /// The swing would have been too short or too fast
    /// ([`crate::stage1::PlanError::SwingTooShort`]): the step was slowed.
    SwingTooShort,
    /// The swing foot would have turned too fast to the new landing yaw
    /// ([`crate::regen::RegenError::SwingYawTooAbrupt`]): the step in progress keeps the
    /// turn it was planned with.
    SwingYaw,
    /// A leg could not reach its target, or the ZMP left the ground's reach, with the step as
    /// planned: the step was slowed (shorter at the same timing).
    Reach,
    /// A goal command's layout with fewer steps could not be planned or moved onto the goal
    /// ([`super::goal`]); `asked` and `applied` are the step counts of the layouts.
    ExtraSteps,
    /// The new command could not start at the first connection after the cursor (the
    /// regeneration's refusal there); it starts at a later one. `asked` and `applied` are
    /// connection times (s).
    LaterConnection,
}

impl fmt::Display for AdjustmentReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AdjustmentReason::Limit(limit) => write!(f, "held to the robot's {limit}"),
            AdjustmentReason::Creep => write!(
                f,
                "a walk on the spot creeps along its heading (the pendulum needs a distance between support points)"
            ),
            AdjustmentReason::SolesOverlap => write!(f, "the soles would have overlapped"),
            AdjustmentReason::ExchangeRatio => write!(
                f,
                "eq. (15)'s exchange would have fallen outside the step (moved into the planner's range)"
            ),
            AdjustmentReason::SwingTooShort => write!(f, "the swing would have been too short"),
            AdjustmentReason::SwingYaw => write!(
                f,
                "the swing foot would have turned too fast (the step in progress keeps its turn)"
            ),
            AdjustmentReason::Reach => write!(
                f,
                "a leg could not reach its target with the step as planned (slowed)"
            ),
            AdjustmentReason::ExtraSteps => write!(
                f,
                "the way to the goal with fewer steps could not be planned (more steps taken)"
            ),
            AdjustmentReason::LaterConnection => {
                write!(f, "the new command could not start earlier")
            }
        }
    }
}

/// One change the generator made: `field` of step `step` (of the command as a whole for
/// `None`) was asked `asked` and is `applied`, because of `reason`. `Copy`: no allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adjustment {
    /// The step of the expanded walk (`None`: the command).
    pub step: Option<usize>,
    /// The keyword (`vx`, `length`, `turn`, `connection`, ...).
    pub field: &'static str,
    /// What was asked.
    pub asked: f64,
    /// What was done.
    pub applied: f64,
    /// Why.
    pub reason: AdjustmentReason,
}

impl Adjustment {
    /// A change of the command as a whole.
    pub fn command(
        field: &'static str,
        asked: f64,
        applied: f64,
        reason: AdjustmentReason,
    ) -> Self {
        Self {
            step: None,
            field,
            asked,
            applied,
            reason,
        }
    }

    /// A change of step `step`.
    pub fn step(
        step: usize,
        field: &'static str,
        asked: f64,
        applied: f64,
        reason: AdjustmentReason,
    ) -> Self {
        Self {
            step: Some(step),
            field,
            asked,
            applied,
            reason,
        }
    }
}

impl fmt::Display for Adjustment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(step) = self.step {
            write!(f, "step {step}: ")?;
        }
        write!(
            f,
            "{} asked {}, applied {}: {}",
            self.field, self.asked, self.applied, self.reason
        )
    }
}
