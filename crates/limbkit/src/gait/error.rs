//! Why a gait recording could not be read or analysed: [`GaitError`].
//!
//! An option error names the field of [`super::GaitOptions`] it is about (`heel_strike`,
//! `lowpass`, `markers`, …), in snake_case as a study file spells it, never a command-line flag.
//! Messages that point the user at another option write its field name in backquotes
//! (`` `markers` ``); a caller that spells options its own way (the CLI's `--heel-strike`, the
//! knee study's `gait.heel_strike`) renames the field and every such reference at once with
//! [`GaitError::spell_options`] (and [`super::GaitSummary::spell_options`] for the warnings of a
//! summary). No equation of the seed papers is implemented here.

/// The option fields a gait message may refer to (the fields of [`super::GaitOptions`], as a
/// study file spells them).
pub const OPTION_FIELDS: [&str; 11] = [
    "input_format",
    "time_column",
    "columns",
    "markers",
    "heel_strike",
    "side",
    "lowpass",
    "max_gap",
    "points",
    "cycle_time",
    "subject_mass",
];

/// The companion files of a gait file a message may refer to, as a study file spells them: the
/// joint moments on the same time base (`moment_file`) and the force plates for heel strikes
/// (`force_file`), see [`crate::gait::GaitFiles`]. Spelled by the caller like the options.
pub const FILE_FIELDS: [&str; 2] = ["moment_file", "force_file"];

/// Why a gait recording could not be read or analysed. Every variant is an input error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GaitError {
    /// The file's text or bytes are malformed (bad number, ragged or truncated row, no data).
    #[error("{source_name}: {location}: {reason}")]
    Parse {
        /// The file (or `<built-in …>`).
        source_name: String,
        /// Where: `line 12`, `header`, `C3D parameter section`.
        location: String,
        /// What is wrong.
        reason: String,
    },
    /// A column the analysis needs is not in the file.
    #[error("{source_name}: no column '{column}' ({wanted}); columns are: {available}")]
    MissingColumn {
        /// The file.
        source_name: String,
        /// The column asked for (or a description when auto-detection failed).
        column: String,
        /// What it was wanted for (and which option names it).
        wanted: String,
        /// The file's columns, comma-separated.
        available: String,
    },
    /// More than one column fits and none was named.
    #[error(
        "{source_name}: several columns could be the {wanted}: {candidates}; name one with {hint}"
    )]
    AmbiguousColumn {
        /// The file.
        source_name: String,
        /// What was looked for.
        wanted: String,
        /// The candidates, comma-separated.
        candidates: String,
        /// The option that resolves it (`` `columns` knee=NAME[:unit] ``).
        hint: String,
    },
    /// A column's unit is missing, unknown or of the wrong kind.
    #[error("{source_name}: column '{column}': {reason}")]
    Unit {
        /// The file.
        source_name: String,
        /// The column.
        column: String,
        /// What is wrong and what is expected.
        reason: String,
    },
    /// A column the analysis needs holds no finite value at all.
    #[error("{source_name}: column '{column}' has no finite value (all NaN or empty)")]
    AllNaN {
        /// The file.
        source_name: String,
        /// The column.
        column: String,
    },
    /// The time column is not strictly increasing or not uniformly sampled.
    #[error("{source_name}: time column '{column}': {reason}")]
    Time {
        /// The file.
        source_name: String,
        /// The time column.
        column: String,
        /// What is wrong.
        reason: String,
    },
    /// An option (`markers`, `columns`, `heel_strike`, `lowpass`, …) is malformed or cannot be
    /// used with this recording.
    #[error("{field}: {reason}")]
    Option {
        /// The option's field (one of [`OPTION_FIELDS`] or [`FILE_FIELDS`]), or the caller's
        /// spelling of it after
        /// [`GaitError::spell_options`].
        field: String,
        /// What is wrong and what would be accepted.
        reason: String,
    },
    /// Not enough strides remain to summarise.
    #[error("too few strides: {found} usable, at least {needed} needed; {detail}")]
    TooFewStrides {
        /// Strides that passed every check.
        found: usize,
        /// The minimum asked for.
        needed: usize,
        /// Heel strikes found and why strides were excluded.
        detail: String,
    },
}

