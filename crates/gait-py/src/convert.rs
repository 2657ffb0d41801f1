//! Argument conversions with `ParameterError`s that name the argument and what was expected
//! (rather than pyo3's `TypeError`s), and numpy outputs.

use gait_core::math::Vec3;
use gait_core::stage1::Side;
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};

use crate::errors::parameter_error;

/// A short description of `obj` for messages: its type, and its value if short.
pub fn describe(obj: &Bound<'_, PyAny>) -> String {
    let type_name = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".to_owned());
    match obj.repr() {
        Ok(r) => {
            let r = r.to_string();
            if r.chars().count() <= 40 {
                format!("{type_name} {r}")
            } else {
                type_name
            }
        }
        Err(_) => type_name,
    }
}

/// `x` as Python prints it (`nan`, `inf`, `-inf` for the non-finite values).
fn python_float(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        x.to_string()
    }
}

/// A finite real number (`int` or `float`, not `bool`).
pub fn real(context: &str, name: &str, obj: &Bound<'_, PyAny>, unit: &str) -> PyResult<f64> {
    let value = if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyString>() {
        None
    } else {
        obj.extract::<f64>().ok()
    };
    match value {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(parameter_error(format!(
            "{context}: {name} = {} is not finite; expected a finite number ({unit})",
            python_float(x)
        ))),
        None => Err(parameter_error(format!(
            "{context}: {name} must be a real number ({unit}), got {}",
            describe(obj)
        ))),
    }
}

/// [`real`] for an optional argument (`None` or missing gives `default`).
pub fn real_or(
    context: &str,
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    unit: &str,
    default: f64,
) -> PyResult<f64> {
    match obj {
        Some(o) if !o.is_none() => real(context, name, o, unit),
        _ => Ok(default),
    }
}

/// A non-negative integer (not `bool`).
pub fn count(context: &str, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let value = if obj.is_instance_of::<PyBool>() {
        None
    } else {
        obj.extract::<i64>().ok()
    };
    match value {
        Some(n) if n >= 0 => usize::try_from(n)
            .map_err(|_| parameter_error(format!("{context}: {name} = {n} is too large"))),
        Some(n) => Err(parameter_error(format!(
            "{context}: {name} = {n} is negative; expected an integer >= 0"
        ))),
        None => Err(parameter_error(format!(
            "{context}: {name} must be an integer, got {}",
            describe(obj)
        ))),
    }
}

/// [`count`] for an optional argument.
pub fn count_or(
    context: &str,
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    default: usize,
) -> PyResult<usize> {
    match obj {
        Some(o) if !o.is_none() => count(context, name, o),
        _ => Ok(default),
    }
}

/// A `bool` (Python's or numpy's).
pub fn boolean_or(
    context: &str,
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    default: bool,
) -> PyResult<bool> {
    match obj {
        Some(o) if !o.is_none() => o.extract::<bool>().map_err(|_| {
            parameter_error(format!(
                "{context}: {name} must be True or False, got {}",
                describe(o)
            ))
        }),
        _ => Ok(default),
    }
}

/// `'left'` or `'right'`.
pub fn side_or(
    context: &str,
    name: &str,
    obj: Option<&Bound<'_, PyAny>>,
    default: Side,
) -> PyResult<Side> {
    let Some(o) = obj.filter(|o| !o.is_none()) else {
        return Ok(default);
    };
    match o.extract::<String>().ok().as_deref() {
        Some("left") => Ok(Side::Left),
        Some("right") => Ok(Side::Right),
        _ => Err(parameter_error(format!(
            "{context}: {name} must be 'left' or 'right', got {}",
            describe(o)
        ))),
    }
}

/// The Python name of a side.
pub fn side_name(side: Side) -> &'static str {
    match side {
        Side::Left => "left",
        Side::Right => "right",
    }
}

/// A read-only numpy array: the pattern's arrays are copies made once, so that `Pattern`
/// stays immutable while `pattern.q` costs nothing on each access.
pub fn read_only<'py, T>(array: Bound<'py, T>) -> PyResult<Bound<'py, T>> {
    array
        .as_any()
        .getattr("flags")?
        .setattr("writeable", false)?;
    Ok(array)
}

/// `(N,)` from a slice.
pub fn array1<'py>(py: Python<'py>, values: &[f64]) -> PyResult<Bound<'py, PyArray1<f64>>> {
    read_only(PyArray1::from_slice(py, values))
}

/// `(N, width)` from a row-major slice.
pub fn array2<'py>(
    py: Python<'py>,
    values: &[f64],
    width: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = values.len().checked_div(width).unwrap_or(0);
    let flat = PyArray1::from_slice(py, values);
    read_only(flat.reshape([rows, width])?)
}

/// `(N, 3)` from points.
pub fn points3<'py>(py: Python<'py>, points: &[Vec3]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    array2(py, &flat, 3)
}

/// `(N, 2)` from planar points.
pub fn points2<'py>(py: Python<'py>, points: &[[f64; 2]]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = points.iter().flatten().copied().collect();
    array2(py, &flat, 2)
}
