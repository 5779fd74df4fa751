//! The certified modal truncation (`ModalBasis::truncated_for`) against the full state matrix:
//! same resonant eigenvalues, whirl and shapes on the seed rig and on a cross-coupled variant,
//! critical speeds that the full model confirms, and the fallback when the band is too narrow.
use crate::common;

use common::*;
use rotorfault::linear::{critical_speeds, Extent, Modal, ModalBasis, Whirl};
use rotorfault::model::{Case, LinearSupport, Model};

const RPM: f64 = std::f64::consts::PI / 30.0;

/// Campbell's 1X crossing against bisection on the full model (r/min).
const CAMPBELL_TOL: f64 = 3.5e-8;

/// Largest relative eigenvalue and shape differences of the lowest `k` resonant modes.
fn compare(truncated: &Modal, full: &Modal, k: usize, check_whirl: bool) -> (f64, f64) {
    assert_eq!(truncated.modes.len(), k);
    assert_eq!(full.modes.len(), k);
    let (mut de, mut ds): (f64, f64) = (0.0, 0.0);
    for (a, b) in truncated.modes.iter().zip(&full.modes) {
        de = de.max((a.eigenvalue - b.eigenvalue).norm() / b.eigenvalue.norm());
        let d = a.shape.iter().zip(&b.shape).map(|(x, y)| (x - y).norm());
        ds = ds.max(d.fold(0.0, f64::max));
        if check_whirl {
            assert_eq!(a.whirl, b.whirl, "whirl of the {} Hz mode", b.frequency_hz);
        }
    }
    (de, ds)
}

fn check_case(case: &Case, k: usize, speeds: &[f64]) -> (f64, f64) {
    let model = Model::from_case(case).unwrap();
    let sup = LinearSupport::Contact;
    let truncated = ModalBasis::truncated_for(&model, sup, Extent::Lowest(k)).unwrap();
    let full = ModalBasis::new(&model, sup).unwrap();
    assert!(
        truncated.retained() < model.ndof / 2 + 10,
        "truncation kept {} of {} coordinates",
        truncated.retained(),
        model.ndof
    );
    let (mut de, mut ds): (f64, f64) = (0.0, 0.0);
    for &n in speeds {
        let t = truncated.modal(n * RPM, Extent::Lowest(k)).unwrap();
        let f = full.modal(n * RPM, Extent::Lowest(k)).unwrap();
        // At rest the isotropic pairs are degenerate: their shapes and whirl are a basis choice.
        let (e, s) = compare(&t, &f, k, n > 0.0);
        eprintln!("measured: linear_truncation {n} r/min: eigenvalues {e:.1e}, shapes {s:.1e}");
        de = de.max(e);
        if n > 0.0 {
            ds = ds.max(s);
        }
    }
    (de, ds)
}

#[test]
fn seed_rig_truncation_matches_the_full_model() {
    let speeds: Vec<f64> = (0..=40).map(|i| 250.0 * i as f64).collect();
    let (de, ds) = check_case(&seed_case(), 8, &speeds);
    // Measured: 1.0e-10 (worst at 6250 r/min) and 3.8e-5 (session 8, 2026-12-15; shapes are
    // first-order in the truncation, eigenvalues second-order); 3x and 2.6x.
    assert!(de < 3e-10, "eigenvalues differ by {de:e}");
    assert!(ds < 1e-4, "shapes differ by {ds:e}");
}

#[test]
fn cross_coupled_bearings_truncation_matches_the_full_model() {
    // Oil-film cross-coupling (kyz ≠ kzy, cyz, czy) makes K non-symmetric: the skew part
    // couples every mode and enters the augmentation.
    let mut case = seed_case();
    for b in &mut case.bearing {
        let b = b.linear_mut().expect("the seed's bearings are linear");
        b.kyz = 4e7;
        b.kzy = -6e7;
        b.cyz = 150.0;
        b.czy = 150.0;
    }
    let speeds: Vec<f64> = (1..=20).map(|i| 500.0 * i as f64).collect();
    let (de, ds) = check_case(&case, 10, &speeds);
    // Measured: 1.6e-9 and 4.4e-4 (session 8, 2026-12-15); the worst are the
    // bearing-dominated modes near 1210 Hz (ξ = 0.39); 3x and 2.3x.
    assert!(de < 5e-9, "eigenvalues differ by {de:e}");
    assert!(ds < 1e-3, "shapes differ by {ds:e}");
}

