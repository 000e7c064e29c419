//! The load-disturbance mode made fast for design search: everything that does not depend on
//! the link masses is computed once per trajectory, drive and setting; a mass design then costs
//! a few flops per substep (stepped engine) or a few hundred flops in all (superposition).
//!
//! **Why it can be fast.** Inverse dynamics are linear in each link's inertial parameters, so a
//! design whose link `i` has its mass and inertia tensor scaled by `s_i` (COM unchanged) loads
//! joint `j` with `τ_j(t) = Σ_i s_i B_ji(t)`, where `B(t)` is the per-link torque split of the
//! rigid-body model along the desired trajectory ([`crate::chain::Chain::torque_by_link_into`]).
//! [`LoadDisturbanceModel::new`] evaluates `B` at every RK4 stage time once, and builds each
//! motor's RK4 substep as a fixed linear map ([`super::sim::Rk4Map`]).
//!
//! **Stepped engine** ([`LoadDisturbanceModel::simulate`]): the full closed loop (PID with its
//! clamp and anti-windup, RK4 map per substep, trapezoid energies) with `τ_j` formed from `B`
//! on the fly; no RNEA, no allocation. It produces every figure of
//! [`super::sim::SimOutcome`] and, on request, the time series.
//!
//! **Superposition** ([`LoadDisturbanceModel::evaluate`]): while no PID output reaches the
//! voltage limit (`|u'_k| ≤ V` at every sample, see [`super::pid`]), the controller, the motor
//! and the RK4 recursion are all linear, so every signal of joint `j` is affine in the scales:
//! `y(s) = y⁰ + Σ_i s_i yⁱ`, where `y⁰` is the response to the reference alone (rest start on
//! the trajectory, no load) and `yⁱ` the response to link `i`'s load alone (zero reference,
//! zero start). The model simulates these `n + 1` responses once (without the clamp) and keeps
//! (a) `max_k |u'ᵃ_k|` and `max_k |eᵃ_k|`, (b) the per-sample `u'ᵃ_k` and `eᵃ_k`, and (c) the
//! trapezoid Gram sums `Σ w vᵃ iᵇ`, `Σ w iᵃ iᵇ`, `Σ w ωᵃ iᵇ` over the substep grid. With
//! `s̃ = (1, s_1, …, s_n)`, a design's energies are then the quadratic forms
//! `E_T = h s̃ᵀ T s̃`, `E_R = h Ra s̃ᵀ R s̃`, `E_E = h Kb s̃ᵀ W s̃`, `E_L = E_T − E_R − E_E`. The
//! linear regime is certified per joint: first by the bound `Σ_a |s̃_a| max_k |u'ᵃ_k| ≤ V`,
//! else exactly sample by sample; a joint that leaves it (the clamp acts), a clipped
//! regeneration setting, or an unstable loop (non-finite responses) is simulated by the stepped
//! engine instead. Both paths give the same numbers to round-off (tested against the plain
//! RNEA-calling reference [`super::sim::simulate_reference`]).

pub mod drive;

use std::borrow::Cow;

use rayon::prelude::*;
use serde::Serialize;

use super::error::{ActuatorError, param};
use super::power::{EnergyParts, Regeneration};
use super::sim::{
    ActuatorResult, Divergence, DriveSpec, Feedforward, Grid, JointReference, JointRun, JointTrace,
    Mode, Rk4Map, STABLE_RADIUS, SimOutcome, SimSettings, SimStatus, Trace, check_drives,
    feedforward_ld, loop_spectral_radius, run_joint,
};
use crate::chain::{Chain, MAX_DOF};
use crate::trajectory::Trajectory;

/// A response larger than this (in any signal) marks the unclamped loop as unstable.
const UNSTABLE: f64 = 1e12;
/// Relative margin below the voltage limit within which superposition is not trusted.
const MARGIN: f64 = 1e-9;

