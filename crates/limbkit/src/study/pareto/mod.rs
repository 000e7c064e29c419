//! Pareto fronts by NSGA-II ([`crate::optimize::Nsga2`]): the test problems of
//! `limbkit optimize pareto` ([`mod@bench`]) with their hypervolume and IGD.

pub mod bench;

pub use bench::{ParetoBench, ParetoBenchOutcome};
