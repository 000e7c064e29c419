//! `limbkit leg simulate|optimize`: the seed-001 leg energy study.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Subcommand};
use limbkit::actuator::{MOTOR_PRESETS, Mode};
use limbkit::optimize::Control;
use limbkit::study::leg::{self, InfillPair, LegCase, LegStudy};

use crate::cli::common::{
    Bar, CliError, Format, OutputArgs, cancel_flag, print_table, read_text, relative_to_study,
    study_source,
};

/// Arguments of `limbkit leg`.
#[derive(Debug, Args)]
pub(crate) struct LegArgs {
    #[command(subcommand)]
    pub command: LegCommand,
}

/// The `leg` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum LegCommand {
    /// Simulate one design over a gait cycle: energy per actuator (resistive, inductive, EMF),
    /// power, current, voltage, torque, tracking error, battery life (seed 001 Figs 8, 10, 11).
    Simulate(SimulateArgs),
    /// Choose the infill that minimises the energy per cycle: exhaustive oracle and PSO
    /// repeats, Table 6/7-like rows (seed 001 Sections 6-8).
    Optimize(LegOptimizeArgs),
}

/// Arguments of `limbkit leg simulate`.
#[derive(Debug, Args)]
pub(crate) struct SimulateArgs {
    /// Study file (TOML). Without it, the built-in paper case runs.
    pub study: Option<PathBuf>,
    /// Print the built-in study file (a starting point for your own) and exit.
    #[arg(long)]
    pub print_default: bool,
    /// Simulation mode: load-disturbance (desired-trajectory joint torques as a disturbance on
    /// independent motors, the paper) or coupled (motors and links integrated together)
    /// [default: the study's, load-disturbance].
    #[arg(long, value_parser = PossibleValuesParser::new(Mode::NAMES).try_map(|s| s.parse::<Mode>()))]
    pub mode: Option<Mode>,
    /// The design: link-1 and links-2-3 infill (%), e.g. 60,60 [default: the study's].
    #[arg(long, value_name = "A,B")]
    pub infill: Option<InfillPair>,
    /// Motor preset: ege_kucuk_2023 (La read as 0.121 mH) or ege_kucuk_2023_printed
    /// (Table 5 as printed, La = 0.121 H) [default: the study's].
    #[arg(long, value_name = "PRESET", value_parser = PossibleValuesParser::new(MOTOR_PRESETS))]
    pub motor: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Arguments of `limbkit leg optimize`.
#[derive(Debug, Args)]
pub(crate) struct LegOptimizeArgs {
    /// Study file (TOML). Without it, the built-in paper case runs.
    pub study: Option<PathBuf>,
    /// Print the built-in study file and exit.
    #[arg(long)]
    pub print_default: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub(crate) fn run(args: &LegArgs, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        LegCommand::Simulate(a) => simulate(a),
        LegCommand::Optimize(a) => optimize(a, quiet),
    }
}

/// Reads the study and the files it names (relative to the study file).
fn prepare(
    path: Option<&Path>,
    motor: Option<&str>,
) -> Result<(limbkit::study::StudySource, LegStudy, LegCase), CliError> {
    let src = study_source(path, "leg", leg::DEFAULT_STUDY)?;
    let mut study = leg::load(&src)?;
    if let Some(m) = motor {
        study.motor.preset = m.to_string();
    }
    let mut files = BTreeMap::new();
    for f in study.files() {
        let p = relative_to_study(path, &f);
        let text = read_text(&p, &format!("'{f}' (named in the study)"))?;
        files.insert(f, text);
    }
    let case = study.prepare(&files)?;
    Ok((src, study, case))
}

fn simulate(a: &SimulateArgs) -> Result<(), CliError> {
    if a.print_default {
        out!("{}", leg::DEFAULT_STUDY);
        return Ok(());
    }
    let (src, _study, case) = prepare(a.study.as_deref(), a.motor.as_deref())?;
    let design = case.design_with(a.infill)?;
    let mode = a.mode.unwrap_or(case.mode);
    a.output.precheck()?;
    let sim = case.simulate(&design, mode, a.output.out.is_some())?;
    if a.output.out.is_some() {
        a.output.write(&sim.outputs(&case, &src)?)?;
    }
    match a.output.format {
        Format::Json => a.output.print_json(&sim)?,
        Format::Table => {
            outln!("{}", sim.headline());
            if let Some(d) = &sim.outcome.divergence {
                outln!(
                    "DIVERGED at t = {:.4} s, joint {}: {}",
                    d.t_s,
                    d.joint + 1,
                    d.reason
                );
            }
            print_table(&sim.table());
        }
    }
    Ok(())
}

fn optimize(a: &LegOptimizeArgs, quiet: bool) -> Result<(), CliError> {
    if a.print_default {
        out!("{}", leg::DEFAULT_STUDY);
        return Ok(());
    }
    let t0 = std::time::Instant::now();
    let (src, _study, case) = prepare(a.study.as_deref(), None)?;
    a.output.precheck()?;
    let cancel = cancel_flag(quiet);
    let bar = Bar::new(quiet);
    let control = Control {
        cancel: Some(cancel),
        progress: &bar,
    };
    let out = case.optimize(control)?;
    let computed = t0.elapsed();
    if a.output.out.is_some() {
        a.output.write(&out.outputs(&case, &src)?)?;
    }
    if cancel.load(Ordering::Relaxed) {
        eprintln!("cancelled: reporting the best so far of the PSO runs made");
    }
    match a.output.format {
        Format::Json => a.output.print_json(&out)?,
        Format::Table => {
            outln!("{}", out.headline());
            outln!("{}", out.binding_note());
            print_table(&out.repeats_table());
            outln!("Table 6 (limbkit's model): average power per actuator");
            print_table(&out.table6());
            outln!("Table 7 (limbkit's model): battery life");
            print_table(&out.table7());
        }
    }
    if !quiet && a.output.format == Format::Table {
        eprintln!(
            "leg optimize: {:.3} s wall (study, model precompute, {} designs, {} PSO repeats, Table 6 simulations)",
            computed.as_secs_f64(),
            out.details.n_designs,
            out.pso.repeats.len()
        );
    }
    Ok(())
}
