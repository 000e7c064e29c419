//! Closed-loop simulation of DC-motor joint drives under discrete PID control over one gait
//! cycle, in two modes, with the electrical energy of every actuator (seed 001, Sections 5–7,
//! Figs 5–7, Eqs 25–27).
//!
//! ## Modes
//! **Load disturbance** ([`Mode::LoadDisturbance`], the paper's Simulink scheme, Fig. 5): the
//! joint torques of the rigid-body model along the *desired* trajectory,
//! `τ_load(t) = RNEA(θ_d, θ̇_d, θ̈_d)` (links only, masses as designed), act on each motor as a
//! known disturbance. Each joint `j` is then an independent linear motor
//!
//! ```text
//! La di/dt   = v − Ra i − Kb ω_m
//! Jm dω_m/dt = Km i − τ_load,j(t) / (gb η)
//! dθ_m/dt    = ω_m,          θ_j = θ_m / gb
//! ```
//!
//! started at rest on the trajectory: `θ_m(0) = gb θ_d(0)`, `ω_m(0) = 0`, `i(0) = 0`.
//!
//! **Coupled** ([`Mode::Coupled`], physically complete): the motors drive the links, which move
//! as the rigid-body model says, and the link inertia, Coriolis and gravity torques follow the
//! *actual* motion:
//!
//! ```text
//! La di_j/dt = v_j − Ra i_j − Kb gb q̇_j
//! (M(q) + diag(gb² Jm)) q̈ + C(q, q̇) q̇ + G(q) = gb η Km i
//! ```
//!
//! started at `q(0) = θ_d(0)`, `q̇(0) = 0`, `i(0) = 0`. Joint 1 of the prosthesis carries a link
//! inertia ~260× the reflected rotor inertia, so gains tuned for the load-disturbance loop
//! (where the plant is the rotor alone) do not control this one; give per-joint gains (the leg
//! study scales each joint's gains by a factor, 0.5 by default, times the ratio of
//! `M_jj + gb² Jm` to `gb² Jm`, which keeps each joint's closed loop close to the
//! load-disturbance one; the agreement of the two modes' cycle energies is tested).
//!
//! ## Discretisation
//! The controller ([`super::pid`]) runs every `Ts` and its voltage is held over the period
//! (zero-order hold). Between samples the ODEs are integrated by the classic fourth-order
//! Runge–Kutta method with `m` equal substeps `h = Ts/m` (default 10); the load (or the chain's
//! dynamics) is evaluated at the RK4 stage times `t`, `t + h/2`, `t + h`. In load-disturbance
//! mode one RK4 substep of the linear motor ODE is exactly a fixed linear map,
//! `x' = Φ x + γ_v v + γ_0 τ(t) + γ_½ τ(t + h/2) + γ_1 τ(t + h)` ([`Rk4Map`]), which the engine
//! applies instead of four derivative evaluations (same result up to round-off).
//! Energies are trapezoid sums on the substep grid ([`super::power`]).
//!
//! ## Outcomes
//! A run ends [`SimStatus::Ok`], [`SimStatus::PoorTracking`] (the largest tracking error
//! exceeds the tolerance, 5e-3 rad by default, the level of the paper's Fig. 8) or
//! [`SimStatus::Diverged`]: a state became non-finite, the tracking error passed the divergence
//! limit (1 rad by default) or the mass matrix became singular, and the run stopped there; or,
//! in the precomputed load-disturbance model ([`super::disturbance`]), a joint's unclamped
//! PID–motor loop is unstable ([`loop_spectral_radius`] > 1), which the voltage clamp may
//! turn into a bounded oscillation but never into tracking. The per-actuator figures then
//! cover the simulated part only and the cycle totals are `None`. No output is ever NaN.
//! The plain reference [`simulate_reference`] has no stability check: it is the literal
//! scheme, for tests.

use serde::{Deserialize, Serialize};

use super::ActuatorError;
use super::motor::{DcMotor, Gearbox};
use super::pid::{DiscretePid, PidGains};
use super::power::{EnergyAccumulator, EnergyParts, Regeneration};
use crate::chain::{Chain, MAX_DOF};
use crate::trajectory::Trajectory;

/// One joint's drive: motor, gearbox and controller gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DriveSpec {
    /// The motor.
    pub motor: DcMotor,
    /// The gearbox.
    pub gearbox: Gearbox,
    /// PID gains on the joint angle.
    pub gains: PidGains,
}

impl DriveSpec {
    /// Seed 001's drive: [`DcMotor::ege_kucuk_2023`] (La = 0.121 mH), 15:1 with η = 1, default
    /// gains.
    pub fn ege_kucuk_2023() -> Self {
        Self {
            motor: DcMotor::ege_kucuk_2023(),
            gearbox: Gearbox::ege_kucuk_2023(),
            gains: PidGains::ege_kucuk_2023_default(),
        }
    }

