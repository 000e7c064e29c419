//! The command tree (clap derive): [`Cli`] and its [`Command`]s, each holding the arguments
//! that its `cmd/*` module defines. Dispatch is in `main.rs`; the shared pieces are in
//! [`common`].

pub(crate) mod common;

use clap::{Parser, Subcommand};

use self::common::StudyCommandArgs;

/// limbkit: design, simulate and optimise powered prosthetic legs.
#[derive(Debug, Parser)]
#[command(name = "limbkit", version, about = "limbkit: design, simulate and optimise powered prosthetic legs", long_about = None)]
#[command(
    after_help = "Units: every quantity may carry its unit (\"30 mm\", \"33 deg\", \"2910 g\"); a bare number is SI.\nExit codes: 0 success, 2 bad input, 1 internal error."
)]
pub(crate) struct Cli {
    /// Hide progress bars.
    #[arg(long, short, global = true)]
    pub quiet: bool,
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Run every built-in paper study and compare with the papers' printed numbers.
    Reproduce(crate::cmd::reproduce::ReproduceArgs),
    /// Battery runtime, gait cycles and steps per charge from average power (seed 001 Table 7).
    Battery(StudyCommandArgs),
    /// Gait recordings to strides, mean ± SD curves and design targets (seed 000 Figure 6).
    Gait(crate::cmd::gait::GaitArgs),
    /// Cycloidal disc design, validation and CAD export (seed 000 Eqs 1–3, Table 4).
    Cycloid(crate::cmd::cycloid::CycloidArgs),
    /// Particle swarm optimisation: benchmarks on test functions and engineering problems.
    Optimize(crate::cmd::optimize::OptimizeArgs),
    /// Serial-chain kinematics, dynamics and stiffness of a DH/URDF model (seed 001 Section 2).
    Chain(crate::cmd::chain::ChainArgs),
    /// Four-bar knee linkage: analysis and PSO synthesis against gait (seed 000 Section 3.2).
    Fourbar(crate::cmd::fourbar::FourbarArgs),
    /// The whole knee design of seed 000: synthesis, cycloid, torque chain, demand check, report.
    Knee(crate::cmd::knee::KneeArgs),
    /// Motors from datasheets: the built-in catalog, one motor's values and sources, and the
    /// consistency check of a motor file.
    Motor(crate::cmd::motor::MotorArgs),
    /// Leg energy study: DC motors under PID, energy per gait cycle, infill optimisation,
    /// battery life (seed 001 Sections 5-8).
    Leg(crate::cmd::leg::LegArgs),
    /// The local web app: four-bar, cycloid, knee study and leg energy pages over a JSON API
    /// (`/api/v1/...`, the same documents as `--format json`), on 127.0.0.1:8765 by default.
    Serve(crate::cmd::serve::ServeArgs),
    /// Design sweeps over study-file values (grid or Latin hypercube): plan, run in shards
    /// (Slurm job arrays), merge into CSV/Parquet with a Pareto front over the cases.
    Sweep(crate::cmd::sweep::SweepArgs),
}
