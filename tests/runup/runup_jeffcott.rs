//! Passage through the critical speed of a Jeffcott rotor at constant angular acceleration:
//! the implicit integrator against an independent fixed-step RK4 integration of the same
//! equations (written here, sharing no code), the known trends with the acceleration and for a
//! coast-down, and the energy balance of the run.

use faer::Mat;
use rotorfault::solve::implicit::{ImplicitStepper, NonlinearSystem, UnbalanceLoad};
use rotorfault::solve::speed::{SpeedProfile, RPM};
use rotorfault::solve::{ImplicitOptions, StepEvent, StepOptions};

const M: f64 = 1.0;
const K: f64 = 1e4; // ω_n = 100 rad/s = 954.9 r/min
const C: f64 = 4.0; // ζ = 0.02
const MR: f64 = 1e-4;

fn jeffcott(profile: SpeedProfile) -> NonlinearSystem {
    let diag = |v: f64| Mat::from_fn(2, 2, |i, j| if i == j { v } else { 0.0 });
    NonlinearSystem {
        m: diag(M),
        c: diag(C),
        k: diag(K),
        gyro: None,
        speed: profile,
        unbalances: vec![UnbalanceLoad {
            dof_y: 0,
            dof_z: 1,
            mr: MR,
            phase: 0.0,
        }],
        harmonic: None,
        f_const: vec![0.0, 0.0],
        elements: vec![],
    }
}

/// Samples `(t, y, z, vy, vz)` every `dt` over `[0, t_end]` from the implicit integrator.
fn implicit_run(sys: &NonlinearSystem, dt: f64, t_end: f64, x0: [f64; 4]) -> Vec<[f64; 5]> {
    let io = ImplicitOptions {
        rtol: 1e-9,
        atol: 1e-13,
        h_max: None,
    };
    let step = StepOptions {
        dt: Some(dt),
        ..Default::default()
    };
    let mut st = ImplicitStepper::new(sys, &io, &step, 0.0, &x0).unwrap();
    let mut out = vec![[0.0, x0[0], x0[1], x0[2], x0[3]]];
    let n = (t_end / dt).round() as usize;
    while out.len() <= n {
        if let StepEvent::Sample { t, .. } = st.step().unwrap() {
            let (y, vy) = st.dof(0);
            let (z, vz) = st.dof(1);
            out.push([t, y, z, vy, vz]);
        }
    }
    out
}

