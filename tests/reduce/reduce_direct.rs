//! The full model's side of the certificate by banded LU (`DirectBoundary`) against the modal
//! evaluator (`BoundaryStiffness`) and a dense LU of the interior, on the seed rig's full
//! system at every frequency of its certificate grid.
use faer::linalg::solvers::Solve;
use faer::{c64, Mat};
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::solve::reduce::certificate::{band_samples_per_rev, frequency_grid, law_frequency};
use rotorfault::solve::reduce::{BoundaryModel, BoundaryStiffness, DirectBoundary};
use rotorfault::solve::PiecewiseSystem;

/// The seed rig's full system at `rpm`, its boundary (the laws' DOFs and the recorded node 26
/// and pedestal, as a run reduces them), its loads (harmonic, constant) and certificate grid.
fn seed(rpm: f64) -> (PiecewiseSystem, Vec<usize>, Vec<Vec<c64>>, Vec<f64>) {
    let case = load_case("cases/ma2013.toml".as_ref(), &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let omega = rpm * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let mut boundary: Vec<usize> = sys
        .laws
        .iter()
        .flat_map(|l| l.functional.terms.iter().map(|&(i, _)| i))
        .chain([
            model.dof(26, NodeDof::Y),
            model.dof(26, NodeDof::Z),
            model.pedestals[0].dof,
        ])
        .collect();
    boundary.sort_unstable();
    boundary.dedup();
    let loads = vec![
        sys.f_harmonic.clone(),
        sys.f_const.iter().map(|&f| c64::new(f, 0.0)).collect(),
    ];
    let law = law_frequency(&sys.m, &sys.k, &sys.laws);
    let grid = frequency_grid(omega, band_samples_per_rev(omega, 256, law));
    (sys, boundary, loads, grid)
}

/// `S(ω)` and `g(ω)` by a dense LU of `Z_ii(ω)` (the reference).
fn dense(sys: &PiecewiseSystem, boundary: &[usize], loads: &[Vec<c64>], w: f64) -> [Mat<c64>; 3] {
    let n = sys.n();
    let interior: Vec<usize> = (0..n).filter(|i| !boundary.contains(i)).collect();
    let z = |p: usize, q: usize| c64::new(sys.k[(p, q)] - w * w * sys.m[(p, q)], w * sys.d[(p, q)]);
    let sub = |r: &[usize], c: &[usize]| Mat::from_fn(r.len(), c.len(), |i, j| z(r[i], c[j]));
    let zii = sub(&interior, &interior);
    let lu = zii.partial_piv_lu();
    let xb = lu.solve(sub(&interior, boundary));
    let fi = Mat::from_fn(interior.len(), loads.len(), |i, l| loads[l][interior[i]]);
    let xf = lu.solve(fi);
    let zbi = sub(boundary, &interior);
    let s = sub(boundary, boundary) - &zbi * xb;
    let fb = Mat::from_fn(boundary.len(), loads.len(), |i, l| loads[l][boundary[i]]);
    let g = &fb - &zbi * &xf;
    // The size of g's terms, Σ_k |Z_bi,ak| |X_f,kl| + |f_b,a|: g cancels between them.
    let terms = Mat::from_fn(boundary.len(), loads.len(), |a, l| {
        let sum: f64 = (0..interior.len())
            .map(|k| zbi[(a, k)].norm() * xf[(k, l)].norm())
            .sum();
        c64::new(sum + fb[(a, l)].norm(), 0.0)
    });
    [s, g, terms]
}

/// `max |a − b| / max |b|` over the entries (0 when both vanish).
fn rel(a: &Mat<c64>, b: &Mat<c64>) -> f64 {
    rel_to(a, b, b)
}

/// `max |a − b| / max |scale|` over the entries (0 when `a = b`).
fn rel_to(a: &Mat<c64>, b: &Mat<c64>, scale: &Mat<c64>) -> f64 {
    let (mut d, mut big) = (0.0f64, 0.0f64);
    for j in 0..b.ncols() {
        for i in 0..b.nrows() {
            d = d.max((a[(i, j)] - b[(i, j)]).norm());
            big = big.max(scale[(i, j)].norm());
        }
    }
    if d == 0.0 {
        0.0
    } else {
        d / big
    }
}

/// Direct against dense, modal against dense and direct against modal at every frequency of
/// the grid: `S` entries against `max |S_pq|` at that frequency, `g` entries against the size
/// of the terms they cancel between, `max_a Σ_k |Z_bi,ak| |X_f,k| + |f_b,a|` (against
/// `max |g|` itself the cancellation amplifies every method's round-off: measured 9.3e-11
/// direct, 6.2e-10 modal, at 1680 r/min). Measured worst (S, g): 1680 r/min (270 frequencies,
/// n_i = 102, b = 7) direct–dense 3.4e-14, 1.1e-13; modal–dense 4.1e-13, 7.4e-13;
/// direct–modal 4.1e-13, 7.3e-13; 6450 r/min (257 frequencies) direct–dense 2.6e-15, 3.6e-14;
/// modal–dense 6.9e-14, 1.7e-13; 1835.79 r/min direct–dense 1.7e-15, 2.5e-14; modal–dense
/// 1.3e-13, 7.1e-13. Bounds: direct–dense 1e-12 (a backward stable band solve),
/// direct–modal 1e-10 (the modal evaluator is the less accurate one).
#[test]
fn direct_boundary_stiffness_matches_the_modal_and_dense_ones() {
    // 1835.79 r/min: the sweep point (840:10080:400) whose model choice the direct side moved
    // (26 modes certified 9.99990e-7, modal full side 1.0000021e-6 > tol: 28 modes).
    for rpm in [1680.0, 6450.0, 1835.7894736842106] {
        let (sys, boundary, loads, grid) = seed(rpm);
        let direct = DirectBoundary::new(&sys.m, &sys.d, &sys.k, &boundary, &loads).unwrap();
        let modal = BoundaryStiffness::new(&sys.m, &sys.d, &sys.k, &boundary, &loads).unwrap();
        assert_eq!(direct.bandwidth(), 7);
        assert!(direct.cheaper_than_modal(grid.len()));
        let (mut dd, mut md, mut dm) = ([0.0f64; 2], [0.0f64; 2], [0.0f64; 2]);
        let mut gself = [0.0f64; 2];
        for &w in &grid {
            let (ds, dg) = direct.evaluate(w).unwrap();
            let (ms, mg) = modal.evaluate(w).unwrap();
            let [rs, rg, terms] = dense(&sys, &boundary, &loads, w);
            for (k, (d, m, r, sc)) in [(&ds, &ms, &rs, &rs), (&dg, &mg, &rg, &terms)]
                .into_iter()
                .enumerate()
            {
                dd[k] = dd[k].max(rel_to(d, r, sc));
                md[k] = md[k].max(rel_to(m, r, sc));
                dm[k] = dm[k].max(rel_to(d, m, sc));
                if k == 1 {
                    gself[0] = gself[0].max(rel(d, r));
                    gself[1] = gself[1].max(rel(m, r));
                }
            }
        }
        eprintln!(
            "{rpm} r/min, {} frequencies: direct-dense S {:.2e} g {:.2e}; modal-dense S {:.2e} \
             g {:.2e}; direct-modal S {:.2e} g {:.2e}; g against max|g|: direct {:.2e} \
             modal {:.2e}",
            grid.len(),
            dd[0],
            dd[1],
            md[0],
            md[1],
            dm[0],
            dm[1],
            gself[0],
            gself[1]
        );
        assert!(dd[0] < 1e-12 && dd[1] < 1e-12, "{dd:?}");
        assert!(dm[0] < 1e-10 && dm[1] < 1e-10, "{dm:?}");
    }
}

/// The seed rig's DOFs scrambled (`v ↦ 37 v + 11 mod 105`, the band spread over the whole
/// matrix): reverse Cuthill–McKee brings the interior back to its half-bandwidth and `S`, `g`
/// come out as from the natural order, to round-off (bound 1e-12 relative as above, measured
/// S 1.6e-14, g 5.2e-14).
#[test]
fn scrambled_dof_order_gives_the_same_boundary_stiffness() {
    let (sys, boundary, loads, grid) = seed(1680.0);
    let n = sys.n();
    let new = |v: usize| (37 * v + 11) % n;
    let mut old = vec![0; n];
    for v in 0..n {
        old[new(v)] = v;
    }
    let perm = |a: &Mat<f64>| Mat::from_fn(n, n, |i, j| a[(old[i], old[j])]);
    let (m, d, k) = (perm(&sys.m), perm(&sys.d), perm(&sys.k));
    let loads_p: Vec<Vec<c64>> = loads
        .iter()
        .map(|f| (0..n).map(|i| f[old[i]]).collect())
        .collect();
    let boundary_p: Vec<usize> = boundary.iter().map(|&b| new(b)).collect();
    let natural = DirectBoundary::new(&sys.m, &sys.d, &sys.k, &boundary, &loads).unwrap();
    let scrambled = DirectBoundary::new(&m, &d, &k, &boundary_p, &loads_p).unwrap();
    assert_eq!(scrambled.bandwidth(), natural.bandwidth());
    let (mut ws, mut wg) = (0.0f64, 0.0f64);
    for &w in &grid {
        let (s0, g0) = natural.evaluate(w).unwrap();
        let (s1, g1) = scrambled.evaluate(w).unwrap();
        let [_, _, terms] = dense(&sys, &boundary, &loads, w);
        ws = ws.max(rel(&s1, &s0));
        wg = wg.max(rel_to(&g1, &g0, &terms));
    }
    eprintln!("scrambled vs natural order: S {ws:.2e}, g {wg:.2e}");
    assert!(ws < 1e-12 && wg < 1e-12, "{ws} {wg}");
}

/// A singular interior (a DOF with no stiffness at `ω = 0`) is a numerical error naming the
/// certificate and the frequency, not a non-finite `S`.
#[test]
fn singular_interior_is_reported() {
    let n = 4;
    let m = Mat::<f64>::identity(n, n);
    let d = Mat::<f64>::zeros(n, n);
    let k = Mat::from_fn(n, n, |i, j| if i == j && i != 2 { 2.0 } else { 0.0 });
    let db = DirectBoundary::new(&m, &d, &k, &[0], &[]).unwrap();
    let err = db.evaluate(0.0).unwrap_err().to_string();
    assert!(
        err.contains("reduction certificate") && err.contains("ω = 0"),
        "{err}"
    );
    assert!(db.evaluate(1.0).is_ok());
}

/// A dense interior (no ordering narrows it) is left to the modal evaluator, which agrees
/// with the direct one there too.
#[test]
fn a_dense_interior_goes_modal() {
    let n = 30;
    let m = Mat::from_fn(n, n, |i, j| if i == j { 2.0 } else { 0.01 });
    let k = Mat::from_fn(n, n, |i, j| if i == j { 100.0 + i as f64 } else { -1.0 });
    let d = Mat::from_fn(n, n, |i, j| {
        0.02 * (i as f64 - j as f64) + if i == j { 0.5 } else { 0.0 }
    });
    let direct = DirectBoundary::new(&m, &d, &k, &[0, 7], &[]).unwrap();
    assert_eq!(direct.bandwidth(), n - 3);
    assert!(!direct.cheaper_than_modal(270));
    let modal = BoundaryStiffness::new(&m, &d, &k, &[0, 7], &[]).unwrap();
    for w in [0.0, 3.0, 7.1, 20.0] {
        let (sd, _) = direct.evaluate(w).unwrap();
        let (sm, _) = modal.evaluate(w).unwrap();
        assert!(rel(&sd, &sm) < 1e-10, "{w}: {}", rel(&sd, &sm));
    }
}
