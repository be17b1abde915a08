//! `froth._froth`: the Python extension of froth. `config.rs` holds configs, `simulation.rs`
//! the in-memory simulation, `runs.rs` runs and sweeps into directories as the CLI does;
//! `convert.rs` turns TOML, JSON and rows into Python objects, and `interrupt.rs` runs long
//! calls without the GIL while answering Ctrl-C.

mod config;
mod convert;
mod interrupt;
mod runs;
mod simulation;

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use froth::bounds::{Int, Real};
use froth::FrothError;

pyo3::create_exception!(
    _froth,
    RunBusyError,
    PyRuntimeError,
    "Another froth process holds the run directory's lock."
);

/// froth's errors as Python exceptions, with the CLI's messages: bad input (a config, a file, an
/// argument) is a `ValueError`, a run another process holds a `RunBusyError`, a failing
/// machine (disk full, permission denied) an `OSError`.
pub(crate) fn py_err(e: FrothError) -> PyErr {
    let message = e.to_string();
    match e {
        FrothError::Busy { .. } => RunBusyError::new_err(message),
        FrothError::Io { .. } => PyOSError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// The integer argument `what` within `bound`: a `ValueError` naming it and the range when
/// it is an int outside it, a `TypeError` when it is no int.
pub(crate) fn unsigned(value: &Bound<'_, PyAny>, what: &str, bound: Int) -> PyResult<u64> {
    // Any integer, numpy's included (by `__index__`), is judged by its value.
    match value.extract::<i128>() {
        Ok(v) => bound
            .check_wide(v)
            .map_err(|e| bad_argument(format!("{what}: {e}"))),
        _ if value.is_instance_of::<pyo3::types::PyInt>() => {
            Err(bad_argument(format!("{what}: {}", bound.refuse(value))))
        }
        _ => Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "{what}: must be an integer, got {}",
            value.get_type().name()?
        ))),
    }
}

/// A `ValueError` naming the argument, what it got and what is allowed.
pub(crate) fn bad_argument(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The real argument `what` within `bound`, else a `ValueError` in the words of froth's
/// config checks: `what: must be ALLOWED, got VALUE`.
pub(crate) fn real(v: f64, what: &str, bound: Real) -> PyResult<f64> {
    bound
        .check(v)
        .map_err(|e| bad_argument(format!("{what}: {e}")))
}

#[pymodule]
fn _froth(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("RunBusyError", m.py().get_type::<RunBusyError>())?;
    m.add_class::<config::PyConfig>()?;
    m.add_class::<config::PySection>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_function(wrap_pyfunction!(runs::run_to_dir, m)?)?;
    m.add_function(wrap_pyfunction!(runs::resume_dir, m)?)?;
    m.add_function(wrap_pyfunction!(runs::sweep_to_dir, m)?)?;
    m.add_function(wrap_pyfunction!(runs::catalogue_json, m)?)?;
    m.add_function(wrap_pyfunction!(runs::cell_types_of, m)?)?;
    m.add_function(wrap_pyfunction!(runs::plot_dir, m)?)?;
    Ok(())
}
