//! The motor along a crank schedule: kinematics, torque, current, voltage and power over one
//! stride of the knee drive (seed 000 Sections 3.1–3.2 carried to the motor's terminals; no
//! equation of the paper is implemented here: the paper stops at torques).
//!
//! ## Kinematics
//! The crank path θ1(t) of a [`CrankSchedule`] is the periodic cubic spline through its samples
//! (the schedule gives θ1, ω1 at the knots; on each knot interval the cubic Hermite piece through
//! (θ1, ω1) at both ends *is* that spline, so α1 is continuous and equals the schedule's α1 at the
//! knots). The stride is evaluated on a uniform grid of `substeps` points per knot interval. The
//! motor turns with the fixed ratios of the chain: θm = G·θ1, ωm = G·ω1, αm = G·α1, with
//! G = [`Drivetrain::fixed_ratio`] (signed: seed 000's ring-fixed cycloid reverses, −12 × 4).
//!
//! ## Torque
//! * **Joint → motor by virtual work.** The knee moment `M` (the torque the drive applies to the
//!   knee, flexion positive, N·m) is treated as a couple on the knee link; the linkage's velocity
//!   ratio `v = dK/dθ1` gives the crank torque `τ1 = v·M` (lossless), and the chain's gain
//!   `g = v/G` the motor-side load `τ_L = g·M/η_d` when the motor drives the knee (`M·q̇ ≥ 0`)
//!   or `τ_L = g·M·η_b` when the knee drives the motor ([`Drivetrain::driving_efficiency`],
//!   [`Drivetrain::back_driving_efficiency`]). What is left out: with the shank on the coupler
//!   the knee's instantaneous centre moves, and the joint force (the ground reaction carried by
//!   the shank) does work through the coupler's translation; inverse dynamics about a fixed knee
//!   centre does not give that force, so it is not counted (`limbkit.drive.load`).
//! * **Motor torque** `τm = τ_L + (J_rotor + J_reducer)·αm + τ_c·sgn(ωm) + b·ωm` (Coulomb and
//!   viscous friction from [`DriveMotor`]; each said where it comes from; `limbkit.drive.voltage`
//!   with the electrical side below).
//!
//! ## Electrical
//! `i = τm/Kt`, `u = R(T)·i + L·di/dt + Ke·ωm` with `Ke = Kt` (SI), `R(T) = R25·(1 + α(T − 25 °C))`.
//! `di/dt` is the central difference on the periodic grid. The current steps where the
//! efficiency switches with the sign of the power at a crank reversal under load (and where
//! Coulomb friction changes sign); `L·di/dt` there is the step over two grid intervals, where a
//! real driver's current loop would spread it.
//!
//! ## Energy ([`DriveCycle::energy`])
//! Power terms at each grid point: electrical `u·i`, copper `R·i²`, shaft `τ_L·ωm` (the
//! mechanical power the motor delivers into the reducer), friction `τ_f·ωm`, and the knee's
//! `M·q̇`. They are integrated by the trapezoid rule over any window of the grid; the stored
//! kinetic `½J·ωm²` and magnetic `½L·i²` energies are evaluated in closed form at the window's
//! ends. `u·i = R i² + L i di/dt + Kt ωm i` and `Kt i ωm = (τ_L + Jαm + τ_f)ωm`, so electrical =
//! copper + shaft + friction + Δkinetic + Δmagnetic up to the quadrature of the two stored
//! terms (central difference + trapezoid telescopes exactly for the magnetic term over a full
//! stride; the kinetic term is second order in the grid step): tested to 1e-6 relative
//! (`limbkit.drive.energy`).

use serde::Serialize;

use super::chain::Drivetrain;
use super::error::{DrivetrainError, invalid};
use crate::actuator::catalog::{
    COPPER_TEMPERATURE_COEFFICIENT, DATASHEET_AMBIENT_K, Field, MotorSpec,
};
use crate::mechanism::fourbar::KneeLinkage;
use crate::mechanism::fourbar::schedule::CrankSchedule;

