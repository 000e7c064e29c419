//! NSGA-II speed: one ZDT1 run, population 100 × 250 generations (25,100 evaluations of the
//! 30-variable problem), serial evaluation (target < 50 ms, issue 17), and the same with
//! automatic parallelism; the exact 3-objective hypervolume of a 100-point DTLZ2 front.
//! `tools/bench-nsga2` runs this beside pymoo's time for the same run.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::optimize::multi_testfns::{MultiFunction, MultiTestProblem};
use limbkit::optimize::{Nsga2, Parallelism, hypervolume};

fn zdt1(c: &mut Criterion) {
    let p = MultiTestProblem::new(MultiFunction::Zdt1);
    let mut g = c.benchmark_group("nsga2_zdt1_100x250");
    g.sample_size(20);
    for (name, mode) in [("serial", Parallelism::Serial), ("auto", Parallelism::Auto)] {
        let s = Nsga2::builder()
            .parallelism(mode)
            .build()
            .expect("valid settings");
        let mut seed = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                seed += 1;
                black_box(s.minimize(&p, seed).expect("runs").front.len())
            })
        });
    }
    g.finish();
}

fn hv3(c: &mut Criterion) {
    let p = MultiTestProblem::new(MultiFunction::Dtlz2);
    let front = Nsga2::default()
        .minimize(&p, 1)
        .expect("runs")
        .front_objectives();
    c.bench_function("hypervolume_dtlz2_front", |b| {
        b.iter(|| hypervolume(black_box(&front), &[1.1, 1.1, 1.1]).expect("valid"))
    });
}

criterion_group!(benches, zdt1, hv3);
criterion_main!(benches);
