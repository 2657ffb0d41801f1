//! The heading of a walk: how the turns of the steps take the plan from its path coordinates
//! to the world.
//!
//! Stage 1 plans the sagittal chain along `x` and the coronal chain along `y` of *path
//! coordinates*: the walk unrolled so that every step lies along `x` of the previous support
//! foot (paper 3.2 A and B applied per step, in that foot's frame). Each support `s` has a
//! map `M_s(p) = R(yaw_s) p + shift_s` to the world, with `yaw_s` the foot's heading: the
//! foot placed by step `j = s - 1` is at `M_{s-1}` of its path position, and
//! `yaw_s = yaw_{s-1} + turn_j`, so the step is `length` along the previous foot's heading,
//! its lateral placement across it, and the new foot turned by `turn` relative to it.
//! `M_s` is `M_{s-1}` rotated by `turn_j` about that foot (the foot is at the same world
//! place under both). The capture and closing steps do not turn.
//!
//! The world references:
//! * footsteps: `M_{s-1}` of the path position, heading `yaw_s`;
//! * ZMP: eq. (12) in path coordinates (the LIPM support point) mapped by the map of the
//!   support in contact (`M_s` from the exchange onto `s`), so that it stays the same point
//!   of the same sole; the filter of [`super::references`] runs on the world points, which
//!   keeps its convex-combination argument;
//! * CoM: the path CoM mapped by a map that turns continuously: around the exchange onto `s`,
//!   from the middle of the single support before it to the middle of the one after, the
//!   map is `M_{s-1}` rotated about foot `s` by `turn_j σ(t)`, `σ` the quintic of the feet
//!   ([`super::references::quintic`], C2 with zero rate and acceleration at both ends), so
//!   that the CoM is C2 in the world and its heading turns with the feet.
//!
//! A plan without turns (every `turn` 0, a standing start or a support foot of yaw 0) skips
//! the mapping, so that a straight walk is exactly what it was before turning existed.
//!
//! # From a turned support (a regeneration)
//! A regenerated plan continues the path coordinates of the plan that placed its support foot
//! (each [`Footstep`](super::Footstep) keeps its path point, [`Footstep::path`](super::Footstep::path), which with its pose gives
//! that plan's map, [`Stage1State::support_map`]), and the pendulum's state is taken there,
//! so that the support foot's heading is `x`, the walking line (and every `lateral_target`)
//! `y = 0` as before, and the steps chain from the support's map as in a new walk; the
//! pivot segments of a regenerated pattern are then in one system of path coordinates. At the
//! connection the old plan's CoM may be inside a turn window, under a turning map, where the
//! new plan's map is still: [`ComBlend`] adds a translation that keeps the world CoM's
//! position, velocity and acceleration at the connection and is gone, C2, when the first turn
//! window of the new plan begins. The swing foot's yaw turns from its state at the connection
//! ([`super::references::swing_yaw_from`]).

use super::origin::{Origin, Stage1State};
use super::output::Stage1Plan;
use super::plan::{Planner, SupportScratch};
use super::references::{eval_polynomial, quintic, quintic_to_rest};
use crate::command::WalkCommand;
use crate::footprint::world_from_step;

/// `R(yaw) p` (a rotation about world z).
pub(super) fn rotate(yaw: f64, p: [f64; 2]) -> [f64; 2] {
    rotate_by(yaw.sin_cos(), p)
}

/// `R(yaw) p` from `yaw.sin_cos()`, for a yaw that rotates several points.
fn rotate_by((s, c): (f64, f64), p: [f64; 2]) -> [f64; 2] {
    [c * p[0] - s * p[1], s * p[0] + c * p[1]]
}

/// The map of support `sp` applied to a path point.
pub(super) fn to_world(sp: &SupportScratch, p: [f64; 2]) -> [f64; 2] {
    let r = rotate_by(sp.yaw_sin_cos, p);
    [r[0] + sp.shift[0], r[1] + sp.shift[1]]
}

