//! `gait.VelocityCommand`: a frozen wrapper of the core's velocity command.

use gait_core::command::{Command, Side, VelocityCommand as CoreVelocity};
use pyo3::prelude::*;

use crate::convert::{count_or, real_or, side_name, side_or};
use crate::errors::command_parameter_error;

/// A walking velocity in the robot's heading frame (`gait_core::command::velocity`).
#[pyclass(frozen, eq, module = "gait", name = "VelocityCommand")]
#[derive(Clone, Copy, PartialEq)]
pub struct VelocityCommand {
    pub inner: CoreVelocity,
    /// The foot that swings first from standing (a regeneration swings the foot in the air).
    pub first_swing: Side,
}

impl VelocityCommand {
    /// The core command.
    pub fn command(&self) -> Command {
        Command::Velocity(self.inner, self.first_swing)
    }
}

#[pymethods]
impl VelocityCommand {
    #[new]
    #[pyo3(
        signature = (*, vx = None, vy = None, yaw_rate = None, step_time = None, steps = None, first_swing = None),
        text_signature = "(*, vx=0.0, vy=0.0, yaw_rate=0.0, step_time=1.07, steps=6, first_swing='left')"
    )]
    fn new(
        vx: Option<&Bound<'_, PyAny>>,
        vy: Option<&Bound<'_, PyAny>>,
        yaw_rate: Option<&Bound<'_, PyAny>>,
        step_time: Option<&Bound<'_, PyAny>>,
        steps: Option<&Bound<'_, PyAny>>,
        first_swing: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const C: &str = "VelocityCommand";
        let d = CoreVelocity::default();
        let mut inner = CoreVelocity::new(
            real_or(C, "vx", vx, "m/s", d.vx)?,
            real_or(C, "yaw_rate", yaw_rate, "rad/s", d.yaw_rate)?,
        )
        .with_step_time(real_or(C, "step_time", step_time, "s", d.step_time)?)
        .with_steps(count_or(C, "steps", steps, d.steps)?);
        inner.vy = real_or(C, "vy", vy, "m/s", d.vy)?;
        inner
            .validate()
            .map_err(|e| command_parameter_error(C, e))?;
        Ok(Self {
            inner,
            first_swing: side_or(C, "first_swing", first_swing, Side::Left)?,
        })
    }

    /// Speed along the heading (m/s).
    #[getter]
    fn vx(&self) -> f64 {
        self.inner.vx
    }

    /// Lateral speed (m/s).
    #[getter]
    fn vy(&self) -> f64 {
        self.inner.vy
    }

    /// Turning rate (rad/s).
    #[getter]
    fn yaw_rate(&self) -> f64 {
        self.inner.yaw_rate
    }

    /// Apex-to-apex time of a steady step (s).
    #[getter]
    fn step_time(&self) -> f64 {
        self.inner.step_time
    }

    /// Steps planned (the horizon).
    #[getter]
    fn steps(&self) -> usize {
        self.inner.steps
    }

    /// The foot that swings first from standing.
    #[getter]
    fn first_swing(&self) -> &'static str {
        side_name(self.first_swing)
    }

    fn __repr__(&self) -> String {
        let v = &self.inner;
        format!(
            "VelocityCommand(vx={}, vy={}, yaw_rate={}, step_time={}, steps={}, first_swing='{}')",
            v.vx,
            v.vy,
            v.yaw_rate,
            v.step_time,
            v.steps,
            side_name(self.first_swing)
        )
    }
}
