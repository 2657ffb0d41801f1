//! The seeded random sets of issue 16 and the convergence table over them: random uniform and
//! per-step walks inside the planner's ranges, random regenerations, each generated and
//! summarised (converged or not, the returned pass's largest error, the passes used, and
//! whether a pass better than the returned one was run).

use gait_core::generator::{Generator, Pattern};
use gait_core::regen::{Connection, CONTINUED_PASSES};
use gait_core::stage1::{Side, StepCommand, WalkCommand};
use gait_core::Error;

use crate::multibody::Rng;

/// The two kinds of random walks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Every step the same (random count, length, width, apex velocity).
    Uniform,
    /// Every step drawn on its own (random length, width, apex velocity and offset).
    PerStep,
}

fn side(rng: &mut Rng) -> Side {
    if rng.uniform(0.0, 1.0) < 0.5 {
        Side::Right
    } else {
        Side::Left
    }
}

/// A random walk of `kind`: 1 to 10 steps, lengths in [0, 0.25) m, widths in [0.15, 0.27) m
/// (inside the default step limits: stride 0.4 m, width [0.14, 0.35] m, and the legs'
/// reach), apex speeds in [0.02, 0.16) m/s, forward in 85 % of the walks. The planner
/// refuses some (too slow for the length, the CoM crossing a foot): those are infeasible,
/// not failures.
pub fn random_walk(rng: &mut Rng, kind: Kind) -> WalkCommand {
    let n = 1 + (rng.uniform(0.0, 10.0) as usize).min(9);
    let sign = if rng.uniform(0.0, 1.0) < 0.85 {
        1.0
    } else {
        -1.0
    };
    let draw = |rng: &mut Rng| {
        let length = rng.uniform(0.0, 0.25);
        let width = rng.uniform(0.15, 0.27);
        let apex = sign * rng.uniform(0.02, 0.16);
        // A backward walk has negative lengths (the step's sign agrees with the apex's).
        StepCommand::new(sign * length, width, apex)
    };
    let first_swing = side(rng);
    let steps = match kind {
        Kind::Uniform => vec![draw(rng); n],
        Kind::PerStep => (0..n)
            .map(|_| draw(rng).with_apex_offset(rng.uniform(-0.02, 0.02)))
            .collect(),
    };
    WalkCommand { first_swing, steps }
}

/// A command in one line: the first swing, then `(length, width, apex_velocity,
/// apex_offset)` of each step.
pub fn label(command: &WalkCommand) -> String {
    let steps: Vec<String> = command
        .steps
        .iter()
        .map(|s| {
            format!(
                "({:.4}, {:.4}, {:.4}, {:.4})",
                s.length, s.width, s.apex_velocity, s.apex_offset
            )
        })
        .collect();
    if steps.iter().all(|s| *s == steps[0]) {
        return format!("{:?} {} x {}", command.first_swing, steps.len(), steps[0]);
    }
    format!("{:?} [{}]", command.first_swing, steps.join(", "))
}

/// What a generated pattern says about the filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// The pattern's `converged`.
    pub converged: bool,
    /// The largest ZMP error of the returned pass (m), outside a regeneration's join window.
    pub error: f64,
    /// Its largest error in the join window (m; NaN without a join).
    pub join: f64,
    /// Filter passes run.
    pub passes: usize,
    /// The smallest largest error over the passes that could be returned (m), over those
    /// that meet the tolerance if any does (the filter's order).
    pub best: f64,
}

impl Outcome {
    /// The summary of pattern `p` made by `g`; `first` is the first pass it could return
    /// (0 for a walk from rest; for a regeneration, which continues every correction of the
    /// old pattern, its returned pass, at least `CONTINUED_PASSES` with the join fix); with
    /// a spacing only the last pass is exact.
    pub fn of(g: &Generator, p: &Pattern, first: usize) -> Self {
        let returned = p.returned_stats();
        let (error, join) = (returned.outside_max_error, returned.join_max_error);
        let last = p.passes.len() - 1;
        let first = if g.filter().intermediate_stride() > 1 {
            first.max(last)
        } else {
            first
        };
        // The filter's order: a pass that meets the tolerance before one that does not,
        // then the smallest largest error.
        let candidates = &p.passes[first.min(last)..];
        let tolerance = g.config().filter.tolerance;
        let any_meets = candidates.iter().any(|s| s.meets(tolerance));
        let best = candidates
            .iter()
            .filter(|s| !any_meets || s.meets(tolerance))
            .map(|s| s.max_error)
            .filter(|e| !e.is_nan())
            .fold(f64::INFINITY, f64::min);
        Outcome {
            converged: p.converged,
            error,
            join,
            passes: p.passes.len() - 1,
            best,
        }
    }
}

/// The outcomes of a set: the accepted patterns' summaries, the refusals by kind.
#[derive(Debug, Default, Clone)]
pub struct SetResult {
    /// One per accepted command.
    pub outcomes: Vec<(String, Outcome)>,
    /// Commands the planner or the regeneration refused (infeasible).
    pub refused: usize,
    /// Commands the filter failed on (an unreachable leg pose...), with the message.
    pub failed: Vec<(String, String)>,
}

