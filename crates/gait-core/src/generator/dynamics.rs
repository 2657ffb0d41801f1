//! The pattern's inverse dynamics: joint torques, the two soles' contact wrenches and centres
//! of pressure of every sample, and the joints whose torque exceeds its effort limit.
//!
//! Computed by [`crate::multibody::inverse_dynamics`] on the full model at each final sample
//! `(q, v, a)` of the pattern, with the stage-1 phase saying which feet carry the robot
//! ([`crate::multibody::contact`] for the split). The arms, trunk and head are still in the
//! pattern (at their nominal posture), so their holding torques are there too.

use super::{Generator, Pattern};
use crate::math::Vec3;
use crate::multibody::{inverse_dynamics, Data, Support};
use crate::stage1::Phase;
use crate::Error;

/// A joint whose torque exceeds its effort limit (URDF `<limit effort>`) somewhere in a
/// pattern: where, and by how much at worst.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EffortExcess {
    /// Joint index, in [`crate::multibody::Model::joint_names`] order.
    pub joint: usize,
    /// The sample of the largest excess.
    pub peak_sample: usize,
    /// Its time (s).
    pub peak_time: f64,
    /// The torque there (N m, or N for a prismatic joint).
    pub torque: f64,
    /// The effort limit (N m or N).
    pub limit: f64,
    /// `|torque| - limit` there (N m or N), positive.
    pub excess: f64,
    /// First and last sample over the limit.
    pub samples: (usize, usize),
    /// How many samples are over the limit.
    pub count: usize,
}

/// The inverse dynamics of every sample of a pattern (module doc). Each array has one entry
/// per sample: `tau` `len * nj` row-major (N m), the wrenches `len * 6` (world axes at the sole
/// frame's origin, force then moment, N and N m), the CoPs on the ground (m, world).
#[derive(Debug, Clone, Default)]
pub struct PatternDynamics {
    /// Number of actuated joints (a row of `tau`).
    pub nj: usize,
    /// Joint torques.
    pub tau: Vec<f64>,
    /// Left sole wrench.
    pub left_wrench: Vec<f64>,
    /// Right sole wrench.
    pub right_wrench: Vec<f64>,
    /// Left foot's centre of pressure (its sole centre when it carries nothing in single
    /// support).
    pub left_cop: Vec<Vec3>,
    /// Right foot's centre of pressure.
    pub right_cop: Vec<Vec3>,
    /// The joints over their effort limit, one entry per joint (empty when none is).
    pub effort_excesses: Vec<EffortExcess>,
}

impl PatternDynamics {
    /// Buffers for `capacity` samples of `nj` joints.
    pub(super) fn with_capacity(capacity: usize, nj: usize) -> Self {
        PatternDynamics {
            nj,
            tau: Vec::with_capacity(capacity * nj),
            left_wrench: Vec::with_capacity(capacity * 6),
            right_wrench: Vec::with_capacity(capacity * 6),
            left_cop: Vec::with_capacity(capacity),
            right_cop: Vec::with_capacity(capacity),
            effort_excesses: Vec::with_capacity(nj),
        }
    }

    /// Torques of sample `k`.
    pub fn tau_at(&self, k: usize) -> &[f64] {
        &self.tau[k * self.nj..(k + 1) * self.nj]
    }

    /// Left and right sole wrench of sample `k` (force then moment).
    pub fn wrenches_at(&self, k: usize) -> [&[f64]; 2] {
        [
            &self.left_wrench[6 * k..6 * k + 6],
            &self.right_wrench[6 * k..6 * k + 6],
        ]
    }

    /// Whether a torque exceeds its effort limit somewhere.
    pub fn effort_exceeded(&self) -> bool {
        !self.effort_excesses.is_empty()
    }

