//! Verdicts from synthetic evidence, including the known traps.

use rotorfault::analysis::poincare::PoincareOptions;
use rotorfault::analysis::spectrum::{amplitude_spectrum, Window};
use rotorfault::analysis::verdict::{
    classify, Evidence, FloquetEvidence, Lyapunov, SpectralEvidence, Verdict,
};
use std::f64::consts::PI;

const GOLDEN: f64 = 0.618_033_988_749_894_9;

fn lyap(per_rev: f64, sigma: f64) -> Option<Lyapunov> {
    Some(Lyapunov {
        per_s: per_rev * 50.0,
        per_rev,
        uncertainty_per_rev: sigma,
    })
}

fn noise(k: usize, salt: u64) -> f64 {
    let mut z = (k as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ salt;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^= z >> 31;
    2.0 * ((z >> 11) as f64 / (1u64 << 53) as f64) - 1.0
}

fn periodic(n: usize, len: usize, rel_noise: f64) -> Vec<[f64; 2]> {
    (0..len)
        .map(|k| {
            let j = k % n;
            [
                1e-4 * (0.3 + 0.5 * noise(j, 1)) + 1e-4 * rel_noise * noise(k, 3),
                1e-4 * (0.2 + 0.5 * noise(j, 2)) + 1e-4 * rel_noise * noise(k, 4),
            ]
        })
        .collect()
}

fn quasi_periodic(len: usize) -> Vec<[f64; 2]> {
    // Samples at t = k revolutions of y = cos(2π φ t) + 0.2 cos(2π t), z = 0.6 sin(2π φ t):
    // frequencies 1 and the golden ratio φ; mod 1 the second rotates by φ − 1.
    (0..len)
        .map(|k| {
            let t = 2.0 * PI * (1.0 + GOLDEN) * k as f64;
            [t.cos() + 0.2 * (2.0 * PI * k as f64).cos(), 0.6 * t.sin()]
        })
        .collect()
}

fn logistic(r: f64, n: usize) -> Vec<[f64; 1]> {
    let mut x = 0.3;
    for _ in 0..2000 {
        x = r * x * (1.0 - x);
    }
    (0..n)
        .map(|_| {
            x = r * x * (1.0 - x);
            [x]
        })
        .collect()
}

fn henon(n: usize) -> Vec<[f64; 2]> {
    let (mut x, mut y) = (0.1, 0.1);
    for _ in 0..1000 {
        (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
    }
    (0..n)
        .map(|_| {
            (x, y) = (1.0 - 1.4 * x * x + y, 0.3 * x);
            [x, y]
        })
        .collect()
}

fn evidence<P: AsRef<[f64]>>(pts: &[P]) -> Evidence {
    Evidence::from_points(pts, &PoincareOptions::default(), 0).unwrap()
}

#[test]
fn verdict_strings_and_serde() {
    let cases = [
        (Verdict::P(1), "P1"),
        (Verdict::P(2), "P2"),
        (Verdict::P(16), "P16"),
        (Verdict::QuasiPeriodic, "quasi-periodic"),
        (Verdict::Chaotic, "chaotic"),
        (Verdict::Transient, "transient"),
        (Verdict::Undetermined, "undetermined"),
    ];
    for (v, s) in cases {
        assert_eq!(v.as_str(), s);
        assert_eq!(v.to_string(), s);
        assert_eq!(serde_json::to_string(&v).unwrap(), format!("\"{s}\""));
        assert_eq!(
            serde_json::from_str::<Verdict>(&format!("\"{s}\"")).unwrap(),
            v
        );
    }
    assert_eq!(Verdict::P(10).period(), Some(10));
    assert_eq!(Verdict::Chaotic.period(), None);
    for bad in ["P0", "P01", "P+1", "Px", "p2", "periodic", ""] {
        assert!(bad.parse::<Verdict>().is_err(), "{bad}");
    }
}

#[test]
fn quasi_periodic_with_zero_exponent() {
    let mut e = evidence(&quasi_periodic(1200));
    e.lyapunov = lyap(2e-4, 5e-4);
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::QuasiPeriodic);
    // Without the exponent: closed curve + regular 0–1 test.
    e.lyapunov = None;
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::QuasiPeriodic);
    // A clearly negative exponent contradicts a torus: not quasi-periodic.
    e.lyapunov = lyap(-0.05, 1e-3);
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
}

