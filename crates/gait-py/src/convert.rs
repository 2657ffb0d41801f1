//! Argument conversions with `ParameterError`s that name the argument and what was expected
//! (rather than pyo3's `TypeError`s), and the numpy views of the outputs.

use std::any::Any;
use std::sync::Arc;

use gait_core::math::Vec3;
use gait_core::stage1::Side;
use numpy::ndarray::{ArrayView, Dimension, ShapeBuilder};
use numpy::PyArray;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString};

use crate::errors::{error, parameter_error};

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

/// The base object of the numpy views [`view`] makes: a share of the Rust value the view's
/// memory lies in. While one lives, the value is shared (`Arc::strong_count > 1`), so its
/// owner cannot have it mutably (`Arc::get_mut` fails, a writer takes fresh buffers): a view
/// never sees its memory change, and the memory outlives every view of it.
#[pyclass(frozen, module = "gait._gait", name = "PatternMemory")]
pub struct Memory {
    _owner: Arc<dyn Any + Send + Sync>,
}

/// A read-only numpy view (no copy) of `select(owner)` with the row-major `shape`, whose base
/// object keeps `owner` alive; a `GaitError` if the slice does not have
/// the shape (a bug of the binding).
#[allow(unsafe_code)] // the zero-copy borrow below, its SAFETY argument beside it
pub fn view<'py, T, D, Sh>(
    py: Python<'py>,
    owner: &Arc<T>,
    shape: Sh,
    select: impl FnOnce(&T) -> &[f64],
) -> PyResult<Bound<'py, PyArray<f64, D>>>
where
    T: Send + Sync + 'static,
    D: Dimension,
    Sh: ShapeBuilder<Dim = D> + std::fmt::Debug + Copy,
{
    let values = select(owner);
    let array = ArrayView::from_shape(shape, values).map_err(|e| {
        error(
            "GaitError",
            format!(
                "a pattern array of {} values does not have the shape {shape:?} ({e}); \
                 a bug of the binding",
                values.len()
            ),
        )
    })?;
    let shared: Arc<dyn Any + Send + Sync> = Arc::<T>::clone(owner);
    let base = Bound::new(py, Memory { _owner: shared })?;
    // SAFETY: `values` lies in `*owner`, which `base` keeps alive (its Arc) for as long as
    // the array (its base object) lives. A value behind an `Arc` is never mutated while
    // shared: it has no interior mutability, and `Arc::get_mut` fails while `base` holds a
    // share; so the memory neither moves, nor changes, nor is freed under the array.
    let array = unsafe { PyArray::borrow_from_array(&array, base.into_any()) };
    read_only(array)
}

/// `points` (3-vectors) as one slice of `3 * points.len()` values.
#[allow(unsafe_code)] // the reinterpretation below, its SAFETY argument beside it
pub fn flat3(points: &[Vec3]) -> &[f64] {
    const _: () = assert!(
        std::mem::size_of::<Vec3>() == 3 * std::mem::size_of::<f64>()
            && std::mem::align_of::<Vec3>() == std::mem::align_of::<f64>()
    );
    // SAFETY: nalgebra's `Matrix` is `repr(C)` around its storage, and `ArrayStorage` is
    // `repr(transparent)` around `[[f64; 3]; 1]`: a `Vec3` is three contiguous `f64` (size and
    // alignment checked above), so `points` is `3 * len` initialised `f64`, borrowed as long.
    unsafe { std::slice::from_raw_parts(points.as_ptr().cast::<f64>(), 3 * points.len()) }
}

/// Clears the WRITEABLE flag of `array`: the pattern's arrays are views of memory that must
/// not change (numpy refuses to set it back, the base object exposing no buffer).
pub fn read_only<'py, T>(array: Bound<'py, T>) -> PyResult<Bound<'py, T>> {
    array
        .as_any()
        .getattr("flags")?
        .setattr("writeable", false)?;
    Ok(array)
}
