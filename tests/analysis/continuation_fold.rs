//! Pseudo-arclength continuation through the two cyclic folds of a hardening piecewise-linear
//! resonance, checked against brute-force time runs.
//!
//! # The case
//! A single-DOF oscillator with a one-sided spring beyond a clearance (nondimensional):
//!
//! ```text
//! ü + 2ζu̇ + u + β(u − δ)·H(u − δ) = F cos Ωt,    β = 2, ζ = 0.02, δ = 1, F = 0.2,
//! ```
//!
//! i.e. the catalogue oscillator with regimes `k = 1` below `u = δ` and `k = 1 + β`,
//! `f0 = −βδ` above (the force is continuous at the threshold, the damping does not change).
//! The linear resonance amplitude `F/2ζ = 5` is far beyond the clearance, so the resonance curve
//! bends to the right towards the bilinear frequency `2√3/(1 + √3) ≈ 1.27`: over Ω ∈ [0.9, 1.4]
//! the P1 branch (orbits touching the stop, from Ω = 0.9 on) rises, folds back at an upper
//! fold Ω_u ≈ 1.2040 (a multiplier leaves through +1), returns on an unstable middle part (one
//! real multiplier above 1), folds again at a lower fold Ω_l ≈ 1.0928, where the orbit barely
//! touches the stop, and runs out on orbits that do not touch it (linear). Between Ω_l and Ω_u
//! two stable orbits coexist: a frequency sweep up jumps down just past Ω_u, a sweep down jumps
//! up just below Ω_l.
//!
//! # What is independent of what
//! The continuation's folds are checked against the closed-form orbit family
//! (`common::pwl_closed_form`, which shares no code with the library) to 1.5e-9. The
//! continuation (shooting + bordered Newton + tangents by finite differences in Ω) is also
//! checked against plain time integration by the exact propagator (itself validated against RK4
//! in `solver_exact.rs`): quasi-static sweeps up and down, the fate of runs started just either
//! side of each fold, and the middle orbit as the separatrix between the two stable ones.

use crate::common;

use common::catalogue::oscillator;
use rotorfault::analysis::continuation::{
    continue_branch, Branch, ContinuationMethod, ContinuationOptions, StopReason,
};
use rotorfault::analysis::floquet::Bifurcation;
use rotorfault::analysis::shooting::{shoot, ShootingOptions};
use rotorfault::fault::Regime;
use rotorfault::solve::*;
use std::f64::consts::PI;

const BETA: f64 = 2.0;
const ZETA: f64 = 0.02;
const GAP: f64 = 1.0;
const FORCE: f64 = 0.2;
const W0: f64 = 0.9;
const W1: f64 = 1.4;

fn hardening(omega: f64) -> PiecewiseSystem {
    oscillator(
        1.0,
        vec![GAP],
        vec![
            Regime {
                k: 1.0,
                c: 2.0 * ZETA,
                f0: 0.0,
            },
            Regime {
                k: 1.0 + BETA,
                c: 2.0 * ZETA,
                f0: -BETA * GAP,
            },
        ],
        omega,
        FORCE,
        0.0,
    )
}

/// `periods` forcing periods from `x` at t = 0, the last one recorded: the final state, the
/// recorded amplitude `max_k ‖x_k − x̄‖_Ω` over 64 samples (the definition of
/// `Shooting::amplitude`, `A` for `u = A cos Ωt`) and the switches in the recorded period.
fn run(omega: f64, x: &[f64], periods: usize) -> (Vec<f64>, f64, usize) {
    let t = 2.0 * PI / omega;
    let tr = simulate(
        &hardening(omega),
        Method::Exact,
        &Initial::Given {
            u: vec![x[0]],
            v: vec![x[1]],
        },
        &RunOptions {
            step: StepOptions {
                dt: Some(t / 64.0),
                ..Default::default()
            },
            n_samples: 64,
            discard_samples: 64 * (periods - 1),
            record: vec![0],
            ..Default::default()
        },
    )
    .unwrap();
    let (u, v) = (&tr.disp[0], &tr.vel[0]);
    let k = u.len() as f64;
    let (um, vm) = (u.iter().sum::<f64>() / k, v.iter().sum::<f64>() / k);
    let amp = u
        .iter()
        .zip(v)
        .map(|(a, b)| (a - um).hypot((b - vm) / omega))
        .fold(0.0, f64::max);
    (tr.final_state, amp, tr.switches_recorded)
}

