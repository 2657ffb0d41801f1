//! The pattern's inverse dynamics: joint torques, the two soles' contact wrenches and centres
//! of pressure of every sample, and the joints whose torque exceeds its effort limit.
//!
//! With the whole-body state on its one-pass route (always with the bundled robots), each
//! sample's torques and wrenches are computed as the filter records the sample, from what its
//! evaluation kept (`multibody/leg_torques.rs`: the legs' backward pass, the locked joints'
//! torques as a fixed linear form in the base's motion). Otherwise
//! [`crate::multibody::inverse_dynamics`] runs on the full model at each final sample
//! `(q, v, a)` after the filter. Either way the stage-1 phase says which feet carry the robot
//! ([`crate::multibody::contact`] for the split), and the arms, trunk and head (at their
//! nominal posture) have their holding torques in `tau` too.

use super::{Generator, Pattern};
use crate::math::Vec3;
use crate::multibody::{inverse_dynamics, ContactWrenches, Data, Support};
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
    /// Whether every torque of the samples finished so far is known to be within its effort
    /// limit (scanned as they are finished; `false` when not known): the effort check's
    /// shortcut.
    within: bool,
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
            within: false,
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

    /// Sizes the arrays for `total` samples; a regeneration of `old` keeps its effort check
    /// (the samples it keeps are [`PatternDynamics::copy_history`]'s).
    pub(super) fn prepare(&mut self, total: usize, nj: usize, old: Option<&Self>) {
        self.nj = nj;
        self.tau.resize(total * nj, 0.0);
        self.left_wrench.resize(total * 6, 0.0);
        self.right_wrench.resize(total * 6, 0.0);
        self.left_cop.resize(total, Vec3::zeros());
        self.right_cop.resize(total, Vec3::zeros());
        self.effort_excesses.clear();
        self.within = old.is_none_or(|old| old.within);
    }

    /// Copies samples `h` of `old` (the arrays sized by [`PatternDynamics::prepare`]).
    pub(super) fn copy_history(&mut self, old: &Self, h: std::ops::Range<usize>) {
        let (rj, r6) = (h.start * self.nj..h.end * self.nj, 6 * h.start..6 * h.end);
        self.tau[rj.clone()].copy_from_slice(&old.tau[rj]);
        self.left_wrench[r6.clone()].copy_from_slice(&old.left_wrench[r6.clone()]);
        self.right_wrench[r6.clone()].copy_from_slice(&old.right_wrench[r6]);
        self.left_cop[h.clone()].copy_from_slice(&old.left_cop[h.clone()]);
        self.right_cop[h.clone()].copy_from_slice(&old.right_cop[h]);
    }

    /// Writes sample `k`'s sole wrenches and CoPs.
    pub(super) fn put_contact(&mut self, k: usize, contact: &ContactWrenches) {
        let [left, right] = &contact.feet;
        for (dst, w) in [
            (&mut self.left_wrench, &left.wrench),
            (&mut self.right_wrench, &right.wrench),
        ] {
            dst[6 * k..6 * k + 3].copy_from_slice(w.force.as_slice());
            dst[6 * k + 3..6 * k + 6].copy_from_slice(w.moment.as_slice());
        }
        self.left_cop[k] = left.cop;
        self.right_cop[k] = right.cop;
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
pub(super) fn support_of(phase: Phase) -> Support {
    match phase {
        Phase::LeftSupport => Support::Left,
        Phase::RightSupport => Support::Right,
        Phase::DoubleSupport => Support::Double,
    }
}

impl Generator {
    /// A copy that computes no inverse dynamics (the pattern's [`PatternDynamics`] stays
    /// zero): the benchmarks' reference for what the dynamics adds. Not for other use.
    #[doc(hidden)]
    #[must_use]
    pub fn without_dynamics(&self) -> Generator {
        Generator {
            skip_dynamics: true,
            ..self.clone()
        }
    }

    /// Finishes the inverse dynamics of samples `samples` of `pattern` once the filter has
    /// recorded them: on the one-pass route the recorder computed them (checked finite here),
    /// otherwise [`Generator::fill_dynamics`] computes them, with the buffers `data`; then
    /// scans them against the effort limits for [`Generator::check_efforts`].
    pub(super) fn finish_dynamics(
        &self,
        data: &mut Data,
        pattern: &mut Pattern,
        samples: std::ops::Range<usize>,
    ) -> Result<(), Error> {
        if self.skip_dynamics {
            return Ok(());
        }
        if self.leg_torques.is_none() {
            self.fill_dynamics(data, pattern, samples.clone())?;
        }
        let d = &mut pattern.dynamics;
        let nj = d.nj;
        let tau = &d.tau[samples.start * nj..samples.end * nj];
        // One branch-free pass; a NaN is not within its limit.
        let efforts = &self.efforts;
        let within_limit = |t: &f64, l: &f64| t.abs() <= *l;
        let over = if nj == 0 {
            0
        } else {
            let over_in = |row: &[f64]| -> u64 {
                let row = row.iter().zip(efforts);
                row.map(|(t, l)| u64::from(!within_limit(t, l))).sum()
            };
            tau.chunks_exact(nj).map(over_in).sum::<u64>()
        };
        let within = over == 0;
        d.within &= within;
        // Within finite limits for every joint, every torque is finite.
        let limits_finite = efforts.len() == nj && efforts.iter().all(|l| l.is_finite());
        if (within && limits_finite) || tau.iter().all(|x| x.is_finite()) {
            return Ok(());
        }
        let k = samples.start + tau.iter().position(|x| !x.is_finite()).unwrap_or(0) / nj;
        let inputs = [
            ("q", pattern.q_at(k)),
            ("v", pattern.v_at(k)),
            ("a", pattern.a_at(k)),
        ];
        Err(crate::multibody::overflow("torques", &inputs).into())
    }

    /// Fills the inverse dynamics of samples `samples` of `pattern` from its final `q`, `v`,
    /// `a` and phases, with the multibody buffers `data` (of the full model).
    fn fill_dynamics(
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
            d.put_contact(k, out.contact);
        }
        Ok(())
    }

    /// Lists the joints whose torque exceeds the URDF effort limit over the whole pattern.
    pub(super) fn check_efforts(&self, pattern: &mut Pattern) {
        if self.skip_dynamics {
            return;
        }
        let model = self.robot.model();
        let d = &mut pattern.dynamics;
        d.effort_excesses.clear();
        let n = pattern.stage1.t.len();
        // Scanned as the samples were finished: usually no torque is over its limit.
        if d.within {
            return;
        }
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
