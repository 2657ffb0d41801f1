//! Stage 2: the dynamics filter (paper section 4, Fig. 4).
//!
//! Kajita's ZMP preview control ([`crate::preview`]) with the multibody robot in the loop.
//! The cart-table state of each horizontal axis is the CoM-equivalent position of the waist:
//! `waist = c + offset`, with `offset` the waist's horizontal offset from the CoM in the nominal
//! posture, at the nominal waist height. Every sample's whole-body state comes from
//! [`crate::multibody::whole_body_state`] (legs by IK, velocities and accelerations exact), and
//! its multibody ZMP is compared with the reference.
//!
//! - **Pass 0** (reported, not a filter pass): the waist on the LIPM CoM of stage 1.
//! - **Pass 1** (paper eq. 13): per sample `k`,
//!   `u(k) = -G_i sum_{j<=k} e(j) - G_x x(k) - sum_j G_p(j) p_ref(k+j)` with
//!   `e(j) = p_mb(j) - p_ref(j)`, the *multibody* ZMP error at the current sample (Kajita's
//!   sign: output minus reference; the paper writes the opposite sign with its own gain
//!   signs).
//! - **Pass p >= 2** (paper eq. 14): the previous pass left the error
//!   `p_ref - p_mb,p-1`. A preview servo of the cart-table model tracks that ZMP shift and gives
//!   a waist correction `Δx(k)` (position, velocity, acceleration), added to the previous
//!   pass's waist; the whole pattern is then evaluated again. This is Kajita's dynamics filter
//!   iterated; it converges while the cart-table model predicts the direction and size of the
//!   multibody ZMP's response to a waist shift.
//!
//! The passes stop at the first whose largest error is below [`FilterConfig::tolerance`],
//! after [`FilterConfig::max_passes`], or when two passes in a row were not better than the
//! best. Every pass's largest and RMS error are kept, and the pattern is the **best** exact
//! pass (one that meets the tolerance before one that does not, then the smallest largest
//! error; [`FilterOutput::returned`]; pass 0 among them for a walk from rest, and for a
//! continued run only the passes that continue every correction of the old pattern, which
//! the join's continuity needs, from [`crate::regen::CONTINUED_PASSES`] on with the join
//! fix), never a worse one: when the last pass is not the best, the best pass's waist is evaluated once more for
//! the whole-body states. A correction pass whose sample fails (an unreachable leg pose, no
//! ZMP) ends the passes with infinite errors and the best earlier pass is returned.
//!
//! A run starts from a [`FilterStart`]: at rest for a new walk, or (regeneration, paper 5.2)
//! from the states every pass of an earlier pattern had at the connection sample, which
//! [`FilterOutput`] records for each sample (pass 1 and every correction pass, with the
//! correction passes' response gains).
//!
//! The filter is split as the multibody algorithms are: a [`DynamicsFilter`] (gains, response
//! model, join fix; immutable and `Sync` after [`DynamicsFilter::new`]) and a
//! [`FilterWorkspace`] (every buffer a run writes, sized once by
//! [`DynamicsFilter::new_workspace`]); one filter serves any number of workspaces.
//! This file holds the driver ([`DynamicsFilter::run_into`]); pass 1, the correction passes,
//! the thinned evaluations, the response model and the streamed run have their own files,
//! and the start from an old pattern and the join fix live in [`crate::regen::join`].

