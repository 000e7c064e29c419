//! Criterion benchmarks of the leg energy study (seed 001, issue 8): one closed-loop 2.52 s
//! cycle of one design, all 676 infill designs, and the paper's PSO (10 repeats of 10
//! particles × 60 generations).
//!
//! Targets (issue 8, 2-core machine): one cycle < 0.5 ms, all 676 designs < 0.3 s, the full
//! PSO < 1 s. The independent Python/NumPy/Pinocchio implementation of the same pipeline (exact
//! per-step linear map, RNEA precomputed per link) takes 47 ms, 8.3 s and 81.8 s on this
//! machine. Run: `cargo bench -p limbkit --bench leg`.
//!
//! What is measured:
//! * `precompute`: [`LoadDisturbanceModel::new`]: the per-link torque split at every RK4 stage
//!   time (50,401 points), the RK4 maps, the loop stability check and the superposition
//!   responses (once per trajectory, drive and setting);
//! * `cycle/superposition`: one design's cycle energies (all parts) and tracking errors by
//!   superposition ([`LoadDisturbanceModel::evaluate`]);
//! * `cycle/superposition_energy_only`: the same without the per-sample tracking errors, as the
//!   optimiser calls it;
//! * `cycle/stepped`: the full closed loop stepped through 25,200 RK4 substeps with every
//!   figure of the outcome ([`LoadDisturbanceModel::simulate`]);
//! * `cycle/plain_rnea`: the plain reference, RNEA at every stage time (for comparison);
//! * `designs_676/*`: every design's energy and constraints (the exhaustive oracle, rayon on
//!   2 threads) by superposition and by the stepped engine;
//! * `pso_paper/*`: 10 repeats × 610 evaluations, every evaluation computed (memo off), by
//!   superposition and by the stepped engine;
//! * `optimize_end_to_end`: `limbkit leg optimize`'s computation without writing files (study,
//!   model, designs, exhaustive, PSO, Table 6 simulations).
//!
//! Figures (criterion medians, wall clock, 2-core VM, 2026-12-12, quiet machine but with
//! ±20 % drift between runs; `cycle/plain_rnea` is given as a yardstick of the drift):
//!
//! | benchmark | median | target | Python reference |
//! |---|---|---|---|
//! | precompute (once per trajectory, drive, setting) | 21.3 ms | — | — |
//! | cycle/superposition (all energy parts, exact tracking errors) | 22.7 µs | < 0.5 ms | 47 ms |
//! | cycle/superposition_energy_only | 0.22 µs | < 0.5 ms | 47 ms |
//! | cycle/stepped (25,200 RK4 substeps, every figure; joints on 2 threads) | 0.56 ms | < 0.5 ms | 47 ms |
//! | cycle/plain_rnea | 18.9 ms | — | — |
//! | designs_676/superposition_exhaustive | 0.17 ms | < 0.3 s | 8.3 s |
//! | designs_676/stepped_exhaustive | 0.25 s | < 0.3 s | 8.3 s |
//! | pso_paper/superposition (6,100 evaluations, memo off) | 1.46 ms | < 1 s | 81.8 s |
//! | pso_paper/stepped (6,100 stepped simulations) | 1.77 s | < 1 s | 81.8 s |
//! | optimize_end_to_end | 53.2 ms | — | — |
//!
//! The design-search path (superposition, certified per joint, stepped where the voltage limit
//! is reached) meets every target by two to three orders of magnitude. The fully stepped
//! engine meets the 676-design target; one stepped cycle is just above 0.5 ms (its three
//! joints are independent, so two cores give at best 2/3 of the serial ~0.6–0.7 ms, and the
//! substep recursion is latency-bound), and 6,100 stepped simulations take 1.8 s.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::actuator::{DriveSpec, LoadDisturbanceModel, SimSettings, simulate_reference};
use limbkit::chain::Chain;
use limbkit::optimize::{Control, Exhaustive, Pso, Repeats};
use limbkit::study::StudySource;
use limbkit::study::leg::{self, Evaluation, LegProblem};
use limbkit::trajectory::Trajectory;

fn bench(c: &mut Criterion) {
    let chain = Chain::builtin("prosthesis3").unwrap();
    let traj = Trajectory::seed001_table2();
    let drives = [DriveSpec::ege_kucuk_2023(); 3];
    let settings = SimSettings::default();
    let model = LoadDisturbanceModel::new(&chain, &traj, &drives, &settings).unwrap();
    let scale = [3.028 / 2.91, 1.287 / 1.08, 1.287 / 1.08];

    let mut g = c.benchmark_group("leg");
    g.sample_size(20).measurement_time(Duration::from_secs(4));
    g.bench_function("precompute", |b| {
        b.iter(|| LoadDisturbanceModel::new(&chain, &traj, &drives, &settings).unwrap())
    });
    g.bench_function("cycle/superposition", |b| {
        b.iter(|| model.evaluate(black_box(&scale)).unwrap())
    });
    g.bench_function("cycle/superposition_energy_only", |b| {
        b.iter(|| model.evaluate_with(black_box(&scale), false).unwrap())
    });
    g.bench_function("cycle/stepped", |b| {
        b.iter(|| model.simulate(black_box(&scale), false).unwrap())
    });
    g.sample_size(10);
    g.bench_function("cycle/plain_rnea", |b| {
        b.iter(|| simulate_reference(&chain, &traj, &drives, black_box(&scale), &settings).unwrap())
    });

    let src = StudySource::builtin("leg", leg::DEFAULT_STUDY);
    let study = leg::load(&src).unwrap();
    let case = study.prepare(&Default::default()).unwrap();
    let problem = LegProblem::new(&case, &model).unwrap();
    g.bench_function("designs_676/superposition_exhaustive", |b| {
        b.iter(|| {
            Exhaustive::default()
                .run(&problem, Control::default())
                .unwrap()
        })
    });
    let pso = Pso::ege_kucuk_2023()
        .to_builder()
        .memo(false)
        .build()
        .unwrap();
    g.bench_function("pso_paper/superposition", |b| {
        b.iter(|| Repeats::from_master(1, 10).run(&pso, &problem, Control::default()))
    });
    let mut stepped_case = case.clone();
    stepped_case.optimize.evaluation = Evaluation::Stepped;
    let stepped = LegProblem::new(&stepped_case, &model).unwrap();
    g.bench_function("designs_676/stepped_exhaustive", |b| {
        b.iter(|| {
            Exhaustive::default()
                .run(&stepped, Control::default())
                .unwrap()
        })
    });
    g.bench_function("pso_paper/stepped", |b| {
        b.iter(|| Repeats::from_master(1, 10).run(&pso, &stepped, Control::default()))
    });
    g.bench_function("optimize_end_to_end", |b| {
        b.iter(|| {
            let case = study.prepare(&Default::default()).unwrap();
            case.optimize(Control::default()).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
