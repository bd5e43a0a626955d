//! The native part of the `tracksim` Python package (`tracksim._tracksim`).
//!
//! Each function loads or runs through the same library functions as the `tracksim` command
//! (`tracksim::jobs`), releases the GIL while Rust runs, and returns the command's `--json`
//! report as JSON text (the Python side decodes it), so the two give the same numbers. Signals
//! come back as [`columns::SignalColumns`], whose buffers Arrow wraps without copying.

mod columns;
mod ensembles;
mod errors;
mod inputs;
mod runs;

use pyo3::prelude::*;

/// Native core of the tracksim package; use the `tracksim` module, which wraps it.
#[pymodule]
fn _tracksim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add_class::<inputs::Vehicle>()?;
    m.add_class::<inputs::Course>()?;
    m.add_class::<inputs::Driver>()?;
    m.add_class::<columns::SignalColumns>()?;
    m.add_function(wrap_pyfunction!(inputs::load_vehicle, m)?)?;
    m.add_function(wrap_pyfunction!(inputs::vehicle_from_text, m)?)?;
    m.add_function(wrap_pyfunction!(inputs::load_course, m)?)?;
    m.add_function(wrap_pyfunction!(inputs::load_course_turned, m)?)?;
    m.add_function(wrap_pyfunction!(inputs::load_driver, m)?)?;
    m.add_function(wrap_pyfunction!(runs::lap, m)?)?;
    m.add_function(wrap_pyfunction!(runs::quasi, m)?)?;
    m.add_function(wrap_pyfunction!(runs::compare, m)?)?;
    m.add_function(wrap_pyfunction!(ensembles::bands, m)?)?;
    m.add_function(wrap_pyfunction!(ensembles::ensemble, m)?)?;
    m.add_function(wrap_pyfunction!(ensembles::ensemble_merge, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