/// The motor's electromechanical data the drive cycle uses (SI). Absent datasheet values stay
/// `None`; the cycle computes with what it has and [`DriveMotor::missing`] names the rest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveMotor {
    /// Name for reports.
    pub name: String,
    /// Torque constant `Kt` (N·m/A), equal to the back-EMF constant `Ke` (V·s/rad).
    pub torque_constant: Option<f64>,
    /// Terminal resistance at 25 °C, phase to phase (Ω).
    pub terminal_resistance: Option<f64>,
    /// Terminal inductance, phase to phase (H).
    pub inductance: Option<f64>,
    /// Rotor inertia (kg·m²).
    pub rotor_inertia: Option<f64>,
    /// Inertia of the reducer's input side, seen at the motor shaft (kg·m²; 0 unless given).
    pub reducer_inertia: f64,
    /// Coulomb friction torque at the motor shaft (N·m).
    pub coulomb_friction: f64,
    /// Viscous friction at the motor shaft (N·m·s/rad).
    pub viscous_friction: f64,
    /// Where the friction values come from (in words).
    pub friction_source: String,
    /// Temperature coefficient of the winding resistance (1/K).
    pub temperature_coefficient: f64,
}

/// How the friction of a [`DriveMotor`] is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Friction {
    /// Coulomb friction `Kt·I0` from the datasheet's no-load current (the torque that current
    /// holds at no-load speed, all of it counted as speed-independent), zero if either is absent.
    Datasheet,
    /// None.
    Zero,
    /// Given values: Coulomb torque (N·m) and viscous coefficient (N·m·s/rad).
    Given {
        /// Coulomb torque (N·m).
        coulomb_n_m: f64,
        /// Viscous coefficient (N·m·s/rad).
        viscous_n_m_s: f64,
    },
}

impl DriveMotor {
    /// The drive data of a datasheet, with `reducer_inertia` (kg·m²) and `friction`.
    pub fn from_spec(spec: &MotorSpec, reducer_inertia: f64, friction: Friction) -> Self {
        let kt = spec.torque_constant();
        let (coulomb, viscous, source) = match friction {
            Friction::Datasheet => match (kt, spec.get(Field::NoLoadCurrent)) {
                (Some(kt), Some(i0)) => (
                    kt * i0,
                    0.0,
                    "Coulomb Kt·I0 from the datasheet's no-load current".to_string(),
                ),
                _ => (
                    0.0,
                    0.0,
                    "none: the datasheet gives no no-load current (or no Kt)".to_string(),
                ),
            },
            Friction::Zero => (0.0, 0.0, "none (set to zero)".to_string()),
            Friction::Given {
                coulomb_n_m,
                viscous_n_m_s,
            } => (
                coulomb_n_m,
                viscous_n_m_s,
                "given in the study file".to_string(),
            ),
        };
        DriveMotor {
            name: spec.name.clone(),
            torque_constant: kt,
            terminal_resistance: spec.get(Field::TerminalResistance),
            inductance: spec.get(Field::TerminalInductance),
            rotor_inertia: spec.get(Field::RotorInertia),
            reducer_inertia,
            coulomb_friction: coulomb,
            viscous_friction: viscous,
            friction_source: source,
            temperature_coefficient: COPPER_TEMPERATURE_COEFFICIENT,
        }
    }

    /// The datasheet fields among Kt, R, L and J this motor lacks, in that order.
    pub fn missing(&self) -> Vec<Field> {
        let mut m = Vec::new();
        if self.torque_constant.is_none() {
            m.push(Field::TorqueConstant);
        }
        if self.terminal_resistance.is_none() {
            m.push(Field::TerminalResistance);
        }
        if self.inductance.is_none() {
            m.push(Field::TerminalInductance);
        }
        if self.rotor_inertia.is_none() {
            m.push(Field::RotorInertia);
        }
        m
    }

    /// Total inertia at the motor shaft: rotor (0 if unknown) + reducer input (kg·m²).
    pub fn inertia(&self) -> f64 {
        self.rotor_inertia.unwrap_or(0.0) + self.reducer_inertia
    }

