//! `limbkit sweep plan|run|merge|slurm`: design sweeps over study-file values, split into
//! shards (Slurm job arrays) and merged (the library's `study::sweep`).

use std::path::PathBuf;

use clap::{Args, Subcommand};
use limbkit::study::sweep::{self, Shard, SlurmOptions};

use crate::cli::common::{Bar, CliError, Format, cancel_flag, finite, read_text};

/// Arguments of `limbkit sweep`.
#[derive(Debug, Args)]
pub(crate) struct SweepArgs {
    #[command(subcommand)]
    pub command: SweepCommand,
}

/// The `sweep` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum SweepCommand {
    /// Expand a sweep file into case study files and a manifest (content hash and seed per
    /// case) in DIR.
    #[command(
        after_help = "A sweep file names the base study and its axes:\n  study = \"knee\"            # or \"leg\"; base = \"my_knee.toml\" to start from a file\n  [[axis]]\n  field = \"demand.body_mass\"\n  values = [\"80 kg\", \"100 kg\", \"120 kg\"]\n  [sampling]\n  kind = \"grid\"             # or \"lhs\" with n and seed, over axes given as range = [lo, hi]\nSee the library's study::sweep::spec for [set], [output] metrics and [pareto]."
    )]
    Plan(PlanArgs),
    /// Run this shard's cases (all without --shard or Slurm's array variables), skipping done
    /// ones; each result is written atomically to DIR/results/.
    Run(RunArgs),
    /// Gather every result into DIR/merged/: cases.csv, cases.parquet, pareto.csv, summary.json,
    /// report.html; names the missing and failed cases.
    Merge(MergeArgs),
    /// Write DIR/slurm/run.sbatch (a job array of N tasks running `sweep run`), merge.sbatch
    /// (`sweep merge`) and submit.sh (the array, then the merge with --dependency=afterok).
    Slurm(SlurmArgs),
}

/// Arguments of `limbkit sweep plan`.
#[derive(Debug, Args)]
pub(crate) struct PlanArgs {
    /// The sweep file.
    pub sweep: PathBuf,
    /// The sweep directory to create.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace DIR if it exists and is not empty.
    #[arg(long)]
    pub force: bool,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `limbkit sweep run`.
#[derive(Debug, Args)]
pub(crate) struct RunArgs {
    /// The sweep directory.
    pub dir: PathBuf,
    /// This shard, I/N with 0 <= I < N (default: SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT
    /// when set, else the whole sweep). Case k belongs to shard k mod N.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `limbkit sweep merge`.
#[derive(Debug, Args)]
pub(crate) struct MergeArgs {
    /// The sweep directory.
    pub dir: PathBuf,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Arguments of `limbkit sweep slurm`.
#[derive(Debug, Args)]
pub(crate) struct SlurmArgs {
    /// The sweep directory (as the cluster's nodes see it; made absolute).
    pub dir: PathBuf,
    /// Number of array tasks (shards).
    #[arg(long, allow_negative_numbers = true)]
    pub array: usize,
    /// Slurm partition.
    #[arg(long)]
    pub partition: Option<String>,
    /// Time limit per task (Slurm's format: minutes, or HH:MM:SS).
    #[arg(long)]
    pub time: Option<String>,
    /// CPUs per task (the task's cases run in parallel on them).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub cpus: usize,
    /// The limbkit program the tasks run [default: this one].
    #[arg(long)]
    pub program: Option<PathBuf>,
}

fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    finite(value)?;
    let s = serde_json::to_string_pretty(value).map_err(|e| CliError::Internal(e.to_string()))?;
    outln!("{s}");
    Ok(())
}

fn absolute(p: &std::path::Path) -> Result<PathBuf, CliError> {
    std::path::absolute(p).map_err(|e| CliError::Input(format!("{}: {e}", p.display())))
}

pub(crate) fn run(args: &SweepArgs, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        SweepCommand::Plan(a) => {
            let text = read_text(&a.sweep, "sweep file")?;
            let src = limbkit::study::StudySource::new(a.sweep.display().to_string(), text);
            let base = absolute(&a.sweep)?
                .parent()
                .map(PathBuf::from)
                .unwrap_or_default();
            let plan = sweep::plan(&src, &base)?;
            sweep::write_plan(&a.out, &plan, a.force)?;
            let m = &plan.manifest;
            match a.format {
                Format::Json => print_json(m)?,
                Format::Table => outln!(
                    "planned {} {} cases over {} in {}",
                    m.cases.len(),
                    m.study.name(),
                    m.axes.join(", "),
                    a.out.display()
                ),
            }
        }
        SweepCommand::Run(a) => {
            let shard = match a.shard {
                Some(s) => s,
                None => Shard::from_env(|k| std::env::var(k).ok())?.unwrap_or(Shard::ALL),
            };
            let bar = Bar::new(quiet);
            let r = sweep::run(&a.dir, shard, Some(cancel_flag(quiet)), &bar)?;
            match a.format {
                Format::Json => print_json(&r)?,
                Format::Table => outln!(
                    "shard {}/{}: {} cases, {} already done, {} ran ok, {} failed{} ({:.2} s)",
                    r.shard,
                    r.shards,
                    r.assigned,
                    r.skipped,
                    r.ok,
                    r.failed,
                    if r.cancelled { ", cancelled" } else { "" },
                    r.elapsed_s
                ),
            }
            if r.cancelled {
                return Err(CliError::Internal("cancelled before every case ran".into()));
            }
        }
        SweepCommand::Merge(a) => {
            let out = sweep::merge_and_write(&a.dir)?;
            match a.format {
                Format::Json => print_json(&out)?,
                Format::Table => {
                    outln!(
                        "{} cases: {} ok, {} failed, {} missing; {} on the Pareto front; wrote {}",
                        out.cases,
                        out.ok,
                        out.failed.len(),
                        out.missing.len(),
                        out.pareto.len(),
                        a.dir.join("merged").display()
                    );
                    for f in &out.failed {
                        outln!("failed {}: {}", f.id, f.error);
                    }
                    if !out.missing.is_empty() {
                        outln!("missing: {}", out.missing.join(", "));
                    }
                }
            }
        }
        SweepCommand::Slurm(a) => {
            let dir = absolute(&a.dir)?;
            let program = match &a.program {
                Some(p) => absolute(p)?,
                None => std::env::current_exe()
                    .map_err(|e| CliError::Internal(format!("the program's path: {e}")))?,
            };
            let o = SlurmOptions {
                array: a.array,
                partition: a.partition.clone(),
                time: a.time.clone(),
                cpus: a.cpus,
                program: program.display().to_string(),
            };
            sweep::write_scripts(&dir, &o)?;
            outln!(
                "wrote {0}/slurm/run.sbatch ({1} tasks), merge.sbatch, submit.sh; submit with {0}/slurm/submit.sh",
                dir.display(),
                a.array
            );
        }
    }
    Ok(())
}
