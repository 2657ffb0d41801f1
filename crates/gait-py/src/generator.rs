//! `gait.Generator`: the two-stage generator for one robot.
//!
//! The core generator is immutable and `Sync` (`gait_core::generator`): the binding shares it
//! in an `Arc`, and every call runs with a workspace of its own, taken from a small pool and
//! given back after (the pool's lock is held only to take or return one, never during the
//! work). Calls on one `Generator` therefore run in parallel (the GIL is released while
//! generating). A call that panics (a bug) drops its workspace; nothing is left poisoned.

use std::sync::{Arc, Mutex};

use gait_core::filter::{FilterConfig, FilterError};
use gait_core::generator::{
    Generator as CoreGenerator, GeneratorConfig, Pattern as CorePattern, Workspace,
};
use gait_core::preview::PreviewError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::command::WalkCommand;
use crate::convert::{boolean_or, count_or, describe, real_or};
use crate::errors::{core_error, parameter_error, GaitPyError};
use crate::goal::GoalCommand;
use crate::pattern::Pattern;
use crate::regen::{connection_from, ConnectionPoint};
use crate::robot::Robot;
use crate::velocity::VelocityCommand;

/// Workspaces kept for reuse: one per thread that calls at once is enough for a few threads;
/// more are made on demand and dropped when the pool is full.
const POOL: usize = 4;

/// The generator of walking patterns for one robot.
#[pyclass(frozen, module = "gait", name = "Generator")]
pub struct Generator {
    robot: Py<Robot>,
    inner: Arc<CoreGenerator>,
    pool: Mutex<Vec<Workspace>>,
    /// The buffer sizes of this generator's patterns, which an `out=` pattern must have.
    room: Room,
}

/// The buffer sizes of a pattern, measured on it: samples, footsteps and pass statistics.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Debug)]
struct Room {
    samples: usize,
    footsteps: usize,
    passes: usize,
}

impl Room {
    fn of(p: &CorePattern) -> Room {
        Room {
            samples: p.stage1.t.capacity(),
            footsteps: p.stage1.footsteps.capacity(),
            passes: p.passes.capacity(),
        }
    }

    fn holds(&self, need: &Room) -> bool {
        self.samples >= need.samples
            && self.footsteps >= need.footsteps
            && self.passes >= need.passes
    }
}

/// The core pattern behind `core` for writing: in place when nothing else shares it (no numpy
/// view, no call reading it), else fresh buffers of `g` (the sharers keep the old ones).
fn writable<'a>(g: &CoreGenerator, core: &'a mut Arc<CorePattern>) -> &'a mut CorePattern {
    if Arc::get_mut(core).is_none() {
        *core = Arc::new(g.new_pattern());
    }
    // Unique now: no copy is made.
    Arc::make_mut(core)
}

