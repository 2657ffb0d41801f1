//! `gait.GoalCommand`: a frozen wrapper of the core's goal command.

use gait_core::command::{Command, GoalCommand as CoreGoal, Side};
use pyo3::prelude::*;

use crate::convert::{real_or, side_name, side_or};
use crate::errors::command_parameter_error;

/// A world pose to stop at (`gait_core::command::goal`).
#[pyclass(frozen, eq, module = "gait", name = "GoalCommand")]
#[derive(Clone, Copy, PartialEq)]
pub struct GoalCommand {
    pub inner: CoreGoal,
    /// The foot that swings first from standing (a regeneration swings the foot in the air).
    pub first_swing: Side,
}

impl GoalCommand {
    /// The core command.
    pub fn command(&self) -> Command {
        Command::Goal(self.inner, self.first_swing)
    }
}

#[pymethods]
impl GoalCommand {
    #[new]
    #[pyo3(
        signature = (*, x = None, y = None, yaw = None, step_time = None, max_speed = None, first_swing = None),
        text_signature = "(*, x=0.0, y=0.0, yaw=0.0, step_time=1.07, max_speed=None, first_swing='left')"
    )]
    fn new(
        x: Option<&Bound<'_, PyAny>>,
        y: Option<&Bound<'_, PyAny>>,
        yaw: Option<&Bound<'_, PyAny>>,
        step_time: Option<&Bound<'_, PyAny>>,
        max_speed: Option<&Bound<'_, PyAny>>,
        first_swing: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const C: &str = "GoalCommand";
        let d = CoreGoal::new(0.0, 0.0, 0.0);
        let max_speed = match max_speed {
            Some(v) if !v.is_none() => Some(real_or(C, "max_speed", Some(v), "m/s", 0.0)?),
            _ => None,
        };
        let inner = CoreGoal::new(
            real_or(C, "x", x, "m", d.x)?,
            real_or(C, "y", y, "m", d.y)?,
            real_or(C, "yaw", yaw, "rad", d.yaw)?,
        )
        .with_step_time(real_or(C, "step_time", step_time, "s", d.step_time)?)
        .with_max_speed(max_speed);
        inner
            .validate()
            .map_err(|e| command_parameter_error(C, e))?;
        Ok(Self {
            inner,
            first_swing: side_or(C, "first_swing", first_swing, Side::Left)?,
        })
    }

    /// World `x` of the final soles' mid-point (m).
    #[getter]
    fn x(&self) -> f64 {
        self.inner.x
    }

    /// World `y` of the final soles' mid-point (m).
    #[getter]
    fn y(&self) -> f64 {
        self.inner.y
    }

    /// Final heading of the soles (rad).
    #[getter]
    fn yaw(&self) -> f64 {
        self.inner.yaw
    }

    /// Apex-to-apex time of a steady step (s).
    #[getter]
    fn step_time(&self) -> f64 {
        self.inner.step_time
    }

    /// Fastest walk (m/s); `None` for the robot's own.
    #[getter]
    fn max_speed(&self) -> Option<f64> {
        self.inner.max_speed
    }

    /// The foot that swings first from standing.
    #[getter]
    fn first_swing(&self) -> &'static str {
        side_name(self.first_swing)
    }

    fn __repr__(&self) -> String {
        let g = &self.inner;
        let speed = g.max_speed.map_or("None".to_string(), |v| v.to_string());
        format!(
            "GoalCommand(x={}, y={}, yaw={}, step_time={}, max_speed={speed}, first_swing='{}')",
            g.x,
            g.y,
            g.yaw,
            g.step_time,
            side_name(self.first_swing)
        )
    }
}