    /// Terminal resistance at winding temperature `t_k` (K), if known (Ω).
    pub fn resistance_at(&self, t_k: f64) -> Option<f64> {
        self.terminal_resistance
            .map(|r| r * (1.0 + self.temperature_coefficient * (t_k - DATASHEET_AMBIENT_K)))
    }

    fn check(&self) -> Result<(), DrivetrainError> {
        let positive = [
            ("motor.torque_constant (N m/A)", self.torque_constant),
            ("motor.terminal_resistance (ohm)", self.terminal_resistance),
        ];
        for (name, v) in positive {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(name, v, "must be positive and finite"));
                }
            }
        }
        let non_negative = [
            ("motor.terminal_inductance (H)", self.inductance),
            ("motor.rotor_inertia (kg m^2)", self.rotor_inertia),
            ("drive.reducer_inertia (kg m^2)", Some(self.reducer_inertia)),
            ("drive.coulomb_friction (N m)", Some(self.coulomb_friction)),
            (
                "drive.viscous_friction (N m s)",
                Some(self.viscous_friction),
            ),
        ];
        for (name, v) in non_negative {
            if let Some(v) = v {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(invalid(name, v, "must be zero or positive and finite"));
                }
            }
        }
        Ok(())
    }
}

/// The electrical side of a [`DriveCycle`], present when Kt and R are known.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Electrical {
    /// Winding temperature the resistance is taken at (K).
    pub winding_temperature_k: f64,
    /// Terminal resistance at that temperature (Ω).
    pub resistance_ohm: f64,
    /// Inductance used (H; 0 when the datasheet gives none, see [`DriveMotor::missing`]).
    pub inductance_h: f64,
    /// Current `i = τm/Kt` (A).
    pub current_a: Vec<f64>,
    /// `di/dt`, central difference on the periodic grid (A/s).
    pub current_rate_a_s: Vec<f64>,
    /// Terminal voltage `R i + L di/dt + Ke ωm` (V).
    pub voltage_v: Vec<f64>,
}

/// One stride of the drive on a uniform time grid (index `j` at `time_s[j]`; the stride
/// repeats with `period_s`). Cycle sample `k` of the schedule is grid point `k·substeps`.
///
/// Signs: the motor's positive sense is the chain's (see [`Drivetrain`]); the knee angle and
/// moment are flexion positive; powers are positive out of the battery / into the load.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriveCycle {
    /// Stride period (s).
    pub period_s: f64,
    /// Grid points per schedule sample interval.
    pub substeps: usize,
    /// Grid times (s).
    pub time_s: Vec<f64>,
    /// Crank angle, unwrapped (rad, linkage ground frame, counter-clockwise +).
    pub crank_rad: Vec<f64>,
    /// Crank speed (rad/s).
    pub crank_speed_rad_s: Vec<f64>,
    /// Knee angle `K(θ1)` (rad, flexion +).
    pub knee_rad: Vec<f64>,
    /// Knee speed `v·ω1` (rad/s).
    pub knee_speed_rad_s: Vec<f64>,
    /// Knee moment the drive applies (N·m, flexion +).
    pub knee_moment_n_m: Vec<f64>,
    /// Linkage velocity ratio `dK/dθ1` (1).
    pub velocity_ratio: Vec<f64>,
    /// Motor speed `G·ω1` (rad/s).
    pub motor_speed_rad_s: Vec<f64>,
    /// Motor acceleration `G·α1` (rad/s²).
    pub motor_accel_rad_s2: Vec<f64>,
    /// Load torque at the motor shaft through the chain's efficiencies (N·m).
    pub load_torque_n_m: Vec<f64>,
    /// Friction torque at the motor shaft (N·m).
    pub friction_torque_n_m: Vec<f64>,
    /// Motor (electromagnetic) torque `τ_L + J αm + τ_f` (N·m).
    pub motor_torque_n_m: Vec<f64>,
    /// Total inertia at the motor shaft (kg·m²).
    pub inertia_kg_m2: f64,
    /// The electrical side (`None` without Kt or R).
    pub electrical: Option<Electrical>,
}

