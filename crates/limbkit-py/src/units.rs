//! `limbkit.units`: quantities with units → SI, by the library's one parser.

use pyo3::prelude::*;

use limbkit::units::{Dimension, parse_quantity};

use crate::errors::{input, lib_err};

/// The dimension named `name` (snake_case, as in `limbkit.units.dimensions()`).
pub(crate) fn dimension_named(name: &str) -> PyResult<Dimension> {
    Dimension::ALL
        .iter()
        .copied()
        .find(|d| d.name() == name || d.name().replace(' ', "_") == name)
        .ok_or_else(|| {
            let known: Vec<String> = Dimension::ALL
                .iter()
                .map(|d| d.name().replace(' ', "_"))
                .collect();
            input(format!(
                "dimension: unknown '{name}'; known: {}",
                known.join(", ")
            ))
        })
}

/// The SI value of `text` ("30 mm" → 0.03, "33 deg" → 0.5760, "4000 mAh" → 14400). With
/// `dimension` ("length", "angle", …) the unit must be of that dimension; without, the unit
/// decides (a bare number is SI).
#[pyfunction]
#[pyo3(signature = (text, dimension = None))]
fn parse(text: &str, dimension: Option<&str>) -> PyResult<f64> {
    let field = "quantity";
    let unit_err = |source| {
        lib_err(limbkit::Error::Unit {
            field: field.to_string(),
            source,
        })
    };
    match dimension {
        Some(name) => parse_quantity(text, dimension_named(name)?).map_err(unit_err),
        None => {
            // The first dimension whose spellings contain the unit (each spelling belongs to
            // exactly one); a bare number parses as a ratio, i.e. SI.
            let mut first_err = None;
            for &d in Dimension::ALL.iter() {
                match parse_quantity(text, d) {
                    Ok(v) => return Ok(v),
                    Err(e) => {
                        first_err.get_or_insert(e);
                    }
                }
            }
            match first_err {
                Some(e) => Err(unit_err(e)),
                None => Err(input("quantity: no dimension known")),
            }
        }
    }
}

/// The dimension of `text`'s unit ("30 mm" → "length"), `None` for a bare number.
#[pyfunction]
fn dimension_of(text: &str) -> PyResult<Option<String>> {
    let unit = text
        .trim()
        .trim_start_matches(|c: char| c.is_ascii_digit() || "+-.eE ".contains(c));
    if unit.is_empty() {
        return Ok(None);
    }
    match limbkit::units::dimension_of(unit) {
        Some((d, _)) => Ok(Some(d.name().replace(' ', "_"))),
        None => Err(input(format!(
            "quantity: unknown unit '{unit}' in '{text}'"
        ))),
    }
}

/// The dimension names `parse` accepts, each with its SI unit.
#[pyfunction]
fn dimensions() -> Vec<(String, &'static str)> {
    Dimension::ALL
        .iter()
        .map(|d| (d.name().replace(' ', "_"), d.si_unit()))
        .collect()
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let sub = PyModule::new(m.py(), "units")?;
    sub.add_function(wrap_pyfunction!(parse, &sub)?)?;
    sub.add_function(wrap_pyfunction!(dimension_of, &sub)?)?;
    sub.add_function(wrap_pyfunction!(dimensions, &sub)?)?;
    m.add_submodule(&sub)
}
