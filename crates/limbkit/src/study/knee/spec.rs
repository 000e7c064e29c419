//! The knee study file: its sections (`[gait]` and `[demand]` from [`super::gait`], `[motor]`,
//! `[cycloid]`, `[belt]`, `[bearing]`, `[fourbar]`, `[report]`), [`load`] and the checks of the
//! settings no other part checks.

use serde::{Deserialize, Serialize};

use super::gait::{DemandSection, GaitSection};
use super::pareto_spec::KneeParetoSection;
use crate::actuator::catalog::{Field, MotorSpec, by_name};
use crate::config::parse_toml;
use crate::error::InvalidInput;
use crate::mechanism::cycloid::EfficiencyModel;
use crate::mechanism::drivetrain::Friction;
use crate::mechanism::drivetrain::{Efficiency, Motor, TorqueSpeed};
use crate::mechanism::fourbar::fit::{CrankDirection, GrashofRequirement, Objective};
use crate::mechanism::fourbar::{Branch, Flexion, KneeLink};
use crate::study::StudySource;
use crate::study::cycloid::{DiscSection, MaterialSpec};
use crate::study::error::Error;
use crate::study::fourbar::spec::{BoundsSpec, PsoSpec};
use crate::units::{
    Angle, AngularSpeed, Current, Energy, Inertia, Ratio, Temperature, Time, Torque, Voltage,
};

/// The embedded default: seed 000's knee with the corrected cycloid, on the knee angle and
/// moment of Horst et al. 2019 subject S01 (one adult, per kg) and a 120 kg user.
pub const DEFAULT_STUDY: &str = include_str!("../../../studies/knee.toml");

fn unit_ratio() -> Ratio {
    Ratio::from_si(1.0)
}

/// `[motor]`: a catalog motor (`catalog = "maxon_ec4pole30_305014"`, see `limbkit motor list`),
/// a motor file of your own in the catalog's format (`file = "my_motor.toml"`, relative to the
/// study file; the caller reads it and attaches it with [`MotorSection::attach_file`]) or, as
/// before the catalog, a peak torque with an optional torque–speed line and continuous
/// rating (then the drive knows only these values and its verdict says what it could not
/// check).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSection {
    /// A built-in motor ([`crate::actuator::catalog::by_name`]).
    #[serde(default)]
    pub catalog: Option<String>,
    /// A motor file (the catalog's TOML format), relative to the study file.
    #[serde(default)]
    pub file: Option<String>,
    /// The motor file as read and validated ([`MotorSection::attach_file`]).
    #[serde(skip)]
    pub file_spec: Option<MotorSpec>,
    /// Name for reports (default: the catalog motor's name, else `motor`).
    #[serde(default)]
    pub name: Option<String>,
    /// Peak torque (the paper's 0.94 N·m); with a no-load speed, the current limit. Default
    /// for a catalog motor: its torque limit (peak torque, Kt × peak current, else stall).
    #[serde(default)]
    pub peak_torque: Option<Torque>,
    /// Factor the chain applies to the motor torque (default 1: the torques are shaft torques;
    /// the paper uses 0.98).
    #[serde(default = "unit_ratio")]
    pub efficiency: Ratio,
    /// No-load speed: with it the motor follows a torque–speed line (default for a catalog
    /// motor: its datasheet value).
    #[serde(default)]
    pub no_load_speed: Option<AngularSpeed>,
    /// Stall torque of the line (default: the peak torque, or the datasheet's).
    #[serde(default)]
    pub stall_torque: Option<Torque>,
    /// Continuous (thermal) torque rating (default for a catalog motor: its datasheet value).
    #[serde(default)]
    pub continuous_torque: Option<Torque>,
}

impl MotorSection {
    /// The section naming catalog motor `name` and nothing else.
    pub fn catalog(name: &str) -> Self {
        Self {
            catalog: Some(name.to_string()),
            file: None,
            file_spec: None,
            name: None,
            peak_torque: None,
            efficiency: unit_ratio(),
            no_load_speed: None,
            stall_torque: None,
            continuous_torque: None,
        }
    }

    /// Reads the motor file `text` (named `source_name` in errors) that `file` names.
    ///
    /// # Errors
    /// [`Error::Motor`] for a file that does not parse or validate (naming the key and line).
    pub fn attach_file(&mut self, text: &str, source_name: &str) -> Result<(), Error> {
        self.file_spec = Some(MotorSpec::from_toml(text, source_name)?);
        Ok(())
    }

