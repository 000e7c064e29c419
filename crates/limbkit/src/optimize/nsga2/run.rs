//! The NSGA-II run (Deb et al. 2002, Section III-C): a population of N, per generation N
//! children by binary tournament (lower rank wins, then larger crowding distance, then the first
//! drawn), SBX and mutation in pairs, then the best N of parents ∪ children by rank and crowding
//! (elitism). A run never fails once started: it ends with a [`Status`].
//!
//! Random draws, all from one ChaCha8 generator seeded with the run's seed, in this fixed order:
//! the initial population (individual by individual, variable by variable, one uniform each,
//! start points drawing none), then per generation: 2N tournament indices, then per pair one
//! crossover uniform, three per variable for crossover and two per variable and child for
//! mutation. Evaluation is a pure function of each child, in parallel or not; sorting and
//! selection run serially. The same seed therefore gives bit-identical fronts with any number of
//! threads.

use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rayon::prelude::*;
use serde::Serialize;

use super::operators::{crossover, index, mutate, uniform};
use super::settings::Nsga2;
use super::sort::Sorter;
use crate::optimize::error::OptimizeError;
use crate::optimize::indicators::hypervolume;
use crate::optimize::multi::MultiProblem;
use crate::optimize::outcome::Status;
use crate::optimize::problem::Evaluation;
use crate::optimize::pso::{Control, Parallelism};
use crate::optimize::space::Point;

/// Auto parallelism switches to rayon above this serial time per population evaluation.
const AUTO_PARALLEL_THRESHOLD: Duration = Duration::from_micros(200);

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Individual {
    /// Decoded design values (continuous values, integers, level indices), in space order.
    pub x: Vec<f64>,
    /// Objective values f_j(x), the problem's units.
    pub f: Vec<f64>,
    /// Constraint values g_k(x) (≤ 0 is satisfied).
    pub g: Vec<f64>,
    /// Total violation Σ max(0, g_k) (+∞ for a non-finite value); 0 when feasible.
    pub violation: f64,
    /// Every constraint within the tolerance and every value finite.
    pub feasible: bool,
    /// Non-domination rank in the final population (0 = first front).
    pub rank: usize,
}

/// One generation's record (entry 0 is the initial population).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GenerationRecord {
    /// Generation number.
    pub generation: usize,
    /// Evaluations so far.
    pub evaluations: u64,
    /// Size of the first front (feasible points only; 0 when none is feasible).
    pub front_size: usize,
    /// Hypervolume of the feasible first front against the settings' reference, if one was set.
    pub hypervolume: Option<f64>,
}

/// One evaluated design as the archive keeps it ([`Nsga2Builder::archive`](super::Nsga2Builder::archive)).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Archived {
    /// Generation the design was made in (0 = the initial population).
    pub generation: usize,
    /// Objective values f_j(x) (+∞ where the problem gave a non-finite value).
    pub f: Vec<f64>,
    /// Every constraint met and every value finite.
    pub feasible: bool,
}

/// The result of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Nsga2Outcome {
    /// The seed.
    pub seed: u64,
    /// Why the run ended: `max_generations`, `cancelled`, or `no_feasible_point`.
    pub status: Status,
    /// Generations run after the initial population.
    pub generations: usize,
    /// Evaluations of the problem.
    pub evaluations: u64,
    /// The feasible non-dominated designs of the final population, duplicates of an objective
    /// vector removed, sorted by f_1 then f_2 …
    pub front: Vec<Individual>,
    /// The final population, in survival order.
    pub population: Vec<Individual>,
    /// Per-generation records.
    pub history: Vec<GenerationRecord>,
    /// Every evaluated design's objectives, in evaluation order (empty unless archiving).
    pub archive: Vec<Archived>,
    /// Per generation (entry 0: the initial population), the objective vectors of the feasible
    /// first front of the surviving population (empty unless archiving).
    pub fronts: Vec<Vec<Vec<f64>>>,
    /// Wall time of the run (not part of the deterministic result).
    #[serde(skip)]
    pub elapsed: Duration,
}

impl Nsga2Outcome {
    /// The front's objective vectors.
    pub fn front_objectives(&self) -> Vec<Vec<f64>> {
        self.front.iter().map(|i| i.f.clone()).collect()
    }
}

impl Nsga2 {
    /// Minimises every objective of `problem` from `seed` (no cancellation).
    ///
    /// # Errors
    /// [`OptimizeError::Problem`] when the problem has no objective or the hypervolume reference
    /// has another number of objectives.
    pub fn minimize<P: MultiProblem + ?Sized>(
        &self,
        problem: &P,
        seed: u64,
    ) -> Result<Nsga2Outcome, OptimizeError> {
        self.minimize_with(problem, seed, Control::default())
    }

