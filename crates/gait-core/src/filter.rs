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
//! The passes stop at the first whose largest error is below [`FilterConfig::tolerance`] or
//! after [`FilterConfig::max_passes`]. Every pass's largest and RMS error are kept.
//!
//! A run starts from a [`FilterStart`]: at rest for a new walk, or (regeneration, paper 5.2)
//! from the states every pass of an earlier pattern had at the connection sample, which
//! [`FilterOutput`] records for each sample (pass 1 and every correction pass, with the
//! correction passes' response gains).

use crate::math::{Iso3, Vec3};
use crate::multibody::{
    whole_body_state, BodyReference, Model, StateError, WholeBody, WholeBodyData,
    WholeBodyReference,
};
use crate::preview::{
    preview_feedforward_into, preview_track_into, CartState, PreviewConfig, PreviewError,
    PreviewGains, PreviewState, PreviewSum,
};
use crate::SizeError;
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

mod stream;

/// Parameters of the dynamics filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterConfig {
    /// Weight of the squared ZMP error (Kajita 2003). Default 1.
    pub qe: f64,
    /// Weight of the squared state increments, times the identity. Default 0.
    pub qx: f64,
    /// Weight of the squared jerk increment. Default 1e-6.
    pub r: f64,
    /// Preview horizon (s). Default 1.6.
    pub horizon: f64,
    /// Largest multibody ZMP error (m) at which the passes stop. Default 1e-3.
    pub tolerance: f64,
    /// Most filter passes (pass 0, the unfiltered pattern, not counted). Default 5; 0 stops
    /// after pass 0 (stage 1 only: the waist on the LIPM CoM, for comparison).
    pub max_passes: usize,
    /// How the preview sum is evaluated. Default [`PreviewSum::WindowedRecursive`] (Kajita's
    /// window of `horizon`, at a cost independent of the horizon).
    pub preview_sum: PreviewSum,
    /// Whether correction passes of a regenerated pattern get the least-squares fix of their
    /// first samples after the join (`JoinFix`). Default true. Without it a regeneration with
    /// the old command reproduces the old pattern to round-off; with it, the join's ZMP
    /// transient is about four times smaller.
    pub join_fix: bool,
    /// Whether pass 0 (the unfiltered pattern: the waist on the LIPM CoM) is evaluated on the
    /// multibody model. Default true: its error is reported (`passes[0]`) and its ZMP gives
    /// pass 2 its measured response gain. False saves one whole-body evaluation per sample
    /// (a third of the time with two passes, for a real-time controller): `passes[0]` and the
    /// pass-0 ZMP are then NaN (not computed) and pass 2 divides by the calibrated gain of
    /// [`DynamicsFilter::calibrate`] instead of the measured one.
    pub evaluate_unfiltered: bool,
    /// Spacing (s) of the multibody evaluations of every pass but the last
    /// (`max_passes`). Default 0: every sample, as the paper. A spacing of `m` samples
    /// (`floor(intermediate_spacing / dt)`, at least 1) evaluates those passes on the
    /// multibody model at every `m`-th sample and the last (and at every sample over the
    /// first 0.4 s after a regeneration's join). In between, a pass's multibody ZMP is taken
    /// as the [`ResponseModel`]'s ZMP of its waist plus the discrepancy at its last
    /// evaluation (for pass 1's error integral, eq. 13), and the discrepancy is interpolated
    /// (cubic Hermite) for the ZMP that the next pass corrects. Holding pass 1's error itself
    /// instead puts a ripple of period `m` into its waist (the integral gain acts at once on
    /// the jerk). Measured on the regular walk, two passes without pass 0: 30 ms moves the
    /// final error 2.64 -> 2.70 mm (gaitbot), 1.87 -> 1.90 mm (TALOS), 40 ms to 2.83 mm; at
    /// 1 ms sampling 10 ms / 30 ms move it by 0.006 / 0.15 mm; and pass 1 costs a third
    /// (30 ms at 10 ms sampling). The last pass is evaluated at every sample, so the error
    /// reported for the pattern is exact; the thinned passes' statistics are over their
    /// evaluated samples and none of them ends the passes early: with a spacing the filter
    /// always runs `max_passes` (which must be at least 2). At most 0.1 s.
    pub intermediate_spacing: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        FilterConfig {
            qe: 1.0,
            qx: 0.0,
            r: 1e-6,
            horizon: 1.6,
            tolerance: 1e-3,
            max_passes: 5,
            preview_sum: PreviewSum::WindowedRecursive,
            join_fix: true,
            evaluate_unfiltered: true,
            intermediate_spacing: 0.0,
        }
    }
}