/// The superposition data of one joint (`n + 1` responses, index `a = 0` the reference).
#[derive(Debug, Clone, PartialEq)]
struct JointSuperposition {
    /// `u'ᵃ_k`, k-major: `u[k * (n + 1) + a]`, k = 0..N−1.
    u: Vec<f64>,
    /// `eᵃ_k`, k = 0..=N.
    e: Vec<f64>,
    /// `max_k |u'ᵃ_k|`.
    umax: Vec<f64>,
    /// `max_k |eᵃ_k|`.
    emax: Vec<f64>,
    /// Gram sums (n+1)², row-major: `Σ w vᵃ iᵇ`.
    gt: Vec<f64>,
    /// `Σ w iᵃ iᵇ`.
    gr: Vec<f64>,
    /// `Σ w ωᵃ iᵇ`.
    ge: Vec<f64>,
}

/// How one joint of a design was evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EvalPath {
    /// Quadratic forms of the precomputed responses (linear regime certified).
    Superposition,
    /// The stepped closed-loop engine.
    Stepped,
}

/// A design's energies from [`LoadDisturbanceModel::evaluate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignEnergy {
    /// Joints used (the first `n` entries of the arrays).
    pub joints: usize,
    /// Completed, poor tracking, or diverged (then a stopped joint's energies cover its
    /// simulated part only, all finite, and `total_energy_j` is `None`).
    pub status: SimStatus,
    /// Energy per joint under the regeneration setting (J).
    pub energy_j: [f64; MAX_DOF],
    /// Resistive part per joint (J).
    pub resistive_j: [f64; MAX_DOF],
    /// Inductive part per joint (J).
    pub inductive_j: [f64; MAX_DOF],
    /// EMF part per joint (J).
    pub emf_j: [f64; MAX_DOF],
    /// Largest tracking error per joint (rad).
    pub max_tracking_error_rad: [f64; MAX_DOF],
    /// How each joint was evaluated.
    pub path: [EvalPath; MAX_DOF],
    /// `false` where `max_tracking_error_rad` is the superposition bound (below the tracking
    /// tolerance), not the exact maximum (see [`LoadDisturbanceModel::evaluate_with`]).
    pub tracking_exact: [bool; MAX_DOF],
    /// Σ energy (J), `None` if diverged.
    pub total_energy_j: Option<f64>,
}

/// Precomputed load-disturbance model of one chain, trajectory, drive set and settings.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadDisturbanceModel {
    n: usize,
    grid: Grid,
    settings: SimSettings,
    drives: Vec<DriveSpec>,
    maps: Vec<Rk4Map>,
    /// `θ_d(t_k)` per joint, k = 0..=N.
    theta: Vec<Vec<f64>>,
    /// `θ̇_d(t_k)` per joint, k = 0..=N (rad/s).
    qd: Vec<Vec<f64>>,
    /// `θ̈_d(t_k)` per joint, k = 0..=N (rad/s²).
    qdd: Vec<Vec<f64>>,
    /// `θ̇_d` at every stage point, `qd_stage[idx * n + j]` (rad/s).
    qd_stage: Vec<f64>,
    /// Mass-independent feed-forward per joint, k = 0..N−1 (V).
    ff0: Vec<Vec<f64>>,
    /// Per-link torque split at every stage point: `basis[(idx * n + j) * n + i]` (N·m).
    basis: Vec<f64>,
    /// `None` for a joint whose unclamped loop is unstable or when regeneration is clipped.
    sup: Vec<Option<JointSuperposition>>,
    /// Spectral radius of each joint's unclamped loop ([`super::sim::loop_spectral_radius`]).
    rho: Vec<f64>,
}

