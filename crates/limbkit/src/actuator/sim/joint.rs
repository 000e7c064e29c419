//! The stepped load-disturbance engine for one joint (seed001.fig5 to seed001.fig7): the
//! discrete PID every control period, the RK4 map of the motor every substep, the joint load as
//! a known disturbance, and the trapezoid energies (seed001.eq25, seed001.eq26). Both the
//! precomputed model ([`crate::actuator::disturbance`]) and its design search run it.

use super::audit::AuditSums;
use super::outcome::{ActuatorResult, diverged_reason};
use super::rk4::{Rk4Map, motor_rk4_stages};
use super::settings::{DriveSpec, Feedforward, Grid, SimSettings};
use crate::actuator::error::ActuatorError;
use crate::actuator::pid::DiscretePid;
use crate::actuator::power::EnergyAccumulator;

/// The reference of one joint at the control instants and the feed-forward voltage.
pub(crate) struct JointReference<'a> {
    /// `θ_d(t_k)`, k = 0..=N.
    pub theta: &'a [f64],
    /// Feed-forward voltage at `t_k`, k = 0..N−1.
    pub feedforward: &'a [f64],
}

/// What a single-joint load-disturbance run produced.
pub(crate) struct JointRun {
    pub result: ActuatorResult,
    pub divergence: Option<(f64, String)>,
    pub simulated_s: f64,
}

/// Per-joint trace columns written by [`run_joint`].
pub(crate) struct JointTrace<'a> {
    pub actual: &'a mut Vec<f64>,
    pub error: &'a mut Vec<f64>,
    pub voltage: &'a mut Vec<f64>,
    pub current: &'a mut Vec<f64>,
    pub power: &'a mut Vec<f64>,
    pub torque: &'a mut Vec<f64>,
}

