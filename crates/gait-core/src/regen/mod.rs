//! Pattern regeneration (paper section 5): where a new pattern joins an old one, stage 1
//! restarted from the state there, and why a regeneration can be refused.
//!
//! * [`Connection`], [`ConnectionPoint`], [`RegenError`]: this module.
//! * [`restart`]: stage 1 planned from a single support in progress
//!   ([`crate::stage1::Planner::plan_from_state_into`], paper 5.1 A and B).
//! * [`swing`]: the regenerated swing foot ([`SwingPolynomial`], paper 5.1 C).
//!
//! [`crate::generator::Generator::regenerate_into`] keeps an old pattern up to a *connection
//! sample* `k_c` and plans the rest anew from the state there:
//!
//! * **Connection.** [`Connection`] names a time, absolute or relative to a touchdown; it is
//!   snapped to the nearest sample `k_c` (`t_c = k_c dt`). Samples `0..k_c` of the new pattern
//!   are copies of the old one (every array bit for bit); sample `k_c` is the first regenerated
//!   sample and starts from the old state there, so that position, velocity and acceleration
//!   of the CoM of the pendulum, the feet and the waist are equal at `k_c` (joint angles, rates
//!   and accelerations follow by inverse kinematics from the same references). The connection
//!   must fall in a single support: the swing foot in the air, the support foot's pendulum
//!   running ([`RegenError::InDoubleSupport`]).
//! * **Stage 1** restarts from the pendulum's state at `t_c` on the support foot
//!   ([`crate::stage1::Planner::plan_from_state_into`]): the new command's first step is the
//!   step in progress (it places the swinging foot), the sagittal exchange comes from eq. (15),
//!   the lateral placements from the expected exchange state (eqs. 2, 3, 5.1 B), and the swing
//!   foot gets a fifth-order polynomial from its state at `t_c` to the new landing
//!   ([`SwingPolynomial`]).
//! * **Stage 2** filters the regenerated samples only (paper 5.2: "the initial value of the
//!   state vector ... at the connection point, obtained from the Preview Controller when
//!   generating the original pattern"). Every pass continues the old pass of the same rank:
//!   pass 1 from its state at `k_c` ([`crate::regen::FilterStates::pass1_x`]: cart state and
//!   error integral), each correction pass `p >= 2` from its own state there
//!   ([`crate::regen::FilterStates::corrections_x`]) with the old pass's response gain, extra
//!   passes from zero; at least as many passes run as the old pattern had. The final waist
//!   (pass 1 plus the corrections) is then the old one at `k_c` in position, velocity and
//!   acceleration, and a regeneration with the command the old pattern was already walking
//!   reproduces it to round-off.
//!
//!   Why not pass 1 from the old *final* waist with the pass-1 integral and the corrections
//!   from zero: the pass-1 law then sees a state its integral was not built for (the old
//!   corrections) and answers with a jerk transient right after `k_c`. On the sudden stop
//!   left a pass-1 error right after `k_c` several times larger than when every pass
//!   continues (figures in `docs/method.md`, "Regeneration").
//!
//! # Limitations
//! * The largest multibody ZMP error of a regenerated pattern sits in the first samples
//!   after `k_c`: the waist before `k_c` is fixed, so the filter can only start compensating
//!   the new swing's disturbance at `k_c`; the filter's join fix (`FilterConfig::join_fix`)
//!   reduces it. The measured errors are in `docs/method.md` ("Regeneration").
//! * Only the LIPM state, the feet and the filter states are continued: the command of the
//!   old pattern is not needed, but a regeneration cannot change the past (a connection in a
//!   double support, when the pendulum changes support, is refused).

pub mod join;
pub mod restart;
pub mod swing;

pub use join::{CorrectionStart, FilterStart, FilterStates, CONTINUED_PASSES};
pub use swing::SwingPolynomial;

use crate::stage1::{PlanError, Side};
use thiserror::Error;

/// Where a regenerated pattern joins the old one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Connection {
    /// At absolute time `t` (s) of the old pattern.
    At(f64),
    /// `seconds` before the touchdown of step `step` of the old pattern: `step` indexes
    /// [`crate::stage1::Stage1Plan::steps`] (the command's steps, then the capture and the
    /// closing step), and the step places footstep `step + 2`
    /// ([`crate::stage1::Stage1Plan::footsteps`] starts with the two standing feet). For a
    /// regenerated pattern the indices run over the whole joined walk.
    BeforeTouchdown {
        /// The step whose foot lands.
        step: usize,
        /// How long before its touchdown (s).
        seconds: f64,
    },
}

/// A connection resolved on an old pattern.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConnectionPoint {
    /// The connection time `t_c = sample * dt` (s).
    pub time: f64,
    /// The connection sample `k_c`: the first regenerated sample.
    pub sample: usize,
    /// The foot in the air at `t_c` (the new command's `first_swing`).
    pub swing: Side,
    /// The step in progress (its index in the old plan's steps): the new command's first step
    /// replaces it.
    pub step: usize,
    /// Index of the support foot's footstep in the old plan.
    pub support_footstep: usize,
}

