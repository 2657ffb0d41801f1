//! `gait.Robot`: a loaded, validated robot (a frozen wrapper of `gait_core::robot::Robot`).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use gait_core::robot::description::{
    ArmsDescription, FeetDescription, LegsDescription, LimitsDescription, NominalDescription,
    PairDescription,
};
use gait_core::robot::{Robot as CoreRobot, RobotDescription};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{error, parameter_error, GaitPyError};
use crate::multibody;
use gait_core::footprint::{support_polygon, Sole, SolePose};
use gait_core::stage1::Phase;
use numpy::{PyArray1, PyArray2, PyArrayDyn};

/// The keyword arguments of `Robot.from_urdf`: (name, required).
pub(crate) const DESCRIPTION_KEYWORDS: &[(&str, bool)] = &[
    ("base_link", true),
    ("left_sole", true),
    ("right_sole", true),
    ("sole_length", true),
    ("sole_width", true),
    ("left_leg", true),
    ("right_leg", true),
    ("foot_separation", true),
    ("com_height", true),
    ("max_stride", true),
    ("min_step_width", true),
    ("max_step_width", true),
    ("max_turn", false),
    ("name", false),
    ("left_arm", false),
    ("right_arm", false),
    ("left_hand", false),
    ("right_hand", false),
    ("nominal_joints", false),
];

/// A robot model with its description, validated against each other.
#[pyclass(frozen, module = "gait", name = "Robot")]
pub struct Robot {
    /// The core robot, shared with the planners that use it.
    pub inner: Arc<CoreRobot>,
    /// The URDF text it was loaded from (for the MCAP writer).
    pub urdf: Arc<str>,
}

/// Reads the URDF text at `path` (already parsed once by the loader), with the loader's
/// bounds (a regular file, at most `gait_core::io::MAX_URDF_BYTES`, UTF-8).
pub(crate) fn read_urdf(path: &Path) -> Result<Arc<str>, GaitPyError> {
    gait_core::io::read_text(path, gait_core::io::MAX_URDF_BYTES)
        .map(Arc::from)
        .map_err(|e| GaitPyError::from(gait_core::robot::ModelError::from(e)))
}

/// The description path `Robot.load(path)` reads: `gait._models.resolve_description(path)`,
/// with an empty path refused by name (Python's `Path("")` is `.`, which read as "cannot read
/// .") and an operating-system error of the name lookup (a name too long for the file
/// system) mapped to `ModelNotFoundError` with the name's length.
fn resolve_description(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    let text: Option<String> = py
        .import("os")?
        .getattr("fsdecode")?
        .call1((path,))
        .and_then(|t| t.extract())
        .ok();
    if text.as_deref() == Some("") {
        return Err(error(
            "ModelNotFoundError",
            "Robot.load: the path is empty; give the path of a robot description (TOML) or \
             the name of a bundled model such as 'gaitbot'",
        ));
    }
    let resolved = py
        .import("gait._models")?
        .getattr("resolve_description")?
        .call1((path,));
    match resolved {
        Ok(p) => p.extract(),
        Err(e) if is_plain_os_error(py, &e) => {
            let length = text.as_deref().map_or(0, str::len);
            let reason = e
                .value(py)
                .getattr("strerror")
                .and_then(|r| r.extract::<String>())
                .unwrap_or_else(|_| "operating system error".to_owned());
            Err(error(
                "ModelNotFoundError",
                format!(
                    "Robot.load: cannot look up a model of that name: {reason} (the name has \
                     {length} bytes; file systems allow 255 bytes per name and 4096 per path)"
                ),
            ))
        }
        Err(e) => Err(e),
    }
}

/// Whether `e` is an `OSError` that is not one of ours (`gait.GaitError`).
fn is_plain_os_error(py: Python<'_>, e: &PyErr) -> bool {
    let ours = py
        .import("gait._gait")
        .and_then(|m| m.getattr("GaitError"))
        .is_ok_and(|cls| e.value(py).is_instance(&cls).unwrap_or(false));
    !ours && e.is_instance_of::<pyo3::exceptions::PyOSError>(py)
}

