//! PSO settings ([`Pso`], built and validated by [`PsoBuilder`]), named presets, and the run.
//!
//! The update rules and the determinism contract are in the [module documentation](super).
//! Every setting has a documented default (those of [`Pso::clerc_kennedy`]); a preset can be
//! changed with [`Pso::to_builder`]. A run ([`Pso::minimize`]) never fails: limits end it with a
//! [`Status`] in the [`Outcome`].
//!
//! Initialisation (Clerc's SPSO 2007 rule): x ~ U[lo, hi], v = (U[lo, hi] − x)/2 per coordinate,
//! then the velocity clamp. The swarm moves synchronously: all particles are evaluated, then the
//! personal, neighbourhood and global bests are updated, then all particles move.

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

use super::OptimizeError;
use super::outcome::{History, Outcome, Status};
use super::problem::{Evaluation, Problem};
use super::space::Point;
use crate::progress::{NoProgress, Progress};

/// How velocities are updated (see the [module documentation](super) for the formulas).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "form", rename_all = "snake_case")]
pub enum Velocity {
    /// v ← w·v + c1 r1 (p − x) + c2 r2 (l − x), with w falling linearly from `w_start` in
    /// generation 1 to `w_end` in the last generation (constant when equal).
    Inertia {
        /// Inertia weight in generation 1.
        w_start: f64,
        /// Inertia weight in the last generation.
        w_end: f64,
        /// Cognitive acceleration c1.
        c1: f64,
        /// Social acceleration c2.
        c2: f64,
    },
    /// v ← χ·[v + c1 r1 (p − x) + c2 r2 (l − x)] (Clerc & Kennedy 2002).
    Constriction {
        /// Constriction coefficient χ.
        chi: f64,
        /// Cognitive acceleration c1.
        c1: f64,
        /// Social acceleration c2.
        c2: f64,
    },
}

impl Velocity {
    /// The constriction form with χ from φ = c1 + c2 (Clerc & Kennedy 2002, their Eq. for
    /// "type 1''" constriction): χ = 2 / |2 − φ − √(φ² − 4φ)|, defined for φ > 4
    /// (χ = 0.729844 for c1 = c2 = 2.05).
    ///
    /// # Errors
    /// [`OptimizeError::Setting`] unless c1, c2 ≥ 0 are finite with c1 + c2 > 4.
    pub fn constriction(c1: f64, c2: f64) -> Result<Self, OptimizeError> {
        let phi = c1 + c2;
        if !(c1.is_finite() && c2.is_finite() && c1 >= 0.0 && c2 >= 0.0 && phi > 4.0) {
            return Err(OptimizeError::setting(
                "c1 + c2",
                phi,
                "the Clerc–Kennedy constriction needs c1, c2 >= 0 with c1 + c2 > 4; give chi explicitly otherwise",
            ));
        }
        let chi = 2.0 / (2.0 - phi - (phi * phi - 4.0 * phi).sqrt()).abs();
        Ok(Velocity::Constriction { chi, c1, c2 })
    }

    /// The velocity multiplier a and acceleration factors b1, b2 of v ← a·v + b1 r1 (p − x) +
    /// b2 r2 (l − x) in `generation` (1-based) of `generations`.
    #[inline]
    fn coefficients(&self, generation: usize, generations: usize) -> (f64, f64, f64) {
        match *self {
            Velocity::Constriction { chi, c1, c2 } => (chi, chi * c1, chi * c2),
            Velocity::Inertia {
                w_start,
                w_end,
                c1,
                c2,
            } => {
                let t = if generations > 1 {
                    (generation - 1) as f64 / (generations - 1) as f64
                } else {
                    0.0
                };
                (w_start + (w_end - w_start) * t, c1, c2)
            }
        }
    }

    fn validate(&self) -> Result<(), OptimizeError> {
        let (a, c1, c2, name) = match *self {
            Velocity::Constriction { chi, c1, c2 } => {
                if !(chi.is_finite() && chi > 0.0) {
                    return Err(OptimizeError::setting("chi", chi, "must be finite and > 0"));
                }
                (chi, c1, c2, "chi")
            }
            Velocity::Inertia {
                w_start,
                w_end,
                c1,
                c2,
            } => {
                if !(w_end.is_finite() && w_end >= 0.0) {
                    return Err(OptimizeError::setting(
                        "w_end",
                        w_end,
                        "must be finite and >= 0",
                    ));
                }
                (w_start, c1, c2, "w_start")
            }
        };
        if !(a.is_finite() && a >= 0.0) {
            return Err(OptimizeError::setting(name, a, "must be finite and >= 0"));
        }
        for (field, c) in [("c1", c1), ("c2", c2)] {
            if !(c.is_finite() && c >= 0.0) {
                return Err(OptimizeError::setting(field, c, "must be finite and >= 0"));
            }
        }
        if c1 + c2 <= 0.0 {
            return Err(OptimizeError::setting(
                "c1 + c2",
                c1 + c2,
                "at least one acceleration must be > 0",
            ));
        }
        Ok(())
    }
}

/// Whose best a particle follows besides its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Topology {
    /// gbest: the best personal best of the whole swarm.
    Global,
    /// lbest ring: the best personal best among the particle and its `neighbours` neighbours on
    /// each side (indices modulo the swarm size).
    Ring {
        /// Neighbours on each side (≥ 1; 1 is the classic three-particle neighbourhood).
        neighbours: usize,
    },
}

/// What happens to a coordinate that leaves the box (relaxed bounds) after x ← x + v.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundHandling {
    /// Set it to the violated bound and the velocity component to 0 ("absorbing wall").
    Clamp,
    /// Mirror it back into the box and reverse the velocity component; if it is still outside
    /// (a jump longer than the box), clamp it.
    Reflect,
    /// Draw it anew uniformly in the box (one draw, in sequence) and set the velocity component
    /// to 0.
    Reinit,
}

