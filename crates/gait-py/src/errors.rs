//! The Python exception hierarchy and the mapping of `gait_core` errors onto it.
//!
//! ```text
//! GaitError(Exception)
//! ├── ModelError                      the robot model or description
//! │   ├── ModelNotFoundError(FileNotFoundError)
//! │   └── InvalidModelError(ValueError)
//! ├── ParameterError(ValueError)      a parameter, shape, dtype or value passed in
//! ├── PlanError(ValueError)           the walking command cannot be planned
//! │   └── IkError                     a pose the legs cannot reach
//! ├── ConvergenceError                the filter missed its tolerance (strict mode only)
//! ├── ScenarioError                   a scenario file
//! │   ├── ScenarioNotFoundError(FileNotFoundError)
//! │   └── InvalidScenarioError(ValueError)
//! └── OutputError(OSError)            a file (MCAP) cannot be written
//! ```
//!
//! The classes are made once at import with `type(name, bases, {})`, so that they can derive
//! from both `GaitError` and the matching built-in exception (pyo3's `create_exception!` takes
//! one base), and kept in a `PyOnceLock`: raising one reads the stored class, it does not look
//! it up in the module by name.

use gait_core::filter::FilterError;
use gait_core::multibody::StateError;
use gait_core::regen::RegenError;
use gait_core::robot::ModelError;
use gait_core::scenario::ScenarioError;
use gait_core::stage1::PlanError;
use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

/// Names of the exception classes, in creation order, with their bases.
const HIERARCHY: &[(&str, &[&str])] = &[
    ("GaitError", &["Exception"]),
    ("ModelError", &["GaitError"]),
    ("ModelNotFoundError", &["ModelError", "FileNotFoundError"]),
    ("InvalidModelError", &["ModelError", "ValueError"]),
    ("ParameterError", &["GaitError", "ValueError"]),
    ("PlanError", &["GaitError", "ValueError"]),
    ("IkError", &["PlanError"]),
    ("ConvergenceError", &["GaitError"]),
    ("ScenarioError", &["GaitError"]),
    (
        "ScenarioNotFoundError",
        &["ScenarioError", "FileNotFoundError"],
    ),
    ("InvalidScenarioError", &["ScenarioError", "ValueError"]),
    ("OutputError", &["GaitError", "OSError"]),
];

/// The classes of [`HIERARCHY`], in its order, made once by [`register`].
static CLASSES: PyOnceLock<Vec<Py<PyType>>> = PyOnceLock::new();

/// Creates the exception classes (once per process) and adds them to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    if CLASSES.get(py).is_none() {
        let made = make_classes(py)?;
        // Another initialisation may have made them first: the first set stays.
        let _ = CLASSES.set(py, made);
    }
    if let Some(classes) = CLASSES.get(py) {
        for ((name, _), cls) in HIERARCHY.iter().zip(classes) {
            m.add(*name, cls.bind(py))?;
        }
    }
    Ok(())
}

fn make_classes(py: Python<'_>) -> PyResult<Vec<Py<PyType>>> {
    let type_fn = py.import("builtins")?.getattr("type")?;
    let mut made: Vec<Py<PyType>> = Vec::with_capacity(HIERARCHY.len());
    for (name, bases) in HIERARCHY {
        let mut base_objs = Vec::with_capacity(bases.len());
        for base in bases.iter() {
            let obj = match *base {
                "Exception" => py.get_type::<PyException>().into_any(),
                "ValueError" => py.get_type::<PyValueError>().into_any(),
                "FileNotFoundError" => py.get_type::<PyFileNotFoundError>().into_any(),
                "OSError" => py.get_type::<PyOSError>().into_any(),
                // HIERARCHY lists every base before its subclasses.
                local => match index_of(local).and_then(|i| made.get(i)) {
                    Some(cls) => cls.bind(py).clone().into_any(),
                    None => return Err(pyo3::exceptions::PyRuntimeError::new_err(local)),
                },
            };
            base_objs.push(obj);
        }
        let dict = PyDict::new(py);
        dict.set_item("__module__", "gait")?;
        let cls = type_fn.call1((*name, PyTuple::new(py, base_objs)?, dict))?;
        made.push(cls.cast_into::<PyType>()?.unbind());
    }
    Ok(made)
}

/// The position of class `name` in [`HIERARCHY`].
fn index_of(name: &str) -> Option<usize> {
    HIERARCHY.iter().position(|(n, _)| *n == name)
}

/// An exception of class `name` (one of [`HIERARCHY`]; `GaitError` for another name, a bug
/// of the binding) with `message`.
pub fn raise(py: Python<'_>, name: &str, message: String) -> PyErr {
    let i = index_of(name).unwrap_or(0);
    match CLASSES.get(py) {
        Some(classes) => PyErr::from_type(classes[i].bind(py).clone(), message),
        // The module was never initialised: no class to raise.
        None => pyo3::exceptions::PyRuntimeError::new_err(message),
    }
}

