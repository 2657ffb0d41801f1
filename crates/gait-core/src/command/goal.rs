//! A goal command: a world pose to stop at, expanded into steps of the velocity command's
//! kind ([`super::velocity`]: steady LIPM steps, the same ramps and creeps).
//!
//! # The layout
//! The planner does not step sideways (`vy` is not planned yet), so a goal is reached as a
//! unicycle would: along the direction of travel, turning on the way. A goal plan is a
//! [`GoalLayout`], in the order walked:
//! * in a regeneration, the step in progress as planned, then the speed walked ramped down by
//!   [`super::velocity::MAX_SPEED_CHANGE`] a step to the creep;
//! * *turn*: `n1` creep steps ([`super::velocity::CREEP`]) turning by `bearing / n1` each, so
//!   that the walk heads for the goal (forward, or backward: the back to the goal);
//! * *walk*: `m` straight steps along that heading, speeding up by the velocity command's ramp
//!   to at most `stride / step_time` and down again, their lengths scaled to the distance;
//! * *turn*: `n2` creep steps turning by `final_turn / n2` each to the goal's yaw;
//! * a turn-around step (a creep with zero apex velocity, as a velocity command reverses)
//!   wherever the direction of travel changes between these parts.
//!
//! The *merged* form turns on the walk's first `n1` and last `n2` steps instead of on creeps
//! of their own (an omnidirectional walk as far as a robot without side steps has one); it
//! has `m` steps where turn-walk-turn has `n1 + m + n2`. The generator tries the layouts
//! with the fewest steps first ([`GoalCommand::layouts`]), and for each moves the bearing, the
//! final turn and the walked distance until the two final soles' mid-point and heading are on
//! the goal ([`crate::generator`]'s goal solver, a Newton iteration on the planned
//! footsteps): the creeps and the lateral placements of the limit cycle move the feet by a
//! few centimetres the layout does not predict.
//!
//! A goal to the side is therefore reached by turning towards it, walking and turning back;
//! a goal close behind by walking backward when that takes fewer steps. A goal that no
//! layout reaches from the start (a turn on the spot: every creep moves the feet along the
//! heading, and a walk back must be at least a creep long) is reached after a *detour*:
//! [`DETOUR_STEPS`] steps backward ([`expand_detour`]), from where the goal lies ahead.

use serde::{Deserialize, Serialize};

use super::velocity::{Expansion, VelocityCommand, CREEP, MAX_SPEED_CHANGE, TURN_AROUND_OFFSET};
use super::{CommandError, Interval, StepCommand, WalkCommand};

/// Farthest goal (m from the world origin, where a generated walk starts).
pub const MAX_GOAL_DISTANCE: f64 = 10.0;

/// Admissible goal yaw (rad): a heading either way round.
pub const GOAL_YAW: Interval = Interval::new(-std::f64::consts::TAU, std::f64::consts::TAU);

/// Fraction of the robot's `max_turn` a layout turns by per step at most, so that the goal
/// solver can move the turns without leaving the limit.
pub const TURN_MARGIN: f64 = 0.8;

/// Largest turn a layout starts with per step (rad), the fastest turn of the velocity
/// command's tested domain (0.4 rad/s at 1.07 s); the generator turns less, in more steps,
/// where the soles would overlap.
pub const MAX_GOAL_TURN: f64 = 0.43;

/// A world pose to stop at: the mid-point of the two final soles at `(x, y)` and their mean
/// heading `yaw`.
///
/// Construct with [`GoalCommand::new`] and the `with_` methods.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[non_exhaustive]
pub struct GoalCommand {
    /// World `x` of the final soles' mid-point (m); within [`MAX_GOAL_DISTANCE`] of the
    /// origin with `y`.
    pub x: f64,
    /// World `y` of the final soles' mid-point (m).
    pub y: f64,
    /// Final heading of the soles (rad, counter-clockwise from world `x`), in [`GOAL_YAW`];
    /// reached modulo a full turn. Default 0.
    #[serde(default)]
    pub yaw: f64,
    /// Apex-to-apex time of a steady step (s), in [`super::velocity::STEP_TIME`]. Default
    /// 1.07, the paper's regular walk (as [`VelocityCommand::step_time`]).
    #[serde(default = "default_step_time")]
    pub step_time: f64,
    /// Fastest walk (m/s, > 0); `None` (the default) for the robot's own,
    /// `max_stride / step_time` with the stride at most the legs' reach. A faster value is
    /// held to the robot's and reported.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
}

