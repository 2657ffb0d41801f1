//! `gait.Step` and `gait.WalkCommand`: frozen wrappers of the core walking command.

use gait_core::command::{
    CommandError, Side, StepCommand, WalkCommand as CoreWalkCommand, MAX_STEPS,
};
use pyo3::prelude::*;

use crate::convert::{count, describe, real, real_or, side_name, side_or};
use crate::errors::parameter_error;

/// One step of a walking command.
#[pyclass(frozen, eq, module = "gait", name = "Step")]
#[derive(Clone, PartialEq)]
pub struct Step {
    pub inner: StepCommand,
}

#[pymethods]
impl Step {
    #[new]
    #[pyo3(
        signature = (*, length, width, apex_velocity, apex_offset = None, lateral_target = None, turn = None),
        text_signature = "(*, length, width, apex_velocity, apex_offset=0.0, lateral_target=None, turn=0.0)"
    )]
    // The defaults shown in the signature are `StepCommand::default()`'s; the values used are.
    fn new(
        length: &Bound<'_, PyAny>,
        width: &Bound<'_, PyAny>,
        apex_velocity: &Bound<'_, PyAny>,
        apex_offset: Option<&Bound<'_, PyAny>>,
        lateral_target: Option<&Bound<'_, PyAny>>,
        turn: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const C: &str = "Step";
        let lateral_target = match lateral_target {
            Some(o) if !o.is_none() => Some(real(C, "lateral_target", o, "m")?),
            _ => None,
        };
        let d = StepCommand::default();
        let inner = StepCommand::new(
            real(C, "length", length, "m")?,
            real(C, "width", width, "m")?,
            real(C, "apex_velocity", apex_velocity, "m/s")?,
        )
        .with_apex_offset(real_or(C, "apex_offset", apex_offset, "m", d.apex_offset)?)
        .with_lateral_target(lateral_target.or(d.lateral_target))
        .with_turn(real_or(C, "turn", turn, "rad", d.turn)?);
        inner.validate(0).map_err(|e| match e {
            CommandError::Step {
                name, value, range, ..
            } => parameter_error(format!(
                "{C}: {name} = {value} is invalid: expected {range}"
            )),
            CommandError::Contradiction {
                name,
                value,
                other,
                other_value,
                rule,
                ..
            } => parameter_error(format!(
                "{C}: {name} = {value} and {other} = {other_value} contradict: {rule}"
            )),
            e => parameter_error(format!("{C}: {e}")),
        })?;
        Ok(Step { inner })
    }

    /// Signed distance from the previous foot along its heading (m; negative: backward).
    #[getter]
    fn length(&self) -> f64 {
        self.inner.length
    }

    /// Lateral distance from the previous foot, across its heading (m).
    #[getter]
    fn width(&self) -> f64 {
        self.inner.width
    }

    /// Yaw of this foot relative to the previous support foot (rad, counter-clockwise).
    #[getter]
    fn turn(&self) -> f64 {
        self.inner.turn
    }

    /// CoM velocity along `x` at the apex over this foot (m/s).
    #[getter]
    fn apex_velocity(&self) -> f64 {
        self.inner.apex_velocity
    }

    /// World-`x` position of the apex relative to the foot (m).
    #[getter]
    fn apex_offset(&self) -> f64 {
        self.inner.apex_offset
    }

    /// World `y` of the CoM at the exchange onto this foot (m), or `None` (the walking line).
    #[getter]
    fn lateral_target(&self) -> Option<f64> {
        self.inner.lateral_target
    }

    fn __repr__(&self) -> String {
        step_repr(&self.inner)
    }
}

fn step_repr(s: &StepCommand) -> String {
    let mut text = format!(
        "Step(length={}, width={}, apex_velocity={}",
        s.length, s.width, s.apex_velocity
    );
    if s.apex_offset != 0.0 {
        text += &format!(", apex_offset={}", s.apex_offset);
    }
    if let Some(y) = s.lateral_target {
        text += &format!(", lateral_target={y}");
    }
    if s.turn != 0.0 {
        text += &format!(", turn={}", s.turn);
    }
    text + ")"
}

