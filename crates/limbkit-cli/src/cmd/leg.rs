//! `limbkit leg simulate|optimize|tune|pareto`: the seed-001 leg energy study.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Args, Subcommand};
use limbkit::actuator::Mode;
use limbkit::optimize::Control;
use limbkit::study::leg::{self, DesignSpace, InfillPair, LegCase, LegStudy};

use crate::cli::common::{
    Bar, CliError, Format, OutputArgs, cancel_flag, print_front, print_table, read_text,
    relative_to_study, study_source,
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
    /// Find PID gains per joint for the simulated plant: a seeded PSO over log-gains
    /// minimising ITAE plus an energy weight, with every loop's spectral radius ≤ 0.98, no
    /// sustained saturation and tracking within the tolerance; prints the gains as a
    /// study-file fragment.
    Tune(TuneArgs),
    /// The Pareto front of 2 or 3 of energy per cycle, end-point deflection and link mass
    /// (`[pareto]`) over the paper's infill space by NSGA-II, every constraint kept: each
    /// front point with its design, objectives and a study file that re-runs it; scatter
    /// plots, the hypervolume over generations, report.html.
    Pareto(ParetoArgs),
}

/// Arguments of `limbkit leg pareto`.
#[derive(Debug, Args)]
pub(crate) struct ParetoArgs {
    /// Study file (TOML). Without it, the built-in paper case runs.
    pub study: Option<PathBuf>,
    /// Print the built-in study file and exit.
    #[arg(long)]
    pub print_default: bool,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Arguments of `limbkit leg tune`.
#[derive(Debug, Args)]
pub(crate) struct TuneArgs {
    /// Study file (TOML). Without it, the built-in paper case runs.
    pub study: Option<PathBuf>,
    /// The plant: coupled (motors and links integrated together) or load-disturbance.
    #[arg(long, default_value = "coupled", value_parser = PossibleValuesParser::new(Mode::NAMES).try_map(|s| s.parse::<Mode>()))]
    pub mode: Mode,
    /// Seed of the PSO (same seed, same gains, with any number of threads).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Swarm size.
    #[arg(long, default_value_t = 16)]
    pub particles: usize,
    /// Generations after the initial swarm.
    #[arg(long, default_value_t = 24)]
    pub generations: usize,
    /// Energy weight w of the objective ITAE/(tol·T²/2) + w·E/E_start.
    #[arg(long, default_value_t = 0.1)]
    pub energy_weight: f64,
    #[command(flatten)]
    pub output: OutputArgs,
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
    /// Motor: a preset, ege_kucuk_2023 (Table 5, La read as 0.121 mH, Ke = Kt),
    /// ege_kucuk_2023_printed (Table 5 as printed: La = 0.121 H, Kb ≠ Km) or
    /// ege_kucuk_2023_printed_kb (La in mH, printed Kb), or any catalog motor
    /// (`limbkit motor list`, e.g. maxon_ec45flat_70w_24v) [default: the study's].
    #[arg(long, value_name = "NAME")]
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
    /// Design space: drive (infills, a gear ratio and a motor per joint) or paper (seed 001's
    /// two infills); default: the study's `[optimize] space`.
    #[arg(long, value_parser = PossibleValuesParser::new(DesignSpace::NAMES).try_map(|s| s.parse::<DesignSpace>()))]
    pub space: Option<DesignSpace>,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub(crate) fn run(args: &LegArgs, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        LegCommand::Simulate(a) => simulate(a),
        LegCommand::Optimize(a) => optimize(a, quiet),
        LegCommand::Tune(a) => tune(a, quiet),
        LegCommand::Pareto(a) => pareto(a, quiet),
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
        let mut files = sim.outputs(&case, &src)?;
        // OpenSim storage files of the trace (angles.sto, torques.sto, motors.sto).
        sim.add_sto(&mut files)?;
        a.output.write(&files)?;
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
            let b = sim.battery_line();
            if !b.is_empty() {
                outln!("{b}");
            }
            outln!("{}", sim.balance_line());
            print_table(&sim.energy_table());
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
    if a.space.unwrap_or(case.optimize.space) == DesignSpace::Drive {
        return optimize_drive(a, quiet, &case, &src, control, t0);
    }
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
            outln!("{}", out.feasibility_sentence());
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

/// `leg optimize` on the drive space: oracle, PSO repeats, optimum per joint.
fn optimize_drive(
    a: &LegOptimizeArgs,
    quiet: bool,
    case: &LegCase,
    src: &limbkit::study::StudySource,
    control: Control<'_>,
    t0: std::time::Instant,
) -> Result<(), CliError> {
    let out = case.optimize_drive(control)?;
    let computed = t0.elapsed();
    if a.output.out.is_some() {
        a.output.write(&out.outputs(case, src)?)?;
    }
    match a.output.format {
        Format::Json => a.output.print_json(&out)?,
        Format::Table => {
            outln!("{}", out.headline());
            outln!("{}", out.design_line());
            print_table(&out.optimum_table());
            outln!("{}", out.interior);
            outln!("{}", out.pso_sentence());
            print_table(&out.repeats_table());
            for c in &out.conventions {
                outln!("convention: {c}");
            }
        }
    }
    if !quiet && a.output.format == Format::Table {
        eprintln!(
            "leg optimize --space drive: {:.3} s wall (study, {} joint drives, oracle over {} designs, {} PSO repeats)",
            computed.as_secs_f64(),
            3 * case.optimize.ratios.len() * case.drive_motors.as_ref().map_or(0, Vec::len),
            out.oracle.designs,
            out.repeats.len()
        );
    }
    Ok(())
}

fn tune(a: &TuneArgs, quiet: bool) -> Result<(), CliError> {
    let (_src, _study, case) = prepare(a.study.as_deref(), None)?;
    a.output.precheck()?;
    let spec = leg::TuneSpec {
        mode: a.mode,
        seed: a.seed,
        particles: a.particles,
        generations: a.generations,
        energy_weight: a.energy_weight,
    };
    let cancel = cancel_flag(quiet);
    let bar = Bar::new(quiet);
    let out = case.tune(
        &spec,
        Control {
            cancel: Some(cancel),
            progress: &bar,
        },
    )?;
    if a.output.out.is_some() {
        a.output.write(&out.outputs()?)?;
    }
    match a.output.format {
        Format::Json => a.output.print_json(&out)?,
        Format::Table => {
            outln!(
                "leg tune ({} mode, seed {}, {} evaluations): {}",
                spec.mode,
                spec.seed,
                out.evaluations,
                if out.feasible {
                    "every constraint met"
                } else {
                    "NO gain set met every constraint; the best found is shown"
                }
            );
            print_table(&out.table());
            out!("{}", out.fragment);
        }
    }
    Ok(())
}

fn pareto(a: &ParetoArgs, quiet: bool) -> Result<(), CliError> {
    if a.print_default {
        out!("{}", leg::DEFAULT_STUDY);
        return Ok(());
    }
    let (src, _study, case) = prepare(a.study.as_deref(), None)?;
    a.output.precheck()?;
    let cancel = cancel_flag(quiet);
    let bar = Bar::new(quiet);
    let out = case.pareto(
        &src,
        Control {
            cancel: Some(cancel),
            progress: &bar,
        },
    )?;
    if a.output.out.is_some() {
        a.output.write(&leg::pareto_outputs(&out, &src)?)?;
    }
    if cancel.load(Ordering::Relaxed) {
        eprintln!("cancelled: reporting the front of the generations run");
    }
    match a.output.format {
        Format::Json => a.output.print_json(&out)?,
        Format::Table => {
            let objectives: Vec<String> = out
                .objectives
                .iter()
                .map(|o| format!("{} ({})", o.label, o.unit))
                .collect();
            outln!(
                "leg pareto: {} ({} designs on the front of {}; {} evaluations, {} of them feasible, repeats counted; status {})",
                src.name,
                out.front.len(),
                objectives.join(", "),
                out.evaluations,
                out.feasible,
                out.status.as_str()
            );
            print_front(&out);
        }
    }
    if !quiet && a.output.format == Format::Table {
        eprintln!("leg pareto: {:.3} s for the search", out.elapsed_ms / 1e3);
    }
    Ok(())
}
