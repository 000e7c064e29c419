//! What the knee study returns: the gait input, the cycloid, the chain, the synthesis in brief,
//! the designed knee and the paper's design (Tables 4–5, seed000.table4, seed000.table5) over
//! the gait cycle, each with its verdict.

use serde::Serialize;

use super::drive::{DriveReport, WalkVerdict};
use crate::mechanism::drivetrain::{CycleCheck, Drivetrain, StageTorque};
use crate::mechanism::fourbar::fit::{KneeTarget, SynthesisSpec};
use crate::study::cycloid::{self as cyc, CycloidOutcome};
use crate::study::fourbar::synthesize::{DesignRecord, SynthesisOutcome};

/// The gait input as evaluated.
#[derive(Debug, Clone, Serialize)]
pub struct GaitRecord {
    /// What was read.
    pub input: String,
    /// The knee curve's source.
    pub target_source: String,
    /// Cycle time used (s).
    pub cycle_time_s: f64,
    /// Whether the cycle time is the default (the input had none).
    pub cycle_time_assumed: bool,
    /// Knee range of the target (deg).
    pub knee_min_deg: f64,
    /// Knee range of the target (deg).
    pub knee_max_deg: f64,
    /// Knee moment curve's source.
    pub moment_source: String,
    /// Largest |knee moment| of the curve (N·m/kg).
    pub peak_moment_n_m_per_kg: f64,
    /// Body mass (kg).
    pub body_mass_kg: f64,
    /// Largest |demand| over the cycle (N·m).
    pub peak_demand_n_m: f64,
    /// Largest |demand| in the stance window of the synthesis (N·m).
    pub stance_demand_n_m: f64,
}

/// The chain as evaluated.
#[derive(Debug, Clone, Serialize)]
pub struct ChainRecord {
    /// The drivetrain (motor, stages, efficiencies with their sources).
    pub drivetrain: Drivetrain,
    /// Torque after each element at the motor's peak torque, up to the crank (N·m).
    pub to_crank: Vec<StageTorque>,
    /// Torque at the crank (N·m, magnitude).
    pub crank_torque_n_m: f64,
    /// Product of the fixed ratios (1, signed).
    pub fixed_ratio: f64,
    /// Driving efficiency of the whole chain (1).
    pub driving_efficiency: f64,
    /// Crank speed of a crank turning once per stride at constant speed (rad/s, signed): the
    /// `knee_curve_rms` objective's schedule, kept for reference.
    pub crank_speed_rad_s: f64,
    /// Motor speed at that constant crank speed (rad/s, signed).
    pub motor_speed_rad_s: f64,
}

/// A design (linkage + chain) evaluated over the gait cycle.
#[derive(Debug, Clone, Serialize)]
pub struct DesignCheck {
    /// The synthesis record (dimensions, phase, fit, constraints).
    pub design: DesignRecord,
    /// Knee state along the cycle samples: (phase %, knee angle deg or null).
    pub knee_deg: Vec<Option<f64>>,
    /// Knee torque capability and knee angle over a crank turn.
    pub rom: Vec<RomPoint>,
    /// Demand against the chain's capability at the gait samples, the crank following the
    /// schedule by inversion (the constant-speed schedule when the inversion failed).
    pub check: CycleCheck,
    /// The verdict on the whole design: disc, linkage, range of motion, and the drive's torque,
    /// current, voltage, speed and heat; "can walk" only when every check ran and passed.
    pub verdict: WalkVerdict,
}

/// One point of the knee's capability over a crank turn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RomPoint {
    /// Crank angle (deg).
    pub crank_deg: f64,
    /// Knee angle (deg, flexion +).
    pub knee_deg: f64,
    /// Largest knee torque at rest (N·m); `None`: unbounded (output toggle).
    pub peak_knee_torque_n_m: Option<f64>,
    /// Knee speed at the motor's no-load speed (rad/s), if it has one.
    pub no_load_knee_speed_rad_s: Option<f64>,
    /// Transmission angle (deg).
    pub mu_deg: f64,
}

/// What the paper's design (Tables 4 and 5, the paper's chain) does under the study.
#[derive(Debug, Clone, Serialize)]
pub struct PaperDesign {
    /// Table 4's disc: validation summary (K1, ρ_min, findings).
    pub cycloid: cyc::ValidationSummary,
    /// Table 5 over the cycle with its best crank phase, the paper's chain.
    pub check: DesignCheck,
    /// Table 5's drive along the gait with the paper's own motor and chain.
    pub drive: DriveReport,
    /// Eq 19's stance pose θ2 = 0, θ3 = −π/2 closes the loop.
    pub stance_pose_reachable: bool,
    /// θ2 at the reachable θ3 = −π/2 (deg).
    pub stance_theta2_deg: Option<f64>,
    /// Transmission angle range over the crank turn (deg).
    pub mu_range_deg: (f64, f64),
    /// Share of the gait cycle with min(μ, 180° − μ) below the limit (%).
    pub low_transmission_pct: f64,
    /// Knee torques of the paper's chain (Eq 19, without η_motor, virtual work).
    pub eq19_knee_torque_n_m: f64,
    /// The same by virtual work at the reachable stance pose (N·m).
    pub virtual_work_knee_torque_n_m: f64,
    /// What fails, in words.
    pub failures: Vec<String>,
}