#[test]
fn critical_speeds_from_the_truncation_are_crossings_of_the_full_model() {
    let model = Model::from_case(&seed_case()).unwrap();
    let full = ModalBasis::new(&model, LinearSupport::Contact).unwrap();
    let crit = critical_speeds(&model, 100.0, 20000.0).unwrap();
    assert!(crit.len() >= 2);
    for c in crit {
        let w = c * RPM;
        let m = full.modal(w, Extent::Below(2.0 * w)).unwrap();
        let gap = m
            .modes
            .iter()
            .filter(|m| m.whirl == Whirl::Forward)
            .map(|m| (m.eigenvalue.im - w).abs() / w)
            .fold(f64::INFINITY, f64::min);
        assert!(
            gap < 1e-7,
            "{c} r/min: nearest forward mode off 1X by {gap:e}"
        );
    }
}

#[test]
fn a_band_too_narrow_falls_back_to_the_full_model() {
    // Keeping 8 modes cannot hold the lowest 30 resonant ones: the full model answers, and the
    // answer is the full model's.
    let model = Model::from_case(&seed_case()).unwrap();
    let mut narrow = ModalBasis::new(&model, LinearSupport::Contact).unwrap();
    narrow.truncated_to(8).unwrap();
    assert!(narrow.retained() < model.ndof);
    let full = ModalBasis::new(&model, LinearSupport::Contact).unwrap();
    let w = 3000.0 * RPM;
    let a = narrow.modal(w, Extent::Lowest(30)).unwrap();
    let b = full.modal(w, Extent::Lowest(30)).unwrap();
    assert_eq!(a.modes.len(), b.modes.len());
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert_eq!(x.eigenvalue, y.eigenvalue);
    }
}