#[test]
fn p3_with_noise_at_1e9() {
    let mut e = evidence(&periodic(3, 1500, 1e-9));
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::P(3));
    assert_eq!(c.verdict.period(), Some(3));
    // Floquet agreement confirms it...
    e.floquet = Some(FloquetEvidence {
        period: 3,
        converged: true,
        multipliers: vec![(0.2, 0.5), (0.2, -0.5), (-0.6, 0.0)],
    });
    let c = classify(&e);
    assert_eq!(c.verdict, Verdict::P(3));
    assert!(c.reason.contains("confirmed"), "{}", c.reason);
    // ...an unstable orbit or another period does not.
    e.floquet.as_mut().unwrap().multipliers[2] = (-1.2, 0.0);
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
    e.floquet = Some(FloquetEvidence {
        period: 6,
        converged: true,
        multipliers: vec![(0.1, 0.0)],
    });
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
    // Non-converged shooting leaves the Poincaré verdict, and says so.
    e.floquet = Some(FloquetEvidence {
        period: 3,
        converged: false,
        multipliers: vec![],
    });
    let c = classify(&e);
    assert_eq!(c.verdict, Verdict::P(3));
    assert!(c.reason.contains("did not converge"));
    // A clearly positive exponent contradicts the period.
    e.floquet = None;
    e.lyapunov = lyap(0.3, 0.01);
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
}

#[test]
fn decaying_toward_fixed_point_is_transient() {
    let pts: Vec<[f64; 2]> = (0..300)
        .map(|k| {
            let r = (-0.01 * k as f64).exp();
            [2e-5 + 1e-4 * r, -1e-5 + 3e-5 * r]
        })
        .collect();
    let mut e = evidence(&pts);
    e.lyapunov = lyap(-0.01, 1e-3);
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Transient);
}

#[test]
fn slow_flip_near_period_doubling_is_transient_not_p2() {
    let pts: Vec<[f64; 2]> = (0..2000)
        .map(|k| {
            let a = (-(1.0 - 1e-5f64)).powi(k);
            [0.3 + a, 0.1 - 0.5 * a]
        })
        .collect();
    let c = classify(&evidence(&pts));
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Transient);
}

#[test]
fn logistic_chaos_with_positive_exponent() {
    let mut e = evidence(&logistic(3.97, 3000));
    e.lyapunov = lyap(0.6, 0.02);
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Chaotic);
    // One witness is not enough.
    e.lyapunov = None;
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
    // An uncertain exponent is not "clearly positive".
    e.lyapunov = lyap(0.05, 0.03);
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
}

#[test]
fn positive_exponent_without_enough_samples_for_0_1_is_undetermined() {
    let mut e = evidence(&logistic(3.97, 800));
    assert!(e.zero_one.is_none());
    e.lyapunov = lyap(0.6, 0.02);
    let c = classify(&e);
    assert_eq!(c.verdict, Verdict::Undetermined);
    assert!(c.reason.contains("unavailable"), "{}", c.reason);
}

#[test]
fn positive_exponent_with_regular_0_1_is_undetermined() {
    let mut e = evidence(&periodic(7, 2000, 1e-3)); // noisy beyond tolerance: no period
    assert!(e.poincare.period.is_none());
    e.lyapunov = lyap(0.5, 0.01);
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Undetermined);
}

#[test]
fn henon_is_chaotic_with_exponent_and_not_quasi_periodic_without() {
    let mut e = evidence(&henon(2000));
    e.lyapunov = lyap(0.42, 0.01);
    assert_eq!(classify(&e).verdict, Verdict::Chaotic);
    // Wrong evidence (λ ≈ 0) on a cloud must not become quasi-periodic.
    e.lyapunov = lyap(0.0, 1e-3);
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Undetermined);
}

