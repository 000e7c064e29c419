//! Particle swarm optimisation for engineering design: mixed continuous/discrete design spaces,
//! constraints, deterministic parallel evaluation, repeats and an exhaustive oracle.
//!
//! Both papers optimise with PSO: seed 001 (Ege & Kucuk 2023) Section 4, Eq 24 (`seed001.eq24`;
//! its settings in [`crate::papers::ege_kucuk_2023::optimization`]) and Section 7
//! choose link masses from 3D-print infill levels (10 particles, 60 generations, χ = 0.76,
//! c1 = c2 = 2.05, ten repeats); seed 000 (Al Kouzbary et al. 2022) Sections 2 and 3.2 fit the
//! four-bar link lengths. PSO is due to Kennedy & Eberhart (1995, *Particle swarm optimization*,
//! Proc. ICNN'95, pp. 1942–1948; and Eberhart & Kennedy 1995, *A new optimizer using particle
//! swarm theory*, Proc. MHS'95, pp. 39–43, seed 001's reference 32). The constriction form is
//! Clerc & Kennedy (2002, *The particle swarm — explosion, stability, and convergence in a
//! multidimensional complex space*, IEEE Trans. Evol. Comput. 6(1), 58–73).
//!
//! ## The update rules
//! Particle i, coordinate d, generation k, with r1, r2 ~ U[0, 1) drawn per coordinate,
//! p = personal best, l = neighbourhood best (the global best for the `gbest` topology):
//!
//! * inertia weight (seed 001 Eq 24, `seed001.eq24`): v ← w·v + c1 r1 (p − x) + c2 r2 (l − x);
//! * constriction (Clerc–Kennedy): v ← χ·[v + c1 r1 (p − x) + c2 r2 (l − x)], with
//!   χ = 2 / |2 − φ − √(φ² − 4φ)| for φ = c1 + c2 > 4, which is 0.7298 for c1 = c2 = 2.05;
//!
//! then x ← x + v and the bound rule ([`pso::BoundHandling`]).
//!
//! ## Why χ = 0.76 is only stable in the constriction form (ERRATA, seed 001 PSO)
//! Seed 001 prints Eq 24 in the inertia form with ω_k, but its parameters (χ = 0.76,
//! c1 = c2 = 2.05, "as in \[32\]") are those of the constriction form. The two forms are the same
//! recurrence with w = χ and effective accelerations χ·c1, χ·c2, so what matters is which
//! coefficients multiply the random terms. For a stagnant swarm the second moment of the position
//! converges only inside Poli's order-2 region (Poli 2009, IEEE TEC 13(4), 712–721):
//! |w| < 1 and c1 + c2 < 24 (1 − w²) / (7 − 5w).
//!
//! * Constriction form, χ = 0.76: w = 0.76, c1 + c2 = 0.76 × 4.1 = 3.116, limit
//!   24 (1 − 0.5776) / (7 − 3.8) = 3.168: **stable**, though close to the edge (Clerc–Kennedy's
//!   χ = 0.7298 gives 2.992 against 3.347).
//! * Inertia form, w = 0.76 with c1 = c2 = 2.05 unscaled: c1 + c2 = 4.1 > 3.168: the variance
//!   **diverges** and the swarm explodes until the bounds stop it; the search is then a random
//!   walk along the box edges.
//!
//! [`pso::stability`] computes both tests; `Pso::ege_kucuk_2023()` therefore uses the
//! constriction form with χ = 0.76 given explicitly (ERRATA also notes the paper's "10 × 7
//! elements" for two-element particles is a typo; limbkit uses 10 particles of 2 elements).
//!
//! ## What is here
//! * [`space`]: named design variables: continuous `[lo, hi]`, integer, and *levels* (a finite
//!   ordered list of labelled choices, each standing for a row of the problem's own table); the
//!   continuous relaxation and the rounding rule.
//! * [`problem`]: the [`Problem`] trait (objective and constraints g_k(x) ≤ 0, `Sync`, called
//!   with a decoded [`Point`] and a constraint buffer, no allocation), Deb's feasibility rules.
//! * [`pso`]: the settings ([`Pso`], validated by [`PsoBuilder`], named presets) and the run.
//! * [`outcome`]: [`Outcome`], its [`Status`] and per-generation [`History`].
//! * [`repeat`]: R independent runs from one master seed; statistics, success rate, convergence
//!   CSV and plot.
//! * [`exhaustive`]: brute-force oracle for small discrete spaces (parallel, deterministic).
//! * [`testfns`]: sphere, Rosenbrock, Rastrigin, Ackley, Griewank, optionally shifted.
//! * [`engineering`]: pressure vessel, welded beam, tension/compression spring.
//! * [`multi`], [`nsga2`], [`indicators`], [`multi_testfns`]: several objectives: the
//!   [`MultiProblem`] trait, NSGA-II ([`Nsga2`], Deb et al. 2002) with constrained domination,
//!   the exact 2-/3-objective hypervolume and IGD, ZDT1–3 and DTLZ2 with their analytic fronts.
//! * [`error`]: the error type ([`OptimizeError`]).
//!
//! The `limbkit optimize bench` runs (per-seed results, timing, output files) are a study:
//! [`crate::study::bench`].
//!
//! ## Example: choosing two infill levels (the shape of seed 001's study)
//! ```
//! use limbkit::optimize::{Control, Exhaustive, Point, Problem, Pso, Repeats, Space, Variable};
//!
//! /// One row per infill level: link mass (kg) and stiffness (N/m), as a table would give them.
//! struct Infill { space: Space, rows: Vec<(f64, f64)> }
//!
//! impl Problem for Infill {
//!     fn space(&self) -> &Space { &self.space }
//!     fn constraints(&self) -> usize { 1 }
//!     fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
//!         let (thigh, shank) = (self.rows[x.level(0)], self.rows[x.level(1)]);
//!         g[0] = 1.0 - (thigh.1 + shank.1) / 3.0e5; // stiffness at least 3e5 N/m
//!         thigh.0 + 2.0 * shank.0                  // stand-in for the energy per cycle
//!     }
//! }
//!
//! let labels: Vec<String> = (0..26).map(|k| format!("{} %", 50 + 2 * k)).collect();
//! let p = Infill {
//!     space: Space::new(vec![
//!         Variable::levels("thigh infill", labels.clone())?,
//!         Variable::levels("shank infill", labels)?,
//!     ])?,
//!     rows: (0..26).map(|k| (1.0 + 0.04 * k as f64, 1.0e5 + 8.0e3 * k as f64)).collect(),
//! };
//! let oracle = Exhaustive::default().run(&p, Control::default())?;
//! let pso = Repeats::from_master(1, 10).target(Some(oracle.best_value));
//! let runs = pso.run(&Pso::ege_kucuk_2023(), &p, Control::default());
//! println!(
//!     "true optimum {:?}, found by {} of 10 repeats",
//!     p.space().describe(&oracle.best_x),
//!     runs.found(&oracle.best_x)
//! );
//! // No feasible PSO result can beat the oracle.
//! assert!(runs.runs.iter().filter(|o| o.feasible).all(|o| o.best_value >= oracle.best_value));
//! # Ok::<(), limbkit::optimize::OptimizeError>(())
//! ```
//!
//! ## Determinism
//! Every random number is drawn sequentially, in one fixed order, from a ChaCha8 generator
//! seeded with the run's seed (initial positions, then initial velocities, particle by particle,
//! 53-bit uniforms; then per generation one block of 32-bit r1, r2 per particle and coordinate,
//! then any re-initialisation draws in particle/coordinate order). The swarm is evaluated as a pure function (in parallel with rayon or not, see
//! [`pso::Parallelism`]) and every reduction (personal, neighbourhood and global bests) runs
//! serially in particle order with the lowest index winning ties. The same seed therefore gives
//! bit-identical results with one thread or many.

pub mod engineering;
pub mod error;
pub mod exhaustive;
pub mod indicators;
pub mod multi;
pub mod multi_testfns;
pub mod nsga2;
pub mod outcome;
pub mod problem;
pub mod pso;
pub mod repeat;
pub mod space;
pub mod testfns;

pub use error::OptimizeError;
pub use exhaustive::{Exhaustive, ExhaustiveOutcome};
pub use indicators::{hypervolume, igd};
pub use multi::MultiProblem;
pub use nsga2::{Individual, Nsga2, Nsga2Outcome};
pub use outcome::{History, Outcome, Status};
pub use problem::{Evaluation, FnProblem, Problem};
pub use pso::{
    BoundHandling, ConstraintHandling, Control, Parallelism, Pso, PsoBuilder, Topology, Velocity,
};
pub use repeat::{RepeatOutcome, Repeats, Summary};
pub use space::{Kind, Point, Space, Variable};