#[pymethods]
impl Robot {
    /// Loads a robot description (TOML) and the URDF it names; a bare name such as
    /// `"gaitbot"` loads a model bundled with gait.
    #[staticmethod]
    fn load(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Robot> {
        let resolved = resolve_description(py, path)?;
        let (robot, urdf) = py.detach(|| -> Result<_, GaitPyError> {
            let robot = CoreRobot::load(&resolved)?;
            let relative = robot.description().urdf.clone().unwrap_or_default();
            let urdf = read_urdf(&resolved.parent().unwrap_or(Path::new("")).join(relative))?;
            Ok((robot, urdf))
        })?;
        Ok(Robot {
            inner: Arc::new(robot),
            urdf,
        })
    }

    /// Loads a third-party URDF with a description given as keyword arguments, or, when no
    /// description keyword but `name` and `com_height` is given, derives the description
    /// from the URDF (`gait_core::robot::derive`; options `left_foot`, `right_foot`,
    /// `sole_offset`, `sole_size`, `base_rpy`, `leg_shortening`, `com_height`).
    #[staticmethod]
    #[pyo3(signature = (urdf_path, **description))]
    fn from_urdf(
        py: Python<'_>,
        urdf_path: PathBuf,
        description: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Robot> {
        if crate::derive::wants_derivation(description)? {
            return crate::derive::from_urdf_derived(py, urdf_path, description);
        }
        let kwargs = Keywords::check(description, DESCRIPTION_KEYWORDS)?;
        let name = match kwargs.optional::<String>("name")? {
            Some(name) => name,
            None => urdf_path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "robot".to_owned()),
        };
        let hands = match (
            kwargs.optional::<String>("left_hand")?,
            kwargs.optional::<String>("right_hand")?,
        ) {
            (Some(left), Some(right)) => Some(PairDescription { left, right }),
            (None, None) => None,
            _ => {
                return Err(parameter_error(
                    "Robot.from_urdf: give both left_hand and right_hand, or neither",
                ))
            }
        };
        let description = RobotDescription {
            name,
            urdf: Some(urdf_path.display().to_string()),
            base_link: kwargs.required("base_link")?,
            feet: FeetDescription {
                left_sole: kwargs.required("left_sole")?,
                right_sole: kwargs.required("right_sole")?,
                sole_length: kwargs.required("sole_length")?,
                sole_width: kwargs.required("sole_width")?,
            },
            legs: LegsDescription {
                left: kwargs.required("left_leg")?,
                right: kwargs.required("right_leg")?,
            },
            arms: ArmsDescription {
                left: kwargs.optional("left_arm")?.unwrap_or_default(),
                right: kwargs.optional("right_arm")?.unwrap_or_default(),
            },
            hands,
            nominal: NominalDescription {
                foot_separation: kwargs.required("foot_separation")?,
                com_height: kwargs.required("com_height")?,
                joints: kwargs
                    .optional::<BTreeMap<String, f64>>("nominal_joints")?
                    .unwrap_or_default(),
            },
            limits: LimitsDescription {
                max_stride: kwargs.required("max_stride")?,
                min_step_width: kwargs.required("min_step_width")?,
                max_step_width: kwargs.required("max_step_width")?,
                max_turn: kwargs.optional("max_turn")?,
            },
            frames: Default::default(),
        };
        let (robot, urdf) = py.detach(|| -> Result<_, GaitPyError> {
            let robot = CoreRobot::from_urdf(&urdf_path, description)?;
            Ok((robot, read_urdf(&urdf_path)?))
        })?;
        Ok(Robot {
            inner: Arc::new(robot),
            urdf,
        })
    }

    /// Robot name.
    #[getter]
    fn name(&self) -> String {
        self.inner.description().name.clone()
    }

    /// Total mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.inner.mass()
    }

