//! `limbkit fourbar analyze|synthesize`.

use std::str::FromStr;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use clap::{Args, Subcommand};
use limbkit::mechanism::fourbar::analysis::{self, AnalysisOptions};
use limbkit::mechanism::fourbar::knee::KneeSweep;
use limbkit::mechanism::fourbar::{Branch, Flexion, FourBar, FourBarError, KneeLink, KneeMap};
use limbkit::report::fmt_num;
use limbkit::study::fourbar;
use limbkit::units::{Dimension, parse_list, to_unit};

use crate::cli::common::{
    Bar, CliError, Format, OutputArgs, StudyCommandArgs, finite, flag_name, print_table,
    quantity_flag, study_source,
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

/// The SI value of flag `field` if given, else `default` (already SI).
fn quantity_or(
    field: &str,
    text: Option<&str>,
    dim: Dimension,
    default: f64,
) -> Result<f64, CliError> {
    text.map_or(Ok(default), |t| quantity_flag(field, t, dim))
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
    let table5 = FourBar::al_kouzbary_2022();
    let defaults = AnalysisOptions::default();
    let len = |field: &str, t: &Option<String>, default: f64| {
        quantity_or(field, t.as_deref(), Dimension::Length, default)
    };
    let angle = |field: &str, t: &Option<String>, default: f64| {
        quantity_or(field, t.as_deref(), Dimension::Angle, default)
    };
    let fb = FourBar::new(
        len("r1", &a.r1, table5.r1())?,
        len("r2", &a.r2, table5.r2())?,
        len("r3", &a.r3, table5.r3())?,
        len("rb", &a.rb, table5.rb())?,
        angle("theta0", &a.theta0, table5.theta0())?,
    )
    .map_err(|e| linkage_error(&e))?;
    let theta1 = match (&a.theta1, a.sweep) {
        (Some(list), _) => parse_list(list, Dimension::Angle)
            .map_err(|e| CliError::Input(format!("--theta1: {e}")))?,
        (None, Some(0)) => {
            return Err(CliError::Input(
                "--sweep: give at least 1 crank angle".into(),
            ));
        }
        (None, Some(n)) => {
            limbkit::limits::at_most(
                "--sweep",
                n as u64,
                limbkit::limits::MAX_SWEEP_POINTS as u64,
                "points",
            )
            .map_err(|e| CliError::from(limbkit::Error::from(e)))?;
            KneeSweep::uniform_angles(n)
        }
        (None, None) => defaults.theta1.clone(),
    };
    let opts = AnalysisOptions {
        branch: a.branch,
        knee: KneeMap {
            link: a.knee_link,
            zero: angle("knee_zero", &a.knee_zero, defaults.knee.zero)?,
            flexion: a.knee_flexion,
        },
        efficiency: quantity_or(
            "efficiency",
            a.efficiency.as_deref(),
            Dimension::Ratio,
            defaults.efficiency,
        )?,
        mu_min: angle("mu_min", &a.mu_min, defaults.mu_min)?,
        toggle_tolerance: angle(
            "toggle_tolerance",
            &a.toggle_tolerance,
            defaults.toggle_tolerance,
        )?,
        input_torque: a
            .input_torque
            .as_deref()
            .map(|t| quantity_flag("input_torque", t, Dimension::Torque))
            .transpose()?,
        theta1,
    };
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
