//! Cost of the per-run analyses at the sizes a `simulate` run produces: a 64-samples-per-rev
//! record of 240 revolutions (spectrum), 3000 once-per-revolution points (Poincaré, 0–1 test).

use criterion::{criterion_group, criterion_main, Criterion};
use rotorfault::analysis::poincare::{analyse, PoincareOptions};
use rotorfault::analysis::spectrum::{SpectrumAnalyzer, Window};
use rotorfault::analysis::zero_one::zero_one_test;
use std::hint::black_box;

fn logistic(n: usize) -> Vec<f64> {
    let mut x = 0.3;
    (0..n)
        .map(|_| {
            x = 3.97 * x * (1.0 - x);
            x
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let (spr, revs) = (64, 240);
    let signal: Vec<f64> = (0..spr * revs)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / spr as f64;
            t.cos() + 0.2 * (t / 2.0).cos() + 0.01 * (t / 10.0).sin()
        })
        .collect();
    let mut an = SpectrumAnalyzer::new(spr, revs, Window::Hann).unwrap();
    c.bench_function("spectrum 64x240 hann", |b| {
        b.iter(|| an.analyze(black_box(&signal)).unwrap())
    });
    let phi = logistic(3000);
    c.bench_function("zero_one 3000", |b| {
        b.iter(|| zero_one_test(black_box(&phi)))
    });
    let pts: Vec<[f64; 2]> = phi.windows(2).map(|w| [w[0], w[1]]).collect();
    c.bench_function("poincare 3000 chaotic", |b| {
        b.iter(|| analyse(black_box(&pts), &PoincareOptions::default()).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