impl GaitError {
    /// An [`GaitError::Option`] error about option `field` (one of [`OPTION_FIELDS`] or
    /// [`FILE_FIELDS`]).
    pub(crate) fn option(field: &str, reason: impl Into<String>) -> Self {
        debug_assert!(
            OPTION_FIELDS.contains(&field) || FILE_FIELDS.contains(&field),
            "{field} is not an option"
        );
        GaitError::Option {
            field: field.to_string(),
            reason: reason.into(),
        }
    }

    /// The option field this error is about, for an [`GaitError::Option`] error.
    pub fn field(&self) -> Option<&str> {
        match self {
            GaitError::Option { field, .. } => Some(field),
            _ => None,
        }
    }

    /// The message without the option's field in front (for a caller that names the option
    /// itself, such as a command-line parser or a study file's key path); the whole message for
    /// the other variants.
    pub fn reason(&self) -> String {
        match self {
            GaitError::Option { reason, .. } => reason.clone(),
            other => other.to_string(),
        }
    }

    /// The error with every option it names spelled by `spell`: the field of an
    /// [`GaitError::Option`] error and each `` `field` `` reference in a message become
    /// `spell(field)` (`heel_strike` → `--heel-strike` on the command line, `gait.heel_strike`
    /// in a study file).
    #[must_use]
    pub fn spell_options(self, spell: impl Fn(&str) -> String) -> Self {
        let s = |text: String| spell_references(&text, &spell);
        match self {
            GaitError::Option { field, reason } => GaitError::Option {
                field: spell(&field),
                reason: s(reason),
            },
            GaitError::Parse {
                source_name,
                location,
                reason,
            } => GaitError::Parse {
                source_name,
                location,
                reason: s(reason),
            },
            GaitError::MissingColumn {
                source_name,
                column,
                wanted,
                available,
            } => GaitError::MissingColumn {
                source_name,
                column,
                wanted: s(wanted),
                available,
            },
            GaitError::AmbiguousColumn {
                source_name,
                wanted,
                candidates,
                hint,
            } => GaitError::AmbiguousColumn {
                source_name,
                wanted,
                candidates,
                hint: s(hint),
            },
            GaitError::Unit {
                source_name,
                column,
                reason,
            } => GaitError::Unit {
                source_name,
                column,
                reason: s(reason),
            },
            GaitError::TooFewStrides {
                found,
                needed,
                detail,
            } => GaitError::TooFewStrides {
                found,
                needed,
                detail: s(detail),
            },
            other => other,
        }
    }
}

/// `text` with each option reference `` `field` `` (a field of [`OPTION_FIELDS`] or
/// [`FILE_FIELDS`] in backquotes) replaced by `spell(field)`; other text, and backquoted words
/// that are not options, unchanged.
pub fn spell_references(text: &str, spell: &dyn Fn(&str) -> String) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(a) = rest.find('`') {
        let after = &rest[a + 1..];
        match after.find('`') {
            Some(b)
                if OPTION_FIELDS.contains(&&after[..b]) || FILE_FIELDS.contains(&&after[..b]) =>
            {
                out.push_str(&rest[..a]);
                out.push_str(&spell(&after[..b]));
                rest = &after[b + 1..];
            }
            _ => {
                out.push_str(&rest[..=a]);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flag(field: &str) -> String {
        format!("--{}", field.replace('_', "-"))
    }

    #[test]
    fn references_are_spelled_and_other_text_kept() {
        let t = "needs `markers` with heel and toe; `inDegrees` stays; a lone ` too";
        assert_eq!(
            spell_references(t, &flag),
            "needs --markers with heel and toe; `inDegrees` stays; a lone ` too"
        );
        let e = GaitError::option("heel_strike", "kinematic needs `markers`");
        assert_eq!(e.field(), Some("heel_strike"));
        assert_eq!(e.reason(), "kinematic needs `markers`");
        assert_eq!(e.to_string(), "heel_strike: kinematic needs `markers`");
        let e = e.spell_options(|f| format!("gait.{f}"));
        assert_eq!(
            e.to_string(),
            "gait.heel_strike: kinematic needs gait.markers"
        );
        let e = GaitError::AllNaN {
            source_name: "f".into(),
            column: "`markers`".into(),
        };
        assert_eq!(e.clone().spell_options(flag), e);
        assert_eq!(e.field(), None);
    }
}