    /// The motor's datasheet: the catalog motor, the attached file, or one holding only this section's values.
    ///
    /// # Errors
    /// [`Error::Motor`] for an unknown catalog name; [`Error::Invalid`] for neither `catalog`
    /// nor `peak_torque`.
    pub fn spec(&self) -> Result<MotorSpec, Error> {
        if self.catalog.is_some() && self.file.is_some() {
            return Err(InvalidInput::new(
                "motor.file",
                "(with motor.catalog)",
                "give either a catalog motor or a motor file, not both",
            )
            .into());
        }
        if let Some(name) = &self.catalog {
            return Ok(by_name(name)?);
        }
        if let Some(f) = &self.file {
            return self.file_spec.clone().ok_or_else(|| {
                InvalidInput::new("motor.file", f, "the motor file was not read").into()
            });
        }
        let Some(peak) = self.peak_torque else {
            return Err(InvalidInput::new(
                "motor",
                "(no catalog, no peak_torque)",
                "name a catalog motor (motor.catalog, see `limbkit motor list`) or give motor.peak_torque",
            )
            .into());
        };
        let mut text = format!(
            "name = {:?}\nkind = \"brushless\"\n[source]\ndocument = \"the study file's [motor] section\"\nedition = \"as given\"\n[values]\npeak_torque = \"{} N m\"\n",
            self.name.clone().unwrap_or_else(|| "motor".into()),
            peak.si()
        );
        if let Some(w) = self.no_load_speed {
            text.push_str(&format!("no_load_speed = \"{} rad/s\"\n", w.si()));
        }
        if let Some(t) = self.stall_torque {
            text.push_str(&format!("stall_torque = \"{} N m\"\n", t.si()));
        }
        if let Some(t) = self.continuous_torque {
            text.push_str(&format!("continuous_torque = \"{} N m\"\n", t.si()));
        }
        Ok(MotorSpec::from_toml(&text, "study file [motor]")?)
    }

    /// The chain's motor model (peak torque, torque–speed line, continuous rating). A catalog
    /// motor's peak torque is its torque limit, capped at `Kt` × the driver's current limit
    /// `current_limit` (A) when both are known.
    ///
    /// # Errors
    /// As [`MotorSection::spec`]; [`Error::Invalid`] for a stall torque without a no-load speed
    /// or a catalog motor without any torque limit.
    pub fn motor(&self, current_limit: Option<f64>) -> Result<Motor, Error> {
        let spec = self.spec()?;
        let catalog = self.catalog.is_some() || self.file.is_some();
        let driver_cap = spec
            .torque_constant()
            .zip(current_limit)
            .map(|(kt, i)| kt * i);
        let peak = match (self.peak_torque, spec.torque_limit()) {
            (Some(t), _) => t.si(),
            (None, Some(t)) => driver_cap.map_or(t, |c| c.min(t)),
            (None, None) => {
                return Err(InvalidInput::new(
                    "motor.peak_torque",
                    "(not given)",
                    "the catalog motor has no peak torque, peak current or stall torque: give motor.peak_torque",
                )
                .into());
            }
        };
        let w0 = self
            .no_load_speed
            .map(AngularSpeed::si)
            .or_else(|| catalog.then(|| spec.get(Field::NoLoadSpeed)).flatten());
        let stall = self
            .stall_torque
            .map(Torque::si)
            .or_else(|| catalog.then(|| spec.get(Field::StallTorque)).flatten());
        let torque_speed = match (w0, stall) {
            (None, None) => TorqueSpeed::Peak { torque_n_m: peak },
            (None, Some(_)) if !catalog => {
                return Err(InvalidInput::new(
                    "motor.stall_torque",
                    "(given)",
                    "a torque-speed line needs motor.no_load_speed too",
                )
                .into());
            }
            (None, Some(_)) => TorqueSpeed::Peak { torque_n_m: peak },
            (Some(w0), stall) => TorqueSpeed::Line {
                stall_torque_n_m: stall.unwrap_or(peak).max(peak),
                no_load_speed_rad_s: w0,
                current_limit_n_m: Some(peak),
            },
        };
        let continuous = self
            .continuous_torque
            .map(Torque::si)
            .or_else(|| catalog.then(|| spec.continuous_torque()).flatten());
        Ok(Motor {
            name: self.name.clone().unwrap_or_else(|| {
                if catalog {
                    spec.name.clone()
                } else {
                    "motor".to_string()
                }
            }),
            torque_speed,
            continuous_torque_n_m: continuous,
            efficiency: Efficiency::new(self.efficiency.si(), "study file [motor] efficiency"),
        })
    }
}

