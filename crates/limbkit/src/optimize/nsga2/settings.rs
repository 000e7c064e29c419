//! NSGA-II settings ([`Nsga2`]), validated by [`Nsga2Builder`], with documented defaults.

use crate::limits::{MAX_GENERATIONS, MAX_PARTICLES};
use crate::optimize::error::OptimizeError;
use crate::optimize::pso::Parallelism;

/// NSGA-II settings. Build with [`Nsga2::builder`] (or take [`Nsga2::default`], pymoo's
/// defaults, or [`Nsga2::deb_2002`], the paper's).
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2 {
    pub(super) population: usize,
    pub(super) generations: usize,
    pub(super) crossover_probability: f64,
    pub(super) crossover_eta: f64,
    pub(super) mutation_eta: f64,
    pub(super) mutation_probability: Option<f64>,
    pub(super) parallelism: Parallelism,
    pub(super) feasibility_tolerance: f64,
    pub(super) hypervolume_reference: Option<Vec<f64>>,
    pub(super) archive: bool,
}

impl Default for Nsga2 {
    /// pymoo 0.6's `NSGA2` defaults: 100 individuals, 250 generations (limbkit's choice; pymoo
    /// has no default), SBX with probability 0.9 and η_c = 15, polynomial mutation with η_m = 20
    /// and probability 1/n per variable, parallel evaluation chosen automatically.
    fn default() -> Self {
        Self {
            population: 100,
            generations: 250,
            crossover_probability: 0.9,
            crossover_eta: 15.0,
            mutation_eta: 20.0,
            mutation_probability: None,
            parallelism: Parallelism::Auto,
            feasibility_tolerance: 0.0,
            hypervolume_reference: None,
            archive: false,
        }
    }
}

impl Nsga2 {
    /// A builder starting from [`Nsga2::default`].
    pub fn builder() -> Nsga2Builder {
        Nsga2Builder { s: Self::default() }
    }

    /// Deb et al. (2002) Section V: η_c = η_m = 20, crossover probability 0.9, mutation 1/n.
    pub fn deb_2002() -> Self {
        Self {
            crossover_eta: 20.0,
            ..Self::default()
        }
    }

    /// A builder starting from these settings.
    pub fn to_builder(&self) -> Nsga2Builder {
        Nsga2Builder { s: self.clone() }
    }

    /// Population size N.
    pub fn population(&self) -> usize {
        self.population
    }

    /// Generations after the initial population.
    pub fn generations(&self) -> usize {
        self.generations
    }

    /// Number of evaluations of a full run: N × (1 + generations).
    pub fn evaluations(&self) -> u64 {
        self.population as u64 * (1 + self.generations as u64)
    }

    /// The reference point the per-generation hypervolume is measured against, if any.
    pub fn hypervolume_reference(&self) -> Option<&[f64]> {
        self.hypervolume_reference.as_deref()
    }
}

/// Builds validated [`Nsga2`] settings.
#[derive(Debug, Clone)]
pub struct Nsga2Builder {
    s: Nsga2,
}

impl Nsga2Builder {
    /// Population size N (even, 4 ≤ N ≤ `limits::MAX_PARTICLES`); default 100.
    pub fn population(mut self, n: usize) -> Self {
        self.s.population = n;
        self
    }
    /// Generations after the initial population (≤ `limits::MAX_GENERATIONS`); default 250.
    pub fn generations(mut self, g: usize) -> Self {
        self.s.generations = g;
        self
    }
    /// Probability that a pair of parents crosses (in [0, 1]); default 0.9.
    pub fn crossover_probability(mut self, p: f64) -> Self {
        self.s.crossover_probability = p;
        self
    }
    /// SBX distribution index η_c (> 0; larger keeps children closer to parents); default 15.
    pub fn crossover_eta(mut self, eta: f64) -> Self {
        self.s.crossover_eta = eta;
        self
    }
    /// Polynomial-mutation distribution index η_m (> 0); default 20.
    pub fn mutation_eta(mut self, eta: f64) -> Self {
        self.s.mutation_eta = eta;
        self
    }
    /// Per-variable mutation probability (in [0, 1]); `None` (default) for 1/n.
    pub fn mutation_probability(mut self, p: Option<f64>) -> Self {
        self.s.mutation_probability = p;
        self
    }
    /// Serial, parallel (rayon) or automatic evaluation; results are identical.
    pub fn parallelism(mut self, p: Parallelism) -> Self {
        self.s.parallelism = p;
        self
    }
    /// A point is feasible when every g_k ≤ this (≥ 0); default 0.
    pub fn feasibility_tolerance(mut self, t: f64) -> Self {
        self.s.feasibility_tolerance = t;
        self
    }
    /// Record the hypervolume of the feasible first front against this point after every
    /// generation (2 or 3 objectives); default none.
    pub fn hypervolume_reference(mut self, r: Option<Vec<f64>>) -> Self {
        self.s.hypervolume_reference = r;
        self
    }

