//! The motor's operating envelope checked at every point of a [`DriveCycle`]: torque against
//! the peak torque, current against the driver's (and motor's) current limit, terminal voltage
//! against the bus voltage (equivalently the voltage-limited line `τ ≤ Kt (V_bus − Ke ω)/R`
//! when `L di/dt` is small), speed against the maximum speed. Each check reports its margin
//! `1 − |x|/limit` per gait phase and its worst point, and is *not checked*, naming the missing
//! datasheet or driver values, when it cannot run (`limbkit.drive.envelope`). No equation of the
//! papers is implemented here.

use serde::Serialize;

use super::check::GaitPhase;
use super::dynamics::{DriveCycle, DriveMotor};
use crate::actuator::catalog::Field;

/// The limits the envelope is checked against (SI); `None`: not known.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limits {
    /// Largest motor torque (N·m) and where it comes from.
    pub torque_n_m: Option<(f64, String)>,
    /// Largest current (A): the smaller of the driver's limit and the motor's peak current.
    pub current_a: Option<(f64, String)>,
    /// Bus voltage (V).
    pub bus_voltage_v: Option<(f64, String)>,
    /// Maximum motor speed (rad/s).
    pub speed_rad_s: Option<(f64, String)>,
}

/// Whether a check ran and how it ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CheckStatus {
    /// Ran; within the limit everywhere.
    Passed,
    /// Ran; beyond the limit somewhere.
    Failed,
    /// Could not run (values missing).
    NotChecked,
}

/// The smallest margin of a check within one gait phase.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseMargin {
    /// The gait phase.
    pub phase: &'static str,
    /// Smallest `1 − |x|/limit` in it (1; negative: over the limit).
    pub margin: f64,
}

/// Where a check comes closest to (or furthest beyond) its limit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstPoint {
    /// Gait phase (%).
    pub phase_pct: f64,
    /// The value there (in the check's unit, signed).
    pub value: f64,
    /// `1 − |value|/limit` (1).
    pub margin: f64,
}

/// One envelope check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnvelopeCheck {
    /// `torque`, `current`, `voltage` or `speed`.
    pub name: &'static str,
    /// Unit of `limit` and the worst value (`N m`, `A`, `V`, `rad/s`).
    pub unit: &'static str,
    /// Outcome.
    pub status: CheckStatus,
    /// The limit, if known.
    pub limit: Option<f64>,
    /// Where the limit comes from.
    pub limit_source: Option<String>,
    /// The worst point (when the check ran).
    pub worst: Option<WorstPoint>,
    /// Margins per gait phase (when the check ran).
    pub phase_margins: Vec<PhaseMargin>,
    /// What is missing (when it did not run): datasheet fields as their file keys, or
    /// `driver.current_limit`, `driver.bus_voltage`.
    pub missing: Vec<String>,
}

/// The four checks of the envelope over `cycle` with `motor` against `limits`, margins per
/// phase of `phases`.
pub fn envelope(
    cycle: &DriveCycle,
    motor: &DriveMotor,
    limits: &Limits,
    phases: &[GaitPhase],
) -> Vec<EnvelopeCheck> {
    let key = |f: Field| f.key().to_string();
    let j_missing: Vec<String> = motor
        .rotor_inertia
        .is_none()
        .then(|| key(Field::RotorInertia))
        .into_iter()
        .collect();
    let el = cycle.electrical.as_ref();
    let mut out = Vec::with_capacity(4);
    // Torque.
    let mut missing = j_missing.clone();
    if limits.torque_n_m.is_none() {
        missing.push(key(Field::PeakTorque));
    }
    out.push(run(
        "torque",
        "N m",
        &limits.torque_n_m,
        missing,
        &cycle.motor_torque_n_m,
        cycle,
        phases,
    ));
    // Current.
    let mut missing = j_missing.clone();
    if motor.torque_constant.is_none() {
        missing.push(key(Field::TorqueConstant));
    }
    if limits.current_a.is_none() {
        missing.push("driver.current_limit".into());
    }
    let empty = Vec::new();
    out.push(run(
        "current",
        "A",
        &limits.current_a,
        missing,
        el.map_or(&empty, |e| &e.current_a),
        cycle,
        phases,
    ));
    // Voltage.
    let mut missing = j_missing;
    for (f, v) in [
        (Field::TorqueConstant, motor.torque_constant),
        (Field::TerminalResistance, motor.terminal_resistance),
        (Field::TerminalInductance, motor.inductance),
    ] {
        if v.is_none() {
            missing.push(key(f));
        }
    }
    if limits.bus_voltage_v.is_none() {
        missing.push("driver.bus_voltage".into());
    }
    out.push(run(
        "voltage",
        "V",
        &limits.bus_voltage_v,
        missing,
        el.map_or(&empty, |e| &e.voltage_v),
        cycle,
        phases,
    ));
    // Speed.
    let missing = if limits.speed_rad_s.is_none() {
        vec![key(Field::MaxSpeed)]
    } else {
        Vec::new()
    };
    out.push(run(
        "speed",
        "rad/s",
        &limits.speed_rad_s,
        missing,
        &cycle.motor_speed_rad_s,
        cycle,
        phases,
    ));
    out
}

/// One check of `values` (on the cycle's grid) against `limit`, unless `missing` is not empty.
fn run(
    name: &'static str,
    unit: &'static str,
    limit: &Option<(f64, String)>,
    missing: Vec<String>,
    values: &[f64],
    cycle: &DriveCycle,
    phases: &[GaitPhase],
) -> EnvelopeCheck {
    let mut c = EnvelopeCheck {
        name,
        unit,
        status: CheckStatus::NotChecked,
        limit: limit.as_ref().map(|l| l.0),
        limit_source: limit.as_ref().map(|l| l.1.clone()),
        worst: None,
        phase_margins: Vec::new(),
        missing,
    };
    let Some((lim, _)) = limit else { return c };
    if !c.missing.is_empty() || values.len() != cycle.len() {
        return c;
    }
    let t0 = cycle.time_s[0];
    let phase = |j: usize| ((cycle.time_s[j] - t0) / cycle.period_s).rem_euclid(1.0);
    let margin = |x: f64| 1.0 - x.abs() / lim;
    let worst = (0..values.len())
        .min_by(|&a, &b| margin(values[a]).total_cmp(&margin(values[b])))
        .map(|j| WorstPoint {
            phase_pct: 100.0 * phase(j),
            value: values[j],
            margin: margin(values[j]),
        });
    c.phase_margins = phases
        .iter()
        .filter_map(|p| {
            (0..values.len())
                .filter(|&j| (p.start..p.end).contains(&phase(j)))
                .map(|j| margin(values[j]))
                .reduce(f64::min)
                .map(|m| PhaseMargin {
                    phase: p.name,
                    margin: m,
                })
        })
        .collect();
    c.status = if worst.as_ref().is_some_and(|w| w.margin < 0.0) {
        CheckStatus::Failed
    } else {
        CheckStatus::Passed
    };
    c.worst = worst;
    c
}
