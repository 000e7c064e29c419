//! `limbkit fourbar analyze|synthesize`.

use std::str::FromStr;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Subcommand};
use limbkit::mechanism::fourbar::analysis::{self, AnalysisOptions};
use limbkit::mechanism::fourbar::{Branch, Flexion, FourBar, FourBarError, KneeLink};
use limbkit::report::fmt_num;
use limbkit::study::api::{FourbarAnalyzeFlags, Naming, QuantityList, QuantityText};
use limbkit::study::fourbar;
use limbkit::units::{Dimension, to_unit};

use crate::cli::common::{
    Bar, CliError, Format, OutputArgs, StudyCommandArgs, finite, flag_name, print_table,
    study_source,
};

/// Arguments of `limbkit fourbar`.
#[derive(Debug, Args)]
pub(crate) struct FourbarArgs {
    #[command(subcommand)]
    pub command: FourbarCommand,
}

/// The `fourbar` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum FourbarCommand {
    /// Analyse one linkage: Grashof class, exact input limits, swings, transmission angle,
    /// velocity and torque ratios (virtual work, and the paper's Eq 19 beside it).
    Analyze(Box<AnalyzeArgs>),
    /// Fit a four-bar knee to a gait knee curve with PSO (Eq 20 made well-posed): best linkage,
    /// its curves and constraint values, convergence over repeats, Table 5 for comparison.
    Synthesize(StudyCommandArgs),
}

/// Arguments of `limbkit fourbar analyze`. Lengths and angles carry units; the linkage defaults
/// to seed 000's Table 5 ([`FourBar::al_kouzbary_2022`]) and the options to
/// [`AnalysisOptions::default`].
#[derive(Debug, Args)]
pub(crate) struct AnalyzeArgs {
    #[arg(
        long,
        value_name = "LENGTH",
        allow_hyphen_values = true,
        help = with_default("Crank r1 (O–A, belt-driven input)", table5().r1(), Dimension::Length, "mm")
    )]
    pub r1: Option<String>,
    #[arg(
        long,
        value_name = "LENGTH",
        allow_hyphen_values = true,
        help = with_default("Coupler r2 (A–B)", table5().r2(), Dimension::Length, "mm")
    )]
    pub r2: Option<String>,
    #[arg(
        long,
        value_name = "LENGTH",
        allow_hyphen_values = true,
        help = with_default("Rocker r3 (C–B)", table5().r3(), Dimension::Length, "mm")
    )]
    pub r3: Option<String>,
    #[arg(
        long,
        visible_alias = "r4",
        value_name = "LENGTH",
        allow_hyphen_values = true,
        help = with_default("Ground rb (O–C; the paper's r4)", table5().rb(), Dimension::Length, "mm")
    )]
    pub rb: Option<String>,
    #[arg(
        long,
        visible_alias = "q0",
        value_name = "ANGLE",
        allow_hyphen_values = true,
        help = with_default(
            "Ground angle θ0 (direction of C from O, CCW from +x; the paper's q0)",
            table5().theta0(),
            Dimension::Angle,
            "rad"
        )
    )]
    pub theta0: Option<String>,
    /// Assembly branch.
    #[arg(
        long,
        value_parser = library_enum::<Branch>(Branch::ALL.map(|b| (b.name(), b.description()))),
        default_value_t = AnalysisOptions::default().branch
    )]
    pub branch: Branch,
    /// Link carrying the shank.
    #[arg(
        long,
        value_parser = library_enum::<KneeLink>(KneeLink::ALL.map(|l| (l.name(), l.description()))),
        default_value_t = AnalysisOptions::default().knee.link
    )]
    pub knee_link: KneeLink,
    #[arg(
        long,
        value_name = "ANGLE",
        allow_hyphen_values = true,
        help = with_default(
            "Absolute angle of the knee link at the straight knee (knee angle 0)",
            AnalysisOptions::default().knee.zero,
            Dimension::Angle,
            "rad"
        )
    )]
    pub knee_zero: Option<String>,
    /// Rotation sense of the knee link in flexion (knee angle positive).
    #[arg(
        long,
        value_parser = library_enum::<Flexion>(Flexion::ALL.map(|f| (f.name(), f.description()))),
        default_value_t = AnalysisOptions::default().knee.flexion
    )]
    pub knee_flexion: Flexion,
    /// Crank angles to tabulate, comma-separated with units ("0, 30 deg, 1.2 rad").
    #[arg(
        long,
        value_name = "LIST",
        conflicts_with = "sweep",
        allow_hyphen_values = true
    )]
    pub theta1: Option<String>,
    #[arg(
        long,
        value_name = "N",
        help = format!(
            "Tabulate N crank angles equally spaced over (−180°, 180°] (default {})",
            AnalysisOptions::default().theta1.len()
        )
    )]
    pub sweep: Option<usize>,
    /// Torque at the crank, for the knee torque (e.g. 39.35Nm).
    #[arg(long, value_name = "TORQUE", allow_hyphen_values = true)]
    pub input_torque: Option<String>,
    #[arg(
        long,
        value_name = "RATIO",
        allow_hyphen_values = true,
        help = with_default(
            "Efficiency applied to both torque ratios (e.g. 95%)",
            AnalysisOptions::default().efficiency,
            Dimension::Ratio,
            "%"
        )
    )]
    pub efficiency: Option<String>,
    #[arg(
        long,
        value_name = "ANGLE",
        allow_hyphen_values = true,
        help = with_default(
            "Transmission-angle limit: poses with min(μ, 180° − μ) below it are flagged",
            AnalysisOptions::default().mu_min,
            Dimension::Angle,
            "deg"
        )
    )]
    pub mu_min: Option<String>,
    #[arg(
        long,
        value_name = "ANGLE",
        allow_hyphen_values = true,
        help = with_default(
            "Poses within this angle of a toggle are flagged",
            AnalysisOptions::default().toggle_tolerance,
            Dimension::Angle,
            "deg"
        )
    )]
    pub toggle_tolerance: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Seed 000's Table 5, the linkage `fourbar analyze` falls back to.
