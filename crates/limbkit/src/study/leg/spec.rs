//! The leg study file: its types (one per table, SI after parsing: every quantity is read with
//! its unit by [`crate::units`]), [`load`], the files it names ([`LegStudy::files`]) and the
//! PSO its `[optimize]` table asks for ([`OptimizeSpec::pso`]).

use serde::{Deserialize, Serialize};

use crate::actuator::{Feedforward, Mode, Regeneration};
use crate::config::parse_toml;
use crate::error::InvalidInput;
use crate::optimize::pso::Pso;
use crate::study::StudySource;
use crate::study::error::Error;
use crate::units::{
    Angle, BackEmfConstant, Charge, Current, Force, Inductance, Inertia, Length, Ratio, Resistance,
    Time, Torque, TorqueConstant, Voltage,
};

/// The embedded default: seed 001's case on `builtin:prosthesis3`.
pub const DEFAULT_STUDY: &str = include_str!("../../../studies/leg.toml");

/// `[trajectory]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// `"seed001"` (min → max → min quintics) or `"gait"` (Schwartz 2008 normative curves).
    pub kind: String,
    /// Cycle duration (s).
    pub cycle_time: Time,
    /// `seed001`: lower turning points per joint (rad; default Table 2).
    #[serde(default)]
    pub theta_min: Option<Vec<Angle>>,
    /// `seed001`: upper turning points per joint (rad; default Table 2).
    #[serde(default)]
    pub theta_max: Option<Vec<Angle>>,
    /// `gait`: the speed group of the Schwartz 2008 table (default `"Free"`).
    #[serde(default)]
    pub group: Option<String>,
}

/// `[motor]`: a preset and optional overrides (SI after parsing).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// A preset, `ege_kucuk_2023` (Table 5, La = 0.121 mH, `Ke = Kt`),
    /// `ege_kucuk_2023_printed` (Table 5 as printed) or `ege_kucuk_2023_printed_kb` (La in mH,
    /// printed `Kb`), or the name of a catalog motor (`maxon_ec45flat_70w_24v`, …).
    pub preset: String,
    /// Rotor inertia (kg·m²).
    #[serde(default)]
    pub rotor_inertia: Option<Inertia>,
    /// Armature resistance (Ω).
    #[serde(default)]
    pub resistance: Option<Resistance>,
    /// Armature inductance (H).
    #[serde(default)]
    pub inductance: Option<Inductance>,
    /// Torque constant (N·m/A).
    #[serde(default)]
    pub torque_constant: Option<TorqueConstant>,
    /// Back-EMF constant (V·s/rad).
    #[serde(default)]
    pub back_emf_constant: Option<BackEmfConstant>,
    /// Supply voltage (V).
    #[serde(default)]
    pub supply_voltage: Option<Voltage>,
    /// Continuous torque at the motor shaft (N·m).
    #[serde(default)]
    pub continuous_torque: Option<Torque>,
    /// Peak torque at the motor shaft (N·m).
    #[serde(default)]
    pub peak_torque: Option<Torque>,
    /// No-load current (A): the drive space's Coulomb friction `Kt I0` at the motor shaft.
    #[serde(default)]
    pub no_load_current: Option<Current>,
}

/// `[gearbox]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearboxSpec {
    /// Motor speed / joint speed.
    pub ratio: f64,
    /// Efficiency (default 100 %).
    #[serde(default = "one")]
    pub efficiency: Ratio,
}

fn one() -> Ratio {
    Ratio::from_si(1.0)
}

/// PID gains of one joint (SI numbers: V/rad, V/(rad·s), V·s/rad).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainSpec {
    /// Kp (V/rad).
    pub kp: f64,
    /// Ki (V/(rad·s)).
    pub ki: f64,
    /// Kd (V·s/rad).
    pub kd: f64,
}

