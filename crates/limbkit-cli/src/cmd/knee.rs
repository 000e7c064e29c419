//! `limbkit knee study`: seed 000 end to end (gait target → four-bar synthesis → cycloid →
//! torque chain → demand check → report and CAD files); `limbkit knee export-mjcf`: the designed
//! knee as a MuJoCo model; `limbkit knee pareto`: the knee's trade-offs as a Pareto front.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use limbkit::study::knee;

use limbkit::units::{Dimension, Time};

use crate::cli::common::{
    Bar, CliError, Format, OutputArgs, cancel_flag, print_front, print_table, quantity_flag,
    read_input, relative_to_study, study_source,
};

/// Arguments of `limbkit knee`.
#[derive(Debug, Args)]
pub(crate) struct KneeArgs {
    #[command(subcommand)]
    pub command: KneeCommand,
}

/// The `knee` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum KneeCommand {
    /// The whole knee design: gait target, four-bar synthesis (PSO), cycloid design and
    /// validation, torque chain, demand against capability over the gait cycle, the paper's
    /// Tables 4–5 evaluated beside it, report and CAD files.
    #[command(
        after_help = "Without a study file the built-in seed 000 case runs (the knee angle and moment of one adult, Horst et al. 2019 subject S01, per kg × 120 kg; the corrected cycloid e = 1.4 mm). [gait] builtin = \"schwartz2008-free\" (children's data) or \"treadmill\" choose another built-in.\nA gait file of your own replaces the target: set [gait] file = \"walk.csv\" (relative to the study file) with the options of `limbkit gait summarize` (markers, heel_strike, side, lowpass, columns, subject_mass, ...); for an OpenSim trial also moment_file = \"x_ID.sto\" and force_file = \"x_forces.sto\".\nWith --out, the disc's CAD files are written only for a valid disc unless --force (which also replaces a non-empty DIR).\nExample: limbkit knee study --print-default > my_knee.toml; limbkit knee study my_knee.toml --out knee/"
    )]
    Study(StudyArgs),
    /// Run the study and print its designed knee as MJCF for MuJoCo: thigh, the four-bar's
    /// links with the designed dimensions, the loop closed by an equality `connect`, the crank
    /// driven by the motor through the cycloid and belt ratios, the shank on the knee link.
    ExportMjcf(ExportMjcfArgs),
    /// The knee's trade-offs as a Pareto front (NSGA-II): the four-bar's free dimensions, the
    /// belt ratio (`[belt] ratios`) and the motor (`[pareto] motors`), against 2 or 3 of energy
    /// per stride, peak torque utilisation, knee tracking error and device mass (`[pareto]
    /// objectives`).
    #[command(
        after_help = "The objectives, NSGA-II settings, motors and mass model are the study file's [pareto] section (see `limbkit knee study --print-default`).\nWith --out: front.csv (each design with its objectives), studies/<point>.toml (the study pinned to that design: `limbkit knee pareto studies/p01.toml` re-evaluates it), evaluated.csv, scatter_<a>_<b>.svg/png for each pair of objectives, hypervolume.svg/png, summary.json, report.html.\nExample: limbkit knee pareto my_knee.toml --out knee_front/"
    )]
    Pareto(ParetoArgs),
}

/// Arguments of `limbkit knee pareto`.
#[derive(Debug, Args)]
pub(crate) struct ParetoArgs {
    /// Study file (TOML) with its `[pareto]` section. Without it, the built-in seed 000 case.
    pub study: Option<PathBuf>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Arguments of `limbkit knee export-mjcf`.
#[derive(Debug, Args)]
pub(crate) struct ExportMjcfArgs {
    /// Study file (TOML). Without it, the built-in seed 000 case.
    pub study: Option<PathBuf>,
    /// A catalog motor (`limbkit motor list`); overrides `[motor]`.
    #[arg(long, value_name = "NAME")]
    pub motor: Option<String>,
}

/// Arguments of `limbkit knee study`.
#[derive(Debug, Args)]
pub(crate) struct StudyArgs {
    /// Study file (TOML). Without it, the built-in seed 000 case.
    pub study: Option<PathBuf>,
    /// Print the built-in study file and exit.
    #[arg(long)]
    pub print_default: bool,
    /// Walk length the winding temperature is followed over (`10min`, `600 s`); overrides
    /// `[drive] walk`.
    #[arg(long, value_name = "TIME", allow_hyphen_values = true)]
    pub walk: Option<String>,
    /// A catalog motor (`limbkit motor list`); overrides `[motor]`.
    #[arg(long, value_name = "NAME")]
    pub motor: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub(crate) fn run(args: &KneeArgs, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        KneeCommand::Study(a) => study(a, quiet),
        KneeCommand::ExportMjcf(a) => export_mjcf(a, quiet),
        KneeCommand::Pareto(a) => pareto(a, quiet),
    }
}

/// A study file with the files it names, read relative to it.
struct Loaded {
    src: limbkit::study::StudySource,
    study: knee::KneeStudy,
    file: Option<Vec<u8>>,
    moment_file: Option<Vec<u8>>,
    force_file: Option<Vec<u8>>,
}

impl Loaded {
    /// Loads the study at `path` (or the default), with `motor` replacing `[motor]`, and reads
    /// the motor and gait files it names.
    fn new(path: Option<&Path>, motor: Option<&str>) -> Result<Self, CliError> {
        let src = study_source(path, "knee", knee::DEFAULT_STUDY)?;
        let mut study = knee::load(&src)?;
        if let Some(m) = motor {
            study.motor = knee::MotorSection::catalog(m);
        }
        if let Some(f) = study.motor.file.clone() {
            let p = relative_to_study(path, &f);
            let bytes = read_input(&p, "motor.file")?;
            let text = String::from_utf8(bytes).map_err(|_| {
                CliError::Input(format!("motor.file: {} is not UTF-8 text", p.display()))
            })?;
            study.motor.attach_file(&text, &p.display().to_string())?;
        }
        let g = &study.gait;
        let file = gait_bytes(path, "file", g.file.as_deref())?;
        let moment_file = gait_bytes(path, "moment_file", g.moment_file.as_deref())?;
        let force_file = gait_bytes(path, "force_file", g.force_file.as_deref())?;
        Ok(Self {
            src,
            study,
            file,
            moment_file,
            force_file,
        })
    }

