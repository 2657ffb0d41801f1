//! [`Generator::regenerate_into`]: a new pattern joined to an old one at a connection (paper
//! section 5; the semantics are in [`crate::regen`]).

use super::generate::{filter_input, sole_references, Recorder};
use super::{Generator, Pattern, Streaming, Workspace};
use crate::command::Command;
use crate::filter::FilterStart;
use crate::regen::{Connection, ConnectionPoint, RegenError};
use crate::stage1::{Phase, PivotSegment, PlanError, Side, Stage1Plan, Stage1State};
use crate::Error;

/// The step in progress at `cp` as the old plan has it: its mean speed (m/s, signed, along
/// its heading: its length in path coordinates over its single support), its length (m) and
/// apex velocity (m/s, the pendulum's velocity at its apex time), and its turn (rad).
fn step_in_progress(
    lipm: &crate::stage1::Lipm,
    p: &Stage1Plan,
    cp: &ConnectionPoint,
) -> ((f64, Option<(f64, f64)>), f64) {
    let (support, landing) = (
        p.footsteps[cp.support_footstep],
        p.footsteps[cp.support_footstep + 1],
    );
    let turn = landing.yaw - support.yaw;
    let Some((length, speed)) = p.step_length_and_speed(cp.step) else {
        return ((0.0, None), turn);
    };
    let apex = p.steps[cp.step].apex_time.and_then(|t| {
        let s = pivot_at(&p.pivots_x, t)?;
        Some(
            lipm.sample_about(s.zmp, s.position, s.velocity, t - s.start)
                .1,
        )
    });
    ((speed, apex.map(|v| (length, v))), turn)
}

/// Below this apex velocity (m/s) the step in progress brings the CoM to rest over its foot
/// (a turn-around step, the capture step): a velocity or goal command, which keeps the step
/// in progress as planned, cannot plan it again from the connection state (the pendulum would
/// take unboundedly long to leave the apex).
const REST_APEX_VELOCITY: f64 = 1e-9;

/// The pivot segment running at `t` (the last one starting at or before it).
fn pivot_at(segments: &[PivotSegment], t: f64) -> Option<PivotSegment> {
    segments.iter().take_while(|s| s.start <= t).last().copied()
}

impl Generator {
    /// Resolves `at` on `old`: the connection sample (the nearest sample to the connection
    /// time), the foot in the air, the step in progress. Checks that `old` was made by this
    /// generator (its [`super::GeneratorId`]: the same robot and configuration) and is whole,
    /// and that the connection falls in a single support of the walk.
    ///
    /// # Errors
    /// [`RegenError::OtherGenerator`] for a pattern of another robot or configuration,
    /// [`RegenError::Incompatible`] for one whose arrays do not fit together, and the
    /// connection's errors.
    pub fn connection_point(
        &self,
        old: &Pattern,
        at: Connection,
    ) -> Result<ConnectionPoint, RegenError> {
        if old.generator != self.identity {
            return Err(RegenError::OtherGenerator {
                pattern: old.generator.0,
                generator: self.identity.0,
            });
        }
        let n = old.len();
        let model = self.robot.model();
        let plan = &old.stage1;
        let consistent = old.is_whole()
            && old.dt == self.config.dt
            && old.nq == model.nq()
            && old.nv == model.nv()
            && old.passes.len() <= self.config.filter.max_passes + 1
            // a stage-1-only pattern (pass 0 alone) has no filter states to continue
            && (old.passes.len() >= 2) == (self.config.filter.max_passes >= 1);
        if !consistent {
            return Err(RegenError::Incompatible {
                what: "sampling period, model size or array lengths",
            });
        }
        if let (true, Some(c)) = (old.history_pending, old.connection) {
            return Err(RegenError::HistoryPending { time: c.time });
        }
        let time = match at {
            Connection::At(t) => t,
            Connection::BeforeTouchdown { step, seconds } => {
                let fs = plan
                    .footsteps
                    .get(step + 2)
                    .filter(|_| step < plan.steps.len());
                match fs {
                    Some(f) => f.touchdown - seconds,
                    None => {
                        return Err(RegenError::NoSuchStep {
                            step,
                            steps: plan.steps.len(),
                        })
                    }
                }
            }
        };
        if !time.is_finite() {
            return Err(RegenError::NotFinite { time });
        }
        if time < 0.0 {
            return Err(RegenError::BeforeStart { time });
        }
        let duration = old.t()[n - 1];
        let k = (time / old.dt).round();
        if k >= n as f64 {
            return Err(RegenError::AfterEnd { time, duration });
        }
        let k = k as usize;
        let t_c = old.t()[k];
        if k >= old.ready {
            // A streamed pattern is final up to `ready` only.
            return Err(RegenError::NotFinal {
                time: t_c,
                final_until: old.ready as f64 * old.dt,
            });
        }
        let swing = match plan.phase[k] {
            Phase::LeftSupport => Side::Right,
            Phase::RightSupport => Side::Left,
            Phase::DoubleSupport => return Err(RegenError::InDoubleSupport { time: t_c }),
        };
        // The swing lands on the first footstep of its side still to come; the support foot's
        // footstep comes just before it and the swing's origin just before that.
        let fs = &plan.footsteps;
        let land = fs
            .iter()
            .position(|f| f.side == swing && f.touchdown > t_c)
            .filter(|&i| {
                i >= 2
                    && fs[i - 1].side == swing.other()
                    && fs[i - 1].touchdown < t_c
                    && fs[i - 2].side == swing
                    && fs[i - 2].liftoff < t_c
            })
            .ok_or(RegenError::Incompatible {
                what: "the footsteps do not match the support phases",
            })?;
        Ok(ConnectionPoint {
            time: t_c,
            sample: k,
            swing,
            step: land - 2,
            support_footstep: land - 1,
        })
    }

