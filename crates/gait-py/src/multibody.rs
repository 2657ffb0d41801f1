//! Bindings of `gait_core::multibody`: conversions and error mapping only.
//!
//! The `Robot` methods `com`, `frame_placement`, `frame_placements`,
//! `centroidal_momentum_rate` and `multibody_zmp` (declared in `robot.rs`) call the helpers
//! here. They take one state (`q` of shape `(nq,)`, `v` and `a` of shape `(nv,)`) or a batch
//! (`(N, nq)`, `(N, nv)`) and return numpy arrays; batches run with the GIL released, on a
//! `Data` of their own. Single states reuse a per-thread `Data` cached for the last robot.

use std::cell::RefCell;
use std::sync::Arc;

use gait_core::multibody::{self as mb, Data, Model, MultibodyError};
use gait_core::robot::Robot as CoreRobot;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};

thread_local! {
    /// The `Data` of single-state calls on this thread, for the robot it was made for (the
    /// `Arc` keeps that robot alive, so the pointer comparison cannot be fooled).
    static SCRATCH: RefCell<Option<(Arc<CoreRobot>, Data)>> = const { RefCell::new(None) };
}

/// Runs `f` on this thread's cached `Data` for `robot`, made on first use.
fn with_scratch<R>(robot: &Arc<CoreRobot>, f: impl FnOnce(&mut Data) -> R) -> R {
    SCRATCH.with(|cell| {
        let mut slot = cell.borrow_mut();
        let fresh = !matches!(&*slot, Some((r, _)) if Arc::ptr_eq(r, robot));
        if fresh {
            *slot = Some((robot.clone(), robot.model().create_data()));
        }
        match slot.as_mut() {
            Some((_, data)) => f(data),
            None => f(&mut robot.model().create_data()),
        }
    })
}
use pyo3::prelude::*;

use crate::errors::{parameter_error, GaitPyError};

/// A float64 input copied out of numpy: its values (row-major) and shape.
pub(crate) struct Input {
    values: Vec<f64>,
    shape: Vec<usize>,
}

/// Converts an array-like to float64 (bools, integers and floats are accepted; other dtypes
/// are a `ParameterError`).
pub(crate) fn input(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Input> {
    let py = obj.py();
    if obj.is_none() {
        return Err(parameter_error(format!(
            "{name} must be a float64 array, got None"
        )));
    }
    if let Ok(dtype) = obj.getattr("dtype") {
        let kind: String = dtype.getattr("kind")?.extract()?;
        if !"biuf".contains(kind.as_str()) {
            return Err(parameter_error(format!(
                "{name} must be a real (float64) array, got dtype {}",
                dtype.str()?
            )));
        }
    }
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("ascontiguousarray", (obj, "float64"))
        .map_err(|e| parameter_error(format!("{name} must be a float64 array-like: {e}")))?;
    let arr: PyReadonlyArrayDyn<'_, f64> = arr.extract()?;
    let values = arr
        .as_slice()
        .map_err(|e| parameter_error(format!("{name}: {e}")))?
        .to_vec();
    Ok(Input {
        values,
        shape: arr.shape().to_vec(),
    })
}

/// The rows of a `(width,)` or `(N, width)` input: `(N, batched)`.
fn rows(x: &Input, name: &str, width: usize) -> PyResult<(usize, bool)> {
    match x.shape.as_slice() {
        [w] if *w == width => Ok((1, false)),
        [n, w] if *w == width => Ok((*n, true)),
        shape => Err(parameter_error(format!(
            "{name} has shape {shape:?}, expected ({width},) or (N, {width})"
        ))),
    }
}

/// Checks `q` (and `v`, `a`) shapes against the model: the batch size and whether batched.
fn state_rows(model: &Model, q: &Input, others: &[(&Input, &str)]) -> PyResult<(usize, bool)> {
    let (n, batched) = rows(q, "q", model.nq())?;
    for (x, name) in others {
        let (m, b) = rows(x, name, model.nv())?;
        if m != n || b != batched {
            return Err(parameter_error(format!(
                "{name} has shape {:?} but q has shape {:?}: give one state or the same number \
                 of rows",
                x.shape, q.shape
            )));
        }
    }
    Ok((n, batched))
}

/// A core error at sample `k` of a batch (or of the single state) as a Python exception.
fn sample_error(e: MultibodyError, k: usize, batched: bool) -> PyErr {
    let err: PyErr = GaitPyError::from(e).into();
    if batched {
        Python::attach(|py| {
            let msg = format!("sample {k}: {}", err.value(py));
            crate::errors::raise(py, "ParameterError", msg)
        })
    } else {
        err
    }
}

/// Runs `f(model, data, k, out_row)` for each sample, with the GIL released for batches.
/// `out_shape` is the shape of one result.
fn run<'py, F>(
    py: Python<'py>,
    robot: &Arc<CoreRobot>,
    n: usize,
    batched: bool,
    out_shape: &[usize],
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(&Model, &mut Data, usize, &mut [f64]) -> Result<(), MultibodyError> + Send + Sync,
{
    let model = robot.model();
    let width: usize = out_shape.iter().product();
    let mut out = vec![0.0; n * width];
    let result = if batched {
        py.detach(|| {
            let mut data = model.create_data();
            for (k, row) in out.chunks_exact_mut(width.max(1)).enumerate() {
                f(model, &mut data, k, row).map_err(|e| (k, e))?;
            }
            Ok(())
        })
    } else {
        with_scratch(robot, |data| {
            f(model, data, 0, &mut out).map_err(|e| (0, e))
        })
    };
    result.map_err(|(k, e)| sample_error(e, k, batched))?;
    let mut shape = Vec::with_capacity(out_shape.len() + 1);
    if batched {
        shape.push(n);
    }
    shape.extend_from_slice(out_shape);
    numpy::PyArray1::from_vec(py, out).reshape(shape)
}

/// Writes a placement as a row-major 4x4 homogeneous matrix.
fn write_pose(pose: &mb::Pose3, out: &mut [f64]) {
    let m = pose.to_homogeneous();
    for r in 0..4 {
        for c in 0..4 {
            out[4 * r + c] = m[(r, c)];
        }
    }
}

/// CoM positions `(3,)` or `(N, 3)`.
pub(crate) fn com_state<'py>(
    py: Python<'py>,
    robot: &Arc<CoreRobot>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = robot.model();
    let q = input(q, "q")?;
    let (n, batched) = state_rows(model, &q, &[])?;
    let (nq, nv) = (model.nq(), model.nv());
    let zeros = vec![0.0; nv];
    run(py, robot, n, batched, &[3], |m, d, k, out| {
        let c = mb::center_of_mass(m, d, &q.values[k * nq..(k + 1) * nq], &zeros, &zeros)?;
        out.copy_from_slice(c.position.as_slice());
        Ok(())
    })
}

