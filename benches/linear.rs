//! Linear analyses of the seed rig: modal analysis at one speed (target < 10 ms) and a
//! 200-speed Campbell diagram (target < 1 s). `cargo bench --bench linear`.
use criterion::{criterion_group, criterion_main, Criterion};
use rotorfault::linear::{campbell, modal, Extent, ModalBasis};
use rotorfault::model::{Case, LinearSupport, Model};
use std::hint::black_box;

fn seed() -> Model {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/ma2013.toml")).unwrap();
    let case: Case = toml::from_str(&text).unwrap();
    Model::from_case(&case).unwrap()
}

fn bench(c: &mut Criterion) {
    // As the binary runs: faer's kernels sequential (parallelism comes from whole speeds).
    rotorfault::deterministic();
    let model = seed();
    // What `rotorfault modal --speed 1680` does: the basis with its certified truncation,
    // then the lowest 10 resonant modes.
    c.bench_function("modal seed rig 1680 rpm (10 modes, truncated)", |b| {
        b.iter(|| {
            let basis = ModalBasis::truncated_for(
                black_box(&model),
                LinearSupport::Contact,
                Extent::Lowest(10),
            )
            .unwrap();
            basis
                .modal(1680.0 * std::f64::consts::PI / 30.0, Extent::Lowest(10))
                .unwrap()
        })
    });
    c.bench_function("modal seed rig 1680 rpm (all modes, full)", |b| {
        b.iter(|| {
            modal(
                black_box(&model),
                1680.0 * std::f64::consts::PI / 30.0,
                LinearSupport::Contact,
            )
            .unwrap()
        })
    });
    let speeds: Vec<f64> = (0..200).map(|i| 50.0 * i as f64).collect();
    let mut g = c.benchmark_group("campbell");
    g.sample_size(10);
    g.bench_function("campbell seed rig 200 speeds", |b| {
        b.iter(|| campbell(black_box(&model), &speeds, 8, LinearSupport::Contact).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
