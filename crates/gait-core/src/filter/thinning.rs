//! A pass's multibody evaluations: at every sample, or thinned
//! ([`super::FilterConfig::intermediate_spacing`]) with the discrepancy between the
//! multibody and the response model's ZMP interpolated between evaluations; and the pass's
//! error statistics.

use nalgebra::Vector3;

use super::{waist_reference_yawed, DynamicsFilter, FilterError, FilterOutput, PassStats, Run};
use crate::multibody::{whole_body_state, WholeBodyData, WholeBodyReference};

impl DynamicsFilter {
    /// The multibody ZMP of sample `k` of pass `pass`, its waist in `out.cart_*[k]`. Not
    /// thinned, it is evaluated and `on_state` called. Thinned
    /// ([`FilterConfig::intermediate_spacing`]), it is evaluated only at every stride-th
    /// sample after the first `dense` and at the last, without `on_state` (a thinned pass is
    /// never the returned one); in between it is the response model's
    /// ZMP of the waist plus the discrepancy at the last evaluation, and the discrepancy is
    /// interpolated into `out.zmp_passes` as evaluations arrive ([`GapFill`]). Samples
    /// `..ev.done` of the output are final. Returns the ZMP the pass takes at `k`.
    pub(super) fn pass_zmp(
        &self,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        (pass, k): (usize, usize),
        (thin, dense): (bool, usize),
        ev: &mut Evaluations,
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<[f64; 2], FilterError> {
        let (n, stride) = (out.len, self.stride);
        let (response, g) = (self.response, self.gains.config().gravity);
        let base = pass * out.capacity();
        let (cx, cy) = (out.cart_x[k], out.cart_y[k]);
        let modelled = [response.zmp(0, &cx, g), response.zmp(1, &cy, g)];
        if thin && !(k < dense || (k - dense) % stride == 0 || k + 1 == n) {
            return Ok([modelled[0] + ev.held[0], modelled[1] + ev.held[1]]);
        }
        let p = self.zmp_at(run, &cx, &cy, pass, k)?;
        ev.evaluated += 1;
        let r = run.input.zmp_reference[k];
        let e = ev.acc.add(p[0] - r[0], p[1] - r[1]);
        if k < dense {
            ev.join_max = Some(ev.join_max.unwrap_or(0.0).max(e));
        } else {
            ev.outside_max = ev.outside_max.max(e);
        }
        if !thin {
            // A thinned pass is never the returned one: its states are not the pattern's.
            on_state(k, run.wd);
        }
        ev.held = [p[0] - modelled[0], p[1] - modelled[1]];
        out.zmp_passes[base + k] = p;
        if !thin {
            ev.done = k + 1;
            return Ok(p);
        }
        let (zmp, cart_x, cart_y) = (&mut out.zmp_passes, &out.cart_x, &out.cart_y);
        let mut fill = |j: usize, d: [f64; 2]| {
            zmp[base + j] = [
                d[0] + response.zmp(0, &cart_x[j], g),
                d[1] + response.zmp(1, &cart_y[j], g),
            ];
        };
        if let Some(done) = ev.gap.push(k, ev.held, &mut fill) {
            ev.done = done;
        }
        if k + 1 == n {
            ev.gap.finish(&mut fill);
            ev.done = n;
        }
        Ok(p)
    }

    /// The multibody ZMP of sample `k` with the waist cart states `cx`, `cy`.
    #[inline]
    fn zmp_at(
        &self,
        run: &mut Run<'_, '_>,
        cx: &Vector3<f64>,
        cy: &Vector3<f64>,
        pass: usize,
        k: usize,
    ) -> Result<[f64; 2], FilterError> {
        let refs = WholeBodyReference {
            waist: waist_reference_yawed(
                cx,
                cy,
                run.input.waist_yaw.get(k).unwrap_or(&[0.0; 3]),
                &self.waist_offset,
            ),
            left_sole: run.input.left_sole[k],
            right_sole: run.input.right_sole[k],
        };
        let state =
            whole_body_state(run.model, run.whole_body, run.wd, &refs).map_err(|error| {
                FilterError::AtSample {
                    pass,
                    sample: k,
                    time: run.input.t0 + k as f64 * self.gains.config().dt,
                    error,
                }
            })?;
        Ok([state.zmp.point.x, state.zmp.point.y])
    }

    /// Evaluates the waist in `out.cart_*` over all samples as pass `pass`: records its
    /// multibody ZMP and returns its statistics.
    pub(super) fn evaluate(
        &self,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        (pass, dense): (usize, usize),
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<PassStats, FilterError> {
        run.wd.reset_seeds(run.whole_body);
        let mut ev = Evaluations::default();
        for k in 0..out.len {
            self.pass_zmp(run, out, (pass, k), (false, dense), &mut ev, on_state)?;
        }
        Ok(ev.stats())
    }
}

/// Cubic Hermite interpolation between evaluated samples, fed in order: the slope at an
/// evaluated sample is the difference quotient of its two evaluated neighbours (one-sided at
/// the first and the last), so the interval before an evaluated sample is filled when the one
/// after it arrives.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct GapFill {
    /// The older of the last two evaluated samples: index, value, slope there.
    older: Option<(usize, [f64; 2], [f64; 2])>,
    /// The newer one: index, value.
    newer: Option<(usize, [f64; 2])>,
}

impl GapFill {
    /// Sample `i` evaluated, with value `v`: fills the interval between the two evaluated
    /// samples before it through `fill(j, value)` and returns the samples now final (all
    /// those up to the newer of the two, itself included), if that moved.
    fn push(
        &mut self,
        i: usize,
        v: [f64; 2],
        fill: &mut impl FnMut(usize, [f64; 2]),
    ) -> Option<usize> {
        let done = match (self.older, self.newer) {
            (_, None) => None,
            (None, Some((b, vb))) => {
                self.older = Some((b, vb, slope(b, vb, i, v)));
                None
            }
            (Some((a, va, sa)), Some((b, vb))) => {
                let sb = slope(a, va, i, v);
                hermite((a, va, sa), (b, vb, sb), fill);
                self.older = Some((b, vb, sb));
                Some(b + 1)
            }
        };
        self.newer = Some((i, v));
        done
    }

