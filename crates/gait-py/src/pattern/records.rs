//! `gait.Footstep` and `gait.PassStats`: small records of a pattern, copied out of it.

use gait_core::command::Adjustment as CoreAdjustment;
use gait_core::filter::PassStats as CorePassStats;
use gait_core::stage1::Footstep as CoreFootstep;
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::convert::side_name;

/// The largest and RMS multibody ZMP error of one filter pass (m).
#[pyclass(frozen, eq, module = "gait", name = "PassStats")]
#[derive(Clone, Copy, PartialEq)]
pub struct PassStats {
    /// The core's statistics, whose equality (NaN equal to NaN) is this class's `==`.
    pub(super) inner: CorePassStats,
}

#[pymethods]
impl PassStats {
    /// Largest error (m).
    #[getter]
    fn max_error(&self) -> f64 {
        self.inner.max_error
    }

    /// Root mean square of the error (m).
    #[getter]
    fn rms_error(&self) -> f64 {
        self.inner.rms_error
    }

    /// Largest error in the join window of a regenerated pattern (m); NaN without a join.
    #[getter]
    fn join_max_error(&self) -> f64 {
        self.inner.join_max_error
    }

    /// Largest error outside the join window (m).
    #[getter]
    fn outside_max_error(&self) -> f64 {
        self.inner.outside_max_error
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        format!(
            "PassStats(max_error={:.3e}, rms_error={:.3e}, join_max_error={:.3e})",
            p.max_error, p.rms_error, p.join_max_error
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

/// One change the generator made to a command to make it feasible: `field` of step `step`
/// (`None`: the command as a whole) was asked `asked` and is `applied`, because of `reason`.
#[pyclass(frozen, module = "gait", name = "Adjustment")]
#[derive(Clone, Copy)]
pub struct Adjustment {
    pub(super) inner: CoreAdjustment,
}

#[pymethods]
impl Adjustment {
    /// The step of the expanded walk, `None` for the command as a whole.
    #[getter]
    fn step(&self) -> Option<usize> {
        self.inner.step
    }

    /// The keyword changed (`vx`, `length`, `turn`, `connection`, ...).
    #[getter]
    fn field(&self) -> &'static str {
        self.inner.field
    }

    /// What was asked.
    #[getter]
    fn asked(&self) -> f64 {
        self.inner.asked
    }

    /// What was done.
    #[getter]
    fn applied(&self) -> f64 {
        self.inner.applied
    }

    /// Why, in words.
    #[getter]
    fn reason(&self) -> String {
        self.inner.reason.to_string()
    }

    fn __repr__(&self) -> String {
        format!("Adjustment({})", self.inner)
    }
}
