//! The plain load-disturbance simulator ([`simulate_reference`]: classic RK4 calling the
//! chain's RNEA at every stage time; seed001.fig5 to seed001.fig7, energies by seed001.eq25 to
//! seed001.eq27), and what it shares with the coupled mode ([`prepare`]).

use super::audit::AuditSums;
use super::joint::feedforward_ld;
use super::outcome::{ActuatorResult, Divergence, SimOutcome, diverged_reason};
use super::rk4::{motor_rk4, motor_rk4_stages};
use super::settings::{DriveSpec, Feedforward, Grid, Mode, SimSettings, check_drives};
use crate::actuator::error::{ActuatorError, param};
use crate::actuator::pid::DiscretePid;
use crate::actuator::power::EnergyAccumulator;
use crate::chain::Chain;
use crate::trajectory::Trajectory;

/// What the plain simulators share: checked drives, the time grid, the mass-scaled chain and
/// one PID per joint.
pub(super) fn prepare(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
    scale: &[f64],
    settings: &SimSettings,
) -> Result<(Grid, Chain, Vec<DiscretePid>), ActuatorError> {
    check_drives(chain, trajectory, drives)?;
    let grid = Grid::new(trajectory, settings)?;
    let c = chain
        .with_mass_scale(scale)
        .map_err(|e| param("mass scale", format!("{scale:?}"), &e.to_string()))?;
    let pids = drives
        .iter()
        .map(|d| {
            DiscretePid::new(
                d.gains,
                grid.ts,
                d.motor.supply_voltage_v,
                settings.derivative_filter_s,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((grid, c, pids))
}

/// Load-disturbance mode, the plain way: classic RK4 calling the chain's RNEA (mass-scaled by
/// `scale`) at every stage time. Independent of the fast paths and used to test them; slow
/// (one RNEA per joint per stage).
///
/// # Errors
/// [`ActuatorError::Parameter`] for invalid drives, settings, scale or trajectory span.
pub fn simulate_reference(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
    scale: &[f64],
    settings: &SimSettings,
) -> Result<SimOutcome, ActuatorError> {
    let (grid, c, mut pids) = prepare(chain, trajectory, drives, scale, settings)?;
    let n = chain.dof();
    let (mut q, mut qd, mut qdd, mut tau) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut load_at = |t: f64, out: &mut [f64]| {
        trajectory.eval_into(t, &mut q, &mut qd, &mut qdd);
        c.rnea_into(&q, &qd, &qdd, &mut tau)
            .map_err(|e| param("chain", "", &e.to_string()))?;
        out.copy_from_slice(&tau);
        Ok::<(), ActuatorError>(())
    };
    let h = grid.h();
    let mut x: Vec<[f64; 3]> = Vec::with_capacity(n);
    {
        let (mut q0, mut v0, mut a0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        trajectory.eval_into(grid.t0, &mut q0, &mut v0, &mut a0);
        for (j, d) in drives.iter().enumerate() {
            x.push([0.0, 0.0, d.gearbox.ratio * q0[j]]);
        }
    }
    let mut acc = vec![EnergyAccumulator::default(); n];
    let mut res: Vec<ActuatorResult> = (0..n)
        .map(|joint| ActuatorResult {
            joint,
            ..ActuatorResult::default()
        })
        .collect();
    let mut audit = vec![AuditSums::default(); n];
    let mut peak = vec![f64::NEG_INFINITY; n];
    let (mut t0l, mut thl, mut t1l) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut qr, mut qdr, mut qddr) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut divergence = None;
    let mut done = 0;
    'outer: for k in 0..grid.steps {
        let tk = grid.control_time(k);
        trajectory.eval_into(tk, &mut qr, &mut qdr, &mut qddr);
        if settings.feedforward == Feedforward::Model {
            load_at(tk, &mut t0l)?;
        }
        let mut v = vec![0.0; n];
        for j in 0..n {
            let gb = drives[j].gearbox.ratio;
            let e = qr[j] - x[j][2] / gb;
            if !e.is_finite() || e.abs() > settings.divergence_limit_rad {
                divergence = Some(Divergence {
                    joint: j,
                    t_s: tk,
                    reason: diverged_reason(e, settings),
                });
                break 'outer;
            }
            res[j].max_tracking_error_rad = res[j].max_tracking_error_rad.max(e.abs());
            let ff = feedforward_ld(settings.feedforward, &drives[j], qdr[j], qddr[j], t0l[j]);
            let st = pids[j].step(e, ff);
            v[j] = st.voltage;
            res[j].saturated_steps += usize::from(st.saturated);
            res[j].max_voltage_v = res[j].max_voltage_v.max(v[j].abs());
        }
        for s in 0..grid.substeps {
            let base = 2 * (k * grid.substeps + s);
            load_at(grid.stage_time(base), &mut t0l)?;
            load_at(grid.stage_time(base + 1), &mut thl)?;
            load_at(grid.stage_time(base + 2), &mut t1l)?;
            for j in 0..n {
                let (d, xj) = (&drives[j], x[j]);
                let w = if s == 0 { 0.5 } else { 1.0 };
                acc[j].point(w, xj[0], xj[1]);
                peak[j] = peak[j].max(v[j] * xj[0]);
                res[j].max_current_a = res[j].max_current_a.max(xj[0].abs());
                let taus = [t0l[j], thl[j], t1l[j]];
                let stages = motor_rk4_stages(&d.motor, &d.gearbox, xj, v[j], taus, h);
                let (gb, eta) = (d.gearbox.ratio, d.gearbox.efficiency);
                for (c, (xs, ts)) in stages
                    .iter()
                    .zip([taus[0], taus[1], taus[1], taus[2]])
                    .enumerate()
                {
                    let p = ts * xs[1] / gb;
                    let w = if c == 0 || c == 3 { 1.0 } else { 2.0 };
                    audit[j].stage(w, v[j], xs[0], xs[1], p, p * (1.0 / eta - 1.0));
                }
                x[j] = motor_rk4(&d.motor, &d.gearbox, xj, v[j], taus, h);
                if s + 1 == grid.substeps {
                    let xj = x[j];
                    acc[j].point(0.5, xj[0], xj[1]);
                    peak[j] = peak[j].max(v[j] * xj[0]);
                    res[j].max_current_a = res[j].max_current_a.max(xj[0].abs());
                    acc[j].end_period(
                        v[j],
                        d.motor.resistance_ohm,
                        d.motor.back_emf_constant_v_s_per_rad,
                    );
                }
            }
        }
        done = k + 1;
    }
    if divergence.is_none() {
        trajectory.eval_into(grid.control_time(grid.steps), &mut qr, &mut qdr, &mut qddr);
        for j in 0..n {
            let e = qr[j] - x[j][2] / drives[j].gearbox.ratio;
            res[j].max_tracking_error_rad = res[j].max_tracking_error_rad.max(e.abs());
        }
    }
    for j in 0..n {
        let d = &drives[j];
        let geff = d.gearbox.ratio * d.gearbox.efficiency;
        let km = d.motor.torque_constant_n_m_per_a;
        res[j].energy = acc[j].finish(h, settings.regeneration);
        res[j].avg_power_w = res[j].energy.energy_j / grid.duration();
        res[j].peak_power_w = if peak[j].is_finite() { peak[j] } else { 0.0 };
        res[j].max_torque_nm = geff * km * res[j].max_current_a;
        res[j].audit = audit[j].finish(h, &d.motor, [0.0, x[j][0]], [0.0, x[j][1]]);
    }
    Ok(SimOutcome::assemble(
        Mode::LoadDisturbance,
        &grid,
        settings,
        res,
        divergence,
        done as f64 * grid.ts,
        None,
    ))
}