/// Energies over a window of a [`DriveCycle`] (J). Positive: drawn from the supply, delivered
/// to the load, dissipated, stored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyTerms {
    /// Window length (s).
    pub duration_s: f64,
    /// ∫ u·i dt (J).
    pub electrical_j: f64,
    /// ∫ max(u·i, 0) dt: drawn from the supply (J).
    pub drawn_j: f64,
    /// ∫ max(−u·i, 0) dt: returned by the motor as a generator (J).
    pub regenerated_j: f64,
    /// ∫ R i² dt (J).
    pub copper_j: f64,
    /// ∫ τ_L ωm dt: mechanical work the motor shaft delivers into the reducer (J).
    pub shaft_j: f64,
    /// ∫ τ_f ωm dt: friction at the motor shaft (J).
    pub friction_j: f64,
    /// ∫ M q̇ dt: work done on the knee (J).
    pub knee_j: f64,
    /// Change of the rotor's kinetic energy ½ J ωm² over the window (J).
    pub kinetic_change_j: f64,
    /// Change of the magnetic energy ½ L i² over the window (J).
    pub magnetic_change_j: f64,
}

impl EnergyTerms {
    /// Electrical energy less every other term: zero up to the quadrature (J).
    pub fn balance_error_j(&self) -> f64 {
        self.electrical_j
            - self.copper_j
            - self.shaft_j
            - self.friction_j
            - self.kinetic_change_j
            - self.magnetic_change_j
    }

    /// Energy from the battery: drawn less `regen_efficiency` × regenerated (J).
    pub fn battery_j(&self, regen_efficiency: f64) -> f64 {
        self.drawn_j - regen_efficiency * self.regenerated_j
    }
}

/// The cubic Hermite piece on one knot interval at fraction `s` ∈ [0, 1]: (θ, ω, α).
fn hermite(t0: f64, w0: f64, t1: f64, w1: f64, h: f64, s: f64) -> (f64, f64, f64) {
    let (s2, s3) = (s * s, s * s * s);
    let th = (2.0 * s3 - 3.0 * s2 + 1.0) * t0
        + (s3 - 2.0 * s2 + s) * h * w0
        + (-2.0 * s3 + 3.0 * s2) * t1
        + (s3 - s2) * h * w1;
    let d = ((6.0 * s2 - 6.0 * s) * t0
        + (3.0 * s2 - 4.0 * s + 1.0) * h * w0
        + (-6.0 * s2 + 6.0 * s) * t1
        + (3.0 * s2 - 2.0 * s) * h * w1)
        / h;
    let dd = ((12.0 * s - 6.0) * t0
        + (6.0 * s - 4.0) * h * w0
        + (-12.0 * s + 6.0) * t1
        + (6.0 * s - 2.0) * h * w1)
        / (h * h);
    (th, d, dd)
}

/// Crank angle, speed and acceleration on the uniform grid of `substeps` points per schedule
/// interval (the schedule's samples must be equally spaced).
fn crank_grid(
    sched: &CrankSchedule,
    substeps: usize,
) -> Result<(Vec<f64>, [Vec<f64>; 3]), DrivetrainError> {
    let n = sched.time_s.len();
    let h = sched.period_s / n as f64;
    let uniform = sched
        .time_s
        .iter()
        .enumerate()
        .all(|(k, t)| (t - sched.time_s[0] - k as f64 * h).abs() <= 1e-9 * sched.period_s);
    if !uniform {
        return Err(invalid(
            "schedule.time_s",
            format!("{n} samples"),
            "the drive cycle needs equally spaced schedule samples",
        ));
    }
    let wrap = std::f64::consts::TAU * sched.turns as f64;
    let m = substeps;
    let mut time = Vec::with_capacity(n * m);
    let mut out = [
        Vec::with_capacity(n * m),
        Vec::with_capacity(n * m),
        Vec::with_capacity(n * m),
    ];
    for k in 0..n {
        let (t0, w0) = (sched.theta1_rad[k], sched.omega1_rad_s[k]);
        let (t1, w1) = if k + 1 < n {
            (sched.theta1_rad[k + 1], sched.omega1_rad_s[k + 1])
        } else {
            (sched.theta1_rad[0] + wrap, sched.omega1_rad_s[0])
        };
        for j in 0..m {
            let s = j as f64 / m as f64;
            let (th, w, a) = hermite(t0, w0, t1, w1, h, s);
            time.push(sched.time_s[0] + (k as f64 + s) * h);
            out[0].push(th);
            out[1].push(w);
            out[2].push(a);
        }
    }
    Ok((time, out))
}

