//! Python bindings of `gait-core`: conversions and error mapping only; no algorithm lives
//! here. The compiled module is `gait._gait`; `python/gait/__init__.py` re-exports the public
//! API.
use pyo3::prelude::*;

mod command;
mod convert;
mod derive;
mod errors;
mod generator;
mod goal;
mod multibody;
mod pattern;
mod regen;
mod robot;
mod scenario;
mod velocity;
mod walker;

/// The compiled module `gait._gait`.
#[pymodule]
fn _gait(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<robot::Robot>()?;
    m.add_function(wrap_pyfunction!(derive::describe, m)?)?;
    m.add_class::<command::Step>()?;
    m.add_class::<command::WalkCommand>()?;
    m.add_class::<velocity::VelocityCommand>()?;
    m.add_class::<goal::GoalCommand>()?;
    m.add_class::<walker::Walker>()?;
    m.add_class::<pattern::Adjustment>()?;
    m.add_class::<generator::Generator>()?;
    m.add_class::<pattern::Pattern>()?;
    m.add_class::<pattern::Footstep>()?;
    m.add_class::<pattern::PassStats>()?;
    m.add_class::<pattern::EffortExcess>()?;
    m.add_class::<regen::Connection>()?;
    m.add_class::<regen::ConnectionPoint>()?;
    m.add_class::<scenario::Scenario>()?;
    Ok(())
}