    /// The last pushed sample is the last one: fills the interval before it.
    fn finish(&mut self, fill: &mut impl FnMut(usize, [f64; 2])) {
        if let (Some((a, va, sa)), Some((b, vb))) = (self.older, self.newer) {
            hermite((a, va, sa), (b, vb, slope(a, va, b, vb)), fill);
        }
        *self = GapFill::default();
    }
}

/// The difference quotient between samples `a` and `b`.
fn slope(a: usize, va: [f64; 2], b: usize, vb: [f64; 2]) -> [f64; 2] {
    let h = (b - a) as f64;
    [(vb[0] - va[0]) / h, (vb[1] - va[1]) / h]
}

/// The cubic Hermite interpolant of (index, value, slope) at `a` and `b > a`, at the
/// samples between.
fn hermite(
    (a, va, sa): (usize, [f64; 2], [f64; 2]),
    (b, vb, sb): (usize, [f64; 2], [f64; 2]),
    fill: &mut impl FnMut(usize, [f64; 2]),
) {
    let h = (b - a) as f64;
    for j in a + 1..b {
        let t = (j - a) as f64 / h;
        let (t2, t3) = (t * t, t * t * t);
        let (h00, h10, h01, h11) = (
            2.0 * t3 - 3.0 * t2 + 1.0,
            t3 - 2.0 * t2 + t,
            -2.0 * t3 + 3.0 * t2,
            t3 - t2,
        );
        let at =
            |axis: usize| h00 * va[axis] + h10 * h * sa[axis] + h01 * vb[axis] + h11 * h * sb[axis];
        fill(j, [at(0), at(1)]);
    }
}

/// A pass's multibody evaluations, thinned or not ([`DynamicsFilter::pass_zmp`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct Evaluations {
    /// Multibody minus response-model ZMP at the last evaluation.
    held: [f64; 2],
    gap: GapFill,
    acc: ErrorAccumulator,
    /// Largest error over the join window (the first `dense` samples of a continued run).
    join_max: Option<f64>,
    /// Largest error outside it.
    outside_max: f64,
    /// Samples evaluated on the multibody model.
    evaluated: usize,
    /// Samples whose multibody ZMP is final in the output.
    pub(super) done: usize,
}