/// A quasi-static sweep: `periods` at each frequency from the previous end state (the forcing
/// phase is continuous: every run lasts whole periods). Returns (Ω, amplitude, switches, state).
fn sweep(
    omegas: impl Iterator<Item = f64>,
    x0: &[f64],
    periods: usize,
) -> Vec<(f64, f64, usize, Vec<f64>)> {
    let mut x = x0.to_vec();
    let mut out = Vec::new();
    for w in omegas {
        let (xe, a, sw) = run(w, &x, periods);
        x = xe.clone();
        out.push((w, a, sw, xe));
    }
    out
}

fn branch() -> Branch {
    let (x0, _, _) = run(W0, &[0.0, 0.0], 500);
    let opts = ContinuationOptions {
        locate_tol: 1e-8,
        ..ContinuationOptions::new(W0, W1)
    };
    let t = std::time::Instant::now();
    let br = continue_branch(hardening, &x0, &opts).unwrap();
    println!(
        "{} points in {:.3} s, stop {:?}",
        br.points.len(),
        t.elapsed().as_secs_f64(),
        br.stop
    );
    let touch = br.points.iter().find(|p| p.switches > 0).unwrap();
    println!("the orbit touches the stop from Ω = {:.4} on", touch.p);
    for b in &br.bifurcations {
        println!(
            "{:?} (turning point {}) at Ω = {:.9}, s = {:.9} (s bracket width {:.1e}, located {}), \
             μ = {:.8}{:+.1e}i, stable {} → {}",
            b.kind,
            b.turning_point,
            b.p,
            b.s,
            b.s_bracket.1 - b.s_bracket.0,
            b.located,
            b.multiplier.re,
            b.multiplier.im,
            b.stable_before,
            b.stable_after
        );
    }
    br
}

