//! `limbkit.gait` (compiled part): a gait file read into arrays, and the gait summary (the
//! CLI's `gait summarize --format json` document). Times s, angles as the file declares them
//! (the summary: deg in its `_deg` fields), moments N·m/kg.

use std::path::Path;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use limbkit::gait::read::{Input, read as lib_read};
use limbkit::gait::{GaitFiles, GaitOptions, NamedBytes, summarize_files};

use crate::convert::{py_to_json, to_py};
use crate::errors::{input, lib_err};

/// The bytes of the file at `path`, capped at the library's file limit.
fn read_bytes(path: &str, field: &str) -> PyResult<Vec<u8>> {
    limbkit::limits::read_file(Path::new(path)).map_err(|e| input(format!("{field}: {path}: {e}")))
}

/// Gait options from a dict with the study file's keys (`{"lowpass": "6 Hz", "heel_strike":
/// "force:FP2.ForY>20N", "subject_mass": "68.9 kg"}`).
fn options(obj: Option<&Bound<'_, PyAny>>) -> PyResult<GaitOptions> {
    match obj {
        None => Ok(GaitOptions::default()),
        Some(o) => {
            let v = py_to_json(o, "options")?;
            serde_json::from_value(v).map_err(|e| input(format!("gait options: {e}")))
        }
    }
}

/// Reads the gait file at `path` (CSV/TSV/text, C3D, OpenSim .mot/.sto, normative table; the
/// format from the extension unless `options["input_format"]` says). A recording becomes
/// {"kind": "recording", "source", "time_s": array (s), "rate_hz", "channels": {name: array},
/// "units": {name: declared unit or None}, "events": [{"side", "kind", "time_s"}]}; a normative
/// table {"kind": "normative", "source", "pct": array, "curves": {name: {"group", "mean",
/// "sd"}}}.
#[pyfunction]
#[pyo3(signature = (path, options = None))]
fn read<'py>(
    py: Python<'py>,
    path: &str,
    options: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = self::options(options)?;
    opts.check().map_err(lib_err)?;
    let bytes = read_bytes(path, "path")?;
    let d = PyDict::new(py);
    match lib_read(&bytes, path, opts.input_format, &opts.read_options()).map_err(lib_err)? {
        Input::Recording(rec) => {
            d.set_item("kind", "recording")?;
            d.set_item("source", &rec.source)?;
            d.set_item("time_s", PyArray1::from_slice(py, &rec.time_s))?;
            d.set_item("rate_hz", rec.rate_hz)?;
            let ch = PyDict::new(py);
            let units = PyDict::new(py);
            for c in &rec.channels {
                ch.set_item(&c.name, PyArray1::from_slice(py, &c.values))?;
                units.set_item(&c.name, c.unit.as_deref())?;
            }
            d.set_item("channels", ch)?;
            d.set_item("units", units)?;
            let events = PyList::empty(py);
            for e in &rec.events {
                let ed = PyDict::new(py);
                ed.set_item("side", e.side.map(|s| s.name()))?;
                ed.set_item("kind", to_py(py, &e.kind)?)?;
                ed.set_item("time_s", e.time_s)?;
                events.append(ed)?;
            }
            d.set_item("events", events)?;
        }
        Input::Normative(table) => {
            d.set_item("kind", "normative")?;
            d.set_item("source", &table.source)?;
            d.set_item("pct", PyArray1::from_slice(py, &table.pct))?;
            let curves = PyDict::new(py);
            for c in &table.curves {
                let cd = PyDict::new(py);
                cd.set_item("group", &c.group)?;
                cd.set_item("mean", PyArray1::from_slice(py, &c.mean))?;
                cd.set_item("sd", c.sd.as_ref().map(|s| PyArray1::from_slice(py, s)))?;
                curves.set_item(&c.name, cd)?;
            }
            d.set_item("curves", curves)?;
        }
    }
    Ok(d)
}

/// The gait summary of the file at `path` (with an OpenSim `moment_file` and `force_file`
/// when given): exactly the document of `limbkit gait summarize --format json`.
#[pyfunction]
#[pyo3(signature = (path, options = None, moment_file = None, force_file = None))]
fn summarize<'py>(
    py: Python<'py>,
    path: &str,
    options: Option<&Bound<'py, PyAny>>,
    moment_file: Option<&str>,
    force_file: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let opts = self::options(options)?;
    let bytes = read_bytes(path, "path")?;
    let moment = moment_file
        .map(|p| read_bytes(p, "moment_file"))
        .transpose()?;
    let force = force_file
        .map(|p| read_bytes(p, "force_file"))
        .transpose()?;
    let files = GaitFiles {
        file: NamedBytes {
            name: path,
            bytes: &bytes,
        },
        moment_file: moment
            .as_deref()
            .zip(moment_file)
            .map(|(b, n)| NamedBytes { name: n, bytes: b }),
        force_file: force
            .as_deref()
            .zip(force_file)
            .map(|(b, n)| NamedBytes { name: n, bytes: b }),
    };
    let out = py
        .detach(|| summarize_files(&files, &opts))
        .map_err(lib_err)?;
    to_py(py, &out)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let sub = PyModule::new(m.py(), "gait")?;
    sub.add_function(wrap_pyfunction!(read, &sub)?)?;
    sub.add_function(wrap_pyfunction!(summarize, &sub)?)?;
    m.add_submodule(&sub)
}
