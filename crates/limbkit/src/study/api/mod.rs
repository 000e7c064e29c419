//! One entry point per command for the bindings and the server: a request in, the CLI's
//! `--format json` document out (and, when asked, the files `--out DIR` would write), so the
//! command line, Python and `limbkit serve` give the same answer for the same input from one
//! set of types.
//!
//! A request is either
//! * for [`Command::FourbarAnalyze`] and [`Command::CycloidDesign`]: the command's CLI flags as
//!   snake_case fields ([`FourbarAnalyzeFlags`], [`CycloidFlags`]: `{"r1": "30 mm", "theta1":
//!   ["0 deg", "30 deg"]}`; a bare number is SI); the cycloid request may also carry `study`,
//!   the cycloid study's own tables (as a JSON object or TOML text), which the flags override;
//! * for every other command: the study file itself, as TOML text ([`run_toml`]) or as its
//!   tables in JSON ([`run_value`], the same keys as the TOML file). An empty body (`{}`, `null`
//!   or empty text) is the command's built-in default study ([`Command::default_study`]).
//!
//! Files a study names (`[gait] file`, `moment_file`, `force_file`, `[motor] file`, the leg's
//! model and tables) are taken from [`Files`], keyed by the name as written in the study;
//! nothing is read from the file system here. A JSON body is turned into TOML text and read by
//! the same loader as a study file, so the same keys, units and checks apply; its error
//! messages name the key (`in \`battery.capacity\``) without a line number.
//!
//! The document is finite-checked as the CLI's is (an infinite or NaN result is an input
//! error naming the result field). Nothing here computes; it composes the studies' own
//! functions exactly as `crates/limbkit-cli/src/cmd/*` does.

pub mod flags;

use std::collections::BTreeMap;
use std::str::FromStr;

use serde::Serialize;

pub use flags::{CycloidFlags, FourbarAnalyzeFlags, Naming, QuantityList, QuantityText};

use crate::error::InvalidInput;
use crate::mechanism::fourbar::analysis;
use crate::optimize::pso::Control;
use crate::report::OutputSet;
use crate::study::error::Error;
use crate::study::leg::DesignSpace;
use crate::study::{StudySource, battery, cycloid, fourbar, knee, leg};

/// A command the api runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    /// `limbkit fourbar analyze` (flags).
    FourbarAnalyze,
    /// `limbkit fourbar synthesize` (study file).
    FourbarSynthesize,
    /// `limbkit cycloid design` (flags, optionally over a study's tables).
    CycloidDesign,
    /// `limbkit knee study` (study file).
    KneeStudy,
    /// `limbkit knee pareto` (study file with its `[pareto]`).
    KneePareto,
    /// `limbkit leg simulate` (study file; the study's design and mode).
    LegSimulate,
    /// `limbkit leg optimize` (study file; the study's `[optimize] space`).
    LegOptimize,
    /// `limbkit leg pareto` (study file with its `[pareto]`).
    LegPareto,
    /// `limbkit battery` (study file).
    Battery,
}

impl Command {
    /// Every command.
    pub const ALL: [Command; 9] = [
        Command::FourbarAnalyze,
        Command::FourbarSynthesize,
        Command::CycloidDesign,
        Command::KneeStudy,
        Command::KneePareto,
        Command::LegSimulate,
        Command::LegOptimize,
        Command::LegPareto,
        Command::Battery,
    ];

    /// The command's name: `fourbar_analyze`, `fourbar_synthesize`, `cycloid_design`, `knee`,
    /// `knee_pareto`, `leg_simulate`, `leg_optimize`, `leg_pareto`, `battery`.
    pub fn name(self) -> &'static str {
        match self {
            Command::FourbarAnalyze => "fourbar_analyze",
            Command::FourbarSynthesize => "fourbar_synthesize",
            Command::CycloidDesign => "cycloid_design",
            Command::KneeStudy => "knee",
            Command::KneePareto => "knee_pareto",
            Command::LegSimulate => "leg_simulate",
            Command::LegOptimize => "leg_optimize",
            Command::LegPareto => "leg_pareto",
            Command::Battery => "battery",
        }
    }

    /// The built-in study file (`--print-default`) of a study command; `None` for
    /// [`Command::FourbarAnalyze`], which has flags only. [`Command::CycloidDesign`]'s is the
    /// Table 4 disc its flags override.
    pub fn default_study(self) -> Option<&'static str> {
        match self {
            Command::FourbarAnalyze => None,
            Command::FourbarSynthesize => Some(fourbar::DEFAULT_STUDY),
            Command::CycloidDesign => Some(cycloid::DEFAULT_STUDY),
            Command::KneeStudy | Command::KneePareto => Some(knee::DEFAULT_STUDY),
            Command::LegSimulate | Command::LegOptimize | Command::LegPareto => {
                Some(leg::DEFAULT_STUDY)
            }
            Command::Battery => Some(battery::DEFAULT_STUDY),
        }
    }

    /// The study name in `<built-in NAME study>` source names.
    fn study_name(self) -> &'static str {
        match self {
            Command::FourbarAnalyze | Command::FourbarSynthesize => "fourbar",
            Command::CycloidDesign => "cycloid",
            Command::KneeStudy | Command::KneePareto => "knee",
            Command::LegSimulate | Command::LegOptimize | Command::LegPareto => "leg",
            Command::Battery => "battery",
        }
    }
}