/// (Ω_u, Ω_l): the two folds, after checking the shape of the branch.
fn folds(br: &Branch) -> (f64, f64) {
    assert_eq!(br.stop, StopReason::End);
    let last = br.points.last().unwrap();
    assert_eq!(last.p, W1, "the last point is shot at p_end exactly");
    assert!(br.points.iter().all(|p| p.residual <= 1e-10));
    assert!(br.points.windows(2).all(|w| w[1].s > w[0].s));
    // p turns back twice: dp/ds changes sign twice along the branch.
    let turns: Vec<usize> = (1..br.points.len())
        .filter(|&i| br.points[i - 1].dp_ds * br.points[i].dp_ds < 0.0)
        .collect();
    assert_eq!(turns.len(), 2, "dp/ds changes sign at {turns:?}");
    // Exactly the two folds are reported (their own +1 crossings are not reported again).
    assert_eq!(br.bifurcations.len(), 2);
    let (up, low) = (&br.bifurcations[0], &br.bifurcations[1]);
    for b in [up, low] {
        assert!(b.turning_point && b.located);
        assert_eq!(b.kind, Bifurcation::CyclicFold);
        assert!(b.s_bracket.1 - b.s_bracket.0 <= 1e-8);
        assert!(
            (b.multiplier.re - 1.0).abs() < 1e-4 && b.multiplier.im == 0.0,
            "μ = {}",
            b.multiplier
        );
    }
    assert!(up.stable_before && !up.stable_after);
    assert!(!low.stable_before && low.stable_after);
    let (wu, wl) = (up.p, low.p);
    assert!(wl < wu);
    // The three parts: stable and rising in Ω up to the upper fold, unstable with one real
    // multiplier > 1 and Ω falling between the folds, stable and rising after the lower fold.
    let mut middle = 0;
    for p in &br.points {
        if p.s < up.s_bracket.0 {
            assert!(p.stable && p.dp_ds > 0.0 && p.p < wu, "Ω = {}", p.p);
        } else if p.s > up.s_bracket.1 && p.s < low.s_bracket.0 {
            middle += 1;
            assert!(
                !p.stable && p.n_unstable == 1 && p.dp_ds < 0.0,
                "Ω = {}",
                p.p
            );
            let m = p.multipliers[0];
            assert!(m.re > 1.0 && m.im == 0.0, "Ω = {}: μ = {m}", p.p);
            assert!(p.p > wl && p.p < wu);
        } else if p.s > low.s_bracket.1 {
            assert!(p.stable && p.dp_ds > 0.0 && p.p > wl, "Ω = {}", p.p);
        }
    }
    assert!(middle >= 10, "only {middle} points on the middle part");
    let seg = br.segments();
    assert_eq!(seg.len(), 3);
    assert!(seg[0].stable && !seg[1].stable && seg[2].stable);
    assert_eq!((seg[0].s_to, seg[1].s_to), (up.s, low.s));
    assert_eq!((seg[0].p_to, seg[1].p_to), (wu, wl));
    // The pieces for drawing meet at the folds.
    let pieces = br.pieces();
    assert_eq!(pieces.len(), 3);
    assert_eq!(
        pieces.iter().map(|p| p.points.len()).sum::<usize>(),
        br.points.len() + 4
    );
    (wu, wl)
}

#[test]
fn arclength_passes_both_folds_of_a_hardening_resonance() {
    let br = branch();
    let (wu, wl) = folds(&br);
    // The closed form's folds are 1.203973280645 and 1.092826860930
    // (`folds_are_the_extrema_of_the_closed_form_orbit_family` checks them to 1.5e-9).
    assert!((wu - 1.2040).abs() < 1e-3 && (wl - 1.0928).abs() < 1e-3);
    // The natural-parameter method stops just before the upper fold instead.
    let (x0, _, _) = run(W0, &[0.0, 0.0], 500);
    let nat = continue_branch(
        hardening,
        &x0,
        &ContinuationOptions {
            method: ContinuationMethod::Natural,
            ..ContinuationOptions::new(W0, W1)
        },
    )
    .unwrap();
    println!("natural: {} points, stop {:?}", nat.points.len(), nat.stop);
    match nat.stop {
        StopReason::Failed {
            p_last, near_fold, ..
        } => {
            assert!(near_fold);
            assert!(p_last < wu && p_last > wu - 1e-3, "p_last = {p_last}");
        }
        s => panic!("expected a stop at the fold, got {s:?}"),
    }
}

