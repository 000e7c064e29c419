//! Brushed DC motor and gearbox (seed 001, Section 6, Figs 6–7, Table 5: seed001.table5,
//! seed001.fig7). The printed values are `crate::papers::ege_kucuk_2023::motor`'s.
//!
//! The armature circuit and the rotor obey
//!
//! ```text
//! La di/dt = v − Ra i − Ke ω_m          (armature: voltage v, current i)
//! Jm dω_m/dt = Kt i − τ_load / (gb η)   (rotor: speed ω_m, load τ_load at the joint)
//! θ = θ_m / gb                          (joint angle from the motor angle)
//! ```
//!
//! with rotor inertia `Jm` (kg·m²), armature resistance `Ra` (Ω) and inductance `La` (H),
//! torque constant `Kt` (the paper's `Km`, N·m/A), back-EMF constant `Ke` (the paper's `Kb`,
//! V·s/rad), supply voltage `Va` (V), gear ratio `gb` (motor speed / joint speed) and gearbox
//! efficiency `η` (applied to the load the motor sees, in both directions; the paper gives
//! none, so the presets use η = 1).
//!
//! ## Table 5 and its two doubtful values (ERRATA.md, "Trajectory, motor, stiffness, battery")
//! * `Km = 29.3e-3 N·m/A` but `Kb = 1.18e-2 V·s/rad`. For a motor in SI the two are the same
//!   number (the power spent against the back-EMF, `Ke ω i`, *is* the electromagnetic power on
//!   the shaft, `Kt i ω`); with `Kb ≠ Km` the motor creates 29.3/11.8 = 2.48 times more shaft
//!   work than it draws for it, and no energy balance closes. The default preset
//!   [`DcMotor::ege_kucuk_2023`] therefore uses `Ke = Kt = Km = 29.3e-3` (SI);
//!   [`DcMotor::ege_kucuk_2023_printed`] keeps Table 5 exactly as printed and
//!   [`DcMotor::ege_kucuk_2023_printed_kb`] keeps the printed `Kb` with La read as 0.121 mH
//!   (the paper's constants at a trackable inductance, to show what `Kb ≠ Km` does). The
//!   catalog's consistency check flags the printed pair (`limbkit motor check
//!   ege_kucuk_2023_printed`: `Kt = 1/Kv` fails by +148 %).
//! * `La = 0.121 H` gives an electrical time constant `La/Ra = 0.35 s`, implausible for a motor
//!   with `Ra = 0.346 Ω` (0.121 mH, i.e. 0.35 ms, is what such a motor has). It also makes
//!   tracking impossible: the closed-loop characteristic polynomial under a PID,
//!   `La Jm s⁴ + Ra Jm s³ + Kt (Ke + Kd') s² + Kt Kp' s + Kt Ki'` (gains per motor radian), has
//!   its two leading coefficients fixed by the motor, so the poles of any PID sum to
//!   `−Ra/La = −2.86 s⁻¹` whatever the gains: at least one of the four has a real part of
//!   −0.71 s⁻¹ or slower (a time constant of 1.4 s or more, against a 2.52 s cycle); and from
//!   rest with `i = 0` the current can rise at most at `Va/La = 24/0.121 ≈ 198 A/s`, while
//!   the load at the start of the seed-001 cycle needs several amperes within milliseconds.
//!   In limbkit's load-disturbance simulation (`tests/leg.rs`) the default gains make that
//!   loop unstable, and every stable gain set of a grid leaves joints 1–2 more than 0.5 rad
//!   off the trajectory, against the paper's ~5e-3 rad. [`DcMotor::ege_kucuk_2023`] therefore
//!   reads La as 0.121 mH (and says so in its name and in reports);
//!   [`DcMotor::ege_kucuk_2023_printed`] keeps 0.121 H.
//!
//! ## Catalog motors
//! [`DcMotor::from_catalog`] makes the model of any catalog motor
//! ([`crate::actuator::catalog`]): `Jm`, phase-to-phase `R` and `L`, `Kt`, `Ke = 1/Kv` (or `Kt`
//! when `Kv` is not printed), the nominal voltage as `Va`, and its continuous and peak torque
//! ratings. A brushless motor under six-step commutation is modelled by its phase-to-phase
//! values as a DC motor (limbkit's approximation; the drive's commutation losses are left out).

use serde::Serialize;

use super::catalog::{Field, MotorError, MotorSpec};
use super::error::ActuatorError;
use crate::papers::ege_kucuk_2023::motor as table5;

