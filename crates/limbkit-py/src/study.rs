//! `limbkit.study.run` and `limbkit.cycloid` (compiled part): the library's study commands
//! through `limbkit::study::api`, so every document is the CLI's `--format json` document for
//! the same input. The GIL is released while a study runs.

use std::collections::BTreeMap;

use pyo3::prelude::*;
use pyo3::types::PyBytes;

use limbkit::optimize::pso::Control;
use limbkit::study::api::{self, Command, Files, Run};

use crate::convert::{json_to_py, py_to_json};
use crate::errors::{input, lib_err};

fn command(name: &str) -> PyResult<Command> {
    Command::ALL
        .iter()
        .copied()
        .find(|c| c.name() == name)
        .ok_or_else(|| {
            let known: Vec<&str> = Command::ALL.iter().map(|c| c.name()).collect();
            input(format!(
                "study: unknown '{name}'; known: {}",
                known.join(", ")
            ))
        })
}

/// Runs `cmd` on a JSON body with the GIL released.
fn run_json(
    py: Python<'_>,
    cmd: Command,
    body: &serde_json::Value,
    files: &Files,
    want_files: bool,
) -> PyResult<Run> {
    py.detach(|| api::run_value(cmd, body, files, Control::default(), want_files))
        .map_err(lib_err)
}

/// The document of study `name` for a JSON body (a dict of the study file's tables, or the
/// command's flags), with the files it names.
#[pyfunction]
fn study_run_value<'py>(
    py: Python<'py>,
    name: &str,
    body: &Bound<'py, PyAny>,
    files: BTreeMap<String, Vec<u8>>,
) -> PyResult<Bound<'py, PyAny>> {
    let cmd = command(name)?;
    let body = py_to_json(body, "study")?;
    let run = run_json(py, cmd, &body, &files, false)?;
    json_to_py(py, &run.json)
}

/// The document of study `name` for a study file's TOML text (for the flag commands, a TOML
/// table of the flags).
#[pyfunction]
fn study_run_toml<'py>(
    py: Python<'py>,
    name: &str,
    text: &str,
    files: BTreeMap<String, Vec<u8>>,
) -> PyResult<Bound<'py, PyAny>> {
    let cmd = command(name)?;
    let run = py
        .detach(|| api::run_toml(cmd, text, &files, Control::default(), false))
        .map_err(lib_err)?;
    json_to_py(py, &run.json)
}

/// The built-in default study (TOML text) of `name`, `None` for a flags-only command.
#[pyfunction]
fn study_default(name: &str) -> PyResult<Option<&'static str>> {
    Ok(command(name)?.default_study())
}

/// `limbkit cycloid design` for `flags` (a dict of its flags in snake_case, optionally with
/// `study`): the document.
#[pyfunction]
fn cycloid_design<'py>(py: Python<'py>, flags: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let body = py_to_json(flags, "flags")?;
    let run = run_json(py, Command::CycloidDesign, &body, &Files::new(), false)?;
    json_to_py(py, &run.json)
}

/// The bytes of output file `file` (`disc.dxf`, `disc.stl`, `disc.svg`, …) of `limbkit cycloid
/// design --out` for `flags`; an `InputError` when the design writes no such file (an invalid
/// disc gets no CAD files, as on the CLI without `--force`).
#[pyfunction]
fn cycloid_file<'py>(
    py: Python<'py>,
    flags: &Bound<'py, PyAny>,
    file: &str,
) -> PyResult<Bound<'py, PyBytes>> {
    let body = py_to_json(flags, "flags")?;
    let run = run_json(py, Command::CycloidDesign, &body, &Files::new(), true)?;
    let set = run
        .files
        .ok_or_else(|| input("cycloid design: no output files were made"))?;
    match set.get(file) {
        Some(bytes) => Ok(PyBytes::new(py, bytes)),
        None => {
            let names: Vec<&str> = set.names().collect();
            Err(input(format!(
                "cycloid design writes no {file} for this disc (it writes {}); an invalid disc gets no CAD files: see the document's findings",
                names.join(", ")
            )))
        }
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(study_run_value, m)?)?;
    m.add_function(wrap_pyfunction!(study_run_toml, m)?)?;
    m.add_function(wrap_pyfunction!(study_default, m)?)?;
    m.add_function(wrap_pyfunction!(cycloid_design, m)?)?;
    m.add_function(wrap_pyfunction!(cycloid_file, m)?)?;
    Ok(())
}