/// `[controller]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// Kp for every joint (V/rad).
    pub kp: f64,
    /// Ki for every joint (V/(rad·s)).
    pub ki: f64,
    /// Kd for every joint (V·s/rad).
    pub kd: f64,
    /// Voltage feed-forward (default none).
    #[serde(default)]
    pub feedforward: Feedforward,
    /// Derivative filter time constant (s).
    #[serde(default)]
    pub derivative_filter: Option<Time>,
    /// Coupled mode without per-joint gains: factor on the inertia-ratio scaling (default 0.5).
    #[serde(default = "half")]
    pub coupled_gain_factor: f64,
    /// Per-joint gains (both modes), one per joint.
    #[serde(default)]
    pub joint: Option<Vec<GainSpec>>,
    /// Per-joint gains of the coupled mode only, one per joint (what `leg tune --mode coupled`
    /// writes); they take precedence over `joint` and the scaling in that mode.
    #[serde(default)]
    pub coupled_joint: Option<Vec<GainSpec>>,
}

fn half() -> f64 {
    0.5
}

/// `[simulation]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// `load-disturbance` or `coupled`.
    #[serde(default = "default_mode")]
    pub mode: Mode,
    /// Controller period (s).
    #[serde(default = "default_ts")]
    pub sample_time: Time,
    /// RK4 substeps per period.
    #[serde(default = "default_substeps")]
    pub substeps: usize,
    /// Regeneration credited or clipped.
    #[serde(default)]
    pub regeneration: Regeneration,
    /// Tracking tolerance (rad).
    #[serde(default = "default_tol")]
    pub tracking_tolerance: Angle,
    /// Divergence limit (rad).
    #[serde(default = "default_div")]
    pub divergence_limit: Angle,
}

fn default_mode() -> Mode {
    Mode::LoadDisturbance
}
fn default_ts() -> Time {
    Time::from_si(1e-3)
}
fn default_substeps() -> usize {
    10
}
fn default_tol() -> Angle {
    Angle::from_si(5e-3)
}
fn default_div() -> Angle {
    Angle::from_si(1.0)
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            mode: default_mode(),
            sample_time: default_ts(),
            substeps: default_substeps(),
            regeneration: Regeneration::Credited,
            tracking_tolerance: default_tol(),
            divergence_limit: default_div(),
        }
    }
}

/// `[design]`: the design `leg simulate` runs.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// Infill of link 1 and of links 2–3 (%).
    pub infill: [f64; 2],
    /// Print pattern (a column of the mass table).
    pub pattern: String,
}

/// `[materials]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialsSpec {
    /// `builtin:ege_kucuk_2023_table3` or a CSV path.
    #[serde(default = "builtin_masses")]
    pub masses: String,
    /// `builtin:ege_kucuk_2023_table4` or a CSV path.
    #[serde(default = "builtin_stiffness")]
    pub stiffness: String,
}

fn builtin_masses() -> String {
    "builtin:ege_kucuk_2023_table3".into()
}
fn builtin_stiffness() -> String {
    "builtin:ege_kucuk_2023_table4".into()
}

impl Default for MaterialsSpec {
    fn default() -> Self {
        Self {
            masses: builtin_masses(),
            stiffness: builtin_stiffness(),
        }
    }
}

/// How the optimiser evaluates a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Evaluation {
    /// [`crate::actuator::LoadDisturbanceModel::evaluate`]: superposition, stepped where not certified.
    #[default]
    Superposition,
    /// [`crate::actuator::LoadDisturbanceModel::simulate`] for every design.
    Stepped,
}

/// `[optimize]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeSpec {
    /// Patterns to choose from (one: the pattern is fixed).
    pub patterns: Vec<String>,
    /// Joint torque limits (N·m), one per joint.
    pub torque_limit: Vec<Torque>,
    /// Largest end-point deflection along any base axis (m).
    pub deflection_limit: Length,
    /// End-point force in the chain's base frame (N).
    pub force: [Force; 3],
    /// PSO preset: `ege_kucuk_2023` or `clerc_kennedy`.
    pub pso: String,
    /// Independent PSO repeats.
    pub repeats: usize,
    /// Master seed of the repeats.
    pub seed: u64,
    /// Answer repeated designs from a memo.
    #[serde(default)]
    pub memo: bool,
    /// How a design is evaluated.
    #[serde(default)]
    pub evaluation: Evaluation,
    /// Override the preset's swarm size.
    #[serde(default)]
    pub particles: Option<usize>,
    /// Override the preset's generations.
    #[serde(default)]
    pub generations: Option<usize>,
    /// The design space `leg optimize` searches (default [`DesignSpace::Drive`]).
    #[serde(default)]
    pub space: DesignSpace,
    /// Drive space: the gear ratios offered to every joint (motor speed / joint speed, each
    /// > 1; default [`DEFAULT_RATIOS`]).
    #[serde(default = "default_ratios")]
    pub ratios: Vec<f64>,
    /// Drive space: the motors offered to every joint, preset or catalog names
    /// (`limbkit motor list`; default [`DEFAULT_MOTORS`]). The one named like `[motor].preset`
    /// carries the `[motor]` overrides.
    #[serde(default = "default_motors")]
    pub motors: Vec<String>,
    /// Drive space: the swarm size (default: the preset's or `particles`).
    #[serde(default)]
    pub drive_particles: Option<usize>,
    /// Drive space: the generations (default: the preset's or `generations`).
    #[serde(default)]
    pub drive_generations: Option<usize>,
}