    /// Checks motor, gearbox and gains; `what` names the drive in errors (`drive[0]`).
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] naming the first bad field.
    pub fn validate(&self, what: &str) -> Result<(), ActuatorError> {
        self.motor.validate(&format!("{what}.motor"))?;
        self.gearbox.validate(what)?;
        self.gains.validate(&format!("{what}.controller"))
    }
}

/// A voltage feed-forward added to the PID output before the clamp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedforward {
    /// None (the paper).
    #[default]
    None,
    /// The back-EMF of the desired motion, `Kb gb θ̇_d(t_k)`.
    BackEmf,
    /// The steady-state armature voltage of the desired motion: back-EMF plus `Ra i_d`, with
    /// `i_d` the current the mode's model needs for the desired motion and load.
    Model,
}

/// Which model the motors drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Mode {
    /// Desired-trajectory joint torques as a known disturbance on independent motors (paper).
    LoadDisturbance,
    /// Motors and links integrated together.
    Coupled,
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Mode::LoadDisturbance => "load-disturbance",
            Mode::Coupled => "coupled",
        })
    }
}

/// Simulation settings (defaults: the paper's).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SimSettings {
    /// Controller sample time `Ts` (s); default 1 ms.
    pub sample_time_s: f64,
    /// RK4 substeps per sample (default 10).
    pub substeps: usize,
    /// Derivative filter time constant (s), `None` = unfiltered (default).
    pub derivative_filter_s: Option<f64>,
    /// Voltage feed-forward (default none).
    pub feedforward: Feedforward,
    /// Regeneration credited (default) or clipped.
    pub regeneration: Regeneration,
    /// A tracking error beyond this (rad) ends the run as diverged (default 1 rad).
    pub divergence_limit_rad: f64,
    /// A largest tracking error above this (rad) is reported as poor tracking (default 5e-3).
    pub tracking_tolerance_rad: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            sample_time_s: 1e-3,
            substeps: 10,
            derivative_filter_s: None,
            feedforward: Feedforward::None,
            regeneration: Regeneration::Credited,
            divergence_limit_rad: 1.0,
            tracking_tolerance_rad: 5e-3,
        }
    }
}

fn param(field: &str, value: impl std::fmt::Display, reason: &str) -> ActuatorError {
    ActuatorError::Parameter {
        field: field.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

impl SimSettings {
    /// Checks the settings.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] for a non-positive sample time, 0 or more than 1000
    /// substeps, a negative filter constant, or non-positive limits.
    pub fn validate(&self) -> Result<(), ActuatorError> {
        if !(self.sample_time_s.is_finite() && self.sample_time_s > 0.0) {
            return Err(param(
                "simulation.sample_time",
                self.sample_time_s,
                "must be a positive time",
            ));
        }
        if !(1..=1000).contains(&self.substeps) {
            return Err(param(
                "simulation.substeps",
                self.substeps,
                "must be between 1 and 1000",
            ));
        }
        if let Some(tf) = self.derivative_filter_s {
            if !(tf.is_finite() && tf >= 0.0) {
                return Err(param(
                    "controller.derivative_filter",
                    tf,
                    "must be a non-negative time",
                ));
            }
        }
        for (f, v) in [
            ("simulation.divergence_limit", self.divergence_limit_rad),
            ("simulation.tracking_tolerance", self.tracking_tolerance_rad),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(param(f, v, "must be a positive angle"));
            }
        }
        Ok(())
    }
}

/// The time grid of a run: `N` control periods of `Ts` from `t0`, `m` substeps each, and the
/// RK4 stage points `t0 + idx·h/2`, `idx = 0..=2Nm` (even: substep ends, odd: midpoints).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Start time (s).
    pub t0: f64,
    /// Sample time (s).
    pub ts: f64,
    /// Control periods.
    pub steps: usize,
    /// Substeps per period.
    pub substeps: usize,
}

impl Grid {
    /// The grid covering `trajectory`'s span with `settings`.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] unless the span is a whole number of sample times (to
    /// 1e-9 relative) and at most 10⁷ periods.
    pub fn new(trajectory: &Trajectory, settings: &SimSettings) -> Result<Self, ActuatorError> {
        settings.validate()?;
        let span = trajectory.end() - trajectory.start();
        let n = (span / settings.sample_time_s).round();
        if !(1.0..=1e7).contains(&n)
            || (n * settings.sample_time_s - span).abs() > 1e-9 * span.max(1.0)
        {
            return Err(param(
                "simulation.sample_time",
                settings.sample_time_s,
                &format!("the cycle of {span} s must be a whole number (1 to 1e7) of sample times"),
            ));
        }
        Ok(Self {
            t0: trajectory.start(),
            ts: settings.sample_time_s,
            steps: n as usize,
            substeps: settings.substeps,
        })
    }

    /// Substep length `h = Ts/m` (s).
    pub fn h(&self) -> f64 {
        self.ts / self.substeps as f64
    }

    /// Number of stage points `2Nm + 1`.
    pub fn stage_points(&self) -> usize {
        2 * self.steps * self.substeps + 1
    }

