//! Independent repeats of a PSO run: seeds from one master seed, statistics of the final values,
//! success rate, and convergence across repeats (table and figure).
//!
//! Seed 001 (Section 7) repeats its PSO ten times; a study reports how the repeats spread and
//! how many found the true optimum (compare with [`super::exhaustive`]). Repeat r uses the seed
//! [`derive_seed`]`(master, r)`, the r-th output of SplitMix64 started at `master` (Steele, Lea &
//! Flood 2014), so seeds are well spread even for masters 0, 1, 2, ….
//!
//! Statistics are over the runs whose best point is feasible; the sample standard deviation
//! uses n − 1. The median of an even count is the mean of the two middle values; quartiles
//! interpolate linearly between order statistics (Hyndman & Fan type 7).

use rayon::prelude::*;
use serde::Serialize;

use super::outcome::{Outcome, Status};
use super::problem::Problem;
use super::pso::{Control, Pso};
use crate::report::{Axis, Band, Figure, Series, Style, Table};

/// The `r`-th SplitMix64 output after state `master` (r = 0 is the first output).
pub fn derive_seed(master: u64, r: u64) -> u64 {
    let mut z = master.wrapping_add((r.wrapping_add(1)).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Which runs to make.
#[derive(Debug, Clone, PartialEq)]
pub struct Repeats {
    seeds: Vec<u64>,
    target: Option<f64>,
    parallel_runs: bool,
}

impl Repeats {
    /// `count` runs with seeds derived from `master` ([`derive_seed`]).
    pub fn from_master(master: u64, count: usize) -> Self {
        Self::with_seeds((0..count as u64).map(|r| derive_seed(master, r)).collect())
    }

    /// One run per given seed, in order.
    pub fn with_seeds(seeds: Vec<u64>) -> Self {
        Self {
            seeds,
            target: None,
            parallel_runs: true,
        }
    }

    /// A run succeeds when its best point is feasible with f ≤ `target`.
    pub fn target(mut self, target: Option<f64>) -> Self {
        self.target = target;
        self
    }

    /// Run the repeats in parallel with rayon (default) or one after another. Results are the
    /// same either way.
    pub fn parallel_runs(mut self, on: bool) -> Self {
        self.parallel_runs = on;
        self
    }

    /// The seeds, in run order.
    pub fn seeds(&self) -> &[u64] {
        &self.seeds
    }

    /// Runs `pso` on `problem` once per seed; progress counts runs.
    pub fn run<P: Problem + ?Sized>(
        &self,
        pso: &Pso,
        problem: &P,
        control: Control<'_>,
    ) -> RepeatOutcome {
        control
            .progress
            .start("PSO repeats", self.seeds.len() as u64);
        let one = |&seed: &u64| {
            let o = pso.minimize_with(problem, seed, control);
            control.progress.inc(1);
            o
        };
        let runs: Vec<Outcome> = if self.parallel_runs {
            self.seeds.par_iter().map(one).collect()
        } else {
            self.seeds.iter().map(one).collect()
        };
        control.progress.finish();
        RepeatOutcome::from_runs(runs, self.target)
    }
}

/// Best, median, worst, mean and sample SD of final values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// Number of values.
    pub count: usize,
    /// Smallest.
    pub best: f64,
    /// Median.
    pub median: f64,
    /// Largest.
    pub worst: f64,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1; 0 for one value).
    pub sd: f64,
}

/// Quantile `q` ∈ [0, 1] of sorted finite values (type 7); NaN if empty.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = (n - 1) as f64 * q;
            let i = (h.floor() as usize).min(n - 2);
            sorted[i] + (h - i as f64) * (sorted[i + 1] - sorted[i])
        }
    }
}

impl Summary {
    /// Statistics of `values` (non-finite values are left out); `None` if none is finite.
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Some(Self {
            count: n,
            best: v[0],
            median: quantile(&v, 0.5),
            worst: v[n - 1],
            mean,
            sd,
        })
    }
}

/// Results of repeated runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RepeatOutcome {
    /// Every run, in seed order.
    pub runs: Vec<Outcome>,
    /// Statistics of the feasible runs' best values (`None` if no run is feasible).
    pub summary: Option<Summary>,
    /// Runs whose best point is feasible.
    pub feasible_runs: usize,
    /// The success target, if any.
    pub target: Option<f64>,
    /// Runs with a feasible best at or below the target (`None` without a target).
    pub successes: Option<usize>,
    /// `successes / runs` (`None` without a target).
    pub success_rate: Option<f64>,
    /// Whether any run was cancelled.
    pub cancelled: bool,
}

/// Per-generation statistics of the best-so-far value across runs.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Convergence {
    /// Generation index (0 = initial swarm).
    pub generation: Vec<f64>,
    /// Particle evaluations of the longest run at that generation.
    pub evaluations: Vec<f64>,
    /// Median across runs of the best-so-far value.
    pub best_median: Vec<f64>,
    /// First quartile of the best-so-far value.
    pub best_q1: Vec<f64>,
    /// Third quartile of the best-so-far value.
    pub best_q3: Vec<f64>,
    /// Smallest best-so-far value.
    pub best_min: Vec<f64>,
    /// Largest best-so-far value.
    pub best_max: Vec<f64>,
    /// Median across the runs still running of the swarm's mean value.
    pub mean_median: Vec<f64>,
}