fn zero_ratio() -> Ratio {
    Ratio::from_si(0.0)
}

/// `[driver]`: the motor driver and battery.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriverSection {
    /// Bus (battery) voltage: the voltage check's limit.
    #[serde(default)]
    pub bus_voltage: Option<Voltage>,
    /// The driver's current limit: the current check's limit (with the motor's peak current).
    #[serde(default)]
    pub current_limit: Option<Current>,
    /// Share of the regenerated energy returned to the battery (default 0: dissipated).
    #[serde(default = "zero_ratio")]
    pub regen_efficiency: Ratio,
    /// Battery energy, for strides per charge.
    #[serde(default)]
    pub battery_energy: Option<Energy>,
}

/// How `[drive] friction` is chosen: `"datasheet"` (Coulomb `Kt·I0`), `"zero"`, or a table
/// `{ coulomb = "5 mN m", viscous = "1e-6 N m s" }`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(untagged)]
pub enum FrictionSpec {
    /// `"datasheet"` or `"zero"`.
    Named(FrictionName),
    /// Given values.
    Given {
        /// Coulomb torque at the motor shaft.
        coulomb: Torque,
        /// Viscous coefficient at the motor shaft (N·m·s/rad; a bare number).
        #[serde(default)]
        viscous: f64,
    },
    /// Not given: the datasheet's.
    #[default]
    #[serde(skip)]
    Default,
}

/// A named friction choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionName {
    /// Coulomb `Kt·I0` from the datasheet.
    Datasheet,
    /// None.
    Zero,
}

fn ten_minutes() -> Time {
    Time::from_si(600.0)
}
fn room() -> Temperature {
    Temperature::from_si(crate::actuator::catalog::DATASHEET_AMBIENT_K)
}
fn twenty() -> usize {
    20
}
fn one_degree() -> Angle {
    Angle::from_si(1f64.to_radians())
}

/// `[drive]`: how the drive is followed along the gait.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSection {
    /// Length of the walk the winding temperature is followed over (default 10 min).
    #[serde(default = "ten_minutes")]
    pub walk: Time,
    /// Ambient temperature (default 25 °C).
    #[serde(default = "room")]
    pub ambient: Temperature,
    /// Inertia of the reducer's input side at the motor shaft (default 0, said so).
    #[serde(default)]
    pub reducer_inertia: Option<Inertia>,
    /// Friction at the motor shaft (default `datasheet`).
    #[serde(default)]
    pub friction: FrictionSpec,
    /// Grid points per gait sample for the motor's dynamics (1–1000, default 20).
    #[serde(default = "twenty")]
    pub substeps: usize,
    /// How far a local extremum of the target may lie from a dead centre for the crank to pass
    /// it (default 1°).
    #[serde(default = "one_degree")]
    pub dead_centre_tolerance: Angle,
    /// Largest range-of-motion coverage error the check accepts (default 1°).
    #[serde(default = "one_degree")]
    pub rom_tolerance: Angle,
}

impl Default for DriveSection {
    fn default() -> Self {
        Self {
            walk: ten_minutes(),
            ambient: room(),
            reducer_inertia: None,
            friction: FrictionSpec::Default,
            substeps: twenty(),
            dead_centre_tolerance: one_degree(),
            rom_tolerance: one_degree(),
        }
    }
}

impl DriveSection {
    /// The reducer inertia (kg·m²; 0 when not given).
    pub fn reducer_inertia(&self) -> f64 {
        self.reducer_inertia.map_or(0.0, Inertia::si)
    }

    /// The friction choice.
    pub fn friction(&self) -> Friction {
        match &self.friction {
            FrictionSpec::Named(FrictionName::Zero) => Friction::Zero,
            FrictionSpec::Named(FrictionName::Datasheet) | FrictionSpec::Default => {
                Friction::Datasheet
            }
            FrictionSpec::Given { coulomb, viscous } => Friction::Given {
                coulomb_n_m: coulomb.si(),
                viscous_n_m_s: *viscous,
            },
        }
    }