/// How constrained points are compared.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "rule", rename_all = "snake_case")]
pub enum ConstraintHandling {
    /// Deb's feasibility rules (see [`super::problem`]).
    Deb,
    /// Static penalty: compare f + weight·Σ max(0, g_k).
    StaticPenalty {
        /// Penalty weight (> 0), in objective units per unit of violation.
        weight: f64,
    },
}

/// Whether the swarm is evaluated with rayon. Results are identical in every mode; only the
/// wall time differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Parallelism {
    /// One thread.
    Serial,
    /// Each generation's evaluations as a rayon parallel iterator (in the current pool).
    Parallel,
    /// Serial unless the faster of the first two swarm evaluations (run serially and timed)
    /// took longer than 200 µs and more than one rayon thread is available (cheap objectives
    /// lose more to scheduling than they gain).
    Auto,
}

/// The memo is used for all-discrete spaces of at most this many designs.
const MEMO_MAX_DESIGNS: u64 = 1 << 20;

/// Auto parallelism switches to rayon above this serial time per swarm evaluation.
const AUTO_PARALLEL_THRESHOLD: Duration = Duration::from_micros(200);

/// Auto parallelism times this many serial swarm evaluations and keeps the fastest (one
/// evaluation can be slowed by preemption on a busy machine).
const AUTO_PROBES: u8 = 2;

/// What a run may be interrupted by.
#[derive(Clone, Copy)]
pub struct Control<'a> {
    /// Raised (set to `true`) to stop; checked between generations. The run then returns its
    /// best so far with [`Status::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
    /// Progress of repeated runs (one unit per run); single runs do not report.
    pub progress: &'a dyn Progress,
}

impl Default for Control<'_> {
    fn default() -> Self {
        Self {
            cancel: None,
            progress: &NoProgress,
        }
    }
}

impl std::fmt::Debug for Control<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Control")
            .field("cancel", &self.cancel)
            .finish_non_exhaustive()
    }
}

impl<'a> Control<'a> {
    /// A control with a cancel flag.
    pub fn with_cancel(cancel: &'a AtomicBool) -> Self {
        Self {
            cancel: Some(cancel),
            ..Self::default()
        }
    }

    pub(crate) fn cancelled(&self) -> bool {
        self.cancel.is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// Order-1 and order-2 stability of the PSO recurrence for a stagnant swarm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// Effective inertia w (χ in the constriction form).
    pub w: f64,
    /// Effective c1 + c2 (χ·(c1 + c2) in the constriction form).
    pub c_sum: f64,
    /// Mean position converges: |w| < 1 and 0 < c1 + c2 < 4 (1 + w).
    pub order1: bool,
    /// Largest c1 + c2 for a converging variance (Poli 2009, c1 = c2): 24 (1 − w²) / (7 − 5w).
    pub order2_limit: f64,
    /// Position variance converges: order-1 stable and c1 + c2 < `order2_limit`.
    pub order2: bool,
}

/// Stability of v ← w·v + c1 r1 (p − x) + c2 r2 (g − x) with effective `w` and `c_sum` = c1 + c2
/// (Poli 2009, *Mean and variance of the sampling distribution of particle swarm optimizers
/// during stagnation*, IEEE TEC 13(4)). For the constriction form pass w = χ and χ·(c1 + c2).
pub fn stability(w: f64, c_sum: f64) -> Stability {
    let order1 = w.abs() < 1.0 && c_sum > 0.0 && c_sum < 4.0 * (1.0 + w);
    let order2_limit = 24.0 * (1.0 - w * w) / (7.0 - 5.0 * w);
    Stability {
        w,
        c_sum,
        order1,
        order2_limit,
        order2: order1 && c_sum < order2_limit,
    }
}

/// Validated PSO settings. Build with [`Pso::builder`] or take a preset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pso {
    particles: usize,
    generations: usize,
    velocity: Velocity,
    topology: Topology,
    velocity_clamp: Option<f64>,
    bounds: BoundHandling,
    constraint_handling: ConstraintHandling,
    feasibility_tolerance: f64,
    max_evaluations: Option<u64>,
    stall_generations: Option<usize>,
    stall_tolerance: f64,
    target: Option<f64>,
    time_limit_s: Option<f64>,
    parallelism: Parallelism,
    memo: bool,
}

/// Builds a [`Pso`]; [`PsoBuilder::build`] checks every setting.
///
/// Defaults (those of [`Pso::clerc_kennedy`]): 40 particles, 200 generations, constriction with
/// c1 = c2 = 2.05 (χ = 0.729844), global topology, no velocity clamp, [`BoundHandling::Clamp`],
/// Deb's rules with feasibility tolerance 0, no evaluation budget, no stall test (stall tolerance
/// 0 when enabled), no target, no time limit, [`Parallelism::Auto`], memo on.
#[derive(Debug, Clone, PartialEq)]
pub struct PsoBuilder {
    s: Pso,
    velocity_error: Option<OptimizeError>,
}

impl Default for PsoBuilder {
    fn default() -> Self {
        Pso::clerc_kennedy().to_builder()
    }
}

impl PsoBuilder {
    /// Swarm size (≥ 1).
    pub fn particles(mut self, n: usize) -> Self {
        self.s.particles = n;
        self
    }

    /// Generations after the initial swarm (≥ 0); a run evaluates particles × (1 + generations)
    /// points unless another limit stops it first.
    pub fn generations(mut self, g: usize) -> Self {
        self.s.generations = g;
        self
    }

    /// Constriction form with χ derived from φ = c1 + c2 > 4 ([`Velocity::constriction`]).
    pub fn constriction(mut self, c1: f64, c2: f64) -> Self {
        match Velocity::constriction(c1, c2) {
            Ok(v) => {
                self.s.velocity = v;
                self.velocity_error = None;
            }
            Err(e) => self.velocity_error = Some(e),
        }
        self
    }

    /// Constriction form with χ given (seed 001: χ = 0.76).
    pub fn constriction_chi(mut self, chi: f64, c1: f64, c2: f64) -> Self {
        self.s.velocity = Velocity::Constriction { chi, c1, c2 };
        self.velocity_error = None;
        self
    }

