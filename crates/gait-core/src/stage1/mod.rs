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
//! * **Coronal** ([`coronal`], [`lateral`]): at every exchange the next two lateral placements are solved so
//!   that two steps later the CoM is on the limit cycle (eqs. 8-10, re-derived), then clamped
//!   to the step limits.
//! * **Start and stop** ([`start_stop`]): the ZMP moves inside the standing support polygon
//!   (the virtual ankle torque of eq. 11); see the module for the derivation.
//! * **References** ([`references`]): quintic feet, the ZMP of eq. (12) and its low-pass filter.
//!
//! # Limitations
//! * The lateral dead-beat placement reaches a target two steps ahead; a lateral target that
//!   jumps by more than about 5 cm at once can make the CoM cross a (clamped) support foot, which
//!   is reported as [`PlanError::CoMCrossesFoot`]: ramp such changes over several steps. The
//!   first two steps follow the walking line; a lateral target there other than 0 is refused
//!   ([`PlanError::LateralTargetTooEarly`]).
//! * The lateral stop uses two ZMP phases on the final feet centres; in rare walks whose last
//!   steps differ much from the standing width it has no solution ([`PlanError::StartStop`]).
//!
//! Flat ground (`z = 0`), constant CoM height. A step may turn (`StepCommand::turn`): each
//! step is planned in the previous support foot's frame and mapped to the world by
//! [`heading`]; feet yaw with the swing's quintic, the waist yaw is the feet's mean. The turn
//! window of the CoM's map is fixed (mid single support to mid single support); the LIPM
//! does not see the turn (the filter corrects the ZMP of the turning CoM). A regeneration
//! from a turned foot plans in that foot's frame ([`heading`]). Hands are not planned here.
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
pub mod error;
pub mod feet;
pub mod heading;
pub mod lateral;
pub mod lipm;
pub mod origin;
pub mod output;
pub mod plan;
pub mod references;
pub mod sagittal;
pub mod start_stop;
pub mod timing;

pub use crate::command::{Interval, Side, StepCommand, WalkCommand};
pub use config::{Stage1Config, StepLimits, SwingLimits};
pub use error::{PlanError, RatioHint};
pub use lipm::Lipm;
pub(crate) use origin::Origin;
pub use origin::Stage1State;
pub use output::{Clamp, ClampKind, Footstep, Phase, PivotSegment, Stage1Plan, StepInfo, StepKind};
pub use plan::{Planner, MAX_SAMPLES};
