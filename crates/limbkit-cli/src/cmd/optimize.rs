//! `limbkit optimize bench`: the PSO on standard test functions and engineering problems.

use clap::builder::TypedValueParser;
use clap::{Args, Subcommand};
use limbkit::optimize::engineering::Engineering;
use limbkit::optimize::multi_testfns::MultiFunction;
use limbkit::optimize::testfns::Function;
use limbkit::optimize::{Control, Topology};
use limbkit::study::bench::{self, BenchSpec, BenchTarget, Variant};
use limbkit::study::pareto::{ParetoBench, bench as pareto};

use crate::cli::common::{
    Bar, CliError, Format, OutputArgs, cancel_flag, finite, flag_name, named_values, print_table,
};

/// Arguments of `limbkit optimize`.
#[derive(Debug, Args)]
pub(crate) struct OptimizeArgs {
    #[command(subcommand)]
    pub command: OptimizeCommand,
}

/// The `optimize` subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum OptimizeCommand {
    /// Run the PSO on a test function or an engineering problem for seeds 0..S−1: per-seed best
    /// values, median, success rate and time per run.
    Bench(BenchArgs),
    /// NSGA-II on a multi-objective test problem (ZDT1–3, DTLZ2): the front, its exact
    /// hypervolume against the reference point (1.1 per objective) and its IGD against the
    /// analytic front.
    Pareto(ParetoArgs),
}

fn multi_problems() -> impl TypedValueParser<Value = MultiFunction> {
    named_values(MultiFunction::ALL.map(|f| (f.name(), f.description().to_string())))
}