    /// Inertia-weight form with constant w.
    pub fn inertia(self, w: f64, c1: f64, c2: f64) -> Self {
        self.inertia_linear(w, w, c1, c2)
    }

    /// Inertia-weight form with w falling linearly from `w_start` to `w_end`.
    pub fn inertia_linear(mut self, w_start: f64, w_end: f64, c1: f64, c2: f64) -> Self {
        self.s.velocity = Velocity::Inertia {
            w_start,
            w_end,
            c1,
            c2,
        };
        self.velocity_error = None;
        self
    }

    /// Sets the velocity rule directly.
    pub fn velocity(mut self, v: Velocity) -> Self {
        self.s.velocity = v;
        self.velocity_error = None;
        self
    }

    /// Neighbourhood topology.
    pub fn topology(mut self, t: Topology) -> Self {
        self.s.topology = t;
        self
    }

    /// Clamp each velocity component to ±`fraction` × the variable's relaxed range
    /// (`None`: no clamp; `fraction` > 0).
    pub fn velocity_clamp(mut self, fraction: Option<f64>) -> Self {
        self.s.velocity_clamp = fraction;
        self
    }

    /// Bound handling.
    pub fn bounds(mut self, b: BoundHandling) -> Self {
        self.s.bounds = b;
        self
    }

    /// Constraint handling.
    pub fn constraint_handling(mut self, c: ConstraintHandling) -> Self {
        self.s.constraint_handling = c;
        self
    }

    /// A point is feasible when every g_k ≤ `tol` (≥ 0).
    pub fn feasibility_tolerance(mut self, tol: f64) -> Self {
        self.s.feasibility_tolerance = tol;
        self
    }

    /// Stop before a generation that would exceed this many particle evaluations
    /// (≥ particles).
    pub fn max_evaluations(mut self, n: Option<u64>) -> Self {
        self.s.max_evaluations = n;
        self
    }

    /// Stop when the global best has not improved by more than `tolerance` (objective units,
    /// ≥ 0; any change of feasibility counts) for `generations` (≥ 1) generations in a row.
    pub fn stall(mut self, generations: Option<usize>, tolerance: f64) -> Self {
        self.s.stall_generations = generations;
        self.s.stall_tolerance = tolerance;
        self
    }

    /// Stop as soon as a feasible point reaches f ≤ `target`.
    pub fn target(mut self, target: Option<f64>) -> Self {
        self.s.target = target;
        self
    }

    /// Stop between generations once this wall time has passed (not deterministic by nature).
    pub fn time_limit(mut self, limit: Option<Duration>) -> Self {
        self.s.time_limit_s = limit.map(|d| d.as_secs_f64());
        self
    }

    /// Parallel evaluation mode.
    pub fn parallelism(mut self, p: Parallelism) -> Self {
        self.s.parallelism = p;
        self
    }

    /// Answer repeated points of an all-discrete space of at most 2^20 designs from a memo
    /// instead of re-evaluating (same results, fewer objective calls).
    pub fn memo(mut self, on: bool) -> Self {
        self.s.memo = on;
        self
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`OptimizeError::Setting`] naming the first invalid setting.
    pub fn build(self) -> Result<Pso, OptimizeError> {
        if let Some(e) = self.velocity_error {
            return Err(e);
        }
        let s = self.s;
        if s.particles == 0 {
            return Err(OptimizeError::setting("particles", 0, "must be at least 1"));
        }
        s.velocity.validate()?;
        if let Topology::Ring { neighbours } = s.topology
            && neighbours == 0
        {
            return Err(OptimizeError::setting(
                "ring neighbours",
                0,
                "must be at least 1",
            ));
        }
        if let Some(f) = s.velocity_clamp
            && !(f.is_finite() && f > 0.0)
        {
            return Err(OptimizeError::setting(
                "velocity_clamp",
                f,
                "must be finite and > 0 (a fraction of each variable's range)",
            ));
        }
        if let ConstraintHandling::StaticPenalty { weight } = s.constraint_handling
            && !(weight.is_finite() && weight > 0.0)
        {
            return Err(OptimizeError::setting(
                "penalty weight",
                weight,
                "must be finite and > 0",
            ));
        }
        if !(s.feasibility_tolerance.is_finite() && s.feasibility_tolerance >= 0.0) {
            return Err(OptimizeError::setting(
                "feasibility_tolerance",
                s.feasibility_tolerance,
                "must be finite and >= 0",
            ));
        }
        if let Some(m) = s.max_evaluations
            && m < s.particles as u64
        {
            return Err(OptimizeError::setting(
                "max_evaluations",
                m,
                "must allow at least the initial swarm (>= particles)",
            ));
        }
        if s.stall_generations == Some(0) {
            return Err(OptimizeError::setting(
                "stall_generations",
                0,
                "must be at least 1",
            ));
        }
        if !(s.stall_tolerance.is_finite() && s.stall_tolerance >= 0.0) {
            return Err(OptimizeError::setting(
                "stall_tolerance",
                s.stall_tolerance,
                "must be finite and >= 0",
            ));
        }
        if let Some(t) = s.target
            && !t.is_finite()
        {
            return Err(OptimizeError::setting("target", t, "must be finite"));
        }
        if let Some(t) = s.time_limit_s
            && !(t.is_finite() && t > 0.0)
        {
            return Err(OptimizeError::setting(
                "time_limit",
                t,
                "must be > 0 seconds",
            ));
        }
        Ok(s)
    }
}

impl Pso {
    /// The default builder (see [`PsoBuilder`] for the defaults).
    pub fn builder() -> PsoBuilder {
        PsoBuilder::default()
    }

    /// A builder starting from these settings.
    pub fn to_builder(&self) -> PsoBuilder {
        PsoBuilder {
            s: self.clone(),
            velocity_error: None,
        }
    }

