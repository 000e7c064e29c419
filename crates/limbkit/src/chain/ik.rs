//! General position inverse kinematics by damped least squares (Levenberg–Marquardt) with joint
//! limits, for chains without a closed form.
//!
//! Each iteration solves `Δq = Jpᵀ (Jp Jpᵀ + λ² E)⁻¹ e` for the position error `e = p* − p(q)`,
//! projects `q + Δq` onto the position limits, and accepts the step only if the error falls;
//! otherwise λ grows tenfold (and shrinks tenfold after a success). The solver is deterministic
//! (no random restarts) and starts from the caller's `q0`. Not reaching the target is an
//! outcome ([`DlsStatus`]), not an error: the best `q` found and its residual are returned.

use nalgebra::{Matrix3, Vector3};
use serde::Serialize;

use super::ChainError;
use super::model::{Chain, MAX_DOF};

/// Settings of [`Chain::ik_dls`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlsOptions {
    /// Initial damping λ (m). Default 1e-3 m.
    pub damping: f64,
    /// Converged when |p* − p(q)| ≤ this (m). Default 1e-10 m.
    pub tolerance: f64,
    /// Iteration cap. Default 500.
    pub max_iterations: usize,
    /// Keep every joint inside its position limits. Default true.
    pub respect_limits: bool,
}

impl Default for DlsOptions {
    fn default() -> Self {
        Self {
            damping: 1e-3,
            tolerance: 1e-10,
            max_iterations: 500,
            respect_limits: true,
        }
    }
}

/// How a damped-least-squares solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DlsStatus {
    /// The residual is within the tolerance.
    Converged,
    /// No step reduces the residual any more (target out of reach, or a local minimum at the
    /// joint limits).
    Stalled,
    /// The iteration cap was reached.
    MaxIterations,
}

impl std::fmt::Display for DlsStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DlsStatus::Converged => "converged",
            DlsStatus::Stalled => "stalled (target out of reach or blocked by joint limits)",
            DlsStatus::MaxIterations => "iteration limit reached",
        })
    }
}

/// Result of [`Chain::ik_dls`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DlsOutcome {
    /// Best joint vector found (rad or m).
    pub q: Vec<f64>,
    /// |p* − p(q)| at that joint vector (m).
    pub residual_m: f64,
    /// Iterations used.
    pub iterations: usize,
    /// How the solve ended.
    pub status: DlsStatus,
}

impl Chain {
    /// Joint vector placing the end-frame origin at `target` (m, base axes), starting from `q0`.
    ///
    /// # Errors
    /// [`ChainError::DofMismatch`] if `q0` has the wrong length; [`ChainError::InvalidModel`]
    /// for a non-finite target or start, or invalid options.
    pub fn ik_dls(
        &self,
        target: [f64; 3],
        q0: &[f64],
        opts: &DlsOptions,
    ) -> Result<DlsOutcome, ChainError> {
        self.check_len("q0", q0.len())?;
        if target.iter().chain(q0).any(|v| !v.is_finite()) {
            return Err(ChainError::InvalidModel {
                field: "ik target / start".into(),
                reason: "must be finite".into(),
            });
        }
        if !(opts.damping > 0.0 && opts.tolerance > 0.0 && opts.max_iterations > 0) {
            return Err(ChainError::InvalidModel {
                field: "ik options".into(),
                reason: "damping and tolerance must be positive, max_iterations at least 1".into(),
            });
        }
        let n = self.dof();
        let target = Vector3::from(target);
        let mut q = [0.0; MAX_DOF];
        q[..n].copy_from_slice(q0);
        if opts.respect_limits {
            self.project(&mut q[..n]);
        }
        let mut cols = [[0.0; 6]; MAX_DOF];
        let mut e = target - self.jacobian_into(&q[..n], &mut cols[..n])?.translation;
        let mut err = e.norm();
        let mut lambda = opts.damping;
        let mut it = 0;
        let mut status = DlsStatus::MaxIterations;
        while it < opts.max_iterations {
            if err <= opts.tolerance {
                status = DlsStatus::Converged;
                break;
            }
            it += 1;
            let mut jjt = Matrix3::zeros();
            for c in &cols[..n] {
                let v = Vector3::new(c[0], c[1], c[2]);
                jjt += v * v.transpose();
            }
            let mut accepted = false;
            while lambda < 1e6 {
                let a = jjt + Matrix3::identity() * (lambda * lambda);
                let Some(y) = a.lu().solve(&e) else {
                    lambda *= 10.0;
                    continue;
                };
                let mut trial = q;
                for (j, c) in cols[..n].iter().enumerate() {
                    trial[j] += c[0] * y.x + c[1] * y.y + c[2] * y.z;
                }
                if opts.respect_limits {
                    self.project(&mut trial[..n]);
                }
                let mut tcols = [[0.0; 6]; MAX_DOF];
                let te = target
                    - self
                        .jacobian_into(&trial[..n], &mut tcols[..n])?
                        .translation;
                if te.norm() < err {
                    q = trial;
                    cols = tcols;
                    e = te;
                    err = te.norm();
                    lambda = (lambda / 10.0).max(1e-9);
                    accepted = true;
                    break;
                }
                lambda *= 10.0;
            }
            if !accepted {
                status = if err <= opts.tolerance {
                    DlsStatus::Converged
                } else {
                    DlsStatus::Stalled
                };
                break;
            }
        }
        if err <= opts.tolerance {
            status = DlsStatus::Converged;
        }
        Ok(DlsOutcome {
            q: q[..n].to_vec(),
            residual_m: err,
            iterations: it,
            status,
        })
    }

    /// Moves each joint variable onto its position range (the solver's projection step).
    fn project(&self, q: &mut [f64]) {
        for (qi, j) in q.iter_mut().zip(&self.joints) {
            if let Some([lo, hi]) = j.limits.position {
                *qi = qi.clamp(lo, hi);
            }
        }
    }
}
