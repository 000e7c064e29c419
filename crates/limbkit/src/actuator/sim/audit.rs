//! The energy audit of a simulation (limbkit.energy.audit): every term of one actuator's
//! electrical and mechanical energy balance integrated on its own, so that the balance is a
//! check that can fail rather than an identity.
//!
//! ```text
//! electrical:  ∫ v i dt  =  ∫ Ra i² dt  +  ½ La (i_end² − i_start²)  +  ∫ Ke ω_m i dt
//! conversion:  ∫ Ke ω_m i dt  =  ∫ Kt i ω_m dt                       (holds iff Ke = Kt)
//! mechanical:  ∫ Kt i ω_m dt  =  ∫ τ_load q̇ dt  +  gearbox loss  +  ½ Jm (ω_end² − ω_start²)
//! ```
//!
//! `ω_m` is the motor speed, `q̇ = ω_m / gb` the joint speed, `τ_load` the joint load (the
//! rigid-body torque along the desired trajectory in the load-disturbance mode, `M q̈ + C q̇ +
//! G` of the actual motion in the coupled mode). The gearbox loss is `∫ τ_load q̇ (1/η − 1) dt`
//! in the load-disturbance mode (the motor sees `τ_load/(gb η)`) and `∫ (1 − η) Kt i ω_m dt` in
//! the coupled mode (the joint gets `gb η Kt i`).
//!
//! The integrals are the RK4 quadrature of each integrand at the four stage states of every
//! substep (weights 1, 2, 2, 1 times h/6): the same fourth-order rule that advances the state,
//! applied to `Ė = P(x)`, so each term is accurate to O(h⁴) and the balance closes to the
//! integrator's accuracy (about 1e-9 relative on the seed-001 cycle), not to round-off by
//! construction. The magnetic and kinetic terms are state differences, not integrals.

use serde::Serialize;

use crate::actuator::motor::DcMotor;

/// One actuator's energy terms over the simulated span, each computed on its own (J).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct EnergyAudit {
    /// Electrical input `∫ v i dt` (signed, J).
    pub electrical_j: f64,
    /// Copper loss `∫ Ra i² dt` (J).
    pub resistive_j: f64,
    /// Change of the magnetic energy `½ La (i_end² − i_start²)` (J).
    pub magnetic_j: f64,
    /// Energy spent against the back-EMF `∫ Ke ω_m i dt` (J).
    pub back_emf_j: f64,
    /// Electromagnetic work on the motor shaft `∫ Kt i ω_m dt` (J).
    pub shaft_work_j: f64,
    /// Work delivered to the load at the joint `∫ τ_load q̇ dt` (J).
    pub load_work_j: f64,
    /// Gearbox loss (J; 0 with η = 1).
    pub gearbox_loss_j: f64,
    /// Change of the rotor's kinetic energy `½ Jm (ω_end² − ω_start²)` (J).
    pub rotor_kinetic_j: f64,
}

impl EnergyAudit {
    /// The terms in a fixed order (the field order), for reports and perturbation tests.
    pub const NAMES: [&'static str; 8] = [
        "electrical_j",
        "resistive_j",
        "magnetic_j",
        "back_emf_j",
        "shaft_work_j",
        "load_work_j",
        "gearbox_loss_j",
        "rotor_kinetic_j",
    ];

    /// The terms in [`EnergyAudit::NAMES`] order (J).
    pub fn terms(&self) -> [f64; 8] {
        [
            self.electrical_j,
            self.resistive_j,
            self.magnetic_j,
            self.back_emf_j,
            self.shaft_work_j,
            self.load_work_j,
            self.gearbox_loss_j,
            self.rotor_kinetic_j,
        ]
    }

    /// The audit with its terms replaced by `t` ([`EnergyAudit::NAMES`] order).
    pub fn from_terms(t: [f64; 8]) -> Self {
        Self {
            electrical_j: t[0],
            resistive_j: t[1],
            magnetic_j: t[2],
            back_emf_j: t[3],
            shaft_work_j: t[4],
            load_work_j: t[5],
            gearbox_loss_j: t[6],
            rotor_kinetic_j: t[7],
        }
    }

    /// `∫ v i − ∫ Ra i² − ½ La Δi² − ∫ Ke ω i` (J).
    pub fn electrical_residual_j(&self) -> f64 {
        self.electrical_j - self.resistive_j - self.magnetic_j - self.back_emf_j
    }

    /// `∫ Ke ω i − ∫ Kt i ω` (J): zero iff `Ke = Kt`.
    pub fn conversion_residual_j(&self) -> f64 {
        self.back_emf_j - self.shaft_work_j
    }

    /// `∫ Kt i ω − ∫ τ q̇ − gearbox loss − ½ Jm Δω²` (J).
    pub fn mechanical_residual_j(&self) -> f64 {
        self.shaft_work_j - self.load_work_j - self.gearbox_loss_j - self.rotor_kinetic_j
    }