    /// Clerc & Kennedy (2002) constriction, the common "standard" setting: 40 particles,
    /// 200 generations, c1 = c2 = 2.05, χ = 0.729844, global best, positions clamped to the box.
    pub fn clerc_kennedy() -> Pso {
        let phi: f64 = 4.1;
        let chi = 2.0 / (2.0 - phi - (phi * phi - 4.0 * phi).sqrt()).abs();
        Pso {
            particles: 40,
            generations: 200,
            velocity: Velocity::Constriction {
                chi,
                c1: 2.05,
                c2: 2.05,
            },
            topology: Topology::Global,
            velocity_clamp: None,
            bounds: BoundHandling::Clamp,
            constraint_handling: ConstraintHandling::Deb,
            feasibility_tolerance: 0.0,
            max_evaluations: None,
            stall_generations: None,
            stall_tolerance: 0.0,
            target: None,
            time_limit_s: None,
            parallelism: Parallelism::Auto,
            memo: true,
        }
    }

    /// Seed 001's setting (Ege & Kucuk 2023, Section 7): 10 particles, 60 generations,
    /// constriction form with χ = 0.76 given and c1 = c2 = 2.05 (order-2 stable only in this
    /// form, see the [module documentation](super)); global best, positions clamped.
    pub fn ege_kucuk_2023() -> Pso {
        Pso {
            particles: 10,
            generations: 60,
            velocity: Velocity::Constriction {
                chi: 0.76,
                c1: 2.05,
                c2: 2.05,
            },
            ..Pso::clerc_kennedy()
        }
    }

    /// Bratton & Kennedy (2007, *Defining a standard for particle swarm optimization*, Proc. IEEE
    /// Swarm Intelligence Symposium) standard PSO: 50 particles, lbest ring of one neighbour on
    /// each side, constriction with c1 = c2 = 2.05 (χ = 0.729844), positions clamped; 400
    /// generations (20 050 evaluations; limbkit's choice, the paper's budgets are larger). The
    /// ring keeps diversity longer than gbest and suits the constrained engineering problems.
    pub fn bratton_kennedy_2007() -> Pso {
        Pso {
            particles: 50,
            generations: 400,
            topology: Topology::Ring { neighbours: 1 },
            ..Pso::clerc_kennedy()
        }
    }

    /// Shi & Eberhart (1998, *A modified particle swarm optimizer*, Proc. IEEE ICEC) linearly
    /// decreasing inertia weight: w 0.9 → 0.4, c1 = c2 = 2, velocity clamped to the variable
    /// range (V_max = X_max); 40 particles, 200 generations, global best, positions clamped.
    pub fn shi_eberhart_1998() -> Pso {
        Pso {
            velocity: Velocity::Inertia {
                w_start: 0.9,
                w_end: 0.4,
                c1: 2.0,
                c2: 2.0,
            },
            velocity_clamp: Some(1.0),
            ..Pso::clerc_kennedy()
        }
    }

    /// Swarm size.
    pub fn particles(&self) -> usize {
        self.particles
    }

    /// Maximum generations after the initial swarm.
    pub fn generations(&self) -> usize {
        self.generations
    }

    /// The velocity rule.
    pub fn velocity(&self) -> Velocity {
        self.velocity
    }

    /// The topology.
    pub fn topology(&self) -> Topology {
        self.topology
    }

    /// The parallel evaluation mode.
    pub fn parallelism(&self) -> Parallelism {
        self.parallelism
    }

    /// The feasibility tolerance.
    pub fn feasibility_tolerance(&self) -> f64 {
        self.feasibility_tolerance
    }

    /// Particle evaluations of a run that reaches its generation limit:
    /// particles × (1 + generations).
    pub fn evaluations_per_run(&self) -> u64 {
        self.particles as u64 * (1 + self.generations as u64)
    }

    /// Stability of the velocity rule ([`stability`]); for a decreasing inertia weight, at the
    /// last generation.
    pub fn stability(&self) -> Stability {
        let (a, b1, b2) = self
            .velocity
            .coefficients(self.generations.max(1), self.generations.max(1));
        stability(a, b1 + b2)
    }

    fn penalty(&self) -> Option<f64> {
        match self.constraint_handling {
            ConstraintHandling::Deb => None,
            ConstraintHandling::StaticPenalty { weight } => Some(weight),
        }
    }

    /// Minimises `problem` from `seed` (no cancellation).
    pub fn minimize<P: Problem + ?Sized>(&self, problem: &P, seed: u64) -> Outcome {
        self.minimize_with(problem, seed, Control::default())
    }

    /// Minimises `problem` from `seed`, stopping early if `control.cancel` is raised.
    pub fn minimize_with<P: Problem + ?Sized>(
        &self,
        problem: &P,
        seed: u64,
        control: Control<'_>,
    ) -> Outcome {
        Run::new(self, problem, seed).execute(control)
    }
}

/// 2^−32: a 32-bit word times this is uniform on [0, 1) (r1, r2 need no finer resolution).
const U32_SCALE: f64 = 1.0 / 4_294_967_296.0;

/// Uniform on [0, 1) from the top 53 bits of one 64-bit draw.
#[inline]
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Where a particle's evaluation comes from in memo mode.
#[derive(Clone, Copy)]
enum Source {
    /// Memo slot already filled.
    Memo(usize),
    /// Pending evaluation k of this generation.
    Pending(usize),
}

/// Memo of evaluated discrete points: row-major index → slot.
struct Memo {
    slots: HashMap<u64, usize>,
    f: Vec<f64>,
    g: Vec<f64>,
    src: Vec<Source>,
    pend_dec: Vec<f64>,
    pend_f: Vec<f64>,
    pend_g: Vec<f64>,
}

