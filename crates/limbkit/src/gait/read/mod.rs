//! Readers at the edge: bytes of a gait file in, a [`Recording`] or a [`NormativeTable`] out.
//!
//! The readers take bytes and a name (for messages); they never open files, so the numeric
//! modules stay free of I/O and the readers can be fuzzed (`fuzz/`).
//!
//! * [`text`]: delimited text (CSV, TSV, whitespace), `%`/`#` comment lines, the header being
//!   the first non-numeric line or else the last comment line; units from the column names
//!   ([`super::split_unit`]).
//! * [`mot`]: OpenSim `.mot`/`.sto` (header up to `endheader`, `inDegrees=yes|no`).
//! * [`c3d`]: C3D via the `c3dio` crate, after limbkit's own checks of the block layout.
//! * [`normative`]: tables of mean ± SD curves over the gait cycle (`pct`, `<name>_mean`,
//!   `<name>_sd`), e.g. Schwartz et al. 2008.

pub mod c3d;
pub mod mot;
pub mod normative;
pub mod text;

pub use normative::{NormativeCurve, NormativeTable};

use super::{GaitError, Recording};

/// The kind of a gait file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated text.
    Csv,
    /// Tab-separated text.
    Tsv,
    /// Text with the delimiter detected from the header (tab, comma, semicolon, whitespace).
    Text,
    /// C3D binary.
    C3d,
    /// OpenSim `.mot` / `.sto`.
    Mot,
    /// A normative table of mean ± SD curves (delimited text).
    Normative,
}

impl Format {
    /// The format named by `--input-format` (`csv`, `tsv`, `txt`/`text`, `c3d`, `mot`/`sto`,
    /// `normative`).
    ///
    /// # Errors
    /// [`GaitError::Option`] for another name.
    pub fn parse(name: &str) -> Result<Self, GaitError> {
        match name.trim().to_ascii_lowercase().as_str() {
            "csv" => Ok(Format::Csv),
            "tsv" | "tab" => Ok(Format::Tsv),
            "txt" | "text" => Ok(Format::Text),
            "c3d" => Ok(Format::C3d),
            "mot" | "sto" => Ok(Format::Mot),
            "normative" => Ok(Format::Normative),
            other => Err(GaitError::option(
                "--input-format",
                format!("'{other}' is not a format; use csv, tsv, txt, c3d, mot or normative"),
            )),
        }
    }

    /// The format a file name's extension implies (`.csv`, `.tsv`, `.txt`/`.dat`, `.c3d`,
    /// `.mot`/`.sto`); `None` for another extension.
    pub fn from_extension(name: &str) -> Option<Self> {
        let ext = name.rsplit_once('.')?.1.to_ascii_lowercase();
        match ext.as_str() {
            "csv" => Some(Format::Csv),
            "tsv" | "tab" => Some(Format::Tsv),
            "txt" | "dat" => Some(Format::Text),
            "c3d" => Some(Format::C3d),
            "mot" | "sto" => Some(Format::Mot),
            _ => None,
        }
    }
}

/// What a gait file holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Input {
    /// A time series (markers, angles, forces …).
    Recording(Recording),
    /// Normative mean ± SD curves over the gait cycle.
    Normative(NormativeTable),
}

/// Options for reading text files.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Name of the time column (`--time-column`); by default the first column called `time`,
    /// `timestamp`, `t` or `frame time` (case ignored, unit suffix removed).
    pub time_column: Option<String>,
}

/// Reads `bytes` (named `name`, for messages) as `format`, or as the format implied by the
/// extension of `name` when `format` is `None`; a text table whose first column is a gait-cycle
/// percentage (`pct`, `percent`, `gait_cycle…`) is read as a normative table.
///
/// # Errors
/// [`GaitError::Option`] if the format is unknown; any reader error.
pub fn read(
    bytes: &[u8],
    name: &str,
    format: Option<Format>,
    opts: &ReadOptions,
) -> Result<Input, GaitError> {
    let format = match format.or_else(|| Format::from_extension(name)) {
        Some(f) => f,
        None if bytes.get(1) == Some(&0x50) && bytes.iter().take(512).any(|&b| b == 0) => {
            Format::C3d
        }
        None => Format::Text,
    };
    match format {
        Format::C3d => c3d::read(bytes, name).map(Input::Recording),
        Format::Mot => mot::read(bytes, name, opts).map(Input::Recording),
        Format::Normative => normative::read(bytes, name, None).map(Input::Normative),
        Format::Csv | Format::Tsv | Format::Text => {
            let delim = match format {
                Format::Csv => Some(text::Delimiter::Comma),
                Format::Tsv => Some(text::Delimiter::Tab),
                _ => None,
            };
            let table = text::parse_table(bytes, name, delim)?;
            if normative::looks_normative(&table) {
                normative::from_table(table, name).map(Input::Normative)
            } else {
                text::to_recording(table, name, opts, Vec::new()).map(Input::Recording)
            }
        }
    }
}