impl LoadDisturbanceModel {
    /// Precomputes the model: the desired trajectory and the per-link torque split at every
    /// RK4 stage time, the RK4 maps, and (credited regeneration) the superposition responses.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for drives that do not fit the chain (one per joint, no
    /// rotor in the chain model), invalid drives or settings, or a trajectory whose span is not
    /// a whole number of sample times.
    pub fn new(
        chain: &Chain,
        trajectory: &Trajectory,
        drives: &[DriveSpec],
        settings: &SimSettings,
    ) -> Result<Self, ActuatorError> {
        let n = chain.dof();
        check_drives(chain, trajectory, drives)?;
        let grid = Grid::new(trajectory, settings)?;
        let npts = grid.stage_points();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let mut basis = vec![0.0; npts * n * n];
        let nsub2 = 2 * grid.substeps;
        let mut theta = vec![vec![0.0; grid.steps + 1]; n];
        let mut qd_k = vec![vec![0.0; grid.steps + 1]; n];
        let mut qd_stage = vec![0.0; npts * n];
        let mut qdd_k = vec![vec![0.0; grid.steps + 1]; n];
        let mut ff0 = vec![vec![0.0; grid.steps]; n];
        for idx in 0..npts {
            trajectory.eval_into(grid.stage_time(idx), &mut q, &mut qd, &mut qdd);
            chain
                .torque_by_link_into(&q, &qd, &qdd, &mut basis[idx * n * n..(idx + 1) * n * n])
                .map_err(|e| param("chain", chain.name(), &e.to_string()))?;
            qd_stage[idx * n..(idx + 1) * n].copy_from_slice(&qd);
            if idx % nsub2 == 0 {
                let k = idx / nsub2;
                for j in 0..n {
                    theta[j][k] = q[j];
                    qd_k[j][k] = qd[j];
                    qdd_k[j][k] = qdd[j];
                    if k < grid.steps {
                        ff0[j][k] =
                            feedforward_ld(settings.feedforward, &drives[j], qd[j], qdd[j], 0.0);
                    }
                }
            }
        }
        if basis.iter().any(|b| !b.is_finite()) {
            return Err(param(
                "trajectory",
                "",
                "the rigid-body torques along it are not finite",
            ));
        }
        let maps = drives.iter().map(|d| Rk4Map::new(d, grid.h())).collect();
        let rho = drives
            .iter()
            .map(|d| loop_spectral_radius(d, settings))
            .collect();
        let mut model = Self {
            n,
            grid,
            settings: *settings,
            drives: drives.to_vec(),
            maps,
            theta,
            qd: qd_k,
            qdd: qdd_k,
            qd_stage,
            ff0,
            basis,
            sup: vec![None; n],
            rho,
        };
        if settings.regeneration == Regeneration::Credited {
            for j in 0..n {
                if model.rho[j] <= STABLE_RADIUS {
                    model.sup[j] = model.superpose_with(
                        j,
                        &model.drives[j],
                        &model.maps[j],
                        &model.ff0[j],
                        &[],
                    );
                }
            }
        }
        Ok(model)
    }

    /// The time grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// `true` if joint `j`'s unclamped loop is stable and superposition is available for it.
    pub fn superposition_available(&self, j: usize) -> bool {
        self.sup.get(j).is_some_and(Option::is_some)
    }

    /// Spectral radius of joint `j`'s unclamped discrete loop (> 1: unstable; such a joint's
    /// runs end [`SimStatus::Diverged`] even when the voltage clamp keeps the states bounded).
    pub fn spectral_radius(&self, j: usize) -> f64 {
        self.rho.get(j).copied().unwrap_or(f64::NAN)
    }

    /// The divergence of the first unstable joint, if any.
    fn instability(&self) -> Option<Divergence> {
        let j = (0..self.n).find(|&j| self.rho[j].is_nan() || self.rho[j] > STABLE_RADIUS)?;
        Some(Divergence {
            joint: j,
            t_s: self.grid.t0,
            reason: format!(
                "the PID-motor loop of joint {} is unstable (spectral radius {:.4} per sample > 1): the gains do not suit this motor; the voltage clamp only bounds the oscillation",
                j + 1,
                self.rho[j]
            ),
        })
    }

    /// Joint `j`'s load at stage point `idx` for scales `s` (N·m).
    #[inline(always)]
    fn load(&self, j: usize, s: &[f64], idx: usize) -> f64 {
        let n = self.n;
        let b = &self.basis[(idx * n + j) * n..(idx * n + j + 1) * n];
        let mut t = 0.0;
        for i in 0..n {
            t += s[i] * b[i];
        }
        t
    }

