//! `gait.Pattern`, `gait.Footstep`, `gait.PassStats`: the generator's output as numpy arrays.

use std::path::PathBuf;
use std::sync::Arc;

use gait_core::generator::Pattern as CorePattern;
use gait_core::stage1::{Footstep as CoreFootstep, Phase};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::convert::{array1, array2, describe, points2, points3, side_name};
use crate::errors::{error, parameter_error};
use crate::regen::ConnectionPoint;
use crate::robot::Robot;

/// The largest and RMS multibody ZMP error of one filter pass (m).
#[pyclass(frozen, eq, module = "gait", name = "PassStats")]
#[derive(Clone, Copy, PartialEq)]
pub struct PassStats {
    /// Largest error (m).
    #[pyo3(get)]
    max_error: f64,
    /// Root mean square of the error (m).
    #[pyo3(get)]
    rms_error: f64,
}

#[pymethods]
impl PassStats {
    fn __repr__(&self) -> String {
        format!(
            "PassStats(max_error={:.3e}, rms_error={:.3e})",
            self.max_error, self.rms_error
        )
    }
}

/// One foot placement.
#[pyclass(frozen, module = "gait", name = "Footstep")]
#[derive(Clone, Copy)]
pub struct Footstep {
    inner: CoreFootstep,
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

/// The numpy copies of a pattern's arrays, made once.
struct Arrays {
    t: Py<PyAny>,
    q: Py<PyAny>,
    v: Py<PyAny>,
    a: Py<PyAny>,
    com: Py<PyAny>,
    com_lipm: Py<PyAny>,
    waist: Py<PyAny>,
    waist_velocity: Py<PyAny>,
    waist_acceleration: Py<PyAny>,
    left_foot: Py<PyAny>,
    right_foot: Py<PyAny>,
    left_hand: Py<PyAny>,
    right_hand: Py<PyAny>,
    zmp_reference: Py<PyAny>,
    zmp_multibody: Py<PyAny>,
    zmp_passes: Py<PyAny>,
    phase: Py<PyAny>,
}

/// A walking pattern: every sample's references, joint trajectories and what the filter did.
/// Immutable: the arrays are read-only copies (`numpy.array(p.q)` gives a writeable one).
#[pyclass(frozen, module = "gait", name = "Pattern")]
pub struct Pattern {
    /// The core pattern (kept for writing files and, later, regenerating from it).
    pub inner: Arc<CorePattern>,
    /// The robot it was generated for.
    pub robot: Py<Robot>,
    arrays: Arrays,
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::LeftSupport => "left",
        Phase::RightSupport => "right",
        Phase::DoubleSupport => "double",
    }
}

impl Pattern {
    /// Copies `inner`'s arrays into numpy.
    pub fn new(py: Python<'_>, inner: CorePattern, robot: Py<Robot>) -> PyResult<Self> {
        let n = inner.len();
        let passes = inner.passes.len();
        let flat: Vec<f64> = inner.zmp_passes.iter().flatten().copied().collect();
        let zmp_passes = PyArray1::from_slice(py, &flat).reshape([passes, n, 2])?;
        zmp_passes.getattr("flags")?.setattr("writeable", false)?;
        let names: Vec<&str> = inner.phase().iter().map(|&p| phase_name(p)).collect();
        let phase = py
            .import("numpy")?
            .call_method1("array", (PyList::new(py, names)?, "<U6"))?;
        phase.getattr("flags")?.setattr("writeable", false)?;
        let arrays = Arrays {
            t: array1(py, inner.t())?.into_any().unbind(),
            q: array2(py, &inner.q, inner.nq)?.into_any().unbind(),
            v: array2(py, &inner.v, inner.nv)?.into_any().unbind(),
            a: array2(py, &inner.a, inner.nv)?.into_any().unbind(),
            com: points3(py, &inner.com)?.into_any().unbind(),
            com_lipm: points3(py, &inner.stage1.com)?.into_any().unbind(),
            waist: points3(py, &inner.waist)?.into_any().unbind(),
            waist_velocity: points3(py, &inner.waist_velocity)?.into_any().unbind(),
            waist_acceleration: points3(py, &inner.waist_acceleration)?.into_any().unbind(),
            left_foot: points3(py, inner.left_foot())?.into_any().unbind(),
            right_foot: points3(py, inner.right_foot())?.into_any().unbind(),
            left_hand: points3(py, &inner.left_hand)?.into_any().unbind(),
            right_hand: points3(py, &inner.right_hand)?.into_any().unbind(),
            zmp_reference: points2(py, inner.zmp_reference())?.into_any().unbind(),
            zmp_multibody: points2(py, &inner.zmp_multibody)?.into_any().unbind(),
            zmp_passes: zmp_passes.into_any().unbind(),
            phase: phase.unbind(),
        };
        Ok(Pattern {
            inner: Arc::new(inner),
            robot,
            arrays,
        })
    }
}