impl Evaluations {
    /// The pass's statistics, over its evaluated samples.
    pub(super) fn stats(&self) -> PassStats {
        PassStats {
            join_max_error: self.join_max.unwrap_or(f64::NAN),
            outside_max_error: self.outside_max,
            ..self.acc.stats(self.evaluated)
        }
    }
}

/// Running largest and squared-sum ZMP error of a pass.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct ErrorAccumulator {
    sum_sq: f64,
    max: f64,
}

impl ErrorAccumulator {
    /// Adds a sample's error; returns its size.
    #[inline]
    fn add(&mut self, ex: f64, ey: f64) -> f64 {
        let e2 = ex * ex + ey * ey;
        self.sum_sq += e2;
        let e = e2.sqrt();
        self.max = self.max.max(e);
        e
    }

    fn stats(&self, n: usize) -> PassStats {
        PassStats {
            max_error: self.max,
            rms_error: (self.sum_sq / n.max(1) as f64).sqrt(),
            join_max_error: f64::NAN,
            outside_max_error: self.max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::GapFill;

    /// The interpolation between evaluated samples keeps them, reproduces a straight line
    /// everywhere and a parabola between interior evaluations (central-difference slopes are
    /// exact for parabolas on a uniform grid), to round-off; the last interval, shorter when
    /// the length is not a multiple of the stride, is included. Fed in order, it declares
    /// samples final only once they are.
    #[test]
    fn interpolation_is_exact_for_lines_and_interior_parabolas() {
        for (n, stride) in [(10, 3), (11, 3), (12, 5), (2, 4), (7, 2)] {
            let line = |k: usize| [0.3 + 0.01 * k as f64, -0.2 - 0.003 * k as f64];
            let parabola = |k: usize| [1e-3 * (k * k) as f64, 0.5 - 2e-4 * (k * k) as f64];
            for (f, interior) in [
                (&line as &dyn Fn(usize) -> [f64; 2], false),
                (&parabola, true),
            ] {
                let mut zmp = vec![[f64::NAN; 2]; n];
                let mut gap = GapFill::default();
                let mut done = 0;
                for k in (0..n).filter(|k| k % stride == 0 || k + 1 == n) {
                    zmp[k] = f(k);
                    let mut fill = |j: usize, v: [f64; 2]| zmp[j] = v;
                    if let Some(d) = gap.push(k, f(k), &mut fill) {
                        // Final up to the evaluated sample before this one.
                        assert!(d > done && d <= k);
                        assert!(zmp[..d].iter().flatten().all(|x| x.is_finite()));
                        done = d;
                    }
                }
                gap.finish(&mut |j, v| zmp[j] = v);
                let interior_end = ((n - 1) / stride) * stride;
                for (k, z) in zmp.iter().enumerate() {
                    let exact = !interior || (k >= stride && k + stride <= interior_end);
                    if exact || k % stride == 0 || k + 1 == n {
                        let e = f(k);
                        assert!(
                            (z[0] - e[0]).abs() < 1e-12 && (z[1] - e[1]).abs() < 1e-12,
                            "n {n}, stride {stride}, sample {k}: {z:?} vs {e:?}"
                        );
                    } else {
                        assert!(z.iter().all(|x| x.is_finite()));
                    }
                }
            }
        }
    }
}