/// A walk from standing to standing: the steps in order and the foot that swings first.
#[pyclass(frozen, eq, module = "gait", name = "WalkCommand")]
#[derive(Clone, PartialEq)]
pub struct WalkCommand {
    pub inner: CoreWalkCommand,
}

#[pymethods]
impl WalkCommand {
    #[new]
    #[pyo3(
        signature = (steps, *, first_swing = None),
        text_signature = "(steps, *, first_swing='right')"
    )]
    fn new(steps: &Bound<'_, PyAny>, first_swing: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        const C: &str = "WalkCommand";
        let first_swing = side_or(C, "first_swing", first_swing, Side::Right)?;
        let iter = steps.try_iter().map_err(|_| {
            parameter_error(format!(
                "{C}: steps must be a sequence of gait.Step, got {}",
                describe(steps)
            ))
        })?;
        let mut out = Vec::new();
        for (i, item) in iter.enumerate() {
            let item = item?;
            let step = item.cast::<Step>().map_err(|_| {
                parameter_error(format!(
                    "{C}: steps[{i}] must be a gait.Step, got {}",
                    describe(&item)
                ))
            })?;
            out.push(step.get().inner);
        }
        Ok(WalkCommand {
            inner: CoreWalkCommand {
                first_swing,
                steps: out,
            },
        })
    }

    /// `steps` identical steps on the walking line.
    #[staticmethod]
    #[pyo3(
        signature = (*, steps, step_length, step_width, apex_velocity, first_swing = None),
        text_signature = "(*, steps, step_length, step_width, apex_velocity, first_swing='right')"
    )]
    fn uniform(
        steps: &Bound<'_, PyAny>,
        step_length: &Bound<'_, PyAny>,
        step_width: &Bound<'_, PyAny>,
        apex_velocity: &Bound<'_, PyAny>,
        first_swing: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const C: &str = "WalkCommand.uniform";
        let n = count(C, "steps", steps)?;
        // Refuse an absurd count before allocating (the core's one limit).
        if n > MAX_STEPS {
            return Err(parameter_error(format!(
                "{C}: steps = {n} is unreasonably large; expected at most {MAX_STEPS} \
                 (gait_core::command::MAX_STEPS)"
            )));
        }
        let step = StepCommand::new(
            real(C, "step_length", step_length, "m")?,
            real(C, "step_width", step_width, "m")?,
            real(C, "apex_velocity", apex_velocity, "m/s")?,
        );
        Ok(WalkCommand {
            inner: CoreWalkCommand {
                first_swing: side_or(C, "first_swing", first_swing, Side::Right)?,
                steps: vec![step; n],
            },
        })
    }

    /// The steps, in order.
    #[getter]
    fn steps(&self) -> Vec<Step> {
        self.inner
            .steps
            .iter()
            .map(|&inner| Step { inner })
            .collect()
    }

    /// The foot that swings first, `'left'` or `'right'`.
    #[getter]
    fn first_swing(&self) -> &'static str {
        side_name(self.inner.first_swing)
    }

    fn __len__(&self) -> usize {
        self.inner.steps.len()
    }

    fn __repr__(&self) -> String {
        let steps = &self.inner.steps;
        let swing = side_name(self.inner.first_swing);
        if let Some(first) = steps.first() {
            let plain = first.apex_offset == 0.0 && first.lateral_target.is_none();
            if plain && steps.iter().all(|s| s == first) {
                return format!(
                    "WalkCommand.uniform(steps={}, step_length={}, step_width={}, apex_velocity={}, first_swing='{swing}')",
                    steps.len(),
                    first.length,
                    first.width,
                    first.apex_velocity
                );
            }
        }
        let shown: Vec<String> = if steps.len() <= 4 {
            steps.iter().map(step_repr).collect()
        } else {
            vec![
                step_repr(&steps[0]),
                step_repr(&steps[1]),
                format!("... {} more", steps.len() - 3),
                step_repr(&steps[steps.len() - 1]),
            ]
        };
        format!("WalkCommand([{}], first_swing='{swing}')", shown.join(", "))
    }
}
