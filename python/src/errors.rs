//! The package's exceptions and how a Rust error becomes one.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::PyErr;
use tracksim::quasi::QuasiError;
use tracksim::sim::lap::LapError;
use tracksim::sim::maneuver::ManeuverError;
use tracksim::sim::run::SimError;

create_exception!(
    tracksim,
    Error,
    PyException,
    "Base class of every tracksim error. The message is the one the tracksim command prints."
);
create_exception!(
    tracksim,
    InputError,
    Error,
    "Bad input: a file that cannot be read or parsed, a key outside its allowed range, an \
     argument the run cannot use. The message names the file, key or argument."
);
create_exception!(
    tracksim,
    SimulationError,
    Error,
    "A run that ended early: the engine stalled, a state blew up, the transmission had no \
     solution. The message says when and where."
);

/// The exception for `e`, carrying the text `tracksim` prints after `tracksim: error: `
/// (anyhow's alternate form: the error and its causes joined by `: `).
pub fn to_py(e: anyhow::Error) -> PyErr {
    let text = format!("{e:#}");
    let ended_early = e.chain().any(|c| {
        c.downcast_ref::<SimError>().is_some()
            || matches!(
                c.downcast_ref::<LapError>(),
                Some(LapError::Sim(_) | LapError::NoStart { .. })
            )
            || matches!(
                c.downcast_ref::<ManeuverError>(),
                Some(ManeuverError::Sim(_))
            )
            || matches!(
                c.downcast_ref::<QuasiError>(),
                Some(QuasiError::Unclimbable { .. } | QuasiError::NoSteadyPoint { .. })
            )
    });
    if ended_early {
        SimulationError::new_err(text)
    } else {
        InputError::new_err(text)
    }
}

/// An [`InputError`] with `text`.
pub fn input(text: impl Into<String>) -> PyErr {
    InputError::new_err(text.into())
}
