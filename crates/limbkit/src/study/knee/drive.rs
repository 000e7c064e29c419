//! The knee drive of one design followed along the gait: the crank schedule by inversion
//! ([`crate::mechanism::fourbar::schedule`]), the motor along it
//! ([`crate::mechanism::drivetrain::dynamics`]), its envelope
//! ([`crate::mechanism::drivetrain::envelope`](mod@crate::mechanism::drivetrain::envelope)), the winding temperature over a walk
//! ([`crate::actuator::thermal`]), the energy per stride and per battery charge, and the honest
//! verdict: "can walk" only when every check ran and passed.
//!
//! Order: schedule on the gait's `n` samples → drive cycle on `substeps` grid points per
//! sample, resistance at 25 °C → the walk's currents through the two-node thermal model →
//! the cycle again with the resistance at the hottest winding temperature of the walk (currents
//! do not depend on it; voltage and copper loss do) → envelope and energy on that cycle.
//! No equation of the papers is implemented here.

use serde::Serialize;

use super::gait::MomentCurve;
use super::spec::{DriveSection, DriverSection};
use crate::actuator::catalog::{DATASHEET_AMBIENT_K, Field, MotorSpec};
use crate::actuator::thermal::{ThermalModel, ThermalPoint, Walk};
use crate::mechanism::drivetrain::{
    CheckStatus, DriveCycle, DriveMotor, Drivetrain, EnvelopeCheck, GaitPhase, Limits, drive_cycle,
    envelope,
};
use crate::mechanism::fourbar::KneeLinkage;
use crate::mechanism::fourbar::fit::{KneeTarget, N_CONSTRAINTS};
use crate::mechanism::fourbar::schedule::{CrankSchedule, ScheduleOptions, schedule};
use crate::study::error::Error;
use crate::study::fourbar::synthesize::DesignRecord;
use crate::units::CELSIUS_ZERO_K;

/// rad/s → rpm.
pub(super) const RPM: f64 = 60.0 / std::f64::consts::TAU;

/// The motor as used.
#[derive(Debug, Clone, Serialize)]
pub struct MotorRecord {
    /// Catalog id or file stem.
    pub id: String,
    /// Full name.
    pub name: String,
    /// Datasheet it comes from.
    pub source: String,
    /// Where the friction comes from.
    pub friction: String,
    /// Total inertia at the motor shaft used (kg·m²).
    pub inertia_kg_m2: f64,
}

/// The crank schedule in brief.
#[derive(Debug, Clone, Serialize)]
pub struct ScheduleRecord {
    /// Crank reversals per stride.
    pub reversals: usize,
    /// Net full crank turns per stride (signed, counter-clockwise +).
    pub turns_per_stride: i64,
    /// Largest range-of-motion coverage error: target clipped to the linkage's swing (deg).
    pub rom_error_deg: f64,
    /// RMS of the coverage error (deg).
    pub rom_error_rms_deg: f64,
    /// Largest knee overshoot past a dead centre between samples (deg).
    pub max_pass_deviation_deg: f64,
}

/// One gait sample of the drive (the schedule's samples: `knee_deg` is the linkage's knee at
/// `crank_rad`, equal to the clipped target).
#[derive(Debug, Clone, Serialize)]
pub struct CycleRow {
    /// Gait phase (%).
    pub phase_pct: f64,
    /// Target knee angle (deg, flexion +).
    pub knee_target_deg: f64,
    /// Knee angle the linkage gives (deg).
    pub knee_deg: f64,
    /// Crank angle (rad, unwrapped, linkage ground frame, counter-clockwise +).
    pub crank_rad: f64,
    /// Knee moment the drive applies (N·m, flexion +).
    pub knee_moment_nm: f64,
    /// Motor speed (rpm).
    pub motor_rpm: f64,
    /// Motor torque (N·m).
    pub motor_torque_nm: f64,
    /// Current (A; `null` without Kt and R).
    pub current_a: Option<f64>,
    /// Terminal voltage (V; `null` without Kt and R).
    pub voltage_v: Option<f64>,
    /// Electrical power (W; `null` without Kt and R).
    pub electrical_power_w: Option<f64>,
}

