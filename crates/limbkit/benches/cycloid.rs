//! Cycloidal disc: validation (closed form + 4800-point sampled checks) and CAD export.

use criterion::{Criterion, criterion_group, criterion_main};
use limbkit::mechanism::cycloid::{CycloidDisc, DiscSpec, export, validate};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let spec = DiscSpec {
        eccentricity: 1.4e-3,
        ..DiscSpec::table4()
    };
    let disc = CycloidDisc::new(&spec).expect("valid parameters");
    c.bench_function("cycloid_validate_table4_e1.4_4800", |b| {
        b.iter(|| validate(black_box(&disc), 4800))
    });
    let v = validate(&disc, 4800);
    c.bench_function("cycloid_stl_2880", |b| {
        b.iter(|| export::stl(black_box(&disc), &v, 2880))
    });
    c.bench_function("cycloid_dxf_2880", |b| {
        b.iter(|| export::dxf(black_box(&disc), &v, 2880))
    });
}

// No criterion plots: plotters here is built with `ab_glyph`, whose text needs a registered font.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = bench
}
criterion_main!(benches);
