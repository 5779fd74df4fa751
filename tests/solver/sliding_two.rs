//! Issue 10: two laws sliding at once in the exact propagator — against a closed form, against
//! central differences of the propagator's own flow map, and on a rotor with two loose pedestals.
//!
//! DOFs 0 and 1 (m = 1) each have a stop at s = u_i = 1: below k = 1, c = 0.1 (force 1 on the
//! threshold), above k = 100 (force 100), so each sticks while its constraint force lies in
//! (1, 100). They are coupled by springs; loads `P_i(t) = P0_i + A_i cos t`.

use faer::{c64, Mat};
use rotorfault::fault::{Functional, Regime, SwitchingLaw};
use rotorfault::solve::{ExactPropagator, PiecewiseSystem, StepEvent, StepOptions};

fn stop(name: &str, dof: usize) -> SwitchingLaw {
    SwitchingLaw {
        name: name.into(),
        functional: Functional::dof(dof),
        thresholds: vec![1.0],
        regimes: vec![
            Regime {
                k: 1.0,
                c: 0.1,
                f0: 0.0,
            },
            Regime {
                k: 100.0,
                c: 4.0,
                f0: 0.0,
            },
        ],
    }
}

fn prop(sys: &PiecewiseSystem, dt: f64) -> ExactPropagator {
    ExactPropagator::new(
        sys,
        &StepOptions {
            dt: Some(dt),
            ..Default::default()
        },
    )
    .unwrap()
}

/// Two masses, nothing else: `K = k_c [[1, −1], [−1, 1]]`, both laws held leaves no free DOF.
fn two_masses(kc: f64) -> PiecewiseSystem {
    let k = [[kc, -kc], [-kc, kc]];
    PiecewiseSystem {
        m: Mat::identity(2, 2),
        d: Mat::zeros(2, 2),
        k: Mat::from_fn(2, 2, |i, j| k[i][j]),
        laws: vec![stop("stop 0", 0), stop("stop 1", 1)],
        omega: 1.0,
        f_harmonic: vec![c64::new(20.0, 0.0), c64::new(15.0, 0.0)],
        f_const: vec![10.0, 10.0],
    }
}

