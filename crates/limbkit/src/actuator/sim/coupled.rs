//! Coupled mode: the motors drive the links, which move as the rigid-body model says (module
//! documentation of [`crate::actuator::sim`]); the discrete PID of seed001.fig6 on each joint,
//! the armature circuit of seed001.fig7, the energies of seed001.eq25 to seed001.eq27.
//!
//! [`simulate_coupled`] reads as its steps: per control period the PID voltages
//! ([`CoupledRun::control`]), the RK4 substeps of the whole state ([`CoupledRun::period`]) and
//! the period's energy sums ([`CoupledRun::close_period`]); then the per-actuator figures
//! ([`CoupledRun::finish`]).

use super::audit::AuditSums;
use super::outcome::{ActuatorResult, Divergence, SimOutcome, Trace, diverged_reason};
use super::reference::prepare;
use super::settings::{DriveSpec, Feedforward, Grid, Mode, SimSettings};
use crate::actuator::error::{ActuatorError, param};
use crate::actuator::pid::DiscretePid;
use crate::actuator::power::EnergyAccumulator;
use crate::chain::{Chain, MAX_DOF};
use crate::trajectory::Trajectory;

/// State of the coupled system: current, joint angle and joint speed per joint.
#[derive(Clone, Copy)]
struct Coupled {
    i: [f64; MAX_DOF],
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
}

impl Coupled {
    const ZERO: Self = Self {
        i: [0.0; MAX_DOF],
        q: [0.0; MAX_DOF],
        qd: [0.0; MAX_DOF],
    };
}

/// What the coupled ODE is made of: the mass-scaled chain, the drives, the grid and settings.
struct CoupledModel<'a> {
    chain: Chain,
    drives: &'a [DriveSpec],
    settings: &'a SimSettings,
    grid: Grid,
    n: usize,
}

impl CoupledModel<'_> {
    /// Derivatives of the coupled state for held voltages `v`; also the joint load (M q̈ + b)
    /// into `load`. `None` if the mass matrix is not positive definite.
    fn deriv(&self, s: &Coupled, v: &[f64; MAX_DOF], load: &mut [f64; MAX_DOF]) -> Option<Coupled> {
        let (c, n, drives) = (&self.chain, self.n, self.drives);
        let zero = [0.0; MAX_DOF];
        let mut m = [0.0; MAX_DOF * MAX_DOF];
        let mut bias = [0.0; MAX_DOF];
        c.mass_matrix_into(&s.q[..n], &mut m[..n * n]).ok()?;
        c.rnea_into(&s.q[..n], &s.qd[..n], &zero[..n], &mut bias[..n])
            .ok()?;
        let mut d = Coupled::ZERO;
        let mut rhs = [0.0; MAX_DOF];
        for j in 0..n {
            let dr = &drives[j];
            let (mo, gb) = (&dr.motor, dr.gearbox.ratio);
            m[j * n + j] += gb * gb * mo.rotor_inertia_kg_m2;
            rhs[j] = gb * dr.gearbox.efficiency * mo.torque_constant_n_m_per_a * s.i[j] - bias[j];
            d.i[j] = (v[j]
                - mo.resistance_ohm * s.i[j]
                - mo.back_emf_constant_v_s_per_rad * gb * s.qd[j])
                / mo.inductance_h;
            d.q[j] = s.qd[j];
        }
        let mut mcopy = m;
        if crate::chain::dynamics::cholesky_solve(&mut mcopy[..n * n], n, &mut rhs[..n]).is_err() {
            return None;
        }
        d.qd[..n].copy_from_slice(&rhs[..n]);
        // Rigid-body joint load M q̈ + C q̇ + G (rotor excluded).
        for j in 0..n {
            let dr = &drives[j];
            let mut t = bias[j];
            for k in 0..n {
                t += m[j * n + k] * rhs[k];
            }
            t -= dr.gearbox.ratio * dr.gearbox.ratio * dr.motor.rotor_inertia_kg_m2 * rhs[j];
            load[j] = t;
        }
        Some(d)
    }

    /// `a + s b`.
    fn axpy(&self, a: &Coupled, b: &Coupled, s: f64) -> Coupled {
        let mut o = *a;
        for j in 0..self.n {
            o.i[j] += s * b.i[j];
            o.q[j] += s * b.q[j];
            o.qd[j] += s * b.qd[j];
        }
        o
    }

    /// The rigid-body torques of the desired motion into `r.tau`, needed by the `Model`
    /// feed-forward only (zeros otherwise).
    fn desired_torque(&self, r: &mut Desired) -> Result<(), ActuatorError> {
        if self.settings.feedforward == Feedforward::Model {
            self.chain
                .rnea_into(&r.q, &r.qd, &r.qdd, &mut r.tau[..self.n])
                .map_err(|e| param("chain", "", &e.to_string()))?;
        }
        Ok(())
    }

    /// The divergence "mass matrix not positive definite" at stage point `idx`.
    fn singular(&self, idx: usize) -> Divergence {
        Divergence {
            joint: 0,
            t_s: self.grid.stage_time(idx),
            reason: "the mass matrix is not positive definite (non-finite state)".into(),
        }
    }
}