/// The drive over one stride: `dt` (its fixed ratios and efficiencies), the knee linkage `kl`
/// following `sched`, the knee moment `moment(phase)` (N·m, flexion +, phase = t/T in [0, 1)),
/// the motor `motor` with its resistance at winding temperature `winding_k` (K), on a grid of
/// `substeps` (≥ 1) points per schedule interval.
///
/// # Errors
/// [`DrivetrainError::InvalidParameter`] for bad motor values, `substeps` 0 or above 1000,
/// unequally spaced schedule samples, or a grid point where the linkage does not assemble or
/// sits at an input dead point (the schedule should never put it there).
pub fn drive_cycle(
    dt: &Drivetrain,
    kl: &KneeLinkage,
    sched: &CrankSchedule,
    moment: &dyn Fn(f64) -> f64,
    motor: &DriveMotor,
    winding_k: f64,
    substeps: usize,
) -> Result<DriveCycle, DrivetrainError> {
    motor.check()?;
    if !(1..=1000).contains(&substeps) {
        return Err(invalid("drive.substeps", substeps, "give 1 to 1000"));
    }
    let (time, [crank, omega1, alpha1]) = crank_grid(sched, substeps)?;
    let g_fixed = dt.fixed_ratio();
    let (eta_d, eta_b) = (dt.driving_efficiency(), dt.back_driving_efficiency());
    let inertia = motor.inertia();
    let len = time.len();
    let mut c = DriveCycle {
        period_s: sched.period_s,
        substeps,
        knee_rad: Vec::with_capacity(len),
        knee_speed_rad_s: Vec::with_capacity(len),
        knee_moment_n_m: Vec::with_capacity(len),
        velocity_ratio: Vec::with_capacity(len),
        motor_speed_rad_s: Vec::with_capacity(len),
        motor_accel_rad_s2: Vec::with_capacity(len),
        load_torque_n_m: Vec::with_capacity(len),
        friction_torque_n_m: Vec::with_capacity(len),
        motor_torque_n_m: Vec::with_capacity(len),
        inertia_kg_m2: inertia,
        electrical: None,
        time_s: time,
        crank_rad: crank,
        crank_speed_rad_s: omega1,
    };
    for (j, &a1) in alpha1.iter().enumerate() {
        let th = c.crank_rad[j];
        let st = kl.state(th).ok_or_else(|| {
            invalid(
                "schedule",
                format!("crank at {th} rad"),
                "the linkage does not assemble on the schedule",
            )
        })?;
        let v = st.velocity_ratio.ok_or_else(|| {
            invalid(
                "schedule",
                format!("crank at {th} rad"),
                "the schedule passes an input dead point",
            )
        })?;
        let w1 = c.crank_speed_rad_s[j];
        let m = moment(((c.time_s[j] - c.time_s[0]) / sched.period_s).rem_euclid(1.0));
        if !m.is_finite() {
            return Err(invalid("knee moment (N m)", m, "must be finite"));
        }
        let wm = g_fixed * w1;
        let am = g_fixed * a1;
        let g = v / g_fixed;
        let knee_power = m * v * w1;
        let load = if knee_power >= 0.0 {
            g * m / eta_d
        } else {
            g * m * eta_b
        };
        let friction = motor.coulomb_friction * sign(wm) + motor.viscous_friction * wm;
        c.knee_rad.push(st.knee_angle);
        c.knee_speed_rad_s.push(v * w1);
        c.knee_moment_n_m.push(m);
        c.velocity_ratio.push(v);
        c.motor_speed_rad_s.push(wm);
        c.motor_accel_rad_s2.push(am);
        c.load_torque_n_m.push(load);
        c.friction_torque_n_m.push(friction);
        c.motor_torque_n_m.push(load + inertia * am + friction);
    }
    c.electrical = electrical(&c, motor, winding_k);
    Ok(c)
}

