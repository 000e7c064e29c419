//! Criterion benchmarks of the leg study's drive design space (issue 14 item 4): the two infill
//! levels and, per joint, a gear ratio (8 levels) and a motor (4), 676 × 32³ = 22,151,168
//! designs.
//!
//! Target (issue 14): the whole `leg optimize` run on the default space under 1 s.
//! Run: `cargo bench -p limbkit --bench leg_drive`.
//!
//! What is measured:
//! * `drive/problem`: [`DriveProblem::new`] on a precomputed load-disturbance model: 96 joint
//!   drives (RK4 map, stability, superposition responses with friction), and every joint's
//!   figures for every masses and option (23,296 entries: joint 1 × 676 infill pairs, joints 2
//!   and 3 × 26 links 2–3 infills, × 32 options);
//! * `drive/oracle`: [`DriveProblem::oracle`], exact over the full product by per-joint
//!   decomposition;
//! * `drive/pso`: 10 repeats × 40 particles × 150 generations reading the table;
//! * `drive/optimize_end_to_end`: `limbkit leg optimize`'s computation without printing
//!   (study, model precompute, problem, oracle, PSO, the optimum re-simulated by the stepped
//!   engine).
//!
//! Figures (criterion medians, wall clock, 2-core VM shared with another session's builds,
//! 2026-12-18; ±10 % between samples):
//!
//! | benchmark | median | target |
//! |---|---|---|
//! | drive/problem (96 joint drives, 23,296 joint figures) | 495 ms | — |
//! | drive/oracle (22,151,168 designs, exact) | 0.16 ms | — |
//! | drive/pso (10 repeats × 6,040 evaluations) | 11.4 ms | — |
//! | drive/optimize_end_to_end | 487 ms | < 1 s |
//!
//! The table dominates: each entry is a superposition quadratic form plus two passes over the
//! 2,521 control instants (peak torque and voltage); entries whose torque or voltage bound fails
//! and whose linear regime is not certified are not simulated. `limbkit leg optimize` itself
//! (release build, printing included) took 0.6 s wall on the same machine.

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::actuator::LoadDisturbanceModel;
use limbkit::optimize::{Control, Repeats};
use limbkit::study::StudySource;
use limbkit::study::leg::{self, DriveProblem};

fn bench(c: &mut Criterion) {
    let src = StudySource::builtin("leg", leg::DEFAULT_STUDY);
    let study = leg::load(&src).unwrap();
    let case = study.prepare(&Default::default()).unwrap();
    let model =
        LoadDisturbanceModel::new(&case.chain, &case.trajectory, &case.drives, &case.settings)
            .unwrap();
    let mut g = c.benchmark_group("drive");
    g.sample_size(10).measurement_time(Duration::from_secs(8));
    g.bench_function("problem", |b| {
        b.iter(|| DriveProblem::new(&case, &model).unwrap())
    });
    let problem = DriveProblem::new(&case, &model).unwrap();
    g.bench_function("oracle", |b| b.iter(|| problem.oracle()));
    let pso = case.optimize.drive_pso().unwrap();
    g.bench_function("pso", |b| {
        b.iter(|| {
            Repeats::from_master(case.optimize.seed, case.optimize.repeats).run(
                &pso,
                &problem,
                Control::default(),
            )
        })
    });
    g.bench_function("optimize_end_to_end", |b| {
        b.iter(|| {
            let case = study.prepare(&Default::default()).unwrap();
            case.optimize_drive(Control::default()).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
