//! `limbkit.chain.Chain`: a serial chain (seed 001 §2) with kinematics, dynamics, compliance and
//! IK, single-state and batch forms. Every number is SI: m, rad (m for prismatic joints), kg,
//! N·m (N), m/s², in the chain's base frame.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;

use limbkit::chain::{Chain as LibChain, ChainError, MAX_DOF, Transform};
use limbkit::study::chain::{IkMethod, ik as lib_ik};

use crate::convert::{Matrix, Vector, rows, slice1, slice1_len};
use crate::errors::{input, internal, lib_err};

/// A serial chain of revolute and prismatic joints (seed 001 Section 2), SI throughout.
#[pyclass(module = "limbkit.chain", name = "Chain", frozen)]
pub(crate) struct Chain {
    inner: LibChain,
}

fn row4(t: &Transform) -> [[f64; 4]; 4] {
    t.to_rows()
}

/// Copies a 4 × 4 pose into `out` (16 values, row-major).
fn put_pose(t: &Transform, out: &mut [f64]) {
    for (r, row) in row4(t).iter().enumerate() {
        out[4 * r..4 * r + 4].copy_from_slice(row);
    }
}

/// Runs `f(state index, output chunk)` over `n_states` chunks of `width` with the GIL released
/// and rayon; the first failing state (lowest index) is reported.
fn batch<F>(py: Python<'_>, n_states: usize, width: usize, f: F) -> PyResult<Vec<f64>>
where
    F: Fn(usize, &mut [f64]) -> Result<(), ChainError> + Sync + Send,
{
    let mut out = vec![0.0; n_states * width];
    let failed = py.detach(|| {
        if width == 0 {
            return None;
        }
        out.par_chunks_mut(width)
            .enumerate()
            .filter_map(|(k, chunk)| f(k, chunk).err().map(|e| (k, e)))
            .min_by_key(|(k, _)| *k)
    });
    match failed {
        None => Ok(out),
        Some((k, e)) => Err(prefixed(k, e)),
    }
}

fn prefixed(k: usize, e: ChainError) -> PyErr {
    let e = limbkit::Error::from(e);
    let msg = format!("state {k}: {e}");
    if e.is_input_error() {
        input(msg)
    } else {
        internal(msg)
    }
}

fn arr2<'py>(
    py: Python<'py>,
    shape: (usize, usize),
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    Array2::from_shape_vec(shape, v)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| internal(format!("array shape: {e}")))
}

fn arr3<'py>(
    py: Python<'py>,
    shape: (usize, usize, usize),
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    Array3::from_shape_vec(shape, v)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| internal(format!("array shape: {e}")))
}

impl Chain {
    fn n(&self) -> usize {
        self.inner.dof()
    }

    /// The N states of `field` (shape (N, dof)), and N checked against `expect`.
    fn states(
        &self,
        a: &Matrix<'_>,
        field: &str,
        expect: Option<usize>,
    ) -> PyResult<(usize, Vec<f64>)> {
        let (n_states, data) = rows(a, field, self.n())?;
        if let Some(e) = expect
            && e != n_states
        {
            return Err(input(format!(
                "{field}: expected {e} states (as many as q), got {n_states}"
            )));
        }
        Ok((n_states, data))
    }
}

