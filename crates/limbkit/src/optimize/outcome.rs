//! The result of one PSO run: why it stopped, the best design, and per-generation history.
//!
//! Stopping is an outcome, not an error: [`Status`] says which limit ended the run. The best
//! design is the global best under Deb's rules (or the penalty, if chosen); its objective,
//! feasibility and every constraint value are reported.

use serde::Serialize;

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Status {
    /// All generations ran.
    MaxGenerations,
    /// The next generation would have exceeded the evaluation budget.
    MaxEvaluations,
    /// A feasible point reached the target value.
    TargetReached,
    /// The global best did not improve (by more than the stall tolerance) for the set number of
    /// generations.
    Stalled,
    /// The wall-time limit passed (checked between generations).
    TimeLimit,
    /// The cancel flag was raised (checked between generations); the best so far is returned.
    Cancelled,
    /// The run ended, by any limit other than cancellation, without a feasible point; the best is
    /// the least-violating point.
    NoFeasiblePoint,
}

impl Status {
    /// The status as the snake_case word used in JSON and tables.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::MaxGenerations => "max_generations",
            Status::MaxEvaluations => "max_evaluations",
            Status::TargetReached => "target_reached",
            Status::Stalled => "stalled",
            Status::TimeLimit => "time_limit",
            Status::Cancelled => "cancelled",
            Status::NoFeasiblePoint => "no_feasible_point",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Per-generation record of a run; entry 0 is the initial swarm, entry k generation k.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct History {
    /// Objective value of the global best so far (the problem's unit).
    pub best: Vec<f64>,
    /// Total constraint violation of the global best so far (0 when feasible).
    pub best_violation: Vec<f64>,
    /// Mean objective of the swarm's current positions (finite values only; NaN if none).
    pub mean: Vec<f64>,
    /// Share of the swarm's current positions that are feasible, 0..1.
    pub feasible_fraction: Vec<f64>,
    /// Cumulative particle evaluations after this generation.
    pub evaluations: Vec<u64>,
}

impl History {
    pub(crate) fn with_capacity(n: usize) -> Self {
        Self {
            best: Vec::with_capacity(n),
            best_violation: Vec::with_capacity(n),
            mean: Vec::with_capacity(n),
            feasible_fraction: Vec::with_capacity(n),
            evaluations: Vec::with_capacity(n),
        }
    }

    /// Number of recorded generations (initial swarm included).
    pub fn len(&self) -> usize {
        self.best.len()
    }

    /// `true` when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.best.is_empty()
    }
}

/// The result of one PSO run.
///
/// Contains no wall-clock times, so two runs with the same seed compare equal (`==`) bit for bit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// Why the run ended.
    pub status: Status,
    /// The seed of the run.
    pub seed: u64,
    /// The best design, decoded (continuous values, integers, level indices), in space order.
    pub best_x: Vec<f64>,
    /// Objective at the best design.
    pub best_value: f64,
    /// Whether the best design satisfies every constraint (within the feasibility tolerance).
    pub feasible: bool,
    /// Total violation Σ max(0, g_k) at the best design.
    pub violation: f64,
    /// Every constraint value g_k at the best design (≤ 0 is satisfied).
    pub constraints: Vec<f64>,
    /// Generations run after the initial swarm.
    pub generations: usize,
    /// Particle evaluations, the initial swarm included (particles × (1 + generations)).
    pub evaluations: u64,
    /// Calls of the objective (fewer than `evaluations` when repeated discrete points were
    /// answered from the memo).
    pub objective_calls: u64,
    /// Per-generation history.
    pub history: History,
}
