//! The online walker: a pattern being executed, a cursor in it, and commands that change at
//! any moment (the use the paper's regeneration aims at, section 5).
//!
//! A [`Walker`] holds the pattern the robot is executing and the next sample to hand out.
//! [`Walker::set_command`] regenerates from the earliest admissible connection at or after
//! the cursor: a sample in a single support whose swing the new command can still redirect
//! ([`crate::regen`]); where the regeneration is refused there (the swing too short or too
//! fast for the new landing, the state not plannable), the next sample is tried (the next
//! single support when the step in progress brings the CoM to rest, a turn-around or a stop:
//! [`RegenError::RestInProgress`] holds for its whole swing), and the later connection is
//! reported as an [`Adjustment`]. The regeneration is streamed
//! ([`Generator::regenerate_start`]): the call returns once the first new sample is final,
//! before the walk so far is copied into the new pattern ([`Pattern::history_pending`]), and
//! [`Walker::advance`] copies it, then makes the samples it hands out final as it goes. A
//! command may come while a stream is under way: the new regeneration joins the streamed
//! pattern at a sample already final (the stream is advanced to it, not finished; a streamed
//! pattern whose history is copied is whole before [`Pattern::ready`]), and what the old
//! stream had not yet computed is never computed.
//!
//! A velocity command is walked with a receding horizon: it plans
//! [`VelocityCommand::steps`] steps and a stop, and the walker plans it again once the
//! cursor enters a single support after the one it was last planned from, so that the stop at the horizon's end is never reached while the command
//! holds. [`Walker::stop`] asks for the quickest stop the state admits (at worst, the stop
//! the executed pattern already ends with). A command no connection admits is refused with
//! the last connection's reason, and the walk goes on with the command it had.
//!
//! # Limits
//! The joined pattern keeps every sample from the start, so a walker walks at most the
//! generator's `max_duration` and `max_steps` in all ([`crate::generator::LimitError`]
//! beyond). Allocation-free after construction: three patterns (the one executed, the one it
//! was regenerated from while its stream is under way, the one a new regeneration is tried
//! into) and two workspaces (the stream under way keeps its own while a regeneration is
//! tried) are sized once.

use std::ops::Range;
use std::sync::Arc;

use crate::command::{Adjustment, AdjustmentReason, Command, VelocityCommand};
use crate::generator::feasible::report;
use crate::generator::{Generator, Pattern, Workspace};
use crate::regen::{Connection, ConnectionPoint, RegenError};
use crate::stage1::Phase;
use crate::Error;

/// The online walker (module docs).
#[derive(Debug)]
pub struct Walker {
    generator: Arc<Generator>,
    ws: Workspace,
    /// The pattern being executed.
    current: Pattern,
    /// The pattern it was regenerated from while a stream is under way.
    previous: Pattern,
    /// The buffer a regeneration is tried into.
    spare: Pattern,
    /// Samples `..shared` of `spare` that are `current`'s already (the pattern `previous`
    /// was regenerated from, kept up to the joins since), so that a regeneration into it
    /// copies only the walk after them.
    shared: usize,
    /// The workspace of a regeneration being tried (`ws` keeps the stream under way).
    spare_ws: Workspace,
    /// Whether `current` is a streamed regeneration of `previous` not yet finished.
    streaming: bool,
    /// The next sample [`Walker::advance`] hands out.
    cursor: usize,
    /// The velocity command being walked (re-planned each step), if any.
    velocity: Option<VelocityCommand>,
    /// The step in progress when the velocity command was last planned.
    planned_step: Option<usize>,
    /// The connection samples of every regeneration, in order (at most [`MAX_CONNECTIONS`]).
    connections: Vec<usize>,
}

/// Most connections a walker lists ([`Walker::connections`]).
pub const MAX_CONNECTIONS: usize = 1024;

/// Samples handed out by [`Walker::advance`]: a range of the executed pattern.
#[derive(Debug, Clone)]
pub struct Samples<'a> {
    /// The pattern.
    pub pattern: &'a Pattern,
    /// The samples.
    pub range: Range<usize>,
}