fn default_step_time() -> f64 {
    VelocityCommand::default().step_time
}

impl GoalCommand {
    /// The goal `(x, y)` (m) with heading `yaw` (rad); the regular step time, the robot's
    /// speed.
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self {
            x,
            y,
            yaw,
            step_time: default_step_time(),
            max_speed: None,
        }
    }

    /// The same goal with a steady step of `step_time` (s).
    #[must_use]
    pub fn with_step_time(self, step_time: f64) -> Self {
        Self { step_time, ..self }
    }

    /// The same goal walked at most at `max_speed` (m/s).
    #[must_use]
    pub fn with_max_speed(self, max_speed: impl Into<Option<f64>>) -> Self {
        Self {
            max_speed: max_speed.into(),
            ..self
        }
    }

    /// The values wrong whatever the robot: every field finite, `hypot(x, y)` at most
    /// [`MAX_GOAL_DISTANCE`], `yaw` in [`GOAL_YAW`], `step_time` in
    /// [`super::velocity::STEP_TIME`], `max_speed` positive.
    pub fn validate(&self) -> Result<(), CommandError> {
        let d = MAX_GOAL_DISTANCE;
        let fields = [
            ("x", self.x, Interval::new(-d, d), ""),
            ("y", self.y, Interval::new(-d, d), ""),
            (
                "hypot(x, y)",
                self.x.hypot(self.y),
                Interval::new(0.0, d),
                " (the goal's distance from the world origin, m)",
            ),
            ("yaw", self.yaw, GOAL_YAW, ""),
            ("step_time", self.step_time, super::velocity::STEP_TIME, ""),
            (
                "max_speed",
                self.max_speed.unwrap_or(1.0),
                Interval::new(1e-3, f64::INFINITY),
                " (m/s)",
            ),
        ];
        for (name, value, range, note) in fields {
            if !range.contains(value) {
                return Err(CommandError::Goal {
                    name,
                    value,
                    range,
                    note,
                });
            }
        }
        Ok(())
    }

    /// The velocity command whose steady steps the goal walks (its step time).
    pub fn steady(&self) -> VelocityCommand {
        VelocityCommand::default().with_step_time(self.step_time)
    }

    /// The longest walking step (m): `max_speed * step_time`, at most the expansion's
    /// `max_stride`.
    pub fn stride(&self, at: &Expansion) -> f64 {
        let robot = at.limits.max_stride;
        self.max_speed
            .map_or(robot, |v| (v * self.step_time).min(robot))
    }

    /// The candidate layouts from the pose `start` (`x`, `y`, heading: where the turn
    /// begins, m, m, rad), fewest steps first: turn-walk-turn and merged, forward and
    /// backward, and for a goal closer than a few creeps the forms that walk forward and
    /// come back (with a turn-around). `travel` is the direction walked before (a
    /// regeneration's prefix; 0 standing), `stride` the longest walking step (m), `tm` the
    /// largest turn a step (rad).
    pub fn layouts(
        &self,
        start: [f64; 3],
        travel: f64,
        stride: f64,
        tm: f64,
    ) -> [GoalLayout; LAYOUTS] {
        let (dx, dy) = (self.x - start[0], self.y - start[1]);
        let distance = dx.hypot(dy);
        let bearing_forward = dy.atan2(dx) - start[2];
        let turn = wrap(self.yaw - start[2]);
        let step_length = MAX_SPEED_CHANGE * self.step_time;
        let make = |dirs: [f64; 3], merged: bool, bearing: f64, distance: f64| {
            let bearing = wrap(bearing);
            let final_turn = wrap(self.yaw - start[2] - bearing);
            let mut l = GoalLayout {
                merged,
                dirs,
                travel,
                bearing,
                final_turn,
                distance,
                stride,
                step_length,
                n1: 0,
                m: 0,
                n2: 0,
            };
            l.count_steps(tm);
            l
        };
        let pi = std::f64::consts::PI;
        let mut all = [
            make([1.0; 3], false, bearing_forward, distance),
            make([1.0; 3], true, bearing_forward, distance),
            make([-1.0; 3], false, bearing_forward + pi, distance),
            make([-1.0; 3], true, bearing_forward + pi, distance),
            // Near goals: creep forward while turning, come back walking backward, and the
            // mirror image.
            make([1.0, -1.0, -1.0], false, bearing_forward + pi, distance),
            make([-1.0, 1.0, 1.0], false, bearing_forward, distance),
            // On the spot: the turn creeping one way, then a walk back.
            make([1.0, -1.0, -1.0], false, turn, distance.max(2.0 * CREEP)),
            make([-1.0, 1.0, 1.0], false, turn, distance.max(2.0 * CREEP)),
            // On the spot: turn away, walk back past the start, turn back.
            make([1.0; 3], false, 0.5 * turn + pi, 0.1),
            make([1.0; 3], false, 0.5 * turn - pi, 0.1),
        ];
        all.sort_by_key(|l| l.steps());
        all
    }
}