impl FromStr for Command {
    type Err = Error;
    /// A [`Command::name`]; `cycloid` is also accepted for `cycloid_design`.
    fn from_str(s: &str) -> Result<Self, Error> {
        if s == "cycloid" {
            return Ok(Command::CycloidDesign);
        }
        Command::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| {
                InvalidInput::new(
                    "command",
                    s,
                    format!(
                        "known commands: {}",
                        Command::ALL.map(Command::name).join(", ")
                    ),
                )
                .into()
            })
    }
}

impl std::fmt::Display for Command {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Files a study names, keyed by the name as written in the study (`"walk.c3d"`), with their
/// bytes.
pub type Files = BTreeMap<String, Vec<u8>>;

/// What a run returns.
#[derive(Debug, Clone)]
pub struct Run {
    /// Exactly the CLI's `--format json` document for the same input (finite-checked).
    pub json: serde_json::Value,
    /// The files `--out DIR` would write (summary.json, CSV, SVG/PNG plots, report.html, CAD
    /// files), when asked for; `None` otherwise. The knee and cycloid CAD files are included
    /// only for a valid disc (the CLI's behaviour without `--force`).
    pub files: Option<OutputSet>,
}

/// Runs `cmd` on a JSON request body (see the module docs for its shape).
///
/// # Errors
/// [`Error::is_input_error`] errors for a bad body, a missing attached file or a bad value,
/// naming the field; internal errors otherwise.
pub fn run_value(
    cmd: Command,
    body: &serde_json::Value,
    files: &Files,
    control: Control<'_>,
    want_files: bool,
) -> Result<Run, Error> {
    match cmd {
        Command::FourbarAnalyze => {
            let flags: FourbarAnalyzeFlags = from_json(body, "fourbar_analyze")?;
            fourbar_analyze(&flags, want_files)
        }
        Command::CycloidDesign => {
            let mut body = body.clone();
            let study = match body.as_object_mut().and_then(|o| o.remove("study")) {
                None => None,
                Some(serde_json::Value::String(text)) => Some(source(cmd, &text)),
                Some(tables) => Some(json_source(cmd, &tables)?),
            };
            let flags: CycloidFlags = from_json(&body, "cycloid_design")?;
            cycloid_design(study.as_ref(), &flags, want_files)
        }
        _ => run_study(cmd, &json_source(cmd, body)?, files, control, want_files),
    }
}

/// Runs `cmd` on a TOML request: a study file's text, or for the flag commands a TOML table
/// of the flags (for `cycloid_design`, with an optional `study` table).
///
/// # Errors
/// As [`run_value`].
pub fn run_toml(
    cmd: Command,
    text: &str,
    files: &Files,
    control: Control<'_>,
    want_files: bool,
) -> Result<Run, Error> {
    match cmd {
        Command::FourbarAnalyze | Command::CycloidDesign => {
            let value: toml::Value = toml::from_str(text).map_err(|e| {
                InvalidInput::new(cmd.name(), "(TOML text)", format!("not TOML: {e}"))
            })?;
            let json = serde_json::to_value(value).map_err(|e| internal(&e))?;
            run_value(cmd, &json, files, control, want_files)
        }
        _ => run_study(cmd, &source(cmd, text), files, control, want_files),
    }
}

/// The study source of TOML text (empty: the built-in default).
fn source(cmd: Command, text: &str) -> StudySource {
    match cmd.default_study() {
        Some(default) if text.trim().is_empty() => StudySource::builtin(cmd.study_name(), default),
        _ => StudySource::new("<request>", text),
    }
}

/// The study source of a JSON body: its tables as TOML text (empty or null: the default).
fn json_source(cmd: Command, body: &serde_json::Value) -> Result<StudySource, Error> {
    let empty = body.is_null() || body.as_object().is_some_and(serde_json::Map::is_empty);
    if empty {
        return Ok(source(cmd, ""));
    }
    if !body.is_object() {
        return Err(InvalidInput::new(
            cmd.name(),
            "(request body)",
            "give the study file's tables as a JSON object",
        )
        .into());
    }
    let value: toml::Value = serde_json::from_value(body.clone()).map_err(|e| {
        InvalidInput::new(
            cmd.name(),
            "(request body)",
            format!("not a study file's tables: {e} (null is not allowed; leave the key out)"),
        )
    })?;
    let text = toml::to_string(&value).map_err(|e| {
        InvalidInput::new(
            cmd.name(),
            "(request body)",
            format!("not a study file: {e}"),
        )
    })?;
    Ok(StudySource::new("<request body>", text))
}

/// A flags request from JSON; `null` is no flags.
fn from_json<T: serde::de::DeserializeOwned + Default>(
    body: &serde_json::Value,
    what: &str,
) -> Result<T, Error> {
    if body.is_null() {
        return Ok(T::default());
    }
    serde_path_to_error::deserialize(body).map_err(|e| {
        let path = e.path().to_string();
        let field = if path == "." { what.to_string() } else { path };
        InvalidInput::new(field, "(request)", e.into_inner().to_string()).into()
    })
}

/// An internal failure (a serialization that cannot fail on these types).
fn internal(e: &dyn std::fmt::Display) -> Error {
    Error::Internal(format!("api: {e}"))
}

/// `value` as the JSON document, refusing a non-finite number as the CLI does.
pub fn document<T: Serialize>(value: &T) -> Result<serde_json::Value, Error> {
    if let Some(path) = crate::report::finite::first_non_finite(value) {
        return Err(InvalidInput::new(
            format!("result `{path}`"),
            "not finite",
            "an input is too large or too small for it",
        )
        .into());
    }
    serde_json::to_value(value).map_err(|e| internal(&e))
}

/// A study file read with its line numbers dropped when it was generated from JSON (they
/// would point into text the caller never saw).
fn loaded<T>(src: &StudySource, r: Result<T, Error>) -> Result<T, Error> {
    r.map_err(|e| match e {
        Error::StudyFile(mut f) if src.name == "<request body>" => {
            f.line = None;
            f.column = None;
            Error::StudyFile(f)
        }
        other => other,
    })
}

/// The bytes of attached file `name`, named in the study at `key`.
fn attached<'a>(files: &'a Files, key: &str, name: &str) -> Result<&'a [u8], Error> {
    files.get(name).map(Vec::as_slice).ok_or_else(|| {
        InvalidInput::new(
            key,
            name,
            format!(
                "the study names this file but it was not attached (attached: {})",
                if files.is_empty() {
                    "none".to_string()
                } else {
                    files.keys().cloned().collect::<Vec<_>>().join(", ")
                }
            ),
        )
        .into()
    })
}