impl RepeatOutcome {
    /// Statistics of given runs against an optional target.
    pub fn from_runs(runs: Vec<Outcome>, target: Option<f64>) -> Self {
        let feasible: Vec<f64> = runs
            .iter()
            .filter(|o| o.feasible)
            .map(|o| o.best_value)
            .collect();
        let successes = target.map(|t| feasible.iter().filter(|&&v| v <= t).count());
        let success_rate = successes.map(|s| {
            if runs.is_empty() {
                0.0
            } else {
                s as f64 / runs.len() as f64
            }
        });
        Self {
            summary: Summary::of(&feasible),
            feasible_runs: feasible.len(),
            cancelled: runs.iter().any(|o| o.status == Status::Cancelled),
            runs,
            target,
            successes,
            success_rate,
        }
    }

    /// Number of runs whose decoded best point equals `x` exactly (for discrete spaces: "found
    /// the true optimum" when `x` is the exhaustive optimum).
    pub fn found(&self, x: &[f64]) -> usize {
        self.runs
            .iter()
            .filter(|o| o.best_x.as_slice() == x)
            .count()
    }

    /// Convergence statistics; a run that stopped early keeps its final best-so-far value.
    pub fn convergence(&self) -> Convergence {
        let len = self.runs.iter().map(|o| o.history.len()).max().unwrap_or(0);
        let mut c = Convergence::default();
        let mut col = Vec::with_capacity(self.runs.len());
        for k in 0..len {
            col.clear();
            col.extend(self.runs.iter().filter_map(|o| {
                let h = &o.history.best;
                h.get(k).or(h.last()).copied().filter(|v| v.is_finite())
            }));
            col.sort_by(f64::total_cmp);
            c.generation.push(k as f64);
            c.evaluations.push(
                self.runs
                    .iter()
                    .filter_map(|o| o.history.evaluations.get(k))
                    .max()
                    .copied()
                    .unwrap_or(0) as f64,
            );
            c.best_median.push(quantile(&col, 0.5));
            c.best_q1.push(quantile(&col, 0.25));
            c.best_q3.push(quantile(&col, 0.75));
            c.best_min.push(col.first().copied().unwrap_or(f64::NAN));
            c.best_max.push(col.last().copied().unwrap_or(f64::NAN));
            col.clear();
            col.extend(
                self.runs
                    .iter()
                    .filter_map(|o| o.history.mean.get(k).copied().filter(|v| v.is_finite())),
            );
            col.sort_by(f64::total_cmp);
            c.mean_median.push(quantile(&col, 0.5));
        }
        c
    }

    /// The convergence statistics as a CSV-ready table; `value` names the objective with its
    /// unit, as a column stem (`"energy_j"`, `"f"`).
    pub fn convergence_table(&self, value: &str) -> Table {
        let c = self.convergence();
        let names = [
            "generation".to_string(),
            "evaluations".to_string(),
            format!("best_{value}_median"),
            format!("best_{value}_q1"),
            format!("best_{value}_q3"),
            format!("best_{value}_min"),
            format!("best_{value}_max"),
            format!("swarm_mean_{value}_median"),
        ];
        Table::from_columns(
            names,
            &[
                &c.generation,
                &c.evaluations,
                &c.best_median,
                &c.best_q1,
                &c.best_q3,
                &c.best_min,
                &c.best_max,
                &c.mean_median,
            ],
        )
    }

    /// Every run's best-so-far value per generation, one column per seed.
    pub fn runs_history_table(&self, value: &str) -> Table {
        let len = self.runs.iter().map(|o| o.history.len()).max().unwrap_or(0);
        let mut t = Table::new(
            std::iter::once("generation".to_string()).chain(
                self.runs
                    .iter()
                    .map(|o| format!("best_{value}_seed_{}", o.seed)),
            ),
        );
        for k in 0..len {
            t.push(
                std::iter::once(k.to_string()).chain(self.runs.iter().map(|o| {
                    let h = &o.history.best;
                    h.get(k)
                        .or(h.last())
                        .map_or(String::new(), |v| format!("{v}"))
                })),
            );
        }
        t
    }