/// The local error wrapper (the orphan rule forbids `From<gait_core::Error> for PyErr`).
pub struct GaitPyError(pub gait_core::Error);

impl<E: Into<gait_core::Error>> From<E> for GaitPyError {
    fn from(e: E) -> Self {
        GaitPyError(e.into())
    }
}

impl From<GaitPyError> for PyErr {
    fn from(e: GaitPyError) -> PyErr {
        let class = class_of(&e.0);
        Python::attach(|py| raise(py, class, e.0.to_string()))
    }
}

/// The Python class for a core error.
fn class_of(e: &gait_core::Error) -> &'static str {
    use gait_core::Error as E;
    match e {
        E::Model(ModelError::Io { .. }) => "ModelNotFoundError",
        E::Model(_) => "InvalidModelError",
        // A command field out of its range (or not finite) is a parameter error; a command whose
        // values are each fine but that cannot be walked is a plan error.
        E::Plan(
            PlanError::NotFinite { .. }
            | PlanError::Parameter { .. }
            | PlanError::StepParameter { .. }
            | PlanError::SolesOverlap { .. }
            | PlanError::Command(_)
            | PlanError::ParameterRange { .. }
            | PlanError::LateralTargetTooEarly { .. }
            | PlanError::TooManySamples { .. },
        ) => "ParameterError",
        E::Plan(_) => "PlanError",
        E::Ik(_) => "IkError",
        E::State(gait_core::multibody::StateError::Ik(_)) => "IkError",
        E::Trajectory(gait_core::multibody::TrajectoryError::AtSample {
            error: gait_core::multibody::StateError::Ik(_),
            ..
        }) => "IkError",
        E::Multibody(_) | E::State(_) | E::Trajectory(_) => "ParameterError",
        E::Preview(_) | E::Size(_) => "ParameterError",
        E::Filter(FilterError::AtSample {
            error: StateError::Ik(_) | StateError::Singular { .. },
            ..
        }) => "IkError",
        E::Filter(FilterError::AtSample { .. }) => "PlanError",
        E::Filter(FilterError::NotConverged { .. }) => "ConvergenceError",
        E::Filter(
            FilterError::Parameter { .. } | FilterError::Preview(_) | FilterError::Size(_),
        ) => "ParameterError",
        E::Limit(_) => "ParameterError",
        E::Scenario(ScenarioError::Io { .. }) => "ScenarioNotFoundError",
        E::Scenario(_) => "InvalidScenarioError",
        // The same rule for regenerations: a connection outside the pattern (or not a number)
        // or a pattern from another generator is a bad argument; a connection in a double
        // support, a swing that cannot make it or a plan that does not exist from the state
        // there is an infeasible regeneration.
        E::Regen(RegenError::Plan(p)) => class_of(&E::Plan(*p)),
        E::Regen(
            RegenError::NotFinite { .. }
            | RegenError::BeforeStart { .. }
            | RegenError::AfterEnd { .. }
            | RegenError::NoSuchStep { .. }
            | RegenError::Incompatible { .. }
            | RegenError::OtherGenerator { .. },
        ) => "ParameterError",
        E::Regen(_) => "PlanError",
        _ => "GaitError",
    }
}

/// The Python exception for core error `e`, its message prefixed with `context` (the
/// function that raised it).
pub fn core_error(context: &str, e: impl Into<gait_core::Error>) -> PyErr {
    let e = e.into();
    let class = class_of(&e);
    Python::attach(|py| raise(py, class, format!("{context}: {e}")))
}

/// An exception of class `name` with `message` (for errors raised by the binding itself).
pub fn error(name: &str, message: impl Into<String>) -> PyErr {
    Python::attach(|py| raise(py, name, message.into()))
}

/// A `ParameterError` with `message`.
pub fn parameter_error(message: impl Into<String>) -> PyErr {
    Python::attach(|py| raise(py, "ParameterError", message.into()))
}

/// A velocity or goal command's refused field as `gait.ParameterError`, prefixed with the
/// class `command` (its keyword, value and admissible range).
pub fn command_parameter_error(command: &str, e: gait_core::command::CommandError) -> PyErr {
    use gait_core::command::CommandError;
    match e {
        CommandError::Velocity {
            name,
            value,
            range,
            note,
        }
        | CommandError::Goal {
            name,
            value,
            range,
            note,
        } => parameter_error(format!(
            "{command}: {name} = {value} is invalid: expected {range}{note}"
        )),
        other => parameter_error(format!("{command}: {other}")),
    }
}