    /// Keep every evaluated design's objectives and each generation's feasible first front in
    /// the outcome ([`crate::optimize::nsga2::Nsga2Outcome::archive`] and
    /// [`crate::optimize::nsga2::Nsga2Outcome::fronts`]), for the scatter plots and the
    /// hypervolume over generations of a study whose reference point is only known after the run;
    /// default off. Recording draws no random number: the run is the same with or without it.
    pub fn archive(mut self, on: bool) -> Self {
        self.s.archive = on;
        self
    }

    /// Validates and returns the settings.
    ///
    /// # Errors
    /// [`OptimizeError::Setting`] naming the first setting out of range.
    pub fn build(self) -> Result<Nsga2, OptimizeError> {
        let s = self.s;
        if s.population < 4 || s.population % 2 != 0 || s.population > MAX_PARTICLES {
            return Err(OptimizeError::setting(
                "population",
                s.population,
                &format!("must be even, from 4 to {MAX_PARTICLES}"),
            ));
        }
        if s.generations > MAX_GENERATIONS {
            return Err(OptimizeError::setting(
                "generations",
                s.generations,
                &format!("must be at most {MAX_GENERATIONS}"),
            ));
        }
        let prob = |p: f64| (0.0..=1.0).contains(&p);
        if !prob(s.crossover_probability) {
            return Err(OptimizeError::setting(
                "crossover_probability",
                s.crossover_probability,
                "must be in [0, 1]",
            ));
        }
        for (field, eta) in [
            ("crossover_eta", s.crossover_eta),
            ("mutation_eta", s.mutation_eta),
        ] {
            if !(eta.is_finite() && eta > 0.0 && eta <= 1e4) {
                return Err(OptimizeError::setting(field, eta, "must be in (0, 1e4]"));
            }
        }
        if let Some(p) = s.mutation_probability.filter(|p| !prob(*p)) {
            return Err(OptimizeError::setting(
                "mutation_probability",
                p,
                "must be in [0, 1]",
            ));
        }
        if !(s.feasibility_tolerance.is_finite() && s.feasibility_tolerance >= 0.0) {
            return Err(OptimizeError::setting(
                "feasibility_tolerance",
                s.feasibility_tolerance,
                "must be finite and >= 0",
            ));
        }
        if let Some(r) = &s.hypervolume_reference {
            if !(r.len() == 2 || r.len() == 3) || r.iter().any(|v| !v.is_finite()) {
                return Err(OptimizeError::setting(
                    "hypervolume_reference",
                    format!("{r:?}"),
                    "must be 2 or 3 finite values",
                ));
            }
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builder_rejects_bad_settings() {
        assert!(Nsga2::builder().population(3).build().is_err());
        assert!(Nsga2::builder().population(101).build().is_err());
        assert!(Nsga2::builder().crossover_probability(1.5).build().is_err());
        assert!(Nsga2::builder().crossover_eta(0.0).build().is_err());
        assert!(
            Nsga2::builder()
                .mutation_probability(Some(-0.1))
                .build()
                .is_err()
        );
        assert!(
            Nsga2::builder()
                .hypervolume_reference(Some(vec![1.0]))
                .build()
                .is_err()
        );
        assert_eq!(Nsga2::builder().build().unwrap(), Nsga2::default());
        assert_eq!(Nsga2::default().evaluations(), 25_100);
    }
}