#[pymethods]
impl Pattern {
    /// Sampling period (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.dt
    }

    /// Time of each sample, `(N,)` (s).
    #[getter]
    fn t(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.t.clone_ref(py)
    }

    /// Configurations `(N, nq)`: base position, base quaternion `(x, y, z, w)`, joints.
    #[getter]
    fn q(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.q.clone_ref(py)
    }

    /// Velocities `(N, nv)`: base linear and angular (local frame), joints.
    #[getter]
    fn v(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.v.clone_ref(py)
    }

    /// Accelerations `(N, nv)`.
    #[getter]
    fn a(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.a.clone_ref(py)
    }

    /// Multibody centre of mass `(N, 3)` (m).
    #[getter]
    fn com(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.com.clone_ref(py)
    }

    /// Stage-1 CoM `(N, 3)` (m): the linear inverted pendulum's, at the CoM height.
    #[getter]
    fn com_lipm(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.com_lipm.clone_ref(py)
    }

    /// Waist (base) position `(N, 3)` (m).
    #[getter]
    fn waist(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.waist.clone_ref(py)
    }

    /// Waist velocity `(N, 3)` (m/s).
    #[getter]
    fn waist_velocity(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.waist_velocity.clone_ref(py)
    }

    /// Waist acceleration `(N, 3)` (m/s^2).
    #[getter]
    fn waist_acceleration(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.waist_acceleration.clone_ref(py)
    }

    /// Left sole centre `(N, 3)` (m).
    #[getter]
    fn left_foot(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.left_foot.clone_ref(py)
    }

    /// Right sole centre `(N, 3)` (m).
    #[getter]
    fn right_foot(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.right_foot.clone_ref(py)
    }

    /// Left hand frame position `(N, 3)` (m).
    #[getter]
    fn left_hand(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.left_hand.clone_ref(py)
    }

    /// Right hand frame position `(N, 3)` (m).
    #[getter]
    fn right_hand(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.right_hand.clone_ref(py)
    }

    /// ZMP reference `(N, 2)` (m).
    #[getter]
    fn zmp_reference(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.zmp_reference.clone_ref(py)
    }

    /// Multibody ZMP of the final pattern `(N, 2)` (m).
    #[getter]
    fn zmp_multibody(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.zmp_multibody.clone_ref(py)
    }

    /// Multibody ZMP of every pass `(P, N, 2)` (m); pass 0 is unfiltered.
    #[getter]
    fn zmp_passes(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.zmp_passes.clone_ref(py)
    }

    /// Support phase of each sample, `(N,)` strings `'left'`, `'right'` or `'double'`.
    #[getter]
    fn phase(&self, py: Python<'_>) -> Py<PyAny> {
        self.arrays.phase.clone_ref(py)
    }

    /// The footsteps, the two standing feet first.
    #[getter]
    fn footsteps(&self) -> Vec<Footstep> {
        self.inner
            .footsteps()
            .iter()
            .map(|&inner| Footstep { inner })
            .collect()
    }

    /// Largest and RMS ZMP error of every pass; pass 0 is the unfiltered pattern.
    #[getter]
    fn passes(&self) -> Vec<PassStats> {
        self.inner
            .passes
            .iter()
            .map(|p| PassStats {
                max_error: p.max_error,
                rms_error: p.rms_error,
            })
            .collect()
    }

    /// For a regenerated pattern, where it joins the pattern it was regenerated from (samples
    /// before `connection.sample` are that pattern's, and `passes` cover the regenerated
    /// samples only); `None` for a pattern generated from standing.
    #[getter]
    fn connection(&self) -> Option<ConnectionPoint> {
        self.inner.connection.map(|inner| ConnectionPoint { inner })
    }

    /// Whether the last pass met the filter's tolerance.
    #[getter]
    fn converged(&self) -> bool {
        self.inner.converged
    }

    /// Sole (length, width) of the robot (m).
    #[getter]
    fn sole_size(&self) -> (f64, f64) {
        let feet = &self.robot.get().inner.description().feet;
        (feet.sole_length, feet.sole_width)
    }

    /// The robot it was generated for.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<Robot> {
        self.robot.clone_ref(py)
    }

    /// Name of the robot.
    #[getter]
    fn robot_name(&self) -> String {
        self.robot.get().inner.description().name.clone()
    }

    /// Joint names in `q[:, 7:]` order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.get().inner.model().joint_names.clone()
    }

    /// Writes the pattern as MCAP for Foxglove (see the `gait-mcap` crate for the channels).
    /// `robot` defaults to the pattern's own and must be the same model.
    #[pyo3(signature = (path, *, robot = None))]
    fn save_mcap(
        &self,
        py: Python<'_>,
        path: &Bound<'_, PyAny>,
        robot: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let path: PathBuf = path.extract().map_err(|_| {
            parameter_error(format!(
                "Pattern.save_mcap: path must be a str or os.PathLike, got {}",
                describe(path)
            ))
        })?;
        let robot = match robot {
            Some(r) if !r.is_none() => r.cast::<Robot>().map_err(|_| {
                parameter_error(format!(
                    "Pattern.save_mcap: robot must be a gait.Robot, got {}",
                    describe(r)
                ))
            })?,
            _ => self.robot.bind(py),
        };
        let robot = robot.get();
        let own = &self.robot.get().inner;
        if robot.inner.description().name != own.description().name
            || robot.inner.model().nq() != own.model().nq()
        {
            return Err(parameter_error(format!(
                "Pattern.save_mcap: the pattern is for robot '{}' (nq = {}), not '{}' (nq = {})",
                own.description().name,
                own.model().nq(),
                robot.inner.description().name,
                robot.inner.model().nq()
            )));
        }
        let (pattern, core_robot, urdf) = (
            Arc::clone(&self.inner),
            Arc::clone(&robot.inner),
            Arc::clone(&robot.urdf),
        );
        py.detach(move || gait_mcap::write_pattern(&path, &pattern, &core_robot, &urdf))
            .map_err(|e| {
                let class = match &e {
                    gait_mcap::Error::Io { .. } | gait_mcap::Error::Mcap(_) => "OutputError",
                    gait_mcap::Error::Pattern(_)
                    | gait_mcap::Error::Urdf(_)
                    | gait_mcap::Error::Kinematics(_) => "ParameterError",
                    _ => "GaitError",
                };
                error(class, format!("Pattern.save_mcap: {e}"))
            })
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        let p = &self.inner;
        let duration = match (p.t().first(), p.t().last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        let errors = match (p.passes.first(), p.passes.last()) {
            // Pass 0 is NaN when the generator did not evaluate it.
            (Some(first), Some(last)) if p.passes.len() > 1 && first.max_error.is_nan() => {
                format!(
                    "max ZMP error {:.2} mm (unfiltered not evaluated)",
                    1e3 * last.max_error
                )
            }
            (Some(first), Some(last)) if p.passes.len() > 1 => format!(
                "max ZMP error {:.2} mm unfiltered -> {:.2} mm",
                1e3 * first.max_error,
                1e3 * last.max_error
            ),
            (Some(first), _) => format!("max ZMP error {:.2} mm", 1e3 * first.max_error),
            _ => "no passes".to_owned(),
        };
        let regenerated = match p.connection {
            Some(c) => format!(", regenerated from t = {:.2} s", c.time),
            None => String::new(),
        };
        format!(
            "Pattern('{}', {} samples at {} ms = {:.2} s{regenerated}, {} footsteps, {} filter pass(es): {}, {})",
            self.robot.get().inner.description().name,
            p.len(),
            1e3 * p.dt,
            duration,
            p.footsteps().len(),
            p.passes.len().saturating_sub(1),
            errors,
            if p.converged { "converged" } else { "not converged" }
        )
    }
}
