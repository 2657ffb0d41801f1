//! Pass 1 of the filter (paper eq. 13): Kajita's preview servo on the ZMP reference, with the
//! multibody ZMP error of the current sample in its integral.
//!
//! `u(k) = -G_i sum_{j<=k} e(j) - G_x x(k) - sum_j G_p(j) p_ref(k+j)` with
//! `e(j) = p_mb(j) - p_ref(j)` (Kajita's sign: output minus reference; the paper writes the
//! opposite sign with its own gain signs).

use nalgebra::Vector3;

use super::thinning::Evaluations;
use super::{
    DynamicsFilter, FilterError, FilterInput, FilterOutput, FilterStart, FilterWorkspace,
    PassStats, Run,
};
use crate::multibody::WholeBodyData;
use crate::preview::{preview_feedforward_into, PreviewState};
use crate::regen::join::dense_after_join;

/// Pass 1's state between samples ([`DynamicsFilter::pass1_step`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Pass1 {
    /// Controller state, x axis.
    pub(super) x: PreviewState,
    /// Same, y axis.
    pub(super) y: PreviewState,
    pub(super) ev: Evaluations,
    /// The next sample.
    pub(super) k: usize,
}

impl Pass1 {
    pub(super) fn new(start: &FilterStart<'_>) -> Self {
        Pass1 {
            x: start.x,
            y: start.y,
            ev: Evaluations::default(),
            k: 0,
        }
    }
}

/// Pass 0's waist cart states `[x, y]` at sample `k`: the LIPM CoM of stage 1.
pub(super) fn lipm_cart(input: &FilterInput<'_>, k: usize) -> [Vector3<f64>; 2] {
    let (c, v, a) = (
        input.com[k],
        input.com_velocity[k],
        input.com_acceleration[k],
    );
    [Vector3::new(c.x, v.x, a.x), Vector3::new(c.y, v.y, a.y)]
}

impl DynamicsFilter {
    /// Pass 1 over all samples, from `start`; returns its statistics.
    pub(super) fn pass1(
        &self,
        ws: &mut FilterWorkspace,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        start: &FilterStart<'_>,
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<PassStats, FilterError> {
        let n = out.len;
        self.pass1_feedforward(ws, run.input, n)?;
        let sc = &mut ws.scratch;
        let response = self.response;
        let g = self.gains.config().gravity;
        for k in 0..n {
            sc.dzmp_cart_x[k] = -response.zmp(0, &out.cart_x[k], g);
            sc.dzmp_cart_y[k] = -response.zmp(1, &out.cart_y[k], g);
        }
        run.wd.reset_seeds(run.whole_body);
        let dense = dense_after_join(start, self.gains.config().dt, n);
        let mut p1 = Pass1::new(start);
        for _ in 0..n {
            self.pass1_step(ws, run, out, &mut p1, (self.stride > 1, dense), on_state)?;
        }
        Ok(p1.ev.stats())
    }

    /// Pass 1 (eq. 13) at its next sample `p1.k`: records the controller state and waist,
    /// takes the multibody ZMP ([`DynamicsFilter::pass_zmp`]; thinned when `thin`) and steps
    /// the servo with its error.
    pub(super) fn pass1_step(
        &self,
        ws: &mut FilterWorkspace,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        p1: &mut Pass1,
        (thin, dense): (bool, usize),
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<(), FilterError> {
        let k = p1.k;
        out.start_x[k] = p1.x;
        out.start_y[k] = p1.y;
        out.cart_x[k] = p1.x.x;
        out.cart_y[k] = p1.y.x;
        let g = self.gains.config().gravity;
        let sc = &mut ws.scratch;
        sc.dzmp_cart_x[k] += self.response.zmp(0, &p1.x.x, g);
        sc.dzmp_cart_y[k] += self.response.zmp(1, &p1.y.x, g);
        let p = self.pass_zmp(run, out, (1, k), (thin, dense), &mut p1.ev, on_state)?;
        let r = run.input.zmp_reference[k];
        let sc = &ws.scratch;
        p1.x.step_feedforward(&self.gains, sc.feedforward_x[k], p[0] - r[0]);
        p1.y.step_feedforward(&self.gains, sc.feedforward_y[k], p[1] - r[1]);
        p1.k += 1;
        Ok(())
    }

    /// Pass 1's preview feed-forward of the ZMP reference (eq. 13's preview term), both axes,
    /// into the workspace; the reference is kept there too.
    pub(super) fn pass1_feedforward(
        &self,
        ws: &mut FilterWorkspace,
        input: &FilterInput<'_>,
        n: usize,
    ) -> Result<(), FilterError> {
        let sc = &mut ws.scratch;
        for (k, r) in input.zmp_reference.iter().enumerate() {
            sc.reference_x[k] = r[0];
            sc.reference_y[k] = r[1];
        }
        let sum = self.config.preview_sum;
        for (reference, feedforward) in [
            (&sc.reference_x, &mut sc.feedforward_x),
            (&sc.reference_y, &mut sc.feedforward_y),
        ] {
            preview_feedforward_into(&self.gains, &reference[..n], sum, &mut feedforward[..n])?;
        }
        Ok(())
    }
}