    fn bytes(&self) -> knee::GaitBytes<'_> {
        knee::GaitBytes {
            file: self.file.as_deref(),
            moment_file: self.moment_file.as_deref(),
            force_file: self.force_file.as_deref(),
        }
    }
}

/// `knee pareto`: the front, its files with `--out`, a table or JSON.
fn pareto(args: &ParetoArgs, quiet: bool) -> Result<(), CliError> {
    let l = Loaded::new(args.study.as_deref(), None)?;
    args.output.precheck()?;
    let cancel = cancel_flag(quiet);
    let out = knee::run_pareto(
        &l.study,
        &l.src.text,
        &l.src.name,
        l.bytes(),
        &Bar::new(quiet),
        Some(cancel),
    )?;
    if args.output.out.is_some() {
        let files =
            limbkit::study::pareto::front::outputs(&out, Vec::new(), &l.src.name, &l.src.text)?;
        args.output.write(&files)?;
    }
    match args.output.format {
        Format::Json => args.output.print_json(&out)?,
        Format::Table => {
            outln!(
                "knee pareto: {} ({} designs on the front, {} evaluated, {} feasible)",
                l.src.name,
                out.front.len(),
                out.evaluated,
                out.feasible
            );
            print_front(&out);
        }
    }
    Ok(())
}

/// `knee export-mjcf`: the study as `knee study` runs it (without `--out`), then the designed
/// knee as MJCF on stdout.
fn export_mjcf(args: &ExportMjcfArgs, quiet: bool) -> Result<(), CliError> {
    let l = Loaded::new(args.study.as_deref(), args.motor.as_deref())?;
    let out = knee::run(&l.study, l.bytes(), &Bar::new(quiet))?;
    let motor = l.study.motor.spec()?;
    out!("{}", knee::mjcf::export_mjcf(&out, &motor)?);
    Ok(())
}

/// Reads the file of `[gait]` key `key` (`file`, `moment_file`, `force_file`), if given,
/// relative to the study file's directory.
fn gait_bytes(
    study_path: Option<&Path>,
    key: &str,
    file: Option<&str>,
) -> Result<Option<Vec<u8>>, CliError> {
    file.map(|f| read_input(&relative_to_study(study_path, f), &format!("gait.{key}")))
        .transpose()
}

fn study(args: &StudyArgs, quiet: bool) -> Result<(), CliError> {
    if args.print_default {
        out!("{}", knee::DEFAULT_STUDY);
        return Ok(());
    }
    let mut l = Loaded::new(args.study.as_deref(), args.motor.as_deref())?;
    if let Some(w) = &args.walk {
        l.study.drive.walk = Time::from_si(quantity_flag("walk", w, Dimension::Time)?);
    }
    args.output.precheck()?;
    let (src, study) = (&l.src, &l.study);
    let out = knee::run(study, l.bytes(), &Bar::new(quiet))?;
    if args.output.out.is_some() {
        let mut files = out.outputs(src, args.output.force)?;
        // OpenSim storage files of the designed knee's drive (angles, torques, motor).
        out.add_sto(&mut files)?;
        args.output.write(&files)?;
    }
    match args.output.format {
        Format::Json => args.output.print_json(&out)?,
        Format::Table => {
            outln!("knee study: {}", src.name);
            outln!("designed knee: {}", out.design.verdict.summary);
            outln!(
                "the paper's Tables 4–5: {}",
                out.paper.check.verdict.summary
            );
            print_table(&out.summary_table());
            if !out.belt_options.is_empty() {
                outln!("belt ratios tried:");
                print_table(&out.belt_table());
            }
            outln!("designed knee's drive ({}):", out.drive.motor.name);
            print_table(&out.drive.envelope_table());
            print_table(&out.drive.energy_table());
            print_table(&out.design_phase_table());
            for r in &out.design.check.reasons {
                outln!("designed knee: {r}");
            }
            outln!("the paper's design (Tables 4 and 5):");
            print_table(&out.paper_table());
            for f in &out.paper.failures {
                outln!("- {f}");
            }
        }
    }
    Ok(())
}