    /// Regenerates `old` from the connection `at` with `new_command` (allocating a new
    /// pattern; see [`Generator::regenerate_into`]).
    #[must_use = "the regenerated pattern is the result"]
    pub fn regenerate(
        &self,
        old: &Pattern,
        at: Connection,
        new_command: &Command,
    ) -> Result<Pattern, Error> {
        let mut ws = self.new_workspace();
        let mut pattern = self.new_pattern();
        self.regenerate_into(&mut ws, old, at, new_command, &mut pattern)?;
        Ok(pattern)
    }

    /// Regenerates `old` from the connection `at` (paper section 5) into `pattern`.
    ///
    /// `new_command` describes the walk from the step in progress on: its first step places
    /// the foot that is in the air at the connection (`first_swing` must be that foot, see
    /// [`Generator::connection_point`]), its length measured from the support foot. The new
    /// pattern equals `old` before the connection sample `k_c`; from `k_c` on it is planned
    /// from the state there (stage 1, [`crate::stage1::Planner::plan_from_state_into`]) and
    /// filtered over the regenerated samples only (stage 2, from the old final waist state
    /// and pass-1 error integral at `k_c`). [`Pattern::passes`] are the statistics of samples
    /// `k_c..`. Allocation-free when `pattern` came from [`Generator::new_pattern`] and the
    /// joined walk fits [`super::GeneratorConfig::max_steps`] and `max_duration`; `ws` and
    /// `pattern` from [`Generator::new_workspace`] and [`Generator::new_pattern`].
    ///
    /// # Errors
    /// [`Error::Regen`] when the connection or the new command is infeasible (with the
    /// reason) or `old` is another generator's, [`Error::Limit`] when the joined walk does
    /// not fit the buffers, and the filter's errors.
    pub fn regenerate_into(
        &self,
        ws: &mut Workspace,
        old: &Pattern,
        at: Connection,
        new_command: &Command,
        pattern: &mut Pattern,
    ) -> Result<(), Error> {
        self.regenerate_with(ws, old, at, new_command, pattern, None)
    }

    /// Starts a streamed regeneration of `old` from `at` into `pattern`, and returns once
    /// samples `..until` of `pattern` are final ([`Pattern::ready`], at least the
    /// connection sample); [`Generator::regenerate_until`] makes the rest final, as a
    /// controller needs them. The filter passes run as a wavefront
    /// ([`crate::filter::DynamicsFilter::stream_start`]): with two passes the first samples
    /// after the join are final once pass 1 has reached about `W + N` samples (`N` the
    /// preview window, `W` the join fix's; `W + 2N` with three passes), so the call returns
    /// well before a whole regeneration would, and each later sample costs one evaluation
    /// per pass. The finished pattern is
    /// [`Generator::regenerate_into`]'s to round-off, with the passes the old pattern had, at
    /// least five with the join fix ([`crate::regen::CONTINUED_PASSES`], at most
    /// `max_passes`; no more are added if the tolerance is missed). Until it is finished, only the
    /// arrays [`Pattern::ready`] names are whole; any other call with this workspace that
    /// generates abandons it. Allocation-free as [`Generator::regenerate_into`].
    ///
    /// # Errors
    /// Those of [`Generator::regenerate_into`], and [`crate::filter::FilterError::Parameter`] for a
    /// configuration a streamed run does not support (no filter pass, the infinite-horizon
    /// preview sum, a thinned pass 1 as the last pass).
    pub fn regenerate_start(
        &self,
        ws: &mut Workspace,
        old: &Pattern,
        at: Connection,
        new_command: &Command,
        pattern: &mut Pattern,
        until: usize,
    ) -> Result<usize, Error> {
        self.regenerate_start_keeping(ws, old, at, new_command, pattern, until, 0)
    }

