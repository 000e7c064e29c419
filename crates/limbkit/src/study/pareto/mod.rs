//! Pareto fronts by NSGA-II ([`crate::optimize::Nsga2`]): the test problems of
//! `limbkit optimize pareto` ([`mod@bench`]) with their hypervolume and IGD, and the fronts of
//! the studies ([`front`]: the table of designs with their study files, the scatter plots, the
//! hypervolume over generations, `report.html`), which `limbkit knee pareto` and
//! `limbkit leg pareto` build.

pub mod bench;
pub mod front;

pub use bench::{ParetoBench, ParetoBenchOutcome};
pub use front::{DesignValue, FrontMeta, FrontPoint, ObjectiveInfo, ParetoStudyOutcome};
