//! Python bindings of limbkit: the extension module `limbkit._limbkit`, wrapped by the
//! pure-Python package `limbkit` (`python/limbkit/`).
//!
//! The binding only translates: Python arguments (floats in SI, strings with units, numpy
//! arrays) become the library's types through the library's own parsers, the library computes,
//! and its results come back as numpy arrays, dicts and plain Python values. Study commands go
//! through `limbkit::study::api`, so their documents are the CLI's `--format json` documents.
//! Bad input raises `limbkit.InputError` (a `ValueError`) with the library's message; an
//! internal failure raises `limbkit.LimbkitError`. No function unwraps user data.

mod chain;
mod convert;
mod errors;
mod fourbar;
mod gait;
mod optimize;
mod study;
mod units;

use pyo3::prelude::*;

/// The compiled part of the `limbkit` Python package.
#[pymodule]
fn _limbkit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", limbkit::VERSION)?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("LimbkitError", py.get_type::<errors::LimbkitError>())?;
    units::register(m)?;
    chain::register(m)?;
    fourbar::register(m)?;
    gait::register(m)?;
    optimize::register(m)?;
    study::register(m)?;
    m.add_function(wrap_pyfunction!(reproduce, m)?)?;
    Ok(())
}

/// Every built-in paper study against the papers' numbers: the document of `limbkit
/// reproduce --format json` (rows of id, quantity, paper, limbkit, unit, status, note).
#[pyfunction]
fn reproduce(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let rep = py
        .detach(|| limbkit::study::reproduce::run(&limbkit::progress::NoProgress))
        .map_err(errors::lib_err)?;
    convert::to_py(py, &rep)
}