/// A brushed DC motor (SI units, motor side of the gearbox).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DcMotor {
    /// Rotor inertia `Jm` (kg·m²).
    pub rotor_inertia_kg_m2: f64,
    /// Armature resistance `Ra` (Ω).
    pub resistance_ohm: f64,
    /// Armature inductance `La` (H).
    pub inductance_h: f64,
    /// Torque constant `Kt` (seed 001's `Km`, N·m/A).
    pub torque_constant_n_m_per_a: f64,
    /// Back-EMF constant `Ke` (seed 001's `Kb`, V·s/rad); equal to `Kt` in SI for a motor that
    /// conserves energy.
    pub back_emf_constant_v_s_per_rad: f64,
    /// Supply (armature) voltage limit `Va` (V): the controller output is clamped to ±Va.
    pub supply_voltage_v: f64,
    /// Rated continuous torque at the motor shaft (N·m), if known (the design space's RMS
    /// current limit is this / `Kt`; not enforced by a simulation).
    pub continuous_torque_n_m: Option<f64>,
    /// Peak torque at the motor shaft (N·m), if known (the design space's torque limit; not
    /// enforced by a simulation).
    pub peak_torque_n_m: Option<f64>,
}

/// A gearbox between motor and joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Gearbox {
    /// Gear ratio `gb` = motor speed / joint speed (> 0).
    pub ratio: f64,
    /// Efficiency `η` in (0, 1]: the motor sees the joint load divided by `gb·η`.
    pub efficiency: f64,
}

/// The motor presets limbkit knows, by name.
pub const MOTOR_PRESETS: [&str; 3] = [
    "ege_kucuk_2023",
    "ege_kucuk_2023_printed",
    "ege_kucuk_2023_printed_kb",
];

fn check(field: &str, v: f64, ok: bool, reason: &str) -> Result<(), ActuatorError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(ActuatorError::Parameter {
            field: field.to_string(),
            value: format!("{v}"),
            reason: reason.to_string(),
        })
    }
}

impl DcMotor {
    /// Seed 001 Table 5 made consistent: the armature inductance read as **0.121 mH** (printed:
    /// 0.121 H) and `Ke = Kt = Km = 29.3e-3` in SI (printed `Kb`: 11.8e-3 V·s/rad; module
    /// documentation). No torque ratings (Table 5 gives none; seed001.table5).
    pub fn ege_kucuk_2023() -> Self {
        Self {
            back_emf_constant_v_s_per_rad: table5::TORQUE_CONSTANT,
            ..Self::ege_kucuk_2023_printed_kb()
        }
    }

    /// Seed 001 Table 5 with La read as 0.121 mH but the printed `Kb = 1.18e-2 V·s/rad ≠ Km`:
    /// the paper's constants at a trackable inductance. Its energy balance does not close: the
    /// back-EMF energy is `Kb/Km = 0.40` of the shaft work (seed001.table5).
    pub fn ege_kucuk_2023_printed_kb() -> Self {
        Self {
            // The printed "0.121 Henry" read as millihenry (ERRATA.md).
            inductance_h: table5::INDUCTANCE_PRINTED * 1e-3,
            ..Self::ege_kucuk_2023_printed()
        }
    }

    /// Seed 001 Table 5 exactly as printed: Jm = 96.6e-7 kg·m², Ra = 0.346 Ω, La = 0.121 H,
    /// Km = 29.3e-3 N·m/A, Kb = 1.18e-2 V·s/rad, Va = 24 V. With this La no ±24 V controller
    /// tracks the seed-001 trajectory, and with `Kb ≠ Km` no energy balance closes (module
    /// documentation; seed001.table5).
    pub fn ege_kucuk_2023_printed() -> Self {
        Self {
            rotor_inertia_kg_m2: table5::ROTOR_INERTIA,
            resistance_ohm: table5::RESISTANCE,
            inductance_h: table5::INDUCTANCE_PRINTED,
            torque_constant_n_m_per_a: table5::TORQUE_CONSTANT,
            back_emf_constant_v_s_per_rad: table5::BACK_EMF_CONSTANT,
            supply_voltage_v: table5::SUPPLY_VOLTAGE,
            continuous_torque_n_m: None,
            peak_torque_n_m: None,
        }
    }