/// A path point, velocity and acceleration mapped to the world by a map turning at the rate
/// `yaw'` and acceleration `yaw''` about the path point `pivot` (world `pivot_world`):
/// `c_w = pivot_world + R(yaw) (c - pivot)`, differentiated twice (`J` the quarter turn,
/// `R' = yaw' J R`).
pub(super) fn turning_map(
    (yaw, rate, acc): (f64, f64, f64),
    pivot: [f64; 2],
    pivot_world: [f64; 2],
    (c, v, a): ([f64; 2], [f64; 2], [f64; 2]),
) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let j = |p: [f64; 2]| [-p[1], p[0]];
    let sc = yaw.sin_cos();
    let d = rotate_by(sc, [c[0] - pivot[0], c[1] - pivot[1]]);
    let rv = rotate_by(sc, v);
    let ra = rotate_by(sc, a);
    let (jd, jrv) = (j(d), j(rv));
    let pos = [pivot_world[0] + d[0], pivot_world[1] + d[1]];
    let vel = [rv[0] + rate * jd[0], rv[1] + rate * jd[1]];
    let accel = [
        ra[0] + 2.0 * rate * jrv[0] + acc * jd[0] - rate * rate * d[0],
        ra[1] + 2.0 * rate * jrv[1] + acc * jd[1] - rate * rate * d[1],
    ];
    (pos, vel, accel)
}

/// The CoM map at time `t` within the turn window of support `s >= 1`: `(yaw, yaw', yaw'')`,
/// the pivot (foot `s`'s path point) and its world point.
pub(super) fn window_map(
    sup: &[SupportScratch],
    s: usize,
    t: f64,
) -> ((f64, f64, f64), [f64; 2], [f64; 2]) {
    let (prev, cur) = (&sup[s - 1], &sup[s]);
    let (b0, b1) = turn_window(sup, s);
    let turn = cur.yaw - prev.yaw;
    let d = b1 - b0;
    let yaw = if d > 0.0 {
        let (q, dq, ddq) = quintic((t - b0) / d);
        (prev.yaw + turn * q, turn * dq / d, turn * ddq / (d * d))
    } else if t >= b1 {
        (cur.yaw, 0.0, 0.0)
    } else {
        (prev.yaw, 0.0, 0.0)
    };
    let pivot = [cur.x, cur.y];
    (yaw, pivot, to_world(cur, pivot))
}

/// The turn window of support `s >= 1` (s): from the middle of the single support before the
/// exchange onto `s` to the middle of the one after (windows of consecutive supports abut).
pub(super) fn turn_window(sup: &[SupportScratch], s: usize) -> (f64, f64) {
    let e = sup[s].exchange;
    (e - 0.5 * sup[s - 1].t_ss, e + 0.5 * sup[s].t_ss)
}

impl Planner {
    /// The heading and map of every support (module docs), from support 0's: the identity
    /// from standing; for a regeneration, the support foot's map in the plan that placed it
    /// ([`Stage1State::support_map`], in whose path coordinates the state's pendulum is).
    pub(super) fn headings(
        &self,
        command: &WalkCommand,
        origin: Origin<'_>,
        plan: &mut Stage1Plan,
    ) {
        let n = command.steps.len();
        let sup = &mut plan.supports;
        match origin {
            Origin::Standing => {
                sup[0].yaw = 0.0;
                sup[0].yaw_sin_cos = (0.0, 1.0);
                sup[0].shift = [0.0; 2];
                sup[0].world = [sup[0].x, sup[0].y];
            }
            Origin::Moving { state, .. } => {
                let (yaw, shift) = state.support_map();
                sup[0].yaw = yaw;
                sup[0].yaw_sin_cos = yaw.sin_cos();
                sup[0].world = [state.support.position.x, state.support.position.y];
                sup[0].shift = shift;
            }
        }
        for s in 1..sup.len() {
            let turn = if s <= n {
                command.steps[s - 1].turn
            } else {
                0.0
            };
            let prev = sup[s - 1];
            let p = [sup[s].x, sup[s].y];
            // The step in the previous support foot's frame, placed in the world.
            let step = nalgebra::Point3::new(p[0] - prev.x, p[1] - prev.y, 0.0);
            let world = world_from_step(prev.world[0], prev.world[1], prev.yaw) * step;
            let yaw = prev.yaw + turn;
            sup[s].yaw_sin_cos = yaw.sin_cos();
            let r = rotate_by(sup[s].yaw_sin_cos, p);
            sup[s].yaw = yaw;
            sup[s].world = [world.x, world.y];
            sup[s].shift = [world.x - r[0], world.y - r[1]];
        }
    }