/// The knee study's result.
#[derive(Debug, Clone, Serialize)]
pub struct KneeOutcome {
    /// The gait input.
    pub gait: GaitRecord,
    /// The cycloid.
    pub cycloid: CycloidOutcome,
    /// The chain.
    pub chain: ChainRecord,
    /// The synthesis summary (runs, best, Table 5 under the same objective).
    pub synthesis: SynthesisSummary,
    /// The designed knee over the cycle.
    pub design: DesignCheck,
    /// The designed knee's drive along the gait (schedule, motor, envelope, heat, energy,
    /// verdict).
    pub drive: DriveReport,
    /// With `[belt] ratios`: every ratio tried and how its design fared (empty otherwise).
    pub belt_options: Vec<BeltOption>,
    /// The paper's design.
    pub paper: PaperDesign,
    /// The four-bar synthesis study's full outcome (for its files under `fourbar/`).
    #[serde(skip)]
    pub(super) synthesis_outcome: SynthesisOutcome,
    /// The knee target the synthesis fitted.
    #[serde(skip)]
    pub(super) target: KneeTarget,
    /// The target's knee speed at the cycle samples (rad/s), if the target has one.
    #[serde(skip)]
    pub(super) target_speed: Option<Vec<f64>>,
    /// Linkage poses drawn.
    #[serde(skip)]
    pub(super) poses: usize,
    /// The synthesis conventions.
    #[serde(skip)]
    pub(super) spec: SynthesisSpec,
}

impl KneeOutcome {
    /// The synthesis conventions (branch, knee map, schedule) the designs were evaluated with.
    pub fn synthesis_outcome_spec(&self) -> &SynthesisSpec {
        &self.spec
    }
}

/// The synthesis in brief.
#[derive(Debug, Clone, Serialize)]
pub struct SynthesisSummary {
    /// Runs.
    pub runs: usize,
    /// Feasible runs.
    pub feasible_runs: usize,
    /// Evaluations per run.
    pub evaluations_per_run: u64,
    /// Unit of the objective values (`deg` for the angle objectives, `J` for `energy`).
    pub objective_unit: &'static str,
    /// Best final objective over the runs (`objective_unit`; `null`: no run's best design has
    /// one).
    pub best_objective: Option<f64>,
    /// Median (`objective_unit`).
    pub median_objective: Option<f64>,
    /// Worst (`objective_unit`).
    pub worst_objective: Option<f64>,
    /// Required |τ_knee/τ1| in stance.
    pub required_torque_ratio: f64,
    /// Conventions as text.
    pub conventions: String,
}

/// One belt ratio of a `[belt] ratios` sweep: the design synthesised and checked with it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeltOption {
    /// Belt ratio ω_in/ω_out.
    pub ratio: f64,
    /// Motor turns per crank turn with it (signed).
    pub motor_to_crank_ratio: f64,
    /// The design can walk (every check ran and passed).
    pub can_walk: bool,
    /// Failed checks.
    pub failed: usize,
    /// Checks that could not run.
    pub not_checked: usize,
    /// Battery energy per stride, regeneration returned (J; `null` without an electrical model).
    pub battery_j_per_stride: Option<f64>,
    /// Largest range-of-motion coverage error (deg).
    pub rom_error_deg: Option<f64>,
    /// The verdict in words.
    pub summary: String,
    /// This ratio's design is the outcome.
    pub chosen: bool,
}

impl BeltOption {
    pub(super) fn of(ratio: f64, o: &KneeOutcome) -> Self {
        let v = &o.drive.verdict;
        BeltOption {
            ratio,
            motor_to_crank_ratio: o.drive.motor_to_crank_ratio,
            can_walk: v.can_walk,
            failed: v.failed.len(),
            not_checked: v.not_checked.len(),
            battery_j_per_stride: o.drive.energy.as_ref().map(|e| e.battery_with_regen_j),
            rom_error_deg: o.drive.schedule.as_ref().map(|s| s.rom_error_deg),
            summary: v.summary.clone(),
            chosen: false,
        }
    }

    /// The order of preference: can walk first, then fewer failed and unrun checks, then less
    /// battery energy per stride.
    pub(super) fn cmp_preference(&self, other: &Self) -> std::cmp::Ordering {
        let key = |o: &Self| (!o.can_walk, o.failed, o.not_checked);
        let e = |o: &Self| o.battery_j_per_stride.unwrap_or(f64::INFINITY);
        key(self)
            .cmp(&key(other))
            .then(e(self).total_cmp(&e(other)))
    }
}