#[test]
fn folds_bracket_the_jumps_of_time_runs() {
    let br = branch();
    let (wu, wl) = folds(&br);
    let contact = |sw: usize| sw > 0;
    // Coarse quasi-static sweeps, 400 periods per frequency, Ω step 0.005: the jumps.
    let n = 100;
    let grid = |k: usize| W0 + (W1 - W0) * k as f64 / n as f64;
    let up = sweep((0..=n).map(grid), &run(W0, &[0.0, 0.0], 500).0, 400);
    let down = sweep((0..=n).rev().map(grid), &run(W1, &[0.0, 0.0], 500).0, 400);
    let jump = |s: &[(f64, f64, usize, Vec<f64>)]| -> (f64, f64) {
        let k = (1..s.len())
            .find(|&k| (s[k].1 / s[k - 1].1).ln().abs() > 0.5)
            .expect("a jump");
        println!(
            "jump between Ω = {:.4} (amplitude {:.3}) and {:.4} ({:.3})",
            s[k - 1].0,
            s[k - 1].1,
            s[k].0,
            s[k].1
        );
        (s[k - 1].0, s[k].0)
    };
    let (a, b) = jump(&up);
    assert!(a < wu && wu < b, "up-sweep jump ({a}, {b}) vs Ω_u = {wu}");
    let (a, b) = jump(&down);
    assert!(b < wl && wl < a, "down-sweep jump ({a}, {b}) vs Ω_l = {wl}");
    // Just either side of each fold, from the quasi-static state 0.005 before it: the orbit
    // is still there 10⁻³ before the fold and gone 10⁻³ past it (3000 periods).
    let before_up = up.iter().rev().find(|r| r.0 < wu - 2e-3).unwrap();
    assert!(contact(before_up.2));
    let (_, a_in, sw_in) = run(wu - 1e-3, &before_up.3, 3000);
    let (_, a_out, sw_out) = run(wu + 1e-3, &before_up.3, 3000);
    println!(
        "upper fold: Ω_u − 1e-3: amplitude {a_in:.3} ({sw_in} switches/period); \
         Ω_u + 1e-3: {a_out:.3} ({sw_out})"
    );
    assert!(contact(sw_in) && a_in > 2.0 * GAP);
    assert!(!contact(sw_out) && a_out < GAP);
    let before_low = down.iter().rev().find(|r| r.0 > wl + 2e-3).unwrap();
    assert!(!contact(before_low.2));
    let (_, a_in, sw_in) = run(wl + 1e-3, &before_low.3, 3000);
    let (_, a_out, sw_out) = run(wl - 1e-3, &before_low.3, 3000);
    println!(
        "lower fold: Ω_l + 1e-3: amplitude {a_in:.3} ({sw_in} switches/period); \
         Ω_l − 1e-3: {a_out:.3} ({sw_out})"
    );
    assert!(!contact(sw_in) && a_in < GAP);
    assert!(contact(sw_out) && a_out > 1.5 * GAP);
}

#[test]
fn the_middle_orbit_is_the_saddle_between_the_two_stable_ones() {
    let br = branch();
    let (wu, wl) = folds(&br);
    // The middle-part point nearest the centre of the hysteresis band.
    let mid = br
        .points
        .iter()
        .filter(|p| !p.stable)
        .min_by(|a, b| {
            let c = 0.5 * (wu + wl);
            (a.p - c).abs().total_cmp(&(b.p - c).abs())
        })
        .unwrap();
    let omega = mid.p;
    let mu = mid.multipliers[0].re;
    // Its unstable direction from the monodromy matrix (2 × 2).
    let s = shoot(&hardening(omega), &mid.state, &ShootingOptions::default()).unwrap();
    assert!(s.converged && s.iterations == 0);
    let phi = &s.monodromy;
    let v = [phi[(0, 1)], mu - phi[(0, 0)]];
    let nv = v[0].hypot(v[1] / omega);
    let v = [v[0] / nv, v[1] / nv];
    // Independent: a time run from the orbit displaced by ε along v grows by μ per period.
    let eps = 1e-7;
    let start = |sgn: f64| {
        [
            mid.state[0] + sgn * eps * v[0],
            mid.state[1] + sgn * eps * v[1],
        ]
    };
    let (x5, _, _) = run(omega, &start(1.0), 5);
    let d5 = (x5[0] - mid.state[0]).hypot((x5[1] - mid.state[1]) / omega);
    let growth = (d5 / eps).powf(0.2);
    println!("Ω = {omega:.5}: μ = {mu:.9}, time-run growth per period {growth:.9}");
    assert!((growth / mu - 1.0).abs() < 1e-6);
    // The two sides of the saddle end on the two stable orbits: one touching, one not.
    let (_, a_plus, sw_plus) = run(omega, &start(1.0), 3000);
    let (_, a_minus, sw_minus) = run(omega, &start(-1.0), 3000);
    println!(
        "from the saddle ± ε v: amplitudes {a_plus:.4} ({sw_plus} switches) and \
         {a_minus:.4} ({sw_minus}); saddle amplitude {:.4}",
        mid.amplitude
    );
    assert_ne!(sw_plus > 0, sw_minus > 0);
    let (hi, lo) = if sw_plus > 0 {
        (a_plus, a_minus)
    } else {
        (a_minus, a_plus)
    };
    assert!(hi > mid.amplitude && lo < mid.amplitude && lo < GAP);
    // And those two stable orbits are the branch's stable parts at this Ω: the amplitudes of
    // the neighbouring branch points on the stable parts bracket them.
    for (target, upper) in [(hi, true), (lo, false)] {
        let part: Vec<_> = br
            .points
            .iter()
            .filter(|p| p.stable && (p.switches > 0) == upper)
            .collect();
        let w = part
            .windows(2)
            .find(|w| (w[0].p - omega) * (w[1].p - omega) <= 0.0);
        let w = w.expect("the stable part spans Ω");
        let t = (omega - w[0].p) / (w[1].p - w[0].p);
        let interp = w[0].amplitude + t * (w[1].amplitude - w[0].amplitude);
        println!("stable {upper}: time run {target:.5}, branch (interpolated) {interp:.5}");
        assert!((interp / target - 1.0).abs() < 2e-3);
    }
}