impl SetResult {
    fn push(&mut self, label: String, r: Result<Outcome, Error>) {
        match r {
            Ok(o) => self.outcomes.push((label, o)),
            Err(Error::Filter(e)) => self.failed.push((label, e.to_string())),
            Err(_) => self.refused += 1,
        }
    }

    /// One row of the convergence table.
    pub fn row(&self, name: &str) -> String {
        let n = self.outcomes.len();
        let converged = self.outcomes.iter().filter(|(_, o)| o.converged).count();
        let mut errors: Vec<f64> = self.outcomes.iter().map(|(_, o)| o.error).collect();
        errors.sort_by(f64::total_cmp);
        let mut passes: Vec<usize> = self.outcomes.iter().map(|(_, o)| o.passes).collect();
        passes.sort_unstable();
        let within3 = errors.iter().filter(|e| **e <= 3e-3).count();
        let worse = self
            .outcomes
            .iter()
            .filter(|(_, o)| o.error.max(o.join.max(0.0)) > o.best)
            .count();
        let join = self
            .outcomes
            .iter()
            .map(|(_, o)| o.join)
            .filter(|j| !j.is_nan())
            .fold(f64::NAN, f64::max);
        let pct = |a: usize| 100.0 * a as f64 / n.max(1) as f64;
        format!(
            "| {name} | {n} (+{} refused, {} failed) | {converged} ({:.1} %) | {:.1} % | {:.2} mm | {:.2} mm | {} / {} | {worse} | {} |",
            self.refused,
            self.failed.len(),
            pct(converged),
            pct(within3),
            1e3 * errors.get(n / 2).copied().unwrap_or(f64::NAN),
            1e3 * errors.last().copied().unwrap_or(f64::NAN),
            passes.get(n / 2).copied().unwrap_or(0),
            passes.last().copied().unwrap_or(0),
            if join.is_nan() {
                "-".to_string()
            } else {
                format!("{:.2} mm", 1e3 * join)
            },
        )
    }
}

/// The table's header.
pub const HEADER: &str = "| set | accepted | converged (1 mm) | within 3 mm | median error | worst error | passes (median / most) | returned worse than its best | worst join window |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |";

/// `count` random walks of `kind` from `seed`, generated by `g`.
pub fn walks(g: &Generator, kind: Kind, count: usize, seed: u64) -> SetResult {
    let mut rng = Rng::new(seed);
    let mut ws = g.new_workspace();
    let mut p = g.new_pattern();
    let mut set = SetResult::default();
    for _ in 0..count {
        let command = random_walk(&mut rng, kind);
        let label = label(&command);
        let r = g
            .generate_into(&mut ws, &command.into(), &mut p)
            .map(|()| Outcome::of(g, &p, 0));
        set.push(label, r);
    }
    set
}

/// `count` random regenerations of the 6-step regular walk from `seed`: a connection time
/// inside the walk, 1 to 3 random steps (a turn-around first when walking back), the swing
/// side of the connection.
pub fn regenerations(g: &Generator, count: usize, seed: u64) -> Result<SetResult, Error> {
    let old = g.generate(&WalkCommand::uniform(6, 0.15, 0.19, 0.082).into())?;
    let duration = old.t()[old.len() - 1];
    let mut rng = Rng::new(seed);
    let mut ws = g.new_workspace();
    let mut p = g.new_pattern();
    let mut set = SetResult::default();
    for _ in 0..count {
        let at = Connection::At(rng.uniform(1.6, duration - 1.6));
        let n = 1 + (rng.uniform(0.0, 3.0) as usize).min(2);
        let forward = rng.uniform(0.0, 1.0) < 0.85;
        let sign = if forward { 1.0 } else { -1.0 };
        let mut steps: Vec<StepCommand> = (0..n)
            .map(|_| {
                let length = rng.uniform(0.05, 0.25);
                let apex = sign * rng.uniform(0.03, 0.15);
                let offset = rng.uniform(-0.02, 0.02);
                StepCommand::new(sign * length, rng.uniform(0.16, 0.24), apex)
                    .with_apex_offset(offset)
            })
            .collect();
        if !forward {
            // The turn-around step: forward, the apex never reached (offset behind it).
            steps[0].length = steps[0].length.abs();
            steps[0].apex_velocity = 0.0;
            steps[0].apex_offset = -rng.uniform(0.005, 0.04);
        }
        let Ok(cp) = g.connection_point(&old, at) else {
            set.refused += 1;
            continue;
        };
        let command = WalkCommand {
            first_swing: cp.swing,
            steps,
        };
        let label = format!("{at:?} {}", label(&command));
        // A regeneration returns a pass that continues every correction of the old pattern,
        // from CONTINUED_PASSES on with the join fix.
        let f = &g.config().filter;
        let first = if f.join_fix {
            old.returned_pass.max(CONTINUED_PASSES)
        } else {
            old.returned_pass
        }
        .min(f.max_passes);
        let r = g
            .regenerate_into(&mut ws, &old, at, &command.into(), &mut p)
            .map(|()| Outcome::of(g, &p, first));
        set.push(label, r);
    }
    Ok(set)
}