use crate::math::{Iso3, Vec3};
use crate::multibody::{BodyReference, Model, StateError, WholeBody, WholeBodyData};
use crate::preview::{
    CartState, PreviewConfig, PreviewError, PreviewGains, PreviewState, PreviewSum,
};
use crate::regen::join::{dense_after_join, join_window, JoinFix, JoinScratch, JOIN_WINDOW_MAX};
use crate::SizeError;
use nalgebra::{Quaternion, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

mod config;
mod correction;
mod output;
mod pass1;
mod passes;
mod response;
mod stream;
mod thinning;

pub use crate::regen::join::{CorrectionStart, FilterStart};
pub use config::FilterConfig;
pub use output::FilterOutput;
pub use passes::{PassStats, JOIN_BOUND, JOIN_WINDOW};
pub use response::ResponseModel;

use pass1::{lipm_cart, Pass1};
use passes::Best;
use thinning::Evaluations;

/// The filter failed.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[non_exhaustive]
pub enum FilterError {
    /// Invalid preview parameters.
    #[error(transparent)]
    Preview(#[from] PreviewError),
    /// A buffer of the wrong length.
    #[error(transparent)]
    Size(#[from] SizeError),
    /// A sample's whole-body state failed (an unreachable leg pose, no ZMP).
    #[error("pass {pass}, sample {sample} (t = {time:.3} s): {error}")]
    AtSample {
        /// The pass (0 is the unfiltered pattern).
        pass: usize,
        /// The sample.
        sample: usize,
        /// Its time (s).
        time: f64,
        /// What went wrong.
        error: StateError,
    },
    /// The filter missed its tolerance and the caller asked for strict convergence.
    #[error("the filter did not converge: {passes} passes left a ZMP error of {max_error} m, tolerance {tolerance} m")]
    NotConverged {
        /// Filter passes run.
        passes: usize,
        /// Largest ZMP error of the returned pass (m).
        max_error: f64,
        /// The tolerance (m).
        tolerance: f64,
    },
    /// A filter parameter out of range.
    #[error("{name} = {value} is invalid: {expected}")]
    Parameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What was expected.
        expected: &'static str,
    },
}

/// The per-sample references the filter reads (from stage 1).
#[derive(Debug, Clone, Copy)]
pub struct FilterInput<'a> {
    /// Time of sample 0 (s).
    pub t0: f64,
    /// ZMP reference `x, y` (m).
    pub zmp_reference: &'a [[f64; 2]],
    /// The LIPM CoM position (world, m): the waist of pass 0.
    pub com: &'a [Vec3],
    /// Its velocity.
    pub com_velocity: &'a [Vec3],
    /// Its acceleration.
    pub com_acceleration: &'a [Vec3],
    /// Waist (and trunk) yaw about world z `[yaw, yaw', yaw'']` (rad, rad/s, rad/s^2) of
    /// every sample; the waist offset from the CoM turns with it. Empty: yaw 0.
    pub waist_yaw: &'a [[f64; 3]],
    /// Left sole references.
    pub left_sole: &'a [BodyReference],
    /// Right sole references.
    pub right_sole: &'a [BodyReference],
}

/// What the per-sample steps of a run read besides the filter, and the whole-body scratch
/// they evaluate with: the robot's model, its whole-body map, the data, the run's input.
struct Run<'a, 'i> {
    model: &'a Model,
    whole_body: &'a WholeBody,
    wd: &'a mut WholeBodyData,
    input: &'a FilterInput<'i>,
}

/// The dynamics filter of one robot and configuration: the preview gains of pass 1 and of
/// the correction passes, the robot's response model and the join fix, computed once in
/// [`DynamicsFilter::new`] and never changed. `Sync`: one filter serves a
/// [`FilterWorkspace`] per thread.
#[derive(Debug, Clone)]
pub struct DynamicsFilter {
    config: FilterConfig,
    gains: PreviewGains,
    /// The multibody ZMP's response to a waist motion, per axis (see [`ResponseModel`]).
    response: ResponseModel,
    /// Preview gains of the correction passes, per axis: the cart-table of the response
    /// model's height.
    correction_gains: [PreviewGains; 2],
    /// The least-squares fix of a correction's first samples after a join, per axis.
    join_fix: [JoinFix; 2],
    /// Waist position minus CoM position in the nominal posture (world axes), and the nominal
    /// waist height in `z`.
    waist_offset: Vec3,
    /// Samples between the thinned passes' multibody evaluations
    /// ([`FilterConfig::intermediate_spacing`]).
    stride: usize,
    capacity: usize,
}

/// Every buffer a [`DynamicsFilter`] run writes besides its [`FilterOutput`], sized once by
/// [`DynamicsFilter::new_workspace`] and never resized.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterWorkspace {
    /// Per-sample scratch of the passes ([`DynamicsFilter::run_into`], the streamed run).
    scratch: Scratch,
    /// The state of a streamed run ([`DynamicsFilter::stream_start`]).
    stream: stream::Stream,
    /// The join fix's right-hand side and jerks, per axis.
    join: [JoinScratch; 2],
    capacity: usize,
}

