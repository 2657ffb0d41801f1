//! `gait.EffortExcess`: a joint over its effort limit in a pattern, copied out of it; and the
//! shapes of the pattern's inverse-dynamics arrays.

use gait_core::generator::{EffortExcess as CoreExcess, Pattern as CorePattern};
use pyo3::prelude::*;

/// A joint whose torque exceeds its URDF effort limit somewhere in a pattern: where, and by
/// how much at worst (`Pattern.effort_excesses`).
#[pyclass(frozen, module = "gait", name = "EffortExcess")]
#[derive(Clone)]
pub struct EffortExcess {
    pub(super) inner: CoreExcess,
    /// The joint's name.
    #[pyo3(get)]
    joint_name: String,
}

impl EffortExcess {
    /// The record of `inner`, named from `joint_names`.
    pub(super) fn new(inner: CoreExcess, joint_names: &[String]) -> Self {
        let joint_name = joint_names.get(inner.joint).cloned().unwrap_or_default();
        EffortExcess { inner, joint_name }
    }
}

#[pymethods]
impl EffortExcess {
    /// Joint index in `Pattern.joint_names` (the columns of `Pattern.tau`).
    #[getter]
    fn joint(&self) -> usize {
        self.inner.joint
    }
    /// Sample of the largest excess.
    #[getter]
    fn peak_sample(&self) -> usize {
        self.inner.peak_sample
    }
    /// Its time (s).
    #[getter]
    fn peak_time(&self) -> f64 {
        self.inner.peak_time
    }
    /// The torque there (N m, or N for a prismatic joint).
    #[getter]
    fn torque(&self) -> f64 {
        self.inner.torque
    }
    /// The effort limit (N m or N).
    #[getter]
    fn limit(&self) -> f64 {
        self.inner.limit
    }
    /// `|torque| - limit` at the peak (N m or N).
    #[getter]
    fn excess(&self) -> f64 {
        self.inner.excess
    }
    /// First and last sample over the limit.
    #[getter]
    fn samples(&self) -> (usize, usize) {
        self.inner.samples
    }
    /// Number of samples over the limit.
    #[getter]
    fn count(&self) -> usize {
        self.inner.count
    }
    fn __repr__(&self) -> String {
        format!(
            "EffortExcess(joint_name={:?}, peak_time={:.3}, torque={:.3}, limit={:.3}, \
             excess={:.3}, count={})",
            self.joint_name,
            self.inner.peak_time,
            self.inner.torque,
            self.inner.limit,
            self.inner.excess,
            self.inner.count
        )
    }
}

/// The flat arrays of the pattern's inverse dynamics with their row length, by the index
/// the getters use: 0 `tau`, 1 `left_wrench`, 2 `right_wrench`.
pub(super) fn dynamics_rows(p: &CorePattern, which: usize) -> (&[f64], usize) {
    let d = &p.dynamics;
    match which {
        0 => (&d.tau, d.nj),
        1 => (&d.left_wrench, 6),
        _ => (&d.right_wrench, 6),
    }
}
