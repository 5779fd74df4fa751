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
/// clearance points as their λ (δ1 = 1 mm is not reached by these P1 orbits); c2 with δ1 at
/// λ = 1, 0: 9.1e-6 and 7.2e-7, 1.2e-6 (ratios 0.08, 0.13; session 10; λ = 3, ratio 0.17
/// then, is left out since session 12: see the case list).
/// λ = 2 (P2 on both models until session 9: error 1.9e-5, ratio **2.06**, a likely reason,
/// not measured: a periodic orbit's error is the per-period model error amplified by
/// `(I − J)⁻¹` of its Poincaré map, large where a multiplier nears −1) is left out since
/// session 10: a P1 and the P2 coexist there and the two models now reach different ones.
/// Elsewhere ≤ 1.02: the certificate is the error's size, not a loose bound. The stated
/// factor is 3.
/// (λ ≤ 3 without the clearance and condition 2 at λ ≤ 4 are not periodic after 300
/// revolutions: not used.)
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
        // Low λ: the periodic points of `reproduce` down to λ = 0 (condition 2 with the
        // clearance stays periodic there, P2 at λ = 2; c1 λ = 3 is P1 only after 1200
        // revolutions, not yet after 300: not used).
        // λ = 3 left out since session 12, like λ = 2: two P1 orbits coexist there (y at the
        // section 5.883e-4 and 6.808e-4 m), each the same on both models (6.80767e-4 full,
        // 6.80768e-4 reduced), and which one a run from the linear start reaches moved with
        // the session's round-off changes (the full model now takes 600 transient revolutions
        // to the larger one, the reduced settles on the smaller): a basin, not a model error.
        // λ = 2 left out: a P1 and a P2 orbit coexist there, and which one a 300-revolution
        // transient reaches moves with round-off (session 10, after the event refinement's
        // new start: the full model reaches the P1, the reduced one the P2; before, both the
        // P2): a basin, not a model error.
        ("c2-lambda-clearance", 1.0),
        ("c2-lambda-clearance", 0.0),
    ];
    let all = studies();
    let mut table = Vec::new();
    for (id, value) in cases {
        let study = all.iter().find(|s| s.id == id).unwrap();
        let (model, speed) = model_for(study, value, &Variant::default()).unwrap();
        let full = run_point(&model, &spec(speed, ReduceChoice::Off)).unwrap();
        let red = run_point(&model, &spec(speed, ReduceChoice::Auto)).unwrap();
        // Against the nearest of the full run's last `period` section points: which point of
        // a P2 orbit a run ends on depends on its transient (a phase of the orbit, not an
        // error of the model).
        let period = full.classification.verdict.period().unwrap_or(1);
        let q = red.poincare.last().unwrap();
        let err = full.poincare[full.poincare.len() - period..]
            .iter()
            .map(|p| (p[0] - q[0]).hypot(p[1] - q[1]) / p[0].hypot(p[1]))
            .fold(f64::INFINITY, f64::min);
        let cert = red.model.certified_error;
        table.push((
            id,
            value,
            full.classification.verdict.to_string(),
            red.classification.verdict.to_string(),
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
    for (_, _, verdict, _, kind, _, cert, err) in &table {
        assert!(verdict.starts_with('P'), "not periodic:\n{fmt}");
        assert_eq!(*kind, ModelKind::Reduced, "{fmt}");
        assert!(*cert > 0.0 && *cert <= 1e-5, "{fmt}");
        assert!(*err <= FACTOR * cert, "{fmt}");
    }
}

/// Why condition 2 (6450 r/min) is not certified below 1e-6 by `auto` (best 1.3e-6 within 52
/// coordinates): not the receptances but the **load term**, the boundary response to the
/// harmonic (unbalance) load at Ω. The basis carries the load's *static* interior response
/// `K_ii⁻¹ f_i`; at Ω = 675 rad/s the interior's dynamic response to that load is reached only
/// slowly through the fixed-interface modes. Measured (c2 λ = 4, 30 modes, 38 coordinates):
/// receptance term 6.8e-7, load term 3.35e-6 (3.1e-6 at 34 modes, 1.3e-6 at 50). Adding the
/// exact fixed-interface response `Z_ii(Ω)⁻¹ f_i`, `Z = K − Ω²M + iΩD` (real and imaginary
/// parts, 2 vectors) drops the load term to 9.9e-10 and the certificate to 6.7e-7 at 40
/// coordinates (6.0e-8 at 48). Tried in `auto` in session 8 (added only when no plain basis
/// is certified): condition 2 at λ = 8 then ran on 40 coordinates, observed Poincaré error
/// 1.7e-11; but c2 with δ1 at λ = 2 read P1 (reduced) against P2 (full), both confirmed stable
/// by shooting. Session 10 explained it: the two orbits coexist there, and the full model
/// itself reaches the P1 after a change of round-off in its transient; `auto` now adds the
/// vectors when no plain basis is certified ([`Reducer::with_dynamic_loads`]; test below). This
/// test pins the diagnosis.
#[test]
fn condition_2_certificate_is_the_harmonic_load_term() {
    use faer::linalg::solvers::Solve;
    use faer::{c64, Mat};
    use rotorfault::model::NodeDof;
    use rotorfault::solve::reduce::Reducer;
    let all = studies();
    let study = all.iter().find(|s| s.id == "c2-lambda").unwrap();
    let (model, speed) = model_for(study, 4.0, &Variant::default()).unwrap();
    let omega = speed * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let mut record = vec![model.dof(26, NodeDof::Y), model.dof(26, NodeDof::Z)];
    if let Some(p) = model.pedestals.first() {
        record.push(p.dof);
    }
    let red = Reducer::new(&sys, &record, 256).unwrap();
    let b = red.boundary().to_vec();
    let n = sys.n();
    let interior: Vec<usize> = (0..n).filter(|i| b.binary_search(i).is_err()).collect();
    let ni = interior.len();
    let z = Mat::<c64>::from_fn(ni, ni, |i, j| {
        let (p, q) = (interior[i], interior[j]);
        c64::new(
            sys.k[(p, q)] - omega * omega * sys.m[(p, q)],
            omega * sys.d[(p, q)],
        )
    });
    let f = Mat::<c64>::from_fn(ni, 1, |i, _| sys.f_harmonic[interior[i]]);
    let u = z.partial_piv_lu().solve(&f);
    let t = red.basis.transformation(30);
    let r = t.ncols();
    let mut t2 = Mat::<f64>::zeros(n, r + 2);
    t2.subcols_mut(0, r).copy_from(&t);
    for (i, &p) in interior.iter().enumerate() {
        t2[(p, r)] = u[(i, 0)].re;
        t2[(p, r + 1)] = u[(i, 0)].im;
    }
    let plain = red.certificate_of(&t, false).unwrap();
    let enriched = red.certificate_of(&t2, false).unwrap();
    eprintln!("plain {plain:?}\nenriched {enriched:?}");
    // Without: the load term dominates and exceeds the default tolerance (measured 3.35e-6
    // against a receptance term of 6.8e-7).
    assert!(
        plain.load > 1e-6 && plain.load > 3.0 * plain.receptance,
        "{plain:?}"
    );
    // With: the load term vanishes (9.9e-10) and the certificate is below 1e-6 (6.7e-7).
    assert!(enriched.load < 3e-9, "{enriched:?}");
    assert!(enriched.error < 1e-6, "{enriched:?}");
}

/// At the default tolerance (1e-6) `auto` certifies condition 2 (6450 r/min) with the dynamic
/// load vectors `Z_ii(Ω)⁻¹ f_i` in the basis, and the certificate bounds the observed error
/// there too. Measured (session 10): λ = 8 and 5, 40 coordinates, certificate 6.7e-7, observed
/// Poincaré errors 1.6e-11 and 8.5e-10 (the static-only basis: best 1.3e-6 at 52 coordinates).
#[test]
fn condition_2_is_certified_with_the_dynamic_load_vectors() {
    let all = studies();
    let study = all.iter().find(|s| s.id == "c2-lambda").unwrap();
    for value in [8.0, 5.0] {
        let (model, speed) = model_for(study, value, &Variant::default()).unwrap();
        let full = run_point(&model, &spec(speed, ReduceChoice::Off)).unwrap();
        let mut s = spec(speed, ReduceChoice::Auto);
        s.reduce.tol = 1e-6;
        let red = run_point(&model, &s).unwrap();
        let (p, q) = (full.poincare.last().unwrap(), red.poincare.last().unwrap());
        let err = (p[0] - q[0]).hypot(p[1] - q[1]) / p[0].hypot(p[1]);
        let cert = red.model.certified_error;
        eprintln!(
            "measured: c2 λ = {value}: {:?} {} coordinates, certificate {cert:e}, error {err:e}",
            red.model.kind, red.model.coordinates
        );
        assert_eq!(red.model.kind, ModelKind::Reduced, "λ = {value}");
        assert!(cert > 0.0 && cert <= 1e-6, "λ = {value}: {cert:e}");
        assert_eq!(
            full.classification.verdict.to_string(),
            red.classification.verdict.to_string()
        );
        assert!(err <= FACTOR * cert, "λ = {value}: {err:e} vs {cert:e}");
    }
}
