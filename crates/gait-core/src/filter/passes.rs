//! A pass's statistics and the choice of the pass a run returns: the best exact pass so far,
//! never a worse one (see the [module docs](super)).

use super::{FilterOutput, Scratch};

/// The largest and RMS multibody ZMP error of one pass (m), over both horizontal axes
/// (the error of a sample is the distance between the multibody ZMP and the reference). All
/// NaN for pass 0 when it is not evaluated ([`super::FilterConfig::evaluate_unfiltered`]); infinite
/// for a pass that failed at a sample.
///
/// A regenerated pattern's first [`JOIN_WINDOW`] seconds after the join are reported apart:
/// there the waist's state is fixed by the old pattern and the new swing disturbs the ZMP at
/// once, so the tolerance is not reachable; the window is held to [`JOIN_BOUND`] instead.
#[derive(Debug, Clone, Copy, Default)]
pub struct PassStats {
    /// Largest error over every sample (m).
    pub max_error: f64,
    /// Root mean square of the error (m).
    pub rms_error: f64,
    /// Largest error over the join window of a regenerated pattern (m); NaN without a join.
    pub join_max_error: f64,
    /// Largest error outside the join window (m): `max_error` without a join.
    pub outside_max_error: f64,
}

/// The join window (s): the samples of a regenerated pattern this long after the join,
/// where the thinned passes are evaluated at every sample too.
pub const JOIN_WINDOW: f64 = crate::regen::join::JOIN_DENSE;

/// The bound (m) on the largest error in the join window ([`PassStats::join_max_error`]) for
/// a pattern to count as converged: the 3 mm the paper reports right after a regeneration.
pub const JOIN_BOUND: f64 = 3e-3;

/// Equal when every statistic is, NaN (not evaluated, no join) equal to NaN.
impl PartialEq for PassStats {
    fn eq(&self, other: &Self) -> bool {
        let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
        same(self.max_error, other.max_error)
            && same(self.rms_error, other.rms_error)
            && same(self.join_max_error, other.join_max_error)
            && same(self.outside_max_error, other.outside_max_error)
    }
}

impl PassStats {
    /// Whether the pass met `tolerance` (m) outside the join window and [`JOIN_BOUND`] in it.
    pub fn meets(&self, tolerance: f64) -> bool {
        self.outside_max_error <= tolerance
            && (self.join_max_error.is_nan() || self.join_max_error <= JOIN_BOUND)
    }

    /// Every statistic `value` (NaN: not evaluated; infinite: failed).
    pub const fn all(value: f64) -> Self {
        PassStats {
            max_error: value,
            rms_error: value,
            join_max_error: value,
            outside_max_error: value,
        }
    }
}

/// The best exact pass of a run so far ([`super::DynamicsFilter::run_into`]): the one returned.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Best {
    /// The pass, once one was offered.
    pub(super) pass: Option<usize>,
    /// Its largest error (m).
    max_error: f64,
    /// Whether it met the tolerance ([`PassStats::meets`]).
    meets: bool,
    /// Its statistics.
    pub(super) stats: PassStats,
    /// Passes offered since the best one that were not better.
    not_better: usize,
}

impl Best {
    /// Passes in a row that may fail to improve on the best before the run stops: one worse
    /// pass may precede a better one (the secant gain of the next pass corrects its step),
    /// two in a row have not been seen to.
    const PATIENCE: usize = 2;

    /// Offers exact pass `pass` with `stats`: kept (its waist copied into the scratch) when
    /// it is better than the best: it meets `tolerance` (m, [`PassStats::meets`]) and the
    /// best does not, or both or neither do and its largest error is below the best's. (A
    /// regenerated pattern's largest error is mostly its join window's, so a pass with a
    /// smaller one may still miss the tolerance outside it.)
    pub(super) fn offer(
        &mut self,
        pass: usize,
        stats: PassStats,
        tolerance: f64,
        out: &FilterOutput,
        sc: &mut Scratch,
    ) {
        let meets = stats.meets(tolerance);
        let better = self.pass.is_none()
            || (meets && !self.meets)
            || (meets == self.meets && stats.max_error < self.max_error);
        if better && stats.max_error.is_finite() {
            *self = Best {
                pass: Some(pass),
                max_error: stats.max_error,
                meets,
                stats,
                not_better: 0,
            };
            let n = out.len;
            sc.best_x[..n].copy_from_slice(&out.cart_x[..n]);
            sc.best_y[..n].copy_from_slice(&out.cart_y[..n]);
        } else if self.pass.is_some() {
            self.not_better += 1;
        }
    }

    /// Whether the best pass met `tolerance` (m) outside the join window and the join's
    /// bound in it ([`PassStats::meets`]).
    pub(super) fn met(&self, tolerance: f64) -> bool {
        self.pass.is_some() && self.stats.meets(tolerance)
    }

    /// Whether the last [`Best::PATIENCE`] passes did not improve on the best.
    pub(super) fn stalled(&self) -> bool {
        self.not_better >= Self::PATIENCE
    }
}
