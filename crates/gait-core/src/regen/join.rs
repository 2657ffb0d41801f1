//! The filter's side of a join (paper 5.2): the states a filter run starts from, the states a
//! pattern keeps for a later regeneration, and the least-squares fix of a correction pass's
//! first samples after the join.

use nalgebra::{DMatrix, DVector, Vector3};

use crate::preview::{CartState, CartTable, PreviewGains, PreviewState};

/// The start of one correction pass (paper eq. 14) continued from an earlier pattern: the
/// pass's controller states at the first sample and its response gains.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CorrectionStart {
    /// Controller state of the x-axis correction (cart state and error integral).
    pub x: PreviewState,
    /// Same, y axis.
    pub y: PreviewState,
    /// The response gains `[x, y]` the pass divided its targets by (see
    /// [`crate::filter::FilterOutput`]).
    pub gain: [f64; 2],
}

/// The states a filter starts from (for a regeneration, those of the old pattern at the
/// connection sample; paper 5.2).
///
/// Pass 1 starts from `x`, `y`; correction pass `p >= 2` from `corrections[p - 2]` (with its
/// gains, instead of estimating them) or, beyond the slice, from zero. A regeneration gives
/// every pass of the old pattern its own state at the connection, so that each pass continues
/// the old pass of the same rank and the final waist (pass 1 plus the corrections) keeps its
/// position, velocity and acceleration there; the filter then runs at least
/// `corrections.len()` correction passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterStart<'a> {
    /// Pass-1 controller state of the x axis.
    pub x: PreviewState,
    /// Pass-1 controller state of the y axis.
    pub y: PreviewState,
    /// Whether the pattern starts at rest, free to choose its first posture. Then each
    /// correction pass not in `corrections` starts at rest at its first target (a standing
    /// robot whose multibody ZMP is off the reference by `e` starts with its waist shifted to
    /// cancel `e`); otherwise it starts at zero so the waist stays continuous.
    pub from_rest: bool,
    /// Starts of the first correction passes (pass 2 first); empty from rest.
    pub corrections: &'a [CorrectionStart],
}

/// What a pattern keeps for a later regeneration: the controller state of every filter pass
/// at every sample (paper 5.2, "the initial value of the state vector ... obtained from the
/// Preview Controller when generating the original pattern").
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FilterStates {
    /// Pass-1 controller state (cart state and error integral) of each sample, x axis.
    pub pass1_x: Vec<PreviewState>,
    /// Same, y axis.
    pub pass1_y: Vec<PreviewState>,
    /// Controller state of correction pass `p >= 2` at sample `k`, x axis, at
    /// `[(p - 2) * len + k]` (each pass of a regeneration continues the old one).
    pub corrections_x: Vec<PreviewState>,
    /// Same, y axis.
    pub corrections_y: Vec<PreviewState>,
    /// Response gains `[x, y]` of every correction pass run, pass 2 first.
    pub correction_gains: Vec<[f64; 2]>,
}

impl FilterStates {
    /// Buffers for `capacity` samples and `passes` filter passes.
    pub(crate) fn with_capacity(capacity: usize, passes: usize) -> Self {
        FilterStates {
            pass1_x: Vec::with_capacity(capacity),
            pass1_y: Vec::with_capacity(capacity),
            corrections_x: Vec::with_capacity(capacity * passes),
            corrections_y: Vec::with_capacity(capacity * passes),
            correction_gains: Vec::with_capacity(passes),
        }
    }

    /// Whether the arrays fit a pattern of `n` samples.
    pub(crate) fn fits(&self, n: usize) -> bool {
        let c = self.correction_gains.len();
        self.pass1_x.len() == n
            && self.pass1_y.len() == n
            && self.corrections_x.len() == n * c
            && self.corrections_y.len() == n * c
    }