/// The state of one run: flat row-major buffers (particle i, coordinate j at i·d + j).
struct Run<'p, P: ?Sized> {
    pso: &'p Pso,
    problem: &'p P,
    seed: u64,
    rng: ChaCha8Rng,
    n: usize,
    d: usize,
    m: usize,
    lo: Vec<f64>,
    hi: Vec<f64>,
    vmax: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
    dec: Vec<f64>,
    f: Vec<f64>,
    g: Vec<f64>,
    ev: Vec<Evaluation>,
    px: Vec<f64>,
    pdec: Vec<f64>,
    pg: Vec<f64>,
    pev: Vec<Evaluation>,
    nb: Vec<usize>,
    rbuf: Vec<u8>,
    best: usize,
    memo: Option<Memo>,
    continuous: bool,
    parallel: bool,
    /// Auto mode: serial evaluations timed so far and the fastest time.
    auto_probe: Option<(u8, Duration)>,
    evaluations: u64,
    objective_calls: u64,
    history: History,
}

/// Evaluates `cnt = f.len()` decoded points `dec` (cnt × d) into `f` and `g` (cnt × m).
fn eval_block<P: Problem + ?Sized>(
    problem: &P,
    d: usize,
    m: usize,
    dec: &[f64],
    f: &mut [f64],
    g: &mut [f64],
    parallel: bool,
) {
    if parallel {
        if m == 0 {
            f.par_iter_mut()
                .zip(dec.par_chunks(d))
                .for_each(|(fi, xi)| *fi = problem.evaluate(Point::new(xi), &mut []));
        } else {
            f.par_iter_mut()
                .zip(dec.par_chunks(d))
                .zip(g.par_chunks_mut(m))
                .for_each(|((fi, xi), gi)| *fi = problem.evaluate(Point::new(xi), gi));
        }
    } else if m == 0 {
        for (fi, xi) in f.iter_mut().zip(dec.chunks(d)) {
            *fi = problem.evaluate(Point::new(xi), &mut []);
        }
    } else {
        for ((fi, xi), gi) in f.iter_mut().zip(dec.chunks(d)).zip(g.chunks_mut(m)) {
            *fi = problem.evaluate(Point::new(xi), gi);
        }
    }
}

impl<'p, P: Problem + ?Sized> Run<'p, P> {
    fn new(pso: &'p Pso, problem: &'p P, seed: u64) -> Self {
        let space = problem.space();
        let (n, d, m) = (pso.particles, space.dim(), problem.constraints());
        let lo = space.relaxed_lo().to_vec();
        let hi = space.relaxed_hi().to_vec();
        let vmax = lo
            .iter()
            .zip(&hi)
            .map(|(l, h)| pso.velocity_clamp.map_or(f64::INFINITY, |k| k * (h - l)))
            .collect();
        let memo =
            (pso.memo && space.cardinality().is_some_and(|c| c <= MEMO_MAX_DESIGNS)).then(|| {
                let cap = space
                    .cardinality()
                    .unwrap_or(0)
                    .min(pso.evaluations_per_run()) as usize;
                Memo {
                    slots: HashMap::with_capacity(cap),
                    f: Vec::with_capacity(cap),
                    g: Vec::with_capacity(cap * m),
                    src: vec![Source::Memo(0); n],
                    pend_dec: vec![0.0; n * d],
                    pend_f: vec![0.0; n],
                    pend_g: vec![0.0; n * m],
                }
            });
        let unset = Evaluation {
            value: f64::INFINITY,
            violation: f64::INFINITY,
            feasible: false,
        };
        Self {
            pso,
            problem,
            seed,
            rng: ChaCha8Rng::seed_from_u64(seed),
            n,
            d,
            m,
            lo,
            hi,
            vmax,
            x: vec![0.0; n * d],
            v: vec![0.0; n * d],
            dec: vec![0.0; n * d],
            f: vec![0.0; n],
            g: vec![0.0; n * m],
            ev: vec![unset; n],
            px: vec![0.0; n * d],
            pdec: vec![0.0; n * d],
            pg: vec![0.0; n * m],
            pev: vec![unset; n],
            nb: vec![0; n],
            rbuf: vec![0; 8 * n * d],
            best: 0,
            memo,
            continuous: !space.variables().iter().any(|v| v.is_discrete()),
            parallel: pso.parallelism == Parallelism::Parallel,
            auto_probe: (pso.parallelism == Parallelism::Auto && rayon::current_num_threads() > 1)
                .then_some((0, Duration::MAX)),
            evaluations: 0,
            objective_calls: 0,
            history: History::with_capacity(pso.generations.saturating_add(1).min(1 << 16)),
        }
    }

    /// Decodes and evaluates the current positions into `f`, `g`, `ev`. In auto mode the first
    /// two swarm evaluations run serially and are timed; the faster of the two decides.
    fn evaluate(&mut self) {
        match self.auto_probe {
            Some((k, fastest)) => {
                let t0 = Instant::now();
                self.evaluate_swarm();
                let fastest = fastest.min(t0.elapsed());
                if k + 1 < AUTO_PROBES {
                    self.auto_probe = Some((k + 1, fastest));
                } else {
                    self.auto_probe = None;
                    self.parallel = fastest > AUTO_PARALLEL_THRESHOLD;
                }
            }
            None => self.evaluate_swarm(),
        }
    }