impl Samples<'_> {
    /// Configurations of the samples (`len * nq`, row-major).
    pub fn q(&self) -> &[f64] {
        let nq = self.pattern.nq;
        &self.pattern.q[self.range.start * nq..self.range.end * nq]
    }

    /// Velocities (`len * nv`).
    pub fn v(&self) -> &[f64] {
        let nv = self.pattern.nv;
        &self.pattern.v[self.range.start * nv..self.range.end * nv]
    }

    /// Accelerations (`len * nv`).
    pub fn a(&self) -> &[f64] {
        let nv = self.pattern.nv;
        &self.pattern.a[self.range.start * nv..self.range.end * nv]
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.range.len()
    }

    /// Whether there are none (the pattern has ended).
    pub fn is_empty(&self) -> bool {
        self.range.is_empty()
    }
}

impl Walker {
    /// A walker starting with `initial` from standing (a generated pattern; allocates the
    /// buffers).
    ///
    /// # Errors
    /// The generator's errors for `initial`.
    pub fn new(generator: Arc<Generator>, initial: &Command) -> Result<Self, Error> {
        let mut ws = generator.new_workspace();
        let mut current = generator.new_pattern();
        generator.generate_into(&mut ws, initial, &mut current)?;
        // The buffers' memory mapped now, not at the first long walk in the loop.
        let (mut previous, mut spare) = (generator.new_pattern(), generator.new_pattern());
        for p in [&mut current, &mut previous, &mut spare] {
            p.prefault();
        }
        let velocity = match initial {
            Command::Velocity(v, _) => Some(*v),
            _ => None,
        };
        Ok(Self {
            previous,
            spare,
            shared: 0,
            spare_ws: generator.new_workspace(),
            generator,
            ws,
            current,
            streaming: false,
            cursor: 0,
            velocity,
            planned_step: None,
            connections: Vec::with_capacity(MAX_CONNECTIONS),
        })
    }

    /// The pattern being executed (its samples before [`Walker::cursor`] handed out; those
    /// up to [`Pattern::ready`] final, those before the last connection only once the
    /// regeneration's history is copied: [`Pattern::history_pending`], [`Walker::settle`]).
    pub fn pattern(&self) -> &Pattern {
        &self.current
    }

    /// Copies the walk so far into the pattern being executed where a command change left
    /// it to the next call ([`Pattern::history_pending`]), so that every sample of
    /// [`Walker::pattern`] before [`Pattern::ready`] is final. [`Walker::advance`] and the
    /// command changes do it first.
    ///
    /// # Errors
    /// A failure of the streamed regeneration under way.
    pub fn settle(&mut self) -> Result<(), Error> {
        if self.current.history_pending {
            let ready = self.current.ready;
            self.generator.regenerate_until(
                &mut self.ws,
                &self.previous,
                &mut self.current,
                ready,
            )?;
            self.streaming = self.current.ready < self.current.len();
        }
        Ok(())
    }

    /// The next sample [`Walker::advance`] hands out.
    pub fn cursor(&self) -> usize {
        self.cursor
    }

    /// The connection sample of every regeneration so far (command changes and re-plans),
    /// in order: the joins of [`Walker::pattern`].
    pub fn connections(&self) -> &[usize] {
        &self.connections
    }

    /// Whether every sample has been handed out (the walk has ended standing).
    pub fn finished(&self) -> bool {
        self.cursor >= self.current.len()
    }

    /// Walks `command` from now on: regenerates from the earliest admissible connection at or
    /// after the cursor (module docs). A velocity command is then re-planned at every new
    /// single support; a walk command is walked as given. Returns the connection.
    ///
    /// # Errors
    /// The command's own errors, and the last regeneration's refusal when no connection up to
    /// the pattern's end admits it.
    pub fn set_command(&mut self, command: &Command) -> Result<ConnectionPoint, Error> {
        command
            .validate()
            .map_err(crate::stage1::PlanError::Command)?;
        let cp = self.regenerate(command)?;
        self.velocity = match command {
            Command::Velocity(v, _) => Some(*v),
            _ => None,
        };
        Ok(cp)
    }

    /// Walks `velocity` from now on ([`Walker::set_command`] with the foot in the air at the
    /// connection first).
    ///
    /// # Errors
    /// Those of [`Walker::set_command`].
    pub fn set_velocity(&mut self, velocity: VelocityCommand) -> Result<ConnectionPoint, Error> {
        velocity
            .validate()
            .map_err(crate::stage1::PlanError::Command)?;
        let cp = self.regenerate_velocity(velocity)?;
        self.velocity = Some(velocity);
        Ok(cp)
    }