    /// Sizes the arrays for `total` samples, the first `k0` copied from `old`.
    pub(super) fn prepare(&mut self, total: usize, nj: usize, old: Option<(&Self, usize)>) {
        self.nj = nj;
        self.tau.resize(total * nj, 0.0);
        self.left_wrench.resize(total * 6, 0.0);
        self.right_wrench.resize(total * 6, 0.0);
        self.left_cop.resize(total, Vec3::zeros());
        self.right_cop.resize(total, Vec3::zeros());
        self.effort_excesses.clear();
        if let Some((old, k0)) = old {
            self.tau[..k0 * nj].copy_from_slice(&old.tau[..k0 * nj]);
            self.left_wrench[..6 * k0].copy_from_slice(&old.left_wrench[..6 * k0]);
            self.right_wrench[..6 * k0].copy_from_slice(&old.right_wrench[..6 * k0]);
            self.left_cop[..k0].copy_from_slice(&old.left_cop[..k0]);
            self.right_cop[..k0].copy_from_slice(&old.right_cop[..k0]);
        }
    }

    /// Whether every array has `n` samples.
    pub(super) fn fits(&self, n: usize) -> bool {
        self.tau.len() == n * self.nj
            && self.left_wrench.len() == 6 * n
            && self.right_wrench.len() == 6 * n
            && self.left_cop.len() == n
            && self.right_cop.len() == n
    }
}

impl Pattern {
    /// Joint torques of sample `k` (N m).
    pub fn tau_at(&self, k: usize) -> &[f64] {
        self.dynamics.tau_at(k)
    }
}

/// The feet on the ground in `phase`.
fn support_of(phase: Phase) -> Support {
    match phase {
        Phase::LeftSupport => Support::Left,
        Phase::RightSupport => Support::Right,
        Phase::DoubleSupport => Support::Double,
    }
}

impl Generator {
    /// Fills the inverse dynamics of samples `samples` of `pattern` from its final `q`, `v`,
    /// `a` and phases, with the multibody buffers `data` (of the full model).
    pub(super) fn fill_dynamics(
        &self,
        data: &mut Data,
        pattern: &mut Pattern,
        samples: std::ops::Range<usize>,
    ) -> Result<(), Error> {
        let model = self.robot.model();
        let nj = model.njoints();
        for k in samples {
            let support = support_of(pattern.stage1.phase[k]);
            let out = inverse_dynamics(
                model,
                data,
                pattern.q_at(k),
                pattern.v_at(k),
                pattern.a_at(k),
                &self.soles,
                support,
            )?;
            let d = &mut pattern.dynamics;
            d.tau[k * nj..(k + 1) * nj].copy_from_slice(out.tau);
            let [left, right] = &out.contact.feet;
            for (dst, w) in [
                (&mut d.left_wrench, &left.wrench),
                (&mut d.right_wrench, &right.wrench),
            ] {
                dst[6 * k..6 * k + 3].copy_from_slice(w.force.as_slice());
                dst[6 * k + 3..6 * k + 6].copy_from_slice(w.moment.as_slice());
            }
            d.left_cop[k] = left.cop;
            d.right_cop[k] = right.cop;
        }
        Ok(())
    }

    /// Lists the joints whose torque exceeds the URDF effort limit over the whole pattern.
    pub(super) fn check_efforts(&self, pattern: &mut Pattern) {
        let model = self.robot.model();
        let d = &mut pattern.dynamics;
        d.effort_excesses.clear();
        let n = pattern.stage1.t.len();
        for (j, limits) in model.limits.iter().enumerate() {
            let limit = limits.effort;
            let mut excess: Option<EffortExcess> = None;
            for k in 0..n {
                let torque = d.tau[k * d.nj + j];
                let over = torque.abs() - limit;
                if over <= 0.0 {
                    continue;
                }
                let e = excess.get_or_insert(EffortExcess {
                    joint: j,
                    peak_sample: k,
                    peak_time: pattern.stage1.t[k],
                    torque,
                    limit,
                    excess: over,
                    samples: (k, k),
                    count: 0,
                });
                e.count += 1;
                e.samples.1 = k;
                if over > e.excess {
                    e.peak_sample = k;
                    e.peak_time = pattern.stage1.t[k];
                    e.torque = torque;
                    e.excess = over;
                }
            }
            if let Some(e) = excess {
                d.effort_excesses.push(e);
            }
        }
    }
}
