//! [`ChainError`]: what can go wrong reading a chain model or evaluating it. Every variant is
//! an input error; a model file's syntax, a quantity's unit and a disallowed value are wrapped
//! ([`StudyFileError`], [`UnitError`] with the field, [`InvalidInput`]) so the chain kernel never
//! needs the study layer's aggregate error.

use crate::config::StudyFileError;
use crate::error::InvalidInput;
use crate::units::UnitError;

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
    /// A result overflowed or underflowed to a non-finite value: an input is too large or too
    /// small for it (a joint speed of 1e308 rad/s, a stiffness of 1e-320 N·m/rad).
    #[error("{result} is not finite: {inputs} too large or too small for it")]
    NotFinite {
        /// The result (`tau`, `T_end`, `Cx`).
        result: String,
        /// The inputs it is computed from, as the user gives them (`--q, --qd, --qdd`).
        inputs: String,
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
    /// A model file could not be read as TOML into a model (syntax, unknown key with its line,
    /// missing field).
    #[error(transparent)]
    StudyFile(#[from] StudyFileError),
    /// A quantity could not be read (bad number, unknown unit, wrong dimension).
    #[error("{field}: {source}")]
    Unit {
        /// The field the quantity was given for, as the caller spells it (`joint[1].a`,
        /// `--q`).
        field: String,
        /// What was wrong with it.
        #[source]
        source: UnitError,
    },
    /// A value is well-formed but not allowed (a states file without a `q` column, a model
    /// source of an unknown form, …).
    #[error(transparent)]
    Invalid(#[from] InvalidInput),
    /// A list of values has the wrong number of entries (`--q: 2 values given, model
    /// 'prosthesis3' has 3 joints`).
    #[error("{field}: {reason}")]
    List {
        /// The field, as the caller spells it.
        field: String,
        /// How many were given and how many are needed.
        reason: String,
    },
    /// An error in the model file `path` (URDF errors carry the file, as TOML errors do).
    #[error("{path}: {source}")]
    InFile {
        /// The model file as named by the caller.
        path: String,
        /// What is wrong in it.
        #[source]
        source: Box<ChainError>,
    },
    /// The damped-least-squares IK did not reach the target: its best point is returned in
    /// the error.
    #[error(
        "target ({}, {}, {}) m not reached: {status} after {iterations} iterations; closest point is {residual_m:.6e} m away at q = {q:?}",
        .target[0], .target[1], .target[2]
    )]
    NotReached {
        /// Target of the end-frame origin, base axes (m).
        target: [f64; 3],
        /// How the solve ended: the text of its [`super::DlsStatus`].
        status: String,
        /// Iterations used.
        iterations: usize,
        /// Distance from the best point to the target (m).
        residual_m: f64,
        /// Best joint vector found (rad or m).
        q: Vec<f64>,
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
