//! Crack depth → loss ratios (src/fault/crack/compliance.rs): the strip-method quadrature
//! against its shallow-crack closed form, and its trends with depth.

use rotorfault::fault::crack::compliance::{dimensionless_compliance, loss_ratios};
use std::f64::consts::PI;

/// Shallow cracks: every strip sees `F → 1.122` and `v_m ≈ 2d − u²/2`, so
/// `c̄_ξ → (32/π)·1.122²·(64/15) d^{5/2}`. At d = 1e-3 the quadrature agrees to 2.0e-3
/// relative (the next term is O(d)); 3x.
#[test]
fn shallow_crack_limit() {
    let d: f64 = 1e-3;
    let (cx, ce) = dimensionless_compliance(d);
    let asym = 32.0 / PI * 1.122f64.powi(2) * 64.0 / 15.0 * d.powf(2.5);
    let rel = (cx / asym - 1.0).abs();
    eprintln!("measured: crack_compliance c_xi {cx:e} vs shallow limit {asym:e}: {rel:e}");
    assert!(rel < 6e-3, "c_xi {cx:e} vs {asym:e}: {rel:e}");
    // Along the edge the strips are loaded by η ∝ u: O(d^{7/2}), far smaller.
    assert!(ce < 1e-2 * cx, "{ce:e} vs {cx:e}");
}

/// The edge-wise compliance from first principles, with no table: Castigliano on the strain
/// energy `U = (1 − ν²)/E ∫ K_I² dA`, `K_I = M k`, gives `c = ∂²U/∂M² = 2(1 − ν²)/E ∫ k² dA`
/// for either moment, so the same `32/π = 2 · 16/π` stands before both integrals. A shallow
/// crack (`u = 2√d t`, `v_m = 2d(1 − t²)`, `F_t → 1.122`) then has the closed form
/// `c̄_η → (32/π)·1.122²·(256/105) d^{7/2}` (`∫ t²(1 − t²)² dt = 16/105` over [−1, 1]).
/// Measured at d = 1e-3: 6.1e-4 relative (the O(d) terms); bound 2e-3. The ROSS table's
/// `c̄₄₄` is half of this (`compliances_against_papadopoulos_and_dimarogonas`), so its factor
/// 2 is missing, not ours (docs/faults.md, "Edge-wise compliance: whose factor").
#[test]
fn edgewise_shallow_crack_limit() {
    let d: f64 = 1e-3;
    let (_, ce) = dimensionless_compliance(d);
    let asym = 32.0 / PI * 1.122f64.powi(2) * 256.0 / 105.0 * d.powf(3.5);
    let rel = (ce / asym - 1.0).abs();
    eprintln!("measured: c_eta {ce:e} vs shallow limit {asym:e}: {rel:e}");
    assert!(rel < 2e-3, "c_eta {ce:e} vs {asym:e}: {rel:e}");
}

/// Both losses grow with depth, the crack-normal one faster, and stay below 1.
#[test]
fn losses_grow_with_depth() {
    let mut last = (0.0, 0.0);
    for i in 1..=10 {
        let d = 0.05 * i as f64;
        let (x, e) = loss_ratios(d, 0.02, 0.02, 0.3);
        assert!(x > last.0 && e > last.1 && x > e && x < 1.0, "{d}: {x} {e}");
        last = (x, e);
    }
}

/// Papadopoulos & Dimarogonas's dimensionless bending compliances of the cracked section
/// (*J. Sound Vib.* 117 (1987) 81–93), as tabulated in the ROSS rotordynamics package
/// (petrobras/ross, `ross/faults/data/PAPADOPOULOS.csv`, columns `c55`, `c44` against
/// α = a/R, scaled there by `(1 − ν²)/(E R³)` as here): (a/D, c̄₅₅, c̄₄₄).
const PAPADOPOULOS: [(f64, f64, f64); 10] = [
    (0.05, 0.0277722, 0.000425851),
    (0.10, 0.144614, 0.00474954),
    (0.15, 0.372215, 0.019617),
    (0.20, 0.72488, 0.0545213),
    (0.25, 1.22153, 0.12323),
    (0.30, 1.8922, 0.247011),
    (0.35, 2.78458, 0.461042),
    (0.40, 3.97355, 0.827564),
    (0.45, 5.57764, 1.46565),
    (0.50, 7.79039, 2.63318),
];

/// The crack-opening compliance `c̄_ξ` (bending in the ξ–x plane, `M_η`) against the published
/// `c̄₅₅` from a/D = 0.05 to 0.5. Measured worst 3.7e-6 relative (the table's six digits): the
/// table was evidently computed with the same strip functions, so this pins our quadrature to
/// it rather than to an experiment; tolerance 1.2e-5.
///
/// The edge-wise compliance `c̄_η` (`M_ξ`) is exactly twice the tabulated `c̄₄₄` at every depth
/// (measured ratio 2.0000 to the printed four decimals). Resolved in our favour: the
/// derivative of the quadratic strain energy puts the same factor 2 (`32/π`) before both
/// integrals; the table's `c̄₅₅` carries it (it matches ours), its `c̄₄₄` does not (`16/π`, or
/// equivalently the even integrand over one half of the crack, `η ≥ 0`, not doubled). The
/// prefactor-free check: a shallow crack's two strips both see `F → 1.122`, so `c̄_η/c̄_ξ`
/// depends on the geometry alone and tends to `4d/7`; ours does (1.0014 × at d = 1e-3) and the
/// table's is `2d/7`. `edgewise_shallow_crack_limit` checks `c̄_η` itself against the closed
/// form. The test pins the factor 2 so that a change on either side is seen.
#[test]
fn compliances_against_papadopoulos_and_dimarogonas() {
    let mut worst = 0.0f64;
    for (d, c55, c44) in PAPADOPOULOS {
        let (cx, ce) = dimensionless_compliance(d);
        let rel = (cx / c55 - 1.0).abs();
        let ratio = ce / c44;
        eprintln!("a/D {d}: c_xi {cx:.6} vs c55 {c55} ({rel:.2e}); c_eta {ce:.6} = {ratio:.4} c44");
        worst = worst.max(rel);
        assert!(rel < 1.2e-5, "a/D {d}: {cx} vs {c55}");
        assert!((ratio - 2.0).abs() < 2e-4, "a/D {d}: c_eta/c44 = {ratio}");
    }
    eprintln!("measured: crack_compliance worst c_xi difference from c55 {worst:.2e}");
    // The shallow limit of the ratio, 4d/7 (leading order; measured 1.0014 × at d = 1e-3).
    let d = 1e-3;
    let (cx, ce) = dimensionless_compliance(d);
    let r = (ce / cx) / (4.0 * d / 7.0);
    eprintln!("measured: crack_compliance c_eta/c_xi at d = 1e-3: {r:.4} × 4d/7");
    assert!((r - 1.0).abs() < 5e-3, "{r}");
}
