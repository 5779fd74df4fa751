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
    eprintln!("c_xi {cx:e} vs shallow limit {asym:e}: {rel:e}");
    assert!(rel < 6e-3, "c_xi {cx:e} vs {asym:e}: {rel:e}");
    // Along the edge the strips are loaded by η ∝ u: O(d^{7/2}), far smaller.
    assert!(ce < 1e-2 * cx, "{ce:e} vs {cx:e}");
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