    fn evaluate_swarm(&mut self) {
        let space = self.problem.space();
        let (d, m) = (self.d, self.m);
        if self.continuous {
            // Positions are inside the box after bound handling: decoding is the identity.
            self.dec.copy_from_slice(&self.x);
        } else {
            for (o, u) in self.dec.chunks_mut(d).zip(self.x.chunks(d)) {
                space.decode_into(u, o);
            }
        }
        match &mut self.memo {
            None => {
                eval_block(
                    self.problem,
                    d,
                    m,
                    &self.dec,
                    &mut self.f,
                    &mut self.g,
                    self.parallel,
                );
                self.objective_calls += self.n as u64;
            }
            Some(memo) => {
                let filled = memo.f.len();
                let mut pending = 0;
                for i in 0..self.n {
                    let xi = &self.dec[i * d..(i + 1) * d];
                    let key = space.index_of(xi).unwrap_or(u64::MAX);
                    let slot = *memo.slots.entry(key).or_insert_with(|| {
                        memo.pend_dec[pending * d..(pending + 1) * d].copy_from_slice(xi);
                        pending += 1;
                        filled + pending - 1
                    });
                    memo.src[i] = if slot < filled {
                        Source::Memo(slot)
                    } else {
                        Source::Pending(slot - filled)
                    };
                }
                eval_block(
                    self.problem,
                    d,
                    m,
                    &memo.pend_dec[..pending * d],
                    &mut memo.pend_f[..pending],
                    &mut memo.pend_g[..pending * m],
                    self.parallel,
                );
                self.objective_calls += pending as u64;
                memo.f.extend_from_slice(&memo.pend_f[..pending]);
                memo.g.extend_from_slice(&memo.pend_g[..pending * m]);
                for i in 0..self.n {
                    let s = match memo.src[i] {
                        Source::Memo(s) => s,
                        Source::Pending(k) => filled + k,
                    };
                    self.f[i] = memo.f[s];
                    self.g[i * m..(i + 1) * m].copy_from_slice(&memo.g[s * m..(s + 1) * m]);
                }
            }
        }
        let tol = self.pso.feasibility_tolerance;
        for i in 0..self.n {
            self.ev[i] = Evaluation::new(self.f[i], &self.g[i * m..(i + 1) * m], tol);
        }
        self.evaluations += self.n as u64;
    }

    /// Updates personal bests, the global best and the history after an evaluation.
    fn update_bests(&mut self, first: bool) {
        let pen = self.pso.penalty();
        let (d, m) = (self.d, self.m);
        for i in 0..self.n {
            if first || self.ev[i].better_than(&self.pev[i], pen) {
                self.pev[i] = self.ev[i];
                self.px[i * d..(i + 1) * d].copy_from_slice(&self.x[i * d..(i + 1) * d]);
                self.pdec[i * d..(i + 1) * d].copy_from_slice(&self.dec[i * d..(i + 1) * d]);
                self.pg[i * m..(i + 1) * m].copy_from_slice(&self.g[i * m..(i + 1) * m]);
            }
        }
        let mut best = 0;
        for i in 1..self.n {
            if self.pev[i].better_than(&self.pev[best], pen) {
                best = i;
            }
        }
        self.best = best;
        let (mut sum, mut finite, mut feasible) = (0.0, 0usize, 0usize);
        for e in &self.ev {
            if e.value.is_finite() {
                sum += e.value;
                finite += 1;
            }
            feasible += usize::from(e.feasible);
        }
        let b = self.pev[best];
        self.history.best.push(b.value);
        self.history.best_violation.push(b.violation);
        self.history.mean.push(if finite > 0 {
            sum / finite as f64
        } else {
            f64::NAN
        });
        self.history
            .feasible_fraction
            .push(feasible as f64 / self.n as f64);
        self.history.evaluations.push(self.evaluations);
    }

    /// Neighbourhood bests for the ring topology.
    fn update_neighbours(&mut self) {
        let n = self.n;
        match self.pso.topology {
            Topology::Global => self.nb.fill(self.best),
            Topology::Ring { neighbours } => {
                let pen = self.pso.penalty();
                let k = neighbours.min(n / 2);
                for i in 0..n {
                    let mut b = (i + n - k % n) % n;
                    for off in 1..=2 * k {
                        let j = (i + n - k % n + off) % n;
                        if self.pev[j].better_than(&self.pev[b], pen) {
                            b = j;
                        }
                    }
                    self.nb[i] = b;
                }
            }
        }
    }

    fn initialise(&mut self) {
        let d = self.d;
        for i in 0..self.n {
            for j in 0..d {
                self.x[i * d + j] = self.lo[j] + uniform(&mut self.rng) * (self.hi[j] - self.lo[j]);
            }
            for j in 0..d {
                let y = self.lo[j] + uniform(&mut self.rng) * (self.hi[j] - self.lo[j]);
                let vm = self.vmax[j];
                self.v[i * d + j] = (0.5 * (y - self.x[i * d + j])).max(-vm).min(vm);
            }
        }
    }

    /// Moves every particle once (generation `generation`, 1-based).
    ///
    /// Random numbers: first 2·n·d 32-bit words in one block (r1, r2 for particle 0
    /// coordinate 0, then coordinate 1, …, then particle 1, …), then any re-initialisation
    /// draws in the same particle/coordinate order.
    fn step(&mut self, generation: usize) {
        let (a, b1, b2) = self
            .pso
            .velocity
            .coefficients(generation, self.pso.generations);
        let d = self.d;
        let bounds = self.pso.bounds;
        self.rng.fill_bytes(&mut self.rbuf);
        let clamp = self.pso.velocity_clamp.is_some();
        let rng = &mut self.rng;
        let px = &self.px;
        for (i, ((xrow, vrow), rrow)) in self
            .x
            .chunks_exact_mut(d)
            .zip(self.v.chunks_exact_mut(d))
            .zip(self.rbuf.chunks_exact(8 * d))
            .enumerate()
        {
            let l = self.nb[i];
            let prow = &px[i * d..(i + 1) * d];
            let lrow = &px[l * d..(l + 1) * d];
            for (((((((x, v), &p), &lb), r), &lo), &hi), &vm) in xrow
                .iter_mut()
                .zip(vrow.iter_mut())
                .zip(prow)
                .zip(lrow)
                .zip(rrow.chunks_exact(8))
                .zip(&self.lo)
                .zip(&self.hi)
                .zip(&self.vmax)
            {
                let r1 = f64::from(u32::from_le_bytes([r[0], r[1], r[2], r[3]])) * U32_SCALE;
                let r2 = f64::from(u32::from_le_bytes([r[4], r[5], r[6], r[7]])) * U32_SCALE;
                let x0 = *x;
                let mut vn = a * *v + b1 * r1 * (p - x0) + b2 * r2 * (lb - x0);
                if clamp {
                    vn = vn.clamp(-vm, vm);
                }
                let mut y = x0 + vn;
                if y < lo || y > hi {
                    match bounds {
                        BoundHandling::Clamp => {
                            y = y.clamp(lo, hi);
                            vn = 0.0;
                        }
                        BoundHandling::Reflect => {
                            let mirrored = if y < lo { 2.0 * lo - y } else { 2.0 * hi - y };
                            y = mirrored.clamp(lo, hi);
                            vn = -vn;
                        }
                        BoundHandling::Reinit => {
                            y = lo + uniform(rng) * (hi - lo);
                            vn = 0.0;
                        }
                    }
                }
                *x = y;
                *v = vn;
            }
        }
    }

