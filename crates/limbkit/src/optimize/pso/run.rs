//! The PSO run: [`Control`] (cancel flag, progress), [`Pso::minimize`] and the swarm state.
//!
//! A run never fails: limits end it with a [`Status`] in the [`Outcome`].
//!
//! Initialisation (Clerc's SPSO 2007 rule): x ~ U[lo, hi], v = (U[lo, hi] − x)/2 per coordinate,
//! then the velocity clamp. The swarm moves synchronously: all particles are evaluated, then the
//! personal, neighbourhood and global bests are updated, then all particles move; the velocity
//! update is seed 001's Eq 24 (`seed001.eq24`) in the form the settings choose. The order of
//! every floating-point operation and random draw is fixed (see the
//! [determinism contract](crate::optimize#determinism)).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rayon::prelude::*;

use super::settings::{BoundHandling, Parallelism, Pso, Topology};
use crate::optimize::outcome::{History, Outcome, Status};
use crate::optimize::problem::{Evaluation, Problem};
use crate::optimize::space::Point;
use crate::progress::{NoProgress, Progress};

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

impl Pso {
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
    if problem.evaluate_block(dec, f, g) {
        return;
    }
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
        // Warm start: the problem's start points replace the first positions (the random draws
        // above are made all the same, so the rest of the swarm does not depend on them).
        for (i, p) in self.problem.start_points().iter().take(self.n).enumerate() {
            for (j, &v) in p.iter().take(d).enumerate() {
                if v.is_finite() {
                    self.x[i * d + j] = v.clamp(self.lo[j], self.hi[j]);
                }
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

    fn sphere2() -> FnProblem<impl Fn(Point<'_>, &mut [f64]) -> f64 + Sync> {
        FnProblem::new(
            Space::continuous_box(&[-5.0, -5.0], &[5.0, 5.0]).unwrap(),
            0,
            |x: Point<'_>, _g: &mut [f64]| x.as_slice().iter().map(|v| (v - 1.0) * (v - 1.0)).sum(),
        )
    }

    /// Minimise x² on [−10, 10] with a feasible needle |x − 3.7| ≤ 1e-6 that a random swarm
    /// does not hit, started (or not) from `start`.
    struct Needle(Space, Vec<Vec<f64>>, f64);

    impl Problem for Needle {
        fn space(&self) -> &Space {
            &self.0
        }
        fn constraints(&self) -> usize {
            1
        }
        fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
            let v = x.as_slice()[0];
            g[0] = (v - self.2).abs() - 1e-6;
            v * v
        }
        fn start_points(&self) -> Vec<Vec<f64>> {
            self.1.clone()
        }
    }

    #[test]
    fn start_points_seed_the_swarm_and_leave_the_rest_as_drawn() {
        let space = || Space::continuous_box(&[-10.0], &[10.0]).unwrap();
        let pso = Pso::builder().generations(0).build().unwrap();
        let cold = pso.minimize(&Needle(space(), Vec::new(), 3.7), 7);
        assert!(!cold.feasible);
        let warm = pso.minimize(&Needle(space(), vec![vec![3.7]], 3.7), 7);
        assert!(warm.feasible, "{warm:?}");
        assert_eq!(warm.best_x, vec![3.7]);
        assert_eq!(warm.best_value, 3.7 * 3.7);
        // Out-of-box and non-finite coordinates: clamped, or left as drawn.
        let clamped = pso.minimize(&Needle(space(), vec![vec![25.0]], 10.0), 7);
        assert!(clamped.feasible && clamped.best_x == vec![10.0]);
        let nan = pso.minimize(&Needle(space(), vec![vec![f64::NAN]], 3.7), 7);
        assert_eq!(nan.best_value.to_bits(), cold.best_value.to_bits());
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
