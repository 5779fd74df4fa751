//! The orbit figure of a rub on a flexible stator (issue 12): besides the clearance circle at
//! the ring's mean position it draws the ring centre's own path and the circle at the ring's
//! farthest position. The data drawn must be the run's: the path's mean is the circle's centre
//! and its largest distance from it is the run's reported ring excursion.

use rotorfault::model::Model;

fn run(sets: &[&str]) -> rotorfault::run::RunResult {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/jeffcott_rub.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let case = rotorfault::model::load::load_case(&path, &sets).unwrap();
    let m = Model::from_case(&case).unwrap();
    let mut s = rotorfault::run::RunSpec::new(2600.0);
    s.node = 3;
    s.transient = 200;
    // Fewer than figures::SHOWN_REVS: the figure shows every recorded sample.
    s.revs = 20;
    s.samples_per_rev = 64;
    s.lyapunov = false;
    s.floquet = false;
    s.method = rotorfault::solve::Method::Auto(rotorfault::solve::ImplicitOptions::default());
    rotorfault::run::run_point(&m, &s).unwrap()
}

/// A partial rub (stator 0.1 mm low) on a 2 kg ring on 4e6 N/m: the rotor pushes the ring
/// once per revolution, so it has a mean offset and an excursion about it.
#[test]
fn the_orbit_figure_draws_the_ring_path_of_the_run() {
    const { assert!(rotorfault::figures::SHOWN_REVS >= 20) };
    let r = run(&[
        "fault[0].stator_mass=2.0",
        "fault[0].stator_stiffness=4e6",
        "fault[0].stator_damping=50.0",
        "fault[0].offset_y=-1e-4",
    ]);
    let c = &r.contacts[0];
    let (mean, exc) = (c.ring_mean.unwrap(), c.ring_excursion_m.unwrap());
    let o = rotorfault::figures::orbit_data(&r, "ring");
    let (cy, cz, _) = o.circle.expect("no clearance circle");
    let (ry, rz) = o.ring.clone().expect("no ring path in the figure data");
    assert_eq!(ry.len(), o.y.len());
    let n = ry.len() as f64;
    let (my, mz) = (ry.iter().sum::<f64>() / n, rz.iter().sum::<f64>() / n);
    let far = ry
        .iter()
        .zip(&rz)
        .map(|(y, z)| (y - cy).hypot(z - cz))
        .fold(0.0, f64::max);
    eprintln!(
        "measured: ring mean ({:.4}, {:.4}) µm, excursion {:.4} µm; figure: path mean ({my:.4}, \
         {mz:.4}), circle centre ({cy:.4}, {cz:.4}), farthest {far:.4} µm; in contact {:.1} %",
        mean[0] * 1e6,
        mean[1] * 1e6,
        exc * 1e6,
        100.0 * c.fraction
    );
    // The ring moves (the test is not about a ring at rest) ...
    assert!(exc > 1e-7, "{exc:e}");
    assert!(c.fraction > 0.0 && c.fraction < 1.0, "{}", c.fraction);
    // ... and the figure draws the run's ring: the offset rest centre (0.1 mm low) plus the
    // mean displacement is the circle's centre, the path's mean too, and its farthest point is
    // the reported excursion (rounding only).
    assert!((cy - (-100.0 + mean[0] * 1e6)).abs() < 1e-9, "{cy}");
    assert!((my - cy).abs() < 1e-9 && (mz - cz).abs() < 1e-9);
    assert!(
        (far - exc * 1e6).abs() < 1e-9 * far.max(1.0),
        "{far} vs {}",
        exc * 1e6
    );
    // The figure renders with the path (looked at in docs/faults.md, "Flexible stator").
    let dir = std::env::temp_dir().join(format!("rotorfault-ring-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    rotorfault::plot::orbit(
        &dir.join("orbit"),
        &rotorfault::plot::OrbitPlot::new("ring", vec![o]),
    )
    .unwrap();
    assert!(dir.join("orbit.png").exists());
    if std::env::var_os("KEEP_FIGURE").is_none() {
        std::fs::remove_dir_all(&dir).ok();
    }
}