    /// Time of stage point `idx` (s).
    #[inline]
    pub fn stage_time(&self, idx: usize) -> f64 {
        self.t0 + idx as f64 * (self.ts / (2 * self.substeps) as f64)
    }

    /// Time of control instant `k` (s), the stage point `2km`.
    #[inline]
    pub fn control_time(&self, k: usize) -> f64 {
        self.stage_time(2 * k * self.substeps)
    }

    /// Cycle duration `N Ts` (s).
    pub fn duration(&self) -> f64 {
        self.steps as f64 * self.ts
    }
}

/// One RK4 substep of the load-disturbance motor ODE as a linear map on `x = (i, ω_m, θ_m)`:
/// `x' = Φ x + γ_v v + γ_0 τ(t) + γ_½ τ(t + h/2) + γ_1 τ(t + h)`, with `τ` the joint load.
/// Built by applying the RK4 formula to unit inputs, so it equals the formula up to round-off.
/// `θ_m` does not feed back, so Φ's third column is `(0, 0, 1)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Map {
    /// Φ rows, first two columns (the third is `(0, 0, 1)`).
    pub phi: [[f64; 2]; 3],
    /// Response to the held voltage.
    pub gv: [f64; 3],
    /// Response to the load at the substep start.
    pub g0: [f64; 3],
    /// Response to the load at the midpoint (stages 2 and 3).
    pub gh: [f64; 3],
    /// Response to the load at the substep end.
    pub g1: [f64; 3],
}

/// The motor ODE right-hand side: `(di/dt, dω/dt, dθ_m/dt)`.
#[inline(always)]
fn motor_rhs(m: &DcMotor, gb: &Gearbox, x: [f64; 3], v: f64, tau: f64) -> [f64; 3] {
    [
        (v - m.resistance_ohm * x[0] - m.back_emf_constant_v_s_per_rad * x[1]) / m.inductance_h,
        (m.torque_constant_n_m_per_a * x[0] - tau / (gb.ratio * gb.efficiency))
            / m.rotor_inertia_kg_m2,
        x[1],
    ]
}

/// Classic RK4 of the motor ODE over `h` with held `v` and loads at the stage times.
#[inline(always)]
pub(crate) fn motor_rk4(
    m: &DcMotor,
    g: &Gearbox,
    x: [f64; 3],
    v: f64,
    tau: [f64; 3],
    h: f64,
) -> [f64; 3] {
    let add =
        |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
    let k1 = motor_rhs(m, g, x, v, tau[0]);
    let k2 = motor_rhs(m, g, add(x, k1, h / 2.0), v, tau[1]);
    let k3 = motor_rhs(m, g, add(x, k2, h / 2.0), v, tau[1]);
    let k4 = motor_rhs(m, g, add(x, k3, h), v, tau[2]);
    let mut out = x;
    for c in 0..3 {
        out[c] += h / 6.0 * (k1[c] + 2.0 * k2[c] + 2.0 * k3[c] + k4[c]);
    }
    out
}

impl Rk4Map {
    /// The map for `drive`'s motor and gearbox over one substep `h` (s).
    pub fn new(drive: &DriveSpec, h: f64) -> Self {
        let (m, g) = (&drive.motor, &drive.gearbox);
        let z = [0.0; 3];
        let c0 = motor_rk4(m, g, [1.0, 0.0, 0.0], 0.0, z, h);
        let c1 = motor_rk4(m, g, [0.0, 1.0, 0.0], 0.0, z, h);
        Self {
            phi: [[c0[0], c1[0]], [c0[1], c1[1]], [c0[2], c1[2]]],
            gv: motor_rk4(m, g, z, 1.0, z, h),
            g0: motor_rk4(m, g, z, 0.0, [1.0, 0.0, 0.0], h),
            gh: motor_rk4(m, g, z, 0.0, [0.0, 1.0, 0.0], h),
            g1: motor_rk4(m, g, z, 0.0, [0.0, 0.0, 1.0], h),
        }
    }

    /// One substep with the voltage term `γ_v v` already formed (`gvv`).
    #[inline(always)]
    pub(crate) fn apply_held(
        &self,
        x: [f64; 3],
        gvv: &[f64; 3],
        tau0: f64,
        tauh: f64,
        tau1: f64,
    ) -> [f64; 3] {
        let p = &self.phi;
        let mut out = [0.0; 3];
        for c in 0..3 {
            // The input terms do not depend on x: summing them first keeps the state's
            // dependency chain to one multiply and two adds per substep.
            let f = gvv[c] + self.g0[c] * tau0 + self.gh[c] * tauh + self.g1[c] * tau1;
            out[c] = f + (p[c][0] * x[0] + p[c][1] * x[1]);
        }
        out[2] += x[2];
        out
    }