/// The design space of `leg optimize`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignSpace {
    /// The two infill levels, a gear ratio per joint and a motor per joint.
    #[default]
    Drive,
    /// Seed 001's problem: the two infill levels only (the study's one motor and ratio).
    Paper,
}

impl DesignSpace {
    /// The names, as the study file and `--space` spell them.
    pub const NAMES: [&'static str; 2] = ["drive", "paper"];

    /// The space's name.
    pub fn as_str(&self) -> &'static str {
        match self {
            DesignSpace::Drive => Self::NAMES[0],
            DesignSpace::Paper => Self::NAMES[1],
        }
    }
}

impl std::str::FromStr for DesignSpace {
    type Err = InvalidInput;

    /// `drive` or `paper`.
    ///
    /// # Errors
    /// [`InvalidInput`] for the field `space`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "drive" => Ok(DesignSpace::Drive),
            "paper" => Ok(DesignSpace::Paper),
            _ => Err(InvalidInput::new("space", s, "expected drive or paper")),
        }
    }
}

/// The gear ratios of the drive space unless `[optimize] ratios` is given (motor speed /
/// joint speed).
pub const DEFAULT_RATIOS: [f64; 8] = [5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0];

/// The motors of the drive space unless `[optimize] motors` is given.
pub const DEFAULT_MOTORS: [&str; 4] = [
    "ege_kucuk_2023",
    "maxon_ec45flat_50w_24v",
    "maxon_ec45flat_70w_24v",
    "maxon_ec4pole30_305013",
];

fn default_ratios() -> Vec<f64> {
    DEFAULT_RATIOS.to_vec()
}

fn default_motors() -> Vec<String> {
    DEFAULT_MOTORS.iter().map(|s| s.to_string()).collect()
}

/// `[battery]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegBatterySpec {
    /// Capacity (C).
    pub capacity: Charge,
    /// Nominal voltage (V).
    pub nominal_voltage: Voltage,
    /// Usable share (1).
    #[serde(default = "one")]
    pub usable_fraction: Ratio,
    /// Steps per gait cycle.
    pub steps_per_cycle: f64,
    /// The battery's one-way (discharge and charge) efficiency (default 95 %); used by the
    /// design's battery life with and without regeneration, not by the Table 7 arithmetic.
    #[serde(default = "battery_efficiency")]
    pub efficiency: Ratio,
}

fn battery_efficiency() -> Ratio {
    Ratio::from_si(0.95)
}

/// A leg study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegStudy {
    /// Chain model: `builtin:NAME` or a `.toml` / `.urdf` path.
    pub model: String,
    /// The gait-cycle trajectory.
    pub trajectory: TrajectorySpec,
    /// The motor (all joints).
    pub motor: MotorSpec,
    /// The gearbox (all joints).
    pub gearbox: GearboxSpec,
    /// The controller.
    pub controller: ControllerSpec,
    /// Simulation settings.
    #[serde(default)]
    pub simulation: SimulationSpec,
    /// The design to simulate.
    pub design: DesignSpec,
    /// The infill tables.
    #[serde(default)]
    pub materials: MaterialsSpec,
    /// The optimisation.
    pub optimize: OptimizeSpec,
    /// The battery.
    pub battery: LegBatterySpec,
    /// `leg pareto`: objectives, NSGA-II settings, the infill levels searched.
    #[serde(default)]
    pub pareto: ParetoSpec,
}

