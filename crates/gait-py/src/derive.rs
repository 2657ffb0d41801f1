//! `Robot.from_urdf(path, left_foot=None, ...)` in its deriving form and `describe`: the
//! binding of `gait_core::robot::derive` (options in, a `Robot` or the TOML text out).

use std::path::PathBuf;
use std::sync::Arc;

use gait_core::robot::derive::{derive, DeriveOptions};
use gait_core::robot::Robot as CoreRobot;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::GaitPyError;
use crate::robot::{read_urdf, Keywords, Robot, DESCRIPTION_KEYWORDS};

/// The keyword arguments of the deriving `Robot.from_urdf` (all optional).
const DERIVE_KEYWORDS: &[(&str, bool)] = &[
    ("name", false),
    ("left_foot", false),
    ("right_foot", false),
    ("sole_offset", false),
    ("sole_size", false),
    ("base_rpy", false),
    ("leg_shortening", false),
    ("com_height", false),
];

/// Whether `Robot.from_urdf`'s keywords ask for a derivation: none of the description's
/// keywords but `name` and `com_height` (which both forms take) is given.
pub(crate) fn wants_derivation(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<bool> {
    let Some(d) = kwargs else { return Ok(true) };
    for key in d.keys() {
        let key: String = key.extract()?;
        if key != "name"
            && key != "com_height"
            && DESCRIPTION_KEYWORDS.iter().any(|(k, _)| *k == key)
        {
            return Ok(false);
        }
    }
    Ok(true)
}

fn options(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<DeriveOptions> {
    let k = Keywords::check(kwargs, DERIVE_KEYWORDS)?;
    Ok(DeriveOptions {
        name: k.optional("name")?,
        left_foot: k.optional("left_foot")?,
        right_foot: k.optional("right_foot")?,
        sole_offset: k
            .optional::<(f64, f64, f64)>("sole_offset")?
            .map(|(x, y, z)| [x, y, z]),
        sole_size: k.optional("sole_size")?,
        base_rpy: k
            .optional::<(f64, f64, f64)>("base_rpy")?
            .map(|(r, p, y)| [r, p, y]),
        leg_shortening: k.optional("leg_shortening")?,
        com_height: k.optional("com_height")?,
    })
}

/// The deriving form of `Robot.from_urdf`.
pub(crate) fn from_urdf_derived(
    py: Python<'_>,
    urdf_path: PathBuf,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<Robot> {
    let options = options(kwargs)?;
    let (robot, urdf) = py.detach(|| -> Result<_, GaitPyError> {
        let robot = CoreRobot::derive(&urdf_path, &options)?;
        Ok((robot, read_urdf(&urdf_path)?))
    })?;
    Ok(Robot {
        inner: Arc::new(robot),
        urdf,
    })
}

/// The description `Robot.from_urdf(urdf_path, **options)` derives, as the TOML text of a
/// description file (every derived value, how it was found in comments). `urdf_reference`
/// is what its `urdf` key says (a path relative to where the TOML will be; default the
/// URDF's path as given).
#[pyfunction]
#[pyo3(signature = (urdf_path, *, urdf_reference = None, **options))]
pub(crate) fn describe(
    py: Python<'_>,
    urdf_path: PathBuf,
    urdf_reference: Option<String>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<String> {
    let options = self::options(options)?;
    let reference = urdf_reference.unwrap_or_else(|| urdf_path.display().to_string());
    let text = py.detach(|| -> Result<_, GaitPyError> {
        let derived = derive(&urdf_path, &options)?;
        Ok(derived.to_toml(&reference))
    })?;
    Ok(text)
}
