//! `limbkit.optimize.pso` (compiled part): the library's particle swarm (seeded, Deb's
//! feasibility rules) on a Python objective, called per point or vectorised per swarm.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use limbkit::optimize::pso::{Control, Parallelism, Pso};
use limbkit::optimize::{Point, Problem, Space};

use crate::errors::{input, lib_err};

/// A Python objective as a [`Problem`]. Errors raised by the callable are kept (the first one)
/// and stop the run; the point gets an infinite objective meanwhile.
struct PyProblem {
    space: Space,
    constraints: usize,
    objective: Py<PyAny>,
    vectorized: bool,
    error: Mutex<Option<PyErr>>,
    cancel: AtomicBool,
}

impl PyProblem {
    fn fail(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(e);
        }
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// f and g from one call's return value: a float, or (float, sequence of m floats).
    fn point_result(&self, r: &Bound<'_, PyAny>, g: &mut [f64]) -> PyResult<f64> {
        if self.constraints == 0 {
            return r.extract::<f64>();
        }
        let (f, gs): (f64, Vec<f64>) = r.extract()?;
        if gs.len() != g.len() {
            return Err(input(format!(
                "objective: returned {} constraint values, expected {}",
                gs.len(),
                g.len()
            )));
        }
        g.copy_from_slice(&gs);
        Ok(f)
    }

    /// f (n) and g (n × m) from a vectorised call's return value: an array, or (array, array).
    fn block_result(&self, r: &Bound<'_, PyAny>, f: &mut [f64], g: &mut [f64]) -> PyResult<()> {
        let n = f.len();
        let fv = if self.constraints == 0 {
            r.clone()
        } else {
            r.cast::<PyTuple>()?.get_item(0)?
        };
        let fa: Vec<f64> = numpy_vec(&fv)?;
        if fa.len() != n {
            return Err(input(format!(
                "objective: returned {} values for {n} particles",
                fa.len()
            )));
        }
        f.copy_from_slice(&fa);
        if self.constraints > 0 {
            let ga: Vec<f64> = numpy_vec(&r.cast::<PyTuple>()?.get_item(1)?)?;
            if ga.len() != g.len() {
                return Err(input(format!(
                    "objective: returned {} constraint values, expected {} ({n} particles × {})",
                    ga.len(),
                    g.len(),
                    self.constraints
                )));
            }
            g.copy_from_slice(&ga);
        }
        Ok(())
    }
}

/// The float64 elements of an array-like, flattened in C order.
fn numpy_vec(obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("ascontiguousarray", (obj, "float64"))?;
    let arr = arr.call_method0("ravel")?;
    let a = arr.cast::<PyArray1<f64>>()?.readonly();
    Ok(a.as_slice()?.to_vec())
}

impl Problem for PyProblem {
    fn space(&self) -> &Space {
        &self.space
    }

    fn constraints(&self) -> usize {
        self.constraints
    }

    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        if self.cancel.load(Ordering::Relaxed) {
            return f64::INFINITY;
        }
        Python::attach(|py| {
            let arg = PyArray1::from_slice(py, x.as_slice());
            let r = self
                .objective
                .call1(py, (arg,))
                .and_then(|r| self.point_result(r.bind(py), g));
            r.unwrap_or_else(|e| {
                self.fail(e);
                f64::INFINITY
            })
        })
    }

    fn evaluate_block(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) -> bool {
        if !self.vectorized {
            return false;
        }
        if self.cancel.load(Ordering::Relaxed) {
            f.fill(f64::INFINITY);
            return true;
        }
        Python::attach(|py| {
            let n = f.len();
            let d = self.space.dim();
            let r = PyArray1::from_slice(py, x)
                .reshape([n, d])
                .and_then(|a: Bound<'_, PyArray2<f64>>| self.objective.call1(py, (a,)))
                .and_then(|r| self.block_result(r.bind(py), f, g));
            if let Err(e) = r {
                self.fail(e);
                f.fill(f64::INFINITY);
            }
        });
        true
    }
}

/// Minimises `objective` over the box `lo`..`hi` with seed `seed`; returns the outcome as a
/// dict (the library's `Outcome`: status, seed, best_x, best_value, feasible, violation,
/// constraints, generations, evaluations, objective_calls, history) or raises the objective's
/// first error.
#[pyfunction]
#[pyo3(signature = (objective, lo, hi, *, seed, constraints = 0, vectorized = false, preset = "clerc_kennedy", particles = None, generations = None, target = None, max_evaluations = None))]
#[allow(clippy::too_many_arguments)]
fn pso<'py>(
    py: Python<'py>,
    objective: Py<PyAny>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    seed: u64,
    constraints: usize,
    vectorized: bool,
    preset: &str,
    particles: Option<usize>,
    generations: Option<usize>,
    target: Option<f64>,
    max_evaluations: Option<u64>,
) -> PyResult<Bound<'py, PyDict>> {
    let base = match preset {
        "clerc_kennedy" => Pso::clerc_kennedy(),
        "ege_kucuk_2023" => Pso::ege_kucuk_2023(),
        "bratton_kennedy_2007" => Pso::bratton_kennedy_2007(),
        "shi_eberhart_1998" => Pso::shi_eberhart_1998(),
        other => {
            return Err(input(format!(
                "preset: '{other}' is not one of clerc_kennedy, ege_kucuk_2023, bratton_kennedy_2007, shi_eberhart_1998"
            )));
        }
    };
    let mut b = base
        .to_builder()
        .parallelism(Parallelism::Serial)
        .target(target)
        .max_evaluations(max_evaluations);
    if let Some(p) = particles {
        b = b.particles(p);
    }
    if let Some(g) = generations {
        b = b.generations(g);
    }
    let settings = b.build().map_err(lib_err)?;
    let space = Space::continuous_box(&lo, &hi).map_err(lib_err)?;
    let problem = PyProblem {
        space,
        constraints,
        objective,
        vectorized,
        error: Mutex::new(None),
        cancel: AtomicBool::new(false),
    };
    let out = settings.minimize_with(&problem, seed, Control::with_cancel(&problem.cancel));
    if let Some(e) = problem.error.lock().ok().and_then(|mut s| s.take()) {
        return Err(e);
    }
    let d = PyDict::new(py);
    d.set_item("status", out.status.as_str())?;
    d.set_item("seed", out.seed)?;
    d.set_item("best_x", PyArray1::from_slice(py, &out.best_x))?;
    d.set_item("best_value", out.best_value)?;
    d.set_item("feasible", out.feasible)?;
    d.set_item("violation", out.violation)?;
    d.set_item("constraints", PyArray1::from_slice(py, &out.constraints))?;
    d.set_item("generations", out.generations)?;
    d.set_item("evaluations", out.evaluations)?;
    d.set_item("objective_calls", out.objective_calls)?;
    let h = PyDict::new(py);
    let hist = &out.history;
    h.set_item("best", PyArray1::from_slice(py, &hist.best))?;
    h.set_item(
        "best_violation",
        PyArray1::from_slice(py, &hist.best_violation),
    )?;
    h.set_item("mean", PyArray1::from_slice(py, &hist.mean))?;
    h.set_item(
        "feasible_fraction",
        PyArray1::from_slice(py, &hist.feasible_fraction),
    )?;
    h.set_item("evaluations", PyArray1::from_slice(py, &hist.evaluations))?;
    d.set_item("history", h)?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let sub = PyModule::new(m.py(), "optimize")?;
    sub.add_function(wrap_pyfunction!(pso, &sub)?)?;
    m.add_submodule(&sub)
}
