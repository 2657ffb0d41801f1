//! A continued run (a regeneration) streamed: the passes run as a wavefront, so the first
//! samples of the final pass are final long before the last.
//!
//! Pass `p >= 2` at sample `k` needs pass `p - 1`'s multibody ZMP up to `k + N` (its preview
//! window of `N` samples) and, for the join fix, its servo up to the fix's window `W`; pass 1
//! is causal. So [`DynamicsFilter::stream_advance`] works out, from the final pass down, how
//! far each pass must be, and advances them in order, pass 1 first. Each pass runs the same
//! per-sample steps as [`DynamicsFilter::run_into`] (`pass1_step`, `correction_step`); the
//! correction servo sums its preview window per sample (Kajita's window, as
//! [`PreviewSum::Windowed`]) instead of by the backward recursion over the whole pass, which
//! is equal to round-off. A streamed run runs a fixed number of passes, the fewest a
//! continued [`DynamicsFilter::run_into`] runs (the old pattern's, with the join fix at least
//! [`crate::regen::join::CONTINUED_PASSES`], at most `max_passes`), where that one would add
//! passes while the tolerance is missed.

use super::{
    lipm_cart, CartState, CorrectionStart, DynamicsFilter, Evaluations, FilterError, FilterInput,
    FilterOutput, FilterStart, FilterWorkspace, Pass1, PassStats, PreviewState, PreviewSum, Run,
};
use crate::multibody::{Model, WholeBody, WholeBodyData};
use crate::preview::{windowed_preview, PreviewGains};
use crate::regen::join::dense_after_join;

/// A correction pass's servo between samples.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Servo {
    /// Controller states (cart-table correction and error integral).
    x: PreviewState,
    y: PreviewState,
    /// The response gains the targets are divided by.
    gain: [f64; 2],
    /// Targets computed (samples `..targets`).
    targets: usize,
    /// The next sample.
    next: usize,
    /// Error integrals recorded with the pass's states.
    sums: [f64; 2],
    /// Its multibody evaluations (`ev.done`: samples final).
    ev: Evaluations,
}

/// The state of a streamed run, its buffers sized at construction.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Stream {
    pub(super) active: bool,
    /// Samples of the run.
    n: usize,
    /// The final pass.
    passes: usize,
    /// Samples after the join at which a thinned pass 1 is evaluated at every sample.
    dense: usize,
    /// The join fix's window (0: no fix).
    fix: usize,
    /// Pass 0's evaluations, if it is evaluated.
    pass0: Option<Evaluations>,
    pass1: Pass1,
    /// Passes `2..=passes`.
    servos: Vec<Servo>,
    /// Targets of the correction passes, `[(p - 2) * capacity + k]`.
    targets_x: Vec<f64>,
    targets_y: Vec<f64>,
    /// A correction pass's first `fix + 1` samples, fixed before they are evaluated.
    fixed_x: Vec<CartState>,
    fixed_y: Vec<CartState>,
    capacity: usize,
}

impl Stream {
    pub(super) fn new(capacity: usize, max_passes: usize, fix_max: usize) -> Self {
        let corrections = max_passes.saturating_sub(1);
        Stream {
            active: false,
            n: 0,
            passes: 0,
            dense: 0,
            fix: 0,
            pass0: None,
            pass1: Pass1::default(),
            servos: Vec::with_capacity(corrections),
            targets_x: crate::math::written(capacity * corrections, 0.0),
            targets_y: crate::math::written(capacity * corrections, 0.0),
            fixed_x: vec![CartState::default(); fix_max + 1],
            fixed_y: vec![CartState::default(); fix_max + 1],
            capacity,
        }
    }
}

fn refused(name: &'static str, value: f64, expected: &'static str) -> FilterError {
    FilterError::Parameter {
        name,
        value,
        expected,
    }
}