/// The largest and RMS multibody ZMP error of one pass (m), over both horizontal axes
/// (the error of a sample is the distance between the multibody ZMP and the reference). Both
/// NaN for pass 0 when it is not evaluated ([`FilterConfig::evaluate_unfiltered`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PassStats {
    /// Largest error (m).
    pub max_error: f64,
    /// Root mean square of the error (m).
    pub rms_error: f64,
}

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
        /// Largest ZMP error of the last pass (m).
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
    /// Left sole references.
    pub left_sole: &'a [BodyReference],
    /// Right sole references.
    pub right_sole: &'a [BodyReference],
}

/// The start of one correction pass (paper eq. 14) continued from an earlier pattern: the
/// pass's controller states at the first sample and its response gains.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CorrectionStart {
    /// Controller state of the x-axis correction (cart state and error integral).
    pub x: PreviewState,
    /// Same, y axis.
    pub y: PreviewState,
    /// The response gains `[x, y]` the pass divided its targets by (see [`FilterOutput`]).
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

/// What the per-sample steps of a run read besides the filter, and the whole-body scratch
/// they evaluate with: the robot's model, its whole-body map, the data, the run's input.
struct Run<'a, 'i> {
    model: &'a Model,
    whole_body: &'a WholeBody,
    wd: &'a mut WholeBodyData,
    input: &'a FilterInput<'i>,
}

/// The filter's output buffers, sized once for `capacity` samples.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterOutput {
    /// Waist cart state per sample, x axis `[c, c', c'']` (the CoM-equivalent position).
    pub cart_x: Vec<Vector3<f64>>,
    /// Same, y axis.
    pub cart_y: Vec<Vector3<f64>>,
    /// Pass-1 controller state per sample (for regeneration), x axis.
    pub start_x: Vec<PreviewState>,
    /// Same, y axis.
    pub start_y: Vec<PreviewState>,
    /// Controller state of correction pass `p >= 2` at sample `k` (for regeneration), x axis,
    /// at `[(p - 2) * capacity + k]`.
    pub corrections_x: Vec<PreviewState>,
    /// Same, y axis.
    pub corrections_y: Vec<PreviewState>,
    /// Response gains `[x, y]` of every correction pass run (pass 2 first): the multibody
    /// ZMP's response to a waist update relative to the cart-table model's.
    pub correction_gains: Vec<[f64; 2]>,
    /// Multibody ZMP of every pass, `[pass * capacity + k]`.
    pub zmp_passes: Vec<[f64; 2]>,
    /// Statistics of every pass run (pass 0 first).
    pub passes: Vec<PassStats>,
    /// Whether the last pass met the tolerance.
    pub converged: bool,
    /// Samples filled.
    pub len: usize,
    capacity: usize,
}

impl FilterOutput {
    /// Buffers for patterns of up to `capacity` samples and `max_passes` passes.
    pub fn new(capacity: usize, max_passes: usize) -> Self {
        FilterOutput {
            cart_x: vec![Vector3::zeros(); capacity],
            cart_y: vec![Vector3::zeros(); capacity],
            start_x: vec![PreviewState::default(); capacity],
            start_y: vec![PreviewState::default(); capacity],
            corrections_x: vec![PreviewState::default(); capacity * max_passes.saturating_sub(1)],
            corrections_y: vec![PreviewState::default(); capacity * max_passes.saturating_sub(1)],
            correction_gains: Vec::with_capacity(max_passes),
            zmp_passes: vec![[0.0; 2]; capacity * (max_passes + 1)],
            passes: Vec::with_capacity(max_passes + 1),
            converged: false,
            len: 0,
            capacity,
        }
    }

    /// Samples the buffers hold at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The multibody ZMP of pass `pass` (`len` samples).
    pub fn zmp_of_pass(&self, pass: usize) -> &[[f64; 2]] {
        let start = pass * self.capacity;
        &self.zmp_passes[start..start + self.len]
    }