    /// As [`Nsga2::minimize`], stopping between generations when `control.cancel` is raised.
    ///
    /// # Errors
    /// As [`Nsga2::minimize`].
    pub fn minimize_with<P: MultiProblem + ?Sized>(
        &self,
        problem: &P,
        seed: u64,
        control: Control<'_>,
    ) -> Result<Nsga2Outcome, OptimizeError> {
        let m = problem.objectives();
        if m == 0 {
            return Err(OptimizeError::Problem {
                reason: "a multi-objective problem needs at least one objective".into(),
            });
        }
        if let Some(r) = self.hypervolume_reference.as_ref().filter(|r| r.len() != m) {
            return Err(OptimizeError::Problem {
                reason: format!(
                    "the hypervolume reference has {} values for {m} objectives",
                    r.len()
                ),
            });
        }
        Ok(Run::new(self, problem, seed).execute(control))
    }
}

/// The survivors while they are gathered (no allocation per generation).
struct Scratch {
    x: Vec<f64>,
    f: Vec<f64>,
    g: Vec<f64>,
    cv: Vec<f64>,
    feasible: Vec<bool>,
}

/// Flat row-major buffers for parents (rows 0..N) and children (rows N..2N).
struct Run<'p, P: ?Sized> {
    s: &'p Nsga2,
    problem: &'p P,
    seed: u64,
    rng: ChaCha8Rng,
    n: usize,
    d: usize,
    m: usize,
    c: usize,
    bounds: Vec<(f64, f64)>,
    x: Vec<f64>,
    f: Vec<f64>,
    g: Vec<f64>,
    cv: Vec<f64>,
    feasible: Vec<bool>,
    rank: Vec<usize>,
    crowd: Vec<f64>,
    sorter: Sorter,
    order: Vec<usize>,
    mating: Vec<usize>,
    scratch: Scratch,
    parallel: bool,
    evaluations: u64,
    history: Vec<GenerationRecord>,
    generation: usize,
    archive: Vec<Archived>,
    fronts: Vec<Vec<Vec<f64>>>,
}

impl<'p, P: MultiProblem + ?Sized> Run<'p, P> {
    fn new(s: &'p Nsga2, problem: &'p P, seed: u64) -> Self {
        let space = problem.space();
        let (n, d, m, c) = (
            s.population,
            space.dim(),
            problem.objectives(),
            problem.constraints(),
        );
        let bounds = space
            .relaxed_lo()
            .iter()
            .zip(space.relaxed_hi())
            .map(|(&l, &h)| (l, h))
            .collect();
        Self {
            s,
            problem,
            seed,
            rng: ChaCha8Rng::seed_from_u64(seed),
            n,
            d,
            m,
            c,
            bounds,
            x: vec![0.0; 2 * n * d],
            f: vec![0.0; 2 * n * m],
            g: vec![0.0; 2 * n * c],
            cv: vec![0.0; 2 * n],
            feasible: vec![false; 2 * n],
            rank: vec![0; n],
            crowd: vec![0.0; n],
            sorter: Sorter::default(),
            order: Vec::with_capacity(2 * n),
            mating: vec![0; n],
            scratch: Scratch {
                x: vec![0.0; n * d],
                f: vec![0.0; n * m],
                g: vec![0.0; n * c],
                cv: vec![0.0; n],
                feasible: vec![false; n],
            },
            parallel: s.parallelism == Parallelism::Parallel,
            evaluations: 0,
            history: Vec::new(),
            generation: 0,
            archive: Vec::new(),
            fronts: Vec::new(),
        }
    }

