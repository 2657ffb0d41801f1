//! The goal solver: a goal command's layouts ([`crate::command::goal`]) moved onto the goal
//! with the planned footsteps.
//!
//! A layout's steps are expanded into the workspace and planned like a velocity command's
//! (stage 1 with the repairs of [`super::feasible`]). After each plan the two final soles'
//! mid-point `P` and heading `psi` are compared with the goal `G`, `psi_g`; while they miss
//! by more than [`POSITION_TOLERANCE`] or [`YAW_TOLERANCE`], one Newton step moves the three
//! parameters of the layout: the bearing `b` (the turn of the steps before the walk), the
//! final turn `c` and the walked distance `d`. Their effect on the footsteps is known to
//! first order from the heading maps of stage 1 ([`crate::stage1`]'s `heading`): a change
//! `delta` of step `j`'s turn rotates every later footstep about the foot that step places,
//! `F_j`, so `dP/d(turn_j) = J (P - F_j)` (`J` the quarter turn); a longer step `j`
//! translates every later footstep along the heading it is taken in, `h_j`; the heading is
//! the sum of the turns. With the turn spread evenly over the bearing steps `B` and the final
//! turn steps `C`, and the distance over the walk's steps in proportion to their lengths:
//!
//! `psi_g - psi = db + dc`, `G - P = (sum_W l_j / D) h_j dd + mean_B J (P - F_j) db + mean_C J (P - F_j) dc`,
//!
//! solved for `(dd, db)` with `dc` from the first equation. The lateral placements of the
//! limit cycle change a little with the step lengths (second order), which the next step
//! takes up; it converges in two to four plans. A layout whose moved steps leave the limits
//! (a turn beyond `max_turn`, a step beyond the stride or below the creep) is expanded again
//! with the counts the new parameters need; a layout that stage 1 refuses beyond repair, or
//! that does not converge in [`MAX_ITERATIONS`] plans, gives way to the next one (more
//! steps, reported as [`AdjustmentReason::ExtraSteps`]).

// The checks are written `!(x > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::feasible::report;
use super::{Generator, Workspace};
use crate::command::goal::{
    expand_detour, expand_prefix, wrap, GoalCommand, GoalLayout, GoalSteps, LAYOUTS, MAX_GOAL_TURN,
    TURN_MARGIN,
};
use crate::command::velocity::{Expansion, CREEP};
use crate::command::{Adjustment, AdjustmentReason, Side};
use crate::stage1::PlanError;
use crate::Error;

/// The final soles' mid-point counts as on the goal within this distance (m).
pub const POSITION_TOLERANCE: f64 = 1e-4;

/// The final heading counts as the goal's within this (rad).
pub const YAW_TOLERANCE: f64 = 1e-6;

/// Most plans per layout.
pub const MAX_ITERATIONS: usize = 16;

/// The state of a goal being solved, kept in the workspace between plans.
#[derive(Debug, Clone, Copy)]
pub(super) struct GoalSolver {
    goal: GoalCommand,
    at: Expansion,
    /// Steps before the layout (a regeneration's prefix, or the detour).
    prefix: usize,
    /// Steps of the walk before the command's (a regeneration's).
    steps_before: usize,
    /// The command's own adjustments (kept when a layout is expanded again).
    kept: usize,
    /// Those of the command before any layout's (kept when the next layout is tried).
    kept_command: usize,
    layouts: [GoalLayout; LAYOUTS],
    /// The layout in use.
    index: usize,
    layout: GoalLayout,
    parts: GoalSteps,
    iterations: usize,
    /// Largest turn a step of a new expansion (rad).
    turn_limit: f64,
    /// Its value for a new layout (rad).
    first_turn_limit: f64,
    /// Whether the detour was taken (`command::goal` module docs).
    detoured: bool,
    /// The last prefix step's direction of travel (0 standing).
    travel: f64,
    /// The stride the layouts start with (m).
    stride: f64,
    /// The best miss of any plan (m, rad), for the error.
    best: (f64, f64),
    why: &'static str,
}