impl DynamicsFilter {
    /// Starts a streamed run over `input` from a continued `start` (a regeneration: not from
    /// rest, every correction pass continued), for [`DynamicsFilter::stream_advance`] to
    /// advance. Nothing is evaluated yet. Allocates nothing.
    ///
    /// # Errors
    /// [`FilterError::Size`] as [`DynamicsFilter::run_into`]; [`FilterError::Parameter`] for a
    /// start from rest, no filter pass (`max_passes == 0`), the infinite-horizon preview sum,
    /// or a thinned pass 1 that would be the last pass.
    pub fn stream_start(
        &self,
        ws: &mut FilterWorkspace,
        input: &FilterInput<'_>,
        start: FilterStart<'_>,
        out: &mut FilterOutput,
    ) -> Result<(), FilterError> {
        ws.stream.active = false;
        let n = self.check_input(ws, input, out)?;
        if start.from_rest {
            return Err(refused(
                "FilterStart::from_rest",
                1.0,
                "a continued start (a regeneration) for a streamed run",
            ));
        }
        if self.config.max_passes == 0 {
            return Err(refused(
                "max_passes",
                0.0,
                "at least 1 for a streamed run (no filter to stream)",
            ));
        }
        if self.config.preview_sum == PreviewSum::Recursive {
            return Err(refused(
                "preview_sum",
                f64::NAN,
                "Windowed or WindowedRecursive for a streamed run (it sums Kajita's window)",
            ));
        }
        let passes = start.min_passes(self.config.max_passes, self.config.join_fix);
        if passes == 1 && self.stride > 1 {
            return Err(refused(
                "intermediate_spacing",
                self.config.intermediate_spacing,
                "0 when the streamed run's last pass is pass 1 (the old pattern had one pass)",
            ));
        }
        out.len = n;
        out.passes.clear();
        out.correction_gains.clear();
        out.converged = false;
        self.pass1_feedforward(ws, input, n)?;
        let dense = dense_after_join(&start, self.gains.config().dt, n);
        let st = &mut ws.stream;
        st.servos.clear();
        for p in 2..=passes {
            // A pass the old pattern did not run starts at zero with fixed gains, as in
            // DynamicsFilter::run_into.
            let c = start
                .corrections
                .get(p - 2)
                .copied()
                .unwrap_or(CorrectionStart {
                    gain: start.added_pass_gain(self.response.gain),
                    ..CorrectionStart::default()
                });
            st.servos.push(Servo {
                x: c.x,
                y: c.y,
                gain: c.gain,
                targets: 0,
                next: 0,
                sums: [c.x.error_sum, c.y.error_sum],
                ev: Evaluations::default(),
            });
            out.correction_gains.push(c.gain);
        }
        let window = self.join_fix[0].window();
        st.fix = if self.config.join_fix && n > window {
            window
        } else {
            0
        };
        st.pass0 = if self.config.evaluate_unfiltered {
            Some(Evaluations::default())
        } else {
            out.zmp_passes[..n].fill([f64::NAN; 2]);
            None
        };
        st.pass1 = Pass1::new(&start);
        st.n = n;
        st.passes = passes;
        st.dense = dense;
        st.active = true;
        Ok(())
    }

    /// Advances the streamed run until samples `..goal` of its final pass are final (all of
    /// them at the end), calling `on_state(k, wd)` once per final sample, in order, with its
    /// whole-body state. Returns the samples final. When that is all of them, `out` is
    /// complete (statistics, gains, `converged`) and the run has ended. Allocates nothing.
    ///
    /// # Errors
    /// [`FilterError::Parameter`] without a run in progress (none started, or it ended, or
    /// an error ended it), [`FilterError::Size`] if `input` is not the run's, and a sample's
    /// failure ([`FilterError::AtSample`]), which ends the run.
    #[allow(clippy::too_many_arguments)]
    pub fn stream_advance(
        &self,
        ws: &mut FilterWorkspace,
        model: &Model,
        whole_body: &WholeBody,
        wd: &mut WholeBodyData,
        input: &FilterInput<'_>,
        out: &mut FilterOutput,
        goal: usize,
        mut on_state: impl FnMut(usize, &WholeBodyData),
    ) -> Result<usize, FilterError> {
        if !ws.stream.active {
            return Err(refused(
                "streamed run",
                f64::NAN,
                "one in progress (DynamicsFilter::stream_start)",
            ));
        }
        let run = &mut Run {
            model,
            whole_body,
            wd,
            input,
        };
        let result = self.advance(ws, run, out, goal, &mut on_state);
        if !matches!(result, Ok(done) if done < ws.stream.n) {
            ws.stream.active = false;
        }
        result
    }