    /// The start of a filter run continuing these states at sample `k` of a pattern of `n`
    /// samples; the correction passes' starts go into `corrections` (cleared first; sized
    /// for the passes, so this allocates nothing).
    pub(crate) fn start_at<'a>(
        &self,
        k: usize,
        n: usize,
        corrections: &'a mut Vec<CorrectionStart>,
    ) -> FilterStart<'a> {
        corrections.clear();
        for (q, gain) in self.correction_gains.iter().enumerate() {
            corrections.push(CorrectionStart {
                x: self.corrections_x[q * n + k],
                y: self.corrections_y[q * n + k],
                gain: *gain,
            });
        }
        FilterStart {
            x: self.pass1_x[k],
            y: self.pass1_y[k],
            from_rest: false,
            corrections,
        }
    }
}

/// Fewest filter passes a regeneration runs with the join fix
/// ([`crate::filter::FilterConfig::join_fix`]), at most
/// [`crate::filter::FilterConfig::max_passes`], when its old pattern had fewer: a streamed
/// regeneration cannot add a pass once its first samples are final, and the new swing's
/// disturbance after a join needs five (the paper's step change: 5.99, 1.18, 0.75 mm outside
/// its join window after passes 3, 4 and 5, docs/method.md), more than a walk from rest that
/// converges by pass 3. Without the join fix a regeneration continues the old pattern's
/// passes only (with the old command it reproduces the old pattern).
pub const CONTINUED_PASSES: usize = 5;

impl FilterStart<'_> {
    /// The passes a run from this start runs at least, and the first it may return, with at
    /// most `max_passes`: 1 from rest; for a continued start every pass it continues and,
    /// with the join fix (`join_fix`), at least [`CONTINUED_PASSES`]. A streamed run runs
    /// exactly these.
    pub(crate) fn min_passes(&self, max_passes: usize, join_fix: bool) -> usize {
        let continued = self.corrections.len() + 1;
        let least = if self.from_rest {
            1
        } else if join_fix {
            continued.max(CONTINUED_PASSES)
        } else {
            continued
        };
        least.min(max_passes)
    }

    /// The response gains `[x, y]` of a continued start's correction pass `pass >= 2` that
    /// the old pattern did not run: the old pattern's last correction gains, else
    /// `response`. Fixed before the pass runs (a streamed run cannot measure them first).
    pub(crate) fn added_pass_gain(&self, response: [f64; 2]) -> [f64; 2] {
        self.corrections.last().map_or(response, |c| c.gain)
    }
}

/// Samples after a join that [`JoinFix`] adjusts: the preview horizon, at most
/// [`JOIN_WINDOW_MAX`]. The remaining error falls with the window up to about the horizon
/// (docs/method.md, "The join").
pub(crate) fn join_window(gains: &PreviewGains) -> usize {
    gains.n_preview().clamp(1, JOIN_WINDOW_MAX)
}

/// Time (s) after a join over which a thinned pass
/// ([`crate::filter::FilterConfig::intermediate_spacing`]) is still evaluated at every sample:
/// the new swing's disturbance right after the join is faster than the spacing resolves
/// (docs/method.md gives the measurement that chose 0.4 s).
pub(crate) const JOIN_DENSE: f64 = 0.4;

/// Largest [`JoinFix`] window (samples): its matrix is formed once, in `O(W^3)`.
pub(crate) const JOIN_WINDOW_MAX: usize = 240;

/// Samples after the start of a run joined to an old pattern over which a thinned pass is
/// still evaluated at every sample ([`JOIN_DENSE`]), at sampling period `dt`; 0 from rest.
pub(crate) fn dense_after_join(start: &FilterStart<'_>, dt: f64, n: usize) -> usize {
    if start.from_rest {
        0
    } else {
        ((JOIN_DENSE / dt).round() as usize).min(n)
    }
}