impl Generator {
    /// Runs `f` on the core generator with the GIL released.
    pub fn with_core<R: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&CoreGenerator) -> Result<R, GaitPyError> + Send,
    ) -> Result<R, GaitPyError> {
        let inner = &*self.inner;
        py.detach(move || f(inner))
    }

    /// Runs `f` on the core generator and a workspace of the pool, with the GIL released.
    pub fn with_workspace<R: Send>(
        &self,
        py: Python<'_>,
        f: impl FnOnce(&CoreGenerator, &mut Workspace) -> Result<R, GaitPyError> + Send,
    ) -> Result<R, GaitPyError> {
        let (inner, pool) = (&*self.inner, &self.pool);
        py.detach(move || {
            let taken = pool.lock().ok().and_then(|mut p| p.pop());
            let mut ws = taken.unwrap_or_else(|| inner.new_workspace());
            let result = f(inner, &mut ws);
            if let Ok(mut p) = pool.lock() {
                if p.len() < POOL {
                    p.push(ws);
                }
            }
            result
        })
    }

    /// The robot (Python object).
    pub fn robot_object(&self, py: Python<'_>) -> Py<Robot> {
        self.robot.clone_ref(py)
    }

    /// The core pattern of `pattern`, which must be a `gait.Pattern`. Whether this generator
    /// made it (the same robot and configuration) the core checks by the pattern's generator
    /// identity.
    fn own_pattern(&self, context: &str, pattern: &Bound<'_, PyAny>) -> PyResult<Arc<CorePattern>> {
        let pattern = pattern.cast::<Pattern>().map_err(|_| {
            parameter_error(format!(
                "{context}: pattern must be a gait.Pattern, got {}",
                describe(pattern)
            ))
        })?;
        pattern.get().argument(&format!("{context}: pattern"))
    }

    /// `out`, which must be a `gait.Pattern` of this generator's robot and configuration with
    /// this generator's buffer sizes, and its buffers, taken (it is busy until given back).
    fn take_out<'py>(
        &self,
        context: &str,
        out: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, Pattern>, Arc<CorePattern>)> {
        let pattern = out.cast::<Pattern>().map_err(|_| {
            parameter_error(format!(
                "{context}: out must be a gait.Pattern (from Generator.new_pattern() or an \
                 earlier call), got {}",
                describe(out)
            ))
        })?;
        let robot = pattern.get().robot.get().inner.description().name.clone();
        let core = pattern.get().take(&format!("{context}: out"), |p| {
            if p.generator != self.inner.identity() {
                return Err(parameter_error(format!(
                    "{context}: out is a pattern of another generator (robot '{robot}', or \
                     another configuration than this generator's for '{}'); use this \
                     generator's new_pattern()",
                    self.robot.get().inner.description().name
                )));
            }
            let room = Room::of(p);
            if !room.holds(&self.room) {
                let c = self.inner.config();
                return Err(parameter_error(format!(
                    "{context}: out has room for {} samples, {} footsteps and {} passes, this \
                     generator needs {}, {} and {} (max_duration = {} s, max_steps = {}, \
                     max_passes = {}); use this generator's new_pattern()",
                    room.samples,
                    room.footsteps,
                    room.passes,
                    self.room.samples,
                    self.room.footsteps,
                    self.room.passes,
                    c.max_duration,
                    c.max_steps,
                    c.filter.max_passes
                )));
            }
            Ok(())
        })?;
        Ok((pattern.clone(), core))
    }

    /// The core command of `command`, a `gait.WalkCommand`, a `gait.VelocityCommand` or a
    /// `gait.GoalCommand`.
    pub(crate) fn command(
        context: &str,
        command: &Bound<'_, PyAny>,
    ) -> PyResult<gait_core::command::Command> {
        if let Ok(v) = command.cast::<VelocityCommand>() {
            return Ok(v.get().command());
        }
        if let Ok(g) = command.cast::<GoalCommand>() {
            return Ok(g.get().command());
        }
        let walk = command.cast::<WalkCommand>().map_err(|_| {
            parameter_error(format!(
                "{context}: command must be a gait.WalkCommand, a gait.VelocityCommand or a gait.GoalCommand, got {}",
                describe(command)
            ))
        })?;
        Ok(walk.get().inner.clone().into())
    }

    /// The shared core generator and the robot (for `gait.Walker`).
    pub(crate) fn shared(&self, py: Python<'_>) -> (Arc<CoreGenerator>, Py<Robot>) {
        (Arc::clone(&self.inner), self.robot.clone_ref(py))
    }
}

