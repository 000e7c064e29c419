//! [`OptimizeError`]: what the optimisers refuse (settings, design variables, problems,
//! spaces too large to enumerate). Every field it names is the setting's own name
//! (`particles`, `chi`, `velocity_clamp`), not a command-line flag.

/// A setting, a design space or an optimisation request is not valid.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimizeError {
    /// A PSO, NSGA-II or search setting is out of range.
    #[error("invalid optimiser setting {field} = {value}: {reason}")]
    Setting {
        /// The setting (`particles`, `chi`, `velocity_clamp`, …).
        field: &'static str,
        /// Its value as given.
        value: String,
        /// What would be accepted.
        reason: String,
    },
    /// A design variable is not valid (empty range, no levels, duplicate name).
    #[error("invalid design variable '{name}': {reason}")]
    Variable {
        /// The variable's name.
        name: String,
        /// What is wrong.
        reason: String,
    },
    /// The problem's space or constraint count does not fit what was asked.
    #[error("invalid problem: {reason}")]
    Problem {
        /// What is wrong.
        reason: String,
    },
    /// A name (test function, engineering problem, topology) is not one limbkit knows.
    #[error("unknown {what} '{name}'; use one of {expected}")]
    UnknownName {
        /// What was named (`test function`, `engineering problem`, `topology`).
        what: &'static str,
        /// The name as given.
        name: String,
        /// The accepted names, comma-separated.
        expected: String,
    },
    /// Exhaustive search was asked of a space that is continuous or too large.
    #[error("exhaustive search needs a discrete space of at most {limit} points: {reason}")]
    NotEnumerable {
        /// The point limit in force.
        limit: u64,
        /// Why this space does not qualify.
        reason: String,
    },
}

impl OptimizeError {
    pub(crate) fn unknown_name<'a>(
        what: &'static str,
        name: &str,
        expected: impl IntoIterator<Item = &'a str>,
    ) -> Self {
        OptimizeError::UnknownName {
            what,
            name: name.to_string(),
            expected: expected.into_iter().collect::<Vec<_>>().join(", "),
        }
    }

    pub(crate) fn setting(field: &'static str, value: impl ToString, reason: &str) -> Self {
        OptimizeError::Setting {
            field,
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }
}
