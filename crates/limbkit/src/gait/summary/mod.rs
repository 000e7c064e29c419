//! The gait pipeline on a recording and its results: per-stride figures, mean ± SD curves over
//! the gait cycle (seed000.fig6) and the design targets other modules consume.
//!
//! [`analyze`] runs, on one side of a [`crate::gait::Recording`] ([`analyze_trials`]: of each of
//! several [`crate::gait::Trial`]s of one walker, steps 1–5 per trial, the mean ± SD over the
//! strides of all):
//! 1. the joint angles (`series.rs`), from the `markers` option ([`crate::gait::angles`]) or from
//!    angle columns (given in `columns` as `joint=NAME[:unit]`, or found by name: the side's
//!    column containing `knee` and preferably `flex`, `columns.rs`), and knee/hip/ankle moments
//!    per kg where given;
//! 2. gap filling up to [`crate::gait::stride::StrideBounds::max_gap_s`] and, only if asked, the
//!    zero-phase low-pass ([`crate::gait::filter::LowPass`]) on marker coordinates (before the
//!    angles) or on angle columns; moment columns are used as given (inverse-dynamics output is
//!    already filtered);
//! 3. angular speed by central differences ([`crate::gait::filter::derivative`]);
//! 4. heel strikes and toe-offs (`heel_strikes.rs`, [`crate::gait::events`]; a force column
//!    is read from the trial's force recording when it has one);
//! 5. strides (`strides.rs`, [`crate::gait::stride`]) with exclusion, then mean ± SD curves over
//!    the included strides (SD: sample standard deviation, n − 1; undefined for one stride) and
//!    the summary (`curves.rs`).
//!
//! The knee moment demand of [`DesignTargets`] is the measured one when the recording has knee
//! moments per kg, otherwise the 0.3–0.7 N·m/kg range that seed 000's introduction gives for
//! walking, with its source named (`targets.rs`). A normative table becomes a summary in
//! `normative.rs`; the figure and tables are in `tables.rs`.

mod analyze;
mod columns;
mod curves;
mod heel_strikes;
mod normative;
mod options;
mod result;
mod series;
mod strides;
mod tables;
mod targets;

pub use analyze::{analyze, analyze_trials};
pub use columns::{ColumnRole, ColumnSpec};
pub use normative::{DEFAULT_CYCLE_TIME_S, normative_group};
pub use options::AnalysisOptions;
pub use result::{Curves, GaitSummary, MeanCurve, StrideSummary};
pub use series::{JointSeries, joint_series};
pub use targets::{DesignTargets, MomentDemand, MomentSource, PeriodicCurve};