impl FilterWorkspace {
    /// Samples the workspace holds at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }
}

/// Scratch of the passes, sized once.
#[derive(Debug, Clone, PartialEq)]
struct Scratch {
    /// Reference (pass 1) or ZMP shift (later passes), x axis.
    reference_x: Vec<f64>,
    /// Same, y axis.
    reference_y: Vec<f64>,
    /// Preview feed-forward, x axis (pass 1).
    feedforward_x: Vec<f64>,
    /// Preview feed-forward, y axis.
    feedforward_y: Vec<f64>,
    /// Cart-table ZMP change of the last waist update, x axis (for the gain estimate).
    dzmp_cart_x: Vec<f64>,
    /// Same, y axis.
    dzmp_cart_y: Vec<f64>,
    /// Cart-table correction of a pass >= 2, x axis.
    correction_x: Vec<CartState>,
    /// Same, y axis.
    correction_y: Vec<CartState>,
    /// Waist cart states of the best exact pass so far, x axis (the one returned).
    best_x: Vec<Vector3<f64>>,
    /// Same, y axis.
    best_y: Vec<Vector3<f64>>,
}

fn waist_reference(cart_x: &Vector3<f64>, cart_y: &Vector3<f64>, offset: &Vec3) -> BodyReference {
    waist_reference_yawed(cart_x, cart_y, &[0.0; 3], offset)
}

/// The waist over the cart states turned by `yaw = [yaw, yaw', yaw'']` about world z: the
/// horizontal offset `o` from the CoM turns with it (`R(yaw) o`, velocity `yaw' J R o`,
/// acceleration `yaw'' J R o - yaw'^2 R o`, `J` the quarter turn). Yaw 0 (all three) is the
/// unturned waist exactly.
fn waist_reference_yawed(
    cart_x: &Vector3<f64>,
    cart_y: &Vector3<f64>,
    yaw: &[f64; 3],
    offset: &Vec3,
) -> BodyReference {
    if *yaw == [0.0; 3] {
        return waist_reference_straight(cart_x, cart_y, offset);
    }
    // One `sin_cos`, of the half angle, gives the quaternion and the rotation of the offset.
    let (sh, ch) = (0.5 * yaw[0]).sin_cos();
    let (s, c) = (2.0 * sh * ch, 1.0 - 2.0 * sh * sh);
    let o = [c * offset.x - s * offset.y, s * offset.x + c * offset.y];
    let jo = [-o[1], o[0]];
    let (w, dw) = (yaw[1], yaw[2]);
    BodyReference {
        pose: Iso3::from_parts(
            Translation3::new(cart_x[0] + o[0], cart_y[0] + o[1], offset.z),
            UnitQuaternion::new_unchecked(Quaternion::new(ch, 0.0, 0.0, sh)),
        ),
        linear_velocity: Vec3::new(cart_x[1] + w * jo[0], cart_y[1] + w * jo[1], 0.0),
        angular_velocity: Vec3::new(0.0, 0.0, w),
        linear_acceleration: Vec3::new(
            cart_x[2] + dw * jo[0] - w * w * o[0],
            cart_y[2] + dw * jo[1] - w * w * o[1],
            0.0,
        ),
        angular_acceleration: Vec3::new(0.0, 0.0, dw),
    }
}

