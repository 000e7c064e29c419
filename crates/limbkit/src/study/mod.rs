//! The papers' pipelines as studies: a study file in, numbers, plots and a report out.
//!
//! Every study has an embedded default study file (the paper's case, compiled in with
//! `include_str!`), so it runs with no input; a user's own TOML file replaces it. Units in study
//! files are explicit (see [`crate::units`]), unknown keys are rejected (see [`crate::config`]).
//!
//! * [`api`]: one entry point per command for bindings and servers (request in, the CLI's JSON
//!   document out).
//! * [`battery`]: battery runtime and steps per charge (seed 001 Section 8, Table 7).
//! * [`mod@bench`]: `limbkit optimize bench`: the PSO on test functions and engineering problems,
//!   per-seed results, statistics, timing and outputs.
//! * [`cycloid`]: a cycloidal disc: validation, loads, efficiency, CAD (seed 000 Table 4).
//! * [`chain`]: typed outcomes of `limbkit chain` and the reproduce rows of seed 001 Section 2.
//! * [`fourbar`]: seed 000 Table 5 and Eq 19 as reproduce rows (four-bar synthesis study).
//! * [`gait`]: the output files of a gait summary (`limbkit gait summarize --out`).
//! * [`knee`]: seed 000 end to end: gait target, four-bar synthesis, cycloid, torque chain,
//!   demand against capability, the paper's Tables 4–5, report and CAD files.
//! * [`leg`]: the leg energy study: DC motors under PID, energy per cycle, infill optimisation,
//!   battery life (seed 001 Sections 5–8, Tables 3–7).
//! * [`row`]: a reproduce row (paper value, limbkit value, tolerance, status), shared by all.
//! * [`reproduce`]: runs every built-in paper study and compares with the printed values.
//! * [`pareto`]: Pareto fronts by NSGA-II (`limbkit optimize pareto`).
//! * [`sweep`]: design sweeps over study-file values: plan, shards (Slurm job arrays), merge.

pub mod api;
pub mod battery;
pub mod bench;
pub mod chain;
pub mod cycloid;
pub mod error;
pub mod fourbar;
pub mod gait;
pub mod knee;
pub mod leg;
pub mod pareto;
pub mod reproduce;
pub mod row;
pub mod sweep;

/// The text of a study file and where it came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StudySource {
    /// A path, or `<built-in NAME study>` for an embedded default.
    pub name: String,
    /// The TOML text.
    pub text: String,
}

impl StudySource {
    /// A study file read from `name` with contents `text`.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            text: text.into(),
        }
    }

    /// The embedded default of study `study` (`"battery"`, …).
    pub fn builtin(study: &str, text: &str) -> Self {
        Self::new(format!("<built-in {study} study>"), text)
    }
}
