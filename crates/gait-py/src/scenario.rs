//! `gait.Scenario`: a scenario file (`gait_core::scenario`): a base walk and the
//! regenerations applied to it.

use std::path::PathBuf;

use gait_core::command::WalkCommand as CoreWalkCommand;
use gait_core::scenario::Scenario as CoreScenario;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::command::WalkCommand;
use crate::convert::describe;
use crate::errors::{core_error, parameter_error};
use crate::generator::Generator;
use crate::pattern::Pattern;
use crate::regen::{connection_repr, Connection};

/// A scenario: a base walk from standing and regenerations, each applied to the pattern
/// before it. Validated when loaded; immutable.
#[pyclass(frozen, module = "gait", name = "Scenario")]
pub struct Scenario {
    inner: CoreScenario,
    /// The base walk's command.
    command: CoreWalkCommand,
    /// Each regeneration's command, its `first_swing` resolved as far as the file allows.
    regenerations: Vec<CoreWalkCommand>,
    /// Where it was read from (`None` for text).
    path: Option<PathBuf>,
}

impl Scenario {
    /// Wraps `inner`, validated by the core when it was parsed; resolves the commands.
    fn new(inner: CoreScenario, path: Option<PathBuf>, context: &str) -> PyResult<Self> {
        let invalid = |e: gait_core::Error| core_error(context, e);
        let command = inner.base_command().map_err(invalid)?;
        let regenerations = (0..inner.regenerate.len())
            .map(|i| inner.regeneration_command(i).map_err(invalid))
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Scenario {
            inner,
            command,
            regenerations,
            path,
        })
    }
}

#[pymethods]
impl Scenario {
    /// Loads a scenario file; a bare name such as `"sudden_stop"` loads a bundled scenario.
    #[staticmethod]
    fn load(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Scenario> {
        const C: &str = "Scenario.load";
        let resolved: PathBuf = py
            .import("gait._scenarios")?
            .getattr("resolve_scenario")?
            .call1((path,))?
            .extract()?;
        let inner = CoreScenario::load(&resolved).map_err(|e| core_error(C, e))?;
        Scenario::new(inner, Some(resolved), C)
    }

    /// Parses a scenario from TOML text (the format of `scenarios/README.md`).
    #[staticmethod]
    fn from_toml(text: &Bound<'_, PyAny>) -> PyResult<Scenario> {
        const C: &str = "Scenario.from_toml";
        let text: String = text.extract().map_err(|_| {
            parameter_error(format!("{C}: text must be a str, got {}", describe(text)))
        })?;
        let inner = CoreScenario::from_toml_str(&text).map_err(|e| core_error(C, e))?;
        Scenario::new(inner, None, C)
    }

    /// Names of the bundled scenarios.
    #[staticmethod]
    fn bundled(py: Python<'_>) -> PyResult<Vec<String>> {
        py.import("gait._scenarios")?
            .getattr("bundled_scenarios")?
            .call0()?
            .extract()
    }

    /// Its name.
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// What it shows.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// The file it was read from, or `None`.
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// The base walk's command (from standing).
    #[getter]
    fn command(&self) -> WalkCommand {
        WalkCommand {
            inner: self.command.clone(),
        }
    }

    /// The regenerations in order, as `(label, connection, command)`.
    #[getter]
    fn regenerations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let items = self
            .inner
            .regenerate
            .iter()
            .zip(&self.regenerations)
            .map(|(r, command)| {
                (
                    r.label.clone(),
                    Connection {
                        inner: r.connection,
                    },
                    WalkCommand {
                        inner: command.clone(),
                    },
                )
            })
            .collect::<Vec<_>>();
        PyList::new(py, items)
    }

    /// Generates the base walk (label `'base'`) and every regeneration in order, each from the
    /// pattern before it: `{label: pattern}` in that order. The GIL is released while it runs.
    fn run<'py>(
        &self,
        py: Python<'py>,
        generator: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        const C: &str = "Scenario.run";
        let generator = generator.cast::<Generator>().map_err(|_| {
            parameter_error(format!(
                "{C}: generator must be a gait.Generator, got {}",
                describe(generator)
            ))
        })?;
        let generator = generator.get();
        let scenario = &self.inner;
        let patterns = generator
            .with_core(py, move |g| Ok(scenario.run(g)?))
            .map_err(|e| core_error(&format!("{C} '{}'", scenario.name), e.0))?;
        let out = PyDict::new(py);
        for (label, pattern) in patterns {
            out.set_item(
                label,
                Pattern::new(py, pattern, generator.robot_object(py))?,
            )?;
        }
        Ok(out)
    }

    fn __repr__(&self) -> String {
        let regens: Vec<String> = self
            .inner
            .regenerate
            .iter()
            .map(|r| format!("'{}' at {}", r.label, connection_repr(r.connection)))
            .collect();
        format!(
            "Scenario('{}', {} steps{}{})",
            self.inner.name,
            self.command.steps.len(),
            if regens.is_empty() {
                ""
            } else {
                ", regenerations: "
            },
            regens.join(", ")
        )
    }
}