fn table5() -> FourBar {
    FourBar::al_kouzbary_2022()
}

/// `what` with the library default it falls back to (`si`, of dimension `dim`), shown in
/// `unit`, for `--help`: `Crank r1 (…) [default: 30mm]`.
fn with_default(what: &str, si: f64, dim: Dimension, unit: &str) -> String {
    let shown = to_unit(si, dim, unit).unwrap_or(si);
    format!("{what} [default: {}{unit}]", fmt_num(shown, 6))
}

/// A clap parser straight into a library enum through its `FromStr`, listing the library's
/// spellings with their descriptions in `--help` (so clap refuses any other spelling as a
/// `ValueEnum` would).
fn library_enum<T>(values: [(&'static str, &'static str); 2]) -> impl TypedValueParser<Value = T>
where
    T: FromStr<Err = String> + Clone + Send + Sync + 'static,
{
    PossibleValuesParser::new(values.map(|(name, help)| PossibleValue::new(name).help(help)))
        .try_map(|s| s.parse::<T>())
}

/// A library error about the linkage or the analysis options, naming the flag of its field.
fn linkage_error(e: &FourBarError) -> CliError {
    CliError::Input(match e.field() {
        Some(field) => format!("{}: {e}", flag_name(field)),
        None => format!("invalid linkage: {e}"),
    })
}

pub(crate) fn run(args: &FourbarArgs, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        FourbarCommand::Analyze(a) => analyze(a),
        FourbarCommand::Synthesize(a) => synthesize(a, quiet),
    }
}

fn synthesize(args: &StudyCommandArgs, quiet: bool) -> Result<(), CliError> {
    if args.print_default {
        out!("{}", fourbar::DEFAULT_STUDY);
        return Ok(());
    }
    let src = study_source(args.study.as_deref(), "fourbar", fourbar::DEFAULT_STUDY)?;
    let setup = fourbar::setup(&fourbar::load(&src)?)?;
    args.output.precheck()?;
    let out = fourbar::run(&setup, &Bar::new(quiet))?;
    if args.output.out.is_some() {
        args.output.write(&out.outputs(&src)?)?;
    }
    match args.output.format {
        Format::Json => args.output.print_json(&out)?,
        Format::Table => {
            outln!(
                "four-bar synthesis: {} runs x {} evaluations, {} feasible; objective best {} {unit}, median {}, worst {}; {} ms per run",
                out.runs.len(),
                out.evaluations_per_run,
                out.feasible_runs,
                fmt_num(out.best_objective.unwrap_or(f64::NAN), 4),
                fmt_num(out.median_objective.unwrap_or(f64::NAN), 4),
                fmt_num(out.worst_objective.unwrap_or(f64::NAN), 4),
                fmt_num(out.time_per_run_ms, 3),
                unit = out.objective_unit,
            );
            outln!("target: {}", out.target_source);
            outln!("{}", out.conventions);
            print_table(&out.comparison_table());
            print_table(&out.runs_table());
        }
    }
    Ok(())
}

fn analyze(a: &AnalyzeArgs) -> Result<(), CliError> {
    let text = |t: &Option<String>| t.as_deref().map(QuantityText::from);
    let flags = FourbarAnalyzeFlags {
        r1: text(&a.r1),
        r2: text(&a.r2),
        r3: text(&a.r3),
        rb: text(&a.rb),
        theta0: text(&a.theta0),
        branch: Some(a.branch.name().to_string()),
        knee_link: Some(a.knee_link.name().to_string()),
        knee_zero: text(&a.knee_zero),
        knee_flexion: Some(a.knee_flexion.name().to_string()),
        theta1: a.theta1.clone().map(QuantityList::Text),
        sweep: a.sweep,
        input_torque: text(&a.input_torque),
        efficiency: text(&a.efficiency),
        mu_min: text(&a.mu_min),
        toggle_tolerance: text(&a.toggle_tolerance),
    };
    let (fb, opts) = flags.resolve(Naming::Flag).map_err(|e| match e {
        limbkit::Error::FourBar(e) => linkage_error(&e),
        other => other.into(),
    })?;
    a.output.precheck()?;
    let out = analysis::analyze(&fb, &opts).map_err(|e| linkage_error(&e))?;
    finite(&out)?;
    if a.output.out.is_some() {
        a.output.write(&fourbar::analyze::outputs(&out)?)?;
    }
    match a.output.format {
        Format::Json => a.output.print_json(&out)?,
        Format::Table => {
            outln!("{}", out.summary_text());
            print_table(&out.dimension_table());
            outln!(
                "poses (loop-closure residual ≤ {} mm):",
                fmt_num(out.max_loop_residual_mm, 2)
            );
            print_table(&out.pose_table());
        }
    }
    Ok(())
}