/// The winding temperature over the walk.
#[derive(Debug, Clone, Serialize)]
pub struct ThermalRecord {
    /// Passed, failed or not checked.
    pub status: CheckStatus,
    /// Walk length (min).
    pub walk_min: f64,
    /// Ambient (°C).
    pub ambient_c: f64,
    /// Hottest winding temperature over the walk (°C).
    pub winding_max_c: Option<f64>,
    /// Hottest winding temperature of the periodic steady state (°C; `null`: none, or not run).
    pub winding_steady_c: Option<f64>,
    /// Winding limit (°C).
    pub limit_c: Option<f64>,
    /// Minutes of walking until the winding limit (`null` with `never` true: never).
    pub minutes_to_limit: Option<f64>,
    /// The steady state stays below the limit.
    pub never: bool,
    /// RMS motor torque over the stride (N·m): the quick check against the continuous rating.
    pub rms_torque_nm: f64,
    /// Continuous torque rating (N·m), if known.
    pub continuous_torque_nm: Option<f64>,
    /// What is missing when the model could not run (motor-file keys).
    pub missing: Vec<String>,
    /// Temperatures over the walk (for the plot).
    pub series: Vec<ThermalPoint>,
}

/// Energy per stride (J) and per battery charge.
#[derive(Debug, Clone, Serialize)]
pub struct EnergyRecord {
    /// Net electrical energy ∫u·i (J).
    pub electrical_j: f64,
    /// Copper loss ∫R i² (J).
    pub copper_j: f64,
    /// Mechanical work of the motor shaft into the reducer ∫τ_L ω (J).
    pub mechanical_j: f64,
    /// Friction at the motor shaft (J).
    pub friction_j: f64,
    /// Work on the knee ∫M q̇ (J).
    pub knee_j: f64,
    /// Returned by the motor as a generator (J).
    pub regenerated_j: f64,
    /// Drawn from the supply (J).
    pub drawn_j: f64,
    /// Change of kinetic energy over the stride (J; 0 for a periodic stride).
    pub kinetic_j: f64,
    /// Change of magnetic energy over the stride (J; 0 for a periodic stride).
    pub magnetic_j: f64,
    /// Share of the regenerated energy the driver returns to the battery (1).
    pub regen_efficiency: f64,
    /// Battery energy per stride with regeneration returned (J).
    pub battery_with_regen_j: f64,
    /// Battery energy per stride with regeneration dissipated (J).
    pub battery_without_regen_j: f64,
    /// Strides per battery charge with regeneration (`null` without a battery energy).
    pub strides_per_charge: Option<f64>,
    /// Strides per battery charge with regeneration dissipated.
    pub strides_per_charge_without_regen: Option<f64>,
}

/// A check that could not run, and what it lacks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotChecked {
    /// The check (`current`, `heat`, …).
    pub check: String,
    /// The missing values (motor-file keys, `driver.*`).
    pub missing: Vec<String>,
}

/// "Can walk" only when every check ran and passed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkVerdict {
    /// Every check ran and passed.
    pub can_walk: bool,
    /// The failed checks, each with why.
    pub failed: Vec<String>,
    /// The checks that could not run.
    pub not_checked: Vec<NotChecked>,
    /// In words: `can walk`, `cannot walk: …`, `not verified: …`.
    pub summary: String,
}

