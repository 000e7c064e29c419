//! The two exceptions of the package and the mapping of library errors onto them.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    limbkit,
    InputError,
    PyValueError,
    "Bad input (a bad unit, an invalid parameter, a wrong array shape, an unreadable file): the message is the library's, naming the field."
);
create_exception!(
    limbkit,
    LimbkitError,
    PyRuntimeError,
    "An internal failure of limbkit (not caused by the input): please report it."
);

/// `limbkit::Error` → `InputError` for what the user can fix, `LimbkitError` otherwise.
pub(crate) fn lib_err(e: impl Into<limbkit::Error>) -> PyErr {
    let e: limbkit::Error = e.into();
    if e.is_input_error() {
        InputError::new_err(e.to_string())
    } else {
        LimbkitError::new_err(e.to_string())
    }
}

/// An `InputError` with `message`.
pub(crate) fn input(message: impl Into<String>) -> PyErr {
    InputError::new_err(message.into())
}

/// A `LimbkitError` with `message` (an invariant of the binding that did not hold).
pub(crate) fn internal(message: impl Into<String>) -> PyErr {
    LimbkitError::new_err(message.into())
}