    /// Evaluates rows `from..from + n` and sets their violations.
    fn evaluate(&mut self, from: usize) {
        let (n, d, m, c) = (self.n, self.d, self.m, self.c);
        let xs = &self.x[from * d..(from + n) * d];
        let fs = &mut self.f[from * m..(from + n) * m];
        let gs = &mut self.g[from * c..(from + n) * c];
        let problem = self.problem;
        let auto = self.s.parallelism == Parallelism::Auto
            && self.evaluations == 0
            && rayon::current_num_threads() > 1;
        let t0 = Instant::now();
        if self.parallel {
            if c == 0 {
                fs.par_chunks_mut(m)
                    .zip(xs.par_chunks(d))
                    .for_each(|(fi, xi)| problem.evaluate(Point::new(xi), fi, &mut []));
            } else {
                fs.par_chunks_mut(m)
                    .zip(xs.par_chunks(d))
                    .zip(gs.par_chunks_mut(c))
                    .for_each(|((fi, xi), gi)| problem.evaluate(Point::new(xi), fi, gi));
            }
        } else if c == 0 {
            for (fi, xi) in fs.chunks_mut(m).zip(xs.chunks(d)) {
                problem.evaluate(Point::new(xi), fi, &mut []);
            }
        } else {
            for ((fi, xi), gi) in fs.chunks_mut(m).zip(xs.chunks(d)).zip(gs.chunks_mut(c)) {
                problem.evaluate(Point::new(xi), fi, gi);
            }
        }
        if auto && t0.elapsed() > AUTO_PARALLEL_THRESHOLD {
            self.parallel = true;
        }
        self.evaluations += n as u64;
        let tol = self.s.feasibility_tolerance;
        for i in from..from + n {
            let gi = &self.g[i * c..(i + 1) * c];
            let fi = &mut self.f[i * m..(i + 1) * m];
            // A non-finite objective makes the point infeasible with infinite violation (the
            // objective itself is then +∞ so it never looks good).
            let bad = fi.iter().any(|v| !v.is_finite());
            let e = Evaluation::new(if bad { f64::NAN } else { 0.0 }, gi, tol);
            if bad {
                fi.iter_mut().for_each(|v| *v = f64::INFINITY);
            }
            self.feasible[i] = e.feasible;
            self.cv[i] = if e.feasible {
                0.0
            } else {
                e.violation.max(f64::MIN_POSITIVE)
            };
            if self.s.archive {
                self.archive.push(Archived {
                    generation: self.generation,
                    f: fi.to_vec(),
                    feasible: e.feasible,
                });
            }
        }
    }

    fn initialise(&mut self) {
        let space = self.problem.space();
        let starts = self.problem.start_points();
        for i in 0..self.n {
            let row = &mut self.x[i * self.d..(i + 1) * self.d];
            let start = starts.get(i).filter(|p| p.len() == self.d);
            for (j, (v, &(lo, hi))) in space.variables().iter().zip(&self.bounds).enumerate() {
                let u = match start {
                    Some(p) => p[j].clamp(lo, hi),
                    None => lo + uniform(&mut self.rng) * (hi - lo),
                };
                row[j] = v.decode(u);
            }
        }
        self.evaluate(0);
        self.sorter.sort(
            &self.f[..self.n * self.m],
            self.m,
            &self.cv[..self.n],
            self.n,
        );
        self.rank.copy_from_slice(&self.sorter.rank[..self.n]);
        self.crowd.copy_from_slice(&self.sorter.crowding[..self.n]);
    }

    /// Binary tournament by rank, then crowding, then the first drawn.
    fn tournament(&mut self) -> usize {
        let a = index(&mut self.rng, self.n);
        let b = index(&mut self.rng, self.n);
        let better = |p: usize, q: usize| {
            self.rank[p] < self.rank[q]
                || (self.rank[p] == self.rank[q] && self.crowd[p] > self.crowd[q])
        };
        if better(b, a) { b } else { a }
    }

    /// Makes N children into rows N..2N.
    fn offspring(&mut self) {
        for k in 0..self.n {
            self.mating[k] = self.tournament();
        }
        let (n, d) = (self.n, self.d);
        let vars = self.problem.space().variables();
        let pm = self.s.mutation_probability.unwrap_or(1.0 / d as f64);
        let (eta_c, eta_m) = (self.s.crossover_eta, self.s.mutation_eta);
        for pair in 0..n / 2 {
            let (a, b) = (self.mating[2 * pair], self.mating[2 * pair + 1]);
            let cross = uniform(&mut self.rng) < self.s.crossover_probability;
            let (c1, c2) = (n + 2 * pair, n + 2 * pair + 1);
            for (j, v) in vars.iter().enumerate() {
                let (y1, y2) = (self.x[a * d + j], self.x[b * d + j]);
                let (z1, z2) = crossover(&mut self.rng, v, self.bounds[j], eta_c, cross, y1, y2);
                self.x[c1 * d + j] = z1;
                self.x[c2 * d + j] = z2;
            }
            for child in [c1, c2] {
                for (j, v) in vars.iter().enumerate() {
                    let y = self.x[child * d + j];
                    self.x[child * d + j] = mutate(&mut self.rng, v, self.bounds[j], eta_m, pm, y);
                }
            }
        }
    }