    /// The multibody ZMP of the last pass.
    pub fn zmp_final(&self) -> &[[f64; 2]] {
        self.zmp_of_pass(self.passes.len().saturating_sub(1))
    }

    /// The controller states `(x, y)` of correction pass `pass >= 2` (`len` samples).
    pub fn corrections_of_pass(&self, pass: usize) -> (&[PreviewState], &[PreviewState]) {
        let start = pass.saturating_sub(2) * self.capacity;
        (
            &self.corrections_x[start..start + self.len],
            &self.corrections_y[start..start + self.len],
        )
    }
}

/// Scratch of the filter, sized once.
#[derive(Debug, Clone, PartialEq)]
struct Scratch {
    /// Reference (pass 1) or ZMP shift (later passes), x axis.
    reference_x: Vec<f64>,
    /// Same, y axis.
    reference_y: Vec<f64>,
    /// Preview feed-forward, x axis.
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
}

/// The multibody ZMP's linear response to a waist motion, per horizontal axis `[x, y]`:
/// `Δp = gain (Δc - (height / g) Δc'')` for a waist shift `Δc` (with its acceleration).
///
/// The point-mass cart-table has `gain = 1` and `height = z`. In the robot only part of the
/// mass moves with the waist (the stance legs' links move less), so a static shift moves the
/// ZMP by less (`gain < 1`), while the upper body, which moves with the waist, sits above the
/// CoM, so an acceleration moves it by more (`height > z`). The correction passes (eq. 14)
/// preview with the cart-table of this height and divide their targets by `gain`: a quick
/// waist correction then moves the multibody ZMP by what the cart-table promised, which the
/// point-mass model overshoots where the error changes fast (right after a regeneration).
/// [`DynamicsFilter::calibrate`] measures it on the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseModel {
    /// Static gain per axis.
    pub gain: [f64; 2],
    /// Effective height per axis (m).
    pub height: [f64; 2],
}

impl ResponseModel {
    /// The point-mass cart-table at height `z`.
    pub fn point_mass(z: f64) -> Self {
        ResponseModel {
            gain: [1.0; 2],
            height: [z; 2],
        }
    }

    /// The predicted ZMP of cart state `x` on `axis`, under gravity `g`.
    #[inline]
    fn zmp(&self, axis: usize, x: &Vector3<f64>, g: f64) -> f64 {
        self.gain[axis] * (x[0] - self.height[axis] / g * x[2])
    }
}

/// Samples after a join that [`JoinFix`] adjusts: the preview horizon (1.6 s, 160 samples at
/// 10 ms), at most [`JOIN_WINDOW_MAX`]. The remaining error falls with the window
/// (sudden_stop at 10 ms: 10 mm at 25 samples, 4.8 mm at 50, 2.8 mm at 100, 2.6 mm at 160, no
/// better at 240).
fn join_window(gains: &PreviewGains) -> usize {
    gains.n_preview().clamp(1, JOIN_WINDOW_MAX)
}

/// Time (s) after a join over which a thinned pass ([`FilterConfig::intermediate_spacing`]) is
/// still evaluated at every sample: the new swing's disturbance right after the join is
/// faster than the spacing resolves. On sudden_stop (two passes, 30 ms spacing) the error
/// after the join is 15.8 mm thinned from the join on, 12.57 mm with 0.4 s at every sample
/// (0.8 s and 1.6 s: the same), 12.67 mm with every sample evaluated.
const JOIN_DENSE: f64 = 0.4;

/// Largest [`JoinFix`] window (samples): its matrix is formed once, in `O(W^3)`.
const JOIN_WINDOW_MAX: usize = 240;

/// A least-squares fix of a correction pass's first samples after a join to an old pattern.
///
/// A regeneration fixes the waist's state at the join, and the new swing disturbs the
/// multibody ZMP right from there. The preview servo weighs its whole horizon and answers such
/// a short, early disturbance too smoothly, leaving errors of tens of mm in the first samples;
/// iterating does not remove them. This adds jerks `u(0..W)` from a zero state that minimise
/// the servo's residual `target - C x` over samples `1..=W` of the cart-table model, with the
/// state brought back to zero at sample `W` (so nothing changes after it) and a small weight on
/// the jerks. Its matrix `(H^T H + λ I)^{-1} H^T` depends on the model only, so it is formed
/// once; applying it is a `W x (W + 3)` product.
#[derive(Debug, Clone, PartialEq)]
struct JoinFix {
    /// `W x (W + 3)`: residuals `1..=W` and the three terminal rows to jerks.
    solve: nalgebra::DMatrix<f64>,
    /// The cart-table model.
    cart: crate::preview::CartTable,
    /// Residual rows, then the terminal rows (zero).
    rhs: nalgebra::DVector<f64>,
    /// Jerks.
    jerks: nalgebra::DVector<f64>,
}