    /// The CoM blend of a regeneration ([`ComBlend`]): the difference between the CoM in the
    /// world (`state.world_com`) and the pendulum's path state under the support's map, in
    /// position, velocity and acceleration, removed by the start of the first turn window
    /// (half the remaining single support). `None` when the difference is round-off (under
    /// 1e-9 in every component: a walk that was not turning at the connection), so that such a
    /// regeneration is what it was before.
    pub(crate) fn com_blend(&self, state: &Stage1State, plan: &Stage1Plan) -> Option<ComBlend> {
        let k2 = self.lipm().time_constant().powi(2);
        let sup = plan.supports.first()?;
        let own = turning_map(
            (sup.yaw, 0.0, 0.0),
            [0.0; 2],
            to_world(sup, [0.0; 2]),
            (
                state.com,
                state.com_velocity,
                [
                    (state.com[0] - state.pivot[0]) / k2,
                    (state.com[1] - state.pivot[1]) / k2,
                ],
            ),
        );
        let [p, v, a] = state.world_com;
        let delta = [
            [p[0] - own.0[0], v[0] - own.1[0], a[0] - own.2[0]],
            [p[1] - own.0[1], v[1] - own.1[1], a[1] - own.2[1]],
        ];
        if !delta.iter().flatten().any(|d| !(d.abs() < 1e-9)) {
            return None;
        }
        let duration = 0.5 * sup.t_ss;
        if !(duration > 0.0) {
            return None;
        }
        let d2 = duration * duration;
        let axis = |d: [f64; 3]| quintic_to_rest(d[0], d[1] * duration, d[2] * d2, 0.0);
        Some(ComBlend {
            t0: state.time,
            duration,
            coefficients: [axis(delta[0]), axis(delta[1])],
        })
    }
}

impl Stage1State {
    /// The support foot's map from the path coordinates of the plan that placed it to the
    /// world, `world = R(yaw) p + shift`: its yaw, and the shift that takes its path point
    /// ([`Footstep::path`](super::Footstep::path)) to its sole. `(0, [0, 0])` exactly for a walk without turns.
    pub fn support_map(&self) -> (f64, [f64; 2]) {
        let f = &self.support;
        let r = rotate(f.yaw, f.path);
        (f.yaw, [f.position.x - r[0], f.position.y - r[1]])
    }
}

/// A translation added to the CoM of a regenerated plan from the connection on, so that the
/// world CoM keeps its position, velocity and acceleration there (C2) when the walk being
/// continued was inside a turn window: the old CoM was the path CoM under a turning map (the
/// `yaw'` and `yaw''` terms of the turn window's map), the new plan's map is still at the
/// connection. Per axis the quintic from the difference `(dp, dv, da)` at `t0` to rest at 0
/// after `duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComBlend {
    t0: f64,
    duration: f64,
    coefficients: [[f64; 7]; 2],
}

impl ComBlend {
    /// `(c, v, a)` with the blend at `t` added.
    pub(super) fn add(
        &self,
        t: f64,
        (c, v, a): ([f64; 2], [f64; 2], [f64; 2]),
    ) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let s = (t - self.t0) / self.duration;
        if !(0.0..1.0).contains(&s) {
            return (c, v, a);
        }
        let d = self.duration;
        let (x, vx, ax) = eval_polynomial(&self.coefficients[0], s);
        let (y, vy, ay) = eval_polynomial(&self.coefficients[1], s);
        (
            [c[0] + x, c[1] + y],
            [v[0] + vx / d, v[1] + vy / d],
            [a[0] + ax / (d * d), a[1] + ay / (d * d)],
        )
    }
}

/// Whether any support of the plan is turned (else the path coordinates are the world's).
pub(super) fn turns(plan: &Stage1Plan) -> bool {
    plan.supports.iter().any(|sp| sp.yaw != 0.0)
}