/// What a plan of a goal's steps leads to.
pub(super) enum GoalProgress {
    /// Not a goal, or the plan ends on it.
    Done,
    /// The steps were moved in place: plan again.
    Moved,
    /// The steps were expanded anew (another layout, or other counts): plan again, the
    /// repairs starting over.
    Expanded,
    /// No layout reaches the goal.
    Failed(Error),
}

/// Where a regeneration's goal starts: the support foot's world pose at the connection
/// (`x`, `y`, yaw) and the planned turn of the step in progress (rad).
pub(super) type GoalOrigin = ([f64; 3], f64);

impl Generator {
    /// Expands `goal` into the workspace (its first layout; the solver in `ws.goal`).
    /// `start` is the speed walked and the step in progress of a regeneration, whose
    /// `ws.goal_origin` is set; `steps_before` the steps walked before it.
    pub(super) fn expand_goal(
        &self,
        ws: &mut Workspace,
        goal: &GoalCommand,
        side: Side,
        start: (f64, Option<(f64, f64)>),
        steps_before: usize,
    ) -> Result<(), Error> {
        goal.validate().map_err(PlanError::Command)?;
        let at = self.expansion(side, start);
        let stride = goal.stride(&at);
        if let Some(v) = goal.max_speed {
            let robot = at.limits.max_stride / goal.step_time;
            if v > robot {
                report(
                    &mut ws.adjustments,
                    Adjustment::command(
                        "max_speed",
                        v,
                        robot,
                        AdjustmentReason::Limit("max_stride / step_time"),
                    ),
                );
            }
        }
        let (origin, turn) = ws.goal_origin.unwrap_or(([0.0; 3], 0.0));
        let travel = expand_prefix(goal, &at, turn, &mut ws.walk);
        // The prefix's end, roughly: its steps along the heading of the step in progress.
        let heading = origin[2] + turn;
        let walked: f64 = ws.walk.steps.iter().map(|s| s.length).sum();
        let start = [
            origin[0] + walked * heading.cos(),
            origin[1] + walked * heading.sin(),
            heading,
        ];
        let prefix = ws.walk.steps.len();
        let turn_limit = (TURN_MARGIN * at.limits.max_turn).min(MAX_GOAL_TURN);
        let layouts = goal.layouts(start, travel, stride, turn_limit);
        self.check_steps(steps_before + prefix + layouts[0].steps())?;
        let mut solver = GoalSolver {
            goal: *goal,
            at,
            prefix,
            steps_before,
            kept: ws.adjustments.len(),
            kept_command: ws.adjustments.len(),
            layouts,
            index: 0,
            layout: layouts[0],
            parts: GoalSteps::default(),
            iterations: 0,
            turn_limit,
            first_turn_limit: turn_limit,
            detoured: false,
            travel,
            stride,
            best: (f64::INFINITY, f64::INFINITY),
            why: "no layout was planned",
        };
        solver.expand(ws);
        ws.goal = Some(solver);
        Ok(())
    }

    /// After a plan of the workspace's steps: done when they are not a goal's or end on it,
    /// else one Newton step (module docs) or the next layout.
    pub(super) fn goal_progress(&self, ws: &mut Workspace) -> GoalProgress {
        let Some(mut solver) = ws.goal else {
            return GoalProgress::Done;
        };
        let progress = solver.step(self, ws);
        ws.goal = Some(solver);
        progress
    }

    /// After stage 1 refused the steps beyond repair: the next layout, if any (`true`).
    pub(super) fn goal_next(&self, ws: &mut Workspace) -> bool {
        let Some(mut solver) = ws.goal else {
            return false;
        };
        solver.why = "stage 1 refused its steps beyond repair";
        let next = solver.next(self, ws);
        ws.goal = Some(solver);
        next
    }