/// An oracle for the two folds that shares no code with the library (`common::pwl_closed_form`):
/// the P1 orbits that go above the stop once a period, in closed form. An orbit that enters the
/// stiff side at `t₁` with speed `v₁`, stays there for `τ` and leaves with speed `v₂` satisfies
/// four closing equations in `y = (Ω, t₁, v₁, v₂, τ)`: a curve, followed here by its own
/// pseudo-arclength steps from grazing (`τ → 0`). Along it Ω falls to a minimum, the lower fold,
/// rises to a maximum, the upper fold, and falls again: the folds are the extrema of Ω.
mod closed_form {
    use super::{BETA, FORCE, GAP, ZETA};
    use crate::common::pwl_closed_form::{flow, golden, newton, solve, Regime};
    use std::f64::consts::PI;

    const SOFT: Regime = Regime {
        k: 1.0,
        c: 2.0 * ZETA,
        c0: 0.0,
    };
    /// Above the stop `(1 + β)u − βδ` restores: `c₀ = βδ` on the right-hand side.
    const STIFF: Regime = Regime {
        k: 1.0 + BETA,
        c: 2.0 * ZETA,
        c0: BETA * GAP,
    };

    fn closing([omega, t1, v1, v2, tau]: [f64; 5]) -> [f64; 4] {
        let period = 2.0 * PI / omega;
        let [ub, vb] = flow(STIFF, FORCE, omega, t1, GAP, v1, tau);
        let [ua, va] = flow(SOFT, FORCE, omega, t1 + tau, GAP, v2, period - tau);
        [ub - GAP, vb - v2, ua - GAP, va - v1]
    }

    /// The orbit on the curve where `t·(y − y_p) = 0`.
    fn correct(y_p: [f64; 5], t: [f64; 5]) -> [f64; 5] {
        let f = |y: [f64; 5]| {
            let c = closing(y);
            let d: f64 = (0..5).map(|i| t[i] * (y[i] - y_p[i])).sum();
            [c[0], c[1], c[2], c[3], d]
        };
        newton(f, y_p, 1e-13).unwrap()
    }

    /// The unit tangent at `y`, oriented along `t_prev`.
    fn tangent(y: [f64; 5], t_prev: [f64; 5]) -> [f64; 5] {
        let c = closing(y);
        let mut a = [[0.0; 5]; 5];
        for j in 0..5 {
            let h = 1e-7 * y[j].abs().max(1.0);
            let mut yp = y;
            yp[j] += h;
            let cp = closing(yp);
            for i in 0..4 {
                a[i][j] = (cp[i] - c[i]) / h;
            }
        }
        a[4] = t_prev;
        let t = solve(a, [0.0, 0.0, 0.0, 0.0, 1.0]);
        let n = t.iter().map(|x| x * x).sum::<f64>().sqrt();
        t.map(|x| x / n)
    }