fn waist_reference_straight(
    cart_x: &Vector3<f64>,
    cart_y: &Vector3<f64>,
    offset: &Vec3,
) -> BodyReference {
    BodyReference {
        pose: Iso3::from_parts(
            Translation3::new(cart_x[0] + offset.x, cart_y[0] + offset.y, offset.z),
            UnitQuaternion::identity(),
        ),
        linear_velocity: Vec3::new(cart_x[1], cart_y[1], 0.0),
        angular_velocity: Vec3::zeros(),
        linear_acceleration: Vec3::new(cart_x[2], cart_y[2], 0.0),
        angular_acceleration: Vec3::zeros(),
    }
}

impl DynamicsFilter {
    /// A filter for sampling period `dt` (s) and LIPM height `com_height` (m), for patterns of
    /// up to `capacity` samples, with the robot's `response` model
    /// ([`ResponseModel::measure`], or [`ResponseModel::point_mass`] for the plain
    /// cart-table). `waist_offset` is the waist's position relative to the CoM in the nominal
    /// posture, horizontal part, with the nominal waist height above the ground as its `z`.
    /// Computes every gain and matrix the filter uses; allocates.
    pub fn new(
        config: FilterConfig,
        dt: f64,
        com_height: f64,
        waist_offset: Vec3,
        capacity: usize,
        response: ResponseModel,
    ) -> Result<Self, FilterError> {
        let stride = config.validate(dt)?;
        if !waist_offset.iter().all(|x| x.is_finite()) {
            return Err(FilterError::Parameter {
                name: "waist_offset",
                value: f64::NAN,
                expected: "finite",
            });
        }
        response.validate()?;
        let preview = config.preview(dt, com_height);
        let gains = PreviewGains::new(&preview)?;
        let axis_gains = |axis: usize| {
            PreviewGains::new(&PreviewConfig {
                com_height: response.height[axis],
                r: config.correction_r,
                ..preview
            })
        };
        let correction_gains = [axis_gains(0)?, axis_gains(1)?];
        let fix = |g: &PreviewGains| JoinFix::new(g.model(), join_window(g));
        let join_fix = [fix(&correction_gains[0]), fix(&correction_gains[1])];
        Ok(DynamicsFilter {
            config,
            gains,
            response,
            correction_gains,
            join_fix,
            waist_offset,
            stride,
            capacity,
        })
    }

    /// A workspace sized for this filter (allocates).
    #[must_use]
    pub fn new_workspace(&self) -> FilterWorkspace {
        let capacity = self.capacity;
        let scratch = Scratch {
            reference_x: crate::math::written(capacity, 0.0),
            reference_y: crate::math::written(capacity, 0.0),
            feedforward_x: crate::math::written(capacity, 0.0),
            feedforward_y: crate::math::written(capacity, 0.0),
            dzmp_cart_x: crate::math::written(capacity, 0.0),
            dzmp_cart_y: crate::math::written(capacity, 0.0),
            correction_x: vec![CartState::default(); capacity],
            correction_y: vec![CartState::default(); capacity],
            best_x: vec![Vector3::zeros(); capacity],
            best_y: vec![Vector3::zeros(); capacity],
        };
        FilterWorkspace {
            scratch,
            stream: stream::Stream::new(capacity, self.config.max_passes, JOIN_WINDOW_MAX),
            join: [
                self.join_fix[0].new_scratch(),
                self.join_fix[1].new_scratch(),
            ],
            capacity,
        }
    }

    /// The filter's parameters.
    pub fn config(&self) -> &FilterConfig {
        &self.config
    }

    /// The response model the correction passes use.
    pub fn response(&self) -> &ResponseModel {
        &self.response
    }

    /// The preview gains.
    pub fn gains(&self) -> &PreviewGains {
        &self.gains
    }

    /// The waist offset from the CoM (with the waist height as `z`).
    pub fn waist_offset(&self) -> &Vec3 {
        &self.waist_offset
    }

    /// Samples the filter's buffers hold at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Samples between the multibody evaluations of a thinned pass
    /// ([`FilterConfig::intermediate_spacing`]); 1 without a spacing.
    pub fn intermediate_stride(&self) -> usize {
        self.stride
    }