/// Placements `(4, 4)` or `(N, 4, 4)` of the frame `name`.
pub(crate) fn frame_placement_state<'py>(
    py: Python<'py>,
    robot: &Arc<CoreRobot>,
    q: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = robot.model();
    let frame = model.frame_index(name).ok_or_else(|| {
        let known: Vec<&str> = model
            .frames
            .iter()
            .take(8)
            .map(|f| f.name.as_str())
            .collect();
        parameter_error(format!(
            "unknown frame '{name}': the model has {} frames ({}, ...)",
            model.frames.len(),
            known.join(", ")
        ))
    })?;
    let q = input(q, "q")?;
    let (n, batched) = state_rows(model, &q, &[])?;
    let nq = model.nq();
    run(py, robot, n, batched, &[4, 4], |m, d, k, out| {
        let pose = mb::frame_placement(m, d, &q.values[k * nq..(k + 1) * nq], frame)?;
        write_pose(&pose, out);
        Ok(())
    })
}

/// Placements `(nframes, 4, 4)` of every frame at one configuration.
pub(crate) fn frame_placements_state<'py>(
    py: Python<'py>,
    robot: &Arc<CoreRobot>,
    q: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = robot.model();
    let q = input(q, "q")?;
    let (_, batched) = state_rows(model, &q, &[])?;
    if batched {
        return Err(parameter_error(format!(
            "q has shape {:?}: frame_placements takes one configuration of shape ({},)",
            q.shape,
            model.nq()
        )));
    }
    let nf = model.frames.len();
    run(py, robot, 1, false, &[nf, 4, 4], |m, d, _, out| {
        let poses = mb::frame_placements(m, d, &q.values)?;
        for (pose, chunk) in poses.iter().zip(out.chunks_exact_mut(16)) {
            write_pose(pose, chunk);
        }
        Ok(())
    })
}

/// Which quantity a `(q, v, a)` method returns.
#[derive(Clone, Copy)]
pub(crate) enum StateOutput {
    /// The ZMP `(x, y)`.
    Zmp,
    /// `dh_G/dt = (m c'', dL_G/dt)`.
    MomentumRate,
}

/// ZMPs `(2,)`/`(N, 2)` or centroidal momentum rates `(6,)`/`(N, 6)` of `(q, v, a)`.
pub(crate) fn qva_state<'py>(
    py: Python<'py>,
    robot: &Arc<CoreRobot>,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
    a: &Bound<'py, PyAny>,
    what: StateOutput,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let model = robot.model();
    let q = input(q, "q")?;
    let v = input(v, "v")?;
    let a = input(a, "a")?;
    let (n, batched) = state_rows(model, &q, &[(&v, "v"), (&a, "a")])?;
    let (nq, nv) = (model.nq(), model.nv());
    let width = match what {
        StateOutput::Zmp => 2,
        StateOutput::MomentumRate => 6,
    };
    run(py, robot, n, batched, &[width], |m, d, k, out| {
        let (qk, vk, ak) = (
            &q.values[k * nq..(k + 1) * nq],
            &v.values[k * nv..(k + 1) * nv],
            &a.values[k * nv..(k + 1) * nv],
        );
        match what {
            StateOutput::Zmp => {
                let z = mb::multibody_zmp(m, d, qk, vk, ak)?;
                out[0] = z.point.x;
                out[1] = z.point.y;
            }
            StateOutput::MomentumRate => {
                let c = mb::centroidal_momentum_rate(m, d, qk, vk, ak)?;
                out[..3].copy_from_slice(c.rate.linear.as_slice());
                out[3..].copy_from_slice(c.rate.angular.as_slice());
            }
        }
        Ok(())
    })
}
