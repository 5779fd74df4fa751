//! Order tracking of fractional orders (src/analysis/order_tracking.rs): 1/2X and 1/3X are
//! taken over the revolutions in which they close, so a static offset and 1X do not leak into
//! them; orders tracked together share the window that closes for all, so 1/2X and 1/3X do
//! not leak into 1X either (a period-2 or period-3 motion's Bode).

use crate::common;

use rotorfault::analysis::order_tracking::{
    common_window_revs, track_order, track_orders, window_revs, Tracked,
};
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
        subharmonics: false,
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
        // one-revolution window reads as 409 µm; bound 1e-2. (Session 8, every order over the
        // common window of 6 revolutions: 3.1e-3 and 1.9e-3.)
        assert!(worst < 1e-2, "order {}: {worst:e}", o.order);
    }
}

/// 1X beside a 1/2X ten times and a 1/3X five times its size (and an offset), on a ramp: tracked
/// together over their common window of 6 revolutions, 1X, 1/2X and 1/3X come out exact (to
/// interpolation and round-off); 1X tracked alone over one revolution reads the sub-harmonics
/// (the zigzag of a period-2 motion's Bode), which is what the common window removes.
#[test]
fn one_x_beside_large_sub_harmonics_is_read_exactly_over_the_common_window() {
    assert_eq!(common_window_revs(&[1.0]).unwrap(), 1);
    assert_eq!(common_window_revs(&[1.0, 2.0, 3.0]).unwrap(), 1);
    assert_eq!(common_window_revs(&[1.0, 0.5, 2.0]).unwrap(), 2);
    assert_eq!(common_window_revs(&[0.5, 1.0 / 3.0]).unwrap(), 6);
    assert_eq!(common_window_revs(&[1.5, 2.0 / 3.0]).unwrap(), 6);
    // 1/5X with 1/7X closes only over 35 revolutions: refused, with the reason.
    let e = common_window_revs(&[0.2, 1.0 / 7.0])
        .unwrap_err()
        .to_string();
    assert!(e.contains("35 revolutions"), "{e}");

    let p = SpeedProfile::ramp(0.0, 50.0, 4.0, 150.0).unwrap();
    let dt = 1e-4;
    let n = 40_001;
    // (order, amplitude, phase)
    let lines = [(1.0, 1e-6, -0.7), (0.5, 1e-5, 0.4), (1.0 / 3.0, 5e-6, 1.9)];
    let dc = 1e-4;
    let (x, xd): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|k| {
            let (w, _, phi) = p.at(k as f64 * dt);
            lines.iter().fold((dc, 0.0), |(x, xd), &(o, a, ps)| {
                (
                    x + a * (o * phi + ps).cos(),
                    xd - a * o * w * (o * phi + ps).sin(),
                )
            })
        })
        .collect();
    let orders: Vec<f64> = lines.iter().map(|l| l.0).collect();
    let tr = track_orders(&p, 0.0, dt, &x, &xd, &orders, 32).unwrap();
    assert!(tr[0].amplitude.len() > 50, "{}", tr[0].amplitude.len());
    let worst = |t: &Tracked, a: f64, ps: f64| {
        t.coeff
            .iter()
            .map(|c| (c - faer::c64::from_polar(a, ps)).norm() / a)
            .fold(0.0f64, f64::max)
    };
    for (t, &(o, a, ps)) in tr.iter().zip(&lines) {
        let e = worst(t, a, ps);
        eprintln!("order {o:.3}: worst relative error of the coefficient {e:.2e}");
        // Measured 1X 6.3e-11, 1/2X 4.0e-12, 1/3X 1.7e-12 (the 1X is 10⁻² of the offset and
        // 10⁻¹ of the 1/2X); bound 2e-10.
        assert!(e < 2e-10, "order {o}: {e:e}");
    }
    // Every order on the same revolutions.
    assert!(tr.iter().all(|t| t.time_s == tr[0].time_s));
    // Alone over one revolution, 1X carries the sub-harmonics: 0.42–0.85 of the 1/2X's
    // amplitude by its phase, here several times the 1X itself (measured 11.1 × 1X).
    let alone = track_order(&p, 0.0, dt, &x, &xd, 1.0, 32).unwrap();
    let e1 = worst(&alone, lines[0].1, lines[0].2);
    eprintln!("1X over one revolution: worst relative error {e1:.2}");
    assert!(e1 > 1.0, "{e1}");
}