    /// After stage 2 failed on a goal's walk: its walking steps at most 0.8 times as long
    /// (more of them) from the next plan on, reported; whether there was a stride to shorten.
    pub(super) fn goal_slow_down(&self, ws: &mut Workspace) -> bool {
        let Some(mut solver) = ws.goal else {
            return false;
        };
        let asked = solver.layout.stride;
        let stride = 0.8 * asked;
        if stride < 2.0 * CREEP {
            return false;
        }
        for l in solver.layouts.iter_mut().chain([&mut solver.layout]) {
            l.stride = stride;
        }
        ws.adjustments.truncate(solver.kept);
        report(
            &mut ws.adjustments,
            Adjustment::command("stride", asked, stride, AdjustmentReason::Reach),
        );
        solver.kept = ws.adjustments.len();
        solver.recount();
        solver.iterations = 0;
        solver.expand(ws);
        ws.goal = Some(solver);
        true
    }
}

impl Generator {
    /// After stage 1 found the soles of a goal's steps overlapping: a merged layout from
    /// standing gives way to the next one; any other turns at most 0.75 times as much a step
    /// (more steps), reported; whether there is a layout to plan.
    pub(super) fn goal_turn_less(&self, ws: &mut Workspace) -> bool {
        let Some(mut solver) = ws.goal else {
            return false;
        };
        let turned = self.goal_turn_less_solver(&mut solver, ws);
        ws.goal = Some(solver);
        turned
    }

    /// [`Generator::goal_turn_less`] on `solver` (the workspace's, taken out of it).
    fn goal_turn_less_solver(&self, solver: &mut GoalSolver, ws: &mut Workspace) -> bool {
        if solver.layout.merged && solver.prefix == 0 {
            // Turning on the walk's long strides from standing: the creeps of turn-walk-turn
            // turn instead (turning less on the strides would lengthen the walk to carry the
            // turns). From a running walk the merged layout turns less instead: there the
            // creeps right after the ramp down left the filter 2 to 4 mm off (measured on
            // `tests/goal.rs`'s walker goals), the merged walk within 1.6 mm.
            solver.why = "its soles overlapped turning on the walk's strides";
            return solver.next(self, ws);
        }
        let asked = solver.turn_limit;
        solver.turn_limit *= 0.75;
        if solver.turn_limit < 0.05 || solver.layout.n1 + solver.layout.n2 == 0 {
            solver.why = "its soles overlapped however little it turned";
            return solver.next(self, ws);
        }
        ws.adjustments.truncate(solver.kept);
        report(
            &mut ws.adjustments,
            Adjustment::command(
                "turn",
                asked,
                solver.turn_limit,
                AdjustmentReason::SolesOverlap,
            ),
        );
        solver.kept = ws.adjustments.len();
        solver.recount();
        solver.iterations = 0;
        solver.expand(ws);
        true
    }
}

/// Whether the two soles of `plan` are apart at every sample (a positive
/// [`crate::footprint::Sole::gap`], the soles as rotated rectangles).
fn soles_apart(g: &Generator, plan: &crate::stage1::Stage1Plan) -> bool {
    let cfg = g.planner.config();
    let sole = crate::footprint::Sole {
        length: cfg.sole_length,
        width: cfg.sole_width,
    };
    let pose = |p: &crate::math::Vec3, yaw: &[f64; 3]| crate::footprint::SolePose {
        x: p.x,
        y: p.y,
        yaw: yaw[0],
    };
    (0..plan.len()).all(|k| {
        let l = pose(&plan.left_foot[k], &plan.left_foot_yaw[k]);
        let r = pose(&plan.right_foot[k], &plan.right_foot_yaw[k]);
        sole.gap(&l, &r) > 0.0
    })
}

impl GoalSolver {
    /// Expands the layout in use after the prefix, the repairs' adjustments dropped.
    fn expand(&mut self, ws: &mut Workspace) {
        ws.walk.steps.truncate(self.prefix);
        ws.adjustments.truncate(self.kept);
        let layout = self.layout;
        self.parts = layout.expand_into(&self.goal, &self.at, &mut ws.walk);
    }