/// `limbkit fourbar analyze` on `flags` (field naming).
///
/// # Errors
/// As [`FourbarAnalyzeFlags::resolve`] and [`analysis::analyze`].
pub fn fourbar_analyze(flags: &FourbarAnalyzeFlags, want_files: bool) -> Result<Run, Error> {
    let (fb, opts) = flags.resolve(Naming::Field)?;
    let out = analysis::analyze(&fb, &opts)?;
    let json = document(&out)?;
    let files = want_files
        .then(|| fourbar::analyze::outputs(&out))
        .transpose()?;
    Ok(Run { json, files })
}

/// `limbkit cycloid design`: `flags` over `study` (default: the Table 4 disc), field naming.
///
/// # Errors
/// As [`CycloidFlags::apply`] and [`cycloid::run`].
pub fn cycloid_design(
    study: Option<&StudySource>,
    flags: &CycloidFlags,
    want_files: bool,
) -> Result<Run, Error> {
    let src = study
        .cloned()
        .unwrap_or_else(|| StudySource::builtin("cycloid", cycloid::DEFAULT_STUDY));
    let mut s = loaded(&src, cycloid::load(&src))?;
    let said = flags.apply(&mut s, Naming::Field)?;
    let out = cycloid::run(&s)?;
    document(&out.design_json(None))?;
    let json = document(&out.design_json(flags.points))?;
    let files = want_files
        .then(|| out.outputs(&flags::with_overrides(&src, &said, "by the request"), false))
        .transpose()?;
    Ok(Run { json, files })
}