/// The desired motion at one instant: `θ_d`, `θ̇_d`, `θ̈_d` per joint, and its rigid-body
/// torques when the feed-forward needs them.
struct Desired {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: [f64; MAX_DOF],
}

impl Desired {
    fn at(trajectory: &Trajectory, t: f64, n: usize) -> Self {
        let mut r = Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            tau: [0.0; MAX_DOF],
        };
        r.eval(trajectory, t);
        r
    }

    fn eval(&mut self, trajectory: &Trajectory, t: f64) {
        trajectory.eval_into(t, &mut self.q, &mut self.qd, &mut self.qdd);
    }
}

/// The running state of a coupled simulation: the ODE state, the controllers, the held
/// voltages, the energy and figure accumulators and the trace.
struct CoupledRun {
    st: Coupled,
    pids: Vec<DiscretePid>,
    v: [f64; MAX_DOF],
    load: [f64; MAX_DOF],
    acc: Vec<EnergyAccumulator>,
    res: Vec<ActuatorResult>,
    audit: Vec<AuditSums>,
    peak: Vec<f64>,
    tr: Option<Trace>,
}

impl CoupledRun {
    /// At rest on the desired start `q0`, no current.
    fn start(q0: &[f64], pids: Vec<DiscretePid>, tr: Option<Trace>) -> Self {
        let n = q0.len();
        let mut st = Coupled::ZERO;
        st.q[..n].copy_from_slice(q0);
        Self {
            st,
            pids,
            v: [0.0; MAX_DOF],
            load: [0.0; MAX_DOF],
            acc: vec![EnergyAccumulator::default(); n],
            res: (0..n)
                .map(|joint| ActuatorResult {
                    joint,
                    ..ActuatorResult::default()
                })
                .collect(),
            audit: vec![AuditSums::default(); n],
            peak: vec![f64::NEG_INFINITY; n],
            tr,
        }
    }

    /// The PID voltages of control instant `tk` for the desired motion `r`, held over the
    /// period; the divergence if a tracking error is beyond the limit.
    fn control(&mut self, model: &CoupledModel<'_>, tk: f64, r: &Desired) -> Option<Divergence> {
        let settings = model.settings;
        for j in 0..model.n {
            let e = r.q[j] - self.st.q[j];
            if !e.is_finite() || e.abs() > settings.divergence_limit_rad {
                return Some(Divergence {
                    joint: j,
                    t_s: tk,
                    reason: diverged_reason(e, settings),
                });
            }
            self.res[j].max_tracking_error_rad = self.res[j].max_tracking_error_rad.max(e.abs());
            self.res[j].itae_rad_s2 += (tk - model.grid.t0) * e.abs() * model.grid.ts;
            let d = &model.drives[j];
            let ff = match settings.feedforward {
                Feedforward::None => 0.0,
                Feedforward::BackEmf => {
                    d.motor.back_emf_constant_v_s_per_rad * d.gearbox.ratio * r.qd[j]
                }
                Feedforward::Model => {
                    let gb = d.gearbox.ratio;
                    let i = (r.tau[j] + gb * gb * d.motor.rotor_inertia_kg_m2 * r.qdd[j])
                        / (gb * d.gearbox.efficiency * d.motor.torque_constant_n_m_per_a);
                    d.motor.back_emf_constant_v_s_per_rad * gb * r.qd[j]
                        + d.motor.resistance_ohm * i
                }
            };
            let s = self.pids[j].step(e, ff);
            self.v[j] = s.voltage;
            self.res[j].saturated_steps += usize::from(s.saturated);
            self.res[j].max_voltage_v = self.res[j].max_voltage_v.max(self.v[j].abs());
        }
        None
    }

