//! Whole-run benchmarks of the exact propagator and the Newmark reference on a synthetic
//! ~105-DOF piecewise system (`cargo bench --bench solver`).
//!
//! The system: a chain of 105 masses (0.01–1 kg) and springs (1e4–1e9 N/m, log-spread),
//! Rayleigh damping (α = 1 s⁻¹, β = 1e-5 s, so the stiff modes are overdamped), skew
//! "gyroscopic" terms, gravity, harmonic forcing at Ω = 176 rad/s, and one looseness-like law on
//! the last mass: contact (2e8 N/m, 200 N·s/m) below 0, bolts (2e4 N/m, 125 N·s/m) above.

use criterion::{criterion_group, criterion_main, Criterion};
use faer::c64;
use rotorfault::fault::Regime;
#[path = "../tests/common/catalogue.rs"]
#[allow(dead_code)]
mod catalogue;
use catalogue::ChainSpec;
use rotorfault::solve::*;
use std::f64::consts::PI;
use std::time::Instant;

const N: usize = 105;

fn system() -> PiecewiseSystem {
    let masses: Vec<f64> = (0..N)
        .map(|i| 10f64.powf(-2.0 + 2.0 * ((i * 37) % N) as f64 / (N - 1) as f64))
        .collect();
    let springs: Vec<f64> = (0..N)
        .map(|i| 10f64.powf(4.0 + 5.0 * ((i * 53 + 11) % N) as f64 / (N - 1) as f64))
        .collect();
    let mut f_harmonic = vec![c64::new(0.0, 0.0); N];
    f_harmonic[N / 2] = c64::new(150.0, 0.0);
    f_harmonic[N - 3] = c64::new(0.0, 200.0);
    let mut f_const = vec![0.0; N];
    for (f, m) in f_const.iter_mut().zip(&masses) {
        *f = -9.81 * m;
    }
    ChainSpec {
        masses,
        springs,
        alpha: 1.0,
        beta: 1e-5,
        gyro: 2.0,
        switch_dof: N - 1,
        thresholds: vec![0.0],
        regimes: vec![
            Regime {
                k: 2e8,
                c: 200.0,
                f0: 0.0,
            },
            Regime {
                k: 2e4,
                c: 125.0,
                f0: 0.0,
            },
        ],
        omega: 176.0,
        f_harmonic,
        f_const,
    }
    .build()
}

fn run_exact(prop: &ExactPropagator, x0: &[f64], samples: u64, rec: &[usize]) -> (f64, usize) {
    let mut st = prop.stepper(0.0, x0).unwrap();
    let mut acc = 0.0;
    while st.sample_index() < samples {
        if let StepEvent::Sample { .. } = st.step().unwrap() {
            for &d in rec {
                acc += st.dof(d).0;
            }
        }
    }
    (acc, st.switches())
}

fn report() {
    let sys = system();
    let period = 2.0 * PI / sys.omega;
    let t = Instant::now();
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    let pre = t.elapsed().as_secs_f64();
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let t = Instant::now();
    let (_, sw) = run_exact(&prop, &x0, 256 * 1000, &[N - 1, N / 2]);
    let run = t.elapsed().as_secs_f64();
    let (_, sw10) = run_exact(&prop, &x0, 256 * 10, &[]);
    eprintln!("[report] exact: {sw10} switches in the first 10 periods");
    eprintln!(
        "[report] n = {N}, precomputation {pre:.3} s, worst eigenvector condition {:.2e}",
        prop.worst_condition()
    );
    eprintln!(
        "[report] exact: 1000 periods x 256 samples, 2 recorded DOFs: {run:.3} s, {sw} switches \
         ({:.2} per period)",
        sw as f64 / 1000.0
    );
    // Accuracy: exact at T/256 vs exact at T/64 (output-step independence), over 10 periods.
    let ends = |m: usize| -> Vec<f64> {
        let p = ExactPropagator::new(
            &sys,
            &StepOptions {
                dt: Some(period / m as f64),
                ..Default::default()
            },
        )
        .unwrap();
        let mut st = p.stepper(0.0, &x0).unwrap();
        while st.sample_index() < (m * 10) as u64 {
            st.step().unwrap();
        }
        let mut x = vec![0.0; 2 * N];
        st.state(&mut x);
        x
    };
    let a = ends(256);
    let b = ends(64);
    let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err_exact = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale;
    eprintln!("[report] exact, T/256 vs T/64 after 10 periods: max rel diff {err_exact:.2e}");
    // Newmark: error vs exact after 10 periods, and time, for several steps.
    for steps in [1024usize, 4096, 16384] {
        let nm = NewmarkIntegrator::new(&sys, steps, &StepOptions::default()).unwrap();
        let t = Instant::now();
        let mut st = nm.stepper(0.0, &x0).unwrap();
        let mut k = 0;
        while k < 2560 {
            if let StepEvent::Sample { .. } = st.step().unwrap() {
                k += 1;
            }
        }
        let el = t.elapsed().as_secs_f64();
        let mut x = vec![0.0; 2 * N];
        st.state(&mut x);
        let e = x
            .iter()
            .zip(&a)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
            / scale;
        eprintln!(
            "[report] Newmark {steps} steps/period: 10 periods in {el:.3} s ({:.1} s per 1000 \
             periods), rel error vs exact {e:.2e}, {} switches",
            el * 100.0,
            st.switches()
        );
    }
}

fn benches(c: &mut Criterion) {
    report();
    let sys = system();
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    let mut g = c.benchmark_group("solver");
    g.sample_size(10);
    g.bench_function("exact precompute n=105", |b| {
        b.iter(|| ExactPropagator::new(&sys, &StepOptions::default()).unwrap())
    });
    let prop = ExactPropagator::new(&sys, &StepOptions::default()).unwrap();
    g.bench_function("exact 1000 periods x 256 samples n=105", |b| {
        b.iter(|| run_exact(&prop, &x0, 256 * 1000, &[N - 1, N / 2]))
    });
    g.finish();
}

criterion_group!(solver, benches);
criterion_main!(solver);