/// Both start at rest on their stops, pressed in. While both are held the spring is unstretched,
/// so `F_i = P_i(t)`: mass 0 leaves first, at `t₁ = arccos(−9/20)` (P₀ = 1), into its soft
/// regime; mass 1 stays held and its force `F₁ = P₁(t) + k_c (u₀(t) − 1)` now depends on mass
/// 0's motion, the closed-form solution of `ü₀ + 0.1 u̇₀ + (1 + k_c) u₀ = P₀(t) + k_c` from
/// `u₀(t₁) = 1, u̇₀(t₁) = 0`; mass 1 leaves at the first root `t₂` of `F₁ = 1` (bisection on
/// the closed form), earlier than the uncoupled `arccos(−0.6)`. Then both move.
#[test]
fn both_stick_then_release_one_after_the_other_at_the_closed_form_instants() {
    let kc = 10.0;
    let sys = two_masses(kc);
    let p = prop(&sys, 0.01);
    let t1 = (-0.45f64).acos();
    // Mass 0 after t₁ (closed form).
    let w2 = 1.0 + kc;
    let big_u = c64::new(20.0, 0.0) / c64::new(w2 - 1.0, 0.1);
    let us = (10.0 + kc) / w2;
    let up = |t: f64| (big_u * c64::new(t.cos(), t.sin())).re + us;
    let vp = |t: f64| (big_u * c64::new(-t.sin(), t.cos())).re;
    let a = 1.0 - up(t1);
    let wd = (w2 - 0.0025f64).sqrt();
    let b = (-vp(t1) + 0.05 * a) / wd;
    let u0 = |t: f64| {
        let s = t - t1;
        up(t) + (-0.05 * s).exp() * (a * (wd * s).cos() + b * (wd * s).sin())
    };
    let f1 = |t: f64| 10.0 + 15.0 * t.cos() + kc * (u0(t) - 1.0);
    // First root of F₁ − 1 after t₁: scan, then bisect.
    let mut lo = t1 + 1e-6;
    while f1(lo + 1e-4) > 1.0 {
        lo += 1e-4;
    }
    let mut hi = lo + 1e-4;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f1(mid) > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t2 = 0.5 * (lo + hi);
    let t2_uncoupled = (-0.6f64).acos();
    println!("closed form: t1 = {t1:.15}, t2 = {t2:.15} (uncoupled {t2_uncoupled:.6})");
    assert!(
        t2_uncoupled - t2 > 5e-3,
        "the coupling moves the second release"
    );

    let mut st = p.stepper(0.0, &[1.0, 1.0, 0.0, 0.0]).unwrap();
    assert_eq!(st.sliding_laws(), vec![0, 1], "both held from the start");
    let mut exits = Vec::new();
    let mut max_dev = 0.0f64;
    let mut max_u0_err = 0.0f64;
    while st.sample_index() < 300 {
        let ev = st.step().unwrap();
        match ev {
            StepEvent::Switch { t, law, from, to } if from != to => exits.push((t, law, to)),
            StepEvent::Sample { t, .. } => {
                let held = st.sliding_laws();
                for &l in &held {
                    let (u, v) = st.dof(l);
                    max_dev = max_dev.max((u - 1.0).abs()).max(v.abs());
                }
                if held == vec![1] {
                    max_u0_err = max_u0_err.max((st.dof(0).0 - u0(t)).abs());
                }
            }
            _ => {}
        }
    }
    println!(
        "exits {exits:?}, slid {} s, |u0 − closed form| {max_u0_err:.3e}",
        st.sliding_time()
    );
    assert_eq!(
        exits.len(),
        2,
        "one exit per mass, nothing after: {exits:?}"
    );
    let (te1, l1, to1) = exits[0];
    let (te2, l2, to2) = exits[1];
    assert_eq!(
        (l1, to1, l2, to2),
        (0, 0, 1, 0),
        "mass 0 first, both downward"
    );
    assert_eq!(max_dev, 0.0, "held exactly on the stops");
    // Measured |Δt₁| = 4.4e-16, |Δt₂| = 4.4e-16; |u₀ − closed form| 2.4e-15.
    assert!((te1 - t1).abs() < 3e-11, "{te1} vs {t1}");
    assert!((te2 - t2).abs() < 3e-11, "{te2} vs {t2}");
    assert!((st.sliding_time() - t2).abs() < 3e-11);
    assert!(max_u0_err < 1e-12);
    assert!(st.sliding_laws().is_empty() && st.dof(0).0 < 1.0 && st.dof(1).0 < 1.0);
}

/// Three DOFs: masses 0 and 1 on their stops, each tied by a spring k_c = 2 to a free
/// oscillator DOF 2 (m = 1, k = 4, c = 0.1), which has a kink law of its own on
/// `s₃ = u₂ − 0.5 u₀` (k 1 → 3 at −0.05, continuous force), switching while both stops hold;
/// its force acts on the held DOF 0 too, so each of its regimes has its own constraint-force map.
fn three_dofs() -> PiecewiseSystem {
    let kc = 2.0;
    let k = [[kc, 0.0, -kc], [0.0, kc, -kc], [-kc, -kc, 4.0 + 2.0 * kc]];
    let kink = SwitchingLaw {
        name: "kink".into(),
        functional: Functional {
            terms: vec![(2, 1.0), (0, -0.5)],
        },
        thresholds: vec![-0.05],
        regimes: vec![
            Regime {
                k: 1.0,
                c: 0.0,
                f0: 0.0,
            },
            Regime {
                k: 3.0,
                c: 0.0,
                f0: 0.1,
            },
        ],
    };
    PiecewiseSystem {
        m: Mat::identity(3, 3),
        d: Mat::from_fn(3, 3, |i, j| if i == 2 && j == 2 { 0.1 } else { 0.0 }),
        k: Mat::from_fn(3, 3, |i, j| k[i][j]),
        laws: vec![stop("stop 0", 0), stop("stop 1", 1), kink],
        omega: 1.0,
        f_harmonic: vec![c64::new(20.0, 0.0), c64::new(15.0, 0.0), c64::new(0.0, 0.0)],
        f_const: vec![10.0, 10.0, 0.0],
    }
}

fn flow(p: &ExactPropagator, x0: &[f64], steps: u64) -> Vec<f64> {
    let mut st = p.stepper(0.0, x0).unwrap();
    while st.sample_index() < steps {
        st.step().unwrap();
    }
    let mut x = vec![0.0; x0.len()];
    st.state(&mut x);
    x
}