    /// Whether the global best improved on `reference` by more than the stall tolerance.
    fn improved(&self, reference: &Evaluation) -> bool {
        let pen = self.pso.penalty();
        let (a, b) = (self.pev[self.best].key(pen), reference.key(pen));
        a.0 < b.0 || (a.0 == b.0 && b.1 - a.1 > self.pso.stall_tolerance)
    }

    fn target_reached(&self) -> bool {
        let b = &self.pev[self.best];
        self.pso.target.is_some_and(|t| b.feasible && b.value <= t)
    }

    fn execute(mut self, control: Control<'_>) -> Outcome {
        let start = Instant::now();
        self.initialise();
        self.evaluate();
        self.update_bests(true);

        let mut status = Status::MaxGenerations;
        let mut generations = 0;
        let mut stall_ref = self.pev[self.best];
        let mut stall_count = 0;
        if self.target_reached() {
            status = Status::TargetReached;
        } else {
            for k in 1..=self.pso.generations {
                if control.cancelled() {
                    status = Status::Cancelled;
                    break;
                }
                if self
                    .pso
                    .time_limit_s
                    .is_some_and(|t| start.elapsed().as_secs_f64() >= t)
                {
                    status = Status::TimeLimit;
                    break;
                }
                if self
                    .pso
                    .max_evaluations
                    .is_some_and(|mx| self.evaluations + self.n as u64 > mx)
                {
                    status = Status::MaxEvaluations;
                    break;
                }
                self.update_neighbours();
                self.step(k);
                self.evaluate();
                self.update_bests(false);
                generations = k;
                if self.target_reached() {
                    status = Status::TargetReached;
                    break;
                }
                if let Some(limit) = self.pso.stall_generations {
                    if self.improved(&stall_ref) {
                        stall_ref = self.pev[self.best];
                        stall_count = 0;
                    } else {
                        stall_count += 1;
                        if stall_count >= limit {
                            status = Status::Stalled;
                            break;
                        }
                    }
                }
            }
        }
        let b = self.best;
        let e = self.pev[b];
        if !e.feasible && status != Status::Cancelled {
            status = Status::NoFeasiblePoint;
        }
        let (d, m) = (self.d, self.m);
        Outcome {
            status,
            seed: self.seed,
            best_x: self.pdec[b * d..(b + 1) * d].to_vec(),
            best_value: e.value,
            feasible: e.feasible,
            violation: e.violation,
            constraints: self.pg[b * m..(b + 1) * m].to_vec(),
            generations,
            evaluations: self.evaluations,
            objective_calls: self.objective_calls,
            history: self.history,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::problem::FnProblem;
    use crate::optimize::space::{Space, Variable};

    #[test]
    fn clerc_kennedy_chi_from_phi_by_hand() {
        // φ = 4.1: √(4.1² − 16.4) = √0.41 = 0.6403124; χ = 2/(4.1 − 2 + 0.6403124) = 0.7298438.
        let Velocity::Constriction { chi, .. } = Velocity::constriction(2.05, 2.05).unwrap() else {
            panic!("constriction expected")
        };
        assert!((chi - 0.729_843_788).abs() < 1e-9, "{chi}");
        assert!(Velocity::constriction(2.0, 2.0).is_err(), "φ = 4 has no χ");
        let Velocity::Constriction { chi: chi0, .. } = Pso::clerc_kennedy().velocity() else {
            panic!("constriction expected")
        };
        assert_eq!(chi0, chi);
    }

    #[test]
    fn chi_076_is_stable_only_in_constriction_form() {
        // Constriction: w = 0.76, c1 + c2 = 0.76·4.1 = 3.116 < 24(1 − 0.5776)/(7 − 3.8) = 3.168.
        let s = Pso::ege_kucuk_2023().stability();
        assert!((s.c_sum - 3.116).abs() < 1e-12);
        assert!((s.order2_limit - 3.168).abs() < 1e-12);
        assert!(s.order1 && s.order2);
        // Inertia form, w = 0.76 with unscaled c1 = c2 = 2.05: 4.1 > 3.168, variance diverges
        // (the mean still converges: 4.1 < 4·1.76 = 7.04).
        let s = Pso::builder()
            .inertia(0.76, 2.05, 2.05)
            .build()
            .unwrap()
            .stability();
        assert!(s.order1 && !s.order2);
        // Clerc–Kennedy: 2.9924 < 3.3475.
        let s = Pso::clerc_kennedy().stability();
        assert!(s.order2 && (s.order2_limit - 3.3475).abs() < 1e-3);
    }

    #[test]
    fn presets_match_their_sources() {
        let e = Pso::ege_kucuk_2023();
        assert_eq!((e.particles(), e.generations()), (10, 60));
        assert_eq!(e.evaluations_per_run(), 610);
        assert_eq!(
            e.velocity(),
            Velocity::Constriction {
                chi: 0.76,
                c1: 2.05,
                c2: 2.05
            }
        );
        assert_eq!(Pso::clerc_kennedy().evaluations_per_run(), 8040);
        let s = Pso::shi_eberhart_1998();
        let (w1, ..) = s.velocity.coefficients(1, 200);
        let (w200, ..) = s.velocity.coefficients(200, 200);
        assert_eq!((w1, w200), (0.9, 0.4));
    }

    #[test]
    fn builder_rejects_bad_settings() {
        let bad = [
            Pso::builder().particles(0).build(),
            Pso::builder().constriction_chi(f64::NAN, 2.0, 2.0).build(),
            Pso::builder().constriction(1.0, 1.0).build(),
            Pso::builder().inertia(0.7, -1.0, 2.0).build(),
            Pso::builder().velocity_clamp(Some(0.0)).build(),
            Pso::builder()
                .topology(Topology::Ring { neighbours: 0 })
                .build(),
            Pso::builder()
                .constraint_handling(ConstraintHandling::StaticPenalty { weight: -1.0 })
                .build(),
            Pso::builder().max_evaluations(Some(39)).build(),
            Pso::builder().stall(Some(0), 0.0).build(),
            Pso::builder().target(Some(f64::INFINITY)).build(),
            Pso::builder().feasibility_tolerance(-1.0).build(),
        ];
        for b in bad {
            assert!(matches!(b, Err(OptimizeError::Setting { .. })), "{b:?}");
        }
    }

    fn sphere2() -> FnProblem<impl Fn(Point<'_>, &mut [f64]) -> f64 + Sync> {
        FnProblem::new(
            Space::continuous_box(&[-5.0, -5.0], &[5.0, 5.0]).unwrap(),
            0,
            |x: Point<'_>, _g: &mut [f64]| x.as_slice().iter().map(|v| (v - 1.0) * (v - 1.0)).sum(),
        )
    }

    #[test]
    fn limits_end_runs_with_their_status() {
        let p = sphere2();
        let o = Pso::builder()
            .max_evaluations(Some(100))
            .build()
            .unwrap()
            .minimize(&p, 1);
        assert_eq!(o.status, Status::MaxEvaluations);
        assert_eq!(
            o.evaluations, 80,
            "a generation that would exceed 100 is not run"
        );
        let o = Pso::builder()
            .target(Some(1e-6))
            .build()
            .unwrap()
            .minimize(&p, 1);
        assert_eq!(o.status, Status::TargetReached);
        assert!(o.best_value <= 1e-6 && o.generations < 200);
        let o = Pso::builder()
            .generations(100_000)
            .stall(Some(5), 1e-3)
            .build()
            .unwrap()
            .minimize(&p, 1);
        assert_eq!(o.status, Status::Stalled);
        let o = Pso::builder()
            .generations(0)
            .build()
            .unwrap()
            .minimize(&p, 1);
        assert_eq!(
            (o.status, o.evaluations, o.history.len()),
            (Status::MaxGenerations, 40, 1)
        );
        let o = Pso::builder()
            .generations(usize::MAX)
            .time_limit(Some(Duration::from_millis(20)))
            .build()
            .unwrap()
            .minimize(&p, 1);
        assert_eq!(o.status, Status::TimeLimit);
        assert_eq!(o.history.len(), o.generations + 1);
    }

    #[test]
    fn cancel_flag_returns_best_so_far() {
        let flag = AtomicBool::new(false);
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let p = FnProblem::new(
            Space::continuous_box(&[-5.0], &[5.0]).unwrap(),
            0,
            |x: Point<'_>, _g: &mut [f64]| {
                // Raise the flag during generation 3 (40 particles per generation).
                if calls.fetch_add(1, Ordering::Relaxed) == 40 * 3 + 5 {
                    flag.store(true, Ordering::Relaxed);
                }
                x.value(0).powi(2)
            },
        );
        let pso = Pso::builder()
            .parallelism(Parallelism::Serial)
            .build()
            .unwrap();
        let o = pso.minimize_with(&p, 7, Control::with_cancel(&flag));
        assert_eq!(o.status, Status::Cancelled);
        assert_eq!(o.generations, 3);
        assert!(o.best_value.is_finite() && o.best_value == o.history.best[3]);
    }

    #[test]
    fn infeasible_everywhere_reports_no_feasible_point() {
        let p = FnProblem::new(
            Space::continuous_box(&[0.0], &[1.0]).unwrap(),
            1,
            |x: Point<'_>, g: &mut [f64]| {
                g[0] = 2.0 - x.value(0); // x >= 2 impossible on [0, 1]
                x.value(0)
            },
        );
        let o = Pso::builder()
            .generations(30)
            .build()
            .unwrap()
            .minimize(&p, 3);
        assert_eq!(o.status, Status::NoFeasiblePoint);
        assert!(!o.feasible);
        // The least violating point is x = 1 (violation 1).
        assert!((o.best_x[0] - 1.0).abs() < 1e-6 && (o.violation - 1.0).abs() < 1e-6);
        assert_eq!(o.constraints.len(), 1);
    }

