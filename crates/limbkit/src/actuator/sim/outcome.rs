//! What a simulation produces: how it ended ([`SimStatus`], [`Divergence`]), each actuator's
//! figures over the simulated span ([`ActuatorResult`]: energies by seed001.eq25 and
//! seed001.eq26, powers, currents, torques, tracking errors), the time series for plots
//! ([`Trace`], seed001.fig8 to seed001.fig11) and the cycle totals ([`SimOutcome`],
//! seed001.eq27).

use serde::Serialize;

use super::audit::EnergyAudit;
use super::settings::{Grid, Mode, SimSettings};
use crate::actuator::power::EnergyParts;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SimStatus {
    /// The cycle completed with every tracking error within the tolerance.
    Ok,
    /// The cycle completed, but some joint's largest tracking error exceeds the tolerance.
    PoorTracking,
    /// The run stopped early (see [`Divergence`]).
    Diverged,
}

impl SimStatus {
    /// The snake_case word used in JSON and tables.
    pub fn as_str(&self) -> &'static str {
        match self {
            SimStatus::Ok => "ok",
            SimStatus::PoorTracking => "poor_tracking",
            SimStatus::Diverged => "diverged",
        }
    }
}

/// Where and why a run diverged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Divergence {
    /// 0-based joint.
    pub joint: usize,
    /// Time the run stopped (s); the cycle start for a loop unstable from the outset.
    pub t_s: f64,
    /// What happened.
    pub reason: String,
}

impl Divergence {
    /// Keeps in `found` the earlier of it and joint `joint`'s divergence at `t_s` (s): the
    /// run reports the first joint to go unstable.
    pub(crate) fn keep_earliest(
        found: &mut Option<Divergence>,
        joint: usize,
        t_s: f64,
        reason: String,
    ) {
        if found.as_ref().is_none_or(|d| t_s < d.t_s) {
            *found = Some(Divergence { joint, t_s, reason });
        }
    }
}

/// One actuator's figures over the simulated span.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct ActuatorResult {
    /// 0-based joint.
    pub joint: usize,
    /// Energies (J).
    #[serde(flatten)]
    pub energy: EnergyParts,
    /// `energy_j / duration` (W).
    pub avg_power_w: f64,
    /// Largest `v i` on the substep grid (W).
    pub peak_power_w: f64,
    /// Largest `|i|` on the substep grid (A).
    pub max_current_a: f64,
    /// Largest `|v|` applied (V).
    pub max_voltage_v: f64,
    /// Largest actuator torque at the joint, `gb η Km |i|` (N·m).
    pub max_torque_nm: f64,
    /// Largest `|θ_d − θ|` at the control instants (rad).
    pub max_tracking_error_rad: f64,
    /// Control periods whose PID output hit the voltage limit.
    pub saturated_steps: usize,
    /// Integral of time-weighted absolute error, `ITAE = Σ_k (t_k − t_0) |e_k| Ts` over the
    /// control instants (rad·s²; limbkit.tune.objective).
    pub itae_rad_s2: f64,
    /// Every term of the energy balance integrated on its own ([`EnergyAudit`],
    /// limbkit.energy.audit).
    pub audit: EnergyAudit,
}

/// Time series at the control instants (for plots): `[joint][k]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Trace {
    /// Times `t_k` (s).
    pub t_s: Vec<f64>,
    /// Desired joint angle (rad).
    pub desired_rad: Vec<Vec<f64>>,
    /// Actual joint angle (rad).
    pub actual_rad: Vec<Vec<f64>>,
    /// Tracking error `θ_d − θ` (rad).
    pub error_rad: Vec<Vec<f64>>,
    /// Applied voltage over `[t_k, t_{k+1})` (V).
    pub voltage_v: Vec<Vec<f64>>,
    /// Armature current (A).
    pub current_a: Vec<Vec<f64>>,
    /// Electrical power `v_k i(t_k)` (W).
    pub power_w: Vec<Vec<f64>>,
    /// Actuator torque at the joint `gb η Km i` (N·m).
    pub torque_nm: Vec<Vec<f64>>,
    /// Joint load of the rigid-body model (load-disturbance: along the desired trajectory;
    /// coupled: `M q̈ + C q̇ + G` of the actual motion) (N·m).
    pub load_nm: Vec<Vec<f64>>,
}

impl Trace {
    /// Empty columns for `n` joints with room for `cap` instants.
    pub(crate) fn new(n: usize, cap: usize) -> Self {
        let v = || vec![Vec::with_capacity(cap); n];
        Self {
            t_s: Vec::with_capacity(cap),
            desired_rad: v(),
            actual_rad: v(),
            error_rad: v(),
            voltage_v: v(),
            current_a: v(),
            power_w: v(),
            torque_nm: v(),
            load_nm: v(),
        }
    }
}

/// The result of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimOutcome {
    /// The mode.
    pub mode: Mode,
    /// How it ended.
    pub status: SimStatus,
    /// Set when the status is [`SimStatus::Diverged`].
    pub divergence: Option<Divergence>,
    /// Cycle duration (s).
    pub duration_s: f64,
    /// Time simulated (s): the cycle, or up to the divergence.
    pub simulated_s: f64,
    /// Control periods of the cycle.
    pub steps: usize,
    /// RK4 substeps per period.
    pub substeps: usize,
    /// Per actuator.
    pub actuators: Vec<ActuatorResult>,
    /// Σ energy over actuators (J); `None` if diverged.
    pub total_energy_j: Option<f64>,
    /// Total average power (W); `None` if diverged.
    pub total_avg_power_w: Option<f64>,
    /// Coupled mode: change of the links' kinetic plus potential energy over the simulated
    /// span, from the chain's state at both ends (J); the sum of the actuators' load work
    /// must equal it. `None` in the load-disturbance mode (the links follow the desired
    /// trajectory there, not the motors).
    pub link_energy_change_j: Option<f64>,
    /// Time series, if asked for.
    #[serde(skip)]
    pub trace: Option<Trace>,
}

impl SimOutcome {
    /// The outcome of a run: the status from the divergence and the tracking tolerance, the
    /// cycle totals (seed001.eq27) unless diverged.
    pub(crate) fn assemble(
        mode: Mode,
        grid: &Grid,
        settings: &SimSettings,
        actuators: Vec<ActuatorResult>,
        divergence: Option<Divergence>,
        simulated_s: f64,
        trace: Option<Trace>,
    ) -> Self {
        let duration = grid.duration();
        let status = if divergence.is_some() {
            SimStatus::Diverged
        } else if actuators
            .iter()
            .any(|a| a.max_tracking_error_rad > settings.tracking_tolerance_rad)
        {
            SimStatus::PoorTracking
        } else {
            SimStatus::Ok
        };
        let total = (divergence.is_none())
            .then(|| actuators.iter().map(|a| a.energy.energy_j).sum::<f64>());
        Self {
            mode,
            status,
            divergence,
            duration_s: duration,
            simulated_s,
            steps: grid.steps,
            substeps: grid.substeps,
            actuators,
            total_energy_j: total,
            total_avg_power_w: total.map(|e| e / duration),
            link_energy_change_j: None,
            trace,
        }
    }
}

/// Why a joint's run stopped at tracking error `e` (rad): beyond the divergence limit, or
/// non-finite.
pub(crate) fn diverged_reason(e: f64, settings: &SimSettings) -> String {
    if e.is_finite() {
        format!(
            "tracking error {:.4} rad beyond the divergence limit {} rad",
            e.abs(),
            settings.divergence_limit_rad
        )
    } else {
        "the joint angle became non-finite".to_string()
    }
}