    /// The counts of the layout in use for its parameters as moved.
    fn recount(&mut self) {
        self.layout.count_steps(self.turn_limit);
    }

    /// Whether the layout in use fits the generator's `max_steps` after what comes before.
    fn fits(&self, g: &Generator) -> bool {
        g.check_steps(self.steps_before + self.prefix + self.layout.steps())
            .is_ok()
    }

    /// The next layout expanded (`true`), or none left (after the detour).
    fn next(&mut self, g: &Generator, ws: &mut Workspace) -> bool {
        if self.index + 1 >= LAYOUTS && !self.detoured && self.travel == 0.0 {
            // From standing: the detour, and the layouts again from its end.
            self.detoured = true;
            ws.walk.steps.truncate(self.prefix);
            let walked = expand_detour(&self.goal, &self.at, &mut ws.walk);
            self.prefix = ws.walk.steps.len();
            self.layouts =
                self.goal
                    .layouts([walked, 0.0, 0.0], -1.0, self.stride, self.first_turn_limit);
            self.index = 0;
            self.layout = self.layouts[0];
            if !self.fits(g) {
                return false;
            }
            self.turn_limit = self.first_turn_limit;
            self.kept = self.kept_command;
            self.iterations = 0;
            self.expand(ws);
            return true;
        }
        while self.index + 1 < LAYOUTS {
            self.index += 1;
            let stride = self.layout.stride;
            self.layout = GoalLayout {
                stride,
                ..self.layouts[self.index]
            };
            self.turn_limit = self.first_turn_limit;
            self.kept = self.kept_command;
            self.recount();
            if !self.fits(g) {
                continue;
            }
            self.iterations = 0;
            self.expand(ws);
            return true;
        }
        false
    }