/// Arguments of `limbkit optimize pareto`.
#[derive(Debug, Args)]
pub(crate) struct ParetoArgs {
    /// Test problem.
    #[arg(long, value_parser = multi_problems())]
    pub problem: MultiFunction,
    /// Population size (even, at least 4).
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    pub population: usize,
    /// Generations after the initial population.
    #[arg(long, default_value_t = 250, allow_negative_numbers = true)]
    pub generations: usize,
    /// The run's seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

fn functions() -> impl TypedValueParser<Value = Function> {
    named_values(Function::ALL.map(|f| (f.name(), f.description().to_string())))
}

fn problems() -> impl TypedValueParser<Value = Engineering> {
    named_values(Engineering::ALL.map(|p| (p.name(), p.description())))
}

fn variants() -> impl TypedValueParser<Value = Variant> {
    named_values(Variant::ALL.map(|v| (v.name(), v.description().to_string())))
}

fn topologies() -> impl TypedValueParser<Value = Topology> {
    named_values(Topology::NAMED.map(|(name, _, help)| (name, help.to_string())))
}

/// Arguments of `limbkit optimize bench`.
#[derive(Debug, Args)]
pub(crate) struct BenchArgs {
    /// Test function to minimise [default: rastrigin, when no --problem is given].
    #[arg(long, value_parser = functions())]
    pub function: Option<Function>,
    /// Engineering problem to minimise (instead of a function).
    #[arg(long, value_parser = problems(), conflicts_with_all = ["function", "dim", "shift"])]
    pub problem: Option<Engineering>,
    /// Dimension D of the test function.
    #[arg(long, default_value_t = 10, allow_negative_numbers = true)]
    pub dim: usize,
    /// Move the function's optimum off the origin (to [1.2, −2.3, 3.1, 0.7, −1.6, 2.4, −0.4,
    /// 1.9, −3.2, 0.9], repeated for D ≠ 10).
    #[arg(long)]
    pub shift: bool,
    /// Swarm size [default: 40 for functions, 50 for problems].
    #[arg(long, allow_negative_numbers = true)]
    pub particles: Option<usize>,
    /// Generations after the initial swarm [default: 200 for functions, 400 for problems].
    #[arg(long, allow_negative_numbers = true)]
    pub generations: Option<usize>,
    /// Number of seeds S; runs use seeds 0..S−1.
    #[arg(long, default_value_t = 30, allow_negative_numbers = true)]
    pub seeds: u64,
    /// Velocity rule.
    #[arg(long, value_parser = variants(), default_value_t = Variant::Constriction)]
    pub variant: Variant,
    /// Topology [default: gbest for functions, ring for problems].
    #[arg(long, value_parser = topologies())]
    pub topology: Option<Topology>,
    /// A run succeeds when its feasible best f is at most this [default: f* + 1e-6 for
    /// functions, 1.005 × best known for problems].
    #[arg(long, allow_negative_numbers = true)]
    pub target: Option<f64>,
    #[command(flatten)]
    pub output: OutputArgs,
}

pub(crate) fn run(args: &OptimizeArgs, quiet: bool) -> Result<(), CliError> {
    match &args.command {
        OptimizeCommand::Bench(b) => run_bench(b, quiet),
        OptimizeCommand::Pareto(p) => run_pareto(p, quiet),
    }
}

/// The flag of a [`BenchSpec`] field (`success_target` is `--target`).
fn bench_flag(field: &str) -> String {
    match field {
        "success_target" => "--target".to_string(),
        f => flag_name(f),
    }
}

/// A library error as the user sees it here: a field it names is shown as its flag.
fn with_flags(e: limbkit::Error) -> CliError {
    match e {
        limbkit::Error::Invalid(mut i) => {
            i.field = bench_flag(&i.field);
            limbkit::Error::Invalid(i).into()
        }
        e => e.into(),
    }
}

fn run_bench(a: &BenchArgs, quiet: bool) -> Result<(), CliError> {
    let target = match (a.function, a.problem) {
        (_, Some(p)) => BenchTarget::Problem(p),
        (f, None) => BenchTarget::Function {
            function: f.unwrap_or(Function::Rastrigin),
            dim: a.dim,
            shift: a.shift,
        },
    };
    let spec = BenchSpec {
        target,
        particles: a.particles,
        generations: a.generations,
        seeds: a.seeds,
        variant: a.variant,
        topology: a.topology,
        success_target: a.target,
    };
    // Validate before any work or output.
    spec.pso().map_err(with_flags)?;
    a.output.precheck()?;
    let cancel = cancel_flag(quiet);
    let bar = Bar::new(quiet);
    let control = Control {
        cancel: Some(cancel),
        progress: &bar,
    };
    let out = bench::run(&spec, control).map_err(with_flags)?;
    if a.output.out.is_some() {
        a.output.write(&out.outputs()?)?;
    }
    if out.cancelled {
        eprintln!("cancelled: reporting the best so far of the runs made");
    }
    match a.output.format {
        Format::Json => a.output.print_json(&out)?,
        Format::Table => {
            outln!("{}", out.headline());
            print_table(&out.table());
            print_table(&out.summary_table());
        }
    }
    Ok(())
}

fn run_pareto(a: &ParetoArgs, quiet: bool) -> Result<(), CliError> {
    let spec = ParetoBench {
        problem: a.problem,
        population: a.population,
        generations: a.generations,
        seed: a.seed,
    };
    let control = Control::with_cancel(cancel_flag(quiet));
    let out = pareto::run(&spec, control).map_err(with_flags)?;
    match a.format {
        Format::Json => print_json(&out)?,
        Format::Table => {
            outln!(
                "{}: {} front points after {} generations ({} evaluations, {:.1} ms)",
                out.problem,
                out.front.len(),
                out.generations,
                out.evaluations,
                out.elapsed_ms
            );
            outln!(
                "hypervolume {:.6} against {:?} (analytic front {:.6}); IGD {:.6}",
                out.hypervolume,
                out.reference_point,
                out.hypervolume_true_front,
                out.igd
            );
        }
    }
    Ok(())
}

/// One JSON document on stdout, refused if it holds a non-finite number.
fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    finite(value)?;
    let s = serde_json::to_string_pretty(value).map_err(|e| CliError::Internal(e.to_string()))?;
    outln!("{s}");
    Ok(())
}