    /// [`Generator::regenerate_start`] into a `pattern` whose samples `..kept` already are
    /// `old`'s (the online walker's buffers, which it alone writes): those are not copied
    /// again.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn regenerate_start_keeping(
        &self,
        ws: &mut Workspace,
        old: &Pattern,
        at: Connection,
        new_command: &Command,
        pattern: &mut Pattern,
        until: usize,
        kept: usize,
    ) -> Result<usize, Error> {
        self.regenerate_with(ws, old, at, new_command, pattern, Some(kept))?;
        self.stream_until(ws, old, pattern, until, false)
    }

    /// Continues the streamed regeneration of `old` into `pattern` until samples `..until`
    /// are final (all of them, and the pattern complete, once `until >= pattern.len()`);
    /// returns [`Pattern::ready`]. `old` and `pattern` must be those given to
    /// [`Generator::regenerate_start`].
    ///
    /// # Errors
    /// [`RegenError::Incompatible`] when no streamed regeneration is under way or `old` or
    /// `pattern` are not its own; a sample's failure ([`crate::filter::FilterError::AtSample`]), which ends
    /// it; with [`super::GeneratorConfig::strict`], [`crate::filter::FilterError::NotConverged`] at the end.
    pub fn regenerate_until(
        &self,
        ws: &mut Workspace,
        old: &Pattern,
        pattern: &mut Pattern,
        until: usize,
    ) -> Result<usize, Error> {
        self.stream_until(ws, old, pattern, until, true)
    }

    /// [`Generator::regenerate_until`]; the samples before the connection are copied first
    /// with `history` (every call but [`Generator::regenerate_start`]'s own), else only when
    /// the pattern is finished.
    fn stream_until(
        &self,
        ws: &mut Workspace,
        old: &Pattern,
        pattern: &mut Pattern,
        until: usize,
        history: bool,
    ) -> Result<usize, Error> {
        self.check_workspace(ws)?;
        let Some(run) = ws.streaming else {
            return Err(RegenError::Incompatible {
                what: "no streamed regeneration under way (Generator::regenerate_start)",
            }
            .into());
        };
        let k0 = run.connection.sample;
        let n = ws.plan.len();
        if old.len() != run.old_len
            || pattern.len() != k0 + n
            || pattern.connection.map(|c| c.sample) != Some(k0)
        {
            return Err(RegenError::Incompatible {
                what: "the old pattern or the new one is not the streamed regeneration's",
            }
            .into());
        }
        if history && pattern.history_pending {
            self.copy_history(pattern, old, k0, run.kept);
        }
        let goal = until.saturating_sub(k0).max(1);
        let reach = self.filter.stream_reach(&ws.filter, goal);
        sole_references(&mut ws.soles, &mut ws.soles_ready, &ws.plan, reach);
        let input = filter_input(&ws.plan, &ws.soles);
        let before = pattern.ready;
        let mut record = Recorder::new(self, pattern, k0);
        let advanced = self.filter.stream_advance(
            &mut ws.filter,
            self.robot.model(),
            &self.whole_body,
            &mut ws.wd,
            &input,
            &mut ws.out,
            goal,
            |k, wd| record.record(k, wd),
        );
        let done = match advanced {
            Ok(done) => done,
            Err(e) => {
                ws.streaming = None;
                return Err(e.into());
            }
        };
        if let Err(e) = self.finish_dynamics(&mut ws.dynamics, pattern, before..k0 + done) {
            ws.streaming = None;
            return Err(e);
        }
        self.stream_samples(ws, pattern, k0, before..k0 + done);
        pattern.ready = k0 + done;
        if done < n {
            return Ok(pattern.ready);
        }
        ws.streaming = None;
        if pattern.history_pending {
            self.copy_history(pattern, old, k0, run.kept);
        }
        let finished = self.finish_pattern(ws, &ws.plan, pattern, Some((old, k0)));
        pattern.connection = Some(run.connection);
        finished.map(|_| pattern.ready)
    }

    /// [`Generator::regenerate_into`], or with `streamed = Some(kept)` the start of
    /// [`Generator::regenerate_start_keeping`] (nothing filtered yet).
    fn regenerate_with(
        &self,
        ws: &mut Workspace,
        old: &Pattern,
        at: Connection,
        new_command: &Command,
        pattern: &mut Pattern,
        streamed: Option<usize>,
    ) -> Result<(), Error> {
        self.check_workspace(ws)?;
        ws.streaming = None;
        let cp = self.connection_point(old, at)?;
        let k = cp.sample;
        let p = &old.stage1;
        let (swing_position, swing_velocity, swing_acceleration, swing_yaw) = match cp.swing {
            Side::Left => (
                p.left_foot[k],
                p.left_foot_vel[k],
                p.left_foot_acc[k],
                p.left_foot_yaw[k],
            ),
            Side::Right => (
                p.right_foot[k],
                p.right_foot_vel[k],
                p.right_foot_acc[k],
                p.right_foot_yaw[k],
            ),
        };
        // The pendulum in the path coordinates of the plan (one system over a regenerated
        // walk, the world's while no foot has turned), from its pivot segments as stage 1
        // sampled it.
        let lipm = self.planner.lipm();
        let (Some(sx), Some(sy)) = (
            pivot_at(&p.pivots_x, cp.time),
            pivot_at(&p.pivots_y, cp.time),
        ) else {
            return Err(RegenError::Incompatible {
                what: "the plan has no pendulum schedule at the connection",
            }
            .into());
        };
        let (x, vx, _) = lipm.sample_about(sx.zmp, sx.position, sx.velocity, cp.time - sx.start);
        let (y, vy, _) = lipm.sample_about(sy.zmp, sy.position, sy.velocity, cp.time - sy.start);
        let state = Stage1State {
            time: cp.time,
            support: p.footsteps[cp.support_footstep],
            swing_origin: p.footsteps[cp.support_footstep - 1],
            pivot: [sx.zmp, sy.zmp],
            com: [x, y],
            com_velocity: [vx, vy],
            world_com: [
                [p.com[k].x, p.com[k].y],
                [p.com_vel[k].x, p.com_vel[k].y],
                [p.com_acc[k].x, p.com_acc[k].y],
            ],
            swing_position,
            swing_velocity,
            swing_acceleration,
            swing_yaw,
        };
        // A velocity command swings the foot that is in the air.
        let expanded;
        let new_command = match new_command {
            Command::Velocity(v, _) => {
                expanded = Command::Velocity(*v, cp.swing);
                &expanded
            }
            Command::Goal(g, _) => {
                expanded = Command::Goal(*g, cp.swing);
                &expanded
            }
            other => other,
        };
        let (start, turn) = step_in_progress(self.planner.lipm(), p, &cp);
        if let (Command::Velocity(..) | Command::Goal(..), (_, Some((_, apex)))) =
            (new_command, start)
        {
            if apex.abs() < REST_APEX_VELOCITY {
                return Err(RegenError::RestInProgress { time: cp.time }.into());
            }
        }
        let support = &state.support;
        ws.goal_origin = Some(([support.position.x, support.position.y, support.yaw], turn));
        let steps = self.expand(ws, new_command, (start, cp.step))?;
        ws.kept_turn = Some(turn);
        self.plan_steps(
            ws,
            steps,
            |g, walk, plan| g.planner.plan_from_state_into(&state, walk, plan),
            |g, e| match e {
                RegenError::Plan(p @ PlanError::TooManySamples { .. }) => g.plan_error(p),
                other => other.into(),
            },
        )?;
        let plan = std::mem::take(&mut ws.plan);
        let mut corrections = std::mem::take(&mut ws.corrections);
        pattern.adjustments.clone_from(&ws.adjustments);
        let result = if plan.t.first() != Some(&cp.time) {
            Err(RegenError::Incompatible {
                what: "the connection time is not on the sample grid",
            }
            .into())
        } else {
            // Paper 5.2: every pass continues the old pass of its rank from its state at
            // k_c, so the final waist keeps position, velocity and acceleration there.
            let start = old.filter_states.start_at(k, old.len(), &mut corrections);
            pattern.stage1.join_from(
                &old.stage1,
                &plan,
                k,
                cp.support_footstep,
                cp.step,
                streamed.is_none(),
            );
            let filtered = if let Some(kept) = streamed {
                self.stream_plan(ws, &plan, start, pattern, old, (cp, kept))
            } else {
                self.filter_plan(ws, &plan, start, pattern, Some((old, k)))
            };
            pattern.connection = Some(cp);
            filtered
        };
        ws.plan = plan;
        ws.corrections = corrections;
        result
    }

    /// Prepares `pattern` (samples `..kept` already `old`'s) for a streamed run of `plan`
    /// joined to `old` at `cp` and starts it.
    fn stream_plan(
        &self,
        ws: &mut Workspace,
        plan: &Stage1Plan,
        start: FilterStart<'_>,
        pattern: &mut Pattern,
        old: &Pattern,
        (cp, kept): (ConnectionPoint, usize),
    ) -> Result<(), Error> {
        let prefix = Some((old, cp.sample));
        self.prepare_pattern(ws, plan, pattern, prefix, true)?;
        pattern.ready = cp.sample;
        let input = filter_input(plan, &ws.soles);
        self.filter
            .stream_start(&mut ws.filter, &input, start, &mut ws.out)?;
        self.stream_sizes(ws, pattern, cp.sample, plan.len());
        ws.streaming = Some(Streaming {
            connection: cp,
            old_len: old.len(),
            kept: kept.min(cp.sample),
        });
        Ok(())
    }
}