/// Held on both stops from the start, DOF 2 moving (its kink law switching meanwhile, which
/// changes both constraint forces' maps), the stops let go one after the other at instants that
/// depend on the state. The monodromy columns of the free directions (δu₂, δv₂) equal central
/// differences of the flow map with the error falling as h²; the held directions' columns are
/// zero (the entry projection of both held DOFs).
#[test]
fn tangent_across_a_two_law_segment_matches_central_differences() {
    let sys = three_dofs();
    let p = prop(&sys, 0.01);
    let x0 = [1.0, 1.0, 0.4, 0.0, 0.0, 0.3];
    let steps = 300;
    // The events of the reference run.
    let mut st = p.stepper(0.0, &x0).unwrap();
    assert_eq!(st.sliding_laws(), vec![0, 1]);
    let mut events = Vec::new();
    while st.sample_index() < steps {
        if let StepEvent::Switch { t, law, from, to } = st.step().unwrap() {
            events.push((t, law, from, to, st.sliding_laws()));
        }
    }
    for e in &events {
        println!("{e:?}");
    }
    let kink_while_both = events
        .iter()
        .filter(|e| e.1 == 2 && e.4 == vec![0, 1])
        .count();
    let released: Vec<usize> = events
        .iter()
        .filter(|e| e.1 < 2 && e.2 != e.3)
        .map(|e| e.1)
        .collect();
    assert!(
        kink_while_both >= 1,
        "the free law switches while both hold"
    );
    assert_eq!(released.len(), 2, "each stop lets go once: {released:?}");
    assert!(events.iter().all(|e| e.1 == 2 || e.2 != e.3), "no re-entry");

    let m = p.monodromy(0.0, &x0, steps).unwrap();
    for j in [0, 1, 3, 4] {
        for i in 0..6 {
            assert_eq!(m.phi[(i, j)], 0.0, "held direction {j}");
        }
    }
    for j in [2, 5] {
        let mut errs = Vec::new();
        for h in [1e-2, 1e-3, 1e-4, 1e-5] {
            let (mut xp, mut xm) = (x0, x0);
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (flow(&p, &xp, steps), flow(&p, &xm, steps));
            let e = (0..6)
                .map(|i| ((fp[i] - fm[i]) / (2.0 * h) - m.phi[(i, j)]).abs())
                .fold(0.0, f64::max);
            println!("column {j}, h = {h:.0e}: |FD − Φ| = {e:.3e}");
            errs.push(e);
        }
        let scale = (0..6).map(|i| m.phi[(i, j)].abs()).fold(0.0, f64::max);
        println!("column {j}: max |Φ| = {scale:.3}");
        // Measured: column 2: 1.20e-3, 1.20e-5, 1.20e-7, 1.5e-9; column 5: 5.80e-6, 5.80e-8,
        // 5.9e-10, 6.3e-10 at h = 1e-2 … 1e-5 — ×100 per decade of h, the h² of central
        // differences (the flow's second derivative is large across the exits), down to the
        // round-off floor of column 5 at h = 1e-5.
        assert!(
            errs[1] < errs[0] / 30.0 && errs[2] < errs[1] / 30.0,
            "{errs:?}"
        );
        assert!(errs[3] < 5e-9 * scale.max(1.0), "{errs:?}");
    }
}

