//! `gait.Pattern`, `gait.Footstep`, `gait.PassStats`: the generator's output as numpy views.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use gait_core::generator::Pattern as CorePattern;
use gait_core::stage1::Phase;
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::convert::{describe, flat3, read_only, view};
use crate::errors::{error, parameter_error};
use crate::regen::ConnectionPoint;
use crate::robot::Robot;

mod dynamics;
mod memory;
mod records;
pub use dynamics::EffortExcess;
use memory::Contents;
pub use records::{Adjustment, Footstep, PassStats};

/// A walking pattern: every sample's references, joint trajectories and what the filter did.
///
/// The arrays are read-only numpy views of the pattern's Rust memory (no copy). A view is a
/// snapshot: it keeps the memory it shows alive and unchanged after the pattern is dropped or
/// generated into again. `Generator.generate(..., out=p)` refills `p`'s buffers in place when
/// no view of them (nor a call reading `p`) is alive, and otherwise gives `p` fresh buffers,
/// the views keeping the old ones (copy-on-write, as `Arc::make_mut`).
#[pyclass(frozen, module = "gait", name = "Pattern")]
pub struct Pattern {
    contents: Mutex<Contents>,
    /// The robot it was generated for.
    pub robot: Py<Robot>,
}

/// The arrays of a pattern, in the order of the getters' indices: `t`, `q`, `v`, `a`, `com`,
/// `com_lipm`, `waist`, `waist_velocity`, `waist_acceleration`, `left_foot`, `right_foot`,
/// `left_hand`, `right_hand`, `zmp_reference`, `zmp_multibody`, `zmp_passes`, `phase`,
/// `left_foot_yaw`, `right_foot_yaw`, `waist_yaw`, `tau`, `left_wrench`, `right_wrench`,
/// `left_cop`, `right_cop`.
const FIELDS: usize = 25;

/// The unit quaternions `(N, 4)`, `x y z w`, of yaws `[yaw, yaw', yaw'']` about world z.
fn yaw_quaternions<'py>(py: Python<'py>, yaws: &[[f64; 3]]) -> PyResult<Bound<'py, PyAny>> {
    use numpy::PyArrayMethods;
    let flat: Vec<f64> = yaws
        .iter()
        .flat_map(|y| {
            let (s, c) = (0.5 * y[0]).sin_cos();
            [0.0, 0.0, s, c]
        })
        .collect();
    let n = yaws.len();
    numpy::PyArray1::from_vec(py, flat)
        .reshape([n, 4])
        .map(|a| a.into_any())
}

fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::LeftSupport => "left",
        Phase::RightSupport => "right",
        Phase::DoubleSupport => "double",
    }
}

impl Pattern {
    /// The view of inverse-dynamics array `which` ([`dynamics::dynamics_rows`]), cached at
    /// `index`.
    fn dynamics_view(
        &self,
        py: Python<'_>,
        index: usize,
        context: &str,
        which: usize,
    ) -> PyResult<Py<PyAny>> {
        self.cached(py, index, context, |core| {
            let width = dynamics::dynamics_rows(core, which).1;
            Ok(view(py, core, (core.len(), width), move |p: &CorePattern| {
                dynamics::dynamics_rows(p, which).0
            })?
            .into_any())
        })
    }
}

#[pymethods]
impl Pattern {
    /// Sampling period (s).
    #[getter]
    fn dt(&self) -> PyResult<f64> {
        Ok(self.core("Pattern.dt")?.dt)
    }