#[test]
fn campbell_from_rest_labels_the_planar_modes_by_continuity() {
    // The seed bearings are anisotropic (kyy ≠ kzz): at rest the modes are planar and their
    // whirl sense is round-off. Every column must hold four forward and four backward modes.
    let model = Model::from_case(&seed_case()).unwrap();
    let speeds: Vec<f64> = (0..=40).map(|i| 50.0 * i as f64).collect();
    let c = rotorfault::linear::campbell(&model, &speeds, 8, LinearSupport::Contact).unwrap();
    assert_eq!(c.whirl[0], c.whirl[1]);
    for (n, w) in speeds.iter().zip(&c.whirl) {
        let forward = w.iter().filter(|&&w| w == Whirl::Forward).count();
        assert_eq!(forward, 4, "{n} r/min: {w:?}");
    }
    assert_eq!(c.critical_speeds_rpm.len(), 1);
    // Independently of the Campbell tracking: bisection on the full model's lowest forward
    // mode for ω_forward(Ω) = Ω.
    let full = ModalBasis::new(&model, LinearSupport::Contact).unwrap();
    let gap = |n: f64| {
        let w = n * RPM;
        let m = full.modal(w, Extent::Lowest(8)).unwrap();
        let f = m.modes.iter().find(|m| m.whirl == Whirl::Forward).unwrap();
        f.eigenvalue.im - w
    };
    let (mut lo, mut hi) = (1500.0, 1900.0);
    assert!(gap(lo) > 0.0 && gap(hi) < 0.0);
    while hi - lo > 1e-6 {
        let mid = 0.5 * (lo + hi);
        if gap(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let crossing = 0.5 * (lo + hi);
    let d = c.critical_speeds_rpm[0] - crossing;
    eprintln!(
        "measured: linear_truncation Campbell 1X crossing {} r/min, bisection {crossing}: {d:e}",
        c.critical_speeds_rpm[0]
    );
    // Measured 1.1e-8 r/min (2026-12-15); 3x.
    assert!(d.abs() < CAMPBELL_TOL, "{d:e}");
}

/// The truncation's certificate against the truth: for truncations keeping 3 to 8 modes, at
/// rest and at speed, the estimated eigenvalue shift `|δλ|` of each listed mode (what
/// `ModalBasis::modal` accepts or refuses on) against its actual distance from the full
/// model's eigenvalue.
///
/// Measured (2026-12-15): below ~1e-10 |λ| the "error" is the two eigensolvers' round-off
/// (1e-9 to 6e-9 rad/s at 28 Hz whatever is kept) and the estimate cannot see it; above, the
/// estimate is low by a factor 1.7–2.2 (m = 3, 4 at 6450 r/min). Checked: (a) above the floor
/// the error is within 3x that factor of the estimate; (b) every mode the certificate would
/// accept (`|δλ| ≤ 1e-9 |λ|`) is within the documented 1e-8 |λ| of the full model (worst
/// measured 1.8e-10).
#[test]
fn truncation_certificate_bounds_the_true_error() {
    let model = Model::from_case(&seed_case()).unwrap();
    let full = ModalBasis::new(&model, LinearSupport::Contact).unwrap();
    let (mut worst_ratio, mut worst_accepted): (f64, f64) = (0.0, 0.0);
    let mut above_floor = 0;
    for m in [3, 4, 5, 6, 8] {
        let mut b = ModalBasis::new(&model, LinearSupport::Contact).unwrap();
        b.truncated_to(m).unwrap();
        for n in [0.0, 1680.0, 6450.0] {
            let w = n * RPM;
            let (t, est) = b
                .truncated_with_estimates(w, Extent::Lowest(2))
                .unwrap()
                .expect("a truncation that holds the lowest two modes");
            let f = full.modal(w, Extent::Lowest(2)).unwrap();
            for ((a, &e), r) in t.modes.iter().zip(&est).zip(&f.modes) {
                let lam = r.eigenvalue.norm();
                let err = (a.eigenvalue - r.eigenvalue).norm();
                eprintln!(
                    "measured: linear_truncation m = {m}, {n} r/min, {:.1} Hz: error {:.2e}, estimate {:.2e} (relative)",
                    r.frequency_hz,
                    err / lam,
                    e / lam
                );
                assert!(e.is_finite() && e >= 0.0);
                if err > 1e-10 * lam {
                    worst_ratio = worst_ratio.max(err / e);
                    above_floor += 1;
                }
                if e <= 1e-9 * lam {
                    worst_accepted = worst_accepted.max(err / lam);
                }
            }
        }
    }
    eprintln!(
        "measured: linear_truncation {above_floor} modes above the floor, worst error / estimate {worst_ratio:.3}; worst \
         accepted error {worst_accepted:.2e}"
    );
    assert!(above_floor >= 4, "{above_floor}");
    // (a) Measured 2.17; 3x.
    assert!(worst_ratio <= 6.5, "worst error / estimate {worst_ratio}");
    // (b) The guarantee of TRUNCATION_TOL's doc (src/linear/modal.rs).
    assert!(
        worst_accepted <= 1e-8,
        "worst accepted error {worst_accepted:e}"
    );
}

#[test]
fn a_nan_shift_estimate_is_not_certified() {
    // The certificate `|δλ| ≤ 1e-9 |λ|` must refuse an estimate it cannot evaluate: a NaN shift
    // (0/0) compares false with everything, so `shift > tol` alone would accept it (mutation
    // `truncation_nan_passes` in scripts/mutations.sh).
    use rotorfault::linear::modal::certifies;
    let lam = 1.0e3;
    assert!(certifies(0.0, lam));
    assert!(certifies(0.5e-9 * lam, lam));
    assert!(!certifies(2.0e-9 * lam, lam));
    assert!(!certifies(f64::INFINITY, lam));
    assert!(
        !certifies(f64::NAN, lam),
        "a NaN estimate passed the certificate"
    );
}