    #[test]
    fn memo_answers_repeated_discrete_points_with_identical_results() {
        let space = Space::new(vec![
            Variable::levels("a", (0..26).map(|i| format!("{}", 50 + 2 * i))).unwrap(),
            Variable::levels("b", (0..26).map(|i| format!("{}", 50 + 2 * i))).unwrap(),
        ])
        .unwrap();
        let calls = std::sync::atomic::AtomicUsize::new(0);
        let p = FnProblem::new(space, 1, |x: Point<'_>, g: &mut [f64]| {
            calls.fetch_add(1, Ordering::Relaxed);
            let (a, b) = (x.level(0) as f64, x.level(1) as f64);
            g[0] = 10.0 - a - b;
            (a - 7.0).powi(2) + (b - 3.0).powi(2) + 0.1 * a * b
        });
        let with = Pso::ege_kucuk_2023().minimize(&p, 11);
        let used = calls.swap(0, Ordering::Relaxed) as u64;
        let without = Pso::ege_kucuk_2023()
            .to_builder()
            .memo(false)
            .build()
            .unwrap()
            .minimize(&p, 11);
        assert_eq!(used, with.objective_calls);
        assert!(with.objective_calls < with.evaluations && with.objective_calls <= 676);
        assert_eq!(without.objective_calls, without.evaluations);
        assert_eq!(
            (with.best_x.clone(), with.best_value, with.history.clone()),
            (without.best_x, without.best_value, without.history)
        );
    }
}