impl WalkVerdict {
    /// The verdict from `checked` (name, passed, detail) and `not_checked`.
    pub fn new(checked: &[(String, bool, String)], not_checked: Vec<NotChecked>) -> Self {
        let failed: Vec<String> = checked
            .iter()
            .filter(|c| !c.1)
            .map(|c| format!("{} ({})", c.0, c.2))
            .collect();
        let can_walk = failed.is_empty() && not_checked.is_empty() && !checked.is_empty();
        let unrun = not_checked
            .iter()
            .map(|n| format!("{} (missing {})", n.check, n.missing.join(", ")))
            .collect::<Vec<_>>()
            .join("; ");
        let summary = if can_walk {
            format!(
                "can walk: every check passed ({})",
                checked
                    .iter()
                    .map(|c| c.0.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        } else if !failed.is_empty() {
            let mut s = format!("cannot walk: {}", failed.join("; "));
            if !unrun.is_empty() {
                s.push_str(&format!("; not verified: {unrun}"));
            }
            s
        } else if checked.is_empty() {
            "not verified: no check could run".to_string()
        } else {
            format!("not verified: {unrun}")
        };
        WalkVerdict {
            can_walk,
            failed,
            not_checked,
            summary,
        }
    }
}

/// The drive of one design along the gait.
#[derive(Debug, Clone, Serialize)]
pub struct DriveReport {
    /// The motor.
    pub motor: MotorRecord,
    /// Motor turns per crank turn (signed: the chain's fixed ratios).
    pub motor_to_crank_ratio: f64,
    /// Why the schedule could not be built (then the rest is empty).
    pub schedule_error: Option<String>,
    /// The crank schedule.
    pub schedule: Option<ScheduleRecord>,
    /// The gait samples.
    pub cycle: Vec<CycleRow>,
    /// Torque, current, voltage, speed.
    pub envelope: Vec<EnvelopeCheck>,
    /// The walk.
    pub thermal: ThermalRecord,
    /// Energy per stride (`null` without an electrical model).
    pub energy: Option<EnergyRecord>,
    /// Winding temperature the resistance of `cycle` and `energy` is taken at (°C).
    pub resistance_temperature_c: f64,
    /// The design's verdict: disc, linkage, range of motion and the drive's checks.
    pub verdict: WalkVerdict,
    /// The drive's checks (torque, current, voltage, speed, heat, range of motion) as
    /// (name, passed, detail) for the design's verdict.
    #[serde(skip)]
    pub(super) checked: Vec<(String, bool, String)>,
    /// The drive's checks that could not run.
    #[serde(skip)]
    pub(super) not_checked: Vec<NotChecked>,
    /// The grid cycle (for the plots).
    #[serde(skip)]
    pub(super) grid: Option<DriveCycle>,
    /// The limits (for the plots).
    #[serde(skip)]
    pub(super) limits: Limits,
    /// The drive model (for the plots).
    #[serde(skip)]
    pub(super) drive_motor: DriveMotor,
}

/// What [`evaluate`] needs.
pub(super) struct DriveInputs<'a> {
    pub dt: &'a Drivetrain,
    pub kl: &'a KneeLinkage,
    pub target: &'a KneeTarget,
    pub cycle_time: f64,
    pub moment: &'a MomentCurve,
    pub mass: f64,
    pub motor: &'a MotorSpec,
    pub drive: &'a DriveSection,
    pub driver: &'a DriverSection,
    pub samples: usize,
    pub phases: &'a [GaitPhase],
}

/// The envelope limits of `motor` with `driver`.
pub(super) fn limits(motor: &MotorSpec, driver: &DriverSection) -> Limits {
    let motor_peak_current = motor.get(Field::PeakCurrent);
    let current = match (driver.current_limit.map(|c| c.si()), motor_peak_current) {
        (Some(d), Some(m)) if m < d => Some((m, "motor datasheet peak current".to_string())),
        (Some(d), _) => Some((d, "study file [driver] current_limit".to_string())),
        (None, Some(m)) => Some((m, "motor datasheet peak current".to_string())),
        (None, None) => None,
    };
    let torque = motor.torque_limit().map(|t| {
        let how = if motor.get(Field::PeakTorque).is_some() {
            "datasheet peak torque"
        } else if motor.get(Field::PeakCurrent).is_some() {
            "Kt × datasheet peak current"
        } else {
            "datasheet stall torque at nominal voltage (no peak rating given)"
        };
        (t, how.to_string())
    });
    Limits {
        torque_n_m: torque,
        current_a: current,
        bus_voltage_v: driver
            .bus_voltage
            .map(|v| (v.si(), "study file [driver] bus_voltage".to_string())),
        speed_rad_s: motor
            .get(Field::MaxSpeed)
            .map(|w| (w, "datasheet maximum speed".to_string())),
    }
}

/// The drive of design `kl` along the gait, with its checks.
///
/// # Errors
/// Input errors for bad drive or driver settings and motor values; a schedule that cannot be
/// built is not an error (the report says why and the verdict fails it).
pub(super) fn evaluate(x: &DriveInputs<'_>) -> Result<DriveReport, Error> {
    let n = x.samples;
    let period = x.cycle_time;
    let time: Vec<f64> = (0..n).map(|k| period * k as f64 / n as f64).collect();
    let q: Vec<f64> = (0..n)
        .map(|k| x.target.at_phase(k as f64 / n as f64))
        .collect();
    let drive_motor = DriveMotor::from_spec(x.motor, x.drive.reducer_inertia(), x.drive.friction());
    let lim = limits(x.motor, x.driver);
    let opts = ScheduleOptions {
        dead_centre_tolerance_rad: x.drive.dead_centre_tolerance.si(),
        ..ScheduleOptions::default()
    };
    let mut report = DriveReport {
        motor: MotorRecord {
            id: x.motor.id.clone(),
            name: x.motor.name.clone(),
            source: x.motor.source.to_string(),
            friction: drive_motor.friction_source.clone(),
            inertia_kg_m2: drive_motor.inertia(),
        },
        motor_to_crank_ratio: x.dt.fixed_ratio(),
        schedule_error: None,
        schedule: None,
        cycle: Vec::new(),
        envelope: Vec::new(),
        thermal: ThermalRecord {
            status: CheckStatus::NotChecked,
            walk_min: x.drive.walk.si() / 60.0,
            ambient_c: x.drive.ambient.si() - CELSIUS_ZERO_K,
            winding_max_c: None,
            winding_steady_c: None,
            limit_c: x
                .motor
                .get(Field::MaxWindingTemperature)
                .map(|t| t - CELSIUS_ZERO_K),
            minutes_to_limit: None,
            never: false,
            rms_torque_nm: 0.0,
            continuous_torque_nm: x.motor.continuous_torque(),
            missing: Vec::new(),
            series: Vec::new(),
        },
        energy: None,
        resistance_temperature_c: DATASHEET_AMBIENT_K - CELSIUS_ZERO_K,
        verdict: WalkVerdict::new(&[], Vec::new()),
        checked: Vec::new(),
        not_checked: Vec::new(),
        grid: None,
        limits: lim,
        drive_motor,
    };
    let sched = match schedule(x.kl, &time, &q, period, &opts) {
        Ok(s) => s,
        Err(e) => {
            report.schedule_error = Some(e.to_string());
            report
                .checked
                .push(("schedule".into(), false, e.to_string()));
            return Ok(report);
        }
    };
    let moment = |p: f64| x.moment.at_phase(p) * x.mass;
    let substeps = x.drive.substeps;
    let cold = drive_cycle(
        x.dt,
        x.kl,
        &sched,
        &moment,
        &report.drive_motor,
        DATASHEET_AMBIENT_K,
        substeps,
    )?;
    let hot_k = thermal(x, &cold, &mut report)?;
    let cycle = cold.at_winding_temperature(&report.drive_motor, hot_k);
    report.resistance_temperature_c = hot_k - CELSIUS_ZERO_K;
    report.schedule = Some(schedule_record(&sched));
    report.cycle = cycle_rows(&sched, &cycle);
    report.envelope = envelope(&cycle, &report.drive_motor, &report.limits, x.phases);
    report.energy = energy_record(&cycle, x.driver);
    judge(&mut report, &sched, x.drive.rom_tolerance.si());
    report.grid = Some(cycle);
    Ok(report)
}

fn schedule_record(s: &CrankSchedule) -> ScheduleRecord {
    ScheduleRecord {
        reversals: s.reversals,
        turns_per_stride: s.turns,
        rom_error_deg: s.rom_error_max_rad.to_degrees(),
        rom_error_rms_deg: s.rom_error_rms_rad.to_degrees(),
        max_pass_deviation_deg: s.max_pass_deviation_rad.to_degrees(),
    }
}

fn cycle_rows(s: &CrankSchedule, c: &DriveCycle) -> Vec<CycleRow> {
    (0..s.time_s.len())
        .map(|k| {
            let j = k * c.substeps;
            let e = c.electrical.as_ref();
            CycleRow {
                phase_pct: 100.0 * s.time_s[k] / s.period_s,
                knee_target_deg: s.knee_target_rad[k].to_degrees(),
                knee_deg: s.knee_rad[k].to_degrees(),
                crank_rad: s.theta1_rad[k],
                knee_moment_nm: c.knee_moment_n_m[j],
                motor_rpm: c.motor_speed_rad_s[j] * RPM,
                motor_torque_nm: c.motor_torque_n_m[j],
                current_a: e.map(|e| e.current_a[j]),
                voltage_v: e.map(|e| e.voltage_v[j]),
                electrical_power_w: c.electrical_power_w(j),
            }
        })
        .collect()
}

/// Runs the walk when the model can; returns the winding temperature (K) the resistance is
/// then taken at: the walk's hottest, else the motor's limit, else 25 °C.
fn thermal(x: &DriveInputs<'_>, cold: &DriveCycle, report: &mut DriveReport) -> Result<f64, Error> {
    let t = &mut report.thermal;
    let n = cold.len() as f64;
    t.rms_torque_nm = (cold.motor_torque_n_m.iter().map(|v| v * v).sum::<f64>() / n).sqrt();
    let fallback = x
        .motor
        .get(Field::MaxWindingTemperature)
        .unwrap_or(DATASHEET_AMBIENT_K);
    let mut missing: Vec<String> = Vec::new();
    if report.drive_motor.rotor_inertia.is_none() {
        missing.push(Field::RotorInertia.key().into());
    }
    if report.drive_motor.torque_constant.is_none() {
        missing.push(Field::TorqueConstant.key().into());
    }
    let model = match ThermalModel::from_spec(x.motor) {
        Ok(m) => Some(m),
        Err(crate::actuator::catalog::MotorError::Missing { fields, .. }) => {
            missing.extend(fields);
            None
        }
        Err(e) => return Err(e.into()),
    };
    missing.dedup();
    let (Some(model), Some(_), true) = (model, cold.electrical.as_ref(), missing.is_empty()) else {
        t.missing = missing;
        return Ok(fallback);
    };
    let walk = walk_of(cold, x.drive).ok_or_else(|| Error::Internal("no currents".into()))?;
    let out = model.walk(&Walk {
        max_points: 1000,
        ..walk
    })?;
    t.winding_max_c = Some(out.winding_max_c);
    t.winding_steady_c = out.steady.as_ref().map(|s| s.winding_max_c);
    t.limit_c = Some(out.limit_c);
    t.minutes_to_limit = out.minutes_to_limit;
    t.never = out.minutes_to_limit.is_none() && out.steady.is_some();
    t.status = if out.winding_max_c <= out.limit_c {
        CheckStatus::Passed
    } else {
        CheckStatus::Failed
    };
    t.series = out.series;
    Ok(out.winding_max_c + CELSIUS_ZERO_K)
}

/// The walk of `[drive]` repeating the strides of `cold`: its currents, the ambient and the
/// friction loss (spread evenly over the stride, heating the winding as `[drive]` friction
/// is counted at the motor shaft), with one plotted point; `None` without an electrical model.
pub(super) fn walk_of(cold: &DriveCycle, drive: &DriveSection) -> Option<Walk> {
    let el = cold.electrical.as_ref()?;
    let mut walk = Walk::new(drive.walk.si(), cold.period_s, el.current_a.clone());
    walk.ambient_temperature = drive.ambient.si();
    walk.extra_loss =
        cold.stride_energy().friction_j.max(0.0) / (cold.step_s() * cold.len() as f64);
    walk.max_points = 1;
    Some(walk)
}

fn energy_record(c: &DriveCycle, driver: &DriverSection) -> Option<EnergyRecord> {
    c.electrical.as_ref()?;
    let e = c.stride_energy();
    let eta = driver.regen_efficiency.si();
    let with = e.battery_j(eta);
    let without = e.battery_j(0.0);
    let per_charge = |per: f64| {
        driver
            .battery_energy
            .map(|b| b.si())
            .filter(|_| per > 0.0)
            .map(|b| b / per)
    };
    Some(EnergyRecord {
        electrical_j: e.electrical_j,
        copper_j: e.copper_j,
        mechanical_j: e.shaft_j,
        friction_j: e.friction_j,
        knee_j: e.knee_j,
        regenerated_j: e.regenerated_j,
        drawn_j: e.drawn_j,
        kinetic_j: e.kinetic_change_j,
        magnetic_j: e.magnetic_change_j,
        regen_efficiency: eta,
        battery_with_regen_j: with,
        battery_without_regen_j: without,
        strides_per_charge: per_charge(with),
        strides_per_charge_without_regen: per_charge(without),
    })
}

/// The drive's checks: range of motion, the four envelope checks and heat.
fn judge(r: &mut DriveReport, s: &CrankSchedule, rom_tolerance: f64) {
    let rom = s.rom_error_max_rad;
    r.checked.push((
        "range of motion".into(),
        rom <= rom_tolerance,
        format!(
            "the swing misses the target by up to {:.3}°, tolerance {:.3}°",
            rom.to_degrees(),
            rom_tolerance.to_degrees()
        ),
    ));
    for c in &r.envelope {
        match c.status {
            CheckStatus::NotChecked => r.not_checked.push(NotChecked {
                check: c.name.into(),
                missing: c.missing.clone(),
            }),
            st => {
                let w = c.worst.as_ref();
                r.checked.push((
                    c.name.into(),
                    st == CheckStatus::Passed,
                    format!(
                        "worst {:.4} {} at {:.1} % of the cycle against {:.4} {}",
                        w.map_or(0.0, |w| w.value.abs()),
                        c.unit,
                        w.map_or(0.0, |w| w.phase_pct),
                        c.limit.unwrap_or(0.0),
                        c.unit
                    ),
                ));
            }
        }
    }
    let t = &r.thermal;
    match t.status {
        CheckStatus::NotChecked => r.not_checked.push(NotChecked {
            check: "heat".into(),
            missing: t.missing.clone(),
        }),
        st => r.checked.push((
            "heat".into(),
            st == CheckStatus::Passed,
            format!(
                "winding reaches {:.1} °C over a {:.1} min walk, limit {:.1} °C",
                t.winding_max_c.unwrap_or(f64::NAN),
                t.walk_min,
                t.limit_c.unwrap_or(f64::NAN)
            ),
        )),
    }
}

/// The verdict on a whole design: the disc (`disc_valid`), the synthesis constraints of `d`
/// (assembly, transmission angle, stance torque, Grashof type), then the drive's checks.
pub(super) fn design_verdict(
    disc_valid: bool,
    d: &DesignRecord,
    drive: &DriveReport,
) -> WalkVerdict {
    let mut checked = vec![(
        "cycloid disc".to_string(),
        disc_valid,
        "the disc does not validate".to_string(),
    )];
    // The geometry's own constraints: the drive's (objective `energy`) are judged below on
    // the full grid, with this design's motor.
    let broken: Vec<&str> = d
        .constraints
        .iter()
        .take(N_CONSTRAINTS)
        .filter(|c| !c.met)
        .map(|c| c.name)
        .collect();
    checked.push((
        "linkage".to_string(),
        broken.is_empty(),
        format!("breaks {}", broken.join(", ")),
    ));
    checked.extend(drive.checked.iter().cloned());
    WalkVerdict::new(&checked, drive.not_checked.clone())
}