    /// The control instant's trace columns (the load is the first stage's).
    fn record_trace(&mut self, model: &CoupledModel<'_>, tk: f64, r: &Desired) {
        let Some(t) = self.tr.as_mut() else {
            return;
        };
        let (st, v, load) = (&self.st, &self.v, &self.load);
        t.t_s.push(tk);
        for j in 0..model.n {
            let d = &model.drives[j];
            t.desired_rad[j].push(r.q[j]);
            t.actual_rad[j].push(st.q[j]);
            t.error_rad[j].push(r.q[j] - st.q[j]);
            t.voltage_v[j].push(v[j]);
            t.current_a[j].push(st.i[j]);
            t.power_w[j].push(v[j] * st.i[j]);
            t.torque_nm[j].push(
                d.gearbox.ratio
                    * d.gearbox.efficiency
                    * d.motor.torque_constant_n_m_per_a
                    * st.i[j],
            );
            t.load_nm[j].push(load[j]);
        }
    }

    /// Adds the current state as a trapezoid point of weight `w` to every joint's sums.
    fn accumulate(&mut self, model: &CoupledModel<'_>, w: f64) {
        let st = &self.st;
        for j in 0..model.n {
            let om = model.drives[j].gearbox.ratio * st.qd[j];
            self.acc[j].point(w, st.i[j], om);
            self.peak[j] = self.peak[j].max(self.v[j] * st.i[j]);
            self.res[j].max_current_a = self.res[j].max_current_a.max(st.i[j].abs());
        }
    }

    /// The RK4 substeps of control period `k` (instant `tk`) with the held voltages; the
    /// divergence if the mass matrix becomes singular or the state non-finite.
    fn period(
        &mut self,
        model: &CoupledModel<'_>,
        k: usize,
        tk: f64,
        r: &Desired,
    ) -> Option<Divergence> {
        let grid = &model.grid;
        let h = grid.h();
        for s in 0..grid.substeps {
            let idx = 2 * (k * grid.substeps + s);
            let Some(k1) = model.deriv(&self.st, &self.v, &mut self.load) else {
                return Some(model.singular(idx));
            };
            if s == 0 {
                self.record_trace(model, tk, r);
            }
            self.accumulate(model, if s == 0 { 0.5 } else { 1.0 });
            if let Some(d) = self.rk4_substep(model, &k1, h, idx) {
                return Some(d);
            }
        }
        None
    }

    /// Stages 2–4 of one RK4 substep from stage point `idx` with `k1`, and the update.
    fn rk4_substep(
        &mut self,
        model: &CoupledModel<'_>,
        k1: &Coupled,
        h: f64,
        idx: usize,
    ) -> Option<Divergence> {
        let (st, v, n) = (&mut self.st, &self.v, model.n);
        let mut loads = [self.load, [0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]];
        let s2 = model.axpy(st, k1, h / 2.0);
        let Some(k2) = model.deriv(&s2, v, &mut loads[1]) else {
            return Some(model.singular(idx + 1));
        };
        let s3 = model.axpy(st, &k2, h / 2.0);
        let Some(k3) = model.deriv(&s3, v, &mut loads[2]) else {
            return Some(model.singular(idx + 1));
        };
        let s4 = model.axpy(st, &k3, h);
        let Some(k4) = model.deriv(&s4, v, &mut loads[3]) else {
            return Some(model.singular(idx + 2));
        };
        // The audit's RK4 quadrature at the four stage states (limbkit.energy.audit).
        for (c, (sc, lc)) in [&*st, &s2, &s3, &s4].into_iter().zip(&loads).enumerate() {
            let w = if c == 0 || c == 3 { 1.0 } else { 2.0 };
            for j in 0..n {
                let d = &model.drives[j];
                let om = d.gearbox.ratio * sc.qd[j];
                let shaft = d.motor.torque_constant_n_m_per_a * sc.i[j] * om;
                let gear = (1.0 - d.gearbox.efficiency) * shaft;
                self.audit[j].stage(w, v[j], sc.i[j], om, lc[j] * sc.qd[j], gear);
            }
        }
        for j in 0..n {
            st.i[j] += h / 6.0 * (k1.i[j] + 2.0 * k2.i[j] + 2.0 * k3.i[j] + k4.i[j]);
            st.q[j] += h / 6.0 * (k1.q[j] + 2.0 * k2.q[j] + 2.0 * k3.q[j] + k4.q[j]);
            st.qd[j] += h / 6.0 * (k1.qd[j] + 2.0 * k2.qd[j] + 2.0 * k3.qd[j] + k4.qd[j]);
        }
        let finite =
            (0..n).all(|j| st.i[j].is_finite() && st.q[j].is_finite() && st.qd[j].is_finite());
        (!finite).then(|| Divergence {
            joint: 0,
            t_s: model.grid.stage_time(idx + 2),
            reason: "the state became non-finite".into(),
        })
    }