impl JoinFix {
    fn new(cart: &crate::preview::CartTable, window: usize) -> Self {
        let w = window;
        let mut h = nalgebra::DMatrix::<f64>::zeros(w + 3, w);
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
        let normal = h.transpose() * &h + nalgebra::DMatrix::<f64>::identity(w, w) * lambda;
        let solve = match normal.clone().cholesky() {
            Some(c) => c.solve(&h.transpose()),
            None => nalgebra::DMatrix::zeros(w, w + 3),
        };
        JoinFix {
            solve,
            cart: *cart,
            rhs: nalgebra::DVector::zeros(w + 3),
            jerks: nalgebra::DVector::zeros(w),
        }
    }

    /// Adds the fix to `correction` (the servo's samples), whose targets are `target`.
    fn apply(&mut self, target: &[f64], correction: &mut [CartState]) {
        let w = self.jerks.len();
        if target.len() <= w {
            return;
        }
        for k in 1..=w {
            self.rhs[k - 1] = target[k] - correction[k].zmp;
        }
        self.rhs.rows_mut(w, 3).fill(0.0);
        self.solve.mul_to(&self.rhs, &mut self.jerks);
        let mut x = Vector3::zeros();
        for (k, c) in correction.iter_mut().enumerate().take(w + 1) {
            c.x += x;
            c.zmp += self.cart.zmp(&x);
            if k < w {
                x = self.cart.advance(&x, self.jerks[k]);
            }
        }
    }
}

/// The dynamics filter: preview gains computed once, buffers sized once.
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
    /// A streamed run ([`DynamicsFilter::stream_start`]).
    stream: stream::Stream,
    scratch: Scratch,
    capacity: usize,
}

