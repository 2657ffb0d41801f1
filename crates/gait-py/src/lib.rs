//! Python bindings of `gait-core`: conversions and error mapping only.
use pyo3::prelude::*;

/// The compiled module `gait._gait`; the public API is re-exported by `gait/__init__.py`.
#[pymodule]
fn _gait(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