    /// The period's last point (weight ½) and its energy sums with the held voltages.
    fn close_period(&mut self, model: &CoupledModel<'_>) {
        self.accumulate(model, 0.5);
        for j in 0..model.n {
            let m = &model.drives[j].motor;
            self.acc[j].end_period(self.v[j], m.resistance_ohm, m.back_emf_constant_v_s_per_rad);
        }
    }

    /// The per-actuator figures and the outcome; `done` control periods were completed.
    fn finish(
        mut self,
        model: &CoupledModel<'_>,
        q0: &[f64],
        divergence: Option<Divergence>,
        done: usize,
    ) -> SimOutcome {
        let (grid, h) = (&model.grid, model.grid.h());
        for j in 0..model.n {
            let d = &model.drives[j];
            let km = d.motor.torque_constant_n_m_per_a;
            let om = d.gearbox.ratio * self.st.qd[j];
            self.res[j].audit = self.audit[j].finish(h, &d.motor, [0.0, self.st.i[j]], [0.0, om]);
            let r = &mut self.res[j];
            r.energy = self.acc[j].finish(h, model.settings.regeneration);
            r.avg_power_w = r.energy.energy_j / grid.duration();
            r.peak_power_w = if self.peak[j].is_finite() {
                self.peak[j]
            } else {
                0.0
            };
            r.max_torque_nm = d.gearbox.ratio * d.gearbox.efficiency * km * r.max_current_a;
        }
        let n = model.n;
        let link = |q: &[f64], qd: &[f64]| model.chain.energy(q, qd).ok().map(|(t, v)| t + v);
        let change = link(&self.st.q[..n], &self.st.qd[..n])
            .zip(link(q0, &[0.0; MAX_DOF][..n]))
            .map(|(b, a)| b - a);
        let mut out = SimOutcome::assemble(
            Mode::Coupled,
            grid,
            model.settings,
            self.res,
            divergence,
            done as f64 * grid.ts,
            self.tr,
        );
        out.link_energy_change_j = change.filter(|e| e.is_finite());
        out
    }
}

/// Coupled mode: motors and links integrated together (module documentation), with the chain
/// mass-scaled by `scale`. `drives[j].gains` are used as given (per joint).
///
/// # Errors
/// [`ActuatorError::Parameter`] for invalid drives, settings, scale or trajectory span.
pub fn simulate_coupled(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
    scale: &[f64],
    settings: &SimSettings,
    trace: bool,
) -> Result<SimOutcome, ActuatorError> {
    let (grid, c, pids) = prepare(chain, trajectory, drives, scale, settings)?;
    let n = chain.dof();
    let model = CoupledModel {
        chain: c,
        drives,
        settings,
        grid,
        n,
    };
    let mut r = Desired::at(trajectory, grid.t0, n);
    let q0 = r.q.clone();
    let mut run = CoupledRun::start(&q0, pids, trace.then(|| Trace::new(n, grid.steps)));
    let mut divergence = None;
    let mut done = 0;
    for k in 0..grid.steps {
        let tk = grid.control_time(k);
        r.eval(trajectory, tk);
        model.desired_torque(&mut r)?;
        divergence = run
            .control(&model, tk, &r)
            .or_else(|| run.period(&model, k, tk, &r));
        if divergence.is_some() {
            break;
        }
        run.close_period(&model);
        done = k + 1;
    }
    if divergence.is_none() {
        r.eval(trajectory, grid.control_time(grid.steps));
        for j in 0..n {
            run.res[j].max_tracking_error_rad = run.res[j]
                .max_tracking_error_rad
                .max((r.q[j] - run.st.q[j]).abs());
        }
    }
    Ok(run.finish(&model, &q0, divergence, done))
}
