//! The pieces every subcommand shares: output format and directory, the study-file argument,
//! the error type and its exit codes, tables on stdout, the progress bar, quantity flags, Ctrl-C,
//! and paths relative to a study file. `cmd/*` import from here only.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use limbkit::progress::Progress;
use limbkit::report::OutputSet;
use limbkit::report::output;
use limbkit::study::StudySource;

/// Arguments of a study command: an optional study file and the output options.
#[derive(Debug, Args)]
pub(crate) struct StudyCommandArgs {
    /// Study file (TOML). Without it, the built-in paper case runs.
    pub study: Option<PathBuf>,
    /// Print the built-in study file (a starting point for your own) and exit.
    #[arg(long)]
    pub print_default: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// How results are printed on stdout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum Format {
    /// Human-readable tables.
    Table,
    /// One JSON document and nothing else.
    Json,
}

/// Output options shared by every command that produces results.
#[derive(Debug, Args)]
pub(crate) struct OutputArgs {
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write summary.json, CSV series, plots (SVG, PNG) and report.html into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace DIR if it exists and is not empty.
    #[arg(long)]
    pub force: bool,
}

/// A failure, with the exit code it maps to.
#[derive(Debug)]
pub(crate) enum CliError {
    /// The user can fix it: exit 2.
    Input(String),
    /// A bug or an environment failure: exit 1.
    Internal(String),
}

impl CliError {
    pub(crate) fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Internal(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Input(m) | CliError::Internal(m) => f.write_str(m),
        }
    }
}

impl From<limbkit::Error> for CliError {
    fn from(e: limbkit::Error) -> Self {
        if e.is_input_error() {
            CliError::Input(e.to_string())
        } else {
            CliError::Internal(e.to_string())
        }
    }
}

impl From<output::OutputError> for CliError {
    fn from(e: output::OutputError) -> Self {
        limbkit::Error::from(e).into()
    }
}

/// Refuses a result holding an infinite or NaN number (an input made it overflow) instead of
/// printing `inf` or writing `null`: exit 2, naming the result field.
pub(crate) fn finite<T: serde::Serialize + ?Sized>(value: &T) -> Result<(), CliError> {
    match limbkit::report::finite::first_non_finite(value) {
        None => Ok(()),
        Some(path) => Err(CliError::Input(format!(
            "result `{path}` is not finite: an input is too large or too small for it"
        ))),
    }
}

/// Reads the study file given on the command line, or the built-in default.
pub(crate) fn study_source(
    path: Option<&Path>,
    study: &str,
    default: &str,
) -> Result<StudySource, CliError> {
    match path {
        None => Ok(StudySource::builtin(study, default)),
        Some(p) => {
            read_text(p, "study file").map(|text| StudySource::new(p.display().to_string(), text))
        }
    }
}

impl OutputArgs {
    /// Refuses an unusable `--out` before any work is done.
    pub(crate) fn precheck(&self) -> Result<(), CliError> {
        if let Some(dir) = &self.out {
            output::check_dir(dir, self.force)?;
            if self.force {
                refuse_inputs_inside(dir)?;
            }
        }
        Ok(())
    }

    /// Writes `set` into `--out DIR` (if given) and says so on stderr in table mode.
    pub(crate) fn write(&self, set: &OutputSet) -> Result<(), CliError> {
        if let Some(dir) = &self.out {
            if self.force {
                refuse_inputs_inside(dir)?;
            }
            output::write_dir(dir, set, self.force)?;
            if self.format == Format::Table {
                eprintln!("wrote {} files to {}", set.len(), dir.display());
            }
        }
        Ok(())
    }

    /// Prints `value` as one JSON document on stdout.
    pub(crate) fn print_json<T: serde::Serialize>(&self, value: &T) -> Result<(), CliError> {
        finite(value)?;
        let s =
            serde_json::to_string_pretty(value).map_err(|e| CliError::Internal(e.to_string()))?;
        outln!("{s}");
        Ok(())
    }
}

/// The first error writing stdout; once set, later writes are skipped.
static STDOUT_ERROR: std::sync::Mutex<Option<std::io::Error>> = std::sync::Mutex::new(None);