#[pymethods]
impl Chain {
    /// A built-in model: "prosthesis3" (seed 001 Table 1's above-knee prosthesis, gravity along
    /// +x0) or "puma560" (Corke's Puma 560, standard DH, gravity −z).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        LibChain::builtin(name)
            .map(|inner| Self { inner })
            .map_err(lib_err)
    }

    /// A chain from a DH model file's TOML text; `source_name` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, source_name = "<string>"))]
    fn from_toml_str(text: &str, source_name: &str) -> PyResult<Self> {
        LibChain::from_toml_str(text, source_name)
            .map(|inner| Self { inner })
            .map_err(lib_err)
    }

    /// A chain from URDF text; `gravity` (m/s², base axes, 3 values) defaults to
    /// (0, 0, −9.80665) since URDF carries none.
    #[staticmethod]
    #[pyo3(signature = (text, gravity = None))]
    fn from_urdf_str(text: &str, gravity: Option<[f64; 3]>) -> PyResult<Self> {
        let g = gravity.unwrap_or(limbkit::chain::URDF_DEFAULT_GRAVITY);
        LibChain::from_urdf_str(text, g)
            .map(|inner| Self { inner })
            .map_err(lib_err)
    }

    /// A chain from a URDF: `source` is URDF text (it contains "<") or a path (str or
    /// os.PathLike) of a .urdf file. `gravity` (m/s², base axes) defaults to (0, 0, −9.80665)
    /// since URDF carries none.
    #[staticmethod]
    #[pyo3(signature = (source, gravity = None))]
    fn from_urdf(source: &Bound<'_, PyAny>, gravity: Option<[f64; 3]>) -> PyResult<Self> {
        let text = text_or_file(source, "<")?;
        Self::from_urdf_str(&text, gravity)
    }

    /// A chain from a DH model file (the format of `limbkit chain show --print-model`):
    /// `source` is its TOML text (it contains "=") or a path (str or os.PathLike).
    #[staticmethod]
    fn from_toml(source: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = text_or_file(source, "=")?;
        let name = source
            .extract::<String>()
            .ok()
            .filter(|s| !s.contains('='))
            .unwrap_or_else(|| "<string>".into());
        Self::from_toml_str(&text, &name)
    }

    /// Model name.
    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.n()
    }

    /// Gravity vector (m/s², base axes).
    #[getter]
    fn gravity_vector(&self) -> [f64; 3] {
        self.inner.gravity()
    }

    /// Total mass of the links (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The chain with another gravity vector (m/s², base axes).
    fn with_gravity(&self, gravity: [f64; 3]) -> PyResult<Self> {
        self.inner
            .clone()
            .with_gravity(gravity)
            .map(|inner| Self { inner })
            .map_err(lib_err)
    }

    /// The chain as URDF text (its internal form: every joint about its own z axis).
    fn to_urdf(&self) -> PyResult<String> {
        self.inner.to_urdf().map_err(lib_err)
    }

    /// Pose of the end frame in the base frame at `q` (rad / m): a 4 × 4 homogeneous matrix
    /// (translation in m). With `all_frames=True`, the (dof + 1, 4, 4) poses of every link frame
    /// then the end frame.
    #[pyo3(signature = (q, all_frames = false))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        all_frames: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q = slice1_len(&q, "q", self.n())?;
        if all_frames {
            let frames = self.inner.frames(&q).map_err(lib_err)?;
            let mut v = vec![0.0; frames.len() * 16];
            for (t, out) in frames.iter().zip(v.chunks_mut(16)) {
                put_pose(t, out);
            }
            Ok(arr3(py, (frames.len(), 4, 4), v)?.into_any())
        } else {
            let t = self.inner.end_pose(&q).map_err(lib_err)?;
            let mut v = vec![0.0; 16];
            put_pose(&t, &mut v);
            Ok(arr2(py, (4, 4), v)?.into_any())
        }
    }

    /// Geometric Jacobian of the end frame (6 × dof, base axes, rows [vx, vy, vz, ωx, ωy, ωz]:
    /// m/s and rad/s per rad/s of joint speed), as Pinocchio's LOCAL_WORLD_ALIGNED.
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = slice1_len(&q, "q", self.n())?;
        let j = self.inner.jacobian(&q).map_err(lib_err)?;
        let n = self.n();
        let v = (0..6)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| j[(r, c)])
            .collect();
        arr2(py, (6, n), v)
    }

    /// Inverse dynamics by RNEA: τ = M(q) q̈ + C(q, q̇) q̇ + G(q) (N·m or N per joint;
    /// seed001.eq15) with the chain's gravity, rotor inertia included.
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        qd: Vector<'py>,
        qdd: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n();
        let (q, qd, qdd) = (
            slice1_len(&q, "q", n)?,
            slice1_len(&qd, "qd", n)?,
            slice1_len(&qdd, "qdd", n)?,
        );
        let mut tau = [0.0; MAX_DOF];
        self.inner
            .rnea_into(&q, &qd, &qdd, &mut tau[..n])
            .map_err(lib_err)?;
        Ok(PyArray1::from_slice(py, &tau[..n]))
    }

    /// Joint-space mass matrix M(q) (dof × dof, kg·m² / kg) by the composite-rigid-body
    /// algorithm, rotor inertia on the diagonal.
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.n();
        let q = slice1_len(&q, "q", n)?;
        let mut m = vec![0.0; n * n];
        self.inner.mass_matrix_into(&q, &mut m).map_err(lib_err)?;
        arr2(py, (n, n), m)
    }

    /// Gravity torque G(q) = τ(q, 0, 0) (N·m or N per joint).
    fn gravity<'py>(&self, py: Python<'py>, q: Vector<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = slice1_len(&q, "q", self.n())?;
        let g = self.inner.gravity_torque(&q).map_err(lib_err)?;
        Ok(PyArray1::from_slice(py, g.as_slice()))
    }

    /// Coriolis and centrifugal torque C(q, q̇) q̇ (N·m or N per joint).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        qd: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n();
        let (q, qd) = (slice1_len(&q, "q", n)?, slice1_len(&qd, "qd", n)?);
        let c = self.inner.coriolis_torque(&q, &qd).map_err(lib_err)?;
        Ok(PyArray1::from_slice(py, c.as_slice()))
    }

    /// Forward dynamics q̈ = M⁻¹(τ − C q̇ − G) (rad/s² or m/s² per joint) for joint efforts
    /// `tau` (N·m or N).
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        qd: Vector<'py>,
        tau: Vector<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n();
        let (q, qd, tau) = (
            slice1_len(&q, "q", n)?,
            slice1_len(&qd, "qd", n)?,
            slice1_len(&tau, "tau", n)?,
        );
        let qdd = self
            .inner
            .forward_dynamics(&q, &qd, &tau)
            .map_err(lib_err)?;
        Ok(PyArray1::from_slice(py, qdd.as_slice()))
    }

    /// Translational compliance C_x = Jp K⁻¹ Jpᵀ (3 × 3, m/N, base axes; seed001.eq21) for joint
    /// stiffnesses `stiffness` (N·m/rad, N/m for prismatic joints). With `full=True` the 6 × 6
    /// J K⁻¹ Jᵀ mapping a wrench [f (N); m (N·m)] to [δp (m); δφ (rad)].
    #[pyo3(signature = (q, stiffness, full = false))]
    fn compliance<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        stiffness: Vector<'py>,
        full: bool,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.n();
        let (q, k) = (
            slice1_len(&q, "q", n)?,
            slice1_len(&stiffness, "stiffness", n)?,
        );
        if full {
            let c = self.inner.compliance6(&q, &k).map_err(lib_err)?;
            arr2(py, (6, 6), (0..36).map(|i| c[(i / 6, i % 6)]).collect())
        } else {
            let c = self.inner.compliance(&q, &k).map_err(lib_err)?;
            arr2(py, (3, 3), (0..9).map(|i| c[(i / 3, i % 3)]).collect())
        }
    }

    /// End-point deflection δχ = C_x F (m, base axes; seed001.eq20) under force `force` (N,
    /// base axes) at the end-frame origin.
    fn deflection<'py>(
        &self,
        py: Python<'py>,
        q: Vector<'py>,
        stiffness: Vector<'py>,
        force: [f64; 3],
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let n = self.n();
        let (q, k) = (
            slice1_len(&q, "q", n)?,
            slice1_len(&stiffness, "stiffness", n)?,
        );
        let d = self.inner.deflection(&q, &k, force).map_err(lib_err)?;
        Ok(PyArray1::from_slice(py, d.as_slice()))
    }

    /// Inverse kinematics of the end-frame origin at `target` (m, base axes). `method`:
    /// "auto" (the corrected closed form of seed 001 Eqs 4–6 with every branch when the chain
    /// has Table 1's geometry, else damped least squares), "closed_form" or "numeric" (damped
    /// least squares from `q0`, default the middle of each joint's range). Returns a list of
    /// dicts {"branch": str, "q": ndarray (rad / m), "within_limits": bool}, one per branch.
    #[pyo3(signature = (target, method = "auto", q0 = None))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        target: [f64; 3],
        method: &str,
        q0: Option<Vector<'py>>,
    ) -> PyResult<Bound<'py, PyList>> {
        let method = match method {
            "auto" => IkMethod::for_chain(&self.inner, false),
            "closed_form" => IkMethod::ClosedForm,
            "numeric" => IkMethod::DampedLeastSquares,
            other => {
                return Err(input(format!(
                    "method: '{other}' is not one of auto, closed_form, numeric"
                )));
            }
        };
        let q0 = match &q0 {
            Some(a) => Some(slice1(a, "q0")?.into_owned()),
            None => None,
        };
        let out = lib_ik(&self.inner, target, method, q0.as_deref()).map_err(lib_err)?;
        let list = PyList::empty(py);
        for s in &out.ik_solutions {
            let d = PyDict::new(py);
            d.set_item("branch", &s.branch)?;
            d.set_item("q", PyArray1::from_slice(py, &s.q))?;
            d.set_item("within_limits", s.within_limits)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// End poses for N states `q` (N, dof): (N, 4, 4); GIL released, parallel.
    fn fk_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let n = self.n();
        let out = batch(py, ns, 16, |k, o| {
            let t = self.inner.end_pose(&q[k * n..(k + 1) * n])?;
            put_pose(&t, o);
            Ok(())
        })?;
        arr3(py, (ns, 4, 4), out)
    }

    /// Jacobians for N states (N, 6, dof); see `jacobian`.
    fn jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let n = self.n();
        let out = batch(py, ns, 6 * n, |k, o| {
            let mut cols = [[0.0; 6]; MAX_DOF];
            self.inner
                .jacobian_into(&q[k * n..(k + 1) * n], &mut cols[..n])?;
            for (c, col) in cols[..n].iter().enumerate() {
                for (r, v) in col.iter().enumerate() {
                    o[r * n + c] = *v;
                }
            }
            Ok(())
        })?;
        arr3(py, (ns, 6, n), out)
    }

    /// RNEA torques for N states: `q`, `qd`, `qdd` of shape (N, dof) → (N, dof) (N·m or N);
    /// GIL released, parallel, allocation-free per state.
    fn rnea_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
        qd: Matrix<'py>,
        qdd: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let (_, qd) = self.states(&qd, "qd", Some(ns))?;
        let (_, qdd) = self.states(&qdd, "qdd", Some(ns))?;
        let n = self.n();
        let out = batch(py, ns, n, |k, o| {
            let r = k * n..(k + 1) * n;
            self.inner
                .rnea_into(&q[r.clone()], &qd[r.clone()], &qdd[r], o)
        })?;
        arr2(py, (ns, n), out)
    }

    /// Mass matrices for N states (N, dof, dof) (kg·m² / kg).
    fn mass_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let n = self.n();
        let out = batch(py, ns, n * n, |k, o| {
            self.inner.mass_matrix_into(&q[k * n..(k + 1) * n], o)
        })?;
        arr3(py, (ns, n, n), out)
    }

    /// Gravity torques for N states (N, dof) (N·m or N).
    fn gravity_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let n = self.n();
        let out = batch(py, ns, n, |k, o| {
            let g = self.inner.gravity_torque(&q[k * n..(k + 1) * n])?;
            o.copy_from_slice(g.as_slice());
            Ok(())
        })?;
        arr2(py, (ns, n), out)
    }

    /// Coriolis and centrifugal torques C(q, q̇) q̇ for N states (N, dof) (N·m or N).
    fn coriolis_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
        qd: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let (_, qd) = self.states(&qd, "qd", Some(ns))?;
        let n = self.n();
        let out = batch(py, ns, n, |k, o| {
            let r = k * n..(k + 1) * n;
            let c = self.inner.coriolis_torque(&q[r.clone()], &qd[r])?;
            o.copy_from_slice(c.as_slice());
            Ok(())
        })?;
        arr2(py, (ns, n), out)
    }

    /// Forward dynamics for N states (N, dof) (rad/s² or m/s²).
    fn forward_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        q: Matrix<'py>,
        qd: Matrix<'py>,
        tau: Matrix<'py>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (ns, q) = self.states(&q, "q", None)?;
        let (_, qd) = self.states(&qd, "qd", Some(ns))?;
        let (_, tau) = self.states(&tau, "tau", Some(ns))?;
        let n = self.n();
        let out = batch(py, ns, n, |k, o| {
            let r = k * n..(k + 1) * n;
            self.inner
                .forward_dynamics_into(&q[r.clone()], &qd[r.clone()], &tau[r], o)
        })?;
        arr2(py, (ns, n), out)
    }

    fn __repr__(&self) -> String {
        format!("Chain(name={:?}, dof={})", self.inner.name(), self.n())
    }
}

/// `source` itself when it is a str containing `marker` (inline text), else the text of the
/// file it names (str or os.PathLike), read with the library's size cap.
fn text_or_file(source: &Bound<'_, PyAny>, marker: &str) -> PyResult<String> {
    if let Ok(s) = source.extract::<String>()
        && s.contains(marker)
    {
        return Ok(s);
    }
    let path: std::path::PathBuf = source
        .extract()
        .map_err(|_| input("source: expected text, a str path or an os.PathLike"))?;
    let bytes =
        limbkit::limits::read_file(&path).map_err(|e| input(format!("{}: {e}", path.display())))?;
    String::from_utf8(bytes).map_err(|_| input(format!("{}: not UTF-8 text", path.display())))
}

/// A 1-D array from a vector (helper for other modules).
#[allow(dead_code)]
pub(crate) fn vec1(py: Python<'_>, v: Vec<f64>) -> Bound<'_, PyArray1<f64>> {
    Array1::from_vec(v).into_pyarray(py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Chain>()
}