    /// The DC-motor model of a catalog motor (module documentation): `Jm`, `R` (25 °C, phase
    /// to phase), `L`, `Kt`, `Ke = 1/Kv` (`Kt` if `Kv` is not printed), `Va` = the nominal
    /// voltage, the continuous torque and the torque limit ([`MotorSpec::torque_limit`]: rated
    /// peak, else `Kt` × peak current, else the stall torque).
    ///
    /// # Errors
    /// [`MotorError::Missing`] naming the values the datasheet lacks.
    pub fn from_catalog(spec: &MotorSpec) -> Result<Self, MotorError> {
        let need = [
            Field::RotorInertia,
            Field::TerminalResistance,
            Field::TerminalInductance,
            Field::NominalVoltage,
        ];
        let mut missing: Vec<String> = spec
            .missing(&need)
            .iter()
            .map(|f| f.key().to_string())
            .collect();
        let kt = spec.torque_constant();
        if kt.is_none() {
            missing.push("torque_constant (or speed_constant)".into());
        }
        let (Some(jm), Some(r), Some(l), Some(v), Some(kt)) = (
            spec.get(Field::RotorInertia),
            spec.get(Field::TerminalResistance),
            spec.get(Field::TerminalInductance),
            spec.get(Field::NominalVoltage),
            kt,
        ) else {
            return Err(MotorError::Missing {
                motor: spec.id.clone(),
                fields: missing,
                purpose: "the DC-motor model of the leg study needs Jm, R, L, Kt and the voltage"
                    .into(),
            });
        };
        Ok(Self {
            rotor_inertia_kg_m2: jm,
            resistance_ohm: r,
            inductance_h: l,
            torque_constant_n_m_per_a: kt,
            back_emf_constant_v_s_per_rad: spec.speed_constant().map_or(kt, |kv| 1.0 / kv),
            supply_voltage_v: v,
            continuous_torque_n_m: spec.continuous_torque(),
            peak_torque_n_m: spec.torque_limit(),
        })
    }

    /// The preset called `name` (see [`MOTOR_PRESETS`]).
    ///
    /// # Errors
    /// [`ActuatorError::UnknownPreset`].
    pub fn preset(name: &str) -> Result<Self, ActuatorError> {
        match name {
            "ege_kucuk_2023" => Ok(Self::ege_kucuk_2023()),
            "ege_kucuk_2023_printed" => Ok(Self::ege_kucuk_2023_printed()),
            "ege_kucuk_2023_printed_kb" => Ok(Self::ege_kucuk_2023_printed_kb()),
            _ => Err(ActuatorError::UnknownPreset {
                name: name.to_string(),
                known: MOTOR_PRESETS.join(", "),
            }),
        }
    }