    /// How far each pass must be final for samples `..goal` of the final pass: pass `p`
    /// final up to `k` needs its servo up to `max(k - 1, fix)` (a thinned pass `p` up to two
    /// strides further, to its next two evaluations), whose preview windows reach `N`
    /// samples further into pass `p - 1`.
    fn needs(&self, st: &Stream, goal: usize) -> [usize; 52] {
        let (n, passes, fix) = (st.n, st.passes, st.fix);
        let horizon = self.gains.n_preview();
        // Every pass but the final one is thinned with a spacing.
        let stride = self.stride;
        let lag = |p: usize| {
            if stride > 1 && p < passes {
                2 * stride
            } else {
                0
            }
        };
        let mut need = [0usize; 52];
        need[passes] = goal.min(n);
        for p in (2..=passes).rev() {
            need[p - 1] = match need[p] {
                0 => 0,
                k => ((k - 1 + lag(p)).max(fix) + horizon + 1).min(n),
            };
        }
        need
    }

    /// The input samples that [`DynamicsFilter::stream_advance`] to `goal` may evaluate the
    /// multibody model at (its sole references): `..` the returned sample. Pass 1 runs until
    /// its evaluations are final as far as the next pass needs, which with a spacing takes
    /// its next two evaluations, at most two strides further; the other passes stop before.
    pub fn stream_reach(&self, ws: &FilterWorkspace, goal: usize) -> usize {
        let st = &ws.stream;
        (self.needs(st, goal)[1] + 2 * self.stride + 2).min(st.n)
    }