    /// Time of each sample, `(N,)` (s).
    #[getter]
    fn t(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 0, "Pattern.t", |core| {
            Ok(view(py, core, core.len(), |p: &CorePattern| p.t())?.into_any())
        })
    }

    /// Configurations `(N, nq)`: base position, base quaternion `(x, y, z, w)`, joints.
    #[getter]
    fn q(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 1, "Pattern.q", |core| {
            Ok(view(py, core, (core.len(), core.nq), |p: &CorePattern| &p.q[..])?.into_any())
        })
    }

    /// Velocities `(N, nv)`: base linear and angular (local frame), joints.
    #[getter]
    fn v(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 2, "Pattern.v", |core| {
            Ok(view(py, core, (core.len(), core.nv), |p: &CorePattern| &p.v[..])?.into_any())
        })
    }

    /// Accelerations `(N, nv)`.
    #[getter]
    fn a(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 3, "Pattern.a", |core| {
            Ok(view(py, core, (core.len(), core.nv), |p: &CorePattern| &p.a[..])?.into_any())
        })
    }

    /// Multibody centre of mass `(N, 3)` (m).
    #[getter]
    fn com(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 4, "Pattern.com", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| flat3(&p.com))?.into_any())
        })
    }

    /// Stage-1 CoM `(N, 3)` (m): the linear inverted pendulum's, at the CoM height.
    #[getter]
    fn com_lipm(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 5, "Pattern.com_lipm", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.stage1.com)
            })?
            .into_any())
        })
    }

    /// Waist (base) position `(N, 3)` (m).
    #[getter]
    fn waist(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 6, "Pattern.waist", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| flat3(&p.waist))?.into_any())
        })
    }

    /// Waist velocity `(N, 3)` (m/s).
    #[getter]
    fn waist_velocity(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 7, "Pattern.waist_velocity", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.waist_velocity)
            })?
            .into_any())
        })
    }

    /// Waist acceleration `(N, 3)` (m/s^2).
    #[getter]
    fn waist_acceleration(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 8, "Pattern.waist_acceleration", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.waist_acceleration)
            })?
            .into_any())
        })
    }

    /// Left sole centre `(N, 3)` (m).
    #[getter]
    fn left_foot(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 9, "Pattern.left_foot", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(p.left_foot())
            })?
            .into_any())
        })
    }

    /// Right sole centre `(N, 3)` (m).
    #[getter]
    fn right_foot(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 10, "Pattern.right_foot", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(p.right_foot())
            })?
            .into_any())
        })
    }

    /// Left hand frame position `(N, 3)` (m).
    #[getter]
    fn left_hand(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 11, "Pattern.left_hand", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.left_hand)
            })?
            .into_any())
        })
    }

    /// Right hand frame position `(N, 3)` (m).
    #[getter]
    fn right_hand(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 12, "Pattern.right_hand", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.right_hand)
            })?
            .into_any())
        })
    }

    /// ZMP reference `(N, 2)` (m).
    #[getter]
    fn zmp_reference(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 13, "Pattern.zmp_reference", |core| {
            Ok(view(py, core, (core.len(), 2), |p: &CorePattern| {
                p.zmp_reference().as_flattened()
            })?
            .into_any())
        })
    }

    /// Multibody ZMP of the final pattern `(N, 2)` (m).
    #[getter]
    fn zmp_multibody(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 14, "Pattern.zmp_multibody", |core| {
            Ok(view(py, core, (core.len(), 2), |p: &CorePattern| {
                p.zmp_multibody.as_flattened()
            })?
            .into_any())
        })
    }

    /// Multibody ZMP of every pass `(P, N, 2)` (m); pass 0 is unfiltered.
    #[getter]
    fn zmp_passes(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 15, "Pattern.zmp_passes", |core| {
            Ok(view(
                py,
                core,
                (core.passes.len(), core.len(), 2),
                |p: &CorePattern| p.zmp_passes.as_flattened(),
            )?
            .into_any())
        })
    }

    /// Support phase of each sample, `(N,)` strings `'left'`, `'right'` or `'double'` (made
    /// once per contents: a view of a read-only copy, the phases being Rust enums).
    #[getter]
    fn phase(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 16, "Pattern.phase", |core| {
            let names: Vec<&str> = core.phase().iter().map(|&p| phase_name(p)).collect();
            let phase = py
                .import("numpy")?
                .call_method1("array", (PyList::new(py, names)?, "<U6"))?;
            // A view of the read-only copy: numpy refuses to make it writeable again, so
            // the array every reader shares stays as made.
            read_only(phase)?.call_method0("view")
        })
    }

    /// Left sole yaw about world z, its rate and acceleration `(N, 3)` (rad, rad/s, rad/s^2).
    #[getter]
    fn left_foot_yaw(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 17, "Pattern.left_foot_yaw", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                p.left_foot_yaw().as_flattened()
            })?
            .into_any())
        })
    }

    /// Right sole yaw, rate and acceleration `(N, 3)`.
    #[getter]
    fn right_foot_yaw(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 18, "Pattern.right_foot_yaw", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                p.right_foot_yaw().as_flattened()
            })?
            .into_any())
        })
    }

    /// Waist (and trunk) yaw, rate and acceleration `(N, 3)`: the mean of the feet yaws.
    #[getter]
    fn waist_yaw(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 19, "Pattern.waist_yaw", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                p.waist_yaw().as_flattened()
            })?
            .into_any())
        })
    }

    /// Left sole orientation, unit quaternions `(N, 4)` in `x y z w` order like the base's in
    /// `q` (a yaw about world z: `(0, 0, sin(yaw / 2), cos(yaw / 2))`); a new array per call.
    #[getter]
    fn left_foot_orientation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let core = self.core("Pattern.left_foot_orientation")?;
        yaw_quaternions(py, core.left_foot_yaw())
    }

    /// Right sole orientation `(N, 4)`, `x y z w`.
    #[getter]
    fn right_foot_orientation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let core = self.core("Pattern.right_foot_orientation")?;
        yaw_quaternions(py, core.right_foot_yaw())
    }

    /// Waist orientation `(N, 4)`, `x y z w`: the base's quaternion of `q`.
    #[getter]
    fn waist_orientation<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let core = self.core("Pattern.waist_orientation")?;
        yaw_quaternions(py, core.waist_yaw())
    }

    /// Joint torques `(N, nj)` (N m) in `joint_names` order: the inverse dynamics of the
    /// pattern with the sole wrenches below (the feed-forward of a torque-controlled robot).
    #[getter]
    fn tau(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.dynamics_view(py, 20, "Pattern.tau", 0)
    }

    /// Left sole contact wrench `(N, 6)`: force (N) then moment (N m) about the sole frame's
    /// origin, world axes; zero while the foot swings.
    #[getter]
    fn left_wrench(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.dynamics_view(py, 21, "Pattern.left_wrench", 1)
    }

    /// Right sole contact wrench `(N, 6)`, as `left_wrench`.
    #[getter]
    fn right_wrench(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.dynamics_view(py, 22, "Pattern.right_wrench", 2)
    }

    /// Left foot's centre of pressure `(N, 3)` on the ground (m, world); its sole centre
    /// while it swings.
    #[getter]
    fn left_cop(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 23, "Pattern.left_cop", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.dynamics.left_cop)
            })?
            .into_any())
        })
    }

    /// Right foot's centre of pressure `(N, 3)` (m, world).
    #[getter]
    fn right_cop(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        self.cached(py, 24, "Pattern.right_cop", |core| {
            Ok(view(py, core, (core.len(), 3), |p: &CorePattern| {
                flat3(&p.dynamics.right_cop)
            })?
            .into_any())
        })
    }

    /// Whether a joint torque exceeds its URDF effort limit somewhere (`effort_excesses`
    /// says which, when and by how much); the pattern is generated all the same.
    #[getter]
    fn effort_exceeded(&self) -> PyResult<bool> {
        Ok(self
            .core("Pattern.effort_exceeded")?
            .dynamics
            .effort_exceeded())
    }

    /// The joints over their effort limit, one record per joint (empty when none is).
    #[getter]
    fn effort_excesses(&self) -> PyResult<Vec<EffortExcess>> {
        let core = self.core("Pattern.effort_excesses")?;
        let names = &self.robot.get().inner.model().joint_names;
        Ok(core
            .dynamics
            .effort_excesses
            .iter()
            .map(|&e| EffortExcess::new(e, names))
            .collect())
    }

    /// The footsteps, the two standing feet first.
    #[getter]
    fn footsteps(&self) -> PyResult<Vec<Footstep>> {
        Ok(self
            .core("Pattern.footsteps")?
            .footsteps()
            .iter()
            .map(|&inner| Footstep { inner })
            .collect())
    }

    /// What the generator changed of the command to make it feasible (a velocity command's
    /// clamps and repairs); empty for a walk planned as given.
    #[getter]
    fn adjustments(&self) -> PyResult<Vec<Adjustment>> {
        Ok(self
            .core("Pattern.adjustments")?
            .adjustments
            .iter()
            .map(|&inner| Adjustment { inner })
            .collect())
    }

    /// Largest and RMS ZMP error of every pass; pass 0 is the unfiltered pattern.
    #[getter]
    fn passes(&self) -> PyResult<Vec<PassStats>> {
        Ok(self
            .core("Pattern.passes")?
            .passes
            .iter()
            .map(|&inner| PassStats { inner })
            .collect())
    }

    /// For a regenerated pattern, where it joins the pattern it was regenerated from (samples
    /// before `connection.sample` are that pattern's, and `passes` cover the regenerated
    /// samples only); `None` for a pattern generated from standing.
    #[getter]
    fn connection(&self) -> PyResult<Option<ConnectionPoint>> {
        let core = self.core("Pattern.connection")?;
        Ok(core.connection.map(|inner| ConnectionPoint { inner }))
    }

    /// The pass the pattern is: the best one, never a pass worse than an earlier one
    /// (`passes[returned_pass]` are its errors; the last pass of a streamed regeneration).
    #[getter]
    fn returned_pass(&self) -> PyResult<usize> {
        Ok(self.core("Pattern.returned_pass")?.returned_pass)
    }

    /// Whether the returned pass met the filter's tolerance.
    #[getter]
    fn converged(&self) -> PyResult<bool> {
        Ok(self.core("Pattern.converged")?.converged)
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
            self.core("Pattern.save_mcap")?,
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

    fn __len__(&self) -> PyResult<usize> {
        Ok(self.core("Pattern.__len__")?.len())
    }

    fn __repr__(&self) -> String {
        let name = &self.robot.get().inner.description().name;
        let p = match &*self.lock() {
            Contents::Ready { core, .. } => Arc::clone(core),
            Contents::Busy => return format!("Pattern('{name}', being generated into)"),
            Contents::Failed(_) => {
                return format!("Pattern('{name}', empty: the last generation into it failed)")
            }
        };
        let duration = match (p.t().first(), p.t().last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        let errors = match (p.passes.first(), p.passes.get(p.returned_pass)) {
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
            name,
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