    /// Checks every parameter: Jm, Ra, La, Km, Kb and Va finite and positive, torque ratings
    /// (if given) positive. `what` prefixes the field names in errors (`motor[0]`).
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`] naming the first bad field.
    pub fn validate(&self, what: &str) -> Result<(), ActuatorError> {
        let f = |name: &str| format!("{what}.{name}");
        check(
            &f("rotor_inertia"),
            self.rotor_inertia_kg_m2,
            self.rotor_inertia_kg_m2 > 0.0,
            "must be a positive inertia (kg m^2)",
        )?;
        check(
            &f("resistance"),
            self.resistance_ohm,
            self.resistance_ohm > 0.0,
            "must be a positive resistance (ohm)",
        )?;
        check(
            &f("inductance"),
            self.inductance_h,
            self.inductance_h > 0.0,
            "must be a positive inductance (H)",
        )?;
        check(
            &f("torque_constant"),
            self.torque_constant_n_m_per_a,
            self.torque_constant_n_m_per_a > 0.0,
            "must be positive (N m/A)",
        )?;
        check(
            &f("back_emf_constant"),
            self.back_emf_constant_v_s_per_rad,
            self.back_emf_constant_v_s_per_rad > 0.0,
            "must be positive (V s/rad)",
        )?;
        check(
            &f("supply_voltage"),
            self.supply_voltage_v,
            self.supply_voltage_v > 0.0,
            "must be a positive voltage",
        )?;
        for (name, v) in [
            ("continuous_torque", self.continuous_torque_n_m),
            ("peak_torque", self.peak_torque_n_m),
        ] {
            if let Some(v) = v {
                check(&f(name), v, v > 0.0, "must be a positive torque")?;
            }
        }
        Ok(())
    }

    /// Electrical time constant `La/Ra` (s).
    pub fn electrical_time_constant_s(&self) -> f64 {
        self.inductance_h / self.resistance_ohm
    }

    /// Largest current slew from rest, `Va/La` (A/s): how fast the current can rise from i = 0
    /// at ω = 0 with the full supply voltage applied.
    pub fn max_current_slew_a_per_s(&self) -> f64 {
        self.supply_voltage_v / self.inductance_h
    }

    /// Sum of the closed-loop poles of this motor (rotor inertia only) under any PID (s⁻¹):
    /// `−Ra/La`. The characteristic polynomial `La Jm s⁴ + Ra Jm s³ + Km (Kb + Kd') s² +
    /// Km Kp' s + Km Ki'` (gains per motor radian) has its two leading coefficients fixed by the
    /// motor, and the roots sum to minus their ratio.
    pub fn closed_loop_pole_sum_per_s(&self) -> f64 {
        -self.resistance_ohm / self.inductance_h
    }

    /// Stall current at the supply voltage, `Va/Ra` (A).
    pub fn stall_current_a(&self) -> f64 {
        self.supply_voltage_v / self.resistance_ohm
    }

    /// Relative mismatch of the back-EMF and torque constants, `(Ke − Kt)/Kt` (1; 0 for a
    /// motor that conserves energy, −0.597 for Table 5 as printed).
    pub fn back_emf_mismatch(&self) -> f64 {
        (self.back_emf_constant_v_s_per_rad - self.torque_constant_n_m_per_a)
            / self.torque_constant_n_m_per_a
    }

    /// The largest motor speed at which the supply can still drive current `i` (A) into the
    /// winding, `(Va − Ra |i|)/Ke` (rad/s at the motor; the no-load speed for `i = 0`; 0 if
    /// the resistive drop alone exceeds `Va`).
    pub fn voltage_limited_speed_rad_s(&self, i: f64) -> f64 {
        ((self.supply_voltage_v - self.resistance_ohm * i.abs())
            / self.back_emf_constant_v_s_per_rad)
            .max(0.0)
    }

    /// Continuous current rating `τ_cont/Kt` (A), if the continuous torque is known.
    pub fn continuous_current_a(&self) -> Option<f64> {
        self.continuous_torque_n_m
            .map(|t| t / self.torque_constant_n_m_per_a)
    }
}

impl Gearbox {
    /// Seed 001's gearbox: 15:1, no efficiency given (η = 1; seed001.table5).
    pub fn ege_kucuk_2023() -> Self {
        Self {
            ratio: table5::GEAR_RATIO,
            efficiency: 1.0,
        }
    }

    /// Checks `ratio > 0` and `0 < efficiency ≤ 1`.
    ///
    /// # Errors
    /// [`ActuatorError::Parameter`].
    pub fn validate(&self, what: &str) -> Result<(), ActuatorError> {
        check(
            &format!("{what}.gear_ratio"),
            self.ratio,
            self.ratio > 0.0,
            "must be positive (motor speed / joint speed)",
        )?;
        check(
            &format!("{what}.gear_efficiency"),
            self.efficiency,
            self.efficiency > 0.0 && self.efficiency <= 1.0,
            "must lie in (0, 1]",
        )
    }