    /// One substep: `x' = Φ x + γ_v v + γ_0 τ0 + γ_½ τh + γ_1 τ1`.
    #[inline(always)]
    pub fn apply(&self, x: [f64; 3], v: f64, tau0: f64, tauh: f64, tau1: f64) -> [f64; 3] {
        let p = &self.phi;
        let mut out = [0.0; 3];
        for c in 0..3 {
            out[c] = p[c][0] * x[0]
                + p[c][1] * x[1]
                + self.gv[c] * v
                + self.g0[c] * tau0
                + self.gh[c] * tauh
                + self.g1[c] * tau1;
        }
        out[2] += x[2];
        out
    }
}

/// A loop whose spectral radius exceeds this is unstable (1 + 1e-9: an integrator without
/// integral gain, radius 1, is marginal, not unstable).
pub const STABLE_RADIUS: f64 = 1.0 + 1e-9;

/// Spectral radius of the unclamped discrete closed loop of one load-disturbance joint: the
/// map of one control period on `(i, ω_m, θ_m, S, e₋, D₋)` (motor state, integrator sum,
/// previous error, previous filtered derivative) with zero reference and load. Below 1 the
/// loop is stable (its responses decay by this factor per sample); above 1 it is unstable,
/// whatever the voltage clamp then makes of it (a limit cycle or a run-away). Independent of
/// the link masses, since the load enters as a disturbance.
pub fn loop_spectral_radius(drive: &DriveSpec, settings: &SimSettings) -> f64 {
    let ts = settings.sample_time_s;
    let map = Rk4Map::new(drive, ts / settings.substeps as f64);
    let g = &drive.gains;
    let gb = drive.gearbox.ratio;
    let tf = settings.derivative_filter_s.unwrap_or(0.0);
    let period = |z: [f64; 6]| -> [f64; 6] {
        let e = -z[2] / gb;
        let de = g.kd_v_s_per_rad * (e - z[4]);
        let d = if tf > 0.0 {
            (tf * z[5] + de) / (tf + ts)
        } else {
            de / ts
        };
        let sum = z[3] + e;
        let v = g.kp_v_per_rad * e + g.ki_v_per_rad_s * ts * sum + d;
        let mut x = [z[0], z[1], z[2]];
        for _ in 0..settings.substeps {
            x = map.apply(x, v, 0.0, 0.0, 0.0);
        }
        [x[0], x[1], x[2], sum, e, d]
    };
    let mut a = nalgebra::Matrix6::<f64>::zeros();
    for c in 0..6 {
        let mut z = [0.0; 6];
        z[c] = 1.0;
        let col = period(z);
        for (r, v) in col.iter().enumerate() {
            a[(r, c)] = *v;
        }
    }
    if a.iter().any(|v| !v.is_finite()) {
        return f64::INFINITY;
    }
    a.complex_eigenvalues()
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max)
}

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
    /// Electromagnetic work on the motor shaft, `∫ Km i ω_m dt` (J).
    pub shaft_work_j: f64,
    /// Load-disturbance mode: work delivered to the load, `∫ τ_load ω_m / (gb η) dt` (J).
    pub load_work_j: Option<f64>,
    /// Load-disturbance mode: change of the rotor's kinetic energy `½ Jm (ω_T² − ω_0²)` (J).
    pub rotor_kinetic_energy_change_j: Option<f64>,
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
    fn new(n: usize, cap: usize) -> Self {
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
    /// Time series, if asked for.
    #[serde(skip)]
    pub trace: Option<Trace>,
}

impl SimOutcome {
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
            trace,
        }
    }
}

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
/// power, largest current and torque, load work) are skipped and reported as 0.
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
    let mut s_load = 0.0;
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
        if FULL {
            s_load += 0.5 * tau0 * xn[1];
        }
        acc.point(0.5, xn[0], xn[1]);
        // The period's current range: with v held, its peak power is v·max i or v·min i.
        let (mut i_hi, mut i_lo) = (xn[0], xn[0]);
        for s in 0..nsub {
            let idx = base + 2 * s;
            let tau1 = load(idx + 2);
            xn = map.apply_held(xn, &gvv, tau0, load(idx + 1), tau1);
            tau0 = tau1;
            let (i, om) = (xn[0], xn[1]);
            if FULL {
                // Plain compares (a NaN is caught at the period's end).
                i_hi = if i > i_hi { i } else { i_hi };
                i_lo = if i < i_lo { i } else { i_lo };
            }
            if s + 1 < nsub {
                acc.interior_point(i, om);
                if FULL {
                    s_load += tau0 * om;
                }
            }
        }
        // The period's last point (weight ½).
        acc.point(0.5, xn[0], xn[1]);
        if FULL {
            s_load += 0.5 * tau0 * xn[1];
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
    // ∫ Km i ω dt uses the same trapezoid sum as the EMF part.
    r.shaft_work_j = r.energy.emf_j * km / kb;
    r.load_work_j = Some(s_load * h / geff);
    r.rotor_kinetic_energy_change_j = Some(0.5 * m.rotor_inertia_kg_m2 * x[1] * x[1]);
    Ok(JointRun {
        result: r,
        divergence,
        simulated_s: simulated,
    })
}