    /// Keeps the best N of the 2N rows (rank, then crowding, then index) in rows 0..N.
    fn survive(&mut self) {
        let n2 = 2 * self.n;
        self.sorter.sort(&self.f, self.m, &self.cv, n2);
        self.order.clear();
        for k in 0..self.sorter.n_fronts {
            let front = &self.sorter.fronts[k];
            let start = self.order.len();
            self.order.extend_from_slice(front);
            if self.order.len() >= self.n {
                let crowd = &self.sorter.crowding;
                self.order[start..].sort_by(|&p, &q| crowd[q].total_cmp(&crowd[p]).then(p.cmp(&q)));
                self.order.truncate(self.n);
                break;
            }
        }
        let (d, m, c) = (self.d, self.m, self.c);
        let sc = &mut self.scratch;
        for (dst, &src) in self.order.iter().enumerate() {
            sc.x[dst * d..(dst + 1) * d].copy_from_slice(&self.x[src * d..(src + 1) * d]);
            sc.f[dst * m..(dst + 1) * m].copy_from_slice(&self.f[src * m..(src + 1) * m]);
            sc.g[dst * c..(dst + 1) * c].copy_from_slice(&self.g[src * c..(src + 1) * c]);
            sc.cv[dst] = self.cv[src];
            sc.feasible[dst] = self.feasible[src];
            self.rank[dst] = self.sorter.rank[src];
            self.crowd[dst] = self.sorter.crowding[src];
        }
        let n = self.n;
        self.x[..n * d].copy_from_slice(&sc.x[..n * d]);
        self.f[..n * m].copy_from_slice(&sc.f[..n * m]);
        self.g[..n * c].copy_from_slice(&sc.g[..n * c]);
        self.cv[..n].copy_from_slice(&sc.cv[..n]);
        self.feasible[..n].copy_from_slice(&sc.feasible[..n]);
    }

    fn front_rows(&self) -> Vec<usize> {
        (0..self.n)
            .filter(|&i| self.rank[i] == 0 && self.feasible[i])
            .collect()
    }

    fn record(&mut self, generation: usize) {
        let front_size = (0..self.n)
            .filter(|&i| self.rank[i] == 0 && self.feasible[i])
            .count();
        let hypervolume = self.s.hypervolume_reference.as_ref().map(|r| {
            let rows = self.front_rows();
            let pts: Vec<Vec<f64>> = rows
                .iter()
                .map(|&i| self.f[i * self.m..(i + 1) * self.m].to_vec())
                .collect();
            hypervolume(&pts, r).unwrap_or(0.0)
        });
        if self.s.archive {
            let rows = self.front_rows();
            self.fronts.push(
                rows.iter()
                    .map(|&i| self.f[i * self.m..(i + 1) * self.m].to_vec())
                    .collect(),
            );
        }
        self.history.push(GenerationRecord {
            generation,
            evaluations: self.evaluations,
            front_size,
            hypervolume,
        });
    }

    fn individual(&self, i: usize) -> Individual {
        let (d, m, c) = (self.d, self.m, self.c);
        Individual {
            x: self.x[i * d..(i + 1) * d].to_vec(),
            f: self.f[i * m..(i + 1) * m].to_vec(),
            g: self.g[i * c..(i + 1) * c].to_vec(),
            violation: self.cv[i],
            feasible: self.feasible[i],
            rank: self.rank[i],
        }
    }

    fn execute(mut self, control: Control<'_>) -> Nsga2Outcome {
        let t0 = Instant::now();
        control
            .progress
            .start("NSGA-II generations", self.s.generations as u64);
        self.initialise();
        self.record(0);
        let mut status = Status::MaxGenerations;
        let mut generation = 0;
        while generation < self.s.generations {
            if control.cancelled() {
                status = Status::Cancelled;
                break;
            }
            generation += 1;
            self.generation = generation;
            self.offspring();
            self.evaluate(self.n);
            self.survive();
            self.record(generation);
            control.progress.inc(1);
        }
        control.progress.finish();
        let mut front: Vec<Individual> = self
            .front_rows()
            .into_iter()
            .map(|i| self.individual(i))
            .collect();
        front.sort_by(|a, b| {
            a.f.iter()
                .zip(&b.f)
                .map(|(p, q)| p.total_cmp(q))
                .find(|o| o.is_ne())
                .unwrap_or(std::cmp::Ordering::Equal)
        });
        front.dedup_by(|a, b| a.f == b.f);
        if front.is_empty() && status != Status::Cancelled {
            status = Status::NoFeasiblePoint;
        }
        Nsga2Outcome {
            seed: self.seed,
            status,
            generations: generation,
            evaluations: self.evaluations,
            population: (0..self.n).map(|i| self.individual(i)).collect(),
            front,
            history: self.history,
            archive: self.archive,
            fronts: self.fronts,
            elapsed: t0.elapsed(),
        }
    }
}