    /// One Newton step after a plan (module docs).
    fn step(&mut self, g: &Generator, ws: &mut Workspace) -> GoalProgress {
        let fs = &ws.plan.footsteps;
        let n = fs.len();
        let (a, b) = (fs[n - 2], fs[n - 1]);
        let p = [
            0.5 * (a.position.x + b.position.x),
            0.5 * (a.position.y + b.position.y),
        ];
        let yaw = 0.5 * (a.yaw + b.yaw);
        let e = [self.goal.x - p[0], self.goal.y - p[1]];
        let ey = wrap(self.goal.yaw - yaw);
        let miss = (e[0].hypot(e[1]), ey.abs());
        if miss.0 + miss.1 < self.best.0 + self.best.1 {
            self.best = miss;
        }
        if miss.0 < POSITION_TOLERANCE && miss.1 < YAW_TOLERANCE {
            if !soles_apart(g, &ws.plan) {
                // Stage 1 checks 17 points of each swing; the samples between them too.
                return if g.goal_turn_less_solver(self, ws) {
                    GoalProgress::Expanded
                } else {
                    self.next_or_fail(g, ws)
                };
            }
            if self.index > 0 {
                let first = self.prefix + self.layouts[0].steps();
                let used = ws.walk.steps.len();
                if used > first {
                    report(
                        &mut ws.adjustments,
                        Adjustment::command(
                            "steps",
                            first as f64,
                            used as f64,
                            AdjustmentReason::ExtraSteps,
                        ),
                    );
                }
            }
            return GoalProgress::Done;
        }
        self.iterations += 1;
        if self.iterations > MAX_ITERATIONS {
            self.why = "its steps did not converge onto the goal";
            return self.next_or_fail(g, ws);
        }
        let perp = |f: usize| {
            let q = &fs[f].position;
            [-(p[1] - q.y), p[0] - q.x]
        };
        let mean = |(s, t): (usize, usize)| {
            let mut m = [0.0; 2];
            for j in s..t {
                let d = perp(j + 2);
                m[0] += d[0] / (t - s) as f64;
                m[1] += d[1] / (t - s) as f64;
            }
            m
        };
        let (jb, jc) = (mean(self.parts.bearing), mean(self.parts.last_turn));
        let steps = &ws.walk.steps;
        let (w0, w1) = self.parts.walk;
        let distance: f64 = steps[w0..w1].iter().map(|s| s.length.abs()).sum();
        let mut jd = [0.0; 2];
        let along = |j: usize, share: f64, jd: &mut [f64; 2]| {
            let dir = steps[j.min(steps.len() - 1)].length.signum();
            let h = fs[j + 1].yaw;
            jd[0] += share * dir * h.cos();
            jd[1] += share * dir * h.sin();
        };
        for (j, s) in steps.iter().enumerate().take(w1).skip(w0) {
            along(j, s.length.abs() / distance, &mut jd);
        }
        if w1 == steps.len() {
            // The capture step repeats the last step's length.
            along(w1, steps[w1 - 1].length.abs() / distance, &mut jd);
        }
        let rhs = [e[0] - jc[0] * ey, e[1] - jc[1] * ey];
        let col = [jb[0] - jc[0], jb[1] - jc[1]];
        let det = jd[0] * col[1] - jd[1] * col[0];
        if !(det.abs() > 1e-9) {
            self.why = "its turns and distance could not move the final soles (singular)";
            return self.next_or_fail(g, ws);
        }
        let mut dd = (rhs[0] * col[1] - rhs[1] * col[0]) / det;
        let mut db = (jd[0] * rhs[1] - jd[1] * rhs[0]) / det;
        let mut dc = ey - db;
        // A damped step: at most half a radian of turn and a metre of walk at once.
        let damp = 1.0_f64
            .min(0.5 / db.abs().max(1e-300))
            .min(0.5 / dc.abs().max(1e-300))
            .min(1.0 / dd.abs().max(1e-300));
        dd *= damp;
        db *= damp;
        dc *= damp;
        let l = &mut self.layout;
        l.bearing += db;
        l.final_turn += dc;
        l.distance = distance + dd;
        let scale = l.distance / distance;
        let max_turn = self.at.limits.max_turn;
        let stride = l.stride;
        let steps = &mut ws.walk.steps;
        let mut inside = l.distance > 0.0;
        for s in &mut steps[w0..w1] {
            s.length *= scale;
            s.apex_velocity *= scale;
            inside &= s.length.abs() >= CREEP * (1.0 - 1e-9) && s.length.abs() <= stride;
        }
        let spread = |steps: &mut [crate::command::StepCommand], (s, t): (usize, usize), d: f64| {
            let mut ok = true;
            for step in &mut steps[s..t] {
                step.turn += d / (t - s) as f64;
                ok &= step.turn.abs() <= max_turn;
            }
            ok
        };
        inside &= spread(steps, self.parts.bearing, db);
        inside &= spread(steps, self.parts.last_turn, dc);
        if inside {
            return GoalProgress::Moved;
        }
        // Other counts for the moved parameters.
        if !(l.distance > 0.0) {
            self.why = "it would have to walk a negative distance";
            return self.next_or_fail(g, ws);
        }
        self.recount();
        if !self.fits(g) {
            self.why = "its moved steps left the robot's limits";
            return self.next_or_fail(g, ws);
        }
        self.expand(ws);
        GoalProgress::Expanded
    }

    fn next_or_fail(&mut self, g: &Generator, ws: &mut Workspace) -> GoalProgress {
        if self.next(g, ws) {
            return GoalProgress::Expanded;
        }
        GoalProgress::Failed(
            PlanError::GoalNotReached {
                x: self.goal.x,
                y: self.goal.y,
                yaw: self.goal.yaw,
                distance: self.best.0,
                yaw_error: self.best.1,
                tolerance: POSITION_TOLERANCE,
                yaw_tolerance: YAW_TOLERANCE,
                why: self.why,
            }
            .into(),
        )
    }
}