#[test]
fn high_period_needs_enough_samples() {
    // 120 points of a period-37 sequence: the recurrence is there but only 3.2 repetitions.
    let c = classify(&evidence(&periodic(37, 120, 0.0)));
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Undetermined);
    assert!(c.reason.contains("37"));
    let c = classify(&evidence(&periodic(37, 400, 0.0)));
    assert_eq!(c.verdict, Verdict::P(37));
    // Fewer than three repetitions: not even a candidate; many distinct points, undetermined.
    let c = classify(&evidence(&periodic(37, 100, 0.0)));
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::Undetermined);
    // Short records of other high periods are not called transient either (the halves differ
    // by sampling, without a trend).
    let mut counts = std::collections::BTreeMap::new();
    for n in 33..=64 {
        let v = classify(&evidence(&periodic(n, 5 * n / 2, 0.0))).verdict;
        assert!(v.period().is_none(), "P{n} from 2.5 periods: {v}");
        *counts.entry(v.to_string()).or_insert(0) += 1;
    }
    println!("2.5 periods of P33..P64: {counts:?}");
    assert!(
        counts.get("undetermined").copied().unwrap_or(0) >= 28,
        "{counts:?}"
    );
}

fn spectral(signal: &[f64], spr: usize) -> SpectralEvidence {
    let s = amplitude_spectrum(signal, spr, Window::Hann).unwrap();
    SpectralEvidence {
        peaks: s.peaks(0.01),
        resolution: s.resolution(),
    }
}

#[test]
fn incommensurate_lines_from_a_long_record() {
    let (spr, revs) = (16, 4096);
    let qp: Vec<f64> = (0..spr * revs)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / spr as f64;
            t.cos() + 0.5 * (GOLDEN * t + 0.3).cos() + 0.1 * ((1.0 + GOLDEN) * t).cos()
        })
        .collect();
    let s = spectral(&qp, spr);
    assert_eq!(s.peaks.len(), 3, "{:?}", s.peaks);
    assert!(s.incommensurate());
    // A P3 signal with harmonics is commensurate with denominator 3, also with Hann and a record
    // that is not a multiple of 3 revolutions (off-bin lines).
    let p3: Vec<f64> = (0..spr * 1000)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / spr as f64;
            t.cos() + 0.3 * (t / 3.0).cos() + 0.1 * (5.0 * t / 3.0).sin()
        })
        .collect();
    let s3 = spectral(&p3, spr);
    assert_eq!(s3.common_denominator(), Some(3), "{:?}", s3.peaks);
    assert!(!s3.incommensurate());
    // Quasi-periodic from the spectrum when the Poincaré points are one-dimensional (no curve
    // test) and the exponent is zero.
    let pts: Vec<[f64; 1]> = (0..revs).map(|k| [qp[k * spr]]).collect();
    let mut e = evidence(&pts);
    assert!(e.poincare.curve.is_none());
    e.lyapunov = lyap(1e-4, 1e-4);
    assert_eq!(classify(&e).verdict, Verdict::Undetermined);
    e.spectrum = Some(s);
    let c = classify(&e);
    println!("{c:?}");
    assert_eq!(c.verdict, Verdict::QuasiPeriodic);
}

#[test]
fn evidence_and_classification_serialise() {
    let mut e = evidence(&periodic(2, 1200, 0.0));
    e.lyapunov = lyap(-0.05, 1e-3);
    let c = classify(&e);
    let js = serde_json::to_value(&c).unwrap();
    assert_eq!(js["verdict"], "P2");
    let ej = serde_json::to_value(&e).unwrap();
    assert_eq!(ej["poincare"]["period"], 2);
    assert_eq!(ej["lyapunov"]["per_rev"], -0.05);
    assert!(ej["lyapunov"]["per_s"].is_number());
    let back: Evidence = serde_json::from_value(ej).unwrap();
    assert_eq!(classify(&back), c);
    assert!(Evidence::from_points(&periodic(2, 10, 0.0), &PoincareOptions::default(), 2).is_err());
}
