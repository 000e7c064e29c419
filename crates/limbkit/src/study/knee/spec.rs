//! The knee study file: its sections (`[gait]` and `[demand]` from [`super::gait`], `[motor]`,
//! `[cycloid]`, `[belt]`, `[bearing]`, `[fourbar]`, `[report]`), [`load`] and the checks of the
//! settings no other part checks.

use serde::{Deserialize, Serialize};

use super::gait::{DemandSection, GaitSection};
use crate::config::parse_toml;
use crate::error::InvalidInput;
use crate::mechanism::cycloid::EfficiencyModel;
use crate::mechanism::drivetrain::{Efficiency, Motor, TorqueSpeed};
use crate::mechanism::fourbar::fit::{CrankDirection, GrashofRequirement, Objective};
use crate::mechanism::fourbar::{Branch, Flexion, KneeLink};
use crate::study::StudySource;
use crate::study::cycloid::{DiscSection, MaterialSpec};
use crate::study::error::Error;
use crate::study::fourbar::spec::{BoundsSpec, PsoSpec};
use crate::units::{Angle, AngularSpeed, Ratio, Torque};

/// The embedded default: seed 000's knee with the corrected cycloid, on the knee angle and
/// moment of Horst et al. 2019 subject S01 (one adult, per kg) and a 120 kg user.
pub const DEFAULT_STUDY: &str = include_str!("../../../studies/knee.toml");

fn unit_ratio() -> Ratio {
    Ratio::from_si(1.0)
}

/// `[motor]`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSection {
    /// Name for reports.
    #[serde(default)]
    pub name: Option<String>,
    /// Peak torque (the paper's 0.94 N·m); with a no-load speed, the current limit.
    pub peak_torque: Torque,
    /// Factor the chain applies to the motor torque (default 1: the torques are shaft torques;
    /// the paper uses 0.98).
    #[serde(default = "unit_ratio")]
    pub efficiency: Ratio,
    /// No-load speed: with it the motor follows a torque–speed line.
    #[serde(default)]
    pub no_load_speed: Option<AngularSpeed>,
    /// Stall torque of the line (default: the peak torque).
    #[serde(default)]
    pub stall_torque: Option<Torque>,
    /// Continuous (thermal) torque rating.
    #[serde(default)]
    pub continuous_torque: Option<Torque>,
}

impl MotorSection {
    /// The motor.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a stall torque without a no-load speed.
    pub fn motor(&self) -> Result<Motor, Error> {
        let torque_speed = match (self.no_load_speed, self.stall_torque) {
            (None, None) => TorqueSpeed::Peak {
                torque_n_m: self.peak_torque.si(),
            },
            (None, Some(_)) => {
                return Err(InvalidInput::new(
                    "motor.stall_torque",
                    "(given)",
                    "a torque-speed line needs motor.no_load_speed too",
                )
                .into());
            }
            (Some(w0), stall) => TorqueSpeed::Line {
                stall_torque_n_m: stall.map_or(self.peak_torque.si(), Torque::si),
                no_load_speed_rad_s: w0.si(),
                current_limit_n_m: Some(self.peak_torque.si()),
            },
        };
        Ok(Motor {
            name: self.name.clone().unwrap_or_else(|| "motor".to_string()),
            torque_speed,
            continuous_torque_n_m: self.continuous_torque.map(Torque::si),
            efficiency: Efficiency::new(self.efficiency.si(), "study file [motor] efficiency"),
        })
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
    /// Optimizer settings.
    pub pso: PsoSpec,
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
    /// The four-bar synthesis.
    pub fourbar: FourbarSection,
    /// Report settings.
    #[serde(default)]
    pub report: ReportSection,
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
        if !(self.belt.ratio.is_finite() && self.belt.ratio != 0.0) {
            return Err(InvalidInput::new(
                "belt.ratio",
                self.belt.ratio,
                "must be finite and not zero",
            )
            .into());
        }
        Ok(())
    }
}