    /// Rotor inertia reflected to the joint, `gb² Jm` (kg·m²).
    pub fn reflected_inertia(&self, motor: &DcMotor) -> f64 {
        self.ratio * self.ratio * motor.rotor_inertia_kg_m2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table5_and_the_two_readings_of_la() {
        let p = DcMotor::ege_kucuk_2023_printed();
        assert_eq!(p.rotor_inertia_kg_m2, 9.66e-6);
        assert_eq!(p.inductance_h, 0.121);
        let d = DcMotor::ege_kucuk_2023();
        assert_eq!(d.inductance_h, 1.21e-4);
        assert_eq!(d.resistance_ohm, p.resistance_ohm);
        // The default preset conserves energy (Ke = Kt in SI); the printed pair does not.
        assert_eq!(d.torque_constant_n_m_per_a, d.back_emf_constant_v_s_per_rad);
        assert_eq!(d.back_emf_mismatch(), 0.0);
        assert_eq!(p.back_emf_constant_v_s_per_rad, 1.18e-2);
        assert!((p.back_emf_mismatch() - (11.8 / 29.3 - 1.0)).abs() < 1e-12);
        let k = DcMotor::ege_kucuk_2023_printed_kb();
        assert_eq!(
            (k.inductance_h, k.back_emf_constant_v_s_per_rad),
            (1.21e-4, 1.18e-2)
        );
        assert_eq!(DcMotor::preset("ege_kucuk_2023_printed_kb").unwrap(), k);
        // No-load speed 24 V / 29.3e-3 V·s/rad = 819.1 rad/s; with 10 A, (24 − 3.46)/29.3e-3.
        assert!((d.voltage_limited_speed_rad_s(0.0) - 819.11).abs() < 0.01);
        assert!((d.voltage_limited_speed_rad_s(-10.0) - 701.02).abs() < 0.01);
        assert_eq!(d.voltage_limited_speed_rad_s(100.0), 0.0);
        // ERRATA: 0.121 H / 0.346 Ω = 0.35 s; poles sum to −2.86 s⁻¹; 24 V / 0.121 H = 198 A/s.
        assert!((p.electrical_time_constant_s() - 0.3497).abs() < 1e-4);
        assert!((p.closed_loop_pole_sum_per_s() + 2.8595).abs() < 1e-4);
        assert!((p.max_current_slew_a_per_s() - 198.35).abs() < 0.01);
        assert!((d.electrical_time_constant_s() - 3.497e-4).abs() < 1e-7);
        assert_eq!(DcMotor::preset("ege_kucuk_2023").unwrap(), d);
        assert!(DcMotor::preset("maxon").is_err());
        let g = Gearbox::ege_kucuk_2023();
        assert!((g.reflected_inertia(&d) - 225.0 * 9.66e-6).abs() < 1e-15);
    }

    #[test]
    fn catalog_table5_files_give_the_presets() {
        // The two Table 5 motor files of the catalog, read through their units, are the
        // presets built from the papers' constants (to round-off of the unit conversions).
        for (name, preset) in [
            ("ege_kucuk_2023", DcMotor::ege_kucuk_2023()),
            ("ege_kucuk_2023_printed", DcMotor::ege_kucuk_2023_printed()),
        ] {
            let m =
                DcMotor::from_catalog(&crate::actuator::catalog::by_name(name).unwrap()).unwrap();
            let pairs = [
                (m.rotor_inertia_kg_m2, preset.rotor_inertia_kg_m2),
                (m.resistance_ohm, preset.resistance_ohm),
                (m.inductance_h, preset.inductance_h),
                (
                    m.torque_constant_n_m_per_a,
                    preset.torque_constant_n_m_per_a,
                ),
                (
                    m.back_emf_constant_v_s_per_rad,
                    preset.back_emf_constant_v_s_per_rad,
                ),
                (m.supply_voltage_v, preset.supply_voltage_v),
            ];
            for (a, b) in pairs {
                assert!((a - b).abs() <= 1e-12 * b.abs(), "{name}: {a} vs {b}");
            }
        }
        // A maxon datasheet: Ke = 1/Kv = 60/(2π·236) V·s/rad, Kt = 40.4 mN·m/A, 0.573 Ω.
        let m = DcMotor::from_catalog(
            &crate::actuator::catalog::by_name("maxon_ec45flat_70w_24v").unwrap(),
        )
        .unwrap();
        assert!(
            (m.back_emf_constant_v_s_per_rad - 60.0 / (2.0 * std::f64::consts::PI * 236.0)).abs()
                < 1e-12
        );
        assert_eq!(
            (m.torque_constant_n_m_per_a, m.resistance_ohm),
            (0.0404, 0.573)
        );
        assert!((m.continuous_current_a().unwrap() - 0.134 / 0.0404).abs() < 1e-12);
        // The Dephy motor has no inductance, inertia or voltage: the error names them.
        let e = DcMotor::from_catalog(
            &crate::actuator::catalog::by_name("dephy_actpack41_direct_drive").unwrap(),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("rotor_inertia") && e.contains("terminal_inductance"),
            "{e}"
        );
    }

    #[test]
    fn bad_parameters_name_the_field() {
        let mut m = DcMotor::ege_kucuk_2023();
        m.resistance_ohm = -0.3;
        let e = m.validate("motor[1]").unwrap_err();
        assert!(e.to_string().contains("motor[1].resistance"), "{e}");
        m.resistance_ohm = f64::NAN;
        assert!(m.validate("m").is_err());
        let mut m = DcMotor::ege_kucuk_2023();
        m.peak_torque_n_m = Some(0.0);
        assert!(m.validate("m").is_err());
        let g = Gearbox {
            ratio: 15.0,
            efficiency: 1.2,
        };
        assert!(
            g.validate("joint[0]")
                .unwrap_err()
                .to_string()
                .contains("gear_efficiency")
        );
    }
}