    /// Actuated joint names in configuration order (`q[7:]`).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.model().joint_names.clone()
    }

    /// Effort limits of the actuated joints (URDF `<limit effort>`, N m or N; `inf` for none),
    /// in `joint_names` order.
    #[getter]
    fn effort_limits(&self) -> Vec<f64> {
        self.inner.model().limits.iter().map(|l| l.effort).collect()
    }

    /// Indices (into `joint_names`) of the left then the right leg's joints, hip first.
    #[getter]
    fn leg_joint_indices(&self) -> Vec<usize> {
        let (l, r) = (self.inner.left_leg_joints(), self.inner.right_leg_joints());
        l.iter().chain(r.iter()).copied().collect()
    }

    /// Length of the configuration vector.
    #[getter]
    fn nq(&self) -> usize {
        self.inner.model().nq()
    }

    /// Length of the velocity vector.
    #[getter]
    fn nv(&self) -> usize {
        self.inner.model().nv()
    }

    /// Nominal CoM height (m).
    #[getter]
    fn com_height(&self) -> f64 {
        self.inner.com_height()
    }

    /// Sole (length, width) in metres.
    #[getter]
    fn sole_size(&self) -> (f64, f64) {
        let feet = &self.inner.description().feet;
        (feet.sole_length, feet.sole_width)
    }

    /// Nominal lateral distance between the sole centres (m).
    #[getter]
    fn foot_separation(&self) -> f64 {
        self.inner.description().nominal.foot_separation
    }

    /// The nominal standing configuration `(nq,)`: nominal joint angles, base upright, the
    /// midpoint of the soles at the world origin.
    #[getter]
    fn nominal_configuration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self
            .inner
            .nominal_configuration()
            .map_err(|e| PyErr::from(GaitPyError::from(e)))?;
        Ok(PyArray1::from_vec(py, q))
    }

    // Multibody algorithms: conversions in `crate::multibody`.

    /// CoM position(s): `q` `(nq,)` -> `(3,)`, `(N, nq)` -> `(N, 3)`.
    fn com<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        multibody::com_state(py, &self.inner, q)
    }

    /// World placement of frame `name` as a 4x4 matrix (`(N, 4, 4)` for a batch).
    fn frame_placement<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        name: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        multibody::frame_placement_state(py, &self.inner, q, name)
    }

    /// World placements of all frames, `(nframes, 4, 4)` in `frame_names` order, at one
    /// configuration.
    fn frame_placements<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        multibody::frame_placements_state(py, &self.inner, q)
    }

    /// Frame names (every URDF link), in `frame_placements` order.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.inner
            .model()
            .frames
            .iter()
            .map(|f| f.name.clone())
            .collect()
    }

    /// Rate of the centroidal momentum `[m c'', dL_G/dt]` (`(6,)` or `(N, 6)`), world axes,
    /// angular part about the CoM (Pinocchio's `data.dhg`).
    fn centroidal_momentum_rate<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        multibody::qva_state(
            py,
            &self.inner,
            q,
            v,
            a,
            multibody::StateOutput::MomentumRate,
        )
    }

    /// The multibody ZMP `(x, y)` on the ground `z = 0` (`(2,)` or `(N, 2)`).
    fn multibody_zmp<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        multibody::qva_state(py, &self.inner, q, v, a, multibody::StateOutput::Zmp)
    }

    /// The four corners `(4, 2)` (world x, y; m) of a sole centred at `(x, y)` with heading
    /// `yaw` (rad about world z), counter-clockwise seen from above from the back right
    /// (`gait_core::footprint`).
    #[pyo3(signature = (x, y, yaw = 0.0))]
    fn sole_corners<'py>(
        &self,
        py: Python<'py>,
        x: f64,
        y: f64,
        yaw: f64,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let pose = sole_pose("Robot.sole_corners", (x, y, yaw))?;
        let corners = Sole::of(self.inner.description()).corners(&pose);
        Ok(PyArray2::from_vec2(py, &corners.map(|c| c.to_vec()))?)
    }

    /// The support polygon `(n, 2)` (world x, y; m; counter-clockwise) of contact `phase`
    /// (`"left"`, `"right"` or `"double"`, as in `Pattern.phase`) with the left and right
    /// soles at `left` and `right`, each `(x, y)` or `(x, y, yaw)`: the supporting sole, or
    /// the convex hull of both.
    fn support_polygon<'py>(
        &self,
        py: Python<'py>,
        phase: &str,
        left: Vec<f64>,
        right: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let context = "Robot.support_polygon";
        let phase = match phase {
            "left" => Phase::LeftSupport,
            "right" => Phase::RightSupport,
            "double" => Phase::DoubleSupport,
            other => {
                return Err(parameter_error(format!(
                    "{context}: phase '{other}' is not 'left', 'right' or 'double'"
                )))
            }
        };
        let pose = |name: &str, v: &[f64]| match v {
            [x, y] => sole_pose(context, (*x, *y, 0.0)),
            [x, y, yaw] => sole_pose(context, (*x, *y, *yaw)),
            _ => Err(parameter_error(format!(
                "{context}: {name} has {} numbers, expected (x, y) or (x, y, yaw)",
                v.len()
            ))),
        };
        let polygon = support_polygon(
            &Sole::of(self.inner.description()),
            phase,
            &pose("left", &left)?,
            &pose("right", &right)?,
        );
        let rows: Vec<Vec<f64>> = polygon.vertices().iter().map(|v| v.to_vec()).collect();
        Ok(PyArray2::from_vec2(py, &rows)?)
    }

    fn __repr__(&self) -> String {
        let model = self.inner.model();
        format!(
            "Robot('{}', mass={:.2} kg, {} joints, nq={}, nv={}, com_height={:.3} m)",
            self.inner.description().name,
            self.inner.mass(),
            model.njoints(),
            model.nq(),
            model.nv(),
            self.inner.com_height()
        )
    }
}