/// How many layouts [`GoalCommand::layouts`] gives.
pub const LAYOUTS: usize = 10;

/// `angle` wrapped to `(-pi, pi]`.
pub fn wrap(angle: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let a = (angle + pi).rem_euclid(std::f64::consts::TAU) - pi;
    if a <= -pi {
        a + std::f64::consts::TAU
    } else {
        a
    }
}

/// One way to the goal (module docs): the parameters the goal solver moves (`bearing`,
/// `final_turn`, `distance`) and the step counts they need.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalLayout {
    /// Whether the turns are made on the walk's steps (else on creeps of their own).
    pub merged: bool,
    /// Direction of travel (`+1` forward, `-1` backward) of the first turn, the walk and the
    /// last turn.
    pub dirs: [f64; 3],
    /// The direction walked before the layout's first step (a regeneration's; 0 standing).
    pub travel: f64,
    /// Heading of the walk relative to the heading at its start (rad).
    pub bearing: f64,
    /// Turn from the walk's heading to the goal's (rad).
    pub final_turn: f64,
    /// Distance the walk's steps cover (m, sum of their lengths).
    pub distance: f64,
    /// Longest walking step (m).
    pub stride: f64,
    /// Largest change of a step's length from one step to the next (m): the velocity
    /// command's ramp times the step time.
    pub step_length: f64,
    /// Steps of the first turn (turn-walk-turn) or walk steps carrying it (merged).
    pub n1: usize,
    /// Walk steps.
    pub m: usize,
    /// Steps of the last turn, or walk steps carrying it.
    pub n2: usize,
}

/// Where the parts of an expanded layout are in its steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GoalSteps {
    /// The steps carrying the bearing (`start..end`).
    pub bearing: (usize, usize),
    /// The walk's steps.
    pub walk: (usize, usize),
    /// The steps carrying the final turn.
    pub last_turn: (usize, usize),
}

impl GoalLayout {
    /// The steps walked with the counts as they are (turn-arounds included, a
    /// regeneration's prefix not).
    pub fn steps(&self) -> usize {
        let reversals = self.reversals();
        if self.merged {
            self.m + reversals
        } else {
            self.n1 + self.m + self.n2 + reversals
        }
    }

    fn reversals(&self) -> usize {
        let mut prev = self.travel;
        let mut n = 0;
        for d in self.dirs {
            if prev != 0.0 && d != prev {
                n += 1;
            }
            prev = d;
        }
        n
    }

    /// The longest walk `m` steps of the ramp cover (m).
    pub fn reach(&self, m: usize) -> f64 {
        (0..m).map(|j| self.profile(j, m)).sum()
    }

    /// Length of walk step `j` of `m` before scaling: the ramp up and down, at most the
    /// stride (at least the creep).
    fn profile(&self, j: usize, m: usize) -> f64 {
        let up = self.step_length * (j + 1) as f64;
        let down = self.step_length * (m - j) as f64;
        up.min(down).min(self.stride).max(CREEP)
    }

