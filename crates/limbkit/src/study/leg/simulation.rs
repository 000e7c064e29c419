//! What `leg simulate` returns: one design's simulation over a gait cycle ([`LegSimulation`]),
//! with every actuator's energy by seed001.eq25 and seed001.eq26 split into its resistive,
//! inductive and EMF parts, the cycle total (seed001.eq27) and the battery life at its average
//! power (seed001.table7).

use serde::Serialize;

use crate::actuator::{
    ActuatorResult, BatteryLife, EnergyAudit, Mode, PidGains, SimOutcome, SimStatus,
};

/// The relative residual below which `leg simulate` calls an energy balance closed (1): the
/// RK4 quadrature of the audit is O(h⁴), ~1e-9 on the default grid.
pub const BALANCE_TOLERANCE: f64 = 1e-6;

/// One actuator's figures as `leg simulate` prints them (joint numbered from 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ActuatorOut {
    /// Joint (1-based).
    pub joint: usize,
    /// Energy drawn over the cycle (J).
    pub energy_j: f64,
    /// Resistive part (J).
    pub energy_resistive_j: f64,
    /// Inductive part (J).
    pub energy_inductive_j: f64,
    /// EMF part (J).
    pub energy_emf_j: f64,
    /// Average power (W).
    pub avg_power_w: f64,
    /// Peak power (W).
    pub peak_power_w: f64,
    /// Largest |current| (A).
    pub max_current_a: f64,
    /// Largest |voltage| (V).
    pub max_voltage_v: f64,
    /// Largest actuator torque at the joint (N·m).
    pub max_torque_nm: f64,
    /// Largest tracking error (rad).
    pub max_tracking_error_rad: f64,
    /// Every term of the energy balance integrated on its own (J; limbkit.energy.audit).
    pub energy_audit: EnergyAudit,
    /// The largest of the electrical, conversion and mechanical residuals relative to the
    /// largest term (1).
    pub energy_balance_residual: f64,
}

impl From<&ActuatorResult> for ActuatorOut {
    fn from(a: &ActuatorResult) -> Self {
        Self {
            joint: a.joint + 1,
            energy_j: a.energy.energy_j,
            energy_resistive_j: a.energy.resistive_j,
            energy_inductive_j: a.energy.inductive_j,
            energy_emf_j: a.energy.emf_j,
            avg_power_w: a.avg_power_w,
            peak_power_w: a.peak_power_w,
            max_current_a: a.max_current_a,
            max_voltage_v: a.max_voltage_v,
            max_torque_nm: a.max_torque_nm,
            max_tracking_error_rad: a.max_tracking_error_rad,
            energy_audit: a.audit,
            energy_balance_residual: a.audit.relative_residual(),
        }
    }
}

/// The design of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignOut {
    /// `[A, B]` (%).
    pub infill_pct: [f64; 2],
    /// Link masses `m1, m2, m3` (kg).
    pub masses_kg: [f64; 3],
}

/// Battery life at the cycle's average power.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BatteryOut {
    /// Runtime per charge (h).
    pub hours: f64,
    /// Steps per charge.
    pub steps: f64,
}

/// Battery life of the simulated design with the battery's own efficiency, with and without
/// regeneration (limbkit.battery.regeneration).
///
/// Per gait cycle each actuator draws `E⁺ = ∫ max(v i, 0) dt` from the bus and returns
/// `E⁻ = ∫ max(−v i, 0) dt`. The battery delivers `E⁺/η` for it, and takes back `η E⁻` when
/// the drive regenerates, so it gives `E⁺/η − η E⁻` per cycle with regeneration and `E⁺/η`
/// without (the braking energy burnt in the drive), `η` the battery's one-way efficiency. The
/// actuators are counted one by one: energy one joint returns while another draws at the same
/// instant is not netted on the bus, so the figures with regeneration are conservative.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatteryDesign {
    /// The battery's one-way (discharge and charge) efficiency (1).
    pub efficiency: f64,
    /// Energy the actuators draw from the bus per cycle, `Σ E⁺` (J).
    pub drawn_per_cycle_j: f64,
    /// Energy the actuators return to the bus per cycle, `Σ E⁻` (J).
    pub regenerated_per_cycle_j: f64,
    /// Life with regeneration (`E⁺/η − η E⁻` per cycle); null if that is not positive.
    pub with_regeneration: Option<BatteryLife>,
    /// Life without regeneration (`E⁺/η` per cycle).
    pub without_regeneration: Option<BatteryLife>,
}

/// The result of `leg simulate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegSimulation {
    /// The design.
    pub design: DesignOut,
    /// The mode.
    pub mode: Mode,
    /// `ok`, `poor_tracking` or `diverged`.
    pub status: SimStatus,
    /// Per actuator.
    pub actuators: Vec<ActuatorOut>,
    /// Σ energy (J); null if diverged.
    pub total_energy_j: Option<f64>,
    /// Total average power (W); null if diverged.
    pub total_avg_power_w: Option<f64>,
    /// Battery life at the average power as seed 001 Table 7 computes it (signed energy, no
    /// battery loss); null if diverged or the power is not positive.
    pub battery: Option<BatteryOut>,
    /// Battery life with the battery's efficiency, with and without regeneration; null if
    /// diverged.
    pub battery_design: Option<BatteryDesign>,
    /// Every actuator's energy balance closes within [`BALANCE_TOLERANCE`] (with a motor whose
    /// `Ke ≠ Kt`, such as Table 5 as printed, the conversion balance cannot).
    pub energy_balance_closes: bool,
    /// Coupled mode: the links' kinetic plus potential energy change (J), which the actuators'
    /// load work must equal; null in the load-disturbance mode.
    pub link_energy_change_j: Option<f64>,
    /// The full outcome (traces, divergence, shaft work), for reports.
    #[serde(skip)]
    pub outcome: SimOutcome,
    /// The design's pattern.
    #[serde(skip)]
    pub pattern: String,
    /// The gains used per joint.
    #[serde(skip)]
    pub gains: Vec<PidGains>,
}
