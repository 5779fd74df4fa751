//! The certificate bounds the error a reduced run actually makes: over periodic cases of the
//! seed rig (both loading conditions, λ = 8 … 0, with and without the clearance δ1), the
//! relative distance of the reduced run's Poincaré point to the full run's stays below the
//! certified error times a stated factor.
use rotorfault::reproduce::ma2013::{model_for, studies, Variant};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::reduce::{ModelKind, ReduceChoice, ReduceOptions};

/// Observed Poincaré error ≤ FACTOR × certified error. Measured (certificate, error, ratio):
/// c1 λ=8 1.2e-7, 6.6e-8, 0.54; λ=6 2.5e-7, 2.6e-7, 1.02; λ=4 6.4e-7, 2.1e-7, 0.33;
/// c2 λ=8 9.1e-6, 3.2e-6, 0.36; λ=6 9.1e-6, 6.9e-6, 0.76; λ=5 9.1e-6, 8.5e-7, 0.09; the
/// clearance points as their λ (δ1 = 1 mm is not reached by these P1 orbits). The largest ratio
/// is 1.02: the certificate is the error's size, not a loose bound; the stated factor is 3.
/// (λ = 1, 0 and condition 2 at λ ≤ 4 are not periodic after 300 revolutions: not used.)
const FACTOR: f64 = 3.0;

fn spec(speed: f64, choice: ReduceChoice) -> RunSpec {
    let mut s = RunSpec::new(speed);
    s.revs = 8;
    s.transient = 300;
    s.lyapunov = false;
    s.floquet = false;
    // Tolerance 1e-5: condition 2 runs at 6450 r/min, whose Nyquist band (13.8 kHz) needs more
    // modes than `auto` allows at 1e-6 (best 1.3e-6 at 57 coordinates: it runs the full model
    // there); the bound is checked on the reduced model all the same.
    s.reduce = ReduceOptions { choice, tol: 1e-5 };
    s
}

#[test]
fn certificate_bounds_the_poincare_error_of_periodic_runs() {
    // (study, value): P1 points of both conditions over λ, and points with the clearance.
    let cases = [
        ("c1-lambda", 8.0),
        ("c1-lambda", 6.0),
        ("c1-lambda", 4.0),
        ("c2-lambda", 8.0),
        ("c2-lambda", 6.0),
        ("c2-lambda", 5.0),
        ("c1-lambda-clearance", 8.0),
        ("c1-lambda-clearance", 6.0),
        ("c2-lambda-clearance", 8.0),
    ];
    let all = studies();
    let mut table = Vec::new();
    for (id, value) in cases {
        let study = all.iter().find(|s| s.id == id).unwrap();
        let (model, speed) = model_for(study, value, &Variant::default()).unwrap();
        let full = run_point(&model, &spec(speed, ReduceChoice::Off)).unwrap();
        let red = run_point(&model, &spec(speed, ReduceChoice::Auto)).unwrap();
        let (p, q) = (full.poincare.last().unwrap(), red.poincare.last().unwrap());
        let err = (p[0] - q[0]).hypot(p[1] - q[1]) / p[0].hypot(p[1]);
        let cert = red.model.certified_error;
        table.push((
            id,
            value,
            full.classification.verdict.to_string(),
            red.model.kind,
            red.model.coordinates,
            cert,
            err,
        ));
    }
    let fmt = table
        .iter()
        .map(|r| format!("{r:?}"))
        .collect::<Vec<_>>()
        .join("\n");
    eprintln!("{fmt}");
    for (_, _, verdict, kind, _, cert, err) in &table {
        assert!(verdict.starts_with('P'), "not periodic:\n{fmt}");
        assert_eq!(*kind, ModelKind::Reduced, "{fmt}");
        assert!(*cert > 0.0 && *cert <= 1e-5, "{fmt}");
        assert!(*err <= FACTOR * cert, "{fmt}");
    }
}