    /// Asks for the quickest stop: the speed ramps down from the next connection and the walk
    /// ends standing; returns the connection. Where no connection admits that stop, the
    /// walker stops re-planning instead, and the pattern being executed ends standing at its
    /// own horizon (every velocity pattern does): `None`.
    ///
    /// # Errors
    /// A failure to finish the streamed regeneration under way.
    pub fn stop(&mut self) -> Result<Option<ConnectionPoint>, Error> {
        self.settle()?;
        let speed = self.walked_speed().abs();
        let steps = (speed / crate::command::velocity::MAX_SPEED_CHANGE)
            .ceil()
            .max(1.0) as usize;
        let stop = VelocityCommand::new(0.0, 0.0).with_steps(steps);
        let result = self.connect(&Command::Velocity(stop, crate::command::Side::Left));
        self.velocity = None;
        match result? {
            Ok(cp) => Ok(Some(cp)),
            Err(Error::Regen(_) | Error::Plan(_) | Error::Filter(_)) => Ok(None),
            Err(e) => Err(e),
        }
    }

    /// Hands out the next `n` samples (fewer at the end of the walk), final; a velocity
    /// command is re-planned first when a new single support has begun (module docs).
    ///
    /// # Errors
    /// A failure of the streamed regeneration, or of the re-plan when no connection admits it.
    pub fn advance(&mut self, n: usize) -> Result<Samples<'_>, Error> {
        self.settle()?;
        if let Some(v) = self.velocity {
            // A single support after the one last planned from (a connection may lie a step
            // after the cursor: until the cursor gets there, nothing is new).
            let step = self.step_at(self.cursor);
            if step.is_some_and(|s| self.planned_step.is_none_or(|p| s > p)) {
                self.regenerate_velocity(v)?;
            }
        }
        let end = (self.cursor + n).min(self.current.len());
        // A re-plan above leaves the walk before its connection to copy.
        if self.streaming && (self.current.ready < end || self.current.history_pending) {
            self.generator.regenerate_until(
                &mut self.ws,
                &self.previous,
                &mut self.current,
                end,
            )?;
            self.streaming = self.current.ready < self.current.len();
        }
        let range = self.cursor..end;
        self.cursor = end;
        Ok(Samples {
            pattern: &self.current,
            range,
        })
    }

    /// The step in progress at sample `k` (in a single support), if any: the step whose foot
    /// is in the air (it lands on the first footstep of its side still to come; footstep
    /// `f >= 2` is step `f - 2`'s).
    fn step_at(&self, k: usize) -> Option<usize> {
        let p = &self.current;
        let swing = match p.phase().get(k)? {
            Phase::LeftSupport => crate::command::Side::Right,
            Phase::RightSupport => crate::command::Side::Left,
            Phase::DoubleSupport => return None,
        };
        let t = p.t()[k];
        p.footsteps()
            .iter()
            .enumerate()
            .skip(2)
            .find(|(_, f)| f.side == swing && f.touchdown > t)
            .map(|(i, _)| i - 2)
    }

    /// The mean speed of the step in progress at the cursor (m/s), 0 standing.
    fn walked_speed(&self) -> f64 {
        let p = &self.current;
        let k = self.cursor.min(p.len().saturating_sub(1));
        let t = p.t().get(k).copied().unwrap_or(0.0);
        // The footstep landing next is step `i - 2`'s.
        p.footsteps()
            .iter()
            .position(|f| f.touchdown > t)
            .filter(|&i| i >= 2)
            .and_then(|i| p.stage1.step_length_and_speed(i - 2))
            .map_or(0.0, |(_, speed)| speed)
    }

    /// Regenerates with `velocity`, the foot in the air at the connection swinging first.
    fn regenerate_velocity(&mut self, velocity: VelocityCommand) -> Result<ConnectionPoint, Error> {
        // The side is the foot in the air at the connection (`Generator::regenerate_start`).
        self.regenerate(&Command::Velocity(velocity, crate::command::Side::Left))
    }

    /// Regenerates `command` from the earliest admissible connection at or after the cursor.
    fn regenerate(&mut self, command: &Command) -> Result<ConnectionPoint, Error> {
        self.connect(command)?
    }

    /// [`Walker::regenerate`]: `Ok(Err(refusal))` when no connection admits `command` (the
    /// walk goes on as it was), `Err` when the stream under way fails.
    fn connect(&mut self, command: &Command) -> Result<Result<ConnectionPoint, Error>, Error> {
        self.settle()?;
        let g = Arc::clone(&self.generator);
        let asked = self.cursor.min(self.current.len().saturating_sub(1));
        let mut last = None;
        // Samples before this one are of a swing already refused as a whole.
        let mut next_swing = asked;
        for k in asked..self.current.len() {
            let phase = self.current.phase()[k];
            if phase == Phase::DoubleSupport || k < next_swing {
                continue;
            }
            if self.streaming && self.current.ready <= k {
                // The connection sample must be final: the stream goes that far, no further.
                g.regenerate_until(&mut self.ws, &self.previous, &mut self.current, k + 1)?;
                self.streaming = self.current.ready < self.current.len();
            }
            let at = Connection::At(self.current.t()[k]);
            // A velocity command swings the foot in the air (`Generator::regenerate_start`
            // sets its side); a walk given for the other foot is refused there, like any
            // connection that cannot be used, and the next sample is tried. The stream under
            // way keeps its workspace and both its patterns until one is admitted.
            let started = g.regenerate_start_keeping(
                &mut self.spare_ws,
                &self.current,
                at,
                command,
                &mut self.spare,
                k + 1,
                self.shared.min(k),
            );
            // A try writes the spare from its connection on.
            self.shared = self.shared.min(k);
            match started {
                Ok(_) => {
                    // The pattern executed until now was regenerated from `previous` at its
                    // own connection: they agree before it, and the new one agrees with it
                    // before `k`; `previous` becomes the spare.
                    let joined = self.current.connection.map_or(0, |c| c.sample);
                    self.shared = joined.min(k);
                    // The new pattern is executed, continuing the one executed until now.
                    std::mem::swap(&mut self.previous, &mut self.spare);
                    std::mem::swap(&mut self.current, &mut self.previous);
                    std::mem::swap(&mut self.ws, &mut self.spare_ws);
                    let cp = self.current.connection.ok_or(RegenError::Incompatible {
                        what: "the regenerated pattern has no connection",
                    })?;
                    self.streaming = self.current.ready < self.current.len();
                    self.planned_step = Some(cp.step);
                    // A regeneration keeps the samples before its connection: the earlier
                    // joins at or after it are gone.
                    while self.connections.last().is_some_and(|&c| c >= k) {
                        self.connections.pop();
                    }
                    if self.connections.len() < MAX_CONNECTIONS {
                        self.connections.push(k);
                    }
                    if k > asked {
                        let dt = self.current.dt;
                        report(
                            &mut self.current.adjustments,
                            Adjustment::command(
                                "connection",
                                asked as f64 * dt,
                                k as f64 * dt,
                                AdjustmentReason::LaterConnection,
                            ),
                        );
                    }
                    return Ok(Ok(cp));
                }
                // A refusal of this connection: try the next sample.
                Err(e @ (Error::Regen(_) | Error::Plan(_) | Error::Filter(_))) => {
                    if let Error::Regen(RegenError::OtherGenerator { .. }) = e {
                        return Ok(Err(e));
                    }
                    if let Error::Regen(RegenError::RestInProgress { .. }) = e {
                        // Every sample of this swing has the same step in progress.
                        let phases = &self.current.phase()[k..];
                        next_swing = k + phases.iter().take_while(|&&p| p == phase).count();
                    }
                    last = Some(e);
                }
                Err(e) => return Ok(Err(e)),
            }
        }
        Ok(Err(last.unwrap_or(
            RegenError::AfterEnd {
                time: asked as f64 * self.current.dt,
                duration: self.current.t().last().copied().unwrap_or(0.0),
            }
            .into(),
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::command::Side;
    use crate::generator::GeneratorConfig;
    use crate::test_support::{gaitbot, Rng};

    /// Whether samples `..m` of `a` and `b` are equal in every per-sample array a
    /// regeneration keeps (the layout-independent ones; the passes' ZMPs and correction
    /// states are always copied whole).
    fn same_before(a: &Pattern, b: &Pattern, m: usize) -> bool {
        let (nq, nv, nj) = (a.nq, a.nv, a.dynamics.nj);
        let (s, t) = (&a.stage1, &b.stage1);
        a.q[..m * nq] == b.q[..m * nq]
            && a.v[..m * nv] == b.v[..m * nv]
            && a.a[..m * nv] == b.a[..m * nv]
            && a.com[..m] == b.com[..m]
            && a.left_hand[..m] == b.left_hand[..m]
            && a.dynamics.tau[..m * nj] == b.dynamics.tau[..m * nj]
            && a.dynamics.left_wrench[..6 * m] == b.dynamics.left_wrench[..6 * m]
            && a.dynamics.right_cop[..m] == b.dynamics.right_cop[..m]
            && a.waist[..m] == b.waist[..m]
            && a.waist_acceleration[..m] == b.waist_acceleration[..m]
            && a.filter_states.pass1_x[..m] == b.filter_states.pass1_x[..m]
            && a.zmp_multibody[..m]
                .iter()
                .zip(&b.zmp_multibody[..m])
                .all(|(x, y)| x.map(f64::to_bits) == y.map(f64::to_bits))
            && s.t[..m] == t.t[..m]
            && s.left_foot[..m] == t.left_foot[..m]
            && s.right_foot_yaw[..m] == t.right_foot_yaw[..m]
            && s.zmp_ref[..m] == t.zmp_ref[..m]
            && s.phase[..m] == t.phase[..m]
    }

    /// `Pattern::prefault` writes the buffers' capacity without changing the pattern or
    /// moving a buffer (no reallocation: the point is to map the memory the loop will use).
    #[test]
    fn prefaulting_leaves_the_pattern_as_it_was() {
        let g = Generator::new(&gaitbot(), GeneratorConfig::default()).expect("generator");
        let mut p = g.new_pattern();
        let c = Command::Velocity(VelocityCommand::new(0.1, 0.0), Side::Left);
        g.generate_into(&mut g.new_workspace(), &c, &mut p)
            .expect("walk");
        let before = p.clone();
        let (q_at, t_at) = (p.q.as_ptr(), p.stage1.t.as_ptr());
        p.prefault();
        assert!(same_before(&p, &before, before.len()));
        assert_eq!(p.len(), before.len());
        assert_eq!(p.q.len(), before.q.len());
        assert_eq!(p.zmp_passes, before.zmp_passes);
        assert_eq!(p.filter_states, before.filter_states);
        assert_eq!((p.q.as_ptr(), p.stage1.t.as_ptr()), (q_at, t_at));
    }

    /// The walker copies into its spare buffer only the walk after the samples it shares
    /// with the executed pattern: over a session of command changes (and the re-plans at
    /// every single support), after every change the executed pattern is, before its
    /// connection, the one it was regenerated from, and the spare is, before `shared`, the
    /// executed one, bit for bit, so that the samples not copied are the right ones.
    #[test]
    fn the_spare_shares_what_it_is_not_copied() {
        let config = GeneratorConfig {
            max_duration: 60.0,
            ..GeneratorConfig::default()
        };
        let g = Arc::new(Generator::new(&gaitbot(), config).expect("generator"));
        let first = VelocityCommand::new(0.1, 0.0);
        let mut w = Walker::new(g, &Command::Velocity(first, Side::Left)).expect("start");
        let mut rng = Rng(2026121719);
        let mut checked = 0;
        for change in 0..12 {
            let c = VelocityCommand::new(rng.uniform(-0.1, 0.2), rng.uniform(-0.3, 0.3));
            w.set_velocity(c).expect("set");
            for _ in 0..(20 + 10 * (change % 4)) {
                w.advance(5).expect("advance");
                w.settle().expect("settle");
                let joined = w.current.connection.map_or(0, |c| c.sample);
                assert!(
                    same_before(&w.current, &w.previous, joined),
                    "change {change}"
                );
                assert!(w.shared <= w.spare.len().min(w.current.len()));
                assert!(
                    same_before(&w.spare, &w.current, w.shared),
                    "change {change}"
                );
                checked += usize::from(w.shared > 0);
            }
        }
        // The sharing is used: most checks had a spare sharing samples.
        assert!(checked > 100, "{checked}");
    }
}