    /// Sets the step counts for the parameters: each turn in steps of at most `tm` (rad), the
    /// fewest walk steps that cover the distance; the merged form needs a walk of at least
    /// `n1 + n2` steps (it is lengthened, and made turn-walk-turn's length otherwise).
    pub fn count_steps(&mut self, tm: f64) {
        let turns = |a: f64| (a.abs() / tm - 1e-9).ceil().max(0.0) as usize;
        self.n1 = turns(self.bearing);
        self.n2 = turns(self.final_turn);
        let mut m = 1;
        while self.reach(m) < self.distance && m < super::MAX_STEPS {
            m += 1;
        }
        if self.merged {
            m = m.max(self.n1 + self.n2).max(2);
        } else if self.n1 == 0 && self.n2 == 0 && m == 1 {
            // The bearing and the final turn need steps of their own to be moved apart.
            self.n2 = 1;
        }
        self.m = m;
    }

    /// Expands the layout after `out`'s steps so far (a regeneration's prefix), pushing
    /// onto `out.steps`; where its parts are.
    pub fn expand_into(
        &self,
        goal: &GoalCommand,
        at: &Expansion,
        out: &mut WalkCommand,
    ) -> GoalSteps {
        let k = at.time_constant;
        let steady = goal.steady();
        let width = at.foot_separation;
        let mut travel = self.travel;
        let creep = |dir: f64, turn: f64| {
            let (l, v) = steady.steady_step(k, dir * CREEP / goal.step_time);
            StepCommand::new(l, width, v).with_turn(turn)
        };
        let mut reverse = |out: &mut WalkCommand, dir: f64| {
            if travel != 0.0 && dir != travel {
                out.steps.push(
                    StepCommand::new(travel * CREEP, width, 0.0)
                        .with_apex_offset(-travel * TURN_AROUND_OFFSET),
                );
            }
            travel = dir;
        };
        let mut parts = GoalSteps::default();
        let (n1, n2) = (self.n1, self.n2);
        if !self.merged && n1 > 0 {
            reverse(out, self.dirs[0]);
            let start = out.steps.len();
            for _ in 0..n1 {
                out.steps
                    .push(creep(self.dirs[0], self.bearing / n1 as f64));
            }
            parts.bearing = (start, out.steps.len());
        }
        reverse(out, self.dirs[1]);
        let start = out.steps.len();
        let m = self.m;
        let reach = self.reach(m);
        let scale = if reach > 0.0 {
            self.distance / reach
        } else {
            0.0
        };
        for j in 0..m {
            let length = (self.profile(j, m) * scale).max(CREEP);
            let (l, v) = steady.steady_step(k, self.dirs[1] * length / goal.step_time);
            let mut turn = 0.0;
            if self.merged && j < n1 {
                turn += self.bearing / n1 as f64;
            }
            if self.merged && j >= m - n2 {
                turn += self.final_turn / n2 as f64;
            }
            out.steps
                .push(StepCommand::new(l, width, v).with_turn(turn));
        }
        parts.walk = (start, out.steps.len());
        if self.merged {
            parts.bearing = (start, start + n1.max(1));
            parts.last_turn = (out.steps.len() - n2.max(1), out.steps.len());
        } else {
            if n1 == 0 {
                parts.bearing = (start, start + 1);
                out.steps[start].turn += self.bearing;
            }
            if n2 > 0 {
                reverse(out, self.dirs[2]);
                let start = out.steps.len();
                for _ in 0..n2 {
                    out.steps
                        .push(creep(self.dirs[2], self.final_turn / n2 as f64));
                }
                parts.last_turn = (start, out.steps.len());
            } else {
                let last = out.steps.len() - 1;
                parts.last_turn = (last, last + 1);
                out.steps[last].turn += self.final_turn;
            }
        }
        parts
    }
}