/// A least-squares fix of a correction pass's first samples after a join to an old pattern
/// or after the start of a walk from rest.
///
/// A regeneration fixes the waist's state at the join, and the new swing disturbs the
/// multibody ZMP right from there. The preview servo weighs its whole horizon and answers such
/// a short, early disturbance too smoothly, leaving errors of tens of mm in the first samples;
/// iterating does not remove them. From rest the servo errs the other way: it leaves the
/// state of rest for the path its preview asks for within one sample, a ZMP spike at
/// sample 1. This adds jerks `u(0..W)` from a zero state that minimise
/// the servo's residual `target - C x` over samples `1..=W` of the cart-table model, with the
/// state brought back to zero at sample `W` (so nothing changes after it) and a small weight on
/// the jerks. Its matrix `(H^T H + λ I)^{-1} H^T` depends on the model only, so it is formed
/// once; applying it is a `W x (W + 3)` product into a [`JoinScratch`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JoinFix {
    /// `W x (W + 3)`: residuals `1..=W` and the three terminal rows to jerks.
    solve: DMatrix<f64>,
    /// The cart-table model.
    cart: CartTable,
}

/// The buffers [`JoinFix::apply`] writes, sized once for its window.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JoinScratch {
    /// Residual rows, then the terminal rows (zero).
    rhs: DVector<f64>,
    /// Jerks.
    jerks: DVector<f64>,
}

impl JoinFix {
    /// The fix of the first `window` samples for the cart-table `cart`. Allocates.
    pub(crate) fn new(cart: &CartTable, window: usize) -> Self {
        let w = window;
        let mut h = DMatrix::<f64>::zeros(w + 3, w);
        // Response of the state at sample k to a unit jerk at sample j < k: A^{k-1-j} B.
        let mut powers = Vec::with_capacity(w);
        let mut v = cart.b;
        for _ in 0..w {
            powers.push(v);
            v = cart.a * v;
        }
        let terminal_weight = 1e3;
        for j in 0..w {
            for k in (j + 1)..=w {
                let x = powers[k - 1 - j];
                h[(k - 1, j)] = (cart.c * x)[0];
                if k == w {
                    // Terminal state, scaled to comparable units (m, m/s * 0.1 s, ...).
                    h[(w, j)] = terminal_weight * x[0];
                    h[(w + 1, j)] = terminal_weight * 0.1 * x[1];
                    h[(w + 2, j)] = terminal_weight * 0.01 * x[2];
                }
            }
        }
        let lambda = 1e-9;
        let normal = h.transpose() * &h + DMatrix::<f64>::identity(w, w) * lambda;
        let solve = match normal.cholesky() {
            Some(c) => c.solve(&h.transpose()),
            None => DMatrix::zeros(w, w + 3),
        };
        JoinFix { solve, cart: *cart }
    }

    /// The samples it adjusts (`W`).
    pub(crate) fn window(&self) -> usize {
        self.solve.nrows()
    }

    /// Buffers for [`JoinFix::apply`].
    pub(crate) fn new_scratch(&self) -> JoinScratch {
        let w = self.window();
        JoinScratch {
            rhs: DVector::zeros(w + 3),
            jerks: DVector::zeros(w),
        }
    }

    /// Adds the fix to `correction` (the servo's samples), whose targets are `target`.
    pub(crate) fn apply(&self, s: &mut JoinScratch, target: &[f64], correction: &mut [CartState]) {
        let w = s.jerks.len();
        if target.len() <= w {
            return;
        }
        for k in 1..=w {
            s.rhs[k - 1] = target[k] - correction[k].zmp;
        }
        s.rhs.rows_mut(w, 3).fill(0.0);
        self.solve.mul_to(&s.rhs, &mut s.jerks);
        let mut x = Vector3::zeros();
        for (k, c) in correction.iter_mut().enumerate().take(w + 1) {
            c.x += x;
            c.zmp += self.cart.zmp(&x);
            if k < w {
                x = self.cart.advance(&x, s.jerks[k]);
            }
        }
    }
}