/// Classical RK4 on x = (y, z, vy, vz), step `h`, sampled every `every` steps.
fn rk4_run(p: &SpeedProfile, h: f64, every: usize, t_end: f64, x0: [f64; 4]) -> Vec<[f64; 5]> {
    let f = |t: f64, x: &[f64; 4]| -> [f64; 4] {
        let (w, a, phi) = p.at(t);
        let (s, c) = phi.sin_cos();
        let fy = MR * (w * w * c + a * s);
        let fz = MR * (w * w * s - a * c);
        [
            x[2],
            x[3],
            (fy - C * x[2] - K * x[0]) / M,
            (fz - C * x[3] - K * x[1]) / M,
        ]
    };
    let mut x = x0;
    let mut out = vec![[0.0, x[0], x[1], x[2], x[3]]];
    let n = (t_end / h).round() as usize;
    for k in 0..n {
        let t = k as f64 * h;
        let add = |x: &[f64; 4], d: &[f64; 4], s: f64| -> [f64; 4] {
            [
                x[0] + s * d[0],
                x[1] + s * d[1],
                x[2] + s * d[2],
                x[3] + s * d[3],
            ]
        };
        let k1 = f(t, &x);
        let k2 = f(t + 0.5 * h, &add(&x, &k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, &add(&x, &k2, 0.5 * h));
        let k4 = f(t + h, &add(&x, &k3, h));
        for i in 0..4 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        if (k + 1) % every == 0 {
            out.push([(k + 1) as f64 * h, x[0], x[1], x[2], x[3]]);
        }
    }
    out
}

/// Peak of the whirl radius and the speed (r/min) at which it occurs.
fn peak(p: &SpeedProfile, run: &[[f64; 5]]) -> (f64, f64) {
    let (k, r) = run
        .iter()
        .map(|s| s[1].hypot(s[2]))
        .enumerate()
        .fold((0, 0.0), |b, (k, r)| if r > b.1 { (k, r) } else { b });
    (r, p.omega(run[k][0]) / RPM)
}

fn ramp(from: f64, to: f64, rate: f64) -> (SpeedProfile, f64) {
    let d = (to - from).abs() / rate;
    (SpeedProfile::ramp(0.0, from * RPM, d, to * RPM).unwrap(), d)
}

#[test]
fn passage_through_resonance_matches_an_independent_integration_and_the_trends() {
    let dt = 2e-4;
    let mut results = Vec::new();
    for &(from, to, rate) in &[
        (600.0, 1400.0, 200.0),
        (600.0, 1400.0, 800.0),
        (1400.0, 600.0, 200.0),
    ] {
        let (p, d) = ramp(from, to, rate);
        let sys = jeffcott(p.clone());
        let imp = implicit_run(&sys, dt, d, [0.0; 4]);
        let rk = rk4_run(&p, dt / 20.0, 20, d, [0.0; 4]);
        let (ai, si) = peak(&p, &imp);
        let (ar, sr) = peak(&p, &rk);
        eprintln!(
            "measured: runup_jeffcott {from}→{to} at {rate} r/min/s: implicit peak {ai:.6e} m at {si:.3} r/min, \
             RK4 {ar:.6e} m at {sr:.3} r/min"
        );
        // Measured: peaks agree to the 7 printed digits (amplitude and speed).
        assert!((ai / ar - 1.0).abs() < 1e-5, "{ai} vs {ar}");
        assert!((si - sr).abs() < 0.5, "{si} vs {sr}");
        results.push((ai, si));
    }
    let wn = (K / M).sqrt() / RPM;
    let (slow, fast, down) = (results[0], results[1], results[2]);
    // Faster acceleration: lower and later peak; both above the critical speed on a run-up.
    assert!(
        fast.0 < slow.0 && fast.1 > slow.1 && slow.1 > wn,
        "{results:?}, ω_n {wn}"
    );
    // Coast-down: the peak comes after passing ω_n downward, i.e. below it.
    assert!(down.1 < wn, "{down:?} vs ω_n {wn}");
}

/// Over a run-up, the work of the unbalance forces equals the energy dissipated in the damper
/// plus the change of kinetic and strain energy (Simpson quadrature of the power on the dense
/// samples).
#[test]
fn energy_balance_over_a_runup() {
    let (p, d) = ramp(600.0, 1400.0, 400.0);
    let sys = jeffcott(p.clone());
    let dt = 1e-4;
    let run = implicit_run(&sys, dt, d, [1e-5, 0.0, 0.0, 0.0]);
    let n = run.len() - 1;
    assert!(n % 2 == 0);
    let power = |s: &[f64; 5]| {
        let mut f = [0.0; 2];
        sys.load(s[0], &mut f);
        let input = f[0] * s[3] + f[1] * s[4];
        let diss = C * (s[3] * s[3] + s[4] * s[4]);
        (input, diss)
    };
    let (mut w_in, mut w_d) = (0.0, 0.0);
    for k in 0..=n {
        let wgt = if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (a, b) = power(&run[k]);
        w_in += wgt * a * dt / 3.0;
        w_d += wgt * b * dt / 3.0;
    }
    let energy = |s: &[f64; 5]| {
        0.5 * M * (s[3] * s[3] + s[4] * s[4]) + 0.5 * K * (s[1] * s[1] + s[2] * s[2])
    };
    let de = energy(&run[n]) - energy(&run[0]);
    let residual = w_in - w_d - de;
    eprintln!("measured: runup_jeffcott energy: input {w_in:.6e} J, dissipated {w_d:.6e} J, ΔE {de:.6e} J, residual {residual:.3e} J");
    // Measured residual −3.6e-9 J of 3.9e-2 J input (9e-8 relative).
    assert!(residual.abs() < 3e-7 * w_in.abs().max(w_d), "{residual}");
}