    /// The pass-1 start of a pattern that begins at rest with its CoM at `com` (m).
    pub fn start_at_rest(&self, com: &Vec3) -> FilterStart<'static> {
        FilterStart {
            x: PreviewState::at_rest(&self.gains, com.x, self.config.preview_sum),
            y: PreviewState::at_rest(&self.gains, com.y, self.config.preview_sum),
            from_rest: true,
            corrections: &[],
        }
    }

    /// Runs the filter over `input` from `start`, filling `out`, with the buffers of `ws`.
    /// `on_state(k, wd)` is called after every sample of every pass that can be the returned
    /// one (pass 0 included; not the thinned passes of [`FilterConfig::intermediate_spacing`],
    /// which never are), in order, with the sample's whole-body state in `wd`; the last call
    /// for each `k` is the final pattern's, so a caller that records `q`, `v`, `a`, CoM,
    /// frames and torques there needs no further evaluation. Allocates nothing.
    ///
    /// # Errors
    /// [`FilterError::Size`] when `input`, `ws` or `out` do not fit the filter's capacity or
    /// each other; a sample's failure ([`FilterError::AtSample`]).
    #[allow(clippy::too_many_arguments)]
    pub fn run_into(
        &self,
        ws: &mut FilterWorkspace,
        model: &Model,
        whole_body: &WholeBody,
        wd: &mut WholeBodyData,
        input: &FilterInput<'_>,
        start: FilterStart<'_>,
        out: &mut FilterOutput,
        mut on_state: impl FnMut(usize, &WholeBodyData),
    ) -> Result<(), FilterError> {
        ws.stream.active = false;
        let n = self.check_input(ws, input, out)?;
        let run = &mut Run {
            model,
            whole_body,
            wd,
            input,
        };
        out.len = n;
        out.passes.clear();
        out.correction_gains.clear();
        // A continued start must keep the corrections it continues, and with the join fix
        // runs at least CONTINUED_PASSES (module docs).
        let min_passes = start.min_passes(self.config.max_passes, self.config.join_fix);
        out.converged = false;

        let dense = dense_after_join(&start, self.gains.config().dt, n);
        // Pass 0: the waist on the LIPM CoM.
        for k in 0..n {
            [out.cart_x[k], out.cart_y[k]] = lipm_cart(input, k);
        }
        let stats = if self.config.evaluate_unfiltered || self.config.max_passes == 0 {
            self.evaluate(run, out, (0, dense), &mut on_state)?
        } else {
            out.zmp_passes[..n].fill([f64::NAN; 2]);
            PassStats::all(f64::NAN)
        };
        out.passes.push(stats);
        out.returned = 0;
        if self.config.max_passes == 0 {
            // Stage 1 only: the pattern is pass 0. No pass-1 controller states exist.
            out.start_x[..n].fill(PreviewState::default());
            out.start_y[..n].fill(PreviewState::default());
            out.converged = stats.meets(self.config.tolerance);
            return Ok(());
        }
        // The best exact pass so far: pass 0 of a walk from rest is one (the pattern may be
        // returned unfiltered), a continued run's must keep the corrections it continues.
        let mut best = Best::default();
        if start.from_rest {
            best.offer(0, stats, self.config.tolerance, out, &mut ws.scratch);
        }

        // Pass 1 (eq. 13): the multibody ZMP error of the current sample in the integral.
        let result = self.pass1(ws, run, out, &start, &mut on_state);
        let stats = self.pass_result(result, best.pass.is_some())?;
        out.passes.push(stats);
        if !stats.max_error.is_finite() {
            let base = out.capacity();
            out.zmp_passes[base..base + n].fill([f64::NAN; 2]);
        }
        let exact = self.stride == 1 || self.config.max_passes == 1;
        if exact && min_passes <= 1 {
            best.offer(1, stats, self.config.tolerance, out, &mut ws.scratch);
        }

        // Passes >= 2 (eq. 14): a cart-table correction of the previous pass's error. With a
        // spacing, every pass but the last is thinned and none ends the passes early.
        let mut pass = 2;
        while pass <= self.config.max_passes && stats.max_error.is_finite() {
            if best.met(self.config.tolerance) || best.stalled() {
                break;
            }
            let result = self.correction_pass(ws, run, out, &start, pass, &mut on_state);
            let stats = self.pass_result(result, best.pass.is_some())?;
            out.passes.push(stats);
            if !stats.max_error.is_finite() {
                let base = pass * out.capacity();
                out.zmp_passes[base..base + n].fill([f64::NAN; 2]);
            }
            if pass >= min_passes && !self.thinned(pass) {
                best.offer(pass, stats, self.config.tolerance, out, &mut ws.scratch);
            }
            if !stats.max_error.is_finite() {
                break;
            }
            pass += 1;
        }
        let last = out.passes.len() - 1;
        let Some(returned) = best.pass else {
            // No exact pass at or beyond min_passes (cannot happen: the last pass is exact).
            out.returned = last;
            return Ok(());
        };
        out.returned = returned;
        out.converged = best.met(self.config.tolerance);
        if returned != last || !out.passes[last].max_error.is_finite() {
            // The last pass is worse than the best: the pattern is the best pass's waist,
            // evaluated once more so that `on_state` records its whole-body states.
            out.cart_x[..n].copy_from_slice(&ws.scratch.best_x[..n]);
            out.cart_y[..n].copy_from_slice(&ws.scratch.best_y[..n]);
            self.evaluate(run, out, (returned, dense), &mut on_state)?;
            if returned == 0 {
                // Returned unfiltered: a regeneration's pass 1 continues the LIPM waist.
                for k in 0..n {
                    out.start_x[k] = PreviewState::new(out.cart_x[k], 0.0);
                    out.start_y[k] = PreviewState::new(out.cart_y[k], 0.0);
                }
            }
        }
        Ok(())
    }

    /// A pass's statistics from its run: a failed sample (an unreachable leg pose, no ZMP) is
    /// the error, unless an earlier pass can be returned; then the pass's errors are infinite.
    fn pass_result(
        &self,
        result: Result<PassStats, FilterError>,
        fallback: bool,
    ) -> Result<PassStats, FilterError> {
        match result {
            Err(FilterError::AtSample { .. }) if fallback => Ok(PassStats::all(f64::INFINITY)),
            other => other,
        }
    }

    /// Whether pass `pass` is thinned ([`FilterConfig::intermediate_spacing`]): every pass
    /// but the last, with a spacing.
    fn thinned(&self, pass: usize) -> bool {
        self.stride > 1 && pass < self.config.max_passes
    }

    /// The number of samples of `input`, checked against the buffers and the other inputs.
    fn check_input(
        &self,
        ws: &FilterWorkspace,
        input: &FilterInput<'_>,
        out: &FilterOutput,
    ) -> Result<usize, FilterError> {
        let n = input.zmp_reference.len();
        let capacity = self.capacity.min(out.capacity()).min(ws.capacity);
        if n == 0 || n > capacity {
            return Err(SizeError {
                name: "pattern samples (at most the filter's capacity)",
                expected: capacity,
                got: n,
            }
            .into());
        }
        for (name, len) in [
            ("com", input.com.len()),
            ("com_velocity", input.com_velocity.len()),
            ("com_acceleration", input.com_acceleration.len()),
            ("left_sole", input.left_sole.len()),
            ("right_sole", input.right_sole.len()),
        ] {
            SizeError::check(name, n, len)?;
        }
        // The output's pass buffers are sized for at least the filter's passes.
        if out.max_passes() < self.config.max_passes {
            return Err(SizeError {
                name: "filter output passes (FilterOutput::new's max_passes)",
                expected: self.config.max_passes,
                got: out.max_passes(),
            }
            .into());
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::DynamicsFilter;

    /// The Model/Data split holds: one filter may serve several threads' workspaces.
    #[test]
    fn the_filter_is_sync() {
        fn sync<T: Sync + Send>() {}
        sync::<DynamicsFilter>();
    }
}