/// Writes `args` on stdout (the `out!`/`outln!` macros); a failure is kept for
/// [`finish_stdout`] instead of panicking, and later writes are skipped.
pub(crate) fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let Ok(mut failed) = STDOUT_ERROR.lock() else {
        return;
    };
    if failed.is_some() {
        return;
    }
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        *failed = Some(e);
    }
}

/// Flushes stdout and reports the first write error: exit 1 naming it (`No space left on
/// device`), except a closed pipe (`limbkit … | head`), which is the reader's choice.
pub(crate) fn finish_stdout() -> Result<(), CliError> {
    use std::io::Write;
    let flushed = std::io::stdout().lock().flush();
    let mut failed = STDOUT_ERROR
        .lock()
        .map_err(|_| CliError::Internal("stdout state poisoned".into()))?;
    let e = match (failed.take(), flushed) {
        (Some(e), _) | (None, Err(e)) => e,
        (None, Ok(())) => return Ok(()),
    };
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return Ok(());
    }
    Err(CliError::Internal(format!("cannot write to stdout: {e}")))
}

/// Prints a library table on stdout, wrapped to the terminal.
/// A study's Pareto front (`knee pareto`, `leg pareto`): the front table, the hypervolume and
/// the notes.
pub(crate) fn print_front(out: &limbkit::study::pareto::ParetoStudyOutcome) {
    print_table(&out.front_table(Some(5)));
    outln!(
        "hypervolume {} (normalised to the front's ideal and nadir, reference {})",
        limbkit::report::fmt_num(out.hypervolume, 4),
        limbkit::study::pareto::front::REFERENCE
    );
    for n in &out.notes {
        outln!("- {n}");
    }
}

pub(crate) fn print_table(t: &limbkit::report::Table) {
    let mut ct = comfy_table::Table::new();
    ct.load_preset(comfy_table::presets::UTF8_FULL_CONDENSED)
        .set_content_arrangement(comfy_table::ContentArrangement::Dynamic)
        .set_header(&t.header);
    if !std::io::stdout().is_terminal() {
        // Piped or redirected: no wrapping, so every cell stays on one line (greppable).
        ct.set_content_arrangement(comfy_table::ContentArrangement::Disabled);
    }
    for r in &t.rows {
        ct.add_row(r);
    }
    // Never wrap the first column (row identifiers such as reproduce ids) mid-word; the
    // boundary counts the two padding spaces.
    let first = t
        .rows
        .iter()
        .filter_map(|r| r.first())
        .map(|s| s.chars().count())
        .max();
    if let (Some(w), Some(col)) = (first, ct.column_mut(0)) {
        let w = u16::try_from(w + 2).unwrap_or(u16::MAX);
        col.set_constraint(comfy_table::ColumnConstraint::LowerBoundary(
            comfy_table::Width::Fixed(w),
        ));
    }
    outln!("{ct}");
}

/// A progress bar on stderr, hidden when stderr is not a terminal or with `--quiet`.
pub(crate) struct Bar {
    bar: indicatif::ProgressBar,
}

