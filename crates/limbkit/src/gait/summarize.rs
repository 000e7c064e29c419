//! The entry point of the gait module, [`summarize`]: the bytes of a gait file and its
//! [`GaitOptions`] in, a [`GaitSummary`] out (seed000.fig6 for the data: strides, mean ± SD
//! curves, design targets); [`summarize_files`] does the same for a gait file with its
//! companion files ([`GaitFiles`]: an OpenSim `_IK.mot` with the `_ID.sto` of its moments and
//! the `_forces.sto` of its force plates). Used by `limbkit gait summarize` and by the knee
//! study's `[gait]`.

use super::read::{self, Input};
use super::summary::{GaitSummary, analyze_trials, normative_group};
use super::{GaitError, GaitOptions, Recording, Trial};

/// A file's name (for messages, and its format by extension) and contents.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NamedBytes<'a> {
    /// The file's name or path.
    pub name: &'a str,
    /// Its bytes (the caller reads the file; this module does no I/O).
    pub bytes: &'a [u8],
}

/// A gait file with the companion files of one trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GaitFiles<'a> {
    /// The gait file: angles or markers (or a normative table).
    pub file: NamedBytes<'a>,
    /// Joint moments on the file's time base (`moment_file`: an OpenSim `_ID.sto`, moments in
    /// N·m, divided by the `subject_mass` option), merged into the recording.
    pub moment_file: Option<NamedBytes<'a>>,
    /// Force plates on their own time base and the same clock (`force_file`: an OpenSim
    /// `_forces.sto`), where the `heel_strike` option's force column is looked up.
    pub force_file: Option<NamedBytes<'a>>,
}

impl<'a> GaitFiles<'a> {
    /// A gait file alone.
    pub fn single(name: &'a str, bytes: &'a [u8]) -> Self {
        Self {
            file: NamedBytes { name, bytes },
            moment_file: None,
            force_file: None,
        }
    }
}

/// Reads `bytes` (a gait file called `name`, for messages and the format by extension) and
/// summarises it: a recording through the pipeline ([`super::summary::analyze`], with the
/// options' defaults filled in), a normative table as its published curves of the group the
/// `columns` option names (else the only group, else `Free`) over the `cycle_time`.
///
/// # Errors
/// [`GaitError`] for an unreadable file, a malformed or unusable option (naming its field,
/// which the caller spells its own way with [`GaitError::spell_options`]), missing or
/// ambiguous columns, or too few strides.
pub fn summarize(
    bytes: &[u8],
    name: &str,
    options: &GaitOptions,
) -> Result<GaitSummary, GaitError> {
    summarize_files(&GaitFiles::single(name, bytes), options)
}

/// As [`summarize`], for a gait file with its moment and force files: the moment file's
/// channels join the recording (the same time base, checked), the force file is the trial's
/// force recording. The companion files' formats follow their extensions.
///
/// # Errors
/// As [`summarize`]; [`GaitError::Option`] naming `moment_file` (another time base, a column
/// both files have, not a recording) or `force_file` (not a recording), or either given with a
/// normative table.
pub fn summarize_files(
    files: &GaitFiles<'_>,
    options: &GaitOptions,
) -> Result<GaitSummary, GaitError> {
    options.check()?;
    let ropts = options.read_options();
    let f = files.file;
    match read::read(f.bytes, f.name, options.input_format, &ropts)? {
        Input::Recording(rec) => {
            let recording = match files.moment_file {
                Some(m) => {
                    rec.with_channels_of(companion(m, "moment_file", options)?, "moment_file")?
                }
                None => rec,
            };
            let forces = files
                .force_file
                .map(|m| companion(m, "force_file", options))
                .transpose()?;
            analyze_trials(&[Trial { recording, forces }], f.name, &options.analysis())
        }
        Input::Normative(table) => {
            if let Some(field) = [
                ("moment_file", files.moment_file),
                ("force_file", files.force_file),
            ]
            .iter()
            .find_map(|(k, v)| v.map(|_| *k))
            {
                return Err(GaitError::option(
                    field,
                    format!(
                        "{} is a normative table: companion files go with a recording",
                        f.name
                    ),
                ));
            }
            let group = normative_group(&table, &options.columns)?;
            GaitSummary::from_normative(&table, &group, options.cycle_time.map(|t| t.si()))
        }
    }
}

/// A companion file as a recording (format by its extension).
fn companion(
    file: NamedBytes<'_>,
    field: &str,
    options: &GaitOptions,
) -> Result<Recording, GaitError> {
    match read::read(file.bytes, file.name, None, &options.read_options())? {
        Input::Recording(r) => Ok(r),
        Input::Normative(_) => Err(GaitError::option(
            field,
            format!("{} is a normative table, not a recording", file.name),
        )),
    }
}