/// `[pareto]`: what `limbkit leg pareto` searches and minimises (checked by
/// [`ParetoSpec::check`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParetoSpec {
    /// 2 or 3 of `"energy"`, `"deflection"`, `"mass"` (default all three).
    #[serde(default = "default_pareto_objectives")]
    pub objectives: Vec<String>,
    /// NSGA-II population (even, 4 or more; default 100). The front holds at most this many
    /// designs.
    #[serde(default = "default_pareto_population")]
    pub population: usize,
    /// Generations after the initial population (default 60).
    #[serde(default = "default_pareto_generations")]
    pub generations: usize,
    /// The run's seed (default 1).
    #[serde(default = "default_pareto_seed")]
    pub seed: u64,
    /// The link-1 infill levels searched (%), each in both infill tables (default: every
    /// level of both tables).
    #[serde(default)]
    pub link1_infill: Option<Vec<f64>>,
    /// The links-2-3 infill levels searched (%), as `link1_infill`.
    #[serde(default)]
    pub links23_infill: Option<Vec<f64>>,
}

fn default_pareto_objectives() -> Vec<String> {
    ["energy", "deflection", "mass"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}
fn default_pareto_population() -> usize {
    100
}
fn default_pareto_generations() -> usize {
    60
}
fn default_pareto_seed() -> u64 {
    1
}

impl Default for ParetoSpec {
    fn default() -> Self {
        Self {
            objectives: default_pareto_objectives(),
            population: default_pareto_population(),
            generations: default_pareto_generations(),
            seed: default_pareto_seed(),
            link1_infill: None,
            links23_infill: None,
        }
    }
}

/// Parses a leg study file (no file access; see [`LegStudy::files`]).
///
/// # Errors
/// [`Error::StudyFile`] for syntax, unknown keys (an unknown motor field among them), missing
/// fields and units.
pub fn load(src: &StudySource) -> Result<LegStudy, Error> {
    Ok(parse_toml(&src.text, &src.name)?)
}

impl LegStudy {
    /// The files the study names (model, tables), as written; the caller reads them (relative
    /// to the study file) and passes their text to [`LegStudy::prepare`].
    pub fn files(&self) -> Vec<String> {
        [
            &self.model,
            &self.materials.masses,
            &self.materials.stiffness,
        ]
        .into_iter()
        .filter(|p| !p.starts_with("builtin:"))
        .cloned()
        .collect()
    }
}

impl OptimizeSpec {
    /// The PSO of `[optimize]`: the preset (`ege_kucuk_2023`, seed 001 Section 7's, or
    /// `clerc_kennedy`) with the swarm size, generations and memo the table gives.
    ///
    /// # Errors
    /// [`Error::Invalid`] for an unknown preset (field `optimize.pso`), [`Error::Optimize`] for
    /// an invalid swarm size or generation count.
    pub fn pso(&self) -> Result<Pso, Error> {
        let base = match self.pso.as_str() {
            "ege_kucuk_2023" => Pso::ege_kucuk_2023(),
            "clerc_kennedy" => Pso::clerc_kennedy(),
            other => {
                return Err(InvalidInput::new(
                    "optimize.pso",
                    other,
                    "expected \"ege_kucuk_2023\" or \"clerc_kennedy\"",
                )
                .into());
            }
        };
        let mut b = base.to_builder().memo(self.memo);
        if let Some(p) = self.particles {
            b = b.particles(p);
        }
        if let Some(g) = self.generations {
            b = b.generations(g);
        }
        Ok(b.build()?)
    }

    /// The PSO of the drive space: [`OptimizeSpec::pso`] with `drive_particles` and
    /// `drive_generations` where given.
    ///
    /// # Errors
    /// As [`OptimizeSpec::pso`].
    pub fn drive_pso(&self) -> Result<Pso, Error> {
        let mut b = self.pso()?.to_builder();
        if let Some(p) = self.drive_particles {
            b = b.particles(p);
        }
        if let Some(g) = self.drive_generations {
            b = b.generations(g);
        }
        Ok(b.build()?)
    }
}
