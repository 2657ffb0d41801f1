//! A streamed regeneration's pattern final sample by sample: every array of the samples
//! before [`Pattern::ready`] is written as they become final, so that a pattern still
//! streaming can be regenerated from any sample already final (the online walker's use:
//! a new command joins without the old stream being finished first).
//!
//! At the start ([`Generator::stream_sizes`]) every array is sized to the whole pattern; the
//! samples before the connection are copied from the old pattern once the first samples
//! after the join are final ([`Generator::copy_history`], at the stream's next call or when
//! it ends), so that a controller's first new samples do not wait for a copy of the walk so
//! far ([`Pattern::history_pending`]). As the passes advance ([`Generator::stream_samples`])
//! the final samples' waist, multibody ZMP, each pass's ZMP and the filter's controller
//! states are copied from the filter's output, the numbers [`Generator::finish_pattern`]
//! writes at the end.

use super::{Generator, Pattern, Workspace};
use crate::filter::PassStats;
use crate::math::Vec3;
use crate::preview::PreviewState;

impl Generator {
    /// Sizes every array of a streamed regeneration's `pattern` to `k0 + n` samples (`n` the
    /// regenerated ones) for the streamed run's passes (started in `ws`: pass 0, pass 1 and
    /// its continued correction passes), leaving the samples `..k0` that it keeps of the old
    /// pattern to [`Generator::copy_history`]. The statistics are NaN until the run ends.
    pub(super) fn stream_sizes(&self, ws: &Workspace, pattern: &mut Pattern, k0: usize, n: usize) {
        let total = k0 + n;
        let corrections = ws.out.correction_gains.len();
        let passes = corrections + 2;
        pattern.passes.clear();
        pattern
            .passes
            .extend(std::iter::repeat_n(PassStats::all(f64::NAN), passes));
        pattern.returned_pass = passes - 1;
        pattern.converged = false;
        let nan = [f64::NAN; 2];
        pattern.zmp_multibody.resize(total, nan);
        pattern.zmp_passes.resize(passes * total, nan);
        for array in [
            &mut pattern.waist,
            &mut pattern.waist_velocity,
            &mut pattern.waist_acceleration,
        ] {
            array.resize(total, Vec3::zeros());
        }
        let states = &mut pattern.filter_states;
        let rest = PreviewState::default();
        states.pass1_x.resize(total, rest);
        states.pass1_y.resize(total, rest);
        states.corrections_x.resize(corrections * total, rest);
        states.corrections_y.resize(corrections * total, rest);
        states.correction_gains.clear();
        states
            .correction_gains
            .extend_from_slice(&ws.out.correction_gains);
    }

    /// Copies the samples `kept..k0` of `old` that a streamed regeneration's `pattern` keeps,
    /// sized by [`Generator::stream_sizes`] (the stage-1 plan, the joint trajectories, the
    /// dynamics, the waist, the ZMPs and the filter's states; those before `kept` are
    /// `old`'s already, but for each pass's ZMP and correction states, whose place in their
    /// arrays moves with the pattern's length: those from 0), and clears
    /// [`Pattern::history_pending`].
    pub(super) fn copy_history(
        &self,
        pattern: &mut Pattern,
        old: &Pattern,
        k0: usize,
        kept: usize,
    ) {
        let h = kept..k0;
        pattern.stage1.copy_history(&old.stage1, h.clone());
        super::generate::copy_samples(pattern, old, h.clone());
        let total = pattern.len();
        pattern.zmp_multibody[h.clone()].copy_from_slice(&old.zmp_multibody[h.clone()]);
        let last = old.passes.len().saturating_sub(1);
        for p in 0..pattern.passes.len() {
            pattern.zmp_passes[p * total..p * total + k0]
                .copy_from_slice(&old.zmp_of_pass(p.min(last))[..k0]);
        }
        for (array, old_array) in [
            (&mut pattern.waist, &old.waist),
            (&mut pattern.waist_velocity, &old.waist_velocity),
            (&mut pattern.waist_acceleration, &old.waist_acceleration),
        ] {
            array[h.clone()].copy_from_slice(&old_array[h.clone()]);
        }
        let (states, os) = (&mut pattern.filter_states, &old.filter_states);
        states.pass1_x[h.clone()].copy_from_slice(&os.pass1_x[h.clone()]);
        states.pass1_y[h.clone()].copy_from_slice(&os.pass1_y[h]);
        let m = old.len();
        for (array, old_array) in [
            (&mut states.corrections_x, &os.corrections_x),
            (&mut states.corrections_y, &os.corrections_y),
        ] {
            for q in 0..states.correction_gains.len() {
                let kept = &mut array[q * total..q * total + k0];
                // Before the connection: the old pass of this rank, zero if it had none.
                if q < os.correction_gains.len() {
                    kept.copy_from_slice(&old_array[q * m..q * m + k0]);
                } else {
                    kept.fill(PreviewState::default());
                }
            }
        }
        pattern.history_pending = false;
    }

    /// Copies samples `range` (final, at or after the connection `k0`) from the streamed
    /// run's output in `ws` into `pattern`, as [`Generator::finish_pattern`] would.
    pub(super) fn stream_samples(
        &self,
        ws: &Workspace,
        pattern: &mut Pattern,
        k0: usize,
        range: std::ops::Range<usize>,
    ) {
        let out = &ws.out;
        let total = pattern.len();
        let passes = pattern.passes.len();
        let corrections = passes - 2;
        let offset = *self.filter.waist_offset();
        let last = out.zmp_of_pass(passes - 1);
        for k in range {
            let i = k - k0;
            pattern.zmp_multibody[k] = last[i];
            for p in 0..passes {
                pattern.zmp_passes[p * total + k] = out.zmp_of_pass(p)[i];
            }
            let (cx, cy) = (out.cart_x[i], out.cart_y[i]);
            pattern.waist[k] = Vec3::new(cx[0] + offset.x, cy[0] + offset.y, offset.z);
            pattern.waist_velocity[k] = Vec3::new(cx[1], cy[1], 0.0);
            pattern.waist_acceleration[k] = Vec3::new(cx[2], cy[2], 0.0);
            let states = &mut pattern.filter_states;
            states.pass1_x[k] = out.start_x[i];
            states.pass1_y[k] = out.start_y[i];
            for q in 0..corrections {
                let (x, y) = out.corrections_of_pass(q + 2);
                states.corrections_x[q * total + k] = x[i];
                states.corrections_y[q * total + k] = y[i];
            }
        }
    }
}
