//! The onset of oil whirl in the nonlinear time response against the linearised model
//! (cases/jeffcott_short.toml). The linear test of the whirl frequency ratio (≈ 1/2 at the
//! threshold of a rigid rotor) is `whirl_frequency_ratio_at_onset_is_one_half` in
//! tests/faults/bearing_short.rs; this one checks that the nonlinear film loses stability where the
//! linearisation says (`stability_threshold`), at the frequency and growth rate of its least
//! stable mode.
//!
//! Method: start at rest in the static equilibrium (the unbalance's sudden start excites every
//! mode), record the disc, and follow the forward whirl component `y + iz` at the least stable
//! mode's frequency in sliding windows of 8 whirl periods. Its logarithm falls or grows
//! linearly with the mode's `Re λ` while the motion is small (the film is then linear about the
//! equilibrium): the fitted slope against `Re λ` of `modal` is the test, below and above the
//! threshold.

use std::path::Path;

use rotorfault::linear::{modal, stability_threshold, Whirl};
use rotorfault::model::load::load_case;
use rotorfault::model::{LinearSupport, Model};
use rotorfault::run::{run_point, RunSpec};
use rotorfault::solve::{ImplicitOptions, Initial, Method};

const RPM: f64 = std::f64::consts::PI / 30.0;

fn model() -> Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_short.toml");
    Model::from_case(&load_case(&p, &[]).unwrap()).unwrap()
}

/// The least stable oscillating forward mode at `rpm`: (Re λ, Im λ) (1/s, rad/s).
fn least_stable(m: &Model, rpm: f64) -> (f64, f64) {
    let md = modal(m, rpm * RPM, LinearSupport::Contact).unwrap();
    md.modes
        .iter()
        .filter(|x| x.whirl == Whirl::Forward)
        .map(|x| (x.eigenvalue.re, x.eigenvalue.im.abs()))
        .fold(
            (f64::NEG_INFINITY, 0.0),
            |a, b| if b.0 > a.0 { b } else { a },
        )
}

/// Growth rate (1/s) and frequency (rad/s, refined) of the forward component at `wd`.
fn measured(m: &Model, rpm: f64, wd: f64) -> (f64, f64) {
    let mut s = RunSpec::new(rpm);
    s.revs = 56;
    s.transient = 0;
    s.samples_per_rev = 64;
    s.node = 3;
    s.method = Method::Implicit(ImplicitOptions::default());
    s.initial = Initial::Equilibrium;
    s.lyapunov = false;
    s.floquet = false;
    let r = run_point(m, &s).unwrap();
    let n = r.t.len();
    let dt = r.t[1] - r.t[0];
    // Hann windows of 8 whirl periods (about 15 revolutions): the 1X line, 0.45 orders away, is
    // 7 bins off and leaks below 3e-4 of itself into the whirl's bin; the mean (the sag) is
    // removed per window.
    // Window of 8 whirl periods, stepped by 2.
    let win = (8.0 * 2.0 * std::f64::consts::PI / wd / dt) as usize;
    let step = win / 4;
    let dft = |a: usize, w: f64| -> (f64, f64) {
        let (my, mz) = (
            r.y[a..a + win].iter().sum::<f64>() / win as f64,
            r.z[a..a + win].iter().sum::<f64>() / win as f64,
        );
        let (mut re, mut im) = (0.0, 0.0);
        for k in a..a + win {
            // (y + iz)·e^{-iwt}, Hann window.
            let h = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * (k - a) as f64 / win as f64).cos();
            let (c, sn) = ((w * r.t[k]).cos(), (w * r.t[k]).sin());
            let (y, z) = (r.y[k] - my, r.z[k] - mz);
            re += h * (y * c + z * sn);
            im += h * (z * c - y * sn);
        }
        (re, im)
    };
    // Skip the first 8 revolutions (the other, better damped modes' transients).
    let first = 8 * r.samples_per_rev;
    let (mut ts, mut ls, mut ph) = (vec![], vec![], vec![]);
    let mut a = first;
    while a + win <= n {
        let (re, im) = dft(a, wd);
        ts.push(r.t[a + win / 2]);
        ls.push((re * re + im * im).sqrt().ln());
        ph.push(im.atan2(re));
        a += step;
    }
    let fit = |ys: &[f64]| -> f64 {
        let k = ts.len() as f64;
        let (mt, my) = (ts.iter().sum::<f64>() / k, ys.iter().sum::<f64>() / k);
        let (mut num, mut den) = (0.0, 0.0);
        for (t, y) in ts.iter().zip(ys) {
            num += (t - mt) * (y - my);
            den += (t - mt) * (t - mt);
        }
        num / den
    };
    // The phase of the demodulated component drifts at the frequency error.
    let mut unwrapped = vec![ph[0]];
    for w in ph.windows(2) {
        let mut d = w[1] - w[0];
        while d > std::f64::consts::PI {
            d -= 2.0 * std::f64::consts::PI;
        }
        while d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        unwrapped.push(unwrapped.last().unwrap() + d);
    }
    (fit(&ls), wd + fit(&unwrapped))
}

#[test]
fn whirl_sets_in_at_the_linearised_threshold_with_its_growth_rate_and_frequency() {
    let m = model();
    let th = stability_threshold(&m, 500.0, 60000.0, LinearSupport::Contact)
        .unwrap()
        .expect("jeffcott_short has a threshold");
    eprintln!(
        "threshold {:.1} r/min, whirl ratio {:.4}",
        th.speed_rpm, th.whirl_ratio
    );
    for f in [0.95, 1.05] {
        let rpm = f * th.speed_rpm;
        let (sigma, wd) = least_stable(&m, rpm);
        let (s_nl, w_nl) = measured(&m, rpm, wd);
        let omega = rpm * RPM;
        eprintln!(
            "{f} N_th = {rpm:.0} r/min: Re λ linear {sigma:.4} /s, nonlinear {s_nl:.4} /s; \
             whirl ratio linear {:.4}, nonlinear {:.4}",
            wd / omega,
            w_nl / omega
        );
        // The sign of the growth flips at the threshold, in the nonlinear film too.
        assert_eq!(s_nl > 0.0, f > 1.0, "growth {s_nl} at {f} N_th");
        // Measured (2026-12-15): Re λ −9.623 /s against −9.654 /s at 0.95 N_th (0.3 %), +8.866
        // against +9.316 /s at 1.05 N_th (5.1 %: the growing orbit leaves the linear range at
        // the end of the fit); whirl ratios 0.5342/0.5340 and 0.4984/0.5010 (2.6e-3). 3×.
        assert!(
            (s_nl - sigma).abs() < 0.15 * sigma.abs(),
            "growth {s_nl} vs Re λ {sigma}"
        );
        assert!((w_nl / omega - wd / omega).abs() < 8e-3);
        // The whirl is about half the speed: 0.534 and 0.501 here, 0.516 at the threshold of
        // this flexible rotor (the rigid rotor's 0.5001 is tests/faults/bearing_short.rs).
        assert!((w_nl / omega - 0.5).abs() < 0.05);
    }
}