/// A sole pose from `(x, y, yaw)`, each finite.
fn sole_pose(context: &str, (x, y, yaw): (f64, f64, f64)) -> PyResult<SolePose> {
    for (name, value) in [("x", x), ("y", y), ("yaw", yaw)] {
        if !value.is_finite() {
            return Err(parameter_error(format!(
                "{context}: {name} = {value} is not a finite number"
            )));
        }
    }
    Ok(SolePose { x, y, yaw })
}

/// The keyword arguments of `Robot.from_urdf`, checked against a table of keywords
/// ([`DESCRIPTION_KEYWORDS`], or the derivation's).
pub(crate) struct Keywords<'a, 'py> {
    dict: Option<&'a Bound<'py, PyDict>>,
}

impl<'a, 'py> Keywords<'a, 'py> {
    /// Rejects unknown keywords and reports every missing required one.
    pub(crate) fn check(
        dict: Option<&'a Bound<'py, PyDict>>,
        table: &[(&str, bool)],
    ) -> PyResult<Self> {
        let mut given = Vec::new();
        if let Some(d) = dict {
            for key in d.keys() {
                let key: String = key.extract()?;
                if !table.iter().any(|(k, _)| *k == key) {
                    let known: Vec<&str> = table.iter().map(|(k, _)| *k).collect();
                    return Err(parameter_error(format!(
                        "Robot.from_urdf: unknown keyword argument '{key}'; expected {}",
                        known.join(", ")
                    )));
                }
                given.push(key);
            }
        }
        let missing: Vec<&str> = table
            .iter()
            .filter(|(k, required)| *required && !given.iter().any(|g| g == k))
            .map(|(k, _)| *k)
            .collect();
        if !missing.is_empty() {
            return Err(parameter_error(format!(
                "Robot.from_urdf: missing keyword argument(s): {}",
                missing.join(", ")
            )));
        }
        Ok(Keywords { dict })
    }

    pub(crate) fn optional<T>(&self, key: &str) -> PyResult<Option<T>>
    where
        T: for<'b> FromPyObject<'b, 'py>,
    {
        let Some(d) = self.dict else { return Ok(None) };
        match d.get_item(key)? {
            None => Ok(None),
            Some(v) if v.is_none() => Ok(None),
            Some(v) => v.extract::<T>().map(Some).map_err(|_| {
                let type_name = v
                    .get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_else(|_| "?".to_owned());
                parameter_error(format!(
                    "Robot.from_urdf: {key} has the wrong type ({type_name}); expected {}",
                    expected_type(key)
                ))
            }),
        }
    }

    fn required<T>(&self, key: &str) -> PyResult<T>
    where
        T: for<'b> FromPyObject<'b, 'py>,
    {
        self.optional(key)?
            .ok_or_else(|| parameter_error(format!("Robot.from_urdf: {key} must not be None")))
    }
}

/// What a keyword expects, for error messages.
fn expected_type(key: &str) -> &'static str {
    match key {
        "left_leg" | "right_leg" | "left_arm" | "right_arm" => "a list of joint names (str)",
        "nominal_joints" => "a dict of joint name (str) to angle (float, rad)",
        "name" | "base_link" | "left_sole" | "right_sole" | "left_hand" | "right_hand"
        | "left_foot" | "right_foot" => "a str",
        "sole_offset" => "three floats (m): x, y, z in the foot link",
        "base_rpy" => "three floats (rad): roll, pitch, yaw",
        "sole_size" => "two floats (m): length, width",
        _ => "a float (m)",
    }
}
