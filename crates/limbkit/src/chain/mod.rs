//! Serial-chain kinematics, dynamics and stiffness (seed 001 Section 2, Eqs 1–21 and
//! Appendix A: seed001.eq1 … seed001.eq21, seed001.appA, seed001.table1).
//!
//! A [`Chain`] is a serial manipulator of revolute and prismatic joints with rigid links, built
//! from Denavit–Hartenberg rows (standard or modified, chosen per model: [`DhConvention`]) or
//! from URDF joint origins (xyz/rpy + axis). Both become one internal form in which every joint
//! moves about the z axis of its own frame, so every algorithm serves both inputs.
//!
//! What it computes, and where the seed paper's version lives:
//! * forward kinematics of every frame and the geometric Jacobian (Eqs 1–2, 7–14:
//!   seed001.eq1, seed001.eq2, seed001.eq7 … seed001.eq14; [`kinematics`]); the paper's closed
//!   forms are in [`prosthesis`] and tested equal to the DH product;
//! * inverse dynamics by recursive Newton–Euler, the mass matrix by the composite-rigid-body
//!   algorithm, gravity and Coriolis torques, forward dynamics and energy (Eqs 15–16,
//!   Appendix A: seed001.eq15, seed001.eq16, seed001.appA; [`dynamics`]). Appendix A as printed is wrong in several places
//!   (ERRATA.md "Dynamics"); [`prosthesis::appendix_a_corrected`] is the corrected closed form,
//!   tested against RNEA;
//! * joint-stiffness compliance `C_x = J K⁻¹ Jᵀ` and deflection `δχ = C_x F` (Eqs 17–21:
//!   seed001.eq17 … seed001.eq21; [`stiffness`]);
//! * inverse kinematics: the corrected closed form of Eqs 3–6 (seed001.eq3 … seed001.eq6) for
//!   the prosthesis with every
//!   branch ([`prosthesis::ik`]; the printed equations are wrong, ERRATA.md "Kinematics") and a
//!   damped-least-squares solver with joint limits for any chain ([`ik`]).
//!
//! Models come from a DH study file ([`mod@file`]), a URDF ([`urdf`]) or a built-in
//! ([`Chain::builtin`]: `prosthesis3`, seed 001 Table 1 (seed001.table1) with lengths and
//! inertias the paper does not give; `puma560`, Corke's Puma 560). [`ModelSource`] is the one
//! way a `--model` flag or a study's `model = …` names one of them ([`mod@source`]); joint
//! states and per-joint lists are read by [`states`]. Errors are [`ChainError`]s
//! ([`mod@error`]), all input errors.
//!
//! A chain is exported as URDF ([`urdf`]) or as MJCF for MuJoCo ([`mjcf`]: bodies, joints,
//! inertials, limits, gravity and one motor actuator per joint).
//!
//! Numbers are SI throughout: m, rad, kg, kg·m², N·m, N, m/s².

pub mod dynamics;
pub mod error;
pub mod file;
pub mod ik;
pub mod kinematics;
pub mod mjcf;
pub mod model;
pub mod prosthesis;
pub mod source;
pub mod states;
pub mod stiffness;
pub mod transform;
pub mod urdf;

pub use error::ChainError;
pub use file::{BUILTIN_NAMES, PROSTHESIS3_TOML, PUMA560_TOML};
pub use ik::{DlsOptions, DlsOutcome, DlsStatus};
pub use mjcf::MjcfDrive;
pub use model::{
    Chain, DhConvention, DhDescription, DhJoint, DhRow, Inertial, JointInfo, JointKind,
    JointLimits, JointSpec, MAX_DOF, Rotor,
};
/// The linear-algebra crate of the public API (`DMatrix`, `Matrix3`, `Vector3`), re-exported.
pub use nalgebra;
pub use source::{ModelSource, STANDARD_GRAVITY, URDF_DEFAULT_GRAVITY};
pub use states::{JointQuantity, JointState};
pub use transform::Transform;
