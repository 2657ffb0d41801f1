//! The filter's output buffers.

use crate::preview::PreviewState;
use nalgebra::Vector3;

use super::PassStats;

/// The filter's output buffers, sized once for `capacity` samples and `max_passes` passes.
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
    /// Whether the returned pass met the tolerance.
    pub converged: bool,
    /// The pass the pattern is (its waist, ZMP and whole-body states): the exact pass with
    /// the smallest largest error (module docs of [`super`]); the last pass of a streamed run.
    pub returned: usize,
    /// Samples filled.
    pub len: usize,
    capacity: usize,
    max_passes: usize,
}

impl FilterOutput {
    /// Buffers for patterns of up to `capacity` samples and `max_passes` passes.
    pub fn new(capacity: usize, max_passes: usize) -> Self {
        let corrections = capacity * max_passes.saturating_sub(1);
        FilterOutput {
            cart_x: vec![Vector3::zeros(); capacity],
            cart_y: vec![Vector3::zeros(); capacity],
            start_x: vec![PreviewState::default(); capacity],
            start_y: vec![PreviewState::default(); capacity],
            corrections_x: vec![PreviewState::default(); corrections],
            corrections_y: vec![PreviewState::default(); corrections],
            correction_gains: Vec::with_capacity(max_passes),
            zmp_passes: crate::math::written(capacity * (max_passes + 1), [0.0; 2]),
            passes: Vec::with_capacity(max_passes + 1),
            converged: false,
            returned: 0,
            len: 0,
            capacity,
            max_passes,
        }
    }

    /// Samples the buffers hold at most.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Filter passes the buffers hold at most.
    pub fn max_passes(&self) -> usize {
        self.max_passes
    }

    /// The multibody ZMP of pass `pass` (`len` samples).
    pub fn zmp_of_pass(&self, pass: usize) -> &[[f64; 2]] {
        let start = pass * self.capacity;
        &self.zmp_passes[start..start + self.len]
    }

    /// The multibody ZMP of the returned pass ([`FilterOutput::returned`]).
    pub fn zmp_final(&self) -> &[[f64; 2]] {
        self.zmp_of_pass(self.returned)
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
