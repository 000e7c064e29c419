//! Conversions at the boundary: quantities (SI floats or strings with units), float arrays,
//! JSON documents ↔ Python objects.

use std::borrow::Cow;

use numpy::ndarray::{ArrayBase, Data, Ix1, Ix2};
use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLike2};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

use limbkit::units::{Dimension, parse_quantity};

use crate::errors::{input, internal, lib_err};

/// A 1-D float64 array argument (lists and integer arrays are converted).
pub(crate) type Vector<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
/// A 2-D float64 array argument.
pub(crate) type Matrix<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// The SI value of `obj` for `field`: a float or int is SI, a string is read by
/// `limbkit::units::parse_quantity` as a quantity of dimension `dim` ("30 mm").
pub(crate) fn quantity(obj: &Bound<'_, PyAny>, field: &str, dim: Dimension) -> PyResult<f64> {
    if let Ok(s) = obj.cast::<PyString>() {
        let text = s.to_cow()?;
        return parse_quantity(&text, dim).map_err(|source| {
            lib_err(limbkit::Error::Unit {
                field: field.to_string(),
                source,
            })
        });
    }
    let v: f64 = obj.extract().map_err(|_| {
        input(format!(
            "{field}: expected a number (SI) or a string with a unit"
        ))
    })?;
    finite(field, v)
}

/// `v` if finite, else an `InputError` naming `field`.
pub(crate) fn finite(field: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(input(format!("{field}: {v} is not a finite number")))
    }
}

/// The elements of a 1-D array, checked finite, borrowed when contiguous.
pub(crate) fn slice1<'a>(a: &'a Vector<'_>, field: &str) -> PyResult<Cow<'a, [f64]>> {
    let v = match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
    };
    all_finite(field, &v)?;
    Ok(v)
}

/// A 1-D array of exactly `n` finite elements.
pub(crate) fn slice1_len<'a>(a: &'a Vector<'_>, field: &str, n: usize) -> PyResult<Cow<'a, [f64]>> {
    let v = slice1(a, field)?;
    if v.len() != n {
        return Err(input(format!(
            "{field}: expected {n} values (one per joint), got {}",
            v.len()
        )));
    }
    Ok(v)
}

/// A `(N, n)` array copied row-major into an owned buffer (so the computation can run with the
/// GIL released while Python code might change the array), checked finite; returns (N, data).
pub(crate) fn rows(a: &Matrix<'_>, field: &str, n: usize) -> PyResult<(usize, Vec<f64>)> {
    let view = a.as_array();
    let (rows, cols) = view.dim();
    if cols != n {
        return Err(input(format!(
            "{field}: expected an array of shape (N, {n}), got ({rows}, {cols})"
        )));
    }
    let data: Vec<f64> = owned2(&view);
    all_finite(field, &data)?;
    Ok((rows, data))
}

fn owned2<S: Data<Elem = f64>>(a: &ArrayBase<S, Ix2>) -> Vec<f64> {
    match a.as_slice() {
        Some(s) => s.to_vec(),
        None => a.iter().copied().collect(),
    }
}

/// Elements of a 1-D view as a vector.
#[allow(dead_code)]
pub(crate) fn owned1<S: Data<Elem = f64>>(a: &ArrayBase<S, Ix1>) -> Vec<f64> {
    a.iter().copied().collect()
}

/// An `InputError` naming the first non-finite element of `v`.
pub(crate) fn all_finite(field: &str, v: &[f64]) -> PyResult<()> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(input(format!(
            "{field}[{i}]: {} is not a finite number",
            v[i]
        ))),
    }
}

/// A JSON value as the Python object `json.loads` would give (dict, list, float, int, str,
/// bool, None).
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    v: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_bound_py_any(py)?,
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_bound_py_any(py)?
            } else if let Some(u) = n.as_u64() {
                u.into_bound_py_any(py)?
            } else {
                n.as_f64()
                    .ok_or_else(|| internal(format!("number {n} is not representable")))?
                    .into_bound_py_any(py)?
            }
        }
        Value::String(s) => s.into_bound_py_any(py)?,
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                dict.set_item(k, json_to_py(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// Any serialisable library result as a Python object (through its JSON form: field names and
/// units exactly as in the CLI's JSON).
pub(crate) fn to_py<'py, T: serde::Serialize>(
    py: Python<'py>,
    v: &T,
) -> PyResult<Bound<'py, PyAny>> {
    // As the CLI's JSON output: a non-finite number is refused (it would become null), as
    // an input error (an input too large or too small for the result).
    if let Some(path) = limbkit::report::finite::first_non_finite(v) {
        return Err(input(format!(
            "result `{path}` is not finite: an input is too large or too small for it"
        )));
    }
    let value =
        serde_json::to_value(v).map_err(|e| internal(format!("serialising a result: {e}")))?;
    json_to_py(py, &value)
}

/// A Python object (dict, list, str, number, bool, None) as JSON, through `json.dumps` (NaN and
/// infinities are refused).
pub(crate) fn py_to_json(obj: &Bound<'_, PyAny>, field: &str) -> PyResult<serde_json::Value> {
    let py = obj.py();
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("allow_nan", false)?;
    let text: String = json
        .call_method("dumps", (obj,), Some(&kwargs))
        .map_err(|e| input(format!("{field}: not representable as JSON: {e}")))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| input(format!("{field}: {e}")))
}
