//! Criterion benchmarks of the chain hot paths: FK, Jacobian, RNEA and M(q) for the 3-DoF
//! prosthesis and the 6-DoF Puma 560, plus a mass-scaled torque from the per-link basis.
//!
//! Targets (issue 4): RNEA ≤ 0.2 µs (3-DoF) and ≤ 0.45 µs (Puma 560), no allocation per call.
//! Run: `cargo bench -p limbkit --bench chain`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::chain::{Chain, MAX_DOF};

fn bench_model(c: &mut Criterion, name: &str, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let chain = Chain::builtin(name).expect("built-in model");
    let n = chain.dof();
    let mut g = c.benchmark_group(name);
    g.bench_function("fk_end", |b| {
        b.iter(|| chain.end_pose(black_box(q)).expect("fk"))
    });
    let mut cols = [[0.0; 6]; MAX_DOF];
    g.bench_function("jacobian", |b| {
        b.iter(|| {
            chain
                .jacobian_into(black_box(q), &mut cols[..n])
                .expect("jacobian");
            black_box(&cols);
        })
    });
    let mut tau = [0.0; MAX_DOF];
    g.bench_function("rnea", |b| {
        b.iter(|| {
            chain
                .rnea_into(black_box(q), black_box(qd), black_box(qdd), &mut tau[..n])
                .expect("rnea");
            black_box(&tau);
        })
    });
    let mut m = [0.0; MAX_DOF * MAX_DOF];
    g.bench_function("mass_matrix", |b| {
        b.iter(|| {
            chain
                .mass_matrix_into(black_box(q), &mut m[..n * n])
                .expect("crba");
            black_box(&m);
        })
    });
    let mut qdd_out = [0.0; MAX_DOF];
    g.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            chain
                .forward_dynamics_into(
                    black_box(q),
                    black_box(qd),
                    black_box(qdd),
                    &mut qdd_out[..n],
                )
                .expect("aba");
            black_box(&qdd_out);
        })
    });
    let mut basis = [0.0; MAX_DOF * MAX_DOF];
    g.bench_function("torque_by_link", |b| {
        b.iter(|| {
            chain
                .torque_by_link_into(
                    black_box(q),
                    black_box(qd),
                    black_box(qdd),
                    &mut basis[..n * n],
                )
                .expect("basis");
            black_box(&basis);
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    bench_model(
        c,
        "prosthesis3",
        &[0.3, -0.1, 0.1],
        &[1.0, -0.5, 0.25],
        &[2.0, 1.0, -1.0],
    );
    bench_model(
        c,
        "puma560",
        &[0.1, 0.4, -0.8, 0.3, 0.6, -0.2],
        &[0.5, -0.3, 0.4, 1.0, -0.8, 0.6],
        &[1.0, 2.0, -1.5, 0.5, 0.3, -0.7],
    );
}

criterion_group!(chain, benches);
criterion_main!(chain);