/// `sgn(x)` with `sgn(0) = 0`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The electrical side at winding temperature `winding_k` (K), if Kt and R are known.
fn electrical(c: &DriveCycle, motor: &DriveMotor, winding_k: f64) -> Option<Electrical> {
    let kt = motor.torque_constant?;
    let r = motor.resistance_at(winding_k)?;
    let l = motor.inductance.unwrap_or(0.0);
    let n = c.time_s.len();
    let h = c.period_s / n as f64;
    let current: Vec<f64> = c.motor_torque_n_m.iter().map(|t| t / kt).collect();
    let rate: Vec<f64> = (0..n)
        .map(|j| (current[(j + 1) % n] - current[(j + n - 1) % n]) / (2.0 * h))
        .collect();
    let voltage = (0..n)
        .map(|j| r * current[j] + l * rate[j] + kt * c.motor_speed_rad_s[j])
        .collect();
    Some(Electrical {
        winding_temperature_k: winding_k,
        resistance_ohm: r,
        inductance_h: l,
        current_a: current,
        current_rate_a_s: rate,
        voltage_v: voltage,
    })
}

impl DriveCycle {
    /// Grid points in the stride.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// `true` for an empty grid (never for a built cycle).
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Grid step (s).
    pub fn step_s(&self) -> f64 {
        self.period_s / self.len() as f64
    }

    /// The same cycle with the resistance taken at winding temperature `winding_k` (K).
    pub fn at_winding_temperature(mut self, motor: &DriveMotor, winding_k: f64) -> Self {
        self.electrical = electrical(&self, motor, winding_k);
        self
    }

    /// Electrical power `u·i` at grid point `j` (W), if the cycle has an electrical side.
    pub fn electrical_power_w(&self, j: usize) -> Option<f64> {
        self.electrical
            .as_ref()
            .map(|e| e.voltage_v[j] * e.current_a[j])
    }

    /// Energies over the grid window from point `from` to point `to` (`to` may exceed the
    /// stride's length: indices wrap, so `(0, len)` is one whole stride). Without an electrical
    /// side the electrical, copper and magnetic terms are 0.
    ///
    /// # Panics
    /// Never for `from ≤ to`; an empty window (`from == to`) gives zeros.
    pub fn energy(&self, from: usize, to: usize) -> EnergyTerms {
        let n = self.len();
        let h = self.step_s();
        let e = self.electrical.as_ref();
        let at = |j: usize| j % n;
        let power = |j: usize| {
            let j = at(j);
            let wm = self.motor_speed_rad_s[j];
            let (el, cu) = e.map_or((0.0, 0.0), |e| {
                let i = e.current_a[j];
                (e.voltage_v[j] * i, e.resistance_ohm * i * i)
            });
            [
                el,
                el.max(0.0),
                (-el).max(0.0),
                cu,
                self.load_torque_n_m[j] * wm,
                self.friction_torque_n_m[j] * wm,
                self.knee_moment_n_m[j] * self.knee_speed_rad_s[j],
            ]
        };
        let mut sum = [0.0; 7];
        for j in from..to {
            let (a, b) = (power(j), power(j + 1));
            for (s, (x, y)) in sum.iter_mut().zip(a.iter().zip(&b)) {
                *s += 0.5 * h * (x + y);
            }
        }
        let kinetic = |j: usize| 0.5 * self.inertia_kg_m2 * self.motor_speed_rad_s[at(j)].powi(2);
        let magnetic =
            |j: usize| e.map_or(0.0, |e| 0.5 * e.inductance_h * e.current_a[at(j)].powi(2));
        EnergyTerms {
            duration_s: (to - from) as f64 * h,
            electrical_j: sum[0],
            drawn_j: sum[1],
            regenerated_j: sum[2],
            copper_j: sum[3],
            shaft_j: sum[4],
            friction_j: sum[5],
            knee_j: sum[6],
            kinetic_change_j: kinetic(to) - kinetic(from),
            magnetic_change_j: magnetic(to) - magnetic(from),
        }
    }