    /// The scale the residuals are relative to: the largest of `|∫ v i|`, `∫ Ra i²`,
    /// `|∫ Ke ω i|`, `|∫ Kt i ω|` and `|∫ τ q̇|` (J; at least 1e-12).
    pub fn scale_j(&self) -> f64 {
        [
            self.electrical_j,
            self.resistive_j,
            self.back_emf_j,
            self.shaft_work_j,
            self.load_work_j,
        ]
        .iter()
        .fold(1e-12_f64, |m, v| m.max(v.abs()))
    }

    /// The largest of the three residuals relative to [`EnergyAudit::scale_j`] (1).
    pub fn relative_residual(&self) -> f64 {
        [
            self.electrical_residual_j(),
            self.conversion_residual_j(),
            self.mechanical_residual_j(),
        ]
        .iter()
        .fold(0.0_f64, |m, r| m.max(r.abs()))
            / self.scale_j()
    }

    /// Every balance closes within `tol` relative ([`EnergyAudit::relative_residual`]).
    pub fn closes(&self, tol: f64) -> bool {
        self.relative_residual() <= tol
    }
}

/// Running RK4 quadrature sums of one actuator (in units of power × h/6).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct AuditSums {
    vi: f64,
    ii: f64,
    wi: f64,
    load: f64,
    gear: f64,
}

impl AuditSums {
    /// Adds one RK4 stage point with weight `w` (1, 2, 2, 1): held voltage `v` (V), current
    /// `i` (A), motor speed `om` (rad/s), load power at the joint `p_load` (W) and gearbox
    /// loss power `p_gear` (W).
    #[inline(always)]
    pub(crate) fn stage(&mut self, w: f64, v: f64, i: f64, om: f64, p_load: f64, p_gear: f64) {
        self.vi += w * v * i;
        self.ii += w * i * i;
        self.wi += w * om * i;
        self.load += w * p_load;
        self.gear += w * p_gear;
    }

    /// The audit for substep `h` (s), motor `m`, and the current and motor speed at the start
    /// and end of the span.
    pub(crate) fn finish(&self, h: f64, m: &DcMotor, i: [f64; 2], om: [f64; 2]) -> EnergyAudit {
        let k = h / 6.0;
        EnergyAudit {
            electrical_j: k * self.vi,
            resistive_j: k * m.resistance_ohm * self.ii,
            magnetic_j: 0.5 * m.inductance_h * (i[1] * i[1] - i[0] * i[0]),
            back_emf_j: k * m.back_emf_constant_v_s_per_rad * self.wi,
            shaft_work_j: k * m.torque_constant_n_m_per_a * self.wi,
            load_work_j: k * self.load,
            gearbox_loss_j: k * self.gear,
            rotor_kinetic_j: 0.5 * m.rotor_inertia_kg_m2 * (om[1] * om[1] - om[0] * om[0]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn residuals_by_hand() {
        // Terms chosen by hand: 10 = 6 + 1 + 3 (electrical), 3 = 3 (conversion),
        // 3 = 2 + 0.5 + 0.5 (mechanical).
        let a = EnergyAudit::from_terms([10.0, 6.0, 1.0, 3.0, 3.0, 2.0, 0.5, 0.5]);
        assert_eq!(a.terms(), [10.0, 6.0, 1.0, 3.0, 3.0, 2.0, 0.5, 0.5]);
        assert_eq!(a.relative_residual(), 0.0);
        assert!(a.closes(0.0));
        let b = EnergyAudit {
            shaft_work_j: 3.5,
            ..a
        };
        // Conversion −0.5 J, mechanical +0.5 J, scale 10 J.
        assert_eq!(b.relative_residual(), 0.05);
        assert!(!b.closes(0.01));
    }

    #[test]
    fn quadrature_of_a_constant_power() {
        // One substep h = 0.6 s at v = 2 V, i = 3 A, ω = 4 rad/s at every stage point:
        // ∫ v i = 6 W × 0.6 s = 3.6 J; ∫ R i² = 0.5 × 9 × 0.6 = 2.7 J; ∫ Ke ω i = 0.1 × 12 × 0.6.
        let m = DcMotor {
            resistance_ohm: 0.5,
            back_emf_constant_v_s_per_rad: 0.1,
            torque_constant_n_m_per_a: 0.2,
            ..DcMotor::ege_kucuk_2023()
        };
        let mut s = AuditSums::default();
        for w in [1.0, 2.0, 2.0, 1.0] {
            s.stage(w, 2.0, 3.0, 4.0, 1.5, 0.25);
        }
        let a = s.finish(0.6, &m, [3.0, 3.0], [4.0, 4.0]);
        assert!((a.electrical_j - 3.6).abs() < 1e-12);
        assert!((a.resistive_j - 2.7).abs() < 1e-12);
        assert!((a.back_emf_j - 0.72).abs() < 1e-12);
        assert!((a.shaft_work_j - 1.44).abs() < 1e-12);
        assert!((a.load_work_j - 0.9).abs() < 1e-12 && (a.gearbox_loss_j - 0.15).abs() < 1e-12);
        assert_eq!((a.magnetic_j, a.rotor_kinetic_j), (0.0, 0.0));
    }
}
