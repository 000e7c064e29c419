//! The drive as the four-bar synthesis's objective (`[fourbar] objective = "energy"`): every
//! linkage the particle swarm tries is driven along the gait by the study's motor, reducer and
//! belt, and judged by the battery energy per stride (tags `limbkit.design.energy`,
//! `limbkit.drive.energy`) under the drive's own constraints.
//!
//! For a design x = (r1, r2, r3, rb, θ0, φ0) whose geometry assembles over a full crank turn:
//! the crank schedule by inversion ([`crate::mechanism::fourbar::schedule`]) on
//! min(`n`, [`DESIGN_SAMPLES`]) gait samples (critical points bracketed on [`DESIGN_CRITICAL_SAMPLES`] crank angles), the motor
//! along it ([`crate::mechanism::drivetrain::drive_cycle`], on
//! [`DESIGN_SUBSTEPS`] grid points per sample: a coarser grid than the final check's), the
//! winding temperature over the walk ([`crate::actuator::thermal`]), and the cycle again at the
//! walk's hottest winding temperature, exactly as [`super::drive`] checks the chosen design.
//! Constraints, each dimensionless and ≤ 0 when met ([`CONSTRAINT_NAMES`]):
//! - range of motion: (largest coverage error − `rom_tolerance`)/`rom_tolerance`;
//! - envelope: max |τm|/τ_peak − 1, max |i|/I_max − 1, max |u|/V_bus − 1, max |ωm|/ω_max − 1;
//! - heat: (hottest winding temperature over the walk − limit)/(limit − ambient).
//!
//! A limit the motor or the study does not give, or a datasheet without the thermal model,
//! leaves that constraint out (−1, always met); the chosen design's verdict then says the
//! check could not run. Only the electrical model (Kt, R, L, J) is required.
//!
//! A design that does not turn, or that no crank motion can make follow the gait, gets every
//! drive constraint = [`UNDRIVEN`] and no objective value (the swarm sees 0, which Deb's rules
//! never look at for an infeasible design): any design the drive can follow, however far it
//! misses its limits, then has the smaller total violation. The objective is the battery energy per stride with the regenerated energy
//! returned at `[driver] regen_efficiency` (J). The chosen design is then checked again on the
//! full grid by the study's drive check (`drive::evaluate`): its verdict, not these constraints, says whether it
//! can walk.
//!
//! This objective allocates (the schedule, the cycle and the walk build their vectors) and
//! costs about a millisecond per design; the PSO's default budget for it is smaller than the
//! geometry objectives' (see `studies/knee.toml`).

use super::drive::{limits, walk_of};
use super::gait::MomentCurve;
use super::spec::KneeStudy;
use crate::actuator::catalog::{DATASHEET_AMBIENT_K, Field, MotorSpec};
use crate::actuator::thermal::ThermalModel;
use crate::error::InvalidInput;
use crate::mechanism::drivetrain::{DriveMotor, Drivetrain, Limits, drive_cycle};
use crate::mechanism::fourbar::fit::{DesignEvaluation, KneeTarget, N_VARIABLES};
use crate::mechanism::fourbar::schedule::{ScheduleOptions, schedule};
use crate::mechanism::fourbar::{Branch, FourBar, KneeLinkage, KneeMap};
use crate::study::error::Error;
use crate::study::fourbar::synthesize::DesignObjective;

/// Grid points per gait sample of the drive while the swarm searches (the chosen design is
/// checked on `[drive] substeps`).
pub const DESIGN_SUBSTEPS: usize = 2;

/// Gait samples per stride of the swarm's schedules, at most (the chosen design's check uses
/// `[report] samples`). 50 were too few: on the default study the swarm found a schedule that
/// only the coarse grid could follow (40 J per stride on it, 580 J on the full grid); at 100 the
/// chosen design's energy, current and winding temperature agree with the full check within 5 %.
pub const DESIGN_SAMPLES: usize = 100;

/// Crank angles per crank motion on which the swarm's schedules bracket the knee link's
/// critical points (the chosen design's check uses
/// [`crate::mechanism::fourbar::schedule::CRITICAL_SAMPLES`]).
pub const DESIGN_CRITICAL_SAMPLES: usize = 192;

/// Each drive constraint of a design the drive cannot follow (far above any violation of a
/// design it can follow).
pub const UNDRIVEN: f64 = 1e3;