    /// Checks the values no other part checks.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `drive.walk`, `drive.substeps`, `drive.rom_tolerance`,
    /// `drive.dead_centre_tolerance`, `drive.reducer_inertia`, `drive.friction`.
    pub fn check(&self) -> Result<(), Error> {
        let w = self.walk.si();
        if !(w.is_finite() && w > 0.0 && w <= 24.0 * 3600.0) {
            return Err(InvalidInput::new(
                "drive.walk",
                format!("{w} s"),
                "give a walk longer than 0 and at most 24 h",
            )
            .into());
        }
        if !(1..=1000).contains(&self.substeps) {
            return Err(
                InvalidInput::new("drive.substeps", self.substeps, "give 1 to 1000").into(),
            );
        }
        let r = self.rom_tolerance.si();
        if !(r.is_finite() && r >= 0.0) {
            return Err(InvalidInput::new(
                "drive.rom_tolerance",
                format!("{} deg", r.to_degrees()),
                "must be zero or positive",
            )
            .into());
        }
        let j = self.reducer_inertia();
        if !(j.is_finite() && j >= 0.0) {
            return Err(InvalidInput::new(
                "drive.reducer_inertia",
                format!("{j} kg m^2"),
                "must be zero or positive",
            )
            .into());
        }
        if let Friction::Given {
            coulomb_n_m,
            viscous_n_m_s,
        } = self.friction()
        {
            if !(coulomb_n_m.is_finite()
                && coulomb_n_m >= 0.0
                && viscous_n_m_s.is_finite()
                && viscous_n_m_s >= 0.0)
            {
                return Err(InvalidInput::new(
                    "drive.friction",
                    format!("coulomb {coulomb_n_m} N m, viscous {viscous_n_m_s} N m s"),
                    "both must be zero or positive",
                )
                .into());
            }
        }
        Ok(())
    }
}

fn steel() -> MaterialSpec {
    MaterialSpec::Preset("steel".into())
}
fn two() -> u32 {
    2
}

/// `[cycloid]`: the disc (`[cycloid.disc]`, as the cycloid study's `[disc]`), its efficiency
/// model and the materials for the pin-load check at the chain's peak torque.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CycloidSection {
    /// The disc.
    pub disc: DiscSection,
    /// The efficiency model (default: the paper's constant 0.89).
    #[serde(default)]
    pub efficiency: Option<EfficiencyModel>,
    /// Ring pin material (default steel).
    #[serde(default = "steel")]
    pub pin_material: MaterialSpec,
    /// Disc material (default steel).
    #[serde(default = "steel")]
    pub disc_material: MaterialSpec,
    /// Discs sharing the torque (default 2).
    #[serde(default = "two")]
    pub discs: u32,
}

/// `[belt]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BeltSection {
    /// Ratio ω_in/ω_out (the paper's 4).
    pub ratio: f64,
    /// Other available ratios: with any, the study runs once per ratio (`ratio` and these) and
    /// keeps the design that can walk, else the one with the fewest failed checks, then the
    /// least battery energy per stride (`belt_options` in the outcome lists them all).
    #[serde(default)]
    pub ratios: Vec<f64>,
    /// Efficiency; the paper gives none, so lossless unless set.
    #[serde(default)]
    pub efficiency: Option<Ratio>,
}

/// `[bearing]`: the knee bearing.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BearingSection {
    /// Efficiency (the paper's 0.95).
    pub efficiency: Ratio,
}

/// `[fourbar]`: conventions, objective and constraints of the synthesis, with its bounds and
/// optimizer settings (the four-bar synthesis study's, see [`crate::study::fourbar::spec`]). The
/// torque constraint's demand and crank torque come from `[demand]` and the chain.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FourbarSection {
    /// Assembly branch.
    pub branch: Branch,
    /// Link carrying the shank.
    pub knee_link: KneeLink,
    /// Absolute angle of the knee link at the straight knee.
    pub knee_zero: Angle,
    /// Flexion sense of the knee link.
    pub knee_flexion: Flexion,
    /// Crank sense over the gait cycle.
    pub crank_direction: CrankDirection,
    /// What to minimise.
    pub objective: Objective,
    /// Transmission-angle limit.
    pub mu_min: Angle,
    /// Optional Grashof type.
    #[serde(default)]
    pub grashof: Option<GrashofRequirement>,
    /// Stance window [start, end) of the torque constraint.
    pub stance: [Ratio; 2],
    /// Design-variable bounds.
    pub bounds: BoundsSpec,
    /// Optimizer settings (objective `energy`: of its first stage, the `rom` synthesis whose
    /// designs start the second).
    pub pso: PsoSpec,
    /// Optimizer settings of objective `energy`'s second stage, the swarm over the drive
    /// (default [`DRIVE_PSO`] with `pso`'s seed).
    #[serde(default)]
    pub drive_pso: Option<PsoSpec>,
}