#[pymethods]
impl Generator {
    #[new]
    #[pyo3(signature = (
        robot, *, dt = None, swing_height = None, double_support = None,
        zmp_filter_window = None, rest_time = None, preview_horizon = None, qe = None,
        qx = None, r = None, tolerance = None, max_passes = None, max_duration = None,
        max_steps = None, strict = None, join_fix = None, evaluate_unfiltered = None,
        intermediate_spacing = None, correction_r = None,
    ),
    text_signature = "(robot, *, dt=0.01, swing_height=0.05, double_support=0.1, \
        zmp_filter_window=0.1, rest_time=1.6, preview_horizon=1.6, qe=1.0, qx=0.0, r=1e-06, \
        tolerance=0.001, max_passes=10, max_duration=40.0, max_steps=64, strict=False, join_fix=True, \
        evaluate_unfiltered=True, intermediate_spacing=0.0, correction_r=1e-08)")]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        robot: &Bound<'_, PyAny>,
        dt: Option<&Bound<'_, PyAny>>,
        swing_height: Option<&Bound<'_, PyAny>>,
        double_support: Option<&Bound<'_, PyAny>>,
        zmp_filter_window: Option<&Bound<'_, PyAny>>,
        rest_time: Option<&Bound<'_, PyAny>>,
        preview_horizon: Option<&Bound<'_, PyAny>>,
        qe: Option<&Bound<'_, PyAny>>,
        qx: Option<&Bound<'_, PyAny>>,
        r: Option<&Bound<'_, PyAny>>,
        tolerance: Option<&Bound<'_, PyAny>>,
        max_passes: Option<&Bound<'_, PyAny>>,
        max_duration: Option<&Bound<'_, PyAny>>,
        max_steps: Option<&Bound<'_, PyAny>>,
        strict: Option<&Bound<'_, PyAny>>,
        join_fix: Option<&Bound<'_, PyAny>>,
        evaluate_unfiltered: Option<&Bound<'_, PyAny>>,
        intermediate_spacing: Option<&Bound<'_, PyAny>>,
        correction_r: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        const C: &str = "Generator";
        let robot = robot.cast::<Robot>().map_err(|_| {
            parameter_error(format!(
                "{C}: robot must be a gait.Robot (gait.Robot.load(...)), got {}",
                describe(robot)
            ))
        })?;
        let d = GeneratorConfig::default();
        let f = d.filter;
        let config = GeneratorConfig {
            dt: real_or(C, "dt", dt, "s", d.dt)?,
            swing_height: real_or(C, "swing_height", swing_height, "m", d.swing_height)?,
            double_support: real_or(C, "double_support", double_support, "s", d.double_support)?,
            zmp_filter_window: real_or(
                C,
                "zmp_filter_window",
                zmp_filter_window,
                "s",
                d.zmp_filter_window,
            )?,
            rest_time: real_or(C, "rest_time", rest_time, "s", d.rest_time)?,
            filter: FilterConfig {
                horizon: real_or(C, "preview_horizon", preview_horizon, "s", f.horizon)?,
                qe: real_or(C, "qe", qe, "weight", f.qe)?,
                qx: real_or(C, "qx", qx, "weight", f.qx)?,
                r: real_or(C, "r", r, "weight", f.r)?,
                correction_r: real_or(C, "correction_r", correction_r, "weight", f.correction_r)?,
                tolerance: real_or(C, "tolerance", tolerance, "m", f.tolerance)?,
                max_passes: count_or(C, "max_passes", max_passes, f.max_passes)?,
                preview_sum: f.preview_sum,
                join_fix: boolean_or(C, "join_fix", join_fix, f.join_fix)?,
                evaluate_unfiltered: boolean_or(
                    C,
                    "evaluate_unfiltered",
                    evaluate_unfiltered,
                    f.evaluate_unfiltered,
                )?,
                intermediate_spacing: real_or(
                    C,
                    "intermediate_spacing",
                    intermediate_spacing,
                    "s",
                    f.intermediate_spacing,
                )?,
            },
            max_duration: real_or(C, "max_duration", max_duration, "s", d.max_duration)?,
            max_steps: count_or(C, "max_steps", max_steps, d.max_steps)?,
            strict: boolean_or(C, "strict", strict, d.strict)?,
            swing_limits: d.swing_limits,
        };
        // The core checks every limit (GeneratorConfig::MAX_SAMPLES, MAX_STEPS,
        // FilterConfig::MAX_PASSES, the range of dt) before it allocates anything.
        let shared = Arc::clone(&robot.get().inner);
        let (inner, room) = py
            .detach(move || {
                let g = CoreGenerator::with_shared(shared, config)?;
                // Measured once on a pattern the generator makes (allocates, as construction
                // does): what an `out=` pattern must hold.
                let room = Room::of(&g.new_pattern());
                Ok::<_, gait_core::Error>((g, room))
            })
            .map_err(|e| core_error(C, keyword_names(e)))?;
        Ok(Generator {
            robot: robot.clone().unbind(),
            inner: Arc::new(inner),
            pool: Mutex::new(Vec::with_capacity(POOL)),
            room,
        })
    }

    /// An empty pattern with this generator's buffers, to generate into (`out=`).
    fn new_pattern(&self, py: Python<'_>) -> PyResult<Pattern> {
        let inner = &*self.inner;
        let core = py.detach(move || inner.new_pattern());
        Pattern::new(py, core, self.robot.clone_ref(py))
    }

    /// Generates the pattern of `command` (stage 1, then the dynamics filter), into `out`'s
    /// buffers if given (then returns `out`). The GIL is released while it runs.
    #[pyo3(signature = (command, *, out = None))]
    fn generate(
        &self,
        py: Python<'_>,
        command: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<Pattern>> {
        const C: &str = "Generator.generate";
        let command = Self::command(C, command)?;
        let Some(out) = out.filter(|o| !o.is_none()) else {
            let pattern = self.with_workspace(py, move |g, ws| {
                let mut pattern = g.new_pattern();
                g.generate_into(ws, &command, &mut pattern)?;
                Ok(pattern)
            })?;
            return Py::new(py, Pattern::new(py, pattern, self.robot.clone_ref(py))?);
        };
        let (out, mut core) = self.take_out(C, out)?;
        let result = self.with_workspace(py, |g, ws| {
            Ok(g.generate_into(ws, &command, writable(g, &mut core))?)
        });
        out.get().put(core, result.is_ok());
        result?;
        Ok(out.unbind())
    }

    /// Regenerates `pattern` from the connection `at` (a time in seconds or a
    /// `gait.Connection`) with `command`, the walk from the step in progress on (paper
    /// section 5; `gait_core::regen`). The GIL is released while it runs.
    #[pyo3(signature = (pattern, at, command, *, out = None))]
    fn regenerate(
        &self,
        py: Python<'_>,
        pattern: &Bound<'_, PyAny>,
        at: &Bound<'_, PyAny>,
        command: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<Pattern>> {
        const C: &str = "Generator.regenerate";
        let old = self.own_pattern(C, pattern)?;
        let at = connection_from(C, at)?;
        let command = Self::command(C, command)?;
        let Some(out) = out.filter(|o| !o.is_none()) else {
            let pattern = self
                .with_workspace(py, move |g, ws| {
                    let mut pattern = g.new_pattern();
                    g.regenerate_into(ws, &old, at, &command, &mut pattern)?;
                    Ok(pattern)
                })
                .map_err(|e| core_error(C, e.0))?;
            return Py::new(py, Pattern::new(py, pattern, self.robot.clone_ref(py))?);
        };
        // `out` may be `pattern` itself: `old` shares its buffers, so it gets fresh ones.
        let (out, mut core) = self.take_out(C, out)?;
        let result = self.with_workspace(py, |g, ws| {
            Ok(g.regenerate_into(ws, &old, at, &command, writable(g, &mut core))?)
        });
        drop(old);
        out.get().put(core, result.is_ok());
        result.map_err(|e| core_error(C, e.0))?;
        Ok(out.unbind())
    }

    /// Resolves the connection `at` on `pattern`: the first regenerated sample, the foot in
    /// the air and the step in progress. Raises like `regenerate` for a connection that
    /// cannot be used.
    fn connection_point(
        &self,
        py: Python<'_>,
        pattern: &Bound<'_, PyAny>,
        at: &Bound<'_, PyAny>,
    ) -> PyResult<ConnectionPoint> {
        const C: &str = "Generator.connection_point";
        let old = self.own_pattern(C, pattern)?;
        let at = connection_from(C, at)?;
        let inner = self
            .with_core(py, move |g| Ok(g.connection_point(&old, at)?))
            .map_err(|e| core_error(C, e.0))?;
        Ok(ConnectionPoint { inner })
    }

    /// The robot.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<Robot> {
        self.robot.clone_ref(py)
    }

    /// The configuration as keyword arguments: `Generator(robot, **g.config)` is a copy.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = self.inner.config();
        let d = PyDict::new(py);
        d.set_item("dt", c.dt)?;
        d.set_item("swing_height", c.swing_height)?;
        d.set_item("double_support", c.double_support)?;
        d.set_item("zmp_filter_window", c.zmp_filter_window)?;
        d.set_item("rest_time", c.rest_time)?;
        d.set_item("preview_horizon", c.filter.horizon)?;
        d.set_item("qe", c.filter.qe)?;
        d.set_item("qx", c.filter.qx)?;
        d.set_item("r", c.filter.r)?;
        d.set_item("tolerance", c.filter.tolerance)?;
        d.set_item("max_passes", c.filter.max_passes)?;
        d.set_item("max_duration", c.max_duration)?;
        d.set_item("max_steps", c.max_steps)?;
        d.set_item("strict", c.strict)?;
        d.set_item("join_fix", c.filter.join_fix)?;
        d.set_item("evaluate_unfiltered", c.filter.evaluate_unfiltered)?;
        d.set_item("intermediate_spacing", c.filter.intermediate_spacing)?;
        d.set_item("correction_r", c.filter.correction_r)?;
        Ok(d)
    }

    /// Sampling period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.config().dt
    }

    fn __repr__(&self) -> String {
        let c = self.inner.config();
        format!(
            "Generator('{}', dt={}, tolerance={}, max_passes={}, strict={})",
            self.robot.get().inner.description().name,
            c.dt,
            c.filter.tolerance,
            c.filter.max_passes,
            if c.strict { "True" } else { "False" }
        )
    }
}

/// A construction error with the core's field names in the keywords' names: the core calls the
/// preview horizon `horizon` (`FilterConfig::horizon`), the constructor `preview_horizon`.
fn keyword_names(e: gait_core::Error) -> gait_core::Error {
    let rename = |p: PreviewError| match p {
        PreviewError::Parameter {
            name: "horizon",
            value,
            expected,
        } => PreviewError::Parameter {
            name: "preview_horizon",
            value,
            expected,
        },
        other => other,
    };
    match e {
        gait_core::Error::Preview(p) => gait_core::Error::Preview(rename(p)),
        gait_core::Error::Filter(FilterError::Preview(p)) => {
            gait_core::Error::Filter(FilterError::Preview(rename(p)))
        }
        other => other,
    }
}