/// A rotor with two loose pedestals (`tests/cases/jeffcott_two_loose.toml`: simplified law,
/// δ1 = 10 µm, a dead stop `c_b = 1e6`, gravity off): the unbalance pushes both pedestals onto δ1, where each sticks for
/// part of a revolution, both at once for part of it. The exact propagator slides on both
/// (it used to stop with a sentence), and `run_point` — what `simulate` runs — reports the time
/// slid instead of failing, with a defined Lyapunov exponent.
#[test]
fn rotor_with_two_loose_pedestals_slides_on_both_at_once() {
    use rotorfault::run::{run_point, RunSpec};
    let rpm = 2800.0;
    let (m, sys, p, x0) = two_loose_rotor(rpm);
    assert_eq!(sys.laws.len(), 2);
    let mut st = p.stepper(0.0, &x0).unwrap();
    let revs = 40;
    let (mut both, mut one, mut samples) = (0usize, 0usize, 0usize);
    let mut max_dev = 0.0f64;
    while st.sample_index() < revs * 256 {
        if let StepEvent::Sample { .. } = st.step().unwrap() {
            samples += 1;
            let held = st.sliding_laws();
            match held.len() {
                2 => both += 1,
                1 => one += 1,
                _ => {}
            }
            for l in held {
                let dof = sys.laws[l].functional.terms[0].0;
                max_dev = max_dev.max((st.dof(dof).0 - 1e-5).abs());
            }
        }
    }
    println!(
        "{samples} samples: {both} held on both, {one} on one; slid {:.4} s of {:.4} s; \
         {} switches",
        st.sliding_time(),
        st.time(),
        st.switches()
    );
    assert!(both > 0, "both pedestals are held at once for some samples");
    assert!(max_dev < 1e-18, "held exactly on δ1: {max_dev:e}");

    let mut spec = RunSpec::new(rpm);
    spec.node = 3;
    spec.revs = 40;
    spec.transient = 20;
    spec.lyapunov_revs = 40;
    let r = run_point(&m, &spec).unwrap();
    println!(
        "run_point: {} ({} switches, slid {} s, λ {:?})",
        r.classification.verdict, r.switches, r.sliding_s, r.lyapunov
    );
    assert!(r.sliding_s > 0.0);
}

/// Masses 0 and 1 on dead stops (the stiff side's damping 30, as in `tests/sliding_tangent.rs`,
/// so that impacts accumulate), each tied by a spring k_c = 2 to a free oscillator DOF 2
/// (k = 4, c = 1), loads `30 + 40 cos t` and `30 + 35 cos t` on the stops only: two laws, one
/// free DOF. After a transient the orbit is period-1 and each period is held on both stops
/// for about 105 of its 256 samples (and on one alone for about 10), reached through a
/// chatter that ends in sliding.
fn two_stops_and_oscillator() -> PiecewiseSystem {
    let mut sys = three_dofs();
    sys.laws.truncate(2);
    for l in &mut sys.laws {
        l.regimes[1].c = 30.0;
    }
    sys.d[(2, 2)] = 1.0;
    sys.f_harmonic[0] = c64::new(40.0, 0.0);
    sys.f_harmonic[1] = c64::new(35.0, 0.0);
    sys.f_const = vec![30.0, 30.0, 0.0];
    sys
}

/// Eigenvalues of a real 2×2 matrix `[[a, b], [c, d]]`.
fn eig2(a: f64, b: f64, c: f64, d: f64) -> [c64; 2] {
    let (tr, det) = (a + d, a * d - b * c);
    let disc = c64::new(0.25 * tr * tr - det, 0.0).sqrt();
    [
        c64::new(0.5 * tr, 0.0) + disc,
        c64::new(0.5 * tr, 0.0) - disc,
    ]
}