/// The drive constraints, in the order they are written.
pub const CONSTRAINT_NAMES: [&str; 6] = [
    "drive: range of motion covered",
    "drive: motor torque <= peak torque",
    "drive: current <= current limit",
    "drive: voltage <= bus voltage",
    "drive: motor speed <= maximum speed",
    "drive: winding temperature over the walk <= limit",
];

/// The drive figures of one linkage, the objectives `limbkit knee pareto` chooses from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveFigures {
    /// Battery energy per stride, regenerated energy returned at `[driver] regen_efficiency` (J).
    pub energy_j: f64,
    /// Peak motor torque over the motor's peak torque (1; +∞ when the motor gives no limit).
    pub torque_utilisation: f64,
    /// Largest range-of-motion coverage error of the schedule (rad).
    pub rom_error_max_rad: f64,
    /// RMS of the coverage error over the gait samples (rad).
    pub rom_error_rms_rad: f64,
}

/// The drive of a candidate linkage, reduced to the objective and the constraints.
#[derive(Debug, Clone)]
pub struct DriveObjective {
    dt: Drivetrain,
    motor: DriveMotor,
    /// The winding's thermal model (`None`: the datasheet lacks it; heat is not constrained).
    thermal: Option<ThermalModel>,
    /// Winding temperature the resistance is taken at without a thermal model (K): the
    /// motor's limit, else 25 °C (as the check).
    fallback_k: f64,
    /// Limits (N·m, A, V, rad/s; +∞ where the datasheet or the study gives none: not
    /// constrained).
    limit: [f64; 4],
    branch: Branch,
    knee: KneeMap,
    /// Gait sample times (s) and the target knee angle at each (rad).
    time: Vec<f64>,
    knee_target: Vec<f64>,
    period: f64,
    moment: MomentCurve,
    mass: f64,
    schedule: ScheduleOptions,
    rom_tolerance: f64,
    regen_efficiency: f64,
    walk: crate::study::knee::spec::DriveSection,
}

/// What [`DriveObjective::new`] is built from.
pub(super) struct DriveObjectiveInputs<'a> {
    pub study: &'a KneeStudy,
    pub dt: &'a Drivetrain,
    pub motor: &'a MotorSpec,
    pub target: &'a KneeTarget,
    pub moment: &'a MomentCurve,
    pub mass: f64,
    pub cycle_time: f64,
    pub samples: usize,
}

impl DriveObjective {
    /// The objective for the study's motor, chain and gait.
    ///
    /// A limit the motor or the study does not give (peak torque, current limit, bus voltage,
    /// maximum speed) or a missing thermal model leaves its constraint out (always met); the
    /// chosen design's verdict then says the check could not run.
    ///
    /// # Errors
    /// [`Error::Invalid`] (`fourbar.objective`) naming the datasheet values the energy
    /// objective needs and the motor lacks: Kt, R, L and J (the electrical model).
    pub(super) fn new(x: &DriveObjectiveInputs<'_>) -> Result<Self, Error> {
        let study = x.study;
        let motor = DriveMotor::from_spec(
            x.motor,
            study.drive.reducer_inertia(),
            study.drive.friction(),
        );
        let missing: Vec<String> = motor.missing().iter().map(|f| f.key().into()).collect();
        let thermal = match ThermalModel::from_spec(x.motor) {
            Ok(m) => Some(m),
            Err(crate::actuator::catalog::MotorError::Missing { .. }) => None,
            Err(e) => return Err(e.into()),
        };
        let Limits {
            torque_n_m,
            current_a,
            bus_voltage_v,
            speed_rad_s,
        } = limits(x.motor, &study.driver);
        let limit = [torque_n_m, current_a, bus_voltage_v, speed_rad_s]
            .map(|l| l.map_or(f64::INFINITY, |(v, _)| v));
        if !missing.is_empty() {
            return Err(InvalidInput::new(
                "fourbar.objective",
                "energy",
                format!(
                    "the energy objective follows the drive to the motor's terminals; motor {} lacks {} (give them, or use objective \"rom\")",
                    x.motor.id,
                    missing.join(", ")
                ),
            )
            .into());
        };
        let n = x.samples.min(DESIGN_SAMPLES);
        let spec_knee = &study.fourbar;
        Ok(Self {
            dt: x.dt.clone(),
            motor,
            thermal,
            fallback_k: x
                .motor
                .get(Field::MaxWindingTemperature)
                .unwrap_or(DATASHEET_AMBIENT_K),
            limit,
            branch: spec_knee.branch,
            knee: KneeMap {
                link: spec_knee.knee_link,
                zero: spec_knee.knee_zero.si(),
                flexion: spec_knee.knee_flexion,
            },
            time: (0..n).map(|k| x.cycle_time * k as f64 / n as f64).collect(),
            knee_target: (0..n)
                .map(|k| x.target.at_phase(k as f64 / n as f64))
                .collect(),
            period: x.cycle_time,
            moment: x.moment.clone(),
            mass: x.mass,
            schedule: ScheduleOptions {
                dead_centre_tolerance_rad: study.drive.dead_centre_tolerance.si(),
                critical_samples: DESIGN_CRITICAL_SAMPLES,
            },
            rom_tolerance: study.drive.rom_tolerance.si(),
            regen_efficiency: study.driver.regen_efficiency.si(),
            walk: study.drive.clone(),
        })
    }