    /// Joint `j`'s feed-forward voltage at the control instants for scales `scale` (V): the
    /// mass-independent part, plus the load term of the `Model` feed-forward (which allocates).
    fn feedforward(&self, j: usize, scale: &[f64]) -> Cow<'_, [f64]> {
        if self.settings.feedforward != Feedforward::Model {
            return Cow::Borrowed(&self.ff0[j]);
        }
        let d = &self.drives[j];
        let geff = d.gearbox.ratio * d.gearbox.efficiency;
        let m = &d.motor;
        Cow::Owned(
            (0..self.grid.steps)
                .map(|k| {
                    self.ff0[j][k]
                        + m.resistance_ohm * self.load(j, scale, 2 * k * self.grid.substeps)
                            / (geff * m.torque_constant_n_m_per_a)
                })
                .collect(),
        )
    }

    /// Joint `j` by the stepped engine with every figure, and its trace columns (actual, error,
    /// voltage, current, power, torque) if `trace`.
    #[allow(clippy::type_complexity)]
    fn run_traced(
        &self,
        j: usize,
        scale: &[f64],
        trace: bool,
    ) -> Result<(JointRun, Option<[Vec<f64>; 6]>), ActuatorError> {
        let feedforward = self.feedforward(j, scale);
        let reference = JointReference {
            theta: &self.theta[j],
            feedforward: &feedforward,
        };
        let mut cols: [Vec<f64>; 6] = Default::default();
        let run = {
            let [a, e, v, i, p, t] = &mut cols;
            let jt = trace.then_some(JointTrace {
                actual: a,
                error: e,
                voltage: v,
                current: i,
                power: p,
                torque: t,
            });
            self.run_stepped(j, scale, &reference, jt, true)?
        };
        Ok((run, trace.then_some(cols)))
    }

    /// Runs the stepped engine for joint `j` with the load formed from the basis (a 3-link
    /// specialisation for the prosthesis, the general form otherwise).
    fn run_stepped(
        &self,
        j: usize,
        scale: &[f64],
        reference: &JointReference<'_>,
        trace: Option<JointTrace<'_>>,
        full: bool,
    ) -> Result<JointRun, ActuatorError> {
        if full {
            self.run_stepped_as::<true>(j, scale, reference, trace)
        } else {
            self.run_stepped_as::<false>(j, scale, reference, trace)
        }
    }

    fn run_stepped_as<const FULL: bool>(
        &self,
        j: usize,
        scale: &[f64],
        reference: &JointReference<'_>,
        trace: Option<JointTrace<'_>>,
    ) -> Result<JointRun, ActuatorError> {
        self.run_drive_as::<FULL>(j, &self.drives[j], scale, reference, trace)
    }

    /// [`Self::run_stepped_as`] with `drive` in place of joint `j`'s own (same motor and
    /// gearbox, so the same RK4 map; other gains).
    fn run_drive_as<const FULL: bool>(
        &self,
        j: usize,
        drive: &DriveSpec,
        scale: &[f64],
        reference: &JointReference<'_>,
        trace: Option<JointTrace<'_>>,
    ) -> Result<JointRun, ActuatorError> {
        let args = (drive, &self.maps[j], &self.grid, &self.settings);
        if self.n == 3 {
            let (s0, s1, s2) = (scale[0], scale[1], scale[2]);
            let basis = &self.basis;
            run_joint::<FULL>(
                j,
                args.0,
                args.1,
                args.2,
                args.3,
                reference,
                |idx| {
                    let o = (idx * 3 + j) * 3;
                    let b: &[f64; 3] = basis[o..o + 3].try_into().unwrap_or(&[0.0; 3]);
                    s0 * b[0] + s1 * b[1] + s2 * b[2]
                },
                trace,
            )
        } else {
            run_joint::<FULL>(
                j,
                args.0,
                args.1,
                args.2,
                args.3,
                reference,
                |idx| self.load(j, scale, idx),
                trace,
            )
        }
    }

    /// The `n + 1` unclamped responses of joint `j` under drive `d` (its RK4 map `map`, its
    /// mass-independent feed-forward `ff0`, a mass-independent load `extra` at every stage
    /// point in the reference response, none if empty; module documentation); `None` if they
    /// are not finite (unstable loop).
    #[allow(clippy::needless_range_loop)] // k indexes the references, the loads and the outputs
    fn superpose_with(
        &self,
        j: usize,
        d: &DriveSpec,
        map: &Rk4Map,
        ff0: &[f64],
        extra: &[f64],
    ) -> Option<JointSuperposition> {
        let n = self.n;
        let na = n + 1;
        let m = &d.motor;
        let gb = d.gearbox.ratio;
        let g = &d.gains;
        let ts = self.grid.ts;
        let tf = self.settings.derivative_filter_s.unwrap_or(0.0);
        let ki_ts = g.ki_v_per_rad_s * ts;
        let steps = self.grid.steps;
        let nsub = self.grid.substeps;
        let geff = gb * d.gearbox.efficiency;
        let model_ff = self.settings.feedforward == Feedforward::Model;
        // States, PID memories per response.
        let mut x = vec![[0.0; 3]; na];
        x[0][2] = gb * self.theta[j][0];
        let mut sum = vec![0.0; na];
        let mut e_prev: Vec<Option<f64>> = vec![None; na];
        let mut d_prev = vec![0.0; na];
        let mut out = JointSuperposition {
            u: vec![0.0; steps * na],
            e: vec![0.0; (steps + 1) * na],
            umax: vec![0.0; na],
            emax: vec![0.0; na],
            gt: vec![0.0; na * na],
            gr: vec![0.0; na * na],
            ge: vec![0.0; na * na],
        };
        let mut v = vec![0.0; na];
        let mut loads = vec![[0.0; 3]; na];
        let gram = |out: &mut JointSuperposition, x: &[[f64; 3]], v: &[f64], w: f64| {
            for a in 0..na {
                for b in 0..na {
                    out.gt[a * na + b] += w * v[a] * x[b][0];
                    out.gr[a * na + b] += w * x[a][0] * x[b][0];
                    out.ge[a * na + b] += w * x[a][1] * x[b][0];
                }
            }
        };
        for k in 0..steps {
            let base = 2 * k * nsub;
            for a in 0..na {
                let reference = if a == 0 { self.theta[j][k] } else { 0.0 };
                let e = reference - x[a][2] / gb;
                let ep = e_prev[a].unwrap_or(e);
                let de = g.kd_v_s_per_rad * (e - ep);
                let dd = if tf > 0.0 {
                    (tf * d_prev[a] + de) / (tf + ts)
                } else {
                    de / ts
                };
                sum[a] += e;
                let ff = if a == 0 {
                    ff0[k]
                } else if model_ff {
                    // The Model feed-forward's load term, linear in link a's load.
                    m.resistance_ohm * self.basis[(base * n + j) * n + (a - 1)]
                        / (geff * m.torque_constant_n_m_per_a)
                } else {
                    0.0
                };
                v[a] = g.kp_v_per_rad * e + ki_ts * sum[a] + dd + ff;
                e_prev[a] = Some(e);
                d_prev[a] = dd;
                out.u[k * na + a] = v[a];
                out.e[k * na + a] = e;
                out.umax[a] = out.umax[a].max(v[a].abs());
                out.emax[a] = out.emax[a].max(e.abs());
            }
            for s in 0..nsub {
                let idx = base + 2 * s;
                let w = if s == 0 { 0.5 } else { 1.0 };
                gram(&mut out, &x, &v, w);
                loads[0] = if extra.is_empty() {
                    [0.0; 3]
                } else {
                    [extra[idx], extra[idx + 1], extra[idx + 2]]
                };
                for (i, l) in loads[1..].iter_mut().enumerate() {
                    let bij = |p: usize| self.basis[(p * n + j) * n + i];
                    *l = [bij(idx), bij(idx + 1), bij(idx + 2)];
                }
                for ((xa, va), l) in x.iter_mut().zip(&v).zip(&loads) {
                    *xa = map.apply(*xa, *va, l[0], l[1], l[2]);
                }
            }
            gram(&mut out, &x, &v, 0.5);
            if x.iter()
                .flatten()
                .any(|c| !(c.is_finite() && c.abs() < UNSTABLE))
            {
                return None;
            }
        }
        for (a, xa) in x.iter().enumerate() {
            let reference = if a == 0 { self.theta[j][steps] } else { 0.0 };
            let e = reference - xa[2] / gb;
            out.e[steps * na + a] = e;
            out.emax[a] = out.emax[a].max(e.abs());
        }
        let finite = out
            .gt
            .iter()
            .chain(&out.gr)
            .chain(&out.ge)
            .chain(&out.umax)
            .all(|v| v.is_finite() && v.abs() < UNSTABLE * UNSTABLE);
        finite.then_some(out)
    }

    fn check_scale(&self, scale: &[f64]) -> Result<(), ActuatorError> {
        if scale.len() != self.n {
            return Err(param(
                "mass scale",
                scale.len(),
                &format!("need one factor per link ({})", self.n),
            ));
        }
        if let Some(i) = scale.iter().position(|s| !(s.is_finite() && *s >= 0.0)) {
            return Err(param(
                &format!("mass_scale[{i}]"),
                scale[i],
                "must be finite and non-negative",
            ));
        }
        Ok(())
    }

    /// The stepped closed loop for mass scales `scale` (one factor per link, relative to the
    /// chain's masses): every figure of [`SimOutcome`], and the time series if `trace`.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn simulate(&self, scale: &[f64], trace: bool) -> Result<SimOutcome, ActuatorError> {
        self.check_scale(scale)?;
        let n = self.n;
        let mut tr = trace.then(|| Trace {
            t_s: (0..self.grid.steps)
                .map(|k| self.grid.control_time(k))
                .collect(),
            ..Trace::default()
        });
        let mut results = Vec::with_capacity(n);
        let mut divergence: Option<Divergence> = None;
        let mut simulated = self.grid.duration();
        // The joints are independent in this mode: run them in parallel (each joint's figures
        // do not depend on the thread count), then assemble in joint order.
        let runs: Vec<_> = (0..n)
            .into_par_iter()
            .map(|j| self.run_traced(j, scale, trace))
            .collect();
        for (j, run) in runs.into_iter().enumerate() {
            let (run, cols) = run?;
            if let (Some(t), Some(cols)) = (tr.as_mut(), cols) {
                let [a, e, v, i, p, tq] = cols;
                t.desired_rad
                    .push(self.theta[j][..self.grid.steps].to_vec());
                t.actual_rad.push(a);
                t.error_rad.push(e);
                t.voltage_v.push(v);
                t.current_a.push(i);
                t.power_w.push(p);
                t.torque_nm.push(tq);
                t.load_nm.push(
                    (0..self.grid.steps)
                        .map(|k| self.load(j, scale, 2 * k * self.grid.substeps))
                        .collect(),
                );
            }
            if let Some((t, reason)) = run.divergence {
                Divergence::keep_earliest(&mut divergence, j, t, reason);
                simulated = simulated.min(run.simulated_s);
            }
            results.push(run.result);
        }
        if divergence.is_none() {
            divergence = self.instability();
        }
        if let Some(t) = tr.as_mut() {
            // Trim every column to the common simulated length.
            let len = t
                .actual_rad
                .iter()
                .map(Vec::len)
                .min()
                .unwrap_or(0)
                .min(t.t_s.len());
            t.t_s.truncate(len);
            for c in [
                &mut t.desired_rad,
                &mut t.actual_rad,
                &mut t.error_rad,
                &mut t.voltage_v,
                &mut t.current_a,
                &mut t.power_w,
                &mut t.torque_nm,
                &mut t.load_nm,
            ] {
                for col in c.iter_mut() {
                    col.truncate(len);
                }
            }
        }
        Ok(SimOutcome::assemble(
            Mode::LoadDisturbance,
            &self.grid,
            &self.settings,
            results,
            divergence,
            simulated,
            tr,
        ))
    }

    /// The stepped closed loop for mass scales `scale` with joint `j` under `gains[j]` in place
    /// of the model's own gains (same motors, gearboxes and settings): every figure of
    /// [`SimOutcome`] but the time series, for gain tuning. A joint whose loop under its new
    /// gains is unstable ([`loop_spectral_radius`] > 1) ends the run [`SimStatus::Diverged`].
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or gains, a negative scale or
    /// an invalid gain.
    pub fn simulate_with_gains(
        &self,
        scale: &[f64],
        gains: &[super::pid::PidGains],
    ) -> Result<SimOutcome, ActuatorError> {
        self.check_scale(scale)?;
        if gains.len() != self.n {
            return Err(param("gains", gains.len(), "need one gain set per joint"));
        }
        let drives: Vec<DriveSpec> = (0..self.n)
            .map(|j| DriveSpec {
                gains: gains[j],
                ..self.drives[j]
            })
            .collect();
        for (j, d) in drives.iter().enumerate() {
            d.gains.validate(&format!("drive[{j}].controller"))?;
        }
        let runs: Vec<_> = (0..self.n)
            .into_par_iter()
            .map(|j| {
                let feedforward = self.feedforward(j, scale);
                let reference = JointReference {
                    theta: &self.theta[j],
                    feedforward: &feedforward,
                };
                self.run_drive_as::<true>(j, &drives[j], scale, &reference, None)
            })
            .collect();
        let mut results = Vec::with_capacity(self.n);
        let mut divergence: Option<Divergence> = None;
        let mut simulated = self.grid.duration();
        for (j, run) in runs.into_iter().enumerate() {
            let run = run?;
            if let Some((t, reason)) = run.divergence {
                Divergence::keep_earliest(&mut divergence, j, t, reason);
                simulated = simulated.min(run.simulated_s);
            }
            results.push(run.result);
        }
        if divergence.is_none() {
            divergence = (0..self.n).find_map(|j| {
                let rho = loop_spectral_radius(&drives[j], &self.settings);
                (rho.is_nan() || rho > STABLE_RADIUS).then(|| Divergence {
                    joint: j,
                    t_s: self.grid.t0,
                    reason: format!(
                        "the PID-motor loop of joint {} is unstable (spectral radius {rho:.4} per sample > 1)",
                        j + 1
                    ),
                })
            });
        }
        Ok(SimOutcome::assemble(
            Mode::LoadDisturbance,
            &self.grid,
            &self.settings,
            results,
            divergence,
            simulated,
            None,
        ))
    }

    /// A design's energies and tracking errors, by superposition where certified and by the
    /// stepped engine otherwise (module documentation). Allocates nothing on the
    /// superposition path.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn evaluate(&self, scale: &[f64]) -> Result<DesignEnergy, ActuatorError> {
        self.evaluate_with(scale, true)
    }

    /// As [`LoadDisturbanceModel::evaluate`]; with `tracking = false` the superposition path
    /// skips the per-sample tracking errors (the energies do not need them) and reports the
    /// bound `Σ_a |s̃_a| max_k |eᵃ_k|` instead ([`DesignEnergy::tracking_exact`] is then
    /// `false` for that joint); the status is still exact.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn evaluate_with(
        &self,
        scale: &[f64],
        tracking: bool,
    ) -> Result<DesignEnergy, ActuatorError> {
        self.evaluate_inner(scale, tracking, false)
    }

    /// As [`LoadDisturbanceModel::evaluate`] with every joint through the stepped engine
    /// (energies and tracking errors only; no superposition). Allocates nothing.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn evaluate_stepped(&self, scale: &[f64]) -> Result<DesignEnergy, ActuatorError> {
        self.evaluate_inner(scale, true, true)
    }

    fn evaluate_inner(
        &self,
        scale: &[f64],
        tracking: bool,
        force_stepped: bool,
    ) -> Result<DesignEnergy, ActuatorError> {
        self.check_scale(scale)?;
        let n = self.n;
        let na = n + 1;
        let mut st = [0.0; MAX_DOF + 1];
        st[0] = 1.0;
        st[1..na].copy_from_slice(scale);
        let st = &st[..na];
        let mut out = DesignEnergy {
            joints: n,
            status: SimStatus::Ok,
            energy_j: [0.0; MAX_DOF],
            resistive_j: [0.0; MAX_DOF],
            inductive_j: [0.0; MAX_DOF],
            emf_j: [0.0; MAX_DOF],
            max_tracking_error_rad: [0.0; MAX_DOF],
            path: [EvalPath::Superposition; MAX_DOF],
            tracking_exact: [true; MAX_DOF],
            total_energy_j: None,
        };
        let mut diverged = false;
        for j in 0..n {
            let linear = if force_stepped {
                None
            } else {
                self.sup[j]
                    .as_ref()
                    .and_then(|sp| self.linear_joint(sp, &self.drives[j], st, tracking))
            };
            match linear {
                Some(l) if l.emax <= self.settings.divergence_limit_rad => {
                    out.energy_j[j] = l.energy_j;
                    out.resistive_j[j] = l.resistive_j;
                    out.emf_j[j] = l.emf_j;
                    out.inductive_j[j] = l.energy_j - l.resistive_j - l.emf_j;
                    out.max_tracking_error_rad[j] = l.emax;
                    out.tracking_exact[j] = l.exact;
                }
                // Beyond the divergence limit the stepped engine stops: use it for the exact
                // outcome, as where the linear regime is not certified.
                _ => {
                    diverged |= self.stepped_into(j, scale, &mut out)?;
                }
            }
        }
        if diverged || self.instability().is_some() {
            out.status = SimStatus::Diverged;
            out.total_energy_j = None;
        } else {
            if (0..n).any(|j| out.max_tracking_error_rad[j] > self.settings.tracking_tolerance_rad)
            {
                out.status = SimStatus::PoorTracking;
            }
            out.total_energy_j = Some(out.energy_j[..n].iter().sum());
        }
        Ok(out)
    }

    /// Joint `j` by the stepped engine into `out`; returns `true` if it diverged.
    fn stepped_into(
        &self,
        j: usize,
        scale: &[f64],
        out: &mut DesignEnergy,
    ) -> Result<bool, ActuatorError> {
        let feedforward = self.feedforward(j, scale);
        let run = self.run_stepped(
            j,
            scale,
            &JointReference {
                theta: &self.theta[j],
                feedforward: &feedforward,
            },
            None,
            false,
        )?;
        let ActuatorResult {
            energy:
                EnergyParts {
                    energy_j,
                    resistive_j,
                    inductive_j,
                    emf_j,
                    ..
                },
            max_tracking_error_rad,
            ..
        } = run.result;
        out.energy_j[j] = energy_j;
        out.resistive_j[j] = resistive_j;
        out.inductive_j[j] = inductive_j;
        out.emf_j[j] = emf_j;
        out.max_tracking_error_rad[j] = max_tracking_error_rad;
        out.path[j] = EvalPath::Stepped;
        Ok(run.divergence.is_some())
    }

    /// Largest `|τ_j|` of the rigid-body load over the control instants (N·m) for `scale`,
    /// into `out` (one entry per joint).
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a wrong number of scales or a negative one.
    pub fn max_load_torque(&self, scale: &[f64], out: &mut [f64]) -> Result<(), ActuatorError> {
        self.check_scale(scale)?;
        let n = self.n;
        out[..n].fill(0.0);
        let stride = 2 * self.grid.substeps;
        for k in 0..=self.grid.steps {
            for (j, o) in out.iter_mut().enumerate().take(n) {
                *o = o.max(self.load(j, scale, k * stride).abs());
            }
        }
        Ok(())
    }
}

/// `max_k |Σ_a s̃_a eᵃ_k|` over k = 0..=N.
fn exact_emax(sp: &JointSuperposition, st: &[f64], steps: usize) -> f64 {
    let na = st.len();
    let mut m = 0.0_f64;
    for k in 0..=steps {
        let e = &sp.e[k * na..(k + 1) * na];
        let mut v = 0.0;
        for a in 0..na {
            v += st[a] * e[a];
        }
        m = m.max(v.abs());
    }
    m
}
