//! `limbkit chain export-mjcf`: a chain as MJCF with, optionally, a catalog motor behind a
//! gearbox on each joint ([`crate::chain::mjcf`] writes the document; this file turns a motor
//! datasheet and a ratio into the joint's drive values).
//!
//! For a motor with rotor inertia `J_m` (kg·m²), torque constant `K_t` (N·m/A), back-EMF
//! constant `K_e = 1/K_v` (V·s/rad), terminal resistance `R` (Ω, at 25 °C) behind a gearbox of
//! ratio `N` (motor speed / joint speed):
//!
//! * `armature = J_m·N²` (the rotor's inertia reflected to the joint, limbkit.mjcf.armature);
//! * `damping = K_t·K_e·N²/R` (limbkit.mjcf.damping): the joint-side viscous torque of a
//!   **short-circuited winding** (driver output shorted, terminal voltage 0: back-EMF
//!   `K_e·N·q̇` drives the current `K_e·N·q̇/R` through the winding, which gives the motor torque
//!   `K_t·K_e·N·q̇/R`, i.e. `K_t·K_e·N²·q̇/R` at the joint). An open-circuited or actively driven
//!   motor has other damping; inductance is left out (electrical time constant ≪ mechanical);
//! * `gear = N`, `forcerange = ±τ_max` at the motor, with τ_max the motor's torque limit (peak
//!   torque, else `K_t` × peak current, else the stall torque).
//!
//! Gearbox efficiency, friction and the reducer's own inertia are not in these terms.

use crate::actuator::catalog::{Field, MotorError, MotorSpec};
use crate::chain::{Chain, MjcfDrive};
use crate::error::InvalidInput;
use crate::study::error::Error;

/// The drive of `motor` behind a gearbox of ratio `ratio` (> 0, motor speed / joint speed),
/// as MJCF writes it (see the module docs for the formulas, limbkit.mjcf.armature and
/// limbkit.mjcf.damping).
/// `field` names the ratio in errors.
///
/// # Errors
/// [`InvalidInput`] for a ratio that is not finite and positive; [`MotorError::Missing`] if the
/// motor's file lacks the rotor inertia, the torque or speed constant, or the terminal
/// resistance.
pub fn motor_drive(motor: &MotorSpec, ratio: f64, field: &str) -> Result<MjcfDrive, Error> {
    if !(ratio.is_finite() && ratio > 0.0 && ratio <= 1e6) {
        return Err(InvalidInput::new(
            field,
            ratio,
            "a gear ratio (motor speed / joint speed) must be positive and at most 1e6",
        )
        .into());
    }
    let missing = motor.missing(&[Field::RotorInertia, Field::TerminalResistance]);
    let (Some(jm), Some(kt), Some(kv), Some(r)) = (
        motor.get(Field::RotorInertia),
        motor.torque_constant(),
        motor.speed_constant(),
        motor.get(Field::TerminalResistance),
    ) else {
        let mut fields: Vec<String> = missing.iter().map(|f| f.key().to_string()).collect();
        if motor.torque_constant().is_none() {
            fields.push(Field::TorqueConstant.key().to_string());
        }
        return Err(MotorError::Missing {
            motor: motor.id.clone(),
            fields,
            purpose: "the MJCF armature (rotor inertia x ratio^2) and damping (Kt Ke ratio^2 / R)"
                .into(),
        }
        .into());
    };
    let n2 = ratio * ratio;
    Ok(MjcfDrive {
        motor: motor.id.clone(),
        gear: ratio,
        armature: jm * n2,
        damping: kt * (1.0 / kv) * n2 / r,
        torque_limit: motor.torque_limit(),
    })
}

/// The chain as MJCF with `motors[i]` behind `ratios[i]` on joint `i`. `motors` and `ratios`
/// are both empty (no drives), or each holds one entry (the same drive on every joint) or one
/// per joint.
///
/// # Errors
/// [`InvalidInput`] (`motor`, `ratio`) for lists of other lengths; as [`motor_drive`] and
/// [`Chain::to_mjcf`].
pub fn export_mjcf(chain: &Chain, motors: &[MotorSpec], ratios: &[f64]) -> Result<String, Error> {
    let n = chain.dof();
    if motors.is_empty() && ratios.is_empty() {
        return Ok(chain.to_mjcf(&[])?);
    }
    let count_ok = |k: usize| k == 1 || k == n;
    if !count_ok(motors.len()) {
        return Err(InvalidInput::new(
            "motor",
            motors.len(),
            format!("give one motor for every joint, or one per joint ({n}), with a ratio"),
        )
        .into());
    }
    if !count_ok(ratios.len()) {
        return Err(InvalidInput::new(
            "ratio",
            ratios.len(),
            format!("give one gear ratio for every joint, or one per joint ({n}), with --motor"),
        )
        .into());
    }
    let drives = (0..n)
        .map(|i| {
            let m = &motors[i.min(motors.len() - 1)];
            let r = ratios[i.min(ratios.len() - 1)];
            motor_drive(m, r, "ratio").map(Some)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(chain.to_mjcf(&drives)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::catalog::by_name;

    /// Hand calculation from the motor file's own values: armature = Jm N², damping =
    /// Kt (1/Kv) N² / R.
    #[test]
    fn drive_values_follow_the_datasheet() {
        let m = by_name("maxon_ec4pole30_305014").unwrap();
        let jm = m.get(Field::RotorInertia).unwrap();
        let kt = m.torque_constant().unwrap();
        let r = m.get(Field::TerminalResistance).unwrap();
        let d = motor_drive(&m, 100.0, "ratio").unwrap();
        assert_eq!(d.gear, 100.0);
        assert!((d.armature - jm * 1e4).abs() <= 1e-15 * d.armature.abs());
        // Kt and Ke are printed separately on the datasheet and agree to its rounding.
        let ke = 1.0 / m.speed_constant().unwrap();
        assert!((ke / kt - 1.0).abs() < 0.01, "Ke {ke} vs Kt {kt}");
        assert!((d.damping - kt * ke * 1e4 / r).abs() <= 1e-12 * d.damping);
        assert_eq!(d.torque_limit, m.torque_limit());
    }

    #[test]
    fn bad_ratio_and_counts_name_the_field() {
        let m = by_name("maxon_ec4pole30_305014").unwrap();
        let e = motor_drive(&m, -3.0, "ratio").unwrap_err().to_string();
        assert!(e.contains("ratio"), "{e}");
        let chain = Chain::builtin("prosthesis3").unwrap();
        let e = export_mjcf(&chain, &[m.clone(), m], &[10.0])
            .unwrap_err()
            .to_string();
        assert!(e.contains("motor"), "{e}");
    }
}
