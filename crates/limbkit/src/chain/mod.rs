//! Serial-chain kinematics, dynamics and stiffness (seed 001 Section 2, Eqs 1–21).
//!
//! A [`Chain`] is a serial manipulator of revolute and prismatic joints with rigid links, built
//! from Denavit–Hartenberg rows (standard or modified, chosen per model: [`DhConvention`]) or
//! from URDF joint origins (xyz/rpy + axis). Both become one internal form in which every joint
//! moves about the z axis of its own frame, so every algorithm serves both inputs.
//!
//! What it computes, and where the seed paper's version lives:
//! * forward kinematics of every frame and the geometric Jacobian (Eqs 1–2, 7–14:
//!   [`kinematics`]); the paper's closed forms are in [`prosthesis`] and tested equal to the
//!   DH product;
//! * inverse dynamics by recursive Newton–Euler, the mass matrix by the composite-rigid-body
//!   algorithm, gravity and Coriolis torques, forward dynamics and energy (Eqs 15–16,
//!   Appendix A: [`dynamics`]). Appendix A as printed is wrong in several places
//!   (ERRATA.md "Dynamics"); [`prosthesis::appendix_a_corrected`] is the corrected closed form,
//!   tested against RNEA;
//! * joint-stiffness compliance `C_x = J K⁻¹ Jᵀ` and deflection `δχ = C_x F` (Eqs 17–21:
//!   [`stiffness`]);
//! * inverse kinematics: the corrected closed form of Eqs 4–6 for the prosthesis with every
//!   branch ([`prosthesis::ik`]; the printed equations are wrong, ERRATA.md "Kinematics") and a
//!   damped-least-squares solver with joint limits for any chain ([`ik`]).
//!
//! Models come from a DH study file ([`mod@file`]), a URDF ([`urdf`]) or a built-in
//! ([`Chain::builtin`]: `prosthesis3`, seed 001 Table 1 with lengths and inertias the paper does
//! not give; `puma560`, Corke's Puma 560).
//!
//! Numbers are SI throughout: m, rad, kg, kg·m², N·m, N, m/s².

pub mod along;
pub mod dynamics;
pub mod file;
pub mod ik;
pub mod kinematics;
pub mod model;
pub mod prosthesis;
pub mod states;
pub mod stiffness;
pub mod transform;
pub mod urdf;

pub use along::TorqueBasis;
pub use file::{BUILTIN_NAMES, PROSTHESIS3_TOML, PUMA560_TOML};
pub use ik::{DlsOptions, DlsOutcome, DlsStatus};
pub use model::{
    Chain, DhConvention, DhDescription, DhJoint, DhRow, Inertial, JointInfo, JointKind,
    JointLimits, JointSpec, MAX_DOF, Rotor,
};
/// The linear-algebra crate of the public API (`DMatrix`, `Matrix3`, `Vector3`), re-exported.
pub use nalgebra;
pub use transform::Transform;

/// What went wrong building or evaluating a chain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ChainError {
    /// A model parameter is not allowed (negative mass, zero axis, bad limits, …).
    #[error("invalid chain model: {field}: {reason}")]
    InvalidModel {
        /// Which part of the model (`joint[1] (ankle).link`, `gravity`).
        field: String,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// A vector or matrix has the wrong number of entries for this chain.
    #[error("{what} has {got} entries, the chain has {expected}")]
    DofMismatch {
        /// Which argument (`q`, `qd`, `stiffness`).
        what: String,
        /// The number the chain needs.
        expected: usize,
        /// The number given.
        got: usize,
    },
    /// A URDF could not be read or is not a serial chain limbkit supports.
    #[error("URDF: {reason}")]
    Urdf {
        /// What is wrong.
        reason: String,
    },
    /// An unknown `builtin:NAME`.
    #[error("unknown built-in model '{name}'; known: {known}")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The names that exist.
        known: String,
    },
    /// The closed-form IK target cannot be reached by this geometry.
    #[error("target ({x:.6}, {y:.6}, {z:.6}) m is unreachable: {reason}")]
    Unreachable {
        /// Target x in base axes (m).
        x: f64,
        /// Target y in base axes (m).
        y: f64,
        /// Target z in base axes (m).
        z: f64,
        /// Which condition fails (e.g. `|pz| > l3`).
        reason: String,
    },
    /// The closed-form solver was asked for a chain that does not have its geometry.
    #[error("{solver} does not apply to model '{model}': {reason}")]
    NotApplicable {
        /// The solver (`prosthesis closed-form IK`).
        solver: String,
        /// The model name.
        model: String,
        /// Why not.
        reason: String,
    },
    /// M(q) is not positive definite (a joint moves neither mass nor rotor).
    #[error("mass matrix is singular at joint {joint}: a joint moves no mass")]
    SingularMassMatrix {
        /// 0-based joint index where the factorisation failed.
        joint: usize,
    },
}

impl ChainError {
    /// `true` when the user can fix the error by changing the input. Every variant is caused
    /// by the model or the arguments given (a singular mass matrix comes from a joint that
    /// moves nothing), so this is always `true`; it exists so that [`crate::Error`] can ask.
    pub fn is_input_error(&self) -> bool {
        true
    }
}
