//! The correction passes `p >= 2` of the filter (paper eq. 14).
//!
//! The previous pass left the error `p_ref - p_mb,p-1`. A preview servo of the cart-table
//! model tracks that ZMP shift and gives a waist correction `Δx(k)` (position, velocity,
//! acceleration), added to the previous pass's waist; the whole pattern is then evaluated
//! again. This is Kajita's dynamics filter iterated; it converges while the cart-table model
//! predicts the direction and size of the multibody ZMP's response to a waist shift.

use super::thinning::Evaluations;
use super::{
    DynamicsFilter, FilterError, FilterOutput, FilterStart, FilterWorkspace, PassStats, Run,
};
use crate::multibody::WholeBodyData;
use crate::preview::{preview_track_into, CartState, PreviewGains, PreviewState};
use crate::regen::join::dense_after_join;

impl DynamicsFilter {
    /// Correction pass `pass >= 2` over all samples: its response gains, its targets, the
    /// servo (with the join fix for a continued start), the evaluations; returns its
    /// statistics.
    pub(super) fn correction_pass(
        &self,
        ws: &mut FilterWorkspace,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        start: &FilterStart<'_>,
        pass: usize,
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<PassStats, FilterError> {
        let n = out.len;
        let sum = self.config.preview_sum;
        let prev = (pass - 1) * out.capacity();
        let sc = &mut ws.scratch;
        let before = &out.zmp_passes[prev - out.capacity()..prev];
        let after = &out.zmp_passes[prev..prev + n];
        let continued = start.corrections.get(pass - 2);
        let (gain_x, gain_y) = match continued {
            Some(c) => (c.gain[0], c.gain[1]),
            // A pass the old pattern did not run: its gains fixed up front, as a streamed
            // run, which may run it (regen::join::CONTINUED_PASSES), must.
            None if !start.from_rest => {
                let [gx, gy] = start.added_pass_gain(self.response.gain);
                (gx, gy)
            }
            // Pass 0 not evaluated: no measured response for pass 2.
            None if pass == 2 && !self.config.evaluate_unfiltered => {
                (self.response.gain[0], self.response.gain[1])
            }
            None => (
                self.response.gain[0] * response_gain(&sc.dzmp_cart_x[..n], before, after, 0),
                self.response.gain[1] * response_gain(&sc.dzmp_cart_y[..n], before, after, 1),
            ),
        };
        out.correction_gains.push([gain_x, gain_y]);
        for k in 0..n {
            let (r, p) = (run.input.zmp_reference[k], out.zmp_passes[prev + k]);
            sc.reference_x[k] = (r[0] - p[0]) / gain_x;
            sc.reference_y[k] = (r[1] - p[1]) / gain_y;
        }
        let [gains_x, gains_y] = &self.correction_gains;
        let initial = |gains: &PreviewGains, target: f64| {
            if start.from_rest {
                PreviewState::at_rest(gains, target, sum)
            } else {
                PreviewState::default()
            }
        };
        let (init_x, init_y) = continued.map_or_else(
            || {
                (
                    initial(gains_x, sc.reference_x[0]),
                    initial(gains_y, sc.reference_y[0]),
                )
            },
            |c| (c.x, c.y),
        );
        preview_track_into(
            gains_x,
            &sc.reference_x[..n],
            init_x,
            sum,
            &mut sc.correction_x[..n],
        )?;
        preview_track_into(
            gains_y,
            &sc.reference_y[..n],
            init_y,
            sum,
            &mut sc.correction_y[..n],
        )?;
        if self.config.join_fix {
            // The correction starts from a fixed state: the old pattern's at a join, rest at
            // the start of a walk. Joined, the servo answers a disturbance that starts at the
            // join too smoothly (it weighs the whole horizon); from rest, it jumps onto the
            // path the preview asks for in one sample (the first step, a horizon ahead, needs
            // a motion already under way), a spike in the ZMP at sample 1 that grows pass by
            // pass (docs/method.md, "Correction weight"). Both are fixed on the first samples.
            let [jx, jy] = &mut ws.join;
            self.join_fix[0].apply(jx, &sc.reference_x[..n], &mut sc.correction_x[..n]);
            self.join_fix[1].apply(jy, &sc.reference_y[..n], &mut sc.correction_y[..n]);
        }
        run.wd.reset_seeds(run.whole_body);
        let dense = dense_after_join(start, self.gains.config().dt, n);
        let mut sums = [init_x.error_sum, init_y.error_sum];
        let mut ev = Evaluations::default();
        for k in 0..n {
            let c = [ws.scratch.correction_x[k], ws.scratch.correction_y[k]];
            self.correction_step(
                ws,
                run,
                out,
                (pass, k),
                c,
                (&mut sums, &mut ev),
                (self.thinned(pass), dense),
                on_state,
            )?;
        }
        Ok(ev.stats())
    }

    /// Correction pass `pass >= 2` (eq. 14) at sample `k`: adds the cart-table correction `c`
    /// (x, y) to the waist, records the pass's controller state (error integrals in `sums`)
    /// and takes the multibody ZMP ([`DynamicsFilter::pass_zmp`]; thinned when `thin`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn correction_step(
        &self,
        ws: &mut FilterWorkspace,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        (pass, k): (usize, usize),
        c: [CartState; 2],
        (sums, ev): (&mut [f64; 2], &mut Evaluations),
        (thin, dense): (bool, usize),
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<(), FilterError> {
        let base = (pass - 2) * out.capacity();
        out.cart_x[k] += c[0].x;
        out.cart_y[k] += c[1].x;
        ws.scratch.dzmp_cart_x[k] = self.response.gain[0] * c[0].zmp;
        ws.scratch.dzmp_cart_y[k] = self.response.gain[1] * c[1].zmp;
        out.corrections_x[base + k] = PreviewState::new(c[0].x, sums[0]);
        out.corrections_y[base + k] = PreviewState::new(c[1].x, sums[1]);
        sums[0] += c[0].error;
        sums[1] += c[1].error;
        self.pass_zmp(run, out, (pass, k), (thin, dense), ev, on_state)?;
        Ok(())
    }
}

/// The multibody ZMP's response to a waist update, relative to the cart-table model's, on one
/// axis: the least-squares gain `a` of `Δp_mb ≈ a Δp_cart` between two passes. The
/// cart-table model takes the whole mass to move with the waist; in the robot the stance
/// leg's links move less, so a waist shift moves the multibody ZMP less than the model says
/// (`a < 1`). Dividing the next correction's target by `a` is a secant step: with `a = 1` it is
/// Kajita's plain correction. Clamped to `[0.25, 2]`; 1 when the update was too small to tell.
fn response_gain(dzmp_cart: &[f64], before: &[[f64; 2]], after: &[[f64; 2]], axis: usize) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for ((dc, b), a) in dzmp_cart.iter().zip(before).zip(after) {
        num += dc * (a[axis] - b[axis]);
        den += dc * dc;
    }
    let n = dzmp_cart.len().max(1) as f64;
    if den / n <= 1e-12 || !den.is_finite() || !num.is_finite() {
        return 1.0;
    }
    (num / den).clamp(0.25, 2.0)
}
