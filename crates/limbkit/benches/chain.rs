//! Criterion benchmarks of the chain hot paths: FK, Jacobian, RNEA and M(q) for the 3-DoF
//! prosthesis and the 6-DoF Puma 560, plus a mass-scaled torque from the per-link basis.
//!
//! Targets (issue 4): RNEA ≤ 0.2 µs (3-DoF) and ≤ 0.45 µs (Puma 560), no allocation per call.
//! Run: `cargo bench -p limbkit --bench chain`.
//!
//! Every function is measured twice: `wall/…` with criterion's wall clock, and `cpu/…` with
//! the thread's CPU time (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)` via the `cpu-time` crate),
//! which stays meaningful when other processes load the machine: time the thread spends
//! descheduled is not counted.
//!
//! Past figures (medians, 2-core shared dev machine, load average ~3, 2026-12-12):
//!
//! | model | clock | fk_end | jacobian | rnea | mass_matrix | forward_dynamics | torque_by_link |
//! |---|---|---|---|---|---|---|---|
//! | prosthesis3 | cpu | 78 ns | 123 ns | 153 ns | 188 ns | 410 ns | 199 ns |
//! | prosthesis3 | wall | 87 ns | 119 ns | 157 ns | 205 ns | 562 ns | 217 ns |
//! | puma560 | cpu | 153 ns | 183 ns | 292 ns | 375 ns | 818 ns | 377 ns |
//! | puma560 | wall | 171 ns | 231 ns | 352 ns | 484 ns | 986 ns | 452 ns |
//!
//! Same machine and run: Pinocchio 4.1 `pin.rnea` called from Python takes 816 ns
//! (prosthesis3) and 1360 ns (Puma 560, loaded from limbkit's exported URDF) CPU time per call,
//! Python binding overhead included.

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use limbkit::chain::{Chain, MAX_DOF};

/// Thread CPU time as a criterion measurement.
struct CpuTime;

/// Formats nanoseconds like criterion's wall-clock formatter.
struct NsFormatter;

impl ValueFormatter for NsFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = if typical < 1e3 {
            (1.0, "ns")
        } else if typical < 1e6 {
            (1e-3, "µs")
        } else if typical < 1e9 {
            (1e-6, "ms")
        } else {
            (1e-9, "s")
        };
        for v in values.iter_mut() {
            *v *= factor;
        }
        unit
    }

    fn scale_throughputs(
        &self,
        _typical: f64,
        _throughput: &Throughput,
        _values: &mut [f64],
    ) -> &'static str {
        "elements"
    }

    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for CpuTime {
    type Intermediate = cpu_time::ThreadTime;
    type Value = Duration;

    fn start(&self) -> Self::Intermediate {
        cpu_time::ThreadTime::now()
    }
    fn end(&self, i: Self::Intermediate) -> Self::Value {
        i.elapsed()
    }
    fn add(&self, v1: &Self::Value, v2: &Self::Value) -> Self::Value {
        *v1 + *v2
    }
    fn zero(&self) -> Self::Value {
        Duration::ZERO
    }
    fn to_f64(&self, value: &Self::Value) -> f64 {
        value.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NsFormatter
    }
}

fn bench_model<M: Measurement>(
    c: &mut Criterion<M>,
    clock: &str,
    name: &str,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) {
    let chain = Chain::builtin(name).expect("built-in model");
    let n = chain.dof();
    let mut g = c.benchmark_group(format!("{clock}/{name}"));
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

fn both<M: Measurement>(c: &mut Criterion<M>, clock: &str) {
    bench_model(
        c,
        clock,
        "prosthesis3",
        &[0.3, -0.1, 0.1],
        &[1.0, -0.5, 0.25],
        &[2.0, 1.0, -1.0],
    );
    bench_model(
        c,
        clock,
        "puma560",
        &[0.1, 0.4, -0.8, 0.3, 0.6, -0.2],
        &[0.5, -0.3, 0.4, 1.0, -0.8, 0.6],
        &[1.0, 2.0, -1.5, 0.5, 0.3, -0.7],
    );
}

fn wall(c: &mut Criterion) {
    both(c, "wall");
}

fn cpu(c: &mut Criterion<CpuTime>) {
    both(c, "cpu");
}

criterion_group!(wall_clock, wall);
criterion_group! {
    name = cpu_clock;
    config = Criterion::default().with_measurement(CpuTime);
    targets = cpu
}
criterion_main!(wall_clock, cpu_clock);