fn diverged_reason(e: f64, settings: &SimSettings) -> String {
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

/// What the plain simulators share: checked drives, the time grid, the mass-scaled chain and
/// one PID per joint.
fn prepare(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
    scale: &[f64],
    settings: &SimSettings,
) -> Result<(Grid, Chain, Vec<DiscretePid>), ActuatorError> {
    check_drives(chain, drives)?;
    let grid = Grid::new(trajectory, settings)?;
    let c = chain
        .with_mass_scale(scale)
        .map_err(|e| param("mass scale", format!("{scale:?}"), &e.to_string()))?;
    let pids = drives
        .iter()
        .map(|d| {
            DiscretePid::new(
                d.gains,
                grid.ts,
                d.motor.supply_voltage_v,
                settings.derivative_filter_s,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok((grid, c, pids))
}

fn check_drives(chain: &Chain, drives: &[DriveSpec]) -> Result<(), ActuatorError> {
    if drives.len() != chain.dof() {
        return Err(param(
            "drives",
            drives.len(),
            &format!("need one drive per joint ({})", chain.dof()),
        ));
    }
    for (j, d) in drives.iter().enumerate() {
        d.validate(&format!("drive[{j}]"))?;
    }
    if let Some(j) = chain.joints().iter().position(|j| j.rotor.is_some()) {
        return Err(param(
            &format!("chain joint[{j}].rotor"),
            "set",
            "the drive model carries the rotor inertia and gear ratio itself; remove the chain model's rotor",
        ));
    }
    Ok(())
}

/// Load-disturbance mode, the plain way: classic RK4 calling the chain's RNEA (mass-scaled by
/// `scale`) at every stage time. Independent of the fast paths and used to test them; slow
/// (one RNEA per joint per stage).
///
/// # Errors
/// [`ActuatorError::Parameter`] for invalid drives, settings, scale or trajectory span.
pub fn simulate_reference(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
    scale: &[f64],
    settings: &SimSettings,
) -> Result<SimOutcome, ActuatorError> {
    let (grid, c, mut pids) = prepare(chain, trajectory, drives, scale, settings)?;
    let n = chain.dof();
    let (mut q, mut qd, mut qdd, mut tau) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut load_at = |t: f64, out: &mut [f64]| {
        trajectory.eval_into(t, &mut q, &mut qd, &mut qdd);
        c.rnea_into(&q, &qd, &qdd, &mut tau)
            .map_err(|e| param("chain", "", &e.to_string()))?;
        out.copy_from_slice(&tau);
        Ok::<(), ActuatorError>(())
    };
    let h = grid.h();
    let mut x: Vec<[f64; 3]> = Vec::with_capacity(n);
    {
        let (mut q0, mut v0, mut a0) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        trajectory.eval_into(grid.t0, &mut q0, &mut v0, &mut a0);
        for (j, d) in drives.iter().enumerate() {
            x.push([0.0, 0.0, d.gearbox.ratio * q0[j]]);
        }
    }
    let mut acc = vec![EnergyAccumulator::default(); n];
    let mut res: Vec<ActuatorResult> = (0..n)
        .map(|joint| ActuatorResult {
            joint,
            ..ActuatorResult::default()
        })
        .collect();
    let mut shaft = vec![0.0; n];
    let mut loadw = vec![0.0; n];
    let mut peak = vec![f64::NEG_INFINITY; n];
    let (mut t0l, mut thl, mut t1l) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut qr, mut qdr, mut qddr) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut divergence = None;
    let mut done = 0;
    'outer: for k in 0..grid.steps {
        let tk = grid.control_time(k);
        trajectory.eval_into(tk, &mut qr, &mut qdr, &mut qddr);
        if settings.feedforward == Feedforward::Model {
            load_at(tk, &mut t0l)?;
        }
        let mut v = vec![0.0; n];
        for j in 0..n {
            let gb = drives[j].gearbox.ratio;
            let e = qr[j] - x[j][2] / gb;
            if !e.is_finite() || e.abs() > settings.divergence_limit_rad {
                divergence = Some(Divergence {
                    joint: j,
                    t_s: tk,
                    reason: diverged_reason(e, settings),
                });
                break 'outer;
            }
            res[j].max_tracking_error_rad = res[j].max_tracking_error_rad.max(e.abs());
            let ff = feedforward_ld(settings.feedforward, &drives[j], qdr[j], qddr[j], t0l[j]);
            let st = pids[j].step(e, ff);
            v[j] = st.voltage;
            res[j].saturated_steps += usize::from(st.saturated);
            res[j].max_voltage_v = res[j].max_voltage_v.max(v[j].abs());
        }
        for s in 0..grid.substeps {
            let base = 2 * (k * grid.substeps + s);
            load_at(grid.stage_time(base), &mut t0l)?;
            load_at(grid.stage_time(base + 1), &mut thl)?;
            load_at(grid.stage_time(base + 2), &mut t1l)?;
            for j in 0..n {
                let (d, xj) = (&drives[j], x[j]);
                let w = if s == 0 { 0.5 } else { 1.0 };
                acc[j].point(w, xj[0], xj[1]);
                shaft[j] += w * xj[0] * xj[1];
                loadw[j] += w * t0l[j] * xj[1];
                peak[j] = peak[j].max(v[j] * xj[0]);
                res[j].max_current_a = res[j].max_current_a.max(xj[0].abs());
                x[j] = motor_rk4(&d.motor, &d.gearbox, xj, v[j], [t0l[j], thl[j], t1l[j]], h);
                if s + 1 == grid.substeps {
                    let xj = x[j];
                    acc[j].point(0.5, xj[0], xj[1]);
                    shaft[j] += 0.5 * xj[0] * xj[1];
                    loadw[j] += 0.5 * t1l[j] * xj[1];
                    peak[j] = peak[j].max(v[j] * xj[0]);
                    res[j].max_current_a = res[j].max_current_a.max(xj[0].abs());
                    acc[j].end_period(
                        v[j],
                        d.motor.resistance_ohm,
                        d.motor.back_emf_constant_v_s_per_rad,
                    );
                }
            }
        }
        done = k + 1;
    }
    if divergence.is_none() {
        trajectory.eval_into(grid.control_time(grid.steps), &mut qr, &mut qdr, &mut qddr);
        for j in 0..n {
            let e = qr[j] - x[j][2] / drives[j].gearbox.ratio;
            res[j].max_tracking_error_rad = res[j].max_tracking_error_rad.max(e.abs());
        }
    }
    for j in 0..n {
        let d = &drives[j];
        let geff = d.gearbox.ratio * d.gearbox.efficiency;
        let km = d.motor.torque_constant_n_m_per_a;
        res[j].energy = acc[j].finish(h, settings.regeneration);
        res[j].avg_power_w = res[j].energy.energy_j / grid.duration();
        res[j].peak_power_w = if peak[j].is_finite() { peak[j] } else { 0.0 };
        res[j].max_torque_nm = geff * km * res[j].max_current_a;
        res[j].shaft_work_j = km * shaft[j] * h;
        res[j].load_work_j = Some(loadw[j] * h / geff);
        res[j].rotor_kinetic_energy_change_j =
            Some(0.5 * d.motor.rotor_inertia_kg_m2 * x[j][1] * x[j][1]);
    }
    Ok(SimOutcome::assemble(
        Mode::LoadDisturbance,
        &grid,
        settings,
        res,
        divergence,
        done as f64 * grid.ts,
        None,
    ))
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

/// State of the coupled system: current, joint angle and joint speed per joint.
#[derive(Clone, Copy)]
struct Coupled {
    i: [f64; MAX_DOF],
    q: [f64; MAX_DOF],
    qd: [f64; MAX_DOF],
}

/// Coupled mode: motors and links integrated together (module documentation), with the chain
/// mass-scaled by `scale`. `drives[j].gains` are used as given (per joint).
///
/// # Errors
/// [`ActuatorError::Parameter`] for invalid drives, settings, scale or trajectory span.
pub fn simulate_coupled(
    chain: &Chain,
    trajectory: &Trajectory,
    drives: &[DriveSpec],
    scale: &[f64],
    settings: &SimSettings,
    trace: bool,
) -> Result<SimOutcome, ActuatorError> {
    let (grid, c, mut pids) = prepare(chain, trajectory, drives, scale, settings)?;
    let n = chain.dof();
    let zero = [0.0; MAX_DOF];
    // Derivatives of the coupled state for held voltages `v`; also the joint load (M q̈ + b).
    let deriv = |s: &Coupled, v: &[f64; MAX_DOF], load: &mut [f64; MAX_DOF]| -> Option<Coupled> {
        let mut m = [0.0; MAX_DOF * MAX_DOF];
        let mut bias = [0.0; MAX_DOF];
        c.mass_matrix_into(&s.q[..n], &mut m[..n * n]).ok()?;
        c.rnea_into(&s.q[..n], &s.qd[..n], &zero[..n], &mut bias[..n])
            .ok()?;
        let mut d = Coupled {
            i: [0.0; MAX_DOF],
            q: [0.0; MAX_DOF],
            qd: [0.0; MAX_DOF],
        };
        let mut rhs = [0.0; MAX_DOF];
        for j in 0..n {
            let dr = &drives[j];
            let (mo, gb) = (&dr.motor, dr.gearbox.ratio);
            m[j * n + j] += gb * gb * mo.rotor_inertia_kg_m2;
            rhs[j] = gb * dr.gearbox.efficiency * mo.torque_constant_n_m_per_a * s.i[j] - bias[j];
            d.i[j] = (v[j]
                - mo.resistance_ohm * s.i[j]
                - mo.back_emf_constant_v_s_per_rad * gb * s.qd[j])
                / mo.inductance_h;
            d.q[j] = s.qd[j];
        }
        let mut mcopy = m;
        if crate::chain::dynamics::cholesky_solve(&mut mcopy[..n * n], n, &mut rhs[..n]).is_err() {
            return None;
        }
        d.qd[..n].copy_from_slice(&rhs[..n]);
        // Rigid-body joint load M q̈ + C q̇ + G (rotor excluded).
        for j in 0..n {
            let dr = &drives[j];
            let mut t = bias[j];
            for k in 0..n {
                t += m[j * n + k] * rhs[k];
            }
            t -= dr.gearbox.ratio * dr.gearbox.ratio * dr.motor.rotor_inertia_kg_m2 * rhs[j];
            load[j] = t;
        }
        Some(d)
    };
    let axpy = |a: &Coupled, b: &Coupled, s: f64| -> Coupled {
        let mut o = *a;
        for j in 0..n {
            o.i[j] += s * b.i[j];
            o.q[j] += s * b.q[j];
            o.qd[j] += s * b.qd[j];
        }
        o
    };
    let (mut qr, mut qdr, mut qddr) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    trajectory.eval_into(grid.t0, &mut qr, &mut qdr, &mut qddr);
    let mut st = Coupled {
        i: [0.0; MAX_DOF],
        q: [0.0; MAX_DOF],
        qd: [0.0; MAX_DOF],
    };
    st.q[..n].copy_from_slice(&qr);
    let h = grid.h();
    let mut acc = vec![EnergyAccumulator::default(); n];
    let mut res: Vec<ActuatorResult> = (0..n)
        .map(|joint| ActuatorResult {
            joint,
            ..ActuatorResult::default()
        })
        .collect();
    let mut shaft = vec![0.0; n];
    let mut peak = vec![f64::NEG_INFINITY; n];
    let mut tr = trace.then(|| Trace::new(n, grid.steps));
    let mut divergence = None;
    let mut done = 0;
    let mut load = [0.0; MAX_DOF];
    let mut v = [0.0; MAX_DOF];
    let singular = |j: usize, t: f64| Divergence {
        joint: j,
        t_s: t,
        reason: "the mass matrix is not positive definite (non-finite state)".into(),
    };
    'outer: for k in 0..grid.steps {
        let tk = grid.control_time(k);
        trajectory.eval_into(tk, &mut qr, &mut qdr, &mut qddr);
        let mut tau_d = [0.0; MAX_DOF];
        if settings.feedforward == Feedforward::Model {
            c.rnea_into(&qr, &qdr, &qddr, &mut tau_d[..n])
                .map_err(|e| param("chain", "", &e.to_string()))?;
        }
        for j in 0..n {
            let e = qr[j] - st.q[j];
            if !e.is_finite() || e.abs() > settings.divergence_limit_rad {
                divergence = Some(Divergence {
                    joint: j,
                    t_s: tk,
                    reason: diverged_reason(e, settings),
                });
                break 'outer;
            }
            res[j].max_tracking_error_rad = res[j].max_tracking_error_rad.max(e.abs());
            let d = &drives[j];
            let ff = match settings.feedforward {
                Feedforward::None => 0.0,
                Feedforward::BackEmf => {
                    d.motor.back_emf_constant_v_s_per_rad * d.gearbox.ratio * qdr[j]
                }
                Feedforward::Model => {
                    let gb = d.gearbox.ratio;
                    let i = (tau_d[j] + gb * gb * d.motor.rotor_inertia_kg_m2 * qddr[j])
                        / (gb * d.gearbox.efficiency * d.motor.torque_constant_n_m_per_a);
                    d.motor.back_emf_constant_v_s_per_rad * gb * qdr[j] + d.motor.resistance_ohm * i
                }
            };
            let s = pids[j].step(e, ff);
            v[j] = s.voltage;
            res[j].saturated_steps += usize::from(s.saturated);
            res[j].max_voltage_v = res[j].max_voltage_v.max(v[j].abs());
        }
        for s in 0..grid.substeps {
            let Some(k1) = deriv(&st, &v, &mut load) else {
                divergence = Some(singular(0, grid.stage_time(2 * (k * grid.substeps + s))));
                break 'outer;
            };
            if s == 0 {
                if let Some(t) = tr.as_mut() {
                    t.t_s.push(tk);
                    for j in 0..n {
                        let d = &drives[j];
                        t.desired_rad[j].push(qr[j]);
                        t.actual_rad[j].push(st.q[j]);
                        t.error_rad[j].push(qr[j] - st.q[j]);
                        t.voltage_v[j].push(v[j]);
                        t.current_a[j].push(st.i[j]);
                        t.power_w[j].push(v[j] * st.i[j]);
                        t.torque_nm[j].push(
                            d.gearbox.ratio
                                * d.gearbox.efficiency
                                * d.motor.torque_constant_n_m_per_a
                                * st.i[j],
                        );
                        t.load_nm[j].push(load[j]);
                    }
                }
            }
            let w = if s == 0 { 0.5 } else { 1.0 };
            for j in 0..n {
                let om = drives[j].gearbox.ratio * st.qd[j];
                acc[j].point(w, st.i[j], om);
                shaft[j] += w * st.i[j] * om;
                peak[j] = peak[j].max(v[j] * st.i[j]);
                res[j].max_current_a = res[j].max_current_a.max(st.i[j].abs());
            }
            let mut scratch = [0.0; MAX_DOF];
            let s2 = axpy(&st, &k1, h / 2.0);
            let Some(k2) = deriv(&s2, &v, &mut scratch) else {
                divergence = Some(singular(
                    0,
                    grid.stage_time(2 * (k * grid.substeps + s) + 1),
                ));
                break 'outer;
            };
            let s3 = axpy(&st, &k2, h / 2.0);
            let Some(k3) = deriv(&s3, &v, &mut scratch) else {
                divergence = Some(singular(
                    0,
                    grid.stage_time(2 * (k * grid.substeps + s) + 1),
                ));
                break 'outer;
            };
            let s4 = axpy(&st, &k3, h);
            let Some(k4) = deriv(&s4, &v, &mut scratch) else {
                divergence = Some(singular(
                    0,
                    grid.stage_time(2 * (k * grid.substeps + s) + 2),
                ));
                break 'outer;
            };
            for j in 0..n {
                st.i[j] += h / 6.0 * (k1.i[j] + 2.0 * k2.i[j] + 2.0 * k3.i[j] + k4.i[j]);
                st.q[j] += h / 6.0 * (k1.q[j] + 2.0 * k2.q[j] + 2.0 * k3.q[j] + k4.q[j]);
                st.qd[j] += h / 6.0 * (k1.qd[j] + 2.0 * k2.qd[j] + 2.0 * k3.qd[j] + k4.qd[j]);
            }
            let finite =
                (0..n).all(|j| st.i[j].is_finite() && st.q[j].is_finite() && st.qd[j].is_finite());
            if !finite {
                divergence = Some(Divergence {
                    joint: 0,
                    t_s: grid.stage_time(2 * (k * grid.substeps + s) + 2),
                    reason: "the state became non-finite".into(),
                });
                break 'outer;
            }
        }
        for j in 0..n {
            let om = drives[j].gearbox.ratio * st.qd[j];
            acc[j].point(0.5, st.i[j], om);
            shaft[j] += 0.5 * st.i[j] * om;
            peak[j] = peak[j].max(v[j] * st.i[j]);
            res[j].max_current_a = res[j].max_current_a.max(st.i[j].abs());
            acc[j].end_period(
                v[j],
                drives[j].motor.resistance_ohm,
                drives[j].motor.back_emf_constant_v_s_per_rad,
            );
        }
        done = k + 1;
    }
    if divergence.is_none() {
        trajectory.eval_into(grid.control_time(grid.steps), &mut qr, &mut qdr, &mut qddr);
        for j in 0..n {
            res[j].max_tracking_error_rad =
                res[j].max_tracking_error_rad.max((qr[j] - st.q[j]).abs());
        }
    }
    for j in 0..n {
        let d = &drives[j];
        let km = d.motor.torque_constant_n_m_per_a;
        res[j].energy = acc[j].finish(h, settings.regeneration);
        res[j].avg_power_w = res[j].energy.energy_j / grid.duration();
        res[j].peak_power_w = if peak[j].is_finite() { peak[j] } else { 0.0 };
        res[j].max_torque_nm = d.gearbox.ratio * d.gearbox.efficiency * km * res[j].max_current_a;
        res[j].shaft_work_j = km * shaft[j] * h;
    }
    Ok(SimOutcome::assemble(
        Mode::Coupled,
        &grid,
        settings,
        res,
        divergence,
        done as f64 * grid.ts,
        tr,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_map_equals_the_rk4_formula() {
        let d = DriveSpec::ege_kucuk_2023();
        let h = 1e-4;
        let map = Rk4Map::new(&d, h);
        let x = [3.0, -40.0, 12.0];
        let a = map.apply(x, 5.0, 0.7, 0.8, 0.9);
        let b = motor_rk4(&d.motor, &d.gearbox, x, 5.0, [0.7, 0.8, 0.9], h);
        for c in 0..3 {
            assert!(
                (a[c] - b[c]).abs() <= 1e-12 * b[c].abs().max(1.0),
                "{a:?} {b:?}"
            );
        }
        // θ_m integrates ω only: Φ's third row starts (0, h·…) and x[2] passes through.
        assert!(map.phi[2][0].abs() < h);
    }

    #[test]
    fn grid_needs_whole_periods() {
        let t = Trajectory::seed001_table2();
        let g = Grid::new(&t, &SimSettings::default()).unwrap();
        assert_eq!((g.steps, g.stage_points()), (2520, 50_401));
        assert!((g.control_time(2520) - 2.52).abs() < 1e-12);
        let s = SimSettings {
            sample_time_s: 7.7e-4,
            ..SimSettings::default()
        };
        assert!(Grid::new(&t, &s).is_err());
        let s = SimSettings {
            substeps: 0,
            ..SimSettings::default()
        };
        assert!(Grid::new(&t, &s).is_err());
    }
}
