//! `gait.Connection` and `gait.ConnectionPoint`: where a regenerated pattern joins an old one
//! (`gait_core::regen`).

use gait_core::regen::{Connection as CoreConnection, ConnectionPoint as CorePoint};
use pyo3::prelude::*;

use crate::convert::{count, describe, real, side_name};
use crate::errors::parameter_error;

/// Where a regenerated pattern joins the old one: an absolute time, or a time before a
/// touchdown.
#[pyclass(frozen, eq, module = "gait", name = "Connection")]
#[derive(Clone, Copy, PartialEq)]
pub struct Connection {
    pub inner: CoreConnection,
}

#[pymethods]
impl Connection {
    /// At absolute time `t` (s) of the old pattern.
    #[staticmethod]
    fn at(t: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Connection {
            inner: CoreConnection::At(real("Connection.at", "t", t, "s")?),
        })
    }

    /// `seconds` before the foot of step `step` of the old pattern lands.
    #[staticmethod]
    fn before_touchdown(step: &Bound<'_, PyAny>, seconds: &Bound<'_, PyAny>) -> PyResult<Self> {
        const C: &str = "Connection.before_touchdown";
        Ok(Connection {
            inner: CoreConnection::BeforeTouchdown {
                step: count(C, "step", step)?,
                seconds: real(C, "seconds", seconds, "s")?,
            },
        })
    }

    /// `'at'` or `'before_touchdown'`.
    #[getter]
    fn kind(&self) -> &'static str {
        match self.inner {
            CoreConnection::At(_) => "at",
            CoreConnection::BeforeTouchdown { .. } => "before_touchdown",
        }
    }

    /// The absolute time (s) of an `at` connection, else `None`.
    #[getter]
    fn time(&self) -> Option<f64> {
        match self.inner {
            CoreConnection::At(t) => Some(t),
            CoreConnection::BeforeTouchdown { .. } => None,
        }
    }

    /// The step of a `before_touchdown` connection, else `None`.
    #[getter]
    fn step(&self) -> Option<usize> {
        match self.inner {
            CoreConnection::BeforeTouchdown { step, .. } => Some(step),
            CoreConnection::At(_) => None,
        }
    }

    /// How long before the touchdown (s), for a `before_touchdown` connection, else `None`.
    #[getter]
    fn seconds(&self) -> Option<f64> {
        match self.inner {
            CoreConnection::BeforeTouchdown { seconds, .. } => Some(seconds),
            CoreConnection::At(_) => None,
        }
    }

    fn __repr__(&self) -> String {
        connection_repr(self.inner)
    }
}

/// `Connection.at(t=...)` or `Connection.before_touchdown(step=..., seconds=...)`.
pub fn connection_repr(c: CoreConnection) -> String {
    match c {
        CoreConnection::At(t) => format!("Connection.at({t})"),
        CoreConnection::BeforeTouchdown { step, seconds } => {
            format!("Connection.before_touchdown({step}, {seconds})")
        }
    }
}

/// A connection argument: a `Connection`, or a number (an absolute time in seconds).
pub fn connection_from(context: &str, obj: &Bound<'_, PyAny>) -> PyResult<CoreConnection> {
    if let Ok(c) = obj.cast::<Connection>() {
        return Ok(c.get().inner);
    }
    if obj.extract::<f64>().is_ok() && !obj.is_instance_of::<pyo3::types::PyBool>() {
        return Ok(CoreConnection::At(real(context, "at", obj, "s")?));
    }
    Err(parameter_error(format!(
        "{context}: the connection must be a time in seconds (float) or a gait.Connection \
         (Connection.at(t), Connection.before_touchdown(step, seconds)), got {}",
        describe(obj)
    )))
}

/// A connection resolved on an old pattern: the sample where the new pattern starts.
#[pyclass(frozen, eq, module = "gait", name = "ConnectionPoint")]
#[derive(Clone, Copy, PartialEq)]
pub struct ConnectionPoint {
    pub inner: CorePoint,
}

#[pymethods]
impl ConnectionPoint {
    /// The connection time (s): the connection moved to the nearest sample.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time
    }

    /// The first regenerated sample `k_c` (`time = k_c * dt`); samples before it are the old
    /// pattern's.
    #[getter]
    fn sample(&self) -> usize {
        self.inner.sample
    }

    /// The foot in the air at the connection, `'left'` or `'right'`: the new command's
    /// `first_swing`.
    #[getter]
    fn swing(&self) -> &'static str {
        side_name(self.inner.swing)
    }

    /// The step in progress (its index among the old pattern's steps); the new command's
    /// first step replaces it.
    #[getter]
    fn step(&self) -> usize {
        self.inner.step
    }

    /// Index of the support foot's footstep in the old pattern's `footsteps`.
    #[getter]
    fn support_footstep(&self) -> usize {
        self.inner.support_footstep
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "ConnectionPoint(time={:.3}, sample={}, swing='{}', step={}, support_footstep={})",
            c.time,
            c.sample,
            side_name(c.swing),
            c.step,
            c.support_footstep
        )
    }
}