/// The stepped load-disturbance engine for one joint: PID every period, the RK4 map for every
/// substep, the joint load `load(idx)` (N·m) at stage point `idx` (0..=2Nm). Allocates nothing
/// unless tracing. With `FULL = false` the diagnostics that the energies do not need (peak
/// power, largest current and torque, the energy audit) are skipped and reported as 0.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run_joint<const FULL: bool>(
    joint: usize,
    drive: &DriveSpec,
    map: &Rk4Map,
    grid: &Grid,
    settings: &SimSettings,
    reference: &JointReference<'_>,
    load: impl Fn(usize) -> f64,
    mut trace: Option<JointTrace<'_>>,
) -> Result<JointRun, ActuatorError> {
    let m = &drive.motor;
    let gb = drive.gearbox.ratio;
    let geff = gb * drive.gearbox.efficiency;
    let (ra, kb, km) = (
        m.resistance_ohm,
        m.back_emf_constant_v_s_per_rad,
        m.torque_constant_n_m_per_a,
    );
    let mut pid = DiscretePid::new(
        drive.gains,
        grid.ts,
        m.supply_voltage_v,
        settings.derivative_filter_s,
    )?;
    let (nsub, h) = (grid.substeps, grid.h());
    let mut x = [0.0, 0.0, gb * reference.theta[0]];
    let mut acc = EnergyAccumulator::default();
    let mut audit = AuditSums::default();
    let gear_loss = 1.0 / drive.gearbox.efficiency - 1.0;
    let mut r = ActuatorResult {
        joint,
        ..ActuatorResult::default()
    };
    let mut max_i = 0.0_f64;
    let mut peak_p = f64::NEG_INFINITY;
    let mut divergence = None;
    let mut done = 0;
    for k in 0..grid.steps {
        let e = reference.theta[k] - x[2] / gb;
        if !e.is_finite() || e.abs() > settings.divergence_limit_rad {
            divergence = Some((grid.control_time(k), diverged_reason(e, settings)));
            break;
        }
        r.max_tracking_error_rad = r.max_tracking_error_rad.max(e.abs());
        r.itae_rad_s2 += k as f64 * grid.ts * e.abs() * grid.ts;
        let st = pid.step(e, reference.feedforward[k]);
        let v = st.voltage;
        r.saturated_steps += usize::from(st.saturated);
        r.max_voltage_v = r.max_voltage_v.max(v.abs());
        if let Some(t) = trace.as_mut() {
            t.actual.push(x[2] / gb);
            t.error.push(e);
            t.voltage.push(v);
            t.current.push(x[0]);
            t.power.push(v * x[0]);
            t.torque.push(geff * km * x[0]);
        }
        let base = 2 * k * nsub;
        let gvv = [map.gv[0] * v, map.gv[1] * v, map.gv[2] * v];
        let mut xn = x;
        let mut tau0 = load(base);
        // The period's first point (trapezoid weight ½).
        acc.point(0.5, xn[0], xn[1]);
        // The period's current range: with v held, its peak power is v·max i or v·min i.
        let (mut i_hi, mut i_lo) = (xn[0], xn[0]);
        for s in 0..nsub {
            let idx = base + 2 * s;
            let (tauh, tau1) = (load(idx + 1), load(idx + 2));
            if FULL {
                // The audit's RK4 quadrature at the substep's four stage states.
                let st = motor_rk4_stages(m, &drive.gearbox, xn, v, [tau0, tauh, tau1], h);
                for (c, (xs, ts)) in st.iter().zip([tau0, tauh, tauh, tau1]).enumerate() {
                    let w = if c == 0 || c == 3 { 1.0 } else { 2.0 };
                    let p = ts * xs[1] / gb;
                    audit.stage(w, v, xs[0], xs[1], p, p * gear_loss);
                }
            }
            xn = map.apply_held(xn, &gvv, tau0, tauh, tau1);
            tau0 = tau1;
            let (i, om) = (xn[0], xn[1]);
            if FULL {
                // Plain compares (a NaN is caught at the period's end).
                i_hi = if i > i_hi { i } else { i_hi };
                i_lo = if i < i_lo { i } else { i_lo };
            }
            if s + 1 < nsub {
                acc.interior_point(i, om);
            }
        }
        // The period's last point (weight ½).
        acc.point(0.5, xn[0], xn[1]);
        if FULL {
            peak_p = peak_p.max(v * i_hi).max(v * i_lo);
            max_i = max_i.max(i_hi).max(-i_lo);
        }
        acc.end_period(v, ra, kb);
        if xn.iter().any(|c| !c.is_finite()) {
            divergence = Some((
                grid.control_time(k + 1),
                "the motor state became non-finite".to_string(),
            ));
            break;
        }
        x = xn;
        done = k + 1;
    }
    if divergence.is_none() {
        let e = reference.theta[grid.steps] - x[2] / gb;
        if !e.is_finite() || e.abs() > settings.divergence_limit_rad {
            divergence = Some((grid.control_time(grid.steps), diverged_reason(e, settings)));
        } else {
            r.max_tracking_error_rad = r.max_tracking_error_rad.max(e.abs());
        }
    }
    let simulated = done as f64 * grid.ts;
    r.energy = acc.finish(h, settings.regeneration);
    r.avg_power_w = if simulated > 0.0 {
        r.energy.energy_j / grid.duration()
    } else {
        0.0
    };
    r.peak_power_w = if peak_p.is_finite() { peak_p } else { 0.0 };
    r.max_current_a = max_i;
    r.max_torque_nm = geff * km * max_i;
    // Started at rest with no current: the magnetic and kinetic terms start at 0.
    r.audit = audit.finish(h, m, [0.0, x[0]], [0.0, x[1]]);
    Ok(JointRun {
        result: r,
        divergence,
        simulated_s: simulated,
    })
}

/// The load-disturbance feed-forward voltage at one instant for joint torque `tau` (N·m).
#[inline]
pub(crate) fn feedforward_ld(ff: Feedforward, d: &DriveSpec, qd: f64, qdd: f64, tau: f64) -> f64 {
    let m = &d.motor;
    let gb = d.gearbox.ratio;
    match ff {
        Feedforward::None => 0.0,
        Feedforward::BackEmf => m.back_emf_constant_v_s_per_rad * gb * qd,
        Feedforward::Model => {
            let i = (m.rotor_inertia_kg_m2 * gb * qdd + tau / (gb * d.gearbox.efficiency))
                / m.torque_constant_n_m_per_a;
            m.back_emf_constant_v_s_per_rad * gb * qd + m.resistance_ohm * i
        }
    }
}