    /// Whether the orbit is what it claims: above the stop for `τ`, below it the rest.
    pub fn admissible([omega, t1, v1, v2, tau]: [f64; 5]) -> bool {
        let period = 2.0 * PI / omega;
        let n = 400;
        v1 > 0.0
            && v2 < 0.0
            && (1..n).all(|i| {
                let f = i as f64 / n as f64;
                flow(STIFF, FORCE, omega, t1, GAP, v1, f * tau)[0] > GAP
                    && flow(SOFT, FORCE, omega, t1 + tau, GAP, v2, f * (period - tau))[0] < GAP
            })
    }

    /// The extrema of Ω along the curve from grazing until Ω < `omega_min`: the folds, in
    /// order, each refined by golden section along the chord of the step that contains it.
    pub fn folds(ds: f64, omega_min: f64) -> Vec<[f64; 5]> {
        // Grazing: the soft side's harmonic response of amplitude δ, above resonance.
        let d = |w: f64| (1.0 - w * w).powi(2) + (2.0 * ZETA * w).powi(2);
        let (mut lo, mut hi) = (1.0, 1.5);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if FORCE / d(mid).sqrt() > GAP {
                lo = mid
            } else {
                hi = mid
            }
        }
        let wg = 0.5 * (lo + hi);
        let (x, y) = (
            FORCE * (1.0 - wg * wg) / d(wg),
            FORCE * 2.0 * ZETA * wg / d(wg),
        );
        let tau0 = 0.01;
        let v = GAP * wg * (0.5 * wg * tau0).sin();
        // The first orbit at fixed τ, then the curve in the direction of growing τ.
        let mut yk = correct(
            [wg, y.atan2(x) / wg - 0.5 * tau0, v, -v, tau0],
            [0.0, 0.0, 0.0, 0.0, 1.0],
        );
        let mut tk = tangent(yk, [0.0, 0.0, 0.0, 0.0, 1.0]);
        let mut out = Vec::new();
        while yk[0] >= omega_min {
            let y_p: [f64; 5] = std::array::from_fn(|i| yk[i] + ds * tk[i]);
            let y = correct(y_p, tk);
            let t = tangent(y, tk);
            if t[0] * tk[0] < 0.0 {
                let (y0, t0) = (yk, tk);
                let on = |sigma: f64| correct(std::array::from_fn(|i| y0[i] + sigma * t0[i]), t0);
                let sigma = golden(|sg| on(sg)[0], 0.0, 1.5 * ds, t0[0] > 0.0);
                out.push(on(sigma));
            }
            (yk, tk) = (y, t);
        }
        out
    }
}

#[test]
fn folds_are_the_extrema_of_the_closed_form_orbit_family() {
    let f = closed_form::folds(0.01, W0);
    assert_eq!(
        f.len(),
        2,
        "the closed-form curve turns in Ω {} times",
        f.len()
    );
    assert!(f.iter().all(|y| closed_form::admissible(*y)));
    let (cl, cu) = (f[0][0], f[1][0]);
    let (wu, wl) = folds(&branch());
    println!(
        "closed form: lower fold Ω = {cl:.12} (τ = {:.6}), upper fold Ω = {cu:.12} (τ = {:.6}); \
         measured: continuation − closed form = {:.2e} (lower), {:.2e} (upper)",
        f[0][4],
        f[1][4],
        wl - cl,
        wu - cu
    );
    // Measured 4.45e-10 (lower) and −1.23e-11 (upper), 2026-12-23; 3x the larger.
    assert!((wl - cl).abs() < 1.5e-9 && (wu - cu).abs() < 1.5e-9);
}
