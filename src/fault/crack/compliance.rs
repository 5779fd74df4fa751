//! Crack depth → stiffness-loss ratios of the cracked element, by the strip method of fracture
//! mechanics (Dimarogonas & Paipetis 1983; Papadopoulos & Dimarogonas, *J. Sound Vib.* 117
//! (1987) 81–93, the bending terms of their local compliance matrix).
//!
//! **Geometry.** A solid circular shaft of radius `R` with a straight-fronted transverse crack
//! of depth `a` (`d = a/D`). In the rotating crack frame `ξ` is the crack-edge normal (the crack
//! mouth on the `+ξ` surface, its front the line `ξ = R − a`) and `η` runs along the crack edge.
//! The cracked section is cut into strips parallel to `ξ` at `η = R u`, `|u| ≤ u_b =
//! √(1 − (1 − 2d)²)`, of height `h = 2R√(1 − u²)`, each holding an edge crack of depth
//! `α = R v`, `0 ≤ v ≤ v_m(u) = √(1 − u²) − (1 − 2d)`.
//!
//! **Stress intensity.** A moment `M_η` (about `η`, bending in the `ξ`–x plane, which opens the
//! crack) loads each strip in pure bending, with edge stress `4 M_η √(R² − η²)/(πR⁴)`; a moment
//! `M_ξ` loads it in uniform tension `4 M_ξ η/(πR⁴)`. With Tada's strip functions (Tada, Paris &
//! Irwin, *The Stress Analysis of Cracks Handbook*, 1973), `s = α/h`, `λ = πs/2`,
//!
//! ```text
//! F_b(s) = √(tan λ / λ) [0.923 + 0.199 (1 − sin λ)⁴] / cos λ      (bending)
//! F_t(s) = √(tan λ / λ) [0.752 + 2.02 s + 0.37 (1 − sin λ)³] / cos λ   (tension)
//! K_I = σ √(πα) F(s).
//! ```
//!
//! **Compliance.** The strain energy released by the crack (plane strain) is
//! `U = (1 − ν²)/E ∫ K_I² dA`; Castigliano gives the added rotational compliance
//! `ΔC = ∂²U/∂M² = (1 − ν²)/(E R³) · c̄` with the dimensionless
//!
//! ```text
//! c̄_ξ = (32/π) ∫∫ (1 − u²) v F_b(s)² dv du      (deflection along ξ: M_η)
//! c̄_η = (32/π) ∫∫ u² v F_t(s)² dv du             (deflection along η: M_ξ)
//! s = v / (2√(1 − u²))
//! ```
//!
//! over the crack area; small depths give `c̄_ξ → (32/π)·1.12²·(64/15)·d^{5/2}` (tested).
//!
//! **Smeared over the element.** The crack's local rotational spring `ΔC` in series with the
//! element's bending compliance under a uniform moment, `L/(EI)`, is replaced by a uniform
//! bending stiffness loss of the whole element, `EI' = EI (1 − dk)`, with the same end rotation:
//!
//! ```text
//! x = EI ΔC / L = π (1 − ν²) c̄ R / (4 L),   dk = x / (1 + x).
//! ```
//!
//! **Validity.** Linear elastic fracture mechanics, plane strain, a straight crack front, the
//! crack fully open (the breathing law decides how much of the loss acts), a solid section, and
//! an element about as long as the shaft diameter or longer (the local flexibility is smeared
//! over `L`). The strip functions hold for every `s < 1`; this file accepts `0 < d ≤ 0.5`
//! (the range Papadopoulos & Dimarogonas tabulate; deeper cracks: give `dk_xi`, `dk_eta`).

use std::f64::consts::PI;

/// Largest crack depth `a/D` accepted by [`loss_ratios`].
pub const MAX_DEPTH: f64 = 0.5;

/// Tada's strip function in pure bending (`F_b`).
fn f_bending(s: f64) -> f64 {
    if s <= 0.0 {
        return 1.122;
    }
    let l = 0.5 * PI * s;
    (l.tan() / l).sqrt() * (0.923 + 0.199 * (1.0 - l.sin()).powi(4)) / l.cos()
}

/// Tada's strip function in uniform tension (`F_t`).
fn f_tension(s: f64) -> f64 {
    if s <= 0.0 {
        return 1.122;
    }
    let l = 0.5 * PI * s;
    (l.tan() / l).sqrt() * (0.752 + 2.02 * s + 0.37 * (1.0 - l.sin()).powi(3)) / l.cos()
}

/// Five-point Gauss–Legendre nodes and weights on [−1, 1].
const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// `∫_a^b f` by composite 5-point Gauss–Legendre on `n` equal panels.
fn integrate(a: f64, b: f64, n: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = 0.0;
    for k in 0..n {
        let mid = a + (k as f64 + 0.5) * h;
        for &(x, w) in &GL5 {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    0.5 * h * sum
}

/// The dimensionless added compliances `(c̄_ξ, c̄_η)` of a crack of depth `d = a/D`
/// (module documentation). The outer integral is taken in `u = u_b sin θ`, which removes the
/// square-root behaviour of `v_m(u)` at the crack-edge corners.
pub fn dimensionless_compliance(d: f64) -> (f64, f64) {
    let c = 1.0 - 2.0 * d;
    let ub = (1.0 - c * c).max(0.0).sqrt();
    let inner = |u: f64, bending: bool| {
        let r = (1.0 - u * u).max(0.0).sqrt();
        let vm = (r - c).max(0.0);
        if vm == 0.0 {
            return 0.0;
        }
        integrate(0.0, vm, 16, |v| {
            let s = v / (2.0 * r);
            let f = if bending { f_bending(s) } else { f_tension(s) };
            v * f * f
        })
    };
    let outer = |bending: bool| {
        integrate(-0.5 * PI, 0.5 * PI, 32, |th| {
            let u = ub * th.sin();
            let jac = ub * th.cos();
            let weight = if bending { 1.0 - u * u } else { u * u };
            weight * inner(u, bending) * jac
        })
    };
    let k = 32.0 / PI;
    (k * outer(true), k * outer(false))
}

/// Stiffness-loss ratios `(dk_xi, dk_eta)` of an element of length `length` on a solid shaft
/// of diameter `od` with Poisson's ratio `nu`, cracked to depth `d = a/D` (module
/// documentation): `dk = x/(1 + x)`, `x = π(1 − ν²) c̄ R/(4L)`.
pub fn loss_ratios(d: f64, od: f64, length: f64, nu: f64) -> (f64, f64) {
    let (cx, ce) = dimensionless_compliance(d);
    let r = 0.5 * od;
    let smear = |c: f64| {
        let x = PI * (1.0 - nu * nu) * c * r / (4.0 * length);
        x / (1.0 + x)
    };
    (smear(cx), smear(ce))
}
