//! `gait.Footstep` and `gait.PassStats`: small records of a pattern, copied out of it.

use gait_core::stage1::Footstep as CoreFootstep;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::side_name;

/// The largest and RMS multibody ZMP error of one filter pass (m).
#[pyclass(frozen, eq, module = "gait", name = "PassStats")]
#[derive(Clone, Copy)]
pub struct PassStats {
    /// Largest error (m).
    #[pyo3(get)]
    pub(super) max_error: f64,
    /// Root mean square of the error (m).
    #[pyo3(get)]
    pub(super) rms_error: f64,
    /// Largest error in the join window of a regenerated pattern (m); NaN without a join.
    #[pyo3(get)]
    pub(super) join_max_error: f64,
    /// Largest error outside the join window (m).
    #[pyo3(get)]
    pub(super) outside_max_error: f64,
}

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

#[pymethods]
impl PassStats {
    fn __repr__(&self) -> String {
        format!(
            "PassStats(max_error={:.3e}, rms_error={:.3e}, join_max_error={:.3e})",
            self.max_error, self.rms_error, self.join_max_error
        )
    }
}

/// One foot placement.
#[pyclass(frozen, module = "gait", name = "Footstep")]
#[derive(Clone, Copy)]
pub struct Footstep {
    pub(super) inner: CoreFootstep,
}

#[pymethods]
impl Footstep {
    /// `'left'` or `'right'`.
    #[getter]
    fn side(&self) -> &'static str {
        side_name(self.inner.side)
    }

    /// Sole centre on the ground, `(3,)` (m, world).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let p = self.inner.position;
        PyArray1::from_slice(py, &[p.x, p.y, p.z])
    }

    /// Heading of the sole about world z (rad; the turns accumulate, not wrapped).
    #[getter]
    fn yaw(&self) -> f64 {
        self.inner.yaw
    }

    /// When the foot lands here (s); 0 for the standing feet.
    #[getter]
    fn touchdown(&self) -> f64 {
        self.inner.touchdown
    }

    /// When it lifts off (s); the pattern's end for the final feet.
    #[getter]
    fn liftoff(&self) -> f64 {
        self.inner.liftoff
    }

    fn __repr__(&self) -> String {
        let p = self.inner.position;
        format!(
            "Footstep('{}', position=({:.4}, {:.4}, {:.4}), touchdown={:.3}, liftoff={:.3})",
            side_name(self.inner.side),
            p.x,
            p.y,
            p.z,
            self.inner.touchdown,
            self.inner.liftoff
        )
    }
}