    /// Convergence plot: median best-so-far across runs with its interquartile band, and the
    /// median of the swarm's mean value (dashed). Every plotted value goes through `transform`
    /// (identity, `log10`, a gap to a known optimum, …; NaN results are left out) and `value`
    /// labels the transformed axis. Long runs are thinned to at most about 2000 plotted
    /// generations (every k-th, and the last). The min–max range is in
    /// [`RepeatOutcome::convergence_table`].
    pub fn convergence_figure(
        &self,
        id: &str,
        title: &str,
        value: Axis,
        transform: &dyn Fn(f64) -> f64,
    ) -> Figure {
        let mut c = self.convergence();
        let len = c.generation.len();
        if len > 2000 {
            let k = len.div_ceil(2000);
            let keep = |v: &mut Vec<f64>| {
                let last = v[len - 1];
                let mut t: Vec<f64> = v.iter().copied().step_by(k).collect();
                if (len - 1) % k != 0 {
                    t.push(last);
                }
                *v = t;
            };
            for v in [
                &mut c.generation,
                &mut c.best_median,
                &mut c.best_q1,
                &mut c.best_q3,
                &mut c.mean_median,
            ] {
                keep(v);
            }
        }
        let tr = |v: &[f64]| -> Vec<f64> { v.iter().map(|&y| transform(y)).collect() };
        let n = self.runs.len();
        Figure::new(id, title, Axis::new("generation", ""), value)
            .with_band(Band {
                name: format!("interquartile range of {n} runs"),
                x: c.generation.clone(),
                lo: tr(&c.best_q1),
                hi: tr(&c.best_q3),
            })
            .with_series(Series::line(
                "median best so far",
                c.generation.clone(),
                tr(&c.best_median),
            ))
            .with_series(
                Series::line(
                    "median swarm mean",
                    c.generation.clone(),
                    tr(&c.mean_median),
                )
                .with_style(Style::Dashed),
            )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::outcome::History;

    #[test]
    fn splitmix64_reference_outputs() {
        // SplitMix64 from state 0: the first outputs are 0xE220A8397B1DCDAF,
        // 0x6E789E6AA1B965F4 (the reference sequence of Steele, Lea & Flood / Vigna's splitmix64.c).
        assert_eq!(derive_seed(0, 0), 0xE220_A839_7B1D_CDAF);
        assert_eq!(derive_seed(0, 1), 0x6E78_9E6A_A1B9_65F4);
        let s = Repeats::from_master(42, 10);
        assert_eq!(s.seeds().len(), 10);
        let mut u = s.seeds().to_vec();
        u.sort_unstable();
        u.dedup();
        assert_eq!(u.len(), 10);
    }

    fn outcome(seed: u64, best: &[f64], feasible: bool) -> Outcome {
        Outcome {
            status: Status::MaxGenerations,
            seed,
            best_x: vec![seed as f64],
            best_value: *best.last().unwrap(),
            feasible,
            violation: 0.0,
            constraints: vec![],
            generations: best.len() - 1,
            evaluations: best.len() as u64 * 10,
            objective_calls: best.len() as u64 * 10,
            history: History {
                best: best.to_vec(),
                best_violation: vec![0.0; best.len()],
                mean: best.iter().map(|b| b + 1.0).collect(),
                feasible_fraction: vec![1.0; best.len()],
                evaluations: (1..=best.len() as u64).map(|k| 10 * k).collect(),
            },
        }
    }

    #[test]
    fn statistics_by_hand() {
        // Feasible finals 1, 2, 4, 9 (the infeasible 0.5 is left out): median 3, mean 4,
        // sample SD √((9 + 4 + 0 + 25)/3) = √(38/3).
        let runs = vec![
            outcome(0, &[5.0, 4.0], true),
            outcome(1, &[3.0, 1.0], true),
            outcome(2, &[9.0], true),
            outcome(3, &[2.0, 2.0], true),
            outcome(4, &[0.5, 0.5], false),
        ];
        let r = RepeatOutcome::from_runs(runs, Some(2.0));
        let s = r.summary.unwrap();
        assert_eq!(
            (s.count, s.best, s.median, s.worst, s.mean),
            (4, 1.0, 3.0, 9.0, 4.0)
        );
        assert!((s.sd - (38.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!((r.feasible_runs, r.successes), (4, Some(2)));
        assert_eq!(r.success_rate, Some(0.4));
        assert_eq!(r.found(&[1.0]), 1);
        // Generation 1: run 2 stopped at its 9, so the column is {4, 1, 9, 2, 0.5}.
        let c = r.convergence();
        assert_eq!(c.generation, vec![0.0, 1.0]);
        assert_eq!(c.best_median, vec![3.0, 2.0]);
        assert_eq!((c.best_min[1], c.best_max[1]), (0.5, 9.0));
        assert_eq!(c.best_q1[1], 1.0);
        assert_eq!(c.best_q3[1], 4.0);
        // Swarm means at generation 1 of the runs still going: {5, 2, 3, 1.5} → median 2.5.
        assert_eq!(c.mean_median[1], 2.5);
        let t = r.convergence_table("f");
        assert_eq!(t.rows.len(), 2);
        assert!(t.header.contains(&"best_f_median".to_string()));
        let f = r.convergence_figure("conv", "t", Axis::new("log10 f", ""), &f64::log10);
        assert_eq!(f.series[0].y[0], 3.0f64.log10());
        assert_eq!(f.bands[0].hi[1], 4.0f64.log10());
    }

    #[test]
    fn quantiles_type7() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 2.5);
        assert_eq!(quantile(&v, 0.25), 1.75);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert!(quantile(&[], 0.5).is_nan());
        assert!(Summary::of(&[f64::NAN]).is_none());
    }
}
