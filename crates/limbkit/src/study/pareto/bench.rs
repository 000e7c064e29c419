//! `limbkit optimize pareto`: NSGA-II on ZDT1–3 or DTLZ2, the front, its exact hypervolume
//! against the reference point (1.1 per objective) and its IGD against 1000 points of the
//! analytic front (DTLZ2: the 1035-point Das–Dennis lattice, p = 44).

use serde::Serialize;

use crate::optimize::multi_testfns::{MultiFunction, MultiTestProblem};
use crate::optimize::pso::Control;
use crate::optimize::{Nsga2, hypervolume, igd};
use crate::study::error::Error;

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ParetoBench {
    /// The test problem.
    pub problem: MultiFunction,
    /// Population size (even, ≥ 4).
    pub population: usize,
    /// Generations after the initial population.
    pub generations: usize,
    /// The run's seed.
    pub seed: u64,
}

/// The result, as `--format json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParetoBenchOutcome {
    /// The problem's name.
    pub problem: &'static str,
    /// Population size.
    pub population: usize,
    /// Generations run.
    pub generations: usize,
    /// The seed.
    pub seed: u64,
    /// Evaluations.
    pub evaluations: u64,
    /// The final front's objective vectors, sorted by f1.
    pub front: Vec<Vec<f64>>,
    /// Exact hypervolume of the front against `reference_point`.
    pub hypervolume: f64,
    /// The hypervolume reference point.
    pub reference_point: Vec<f64>,
    /// IGD of the front against the analytic front.
    pub igd: f64,
    /// Hypervolume of the analytic front (the same sample as for IGD).
    pub hypervolume_true_front: f64,
    /// Wall time of the run (ms).
    pub elapsed_ms: f64,
}

/// Runs NSGA-II (pymoo's default operators, [`Nsga2::default`]) on the problem.
///
/// # Errors
/// [`Error::Optimize`] for an invalid population or generation count.
pub fn run(b: &ParetoBench, control: Control<'_>) -> Result<ParetoBenchOutcome, Error> {
    let p = MultiTestProblem::new(b.problem);
    let s = Nsga2::builder()
        .population(b.population)
        .generations(b.generations)
        .build()?;
    let out = s.minimize_with(&p, b.seed, control)?;
    let front = out.front_objectives();
    let reference = p.reference_point();
    let truth = p.pareto_front(1000);
    Ok(ParetoBenchOutcome {
        problem: b.problem.name(),
        population: b.population,
        generations: out.generations,
        seed: b.seed,
        evaluations: out.evaluations,
        hypervolume: hypervolume(&front, &reference)?,
        igd: igd(&front, &truth)?,
        hypervolume_true_front: hypervolume(&truth, &reference)?,
        reference_point: reference,
        front,
        elapsed_ms: out.elapsed.as_secs_f64() * 1e3,
    })
}