/// Issue 10: Floquet multipliers of a periodic orbit that slides on both laws every period.
/// The monodromy from the tangent dynamics (impact saltations, the entry projection of both held
/// DOFs, exact segments, identity exits) against central differences of the propagator's own
/// period map; its multipliers against those of the difference quotient; and shooting, started
/// off the orbit, converging onto it with the same multipliers.
#[test]
fn floquet_multipliers_of_an_orbit_held_on_both_stops_each_period() {
    use rotorfault::analysis::shooting::{shoot, ShootingOptions};
    let sys = two_stops_and_oscillator();
    let period = 2.0 * std::f64::consts::PI;
    let steps = 256;
    let p = prop(&sys, period / steps as f64);
    let x_t = flow(&p, &[1.0, 1.0, 0.4, 0.0, 0.0, 0.3], 100 * steps);
    // One period from x_t: held on both for part of it, back on itself.
    let mut st = p.stepper(0.0, &x_t).unwrap();
    assert_eq!(
        st.sliding_laws(),
        vec![0, 1],
        "t₀ lies in the two-law phase"
    );
    let mut both = 0;
    while st.sample_index() < steps {
        if let StepEvent::Sample { .. } = st.step().unwrap() {
            both += usize::from(st.sliding_laws().len() == 2);
        }
    }
    let mut x_p = vec![0.0; 6];
    st.state(&mut x_p);
    let ret = (0..6).map(|i| (x_p[i] - x_t[i]).abs()).fold(0.0, f64::max);
    println!(
        "held on both {both}/{steps} samples, {} switches a period, return {ret:.3e}",
        st.switches()
    );
    assert!(both > 50, "both laws held each period: {both}");
    assert!(ret < 1e-9, "period-1 orbit: {ret:e}");

    let m = p.monodromy(0.0, &x_t, steps).unwrap();
    for j in [0, 1, 3, 4] {
        for i in 0..6 {
            assert_eq!(m.phi[(i, j)], 0.0, "held direction {j}");
        }
    }
    let mut fd = Mat::<f64>::zeros(6, 6);
    for j in [2, 5] {
        let mut errs = Vec::new();
        for h in [1e-2, 1e-3, 1e-4] {
            let (mut xp, mut xm) = (x_t.clone(), x_t.clone());
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (flow(&p, &xp, steps), flow(&p, &xm, steps));
            let mut e = 0.0f64;
            for i in 0..6 {
                fd[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
                e = e.max((fd[(i, j)] - m.phi[(i, j)]).abs());
            }
            println!("column {j}, h = {h:.0e}: |FD − Φ| = {e:.3e}");
            errs.push(e);
        }
        let scale = (0..6).map(|i| m.phi[(i, j)].abs()).fold(0.0, f64::max);
        println!("column {j}: max |Φ| = {scale:.3e}");
        // Measured (max |Φ| 4.1e-2, 4.5e-2): column 2: 2.1e-8, 1.2e-10, 2.1e-9 at h = 1e-2,
        // 1e-3, 1e-4, and 1.3e-8, 1.7e-7 at 1e-5, 1e-6 (∝ 1/h below 1e-3: a floor of ~2e-13 in
        // the period map itself, each perturbed run's chatter being cut into sliding at other
        // impacts); column 5: 7.4e-11, 3.1e-10, 1.0e-9. Kept: the quotient at h = 1e-3.
        assert!(errs[1] < 1e-9, "{errs:?}");
        for i in 0..6 {
            let (mut xp, mut xm) = (x_t.clone(), x_t.clone());
            xp[j] += 1e-3;
            xm[j] -= 1e-3;
            fd[(i, j)] = (flow(&p, &xp, steps)[i] - flow(&p, &xm, steps)[i]) / 2e-3;
        }
    }
    // The multipliers: four zeros (the held directions) and the two of the free block.
    let mu = eig2(m.phi[(2, 2)], m.phi[(2, 5)], m.phi[(5, 2)], m.phi[(5, 5)]);
    let mu_fd = eig2(fd[(2, 2)], fd[(2, 5)], fd[(5, 2)], fd[(5, 5)]);
    let mut all: Vec<f64> = rotorfault::linalg::eigenvalues(&m.phi)
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .collect();
    all.sort_by(f64::total_cmp);
    println!("μ = {mu:?}, from differences {mu_fd:?}; |μ| of Φ {all:?}");
    assert!(all[3] < 1e-12 * all[5], "four zero multipliers: {all:?}");
    let dmu = (mu[0] - mu_fd[0]).norm().max((mu[1] - mu_fd[1]).norm());
    // Measured: μ = 0.042032261 ± 0.014758822i both ways, |Δμ| = 1.3e-10.
    assert!(dmu < 5e-10, "{dmu:e}");

    // Shooting from a start off the orbit (the oscillator displaced) converges onto it.
    let mut x_s = x_t.clone();
    x_s[2] += 0.05;
    x_s[5] -= 0.05;
    let sh = shoot(
        &sys,
        &x_s,
        &ShootingOptions {
            steps_per_period: steps as usize,
            ..Default::default()
        },
    )
    .unwrap();
    let dx = (0..6)
        .map(|i| (sh.state[i] - x_t[i]).abs())
        .fold(0.0, f64::max);
    println!(
        "shooting: converged {} in {} iterations, |x − orbit| {dx:.3e}, μ {:?}",
        sh.converged,
        sh.iterations,
        &sh.multipliers[..2]
    );
    assert!(sh.converged, "{:?}", sh.failure);
    // Measured: 2 Newton iterations, |x − orbit| 4.5e-11 (the orbit's own return 4.4e-11).
    assert!(dx < 2e-10, "{dx:e}");
    let mut ms = sh.multipliers[..2].to_vec();
    ms.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    let mut mt = mu.to_vec();
    mt.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    let dsh = (ms[0] - mt[0]).norm().max((ms[1] - mt[1]).norm());
    // Measured: 1e-15.
    assert!(dsh < 1e-11, "{ms:?} vs {mt:?}");
    assert!(sh.multipliers[2].norm() < 1e-12 * mu[0].norm());
}

/// Issue 10, the stall of the two-loose-pedestal rotor: near t = 8.6921 s (revolution 406) the
/// right pedestal, just released from sliding, touches δ1 within round-off (`s − δ1 = 3.5e-17 m`
/// against `ε = 3.55e-17 m`, `ṡ = −2.5e-11 m/s`) and the motion returns into its band; the next
/// event search located `d = 0` from that start, found the start itself (`d(a) < 0` there) and
/// touched the same root again at the same instant, for ever (gdb: `switch` → `entry_at` →
/// `search`, no progress in time; 347 290 touches at one instant in 40 s). The root refinement
/// now locates the drop below `−ε` from such a start, the search's own crossing test. The run
/// passes that instant.
#[test]
fn two_loose_pedestals_run_past_the_grazing_touch_that_stalled_them() {
    let (_, _, p, x0) = two_loose_rotor(2800.0);
    let mut st = p.stepper(0.0, &x0).unwrap();
    let revs = 410;
    while st.sample_index() < revs * 256 {
        st.step().unwrap();
    }
    println!(
        "{revs} rev: t = {:.4} s, {} switches, slid {:.4} s, {} unresolved touches",
        st.time(),
        st.switches(),
        st.sliding_time(),
        st.unresolved_touches()
    );
    assert!(st.time() > 8.6921);
    // Measured before the stall: 2.33 s slid of 8.57 s (27 %).
    assert!(
        st.sliding_time() > 0.2 * st.time(),
        "slides every revolution"
    );
}

/// The same rotor past t = 10.3421 s (revolution 482), where the default `simulate` stopped:
/// both pedestals had just left their sliding set through `F_a`, a tangential departure in which
/// the closed-form `s − δ1` of the right pedestal read +2.4e-16 m while both fields pushed it
/// down, 6.8× the law's former round-off size `1e-13·scale = 3.55e-17 m`; the search counted
/// those round-off crossings as switches until the 64-switch limit. At `1e-12·scale` they are
/// round-off, and the run goes on sliding and leaving without a failure; whenever a pedestal is
/// held it sits on δ1 exactly.
#[test]
fn two_loose_pedestals_run_past_the_tangential_departure_that_stopped_them() {
    let (_, sys, p, x0) = two_loose_rotor(2800.0);
    let mut st = p.stepper(0.0, &x0).unwrap();
    let revs = 500;
    let mut max_dev = 0.0f64;
    while st.sample_index() < revs * 256 {
        if let StepEvent::Sample { .. } = st.step().unwrap() {
            for l in st.sliding_laws() {
                let dof = sys.laws[l].functional.terms[0].0;
                max_dev = max_dev.max((st.dof(dof).0 - 1e-5).abs());
            }
        }
    }
    println!(
        "measured: {revs} rev: t = {:.4} s, {} switches, slid {:.4} s, held deviation {max_dev:e}",
        st.time(),
        st.switches(),
        st.sliding_time()
    );
    assert!(st.time() > 10.7, "past the former stop at 10.3421 s");
    assert!(
        st.sliding_time() > 0.2 * st.time(),
        "slides every revolution"
    );
    assert!(max_dev < 1e-18, "held exactly on δ1: {max_dev:e}");
}

/// `tests/cases/jeffcott_two_loose.toml` at `rpm`: its model, its piecewise system, the exact
/// propagator at 256 samples a revolution and the static equilibrium to start from.
fn two_loose_rotor(
    rpm: f64,
) -> (
    rotorfault::model::Model,
    PiecewiseSystem,
    ExactPropagator,
    Vec<f64>,
) {
    use rotorfault::model::{load_case, Model};
    use rotorfault::solve::{initial_state, Initial};
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/cases/jeffcott_two_loose.toml"
    );
    let m = Model::from_case(&load_case(path.as_ref(), &[]).unwrap()).unwrap();
    let omega = rpm * std::f64::consts::PI / 30.0;
    let sys = m.system(omega);
    let period = 2.0 * std::f64::consts::PI / omega;
    let p = ExactPropagator::new(
        &sys,
        &StepOptions {
            dt: Some(period / 256.0),
            ..Default::default()
        },
    )
    .unwrap();
    let x0 = initial_state(&sys, &Initial::Equilibrium).unwrap();
    (m, sys, p, x0)
}