fn waist_reference(cart_x: &Vector3<f64>, cart_y: &Vector3<f64>, offset: &Vec3) -> BodyReference {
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
    /// up to `capacity` samples. `waist_offset` is the waist's position relative to the CoM in
    /// the nominal posture, horizontal part, with the nominal waist height above the ground as
    /// its `z`. Allocates.
    pub fn new(
        config: FilterConfig,
        dt: f64,
        com_height: f64,
        waist_offset: Vec3,
        capacity: usize,
    ) -> Result<Self, FilterError> {
        if !(config.tolerance.is_finite() && config.tolerance > 0.0) {
            return Err(FilterError::Parameter {
                name: "tolerance",
                value: config.tolerance,
                expected: "a finite number > 0 (m)",
            });
        }
        if config.max_passes > 50 {
            return Err(FilterError::Parameter {
                name: "max_passes",
                value: config.max_passes as f64,
                expected: "between 0 (stage 1 only) and 50",
            });
        }
        if !(config.intermediate_spacing.is_finite()
            && (0.0..=0.1).contains(&config.intermediate_spacing))
        {
            return Err(FilterError::Parameter {
                name: "intermediate_spacing",
                value: config.intermediate_spacing,
                expected: "between 0 (every sample) and 0.1 s",
            });
        }
        // Samples between pass 1's evaluations (dt is checked by the preview gains below).
        let stride = if dt > 0.0 {
            ((config.intermediate_spacing / dt + 1e-9).floor() as usize).max(1)
        } else {
            1
        };
        if stride > 1 && config.max_passes < 2 {
            return Err(FilterError::Parameter {
                name: "intermediate_spacing",
                value: config.intermediate_spacing,
                expected: "0 when max_passes < 2: only a pass that is not the last is thinned",
            });
        }
        if !waist_offset.iter().all(|x| x.is_finite()) {
            return Err(FilterError::Parameter {
                name: "waist_offset",
                value: f64::NAN,
                expected: "finite",
            });
        }
        let qx = config.qx;
        let preview = PreviewConfig {
            dt,
            com_height,
            qe: config.qe,
            r: config.r,
            horizon: config.horizon,
            ..PreviewConfig::default()
        }
        .with_qx_scalar(qx);
        let gains = PreviewGains::new(&preview)?;
        let correction_gains = [gains.clone(), gains.clone()];
        let scratch = Scratch {
            reference_x: vec![0.0; capacity],
            reference_y: vec![0.0; capacity],
            feedforward_x: vec![0.0; capacity],
            feedforward_y: vec![0.0; capacity],
            dzmp_cart_x: vec![0.0; capacity],
            dzmp_cart_y: vec![0.0; capacity],
            correction_x: vec![CartState::default(); capacity],
            correction_y: vec![CartState::default(); capacity],
        };
        // Both axes share the point-mass model until calibrated: one fix, cloned.
        let fix = JoinFix::new(gains.model(), join_window(&gains));
        let join_fix = [fix.clone(), fix];
        Ok(DynamicsFilter {
            config,
            gains,
            response: ResponseModel::point_mass(com_height),
            join_fix,
            correction_gains,
            waist_offset,
            stride,
            stream: stream::Stream::new(capacity, config.max_passes, JOIN_WINDOW_MAX),
            scratch,
            capacity,
        })
    }

    /// The filter's parameters.
    pub fn config(&self) -> &FilterConfig {
        &self.config
    }

    /// The response model the correction passes use.
    pub fn response(&self) -> &ResponseModel {
        &self.response
    }

    /// Measures the robot's [`ResponseModel`] about the standing posture with the soles at
    /// `left_sole` and `right_sole` (at rest), and sizes the correction passes' preview gains
    /// for it. Allocates (construction time).
    ///
    /// With the waist at its nominal place over the CoM `c = 0`, a static shift `δ` of the
    /// waist moves the multibody ZMP (then the CoM's ground projection) by `gain δ`; a waist
    /// acceleration `a` from rest moves it by `-gain (height / g) a`. Both are measured with
    /// the whole-body state, by central differences of size 1 mm and 0.1 m/s^2, which the
    /// response is linear over to ~1e-6 (relative).
    pub fn calibrate(
        &mut self,
        model: &Model,
        whole_body: &WholeBody,
        wd: &mut WholeBodyData,
        left_sole: &BodyReference,
        right_sole: &BodyReference,
    ) -> Result<ResponseModel, FilterError> {
        let g = self.gains.config().gravity;
        let mut zmp = |x: Vector3<f64>, y: Vector3<f64>| -> Result<[f64; 2], FilterError> {
            let refs = WholeBodyReference {
                waist: waist_reference(&x, &y, &self.waist_offset),
                left_sole: *left_sole,
                right_sole: *right_sole,
            };
            wd.reset_seeds(whole_body);
            let state = whole_body_state(model, whole_body, wd, &refs).map_err(|error| {
                FilterError::AtSample {
                    pass: 0,
                    sample: 0,
                    time: 0.0,
                    error,
                }
            })?;
            Ok([state.zmp.point.x, state.zmp.point.y])
        };
        let (shift, accel) = (1e-3, 0.1);
        let mut response = ResponseModel::point_mass(self.gains.config().com_height);
        for axis in 0..2 {
            let probe = |d: Vector3<f64>| {
                if axis == 0 {
                    (d, Vector3::zeros())
                } else {
                    (Vector3::zeros(), d)
                }
            };
            let (px, py) = probe(Vector3::new(shift, 0.0, 0.0));
            let (mx, my) = probe(Vector3::new(-shift, 0.0, 0.0));
            let gain = (zmp(px, py)?[axis] - zmp(mx, my)?[axis]) / (2.0 * shift);
            let (px, py) = probe(Vector3::new(0.0, 0.0, accel));
            let (mx, my) = probe(Vector3::new(0.0, 0.0, -accel));
            let slope = (zmp(px, py)?[axis] - zmp(mx, my)?[axis]) / (2.0 * accel);
            let height = -slope * g / gain;
            if !(gain.is_finite() && height.is_finite() && gain > 0.1 && height > 0.0) {
                return Err(FilterError::Parameter {
                    name: "response model (waist shift or acceleration response)",
                    value: if gain.is_finite() { height } else { gain },
                    expected: "a positive static gain and height: a waist motion must move the ZMP",
                });
            }
            response.gain[axis] = gain;
            response.height[axis] = height;
            let config = PreviewConfig {
                com_height: height,
                ..*self.gains.config()
            };
            self.correction_gains[axis] = PreviewGains::new(&config)?;
            self.join_fix[axis] = JoinFix::new(
                self.correction_gains[axis].model(),
                join_window(&self.correction_gains[axis]),
            );
        }
        self.response = response;
        Ok(response)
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

    /// Runs the filter over `input` from `start`, filling `out`. `on_state(k, wd)` is called
    /// after every sample of every pass (pass 0 included), in order, with the sample's
    /// whole-body state in `wd`; the last call for each `k` is the final pattern's, so a caller
    /// that records `q`, `v`, `a`, CoM and frames there needs no further evaluation. Allocates
    /// nothing.
    #[allow(clippy::too_many_arguments)]
    pub fn run_into(
        &mut self,
        model: &Model,
        whole_body: &WholeBody,
        wd: &mut WholeBodyData,
        input: &FilterInput<'_>,
        start: FilterStart<'_>,
        out: &mut FilterOutput,
        mut on_state: impl FnMut(usize, &WholeBodyData),
    ) -> Result<(), FilterError> {
        self.stream.active = false;
        let n = self.check_input(input, out)?;
        let run = &mut Run {
            model,
            whole_body,
            wd,
            input,
        };
        out.len = n;
        out.passes.clear();
        out.correction_gains.clear();
        // A continued start must keep the corrections it continues (module docs).
        let min_passes = (start.corrections.len() + 1).min(self.config.max_passes);
        out.converged = false;
        let sum = self.config.preview_sum;

        // Pass 0: the waist on the LIPM CoM.
        for k in 0..n {
            [out.cart_x[k], out.cart_y[k]] = lipm_cart(input, k);
        }
        let stats = if self.config.evaluate_unfiltered || self.config.max_passes == 0 {
            self.evaluate(run, out, 0, &mut on_state)?
        } else {
            out.zmp_passes[..n].fill([f64::NAN; 2]);
            PassStats {
                max_error: f64::NAN,
                rms_error: f64::NAN,
            }
        };
        out.passes.push(stats);
        if self.config.max_passes == 0 {
            // Stage 1 only: the pattern is pass 0. No pass-1 controller states exist.
            out.start_x[..n].fill(PreviewState::default());
            out.start_y[..n].fill(PreviewState::default());
            out.converged = stats.max_error <= self.config.tolerance;
            return Ok(());
        }

        // Pass 1 (eq. 13): the multibody ZMP error of the current sample in the integral.
        self.pass1_feedforward(input, n)?;
        let sc = &mut self.scratch;
        let response = self.response;
        let g = self.gains.config().gravity;
        for k in 0..n {
            sc.dzmp_cart_x[k] = -response.zmp(0, &out.cart_x[k], g);
            sc.dzmp_cart_y[k] = -response.zmp(1, &out.cart_y[k], g);
        }
        run.wd.reset_seeds(whole_body);
        let dense = self.dense_after_join(&start, n);
        // With a spacing, every pass but the last is thinned and none ends the passes early.
        let stride = self.stride;
        let max_passes = self.config.max_passes;
        let thinned = move |pass: usize| stride > 1 && pass < max_passes;
        let mut p1 = Pass1::new(&start);
        for _ in 0..n {
            self.pass1_step(run, out, &mut p1, (stride > 1, dense), &mut on_state)?;
        }
        out.passes.push(p1.ev.stats());
        if out.passes[1].max_error <= self.config.tolerance && min_passes <= 1 && stride == 1 {
            out.converged = true;
            return Ok(());
        }

        // Passes >= 2 (eq. 14): a cart-table correction of the previous pass's error.
        for pass in 2..=self.config.max_passes {
            let prev = (pass - 1) * out.capacity;
            let sc = &mut self.scratch;
            let before = &out.zmp_passes[prev - out.capacity..prev];
            let after = &out.zmp_passes[prev..prev + n];
            let continued = start.corrections.get(pass - 2);
            let (gain_x, gain_y) = match continued {
                Some(c) => (c.gain[0], c.gain[1]),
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
                let (r, p) = (input.zmp_reference[k], out.zmp_passes[prev + k]);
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
            if !start.from_rest && self.config.join_fix {
                // Joined to an old pattern: the preview servo answers a disturbance that starts
                // at the join too smoothly (it weighs the whole horizon); fix its first samples.
                self.join_fix[0].apply(&sc.reference_x[..n], &mut sc.correction_x[..n]);
                self.join_fix[1].apply(&sc.reference_y[..n], &mut sc.correction_y[..n]);
            }
            run.wd.reset_seeds(whole_body);
            let mut sums = [init_x.error_sum, init_y.error_sum];
            let mut ev = Evaluations::default();
            for k in 0..n {
                let c = [self.scratch.correction_x[k], self.scratch.correction_y[k]];
                self.correction_step(
                    run,
                    out,
                    (pass, k),
                    c,
                    (&mut sums, &mut ev),
                    (thinned(pass), dense),
                    &mut on_state,
                )?;
            }
            let stats = ev.stats();
            out.passes.push(stats);
            if stats.max_error <= self.config.tolerance && pass >= min_passes && !thinned(pass) {
                out.converged = true;
                return Ok(());
            }
        }
        Ok(())
    }

    /// Pass 1's preview feed-forward of the ZMP reference (eq. 13's preview term), both axes,
    /// into the scratch buffers; the reference is kept there too.
    fn pass1_feedforward(&mut self, input: &FilterInput<'_>, n: usize) -> Result<(), FilterError> {
        let sc = &mut self.scratch;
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

    /// Samples after the start of a run joined to an old pattern over which a thinned pass
    /// is still evaluated at every sample ([`JOIN_DENSE`]); 0 from rest.
    fn dense_after_join(&self, start: &FilterStart<'_>, n: usize) -> usize {
        if start.from_rest {
            0
        } else {
            ((JOIN_DENSE / self.gains.config().dt).round() as usize).min(n)
        }
    }

    /// The number of samples of `input`, checked against the buffers and the other inputs.
    fn check_input(
        &self,
        input: &FilterInput<'_>,
        out: &FilterOutput,
    ) -> Result<usize, FilterError> {
        let n = input.zmp_reference.len();
        let capacity = self.capacity.min(out.capacity);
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
        Ok(n)
    }

    /// Pass 1 (eq. 13) at its next sample `p1.k`: records the controller state and waist,
    /// takes the multibody ZMP ([`DynamicsFilter::pass_zmp`]; thinned when `thin`) and steps
    /// the servo with its error.
    fn pass1_step(
        &mut self,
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
        self.scratch.dzmp_cart_x[k] += self.response.zmp(0, &p1.x.x, g);
        self.scratch.dzmp_cart_y[k] += self.response.zmp(1, &p1.y.x, g);
        let p = self.pass_zmp(run, out, (1, k), (thin, dense), &mut p1.ev, on_state)?;
        let r = run.input.zmp_reference[k];
        p1.x.step_feedforward(&self.gains, self.scratch.feedforward_x[k], p[0] - r[0]);
        p1.y.step_feedforward(&self.gains, self.scratch.feedforward_y[k], p[1] - r[1]);
        p1.k += 1;
        Ok(())
    }

    /// Correction pass `pass >= 2` (eq. 14) at sample `k`: adds the cart-table correction `c`
    /// (x, y) to the waist, records the pass's controller state (error integrals in `sums`)
    /// and takes the multibody ZMP ([`DynamicsFilter::pass_zmp`]; thinned when `thin`).
    #[allow(clippy::too_many_arguments)]
    fn correction_step(
        &mut self,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        (pass, k): (usize, usize),
        c: [CartState; 2],
        (sums, ev): (&mut [f64; 2], &mut Evaluations),
        (thin, dense): (bool, usize),
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<(), FilterError> {
        let base = (pass - 2) * out.capacity;
        out.cart_x[k] += c[0].x;
        out.cart_y[k] += c[1].x;
        self.scratch.dzmp_cart_x[k] = self.response.gain[0] * c[0].zmp;
        self.scratch.dzmp_cart_y[k] = self.response.gain[1] * c[1].zmp;
        out.corrections_x[base + k] = PreviewState::new(c[0].x, sums[0]);
        out.corrections_y[base + k] = PreviewState::new(c[1].x, sums[1]);
        sums[0] += c[0].error;
        sums[1] += c[1].error;
        self.pass_zmp(run, out, (pass, k), (thin, dense), ev, on_state)?;
        Ok(())
    }

    /// The multibody ZMP of sample `k` of pass `pass`, its waist in `out.cart_*[k]`. Not
    /// thinned, it is evaluated (and `on_state` called). Thinned
    /// ([`FilterConfig::intermediate_spacing`]), it is evaluated only at every stride-th
    /// sample after the first `dense` and at the last; in between it is the response model's
    /// ZMP of the waist plus the discrepancy at the last evaluation, and the discrepancy is
    /// interpolated into `out.zmp_passes` as evaluations arrive ([`GapFill`]). Samples
    /// `..ev.done` of the output are final. Returns the ZMP the pass takes at `k`.
    fn pass_zmp(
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
        let base = pass * out.capacity;
        let (cx, cy) = (out.cart_x[k], out.cart_y[k]);
        let modelled = [response.zmp(0, &cx, g), response.zmp(1, &cy, g)];
        if thin && !(k < dense || (k - dense) % stride == 0 || k + 1 == n) {
            return Ok([modelled[0] + ev.held[0], modelled[1] + ev.held[1]]);
        }
        let p = self.zmp_at(run, &cx, &cy, pass, k)?;
        ev.evaluated += 1;
        let r = run.input.zmp_reference[k];
        ev.acc.add(p[0] - r[0], p[1] - r[1]);
        on_state(k, run.wd);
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
            waist: waist_reference(cx, cy, &self.waist_offset),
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
    fn evaluate(
        &self,
        run: &mut Run<'_, '_>,
        out: &mut FilterOutput,
        pass: usize,
        on_state: &mut impl FnMut(usize, &WholeBodyData),
    ) -> Result<PassStats, FilterError> {
        run.wd.reset_seeds(run.whole_body);
        let mut ev = Evaluations::default();
        for k in 0..out.len {
            self.pass_zmp(run, out, (pass, k), (false, 0), &mut ev, on_state)?;
        }
        Ok(ev.stats())
    }
}

/// Pass 0's waist cart states `[x, y]` at sample `k`: the LIPM CoM of stage 1.
fn lipm_cart(input: &FilterInput<'_>, k: usize) -> [Vector3<f64>; 2] {
    let (c, v, a) = (
        input.com[k],
        input.com_velocity[k],
        input.com_acceleration[k],
    );
    [Vector3::new(c.x, v.x, a.x), Vector3::new(c.y, v.y, a.y)]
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

/// Cubic Hermite interpolation between evaluated samples, fed in order: the slope at an
/// evaluated sample is the difference quotient of its two evaluated neighbours (one-sided at
/// the first and the last), so the interval before an evaluated sample is filled when the one
/// after it arrives.
#[derive(Debug, Clone, Copy, Default)]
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
#[derive(Debug, Clone, Copy, Default)]
struct Evaluations {
    /// Multibody minus response-model ZMP at the last evaluation.
    held: [f64; 2],
    gap: GapFill,
    acc: ErrorAccumulator,
    /// Samples evaluated on the multibody model.
    evaluated: usize,
    /// Samples whose multibody ZMP is final in the output.
    done: usize,
}

impl Evaluations {
    /// The pass's statistics, over its evaluated samples.
    fn stats(&self) -> PassStats {
        self.acc.stats(self.evaluated)
    }
}

/// Pass 1's state between samples ([`DynamicsFilter::pass1_step`]).
#[derive(Debug, Clone, Copy, Default)]
struct Pass1 {
    /// Controller state, x axis.
    x: PreviewState,
    /// Same, y axis.
    y: PreviewState,
    ev: Evaluations,
    /// The next sample.
    k: usize,
}

impl Pass1 {
    fn new(start: &FilterStart<'_>) -> Self {
        Pass1 {
            x: start.x,
            y: start.y,
            ev: Evaluations::default(),
            k: 0,
        }
    }
}

/// Running largest and squared-sum ZMP error of a pass.
#[derive(Debug, Clone, Copy, Default)]
struct ErrorAccumulator {
    sum_sq: f64,
    max: f64,
}

impl ErrorAccumulator {
    #[inline]
    fn add(&mut self, ex: f64, ey: f64) {
        let e2 = ex * ex + ey * ey;
        self.sum_sq += e2;
        self.max = self.max.max(e2.sqrt());
    }

    fn stats(&self, n: usize) -> PassStats {
        PassStats {
            max_error: self.max,
            rms_error: (self.sum_sq / n.max(1) as f64).sqrt(),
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
