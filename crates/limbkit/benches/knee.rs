//! The knee study with no arguments (`limbkit knee study`): the whole pipeline (gait target,
//! 10 PSO runs of the four-bar synthesis, cycloid, chain, the drive of both designs along the
//! gait with a 10-minute walk, the paper's design), the same with a 60-minute walk, and with
//! every output file rendered (`--out`), plus the drivetrain's cycle check alone.
//!
//! Targets: issue 7, `limbkit knee study` with no arguments in under 2 s (release); issue 13,
//! with the drive and `--walk 10min` in under 1 s (release).
//! Run: `cargo bench -p limbkit --bench knee`.
//!
//! Figures (medians, quiet 2-core dev machine, 2026-12-18, stop 22, issue 13: objective
//! `energy` in two stages, the swarm's drive on 100 gait samples): default run 738 ms, with a
//! 60-minute walk 741 ms, objective `rom` alone 411 ms, run + all outputs 1.18 s, cycle check of
//! 100 samples 7.6 µs. With a fuzzer on one of the two cores the default run took 1.43 s.
//!
//! Earlier figures (medians, 2-core dev machine, 2026-12-18, issue 13: Horst S01 adult gait, rom
//! objective, catalog motor, the drive of both designs along the gait): run 369 ms, run with a
//! 60-minute walk 404 ms, run + all outputs 789 ms, cycle check of 100 samples 6.4 µs.
//!
//! Past figures (medians, 2-core shared dev machine, 2026-12-12): run 262 ms, run + all
//! outputs (plots, drawings, CAD, reports) 528 ms, cycle check of 100 samples 7.5 µs. The CLI
//! end to end (`time limbkit knee study --out DIR`, release) took 0.42–0.63 s wall.

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::mechanism::drivetrain::check::{CycleSample, SamplePose, check};
use limbkit::mechanism::drivetrain::{Drivetrain, PERRY_PHASES};
use limbkit::progress::NoProgress;
use limbkit::study::StudySource;
use limbkit::study::knee;
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let src = StudySource::builtin("knee", knee::DEFAULT_STUDY);
    let study = knee::load(&src).expect("default study parses");
    let mut g = c.benchmark_group("knee");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("knee_study_default_run", |b| {
        b.iter(|| {
            knee::run(black_box(&study), knee::GaitBytes::default(), &NoProgress).expect("runs")
        })
    });
    let mut long = study.clone();
    long.drive.walk = limbkit::units::Time::from_si(3600.0);
    g.bench_function("knee_study_default_run_walk_60min", |b| {
        b.iter(|| {
            knee::run(black_box(&long), knee::GaitBytes::default(), &NoProgress).expect("runs")
        })
    });
    let mut rom = study.clone();
    rom.fourbar.objective = limbkit::mechanism::fourbar::fit::Objective::Rom;
    g.bench_function("knee_study_rom_objective_run", |b| {
        b.iter(|| {
            knee::run(black_box(&rom), knee::GaitBytes::default(), &NoProgress).expect("runs")
        })
    });
    g.bench_function("knee_study_default_run_and_outputs", |b| {
        b.iter(|| {
            let out = knee::run(black_box(&study), knee::GaitBytes::default(), &NoProgress)
                .expect("runs");
            out.outputs(&src, false).expect("outputs")
        })
    });
    g.finish();

    let dt = Drivetrain::al_kouzbary_2022();
    let samples: Vec<CycleSample> = (0..100)
        .map(|k| {
            let p = f64::from(k) / 100.0;
            CycleSample {
                phase: p,
                joint_torque_n_m: 60.0 * (std::f64::consts::TAU * p).sin(),
                motor_speed_rad_s: -250.0,
                pose: SamplePose::Linkage {
                    velocity_ratio: 0.2 + 0.5 * (std::f64::consts::TAU * p).cos(),
                },
            }
        })
        .collect();
    c.bench_function("drivetrain_cycle_check_100", |b| {
        b.iter(|| check(black_box(&dt), &samples, &PERRY_PHASES).expect("checks"))
    });
}

// No criterion plots: plotters here is built with `ab_glyph`, whose text needs a registered font.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
