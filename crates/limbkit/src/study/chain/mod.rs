//! Seed 001 Section 2 as a study: the typed outcomes of the chain commands and the chain rows of
//! `limbkit reproduce`.
//!
//! * [`outcome`]: forward kinematics (seed001.eq1, seed001.eq2), the Jacobian (seed001.eq7 …
//!   seed001.eq14), inverse dynamics and its terms (seed001.eq15), compliance and deflection
//!   (seed001.eq20, seed001.eq21), inverse kinematics (seed001.eq4 … seed001.eq6) and the
//!   model's description, computed from a [`crate::chain::Chain`] and joint states; each
//!   serialises to the JSON document `limbkit chain …` prints.
//! * [`report`]: their tables.
//! * [`mjcf`]: the MJCF export with catalog motors behind gearboxes (armature, damping of a
//!   short-circuited winding, gear, force range).
//! * [`mod@rows`]: the reproduce rows (seed001.eq4–6, seed001.eq16, seed001.appA, seed001.table2,
//!   Section 7) and the Table 2 figure.

pub mod mjcf;
pub mod outcome;
pub mod report;
pub mod rows;

pub use mjcf::{export_mjcf, motor_drive};
pub use outcome::{
    ComplianceInput, ComplianceOutcome, ComplianceState, DynamicsOutcome, DynamicsState, FkOutcome,
    FkState, IkMethod, IkOutcome, IkSolutionRow, JacobianOutcome, JacobianState, ModelSummary,
    NoExtra, ShowJoint, ShowOutcome, StatesOutcome, UNITS, Units, compliance, dynamics, fk, ik,
    jacobian, show,
};
pub use report::{StateTables, TitledTables};
pub use rows::{MID_POSE, rows};