    fn advance(
        &self,
        ws: &mut FilterWorkspace,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        goal: usize,
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<usize, FilterError> {
        let (n, passes, fix) = (ws.stream.n, ws.stream.passes, ws.stream.fix);
        super::SizeError::check("streamed run's samples", n, run.input.zmp_reference.len())?;
        super::SizeError::check("streamed run's samples", n, out.len)?;
        let stride = self.stride;
        let thin = move |p: usize| stride > 1 && p < passes;
        let need = self.needs(&ws.stream, goal);
        // Pass 1 (and pass 0 beside it).
        let mut p1 = ws.stream.pass1;
        if p1.k == 0 {
            run.wd.reset_seeds(run.whole_body);
        }
        let dense = ws.stream.dense;
        let thin1 = (thin(1), dense);
        while p1.ev.done < need[1] {
            let k = p1.k;
            if let Some(mut ev) = ws.stream.pass0 {
                [out.cart_x[k], out.cart_y[k]] = lipm_cart(run.input, k);
                self.pass_zmp(run, out, (0, k), (false, dense), &mut ev, &mut |_, _| {})?;
                ws.stream.pass0 = Some(ev);
            }
            let mut record = |k: usize, wd: &WholeBodyData| {
                if passes == 1 {
                    on_state(k, wd);
                }
            };
            let step = self.pass1_step(ws, run, out, &mut p1, thin1, &mut record);
            ws.stream.pass1 = p1;
            step?;
        }
        // The correction passes, each as far as the next needs.
        for (p, &need_p) in need.iter().enumerate().take(passes + 1).skip(2) {
            let mut s = ws.stream.servos[p - 2];
            while s.ev.done < need_p {
                let k = s.next;
                if k == 0 && fix > 0 {
                    for j in 0..=fix {
                        let c = self.servo_step(ws, out, p, &mut s, j);
                        (ws.stream.fixed_x[j], ws.stream.fixed_y[j]) = (c[0], c[1]);
                    }
                    let base = (p - 2) * ws.stream.capacity;
                    let (st, [jx, jy]) = (&mut ws.stream, &mut ws.join);
                    self.join_fix[0].apply(
                        jx,
                        &st.targets_x[base..base + fix + 1],
                        &mut st.fixed_x[..fix + 1],
                    );
                    self.join_fix[1].apply(
                        jy,
                        &st.targets_y[base..base + fix + 1],
                        &mut st.fixed_y[..fix + 1],
                    );
                }
                let c = if fix > 0 && k <= fix {
                    [ws.stream.fixed_x[k], ws.stream.fixed_y[k]]
                } else {
                    self.servo_step(ws, out, p, &mut s, k)
                };
                let last = p == passes;
                let mut record = |k: usize, wd: &WholeBodyData| {
                    if last {
                        on_state(k, wd);
                    }
                };
                let step = self.correction_step(
                    ws,
                    run,
                    out,
                    (p, k),
                    c,
                    (&mut s.sums, &mut s.ev),
                    (thin(p), dense),
                    &mut record,
                );
                step?;
                s.next += 1;
                ws.stream.servos[p - 2] = s;
            }
        }
        let done = match passes {
            1 => p1.ev.done,
            p => ws.stream.servos[p - 2].ev.done,
        };
        if done == n {
            self.finish_stream(ws, out);
        }
        Ok(done)
    }

    /// The servo of correction pass `p` at sample `k` (its targets extended as its preview
    /// window needs; pass `p - 1` is final that far).
    fn servo_step(
        &self,
        ws: &mut FilterWorkspace,
        out: &FilterOutput,
        p: usize,
        s: &mut Servo,
        k: usize,
    ) -> [CartState; 2] {
        let (st, sc) = (&mut ws.stream, &ws.scratch);
        let n = st.n;
        let horizon = self.gains.n_preview();
        let base = (p - 2) * st.capacity;
        let prev = (p - 1) * out.capacity();
        let end = (k + horizon).min(n - 1);
        while s.targets <= end {
            let j = s.targets;
            let (r, z) = (sc.reference_x[j], out.zmp_passes[prev + j]);
            let r_y = sc.reference_y[j];
            st.targets_x[base + j] = (r - z[0]) / s.gain[0];
            st.targets_y[base + j] = (r_y - z[1]) / s.gain[1];
            s.targets += 1;
        }
        // Targets beyond `end` are not read: the window reaches `k + N` only.
        let step = |targets: &[f64], gains: &PreviewGains, state: &mut PreviewState| {
            let t = &targets[base..base + n];
            state.step_tracking(gains, windowed_preview(gains, t, k), t[k])
        };
        let [gx, gy] = &self.correction_gains;
        [
            step(&st.targets_x, gx, &mut s.x),
            step(&st.targets_y, gy, &mut s.y),
        ]
    }

    /// The streamed run's statistics into `out`.
    fn finish_stream(&self, ws: &mut FilterWorkspace, out: &mut FilterOutput) {
        let st = &mut ws.stream;
        out.passes.push(match st.pass0 {
            Some(ev) => ev.stats(),
            None => PassStats::all(f64::NAN),
        });
        out.passes.push(st.pass1.ev.stats());
        for s in &st.servos {
            out.passes.push(s.ev.stats());
        }
        out.converged = out
            .passes
            .last()
            .is_some_and(|p| p.meets(self.config.tolerance));
        // Samples are final as the last pass reaches them: a streamed run returns its last.
        out.returned = out.passes.len() - 1;
        st.active = false;
    }
}