/// The prefix of a goal walked from a regeneration: the step in progress as planned (turning
/// by `turn`, rad), then the speed walked ramped down to the creep (module docs). Pushes onto
/// `out.steps` (cleared first); returns the direction walked at its end (0 standing).
pub fn expand_prefix(goal: &GoalCommand, at: &Expansion, turn: f64, out: &mut WalkCommand) -> f64 {
    out.first_swing = at.first_swing;
    out.steps.clear();
    let Some((length, apex)) = at.in_progress else {
        return 0.0;
    };
    out.steps
        .push(StepCommand::new(length, at.foot_separation, apex).with_turn(turn));
    let travel = if length != 0.0 {
        length.signum()
    } else {
        at.start_speed.signum()
    };
    let steady = goal.steady();
    let creep_speed = CREEP / goal.step_time;
    let mut speed = at.start_speed.abs();
    while speed > creep_speed + MAX_SPEED_CHANGE && out.steps.len() < 16 {
        speed -= MAX_SPEED_CHANGE;
        let (l, v) = steady.steady_step(at.time_constant, travel * speed);
        out.steps.push(StepCommand::new(l, at.foot_separation, v));
    }
    travel
}

/// Steps of the detour a goal near the start takes when no layout reaches it from there.
pub const DETOUR_STEPS: usize = 3;

/// Length of a detour step (m, backward).
pub const DETOUR_LENGTH: f64 = 0.1;

/// A detour (module docs): [`DETOUR_STEPS`] steps of [`DETOUR_LENGTH`] backward, pushed onto
/// `out.steps`, so that the layouts start from a pose the goal is ahead of; the distance
/// walked along the heading (m, negative).
pub fn expand_detour(goal: &GoalCommand, at: &Expansion, out: &mut WalkCommand) -> f64 {
    let steady = goal.steady();
    for _ in 0..DETOUR_STEPS {
        let (l, v) = steady.steady_step(at.time_constant, -DETOUR_LENGTH / goal.step_time);
        out.steps.push(StepCommand::new(l, at.foot_separation, v));
    }
    -(DETOUR_STEPS as f64) * DETOUR_LENGTH
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::Side;
    use crate::stage1::StepLimits;

    fn at() -> Expansion {
        Expansion {
            time_constant: 0.28,
            limits: StepLimits::default(),
            foot_separation: 0.19,
            first_swing: Side::Left,
            start_speed: 0.0,
            in_progress: None,
        }
    }

    #[test]
    fn validation_names_the_keyword_value_and_range() {
        assert!(GoalCommand::new(3.0, -4.0, 1.0).validate().is_ok());
        let e = GoalCommand::new(8.0, 7.0, 0.0).validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "goal command: hypot(x, y) = {} is invalid: expected a number in [0, 10] (the goal's distance from the world origin, m)",
                8f64.hypot(7.0)
            )
        );
        let e = GoalCommand::new(f64::NAN, 0.0, 0.0).validate().unwrap_err();
        assert_eq!(
            e.to_string(),
            "goal command: x = NaN is invalid: expected a number in [-10, 10]"
        );
        let e = GoalCommand::new(0.0, 0.0, f64::INFINITY)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("yaw = inf"), "{e}");
        let e = GoalCommand::new(1.0, 0.0, 0.0)
            .with_max_speed(0.0)
            .validate()
            .unwrap_err();
        assert!(e.to_string().contains("max_speed = 0"), "{e}");
    }

    #[test]
    fn layouts_cover_the_distance_and_the_turns() {
        let g = GoalCommand::new(2.0, 2.0, -1.0);
        let at = at();
        let stride = g.stride(&at);
        let tm = TURN_MARGIN * at.limits.max_turn;
        for l in g.layouts([0.0; 3], 0.0, stride, tm) {
            assert!(l.reach(l.m) >= l.distance - 1e-12);
            let mut out = WalkCommand::uniform(0, 0.0, 0.0, 0.0);
            let parts = l.expand_into(&g, &at, &mut out);
            assert_eq!(out.steps.len(), l.steps(), "{l:?}");
            let turned: f64 = out.steps.iter().map(|s| s.turn).sum();
            assert!((wrap(turned) - wrap(g.yaw)).abs() < 1e-12, "{l:?}");
            let walked: f64 = out.steps[parts.walk.0..parts.walk.1]
                .iter()
                .map(|s| s.length.abs())
                .sum();
            assert!((walked - l.distance).abs() < 1e-12, "{walked} {l:?}");
            assert!(out
                .steps
                .iter()
                .all(|s| s.turn.abs() <= TURN_MARGIN * at.limits.max_turn + 1e-12
                    && s.length.abs() <= stride + 1e-12));
        }
        assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap(-std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
    }
}
