//! PSO speed: one 8040-evaluation run (40 particles × (1 + 200) generations) on 10-D
//! Rastrigin in each parallel-evaluation mode (target < 1.5 ms per run, issue 3), the objective
//! alone for comparison, a seed-001-sized level problem with an expensive objective, and the
//! 26 × 26 exhaustive oracle.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::optimize::testfns::{Function, TestFunction};
use limbkit::optimize::{Control, Exhaustive, FnProblem, Parallelism, Point, Pso, Space, Variable};

fn rastrigin(c: &mut Criterion) {
    let p = TestFunction::new(Function::Rastrigin, 10, false).expect("valid test function");
    let mut g = c.benchmark_group("rastrigin10_8040_evals");
    for (name, mode) in [
        ("serial", Parallelism::Serial),
        ("parallel", Parallelism::Parallel),
        ("auto", Parallelism::Auto),
    ] {
        let pso = Pso::clerc_kennedy()
            .to_builder()
            .parallelism(mode)
            .build()
            .expect("valid settings");
        let mut seed = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                black_box(pso.minimize(&p, seed).best_value)
            })
        });
    }
    let x: Vec<Vec<f64>> = (0..8040)
        .map(|i| {
            (0..10)
                .map(|j| ((i * 7 + j * 13) % 100) as f64 / 10.0 - 5.0)
                .collect()
        })
        .collect();
    g.bench_function("objective_only", |b| {
        b.iter(|| x.iter().map(|xi| p.value(black_box(xi))).sum::<f64>())
    });
    g.finish();
}

/// Seed 001's shape: two 26-level variables, a constraint, an objective costing ~0.5 ms.
fn levels_expensive(c: &mut Criterion) {
    let labels = || (0..26).map(|i| format!("{} %", 50 + 2 * i));
    let space = Space::new(vec![
        Variable::levels("infill_1", labels()).expect("valid"),
        Variable::levels("infill_2", labels()).expect("valid"),
    ])
    .expect("valid");
    let p = FnProblem::new(space, 1, |x: Point<'_>, g: &mut [f64]| {
        let (a, b) = (x.level(0) as f64, x.level(1) as f64);
        let t = std::time::Instant::now();
        while t.elapsed().as_micros() < 500 {
            std::hint::spin_loop();
        }
        g[0] = 12.0 - a - b;
        (a - 9.0).powi(2) + (b - 4.0).powi(2)
    });
    let mut g = c.benchmark_group("levels_26x26_0p5ms");
    g.sample_size(10);
    for memo in [true, false] {
        for (name, mode) in [("serial", Parallelism::Serial), ("auto", Parallelism::Auto)] {
            let pso = Pso::ege_kucuk_2023()
                .to_builder()
                .parallelism(mode)
                .memo(memo)
                .build()
                .expect("valid");
            let tag = if memo { "memo" } else { "no_memo" };
            g.bench_function(format!("pso_610_evals_{tag}_{name}"), |b| {
                b.iter(|| black_box(pso.minimize(&p, 3).best_value))
            });
        }
    }
    g.bench_function("exhaustive_676", |b| {
        b.iter(|| {
            black_box(
                Exhaustive::default()
                    .run(&p, Control::default())
                    .expect("discrete")
                    .best_value,
            )
        })
    });
    g.finish();
}

criterion_group!(benches, rastrigin, levels_expensive);
criterion_main!(benches);