    /// The drive figures and constraints ([`CONSTRAINT_NAMES`], written into `g`) of linkage
    /// `kl`, or `None` where the drive cannot follow the gait (no schedule, or the cycle cannot
    /// be built).
    pub(super) fn figures(&self, kl: &KneeLinkage, g: &mut [f64]) -> Option<DriveFigures> {
        let sched = schedule(
            kl,
            &self.time,
            &self.knee_target,
            self.period,
            &self.schedule,
        )
        .ok()?;
        let moment = |p: f64| self.moment.at_phase(p) * self.mass;
        let cold = drive_cycle(
            &self.dt,
            kl,
            &sched,
            &moment,
            &self.motor,
            DATASHEET_AMBIENT_K,
            DESIGN_SUBSTEPS,
        )
        .ok()?;
        let hot_k = match &self.thermal {
            Some(model) => {
                let walk = walk_of(&cold, &self.walk)?;
                Some(model.walk_peak(&walk).ok()? + crate::units::CELSIUS_ZERO_K)
            }
            None => None,
        };
        // As the check: the resistance at the walk's hottest winding temperature, else at the
        // motor's limit, else at 25 °C.
        let r_k = hot_k.unwrap_or(self.fallback_k);
        let cycle = cold.at_winding_temperature(&self.motor, r_k);
        let el = cycle.electrical.as_ref()?;
        let peak = |v: &[f64]| v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let tol = self.rom_tolerance.max(1e-3_f64.to_radians());
        g[0] = (sched.rom_error_max_rad - self.rom_tolerance) / tol;
        let worst = [
            peak(&cycle.motor_torque_n_m),
            peak(&el.current_a),
            peak(&el.voltage_v),
            peak(&cycle.motor_speed_rad_s),
        ];
        for (k, (w, l)) in worst.iter().zip(self.limit).enumerate() {
            g[1 + k] = w / l - 1.0;
        }
        g[5] = match (&self.thermal, hot_k) {
            (Some(m), Some(hot)) => {
                let limit = m.max_winding_temperature;
                (hot - limit) / (limit - self.walk.ambient.si())
            }
            _ => -1.0,
        };
        Some(DriveFigures {
            energy_j: cycle.stride_energy().battery_j(self.regen_efficiency),
            torque_utilisation: worst[0] / self.limit[0],
            rom_error_max_rad: sched.rom_error_max_rad,
            rom_error_rms_rad: sched.rom_error_rms_rad,
        })
    }

    /// The motor or the study gives a peak torque (the torque utilisation is then finite).
    pub(super) fn has_torque_limit(&self) -> bool {
        self.limit[0].is_finite()
    }

    /// The linkage of design x = (r1, r2, r3, rb, θ0, φ0) on the study's branch and knee map.
    pub(super) fn linkage(&self, x: &[f64; N_VARIABLES]) -> Option<KneeLinkage> {
        FourBar::new(x[0], x[1], x[2], x[3], x[4])
            .ok()
            .and_then(|fb| KneeLinkage::new(fb, self.branch, self.knee).ok())
    }
}

impl DesignObjective for DriveObjective {
    fn constraint_names(&self) -> &[&'static str] {
        &CONSTRAINT_NAMES
    }

    fn evaluate(
        &self,
        x: &[f64; N_VARIABLES],
        geometry: &DesignEvaluation,
        g: &mut [f64],
    ) -> Option<f64> {
        g.fill(UNDRIVEN);
        if geometry.constraints[0] > 0.0 {
            return None;
        }
        let kl = self.linkage(x)?;
        let f = self.figures(&kl, g).map(|d| d.energy_j);
        if f.is_none() {
            g.fill(UNDRIVEN);
        }
        f
    }
}