impl Bar {
    pub(crate) fn new(quiet: bool) -> Self {
        let bar = if quiet || !std::io::stderr().is_terminal() {
            indicatif::ProgressBar::hidden()
        } else {
            let b = indicatif::ProgressBar::new(0);
            b.set_style(
                indicatif::ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} ({elapsed})")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        };
        Self { bar }
    }
}

impl Progress for Bar {
    fn start(&self, label: &str, total: u64) {
        self.bar.reset();
        self.bar.set_length(total);
        self.bar.set_message(label.to_string());
    }
    fn inc(&self, n: u64) {
        self.bar.inc(n);
    }
    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// The one way a flag's quantity is read: `text` in any unit of `dim` (a bare number is SI) →
/// its SI value; an error names the flag (`--r1: …`) and exits 2.
pub(crate) fn quantity_flag(
    flag: &str,
    text: &str,
    dim: limbkit::units::Dimension,
) -> Result<f64, CliError> {
    limbkit::units::parse_quantity(text, dim).map_err(|source| {
        limbkit::Error::Unit {
            field: flag_name(flag),
            source,
        }
        .into()
    })
}

/// A clap value parser straight into the library type `T` (through its `FromStr`), accepting
/// exactly the names in `values` and listing them, each with its one-line help, as the flag's
/// possible values in `--help`.
pub(crate) fn named_values<T>(
    values: impl IntoIterator<Item = (&'static str, String)>,
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr + Clone + Send + Sync + 'static,
    T::Err: Into<Box<dyn std::error::Error + Send + Sync + 'static>>,
{
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        values
            .into_iter()
            .map(|(name, help)| PossibleValue::new(name).help(help)),
    )
    .try_map(|s: String| s.parse::<T>())
}

/// `heel_strike` → `--heel-strike`; a name that already starts with `--` is kept. The library
/// names fields in snake_case; the CLI shows them as the flag the user typed.
pub(crate) fn flag_name(field: &str) -> String {
    if field.starts_with("--") {
        field.to_string()
    } else {
        format!("--{}", field.replace('_', "-"))
    }
}

/// The Ctrl-C flag: set by the first Ctrl-C, read by long runs (optimisers stop cleanly and
/// report the best so far). Installs the handler once; if it cannot, says so unless `quiet`.
pub(crate) fn cancel_flag(quiet: bool) -> &'static std::sync::atomic::AtomicBool {
    use std::sync::atomic::{AtomicBool, Ordering};
    static CANCEL: AtomicBool = AtomicBool::new(false);
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        if ctrlc::set_handler(|| CANCEL.store(true, Ordering::Relaxed)).is_err() && !quiet {
            eprintln!(
                "warning: cannot install the Ctrl-C handler; Ctrl-C will abort without results"
            );
        }
    });
    &CANCEL
}

/// `file` as named inside a study file: relative paths are taken from the study file's
/// directory (or the working directory for a built-in study).
pub(crate) fn relative_to_study(study_path: Option<&Path>, file: &str) -> PathBuf {
    let p = Path::new(file);
    match study_path.and_then(Path::parent) {
        Some(dir) if p.is_relative() => dir.join(p),
        _ => p.to_path_buf(),
    }
}

/// The files this run has read, canonicalised: `--force` never removes one of them.
static INPUTS: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Reads a file the user named (`what` says which: `gait.file`, `--model`), or exits 2 naming it.
/// At most [`limbkit::limits::MAX_FILE_BYTES`] are read (an endless input such as `/dev/zero`
/// is refused after that many bytes); the path is remembered so that `--force` cannot remove it.
pub(crate) fn read_input(path: &Path, what: &str) -> Result<Vec<u8>, CliError> {
    let bytes = limbkit::limits::read_file(path)
        .map_err(|e| CliError::Input(format!("{what}: cannot read {}: {e}", path.display())))?;
    if let Ok(p) = std::fs::canonicalize(path)
        && let Ok(mut inputs) = INPUTS.lock()
    {
        inputs.push(p);
    }
    Ok(bytes)
}

/// [`read_input`] for a text file: its bytes must be UTF-8.
pub(crate) fn read_text(path: &Path, what: &str) -> Result<String, CliError> {
    String::from_utf8(read_input(path, what)?).map_err(|e| {
        CliError::Input(format!(
            "{what}: cannot read {}: not UTF-8 text (byte {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ))
    })
}

/// Refuses `--force` on `dir` when a file this run read lies inside it (replacing the
/// directory would delete the run's own input).
fn refuse_inputs_inside(dir: &Path) -> Result<(), CliError> {
    let Ok(dir) = std::fs::canonicalize(dir) else {
        return Ok(());
    };
    let inputs = INPUTS
        .lock()
        .map_err(|_| CliError::Internal("input list poisoned".into()))?;
    if let Some(p) = inputs.iter().find(|p| p.starts_with(&dir)) {
        return Err(CliError::Input(format!(
            "--force: the output directory {} holds {}, an input of this run; --force would delete it: choose another --out",
            dir.display(),
            p.display()
        )));
    }
    Ok(())
}
