//! NSGA-II, the elitist non-dominated sorting genetic algorithm (Deb, Pratap, Agarwal &
//! Meyarivan 2002, *A fast and elitist multiobjective genetic algorithm: NSGA-II*, IEEE Trans.
//! Evol. Comput. 6(2), 182–197), over the same mixed [`crate::optimize::Space`] as the PSO.
//!
//! * [`sort`]: Deb's constrained domination (`limbkit.nsga2.domination`), fast non-dominated
//!   sorting and the crowding distance (`limbkit.nsga2.crowding`).
//! * [`operators`]: SBX (`limbkit.nsga2.sbx`) and polynomial mutation (`limbkit.nsga2.pm`) for
//!   continuous, integer and stepped variables; uniform exchange and random reset for levels.
//! * [`settings`]: [`Nsga2`] (pymoo's defaults, Deb 2002's preset) and its builder.
//! * [`run`]: the generational loop, [`Nsga2Outcome`] and the per-generation hypervolume.
//!
//! Determinism follows the PSO's contract ([`crate::optimize#determinism`]): one ChaCha8 stream
//! drawn in a fixed order, evaluation as a pure function (rayon or not), serial reductions with
//! index tie-breaks; the same seed gives the same front with one thread or many.

pub mod operators;
pub mod run;
pub mod settings;
pub mod sort;

pub use run::{Archived, GenerationRecord, Individual, Nsga2Outcome};
pub use settings::{Nsga2, Nsga2Builder};
pub use sort::{constrained_dominates, non_dominated};
