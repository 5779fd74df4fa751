//! Order tracking of fractional orders (src/analysis/order_tracking.rs): 1/2X and 1/3X are
//! taken over the revolutions in which they close, so a static offset and 1X do not leak into
//! them.

use crate::common;

use rotorfault::analysis::order_tracking::{track_order, window_revs};
use rotorfault::solve::speed::SpeedProfile;

/// A half order beside a static offset 10⁴ times its size and a 1X twenty times it, on a
/// ramp: over one revolution the offset alone would read `(4/π)·x̄` at 1/2X (the whole
/// anomaly of the oil-whirl atlas run-up, session 6); over the two-revolution window
/// 1/2X comes out exact and so does 1/3X (three revolutions), with no leak from either.
#[test]
fn tracks_fractional_orders_beside_an_offset_and_1x() {
    let p = SpeedProfile::ramp(0.0, 50.0, 4.0, 150.0).unwrap();
    let dt = 1e-4;
    let n = 40_001;
    let (h, psi, a, dc) = (1e-8, 0.4, 2e-7, 1e-4);
    let sig = |t: f64, o: f64| {
        let (w, _, phi) = p.at(t);
        let x = h * (o * phi + psi).cos() + a * phi.cos() + dc;
        let xd = -h * o * w * (o * phi + psi).sin() - a * w * phi.sin();
        (x, xd)
    };
    for (o, q) in [(0.5, 2), (1.0 / 3.0, 3)] {
        assert_eq!(window_revs(o), q);
        let (x, xd): (Vec<f64>, Vec<f64>) = (0..n).map(|k| sig(k as f64 * dt, o)).unzip();
        let tr = track_order(&p, 0.0, dt, &x, &xd, o, 32).unwrap();
        assert!(tr.amplitude.len() > 50, "{}", tr.amplitude.len());
        let mut worst = 0.0f64;
        for (amp, ph) in tr.amplitude.iter().zip(&tr.phase_deg) {
            worst = worst.max((amp / h - 1.0).abs());
            assert!((ph - psi.to_degrees()).abs() < 0.1, "order {o}: phase {ph}");
        }
        // Measured 2.0e-10 at 1/2X, 1.3e-10 at 1/3X (interpolation and round-off on an
        // offset 10⁴ times the line); bound 6e-10.
        eprintln!("order {o}: worst relative amplitude error {worst:.2e}");
        assert!(worst < 6e-10, "order {o}: {worst:e}");
    }
    // The one-revolution window would have read the offset: (4/π)·x̄ ≫ h.
    assert_eq!(window_revs(1.0), 1);
    assert_eq!(window_revs(2.0), 1);
    assert_eq!(window_revs(std::f64::consts::SQRT_2), 1);
}

/// End to end, the case of the anomaly: a linear rig sagging under gravity (the seed rig,
/// looseness law in its linear limit), run up from 0.36 to 0.71 N₁. It has no sub-synchronous
/// motion, only the 1X and the start transient, and its static sag (hundreds of µm) is many
/// times its 1X. Before the fix the tracked 1/2X read `(4/π)` times the sag at every speed;
/// now it must be a small fraction of the 1X once the transient has died.
#[test]
fn a_sagging_linear_rig_shows_no_half_order_in_a_runup() {
    let mut case = common::seed_case();
    let s = &mut case.pedestal[0].support;
    s.kb1 = Some(2e8);
    s.cb1 = Some(200.0);
    let model = rotorfault::model::Model::from_case(&case).unwrap();
    let node = 8;
    let spec = rotorfault::runup::RunupSpec {
        from_rpm: 600.0,
        to_rpm: 1200.0,
        rate_rpm_per_s: 60.0,
        node,
        samples_per_rev: 16,
        implicit: rotorfault::solve::ImplicitOptions {
            rtol: 1e-5,
            atol: 1e-9,
            h_max: None,
        },
        orders: vec![0.5, 1.0 / 3.0],
        profile_rpm: None,
    };
    let r = rotorfault::runup::run_runup(&model, &spec, |_| {}).unwrap();
    let sag = r.y.iter().sum::<f64>().abs() / r.y.len() as f64;
    let skip = 40; // the start transient
    for o in &r.orders {
        let mut worst = 0.0f64;
        for k in skip..o.y.amplitude.len() {
            let t = o.y.time_s[k];
            // The 1X of the revolution nearest in time.
            let j = r
                .bode_y
                .time_s
                .partition_point(|&x| x < t)
                .min(r.bode_y.amplitude.len() - 1);
            worst = worst.max(o.y.amplitude[k] / r.bode_y.amplitude[j]);
        }
        eprintln!(
            "measured: order {:.3}: worst |X_o|/|X_1| = {worst:.2e} after {skip} revolutions; \
             static sag {:.1} µm, one-revolution leak would be {:.1} µm",
            o.order,
            sag * 1e6,
            4.0 / std::f64::consts::PI * sag * 1e6
        );
        // Measured 3.2e-3 (1/2X) and 1.9e-3 (1/3X) of 1X, with a sag of 321 µm that a
        // one-revolution window reads as 409 µm; bound 1e-2.
        assert!(worst < 1e-2, "order {}: {worst:e}", o.order);
    }
}
