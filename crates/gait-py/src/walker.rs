//! `gait.Walker`: the online walker (`gait_core::walker`), commands at any moment and the next
//! samples as numpy arrays.

use gait_core::command::Command;
use gait_core::stage1::Phase;
use gait_core::walker::Walker as CoreWalker;
use std::sync::{Mutex, MutexGuard};

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{count, describe};
use crate::errors::{core_error, parameter_error};
use crate::generator::Generator;
use crate::pattern::Pattern;
use crate::regen::ConnectionPoint;
use crate::robot::Robot;

/// The online walker: the pattern being executed, a cursor in it, and commands that change
/// at any moment (a `gait.VelocityCommand`, a `gait.GoalCommand` or a `gait.WalkCommand`).
#[pyclass(frozen, module = "gait", name = "Walker")]
pub struct Walker {
    /// The core walker; one call at a time uses it (the lock is held for the call, the GIL
    /// released).
    inner: Mutex<CoreWalker>,
    robot: Py<Robot>,
}

/// `values` (`n * width`, row-major) as an `(n, width)` array.
fn rows<'py>(py: Python<'py>, values: &[f64], width: usize) -> PyResult<Bound<'py, PyAny>> {
    let n = values.len() / width.max(1);
    Ok(PyArray1::from_slice(py, values)
        .reshape([n, width])?
        .into_any())
}

fn phase_code(p: Phase) -> u8 {
    match p {
        Phase::DoubleSupport => 0,
        Phase::LeftSupport => 1,
        Phase::RightSupport => 2,
    }
}

impl Walker {
    fn command(context: &str, command: &Bound<'_, PyAny>) -> PyResult<Command> {
        Generator::command(context, command)
    }

    /// The core walker (a call that panicked leaves it usable: its state is whole between
    /// calls).
    fn core(&self) -> MutexGuard<'_, CoreWalker> {
        self.inner
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
}

#[pymethods]
impl Walker {
    #[new]
    #[pyo3(signature = (generator, initial))]
    fn new(
        py: Python<'_>,
        generator: &Bound<'_, PyAny>,
        initial: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        const C: &str = "Walker";
        let generator = generator.cast::<Generator>().map_err(|_| {
            parameter_error(format!(
                "{C}: generator must be a gait.Generator, got {}",
                describe(generator)
            ))
        })?;
        let command = Self::command(C, initial)?;
        let (core, robot) = generator.get().shared(py);
        let inner = py
            .detach(move || CoreWalker::new(core, &command))
            .map_err(|e| core_error(C, e))?;
        Ok(Walker {
            inner: Mutex::new(inner),
            robot,
        })
    }

    /// Walks `command` from now on: regenerates from the earliest admissible connection at or
    /// after the cursor (a later one is listed in the pattern's adjustments) and returns it.
    fn set_command(&self, py: Python<'_>, command: &Bound<'_, PyAny>) -> PyResult<ConnectionPoint> {
        const C: &str = "Walker.set_command";
        let command = Self::command(C, command)?;
        let cp = py
            .detach(|| self.core().set_command(&command))
            .map_err(|e| core_error(C, e))?;
        Ok(ConnectionPoint { inner: cp })
    }

    /// Asks for the quickest stop (the speed ramps down, the walk ends standing); returns
    /// the connection, or None where the walk ends with the stop the executed pattern
    /// already has.
    fn stop(&self, py: Python<'_>) -> PyResult<Option<ConnectionPoint>> {
        let cp = py
            .detach(|| self.core().stop())
            .map_err(|e| core_error("Walker.stop", e))?;
        Ok(cp.map(|inner| ConnectionPoint { inner }))
    }

    /// The next `n` samples (fewer at the end of the walk) as a dict of new numpy arrays:
    /// `t` `(n,)`, `q` `(n, nq)`, `v` and `a` `(n, nv)`, `zmp_reference` `(n, 2)`,
    /// `left_foot` and `right_foot` `(n, 3)`, `phase` `(n,)` (0 double support, 1 left
    /// support, 2 right support). Only these samples are copied.
    fn advance<'py>(&self, py: Python<'py>, n: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        const C: &str = "Walker.advance";
        let n = count(C, "n", n)?;
        // The lock is taken without the GIL for the work, then again with it to copy: a
        // lock held across the GIL's release and re-acquisition could deadlock with a thread
        // that holds the GIL and waits for the lock.
        let range = py
            .detach(|| self.core().advance(n).map(|s| s.range))
            .map_err(|e| core_error(C, e))?;
        let walker = self.core();
        let p = walker.pattern();
        let (nq, nv) = (p.nq, p.nv);
        let r = range.clone();
        let d = PyDict::new(py);
        d.set_item("t", PyArray1::from_slice(py, &p.t()[r.clone()]))?;
        d.set_item("q", rows(py, &p.q[r.start * nq..r.end * nq], nq)?)?;
        d.set_item("v", rows(py, &p.v[r.start * nv..r.end * nv], nv)?)?;
        d.set_item("a", rows(py, &p.a[r.start * nv..r.end * nv], nv)?)?;
        let flat2: Vec<f64> = p.zmp_reference()[r.clone()]
            .iter()
            .flatten()
            .copied()
            .collect();
        d.set_item("zmp_reference", rows(py, &flat2, 2)?)?;
        for (name, feet) in [("left_foot", p.left_foot()), ("right_foot", p.right_foot())] {
            let flat: Vec<f64> = feet[r.clone()]
                .iter()
                .flat_map(|f| [f.x, f.y, f.z])
                .collect();
            d.set_item(name, rows(py, &flat, 3)?)?;
        }
        let phase: Vec<u8> = p.phase()[r].iter().map(|&ph| phase_code(ph)).collect();
        d.set_item("phase", PyArray1::from_vec(py, phase))?;
        Ok(d)
    }

    /// The next sample `advance` hands out.
    #[getter]
    fn cursor(&self) -> usize {
        self.core().cursor()
    }

    /// The connection sample of every regeneration so far, in order (the joins).
    #[getter]
    fn connections(&self) -> Vec<usize> {
        self.core().connections().to_vec()
    }

    /// Whether every sample has been handed out (the walk has ended standing).
    #[getter]
    fn finished(&self) -> bool {
        self.core().finished()
    }

    /// Samples of the pattern being executed.
    fn __len__(&self) -> usize {
        self.core().pattern().len()
    }

    /// A copy of the pattern being executed (every sample, the handed-out ones and those
    /// planned; copies the whole pattern).
    fn pattern(&self, py: Python<'_>) -> PyResult<Pattern> {
        let copy = {
            let mut walker = self.core();
            walker
                .settle()
                .map_err(|e| core_error("Walker.pattern", e))?;
            walker.pattern().clone()
        };
        Pattern::new(py, copy, self.robot.clone_ref(py))
    }

    fn __repr__(&self) -> String {
        let w = self.core();
        format!(
            "Walker(cursor={}, samples={})",
            w.cursor(),
            w.pattern().len()
        )
    }
}