/// The second stage's swarm of objective `energy` when `[fourbar.drive_pso]` is not given:
/// 16 particles, 30 generations, 2 runs (each design costs a drive along the gait).
pub const DRIVE_PSO: (usize, usize, usize) = (16, 30, 2);

impl FourbarSection {
    /// The swarm of objective `energy`'s second stage: `[fourbar.drive_pso]`, else
    /// [`DRIVE_PSO`] with `[fourbar.pso]`'s seed.
    pub fn drive_pso(&self) -> PsoSpec {
        self.drive_pso.clone().unwrap_or(PsoSpec {
            particles: DRIVE_PSO.0,
            generations: DRIVE_PSO.1,
            repeats: DRIVE_PSO.2,
            seed: self.pso.seed,
        })
    }
}

fn six() -> usize {
    6
}
fn hundred() -> usize {
    100
}

/// `[report]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSection {
    /// Linkage poses drawn (2–12, default 6).
    #[serde(default = "six")]
    pub poses: usize,
    /// Gait-cycle samples of the demand check (10–2000, default 100).
    #[serde(default = "hundred")]
    pub samples: usize,
}

impl Default for ReportSection {
    fn default() -> Self {
        Self {
            poses: six(),
            samples: hundred(),
        }
    }
}

/// A knee study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KneeStudy {
    /// The gait target.
    pub gait: GaitSection,
    /// Body mass and knee moment curve.
    pub demand: DemandSection,
    /// The motor.
    pub motor: MotorSection,
    /// The cycloidal reducer.
    pub cycloid: CycloidSection,
    /// The belt.
    pub belt: BeltSection,
    /// The knee bearing.
    pub bearing: BearingSection,
    /// The motor driver and battery.
    #[serde(default)]
    pub driver: DriverSection,
    /// How the drive is followed along the gait.
    #[serde(default)]
    pub drive: DriveSection,
    /// The four-bar synthesis.
    pub fourbar: FourbarSection,
    /// Report settings.
    #[serde(default)]
    pub report: ReportSection,
    /// `limbkit knee pareto`'s objectives and settings ([`super::pareto_spec`]); unused by the
    /// study itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto: Option<KneeParetoSection>,
}

/// Parses a knee study file.
///
/// # Errors
/// [`Error::StudyFile`] for syntax, unknown keys, missing fields and units.
pub fn load(src: &StudySource) -> Result<KneeStudy, Error> {
    Ok(parse_toml(&src.text, &src.name)?)
}

impl KneeStudy {
    /// Checks the settings no other part checks: `[report]` poses and samples, `[belt]` ratio.
    ///
    /// # Errors
    /// [`Error::Invalid`] naming the key (`report.poses`, `report.samples`, `belt.ratio`).
    pub fn check(&self) -> Result<(), Error> {
        let r = &self.report;
        if !(2..=12).contains(&r.poses) {
            return Err(InvalidInput::new("report.poses", r.poses, "give 2 to 12 poses").into());
        }
        if !(10..=2000).contains(&r.samples) {
            return Err(
                InvalidInput::new("report.samples", r.samples, "give 10 to 2000 samples").into(),
            );
        }
        if !(self.belt.ratio.is_finite() && self.belt.ratio > 0.0) {
            return Err(InvalidInput::new(
                "belt.ratio",
                self.belt.ratio,
                "must be finite and > 0 (an open timing belt keeps the sense of rotation)",
            )
            .into());
        }
        if self.belt.ratios.len() > 12 {
            return Err(InvalidInput::new(
                "belt.ratios",
                format!("{} ratios", self.belt.ratios.len()),
                "give at most 12",
            )
            .into());
        }
        if let Some(r) = self
            .belt
            .ratios
            .iter()
            .find(|r| !(r.is_finite() && **r > 0.0))
        {
            return Err(InvalidInput::new("belt.ratios", r, "each must be finite and > 0").into());
        }
        self.drive.check()?;
        let e = self.driver.regen_efficiency.si();
        if !(0.0..=1.0).contains(&e) {
            return Err(
                InvalidInput::new("driver.regen_efficiency", e, "must lie in [0, 1]").into(),
            );
        }
        for (key, v) in [
            (
                "driver.bus_voltage",
                self.driver.bus_voltage.map(Voltage::si),
            ),
            (
                "driver.current_limit",
                self.driver.current_limit.map(Current::si),
            ),
            (
                "driver.battery_energy",
                self.driver.battery_energy.map(Energy::si),
            ),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(InvalidInput::new(key, v, "must be positive").into());
                }
            }
        }
        Ok(())
    }
}