    /// Energies over one whole stride.
    pub fn stride_energy(&self) -> EnergyTerms {
        self.energy(0, self.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanism::fourbar::schedule::{ScheduleOptions, schedule};
    use crate::mechanism::fourbar::{Branch, Flexion, FourBar, KneeLink, KneeMap};

    /// Seed 000's Table 5 crank-rocker, knee on the coupler, flexion clockwise.
    fn linkage() -> KneeLinkage {
        let fb = FourBar::al_kouzbary_2022();
        let zero = fb.pose(0.0, Branch::Plus).assembly().unwrap().theta2;
        let map = KneeMap {
            link: KneeLink::Coupler,
            zero,
            flexion: Flexion::Cw,
        };
        KneeLinkage::new(fb, Branch::Plus, map).unwrap()
    }

    /// A smooth gait-like knee curve inside the linkage's swing, 100 samples over 1.1 s, and
    /// its schedule.
    fn setup() -> (KneeLinkage, CrankSchedule) {
        let kl = linkage();
        let sw = kl.swings(crate::mechanism::fourbar::knee::Output::Knee)[0];
        let (lo, hi) = (sw.min, sw.max);
        let n = 100;
        let period = 1.1;
        let time: Vec<f64> = (0..n).map(|k| period * k as f64 / n as f64).collect();
        let q: Vec<f64> = time
            .iter()
            .map(|t| {
                let p = std::f64::consts::TAU * t / period;
                let u = 0.5 - 0.5 * (p.cos() * 0.8 + (2.0 * p).sin() * 0.2);
                lo + 0.05 * (hi - lo) + 0.9 * (hi - lo) * u
            })
            .collect();
        let s = schedule(&kl, &time, &q, period, &ScheduleOptions::default()).unwrap();
        (kl, s)
    }

    fn motor() -> DriveMotor {
        DriveMotor {
            name: "test".into(),
            torque_constant: Some(0.0217),
            terminal_resistance: Some(0.2),
            inductance: Some(3e-5),
            rotor_inertia: Some(3.3e-6),
            reducer_inertia: 1e-6,
            coulomb_friction: 0.004,
            viscous_friction: 2e-6,
            friction_source: "test".into(),
            temperature_coefficient: COPPER_TEMPERATURE_COEFFICIENT,
        }
    }

    fn moment(p: f64) -> f64 {
        // A knee-moment-like curve (N·m): extensor in loading response, flexor late stance.
        -60.0 * (std::f64::consts::TAU * p).sin() + 25.0 * (2.0 * std::f64::consts::TAU * p).cos()
    }

    #[test]
    fn the_grid_passes_through_the_schedule_with_its_acceleration() {
        let (kl, s) = setup();
        let dt = Drivetrain::al_kouzbary_2022();
        let c = drive_cycle(&dt, &kl, &s, &moment, &motor(), DATASHEET_AMBIENT_K, 8).unwrap();
        assert_eq!(c.len(), 800);
        for k in 0..s.time_s.len() {
            let j = 8 * k;
            assert_eq!(c.crank_rad[j], s.theta1_rad[k]);
            assert!((c.knee_rad[j] - s.knee_rad[k]).abs() < 1e-9);
            // The Hermite pieces' acceleration at the knots is the spline's (C² holds).
            let a = c.motor_accel_rad_s2[j] / dt.fixed_ratio();
            assert!(
                (a - s.alpha1_rad_s2[k]).abs() <= 1e-6 * (1.0 + s.alpha1_rad_s2[k].abs()),
                "{a} vs {}",
                s.alpha1_rad_s2[k]
            );
        }
    }

    #[test]
    fn motor_torque_by_hand_at_one_point() {
        let (kl, s) = setup();
        let dt = Drivetrain::al_kouzbary_2022();
        let m = motor();
        let c = drive_cycle(&dt, &kl, &s, &moment, &m, DATASHEET_AMBIENT_K, 4).unwrap();
        let j = 37;
        // By hand: the crank at the grid point, the velocity ratio, the chain −12 × 4.
        let st = kl.state(c.crank_rad[j]).unwrap();
        let v = st.velocity_ratio.unwrap();
        let w1 = c.crank_speed_rad_s[j];
        let mk = moment(c.time_s[j] / s.period_s);
        let g = v / (-12.0 * 4.0);
        let eta = if mk * v * w1 >= 0.0 {
            1.0 / (0.98 * 0.89 * 0.95)
        } else {
            0.98 * 0.89 * 0.95
        };
        let wm = -48.0 * w1;
        let tau = g * mk * eta
            + (3.3e-6 + 1e-6) * c.motor_accel_rad_s2[j]
            + 0.004 * wm.signum()
            + 2e-6 * wm;
        assert!((c.motor_torque_n_m[j] - tau).abs() < 1e-12);
        let e = c.electrical.as_ref().unwrap();
        let u = 0.2 * tau / 0.0217 + 3e-5 * e.current_rate_a_s[j] + 0.0217 * wm;
        assert!((e.voltage_v[j] - u).abs() < 1e-9);
    }

    #[test]
    fn energy_balances_over_a_stride_and_over_a_window() {
        let (kl, s) = setup();
        let dt = Drivetrain::al_kouzbary_2022();
        let c = drive_cycle(&dt, &kl, &s, &moment, &motor(), DATASHEET_AMBIENT_K, 40).unwrap();
        let e = c.stride_energy();
        assert!(e.electrical_j > 1.0, "{e:?}");
        // Periodic: the stored terms vanish, electrical = copper + shaft + friction.
        assert_eq!(e.kinetic_change_j, 0.0);
        assert_eq!(e.magnetic_change_j, 0.0);
        let scale = e.drawn_j + e.regenerated_j;
        assert!(e.balance_error_j().abs() < 1e-6 * scale, "{e:?}");
        // A window that starts and ends mid-motion: the stored terms no longer vanish.
        let n = c.len();
        let w = c.energy(n / 7, n / 7 + 2 * n / 5);
        assert!(w.kinetic_change_j.abs() > 1e-6, "{w:?}");
        assert!(
            w.balance_error_j().abs() < 1e-6 * (w.drawn_j + w.regenerated_j),
            "{w:?}"
        );
        // Drawn − regenerated = net electrical; the knee's work over a stride is what the
        // moment curve and the knee path give, independent of the motor.
        assert!((e.drawn_j - e.regenerated_j - e.electrical_j).abs() < 1e-9 * scale);
        let r = c
            .clone()
            .at_winding_temperature(&motor(), DATASHEET_AMBIENT_K + 80.0);
        let er = r.stride_energy();
        assert!((er.copper_j / e.copper_j - (1.0 + 0.00393 * 80.0)).abs() < 1e-12);
        assert_eq!(er.shaft_j, e.shaft_j);
    }

    #[test]
    fn bad_settings_are_input_errors() {
        let (kl, s) = setup();
        let dt = Drivetrain::al_kouzbary_2022();
        let mut m = motor();
        let e = drive_cycle(&dt, &kl, &s, &moment, &m, DATASHEET_AMBIENT_K, 0).unwrap_err();
        assert!(e.to_string().contains("drive.substeps"), "{e}");
        m.torque_constant = Some(-1.0);
        let e = drive_cycle(&dt, &kl, &s, &moment, &m, DATASHEET_AMBIENT_K, 4).unwrap_err();
        assert!(
            e.is_input_error() && e.to_string().contains("torque_constant"),
            "{e}"
        );
        let nan = |_p: f64| f64::NAN;
        let e = drive_cycle(&dt, &kl, &s, &nan, &motor(), DATASHEET_AMBIENT_K, 4).unwrap_err();
        assert!(e.to_string().contains("knee moment"), "{e}");
    }
}