/// A regeneration that cannot be done, and why. `Copy`: it can be raised on the hot path.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum RegenError {
    /// The connection time is not a finite number.
    #[error("the connection time {time} is not finite")]
    NotFinite {
        /// The time asked for (s).
        time: f64,
    },
    /// The connection lies before the old pattern starts.
    #[error("the connection time {time} s lies before the pattern starts (t = 0)")]
    BeforeStart {
        /// The time asked for (s).
        time: f64,
    },
    /// A velocity or goal command while the step in progress brings the CoM to rest over the
    /// foot in the air (a turn-around step, the capture step of a stop): the command keeps
    /// the step in progress as planned, and from rest it goes on after this swing.
    #[error(
        "the connection at {time} s falls in the swing of a step whose CoM comes to rest over \
         the foot (a turn-around or a stop): a velocity or goal command connects after its \
         touchdown"
    )]
    RestInProgress {
        /// The connection sample's time (s).
        time: f64,
    },
    /// The connection lies in the part of a streamed pattern not yet final
    /// ([`crate::generator::Pattern::ready`]): advance the stream past it first.
    #[error(
        "the connection at {time} s lies where the streamed pattern is not final yet (final \
         before {final_until} s)"
    )]
    NotFinal {
        /// The connection sample's time (s).
        time: f64,
        /// The time of the first sample not final (s).
        final_until: f64,
    },
    /// The old pattern is a streamed regeneration whose samples before its connection are
    /// still to be copied ([`crate::generator::Pattern::history_pending`]).
    #[error(
        "the pattern is a streamed regeneration whose samples before its connection at {time} s \
         are not copied yet: continue it (Generator::regenerate_until) before regenerating from it"
    )]
    HistoryPending {
        /// The time of the streamed regeneration's connection (s).
        time: f64,
    },
    /// The connection lies after the old pattern ends.
    #[error("the connection time {time} s lies after the pattern ends ({duration} s)")]
    AfterEnd {
        /// The time asked for (s).
        time: f64,
        /// The old pattern's last sample time (s).
        duration: f64,
    },
    /// Both feet are on the ground at the connection: there is no swing to redirect and the
    /// pendulum is between supports (paper 5.1: a regeneration starts in a single support).
    #[error("the connection at {time} s falls in a double support (both feet on the ground)")]
    InDoubleSupport {
        /// The connection time (s).
        time: f64,
    },
    /// [`Connection::BeforeTouchdown`] names a step the old pattern does not have.
    #[error("step {step} does not exist: the old pattern has {steps} steps")]
    NoSuchStep {
        /// The step asked for.
        step: usize,
        /// Steps of the old pattern (capture and closing included).
        steps: usize,
    },
    /// The new command's first swing is not the foot in the air.
    #[error("the new command swings the {got:?} foot first, but the {expected:?} foot is in the air at the connection")]
    SwingSide {
        /// The foot in the air.
        expected: Side,
        /// The command's `first_swing`.
        got: Side,
    },
    /// The old pattern does not come from a generator with this configuration (sampling
    /// period or model size differ, or its arrays are inconsistent).
    #[error("the old pattern does not match this generator: {what}")]
    Incompatible {
        /// What differs.
        what: &'static str,
    },
    /// The old pattern was made by another generator: another robot (even one with the same
    /// joint names and sizes) or another configuration ([`crate::generator::GeneratorId`]).
    #[error("the old pattern does not match this generator: another generator made it (identity {pattern:016x}, this one {generator:016x}), with another robot model or configuration; regenerate with the generator that made it")]
    OtherGenerator {
        /// The pattern's generator identity.
        pattern: u64,
        /// This generator's identity.
        generator: u64,
    },
    /// Too little time is left for the swing foot to reach its new landing: the new first
    /// step's touchdown comes less than the minimum swing time after the connection.
    #[error("the swing foot has {remaining} s left until its new touchdown, less than the minimum of {minimum} s")]
    SwingTooShort {
        /// Time from the connection to the new touchdown (s).
        remaining: f64,
        /// [`crate::stage1::SwingLimits::min_remaining`] (s).
        minimum: f64,
    },
    /// The swing foot would move faster than allowed to reach the new landing in time.
    #[error("the swing foot would need {speed} m/s to reach the new landing, more than the limit of {limit} m/s")]
    SwingTooFast {
        /// Peak swing-foot speed of the regenerated swing (m/s).
        speed: f64,
        /// [`crate::stage1::SwingLimits::max_speed`] (m/s).
        limit: f64,
    },
    /// The swing foot would accelerate harder than allowed.
    #[error("the swing foot would need {acceleration} m/s^2 to reach the new landing, more than the limit of {limit} m/s^2")]
    SwingTooAbrupt {
        /// Peak swing-foot acceleration of the regenerated swing (m/s^2).
        acceleration: f64,
        /// [`crate::stage1::SwingLimits::max_acceleration`] (m/s^2).
        limit: f64,
    },
    /// The swing foot would turn faster than allowed to reach the new landing's yaw.
    #[error("the swing foot would need a yaw acceleration of {acceleration} rad/s^2 to reach the new landing's yaw, more than the limit of {limit} rad/s^2 (swing_limits.max_yaw_acceleration): turn less on the step in progress or connect earlier")]
    SwingYawTooAbrupt {
        /// Peak yaw acceleration of the regenerated swing (rad/s^2).
        acceleration: f64,
        /// [`crate::stage1::SwingLimits::max_yaw_acceleration`] (rad/s^2).
        limit: f64,
    },
    /// Stage 1 cannot plan the new command from the state at the connection (for instance the
    /// ratio of eq. (15) out of range: the exchange would lie behind the CoM). Step indices are
    /// those of the new command.
    #[error("from the connection state: {0}")]
    Plan(#[from] PlanError),
}
