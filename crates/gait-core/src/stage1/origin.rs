//! Where a plan starts: standing at rest (a new walk) or a single support in progress (the
//! state a regeneration restarts from, paper 5.1; see [`crate::regen`]).

use super::output::Footstep;
use crate::math::Vec3;

/// The state stage 1 restarts from (paper 5.1): a single support in progress.
///
/// Times are absolute (s), positions and yaws world (m, rad) but for the pendulum's state,
/// which is in the *path coordinates* of the plan that placed the support foot
/// ([`super::heading`]; the world's for a walk without turns): a regeneration continues that
/// plan's coordinates, in which the support foot's heading is `x` and the walking line
/// `y = 0`. For a seamless join `time` should be a sample time of the plan being continued and
/// the values those of its references there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage1State {
    /// Time of the state (s).
    pub time: f64,
    /// The support foot's footstep: side, sole centre (world and path), yaw, touchdown (its
    /// lift-off is replanned).
    pub support: Footstep,
    /// The swing foot's footstep before lift-off: where and when it lifted off.
    pub swing_origin: Footstep,
    /// The pendulum's support point (its ZMP) now, `[x, y]` (m, path coordinates): the sole
    /// centre, moved by the apex offset of the step being walked along `x`.
    pub pivot: [f64; 2],
    /// CoM of the pendulum `[x, y]` (m, path coordinates).
    pub com: [f64; 2],
    /// Its velocity (m/s, path coordinates).
    pub com_velocity: [f64; 2],
    /// The CoM in the world: position, velocity, acceleration `[x, y]` (m, m/s, m/s^2), as
    /// the plan being continued sampled it. Inside a turn window of that plan it is the path
    /// CoM under a turning map ([`super::heading`]); the new plan, whose map is still at
    /// the connection, blends the difference out ([`super::heading::ComBlend`]) so that the
    /// world CoM stays C2.
    pub world_com: [[f64; 2]; 3],
    /// Swing sole centre now (m, world).
    pub swing_position: Vec3,
    /// Its velocity (m/s).
    pub swing_velocity: Vec3,
    /// Its acceleration (m/s^2).
    pub swing_acceleration: Vec3,
    /// Swing sole yaw now, its rate and acceleration `[yaw, yaw', yaw'']` (rad, rad/s,
    /// rad/s^2): the regenerated swing turns from this state to the new landing's yaw (C2).
    pub swing_yaw: [f64; 3],
}

/// How support 0's motion starts.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Origin<'a> {
    /// Standing at rest with both feet at `x = 0`: a new walk ([`super::Planner::plan_into`]).
    Standing,
    /// A single support in progress, leaving its support in direction `exit_dir` (`+1` or
    /// `-1`, the sign of the divergent component `x0 + k x0'`).
    Moving {
        /// The state.
        state: &'a Stage1State,
        /// The direction the CoM leaves the support in.
        exit_dir: f64,
    },
}