/// The rub run-up of `cases/jeffcott_rub.toml` (stator 0.14 mm low, a fifth of the unbalance,
/// as in the scan of docs/faults.md), 5500 → 8500 r/min at 1000 r/min/s: from 2.4 N₁ the
/// motion is period-2 (1/2X up to 14 times 1X). Its 1X phase, tracked over one revolution,
/// zigzags by about 166° per revolution there; tracked with 1/2X over two revolutions it is
/// smooth: the revolution-to-revolution change of the 1X phase is measured in the P2 part.
#[test]
fn a_rub_runups_1x_phase_is_smooth_through_its_period_2_motion() {
    // No order asked for: the window and the 1/2X come from the run's own period.
    let r = rub_runup(8500.0, vec![]);
    eprintln!("measured: window {} ({})", r.window.revs, r.window.reason);
    // Measured: P2 over 6833–7716 r/min (108 revolutions) and 8043–8486 (62), P1 over
    // 5766–6217 (46), no period over 6246–6824: a 2-revolution window, 1/2X tracked.
    assert_eq!((r.window.revs, r.window.periods.clone()), (2, vec![2]));
    assert_eq!(r.orders.len(), 1);
    assert_eq!(r.orders[0].order, 0.5);
    let p2: usize = r
        .window
        .stretches
        .iter()
        .filter(|s| s.period == Some(2) && s.from_rpm >= 6700.0)
        .map(|s| s.revs[1] - s.revs[0])
        .sum();
    assert!(p2 >= 100, "{:?}", r.window.stretches);
    // Median and largest |Δφ| (deg, wrapped to ±180°) between successive revolutions in
    // [lo, hi] r/min.
    let jumps = |t: &Tracked, lo: f64, hi: f64| {
        let ph: Vec<f64> = (0..t.speed_rpm.len())
            .filter(|&k| t.speed_rpm[k] >= lo && t.speed_rpm[k] <= hi)
            .map(|k| t.phase_deg[k])
            .collect();
        let mut d: Vec<f64> = ph
            .windows(2)
            .map(|w| ((w[1] - w[0] + 540.0).rem_euclid(360.0) - 180.0).abs())
            .collect();
        d.sort_by(f64::total_cmp);
        (d[d.len() / 2], d[d.len() - 1], d.len())
    };
    let one_rev = track_order(&r.profile, 0.0, r.dt, &r.y, &r.vy, 1.0, 32).unwrap();
    let (m_old, x_old, n_old) = jumps(&one_rev, 6700.0, 8500.0);
    let (m_new, x_new, n_new) = jumps(&r.bode_y, 6700.0, 8500.0);
    let (m_p1, x_p1, _) = jumps(&r.bode_y, 5600.0, 6250.0);
    let half = &r.orders[0].y;
    let ratio = half
        .amplitude
        .iter()
        .zip(&r.bode_y.amplitude)
        .fold(0.0f64, |m, (h, a)| m.max(h / a));
    eprintln!(
        "measured: P2 part 6700–8500 r/min, 1X phase change per revolution: one-revolution \
         window median {m_old:.1}° max {x_old:.1}° ({n_old}); common window median {m_new:.2}° \
         max {x_new:.2}° ({n_new}); P1 part median {m_p1:.2}° max {x_p1:.2}°; largest 1/2X/1X \
         {ratio:.1}"
    );
    // The run is period-2 there, with a large half order (else the test proves nothing).
    assert!(ratio > 3.0, "{ratio}");
    // The leak: measured median 166.1°, max 176.7° (largest 1/2X/1X 14.3).
    assert!(m_old > 90.0, "{m_old}");
    // Measured median 0.57°, max 10.5° (the P1 part below: median 0.02°, max 1.8°); bounds
    // about 3× those.
    assert!(m_new < 1.7 && x_new < 32.0, "{m_new} {x_new}");
}

/// The same rub below its period-2 speeds (5500 → 6200 r/min, period 1 after the start's
/// transient): no sub-harmonic period, so the one-revolution window and no 1/2X, though the
/// fault is a rub.
#[test]
fn a_period_1_rub_runup_keeps_the_one_revolution_window() {
    let r = rub_runup(6200.0, vec![2.0]);
    let p1: usize = r
        .window
        .stretches
        .iter()
        .filter(|s| s.period == Some(1))
        .map(|s| s.revs[1] - s.revs[0])
        .sum();
    eprintln!(
        "measured: window {} ({}), {p1} revolutions P1",
        r.window.revs, r.window.reason
    );
    assert_eq!(r.window.revs, 1, "{}", r.window.reason);
    assert!(r.window.periods.is_empty());
    assert_eq!(r.orders.len(), 1); // 2X only
    assert!(p1 >= 30, "{:?}", r.window.stretches);
}

/// The rub run-up of `cases/jeffcott_rub.toml` with the stator 0.14 mm low and a fifth of the
/// unbalance, 5500 r/min → `to_rpm` at 1000 r/min/s, node 3, tracking `orders` and the
/// sub-harmonics of the periods the run shows.
fn rub_runup(to_rpm: f64, orders: Vec<f64>) -> rotorfault::runup::RunupResult {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_rub.toml");
    let sets = vec![
        "fault[0].offset_y=-1.4e-4".to_string(),
        "unbalance[0].mr=2e-5".to_string(),
    ];
    let case = rotorfault::model::load::load_case(&path, &sets).unwrap();
    let model = rotorfault::model::Model::from_case(&case).unwrap();
    let spec = rotorfault::runup::RunupSpec {
        from_rpm: 5500.0,
        to_rpm,
        rate_rpm_per_s: 1000.0,
        node: 3,
        samples_per_rev: 32,
        implicit: rotorfault::solve::ImplicitOptions {
            rtol: 1e-5,
            atol: 1e-9,
            h_max: None,
        },
        orders,
        profile_rpm: None,
        subharmonics: true,
    };
    rotorfault::runup::run_runup(&model, &spec, |_| {}).unwrap()
}
