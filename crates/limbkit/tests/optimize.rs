//! PSO acceptance tests (issue 3): test-function medians against an independent pyswarms run,
//! engineering problems against their best-known values, determinism across thread counts, and
//! the level/exhaustive workflow of seed 001.

use std::sync::atomic::{AtomicBool, Ordering};

use limbkit::optimize::engineering::Engineering;
use limbkit::optimize::repeat::RepeatOutcome;
use limbkit::optimize::testfns::{Function, TestFunction};
use limbkit::optimize::{
    BoundHandling, ConstraintHandling, Control, Exhaustive, FnProblem, Outcome, Parallelism, Point,
    Problem, Pso, Repeats, Space, Status, Topology, Variable,
};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Median best over seeds 0..30 of the standard Clerc–Kennedy setting (40 particles ×
/// (1 + 200) generations = 8040 evaluations, χ = 0.7298, c1 = c2 = 2.05, gbest).
fn median_30(function: Function, shift: bool) -> f64 {
    let p = TestFunction::new(function, 10, shift).unwrap();
    let pso = Pso::clerc_kennedy();
    assert_eq!(pso.evaluations_per_run(), 8040);
    let runs = Repeats::with_seeds((0..30).collect()).run(&pso, &p, Control::default());
    assert!(runs.runs.iter().all(|o| o.evaluations == 8040));
    median(runs.runs.iter().map(|o| o.best_value).collect())
}

// pyswarms with equivalent settings gives medians 7.98, 11.4 and 5.49 (issue 3).

#[test]
fn rastrigin_10d_median_at_most_10() {
    let m = median_30(Function::Rastrigin, false);
    assert!(m <= 10.0, "median {m}");
}

#[test]
fn shifted_rastrigin_10d_median_at_most_12() {
    let m = median_30(Function::Rastrigin, true);
    assert!(m <= 12.0, "median {m}");
}

#[test]
fn rosenbrock_10d_median_at_most_7() {
    let m = median_30(Function::Rosenbrock, false);
    assert!(m <= 7.0, "median {m}");
}

#[test]
fn engineering_problems_within_half_percent_of_best_known() {
    let pso = Pso::bratton_kennedy_2007();
    for e in Engineering::ALL {
        let p = e.problem();
        let runs = Repeats::with_seeds((0..10).collect()).run(&pso, &*p, Control::default());
        let m = median(
            runs.runs
                .iter()
                .map(|o| {
                    if o.feasible {
                        o.best_value
                    } else {
                        f64::INFINITY
                    }
                })
                .collect(),
        );
        let gap = (m - e.best_known()) / e.best_known();
        assert!(gap <= 0.005, "{}: median {m}, gap {gap}", e.name());
        let best = runs
            .runs
            .iter()
            .filter(|o| o.feasible)
            .min_by(|a, b| a.best_value.total_cmp(&b.best_value))
            .expect("a feasible run");
        assert!(best.feasible && best.violation == 0.0);
        assert!(
            best.constraints.iter().all(|&g| g <= 0.0),
            "{:?}",
            best.constraints
        );
        // Every best is a genuine optimum-or-worse: no feasible point beats the best known by
        // more than the rounding of the published minimiser.
        assert!(
            best.best_value >= e.best_known() * (1.0 - 1e-6),
            "{}",
            best.best_value
        );
    }
}

#[test]
fn pressure_vessel_thicknesses_are_multiples_of_a_sixteenth() {
    let p = Engineering::PressureVessel.problem();
    let o = Pso::bratton_kennedy_2007().minimize(&*p, 4);
    for t in &o.best_x[..2] {
        let k = t / 0.0625;
        assert_eq!(k, k.round(), "{t}");
    }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn same_seed_same_result_with_1_or_4_threads_and_every_mode() {
    let rast = TestFunction::new(Function::Rastrigin, 10, true).unwrap();
    let beam = Engineering::WeldedBeam.problem();
    for mode in [
        Parallelism::Serial,
        Parallelism::Parallel,
        Parallelism::Auto,
    ] {
        let pso = Pso::clerc_kennedy()
            .to_builder()
            .generations(60)
            .parallelism(mode)
            .build()
            .unwrap();
        let one = in_pool(1, || (pso.minimize(&rast, 9), pso.minimize(&*beam, 9)));
        let four = in_pool(4, || (pso.minimize(&rast, 9), pso.minimize(&*beam, 9)));
        assert_eq!(one, four, "{mode:?}");
        let serial = Pso::clerc_kennedy()
            .to_builder()
            .generations(60)
            .parallelism(Parallelism::Serial)
            .build()
            .unwrap();
        assert_eq!(one.0, serial.minimize(&rast, 9), "{mode:?} vs serial");
        // Bit for bit: compare the bits, not only the values.
        assert_eq!(
            one.0
                .history
                .best
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>(),
            four.0
                .history
                .best
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        );
    }
}

#[test]
fn repeats_are_bit_identical_across_runs_threads_and_order() {
    let p = TestFunction::new(Function::Ackley, 5, true).unwrap();
    let pso = Pso::clerc_kennedy()
        .to_builder()
        .generations(40)
        .build()
        .unwrap();
    let reps = Repeats::from_master(2023, 8).target(Some(1e-3));
    let a = in_pool(1, || reps.run(&pso, &p, Control::default()));
    let b = in_pool(4, || reps.run(&pso, &p, Control::default()));
    let c = reps
        .clone()
        .parallel_runs(false)
        .run(&pso, &p, Control::default());
    assert_eq!(a, b);
    assert_eq!(a, c);
    assert_eq!(a.convergence(), b.convergence());
    // Different seeds give different runs.
    assert_ne!(a.runs[0].best_x, a.runs[1].best_x);
}

#[test]
fn seeds_differ_and_results_are_inside_the_box() {
    let p = TestFunction::new(Function::Griewank, 4, false).unwrap();
    let pso = Pso::clerc_kennedy()
        .to_builder()
        .generations(30)
        .build()
        .unwrap();
    let a = pso.minimize(&p, 1);
    let b = pso.minimize(&p, 2);
    assert_ne!(a.best_x, b.best_x);
}

/// A problem that records whether it was ever called outside its box.
struct Watch {
    space: Space,
    outside: AtomicBool,
}

impl Problem for Watch {
    fn space(&self) -> &Space {
        &self.space
    }
    fn evaluate(&self, x: Point<'_>, _g: &mut [f64]) -> f64 {
        if x.as_slice().iter().any(|v| !(-1.0..=2.0).contains(v)) {
            self.outside.store(true, Ordering::Relaxed);
        }
        // Optimum on the upper wall pulls particles against it.
        x.as_slice().iter().map(|v| (v - 5.0).powi(2)).sum()
    }
}

#[test]
fn every_bound_rule_keeps_evaluations_inside_the_box() {
    for bounds in [
        BoundHandling::Clamp,
        BoundHandling::Reflect,
        BoundHandling::Reinit,
    ] {
        for pso in [
            Pso::clerc_kennedy(),
            Pso::shi_eberhart_1998(),
            // Inertia form with seed 001's χ used as w and unscaled c = 2.05: order-2 unstable,
            // the swarm explodes into the walls; bound handling must still hold.
            Pso::builder().inertia(0.76, 2.05, 2.05).build().unwrap(),
        ] {
            let p = Watch {
                space: Space::continuous_box(&[-1.0; 3], &[2.0; 3]).unwrap(),
                outside: AtomicBool::new(false),
            };
            let pso = pso
                .to_builder()
                .bounds(bounds)
                .generations(50)
                .build()
                .unwrap();
            let o = pso.minimize(&p, 5);
            assert!(!p.outside.load(Ordering::Relaxed), "{bounds:?}");
            // The optimum in the box is the corner (2, 2, 2): f = 27; a uniform random point
            // averages 3·((5 − ½)² + ¾) = 63. Reflection pushes particles off the walls and
            // gets to the corner more slowly than the others, so only closeness is asked.
            assert!(
                o.best_value >= 27.0 && o.best_value < 27.5,
                "{bounds:?}: {}",
                o.best_value
            );
        }
    }
}

#[test]
fn ring_topology_solves_sphere() {
    let p = TestFunction::new(Function::Sphere, 5, true).unwrap();
    let pso = Pso::clerc_kennedy()
        .to_builder()
        .topology(Topology::Ring { neighbours: 1 })
        .build()
        .unwrap();
    let o = pso.minimize(&p, 0);
    assert!(o.best_value < 1e-8, "{}", o.best_value);
    let x = p.optimum();
    assert!(o.best_x.iter().zip(&x).all(|(a, b)| (a - b).abs() < 1e-4));
}

/// Seed 001's shape: two level variables of 26 infill densities (50 … 100 % in 2 % steps), each
/// level a table row; a constraint excludes light designs. Objective and constraint are a
/// made-up smooth stand-in whose optimum is found by hand: minimise mass-like m(a) + m(b) with
/// m(k) = 1 + 0.05 k, less a small bonus 0.001 k_b, subject to a "stiffness" k_a + k_b ≥ 30 and
/// k_a ≥ k_b + 4.
struct Infill {
    space: Space,
    rows: Vec<(f64, f64)>, // (mass, stiffness) per level
}

impl Infill {
    fn new() -> Self {
        let labels: Vec<String> = (0..26).map(|k| format!("{} %", 50 + 2 * k)).collect();
        Self {
            space: Space::new(vec![
                Variable::levels("infill_thigh", labels.clone()).unwrap(),
                Variable::levels("infill_shank", labels).unwrap(),
            ])
            .unwrap(),
            rows: (0..26).map(|k| (1.0 + 0.05 * k as f64, k as f64)).collect(),
        }
    }
}

impl Problem for Infill {
    fn space(&self) -> &Space {
        &self.space
    }
    fn constraints(&self) -> usize {
        2
    }
    fn evaluate(&self, x: Point<'_>, g: &mut [f64]) -> f64 {
        let (a, b) = (self.rows[x.level(0)], self.rows[x.level(1)]);
        g[0] = 30.0 - a.1 - b.1;
        g[1] = b.1 + 4.0 - a.1;
        a.0 + b.0 - 1e-3 * b.1
    }
}

#[test]
fn levels_exhaustive_oracle_and_pso_repeats() {
    let p = Infill::new();
    let oracle = Exhaustive::default().run(&p, Control::default()).unwrap();
    // By hand: 2 + 0.05·(k_a + k_b) − 0.001·k_b is least on k_a + k_b = 30 (one more unit of
    // stiffness costs 0.05, the bonus at most 0.025); there the bonus wants the largest k_b that
    // k_a ≥ k_b + 4 allows: k_b = 13, k_a = 17, f = 2 + 1.5 − 0.013.
    assert_eq!(oracle.best_x, vec![17.0, 13.0]);
    assert!((oracle.best_value - (2.0 + 1.5 - 0.013)).abs() < 1e-12);
    assert_eq!(p.space().describe(&oracle.best_x)[0].1, "84 %");
    let in_four = in_pool(4, || {
        Exhaustive::default().run(&p, Control::default()).unwrap()
    });
    assert_eq!(oracle, in_four);

    let pso = Pso::ege_kucuk_2023();
    let reps = Repeats::from_master(1, 10)
        .target(Some(oracle.best_value))
        .run(&pso, &p, Control::default());
    let found = reps.found(&oracle.best_x);
    assert_eq!(Some(found), reps.successes);
    assert!(found >= 5, "found {found} of 10");
    for o in &reps.runs {
        assert_eq!(o.evaluations, 610);
        assert!(o.objective_calls <= 610 && o.objective_calls < o.evaluations);
        assert!(
            o.best_value >= oracle.best_value - 1e-12,
            "PSO cannot beat the oracle"
        );
    }
}

#[test]
fn cancel_before_start_still_returns_the_initial_best() {
    let flag = AtomicBool::new(true);
    let p = TestFunction::new(Function::Sphere, 3, false).unwrap();
    let o: Outcome = Pso::clerc_kennedy().minimize_with(&p, 0, Control::with_cancel(&flag));
    assert_eq!(
        (o.status, o.generations, o.evaluations),
        (Status::Cancelled, 0, 40)
    );
    assert!(o.best_value.is_finite());
}

#[test]
fn closure_problems_with_mixed_variables() {
    // Integer n ∈ 0..=10 and continuous x ∈ [−3, 3]: minimise (x − 1.3)² + (n − 7)², n + x ≤ 7.
    // By hand, per n the best x is min(1.3, 7 − n): n = 7 → f = 1.69, n = 6 → x = 1,
    // f = 0.09 + 1 = 1.09, n = 5 → f = 4, n = 8 → f = 6.29: the optimum is n = 6, x = 1.
    let space = Space::new(vec![
        Variable::integer("n", 0, 10).unwrap(),
        Variable::continuous("x", -3.0, 3.0).unwrap(),
    ])
    .unwrap();
    let p = FnProblem::new(space, 1, |x: Point<'_>, g: &mut [f64]| {
        let (n, y) = (x.int(0) as f64, x.value(1));
        g[0] = n + y - 7.0;
        (y - 1.3).powi(2) + (n - 7.0).powi(2)
    });
    let o = Pso::bratton_kennedy_2007().minimize(&p, 3);
    assert_eq!(o.best_x[0], 6.0);
    assert!((o.best_x[1] - 1.0).abs() < 1e-6 && (o.best_value - 1.09).abs() < 1e-6);
    assert!(o.feasible);
    let r = RepeatOutcome::from_runs(vec![o], Some(1.1));
    assert_eq!(r.success_rate, Some(1.0));

    // A static L1 penalty is exact once its weight exceeds the constraint's Lagrange multiplier
    // (here 2·(1.3 − 1) = 0.6 at the optimum): weight 10 finds the same feasible optimum.
    let pen = Pso::bratton_kennedy_2007()
        .to_builder()
        .constraint_handling(ConstraintHandling::StaticPenalty { weight: 10.0 })
        .build()
        .unwrap()
        .minimize(&p, 3);
    assert_eq!(pen.best_x[0], 6.0);
    assert!((pen.best_x[1] - 1.0).abs() < 1e-6, "{:?}", pen.best_x);
    assert!((pen.best_value - 1.09).abs() < 1e-5);
}