/// A study command on its study file.
fn run_study(
    cmd: Command,
    src: &StudySource,
    files: &Files,
    control: Control<'_>,
    want_files: bool,
) -> Result<Run, Error> {
    match cmd {
        Command::Battery => {
            let study = loaded(src, battery::load(src))?;
            let out = battery::run(&study)?;
            finish(&out, want_files, || out.outputs(src))
        }
        Command::FourbarSynthesize => {
            let setup = fourbar::setup(&loaded(src, fourbar::load(src))?)?;
            let out = fourbar::run(&setup, control.progress)?;
            finish(&out, want_files, || out.outputs(src))
        }
        Command::KneeStudy | Command::KneePareto => {
            knee_study(cmd, src, files, control, want_files)
        }
        Command::LegSimulate | Command::LegOptimize | Command::LegPareto => {
            leg_study(cmd, src, files, control, want_files)
        }
        Command::FourbarAnalyze | Command::CycloidDesign => {
            Err(internal(&format!("{cmd} takes flags, not a study file")))
        }
    }
}

/// The document and, when asked, the files of `out`.
fn finish<T: Serialize>(
    out: &T,
    want_files: bool,
    files: impl FnOnce() -> Result<OutputSet, Error>,
) -> Result<Run, Error> {
    let json = document(out)?;
    let files = want_files.then(files).transpose()?;
    Ok(Run { json, files })
}

/// `limbkit knee study|pareto` with its gait and motor files from `files`.
fn knee_study(
    cmd: Command,
    src: &StudySource,
    files: &Files,
    control: Control<'_>,
    want_files: bool,
) -> Result<Run, Error> {
    let mut study = loaded(src, knee::load(src))?;
    if let Some(f) = study.motor.file.clone() {
        let bytes = attached(files, "motor.file", &f)?;
        let text = std::str::from_utf8(bytes)
            .map_err(|_| InvalidInput::new("motor.file", &f, "the motor file is not UTF-8 text"))?;
        study.motor.attach_file(text, &f)?;
    }
    let g = &study.gait;
    let get = |key: &str, name: &Option<String>| {
        name.as_deref()
            .map(|n| attached(files, &format!("gait.{key}"), n))
            .transpose()
    };
    let bytes = knee::GaitBytes {
        file: get("file", &g.file)?,
        moment_file: get("moment_file", &g.moment_file)?,
        force_file: get("force_file", &g.force_file)?,
    };
    if cmd == Command::KneePareto {
        let out = knee::run_pareto(
            &study,
            &src.text,
            &src.name,
            bytes,
            control.progress,
            control.cancel,
        )?;
        return finish(&out, want_files, || {
            crate::study::pareto::front::outputs(&out, Vec::new(), &src.name, &src.text)
        });
    }
    let out = knee::run(&study, bytes, control.progress)?;
    finish(&out, want_files, || out.outputs(src, false))
}

/// `limbkit leg simulate|optimize|pareto` with the study's model and tables from `files`.
fn leg_study(
    cmd: Command,
    src: &StudySource,
    files: &Files,
    control: Control<'_>,
    want_files: bool,
) -> Result<Run, Error> {
    let study = loaded(src, leg::load(src))?;
    let mut texts = BTreeMap::new();
    for f in study.files() {
        let bytes = attached(files, "leg study file", &f)?;
        let text = String::from_utf8(bytes.to_vec())
            .map_err(|_| InvalidInput::new("leg study file", &f, "the file is not UTF-8 text"))?;
        texts.insert(f, text);
    }
    let case = study.prepare(&texts)?;
    if cmd == Command::LegSimulate {
        let design = case.design_with(None)?;
        let sim = case.simulate(&design, case.mode, want_files)?;
        return finish(&sim, want_files, || sim.outputs(&case, src));
    }
    if cmd == Command::LegPareto {
        let out = case.pareto(src, control)?;
        return finish(&out, want_files, || leg::pareto_outputs(&out, src));
    }
    if case.optimize.space == DesignSpace::Drive {
        let out = case.optimize_drive(control)?;
        finish(&out, want_files, || out.outputs(&case, src))
    } else {
        let out = case.optimize(control)?;
        finish(&out, want_files, || out.outputs(&case, src))
    }
}

#[cfg(test)]
mod tests;
