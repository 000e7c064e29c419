//! Design sweeps: one base study (knee or leg) run over a grid or a seeded Latin hypercube of
//! study-file values, split into shards that run anywhere (a laptop, or the tasks of a Slurm job
//! array), merged into one table, a Pareto front over the cases and a report.
//!
//! * [`spec`]: the sweep file (axes as dotted paths into the study file, `[set]`, sampling,
//!   metrics, `[pareto]`), grid and LHS sampling.
//! * [`mod@plan`]: the cases' study files, content hashes and seeds, the manifest.
//! * [`case`]: one case through the study; metrics picked from its JSON outcome.
//! * [`execute`]: `sweep run`: shards ([`Shard`], also from `SLURM_ARRAY_TASK_ID`/`_COUNT`),
//!   atomic result files, skipping done cases.
//! * [`mod@merge`]: `sweep merge`: CSV, Parquet, the front over cases, the report.
//! * [`slurm`]: `sweep slurm`: the job-array and merge-job scripts.
//!
//! Unlike the numeric modules, this one reads and writes its sweep directory: a sweep is a set
//! of files shared by processes on several machines, and keeping every rule about them (names,
//! atomic renames, what "done" means) in one place is what makes N shards equal one run.

pub mod case;
pub mod execute;
pub mod merge;
pub mod plan;
pub mod slurm;
pub mod spec;

pub use execute::{CaseResult, RunReport, Shard, run};
pub use merge::{MergeOutcome, merge, merge_and_write};
pub use plan::{Manifest, Plan, plan, read_manifest, write_plan};
pub use slurm::{SlurmOptions, write_scripts};
pub use spec::{SweepSpec, SweepStudy};
