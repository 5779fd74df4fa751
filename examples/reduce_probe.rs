//! Certificates of the seed rig's reduction against the mode count for a boundary with the
//! unbalance DOFs added (diagnostic for the run-up reduction).
use rotorfault::model::{load_case, Model, NodeDof};
use rotorfault::solve::reduce::Reducer;

fn main() {
    let case = load_case("cases/ma2013.toml".as_ref(), &[]).unwrap();
    let model = Model::from_case(&case).unwrap();
    let omega = 1680.0 * std::f64::consts::PI / 30.0;
    let sys = model.system(omega);
    let mut rec = vec![model.dof(26, NodeDof::Y), model.dof(26, NodeDof::Z)];
    for extra in [false, true] {
        if extra {
            for u in &model.unbalances {
                rec.push(model.dof(u.node, NodeDof::Y));
                rec.push(model.dof(u.node, NodeDof::Z));
            }
        }
        {
            use rotorfault::solve::reduce::BoundaryStiffness;
            let mut b = rec.clone();
            b.push(model.pedestals[0].dof);
            b.sort_unstable();
            b.dedup();
            for w in [704.0, 5000.0, 10204.0] {
                let bs = BoundaryStiffness::new(&sys.m, &sys.d, &sys.k, &b, &[]).unwrap();
                let (s_eig, _) = bs.eval(w);
                let s_dir = direct_s(&sys, &b, w);
                let d = (&s_eig - &s_dir).norm_max() / s_dir.norm_max();
                println!("unbalance dofs {extra}: S(ω = {w}) modal vs direct: {d:.2e}");
                let r = Reducer::new(&sys, &rec, 256).unwrap();
                for m in [5usize, 14, 30] {
                    let t = r.basis.transformation(m);
                    let red = rotorfault::solve::reduce::project_system(&sys, &t, r.boundary());
                    let bidx: Vec<usize> = (0..r.boundary().len()).collect();
                    let rbs = BoundaryStiffness::new(&red.m, &red.d, &red.k, &bidx, &[]).unwrap();
                    let (sr_eig, _) = rbs.eval(w);
                    let sr_dir = direct_s(&red, &bidx, w);
                    let e1 = (&sr_eig - &sr_dir).norm_max() / sr_dir.norm_max();
                    let e2 = (&sr_dir - &s_dir).norm_max() / s_dir.norm_max();
                    println!("   m {m} (r = {}): reduced modal vs reduced direct {e1:.2e}; reduced direct vs full {e2:.2e}", t.ncols());
                }
            }
        }
        for spr in [16usize, 256] {
            let r = Reducer::new(&sys, &rec, spr).unwrap();
            let mut b = rec.clone();
            b.extend(
                sys.laws
                    .iter()
                    .flat_map(|l| l.functional.terms.iter().map(|t| t.0)),
            );
            b.sort_unstable();
            b.dedup();
            let (loads, _) = (vec![sys.f_const.clone()], 0);
            let damped = rotorfault::solve::reduce::CbBasis::new_damped(
                &sys.m,
                &sys.k,
                &[&sys.d],
                &b,
                &loads,
                2,
            )
            .unwrap();
            for m in [5, 10, 14, 20, 30] {
                let td = damped.transformation(m);
                let cd = r.certificate_of(&td, false).unwrap();
                println!(
                    "   damped block, m {m} (r = {}): {:.2e}",
                    td.ncols(),
                    cd.error
                );
                let c = r.certificate_of(&r.basis.transformation(m), false).unwrap();
                println!(
                    "unbalance dofs {extra} spr {spr} m {m}: {:.2e} (receptance {:.2e}, load {:.2e}, at {:.0} rad/s)",
                    c.error, c.receptance, c.load, c.worst_omega
                );
            }
        }
    }
}

/// `S(ω)` by a direct dense solve, for comparison with the modal evaluation.
#[allow(dead_code)]
pub fn direct_s(
    sys: &rotorfault::solve::PiecewiseSystem,
    boundary: &[usize],
    w: f64,
) -> faer::Mat<faer::c64> {
    use faer::linalg::solvers::Solve;
    use faer::{c64, Mat};
    let n = sys.n();
    let interior: Vec<usize> = (0..n).filter(|i| !boundary.contains(i)).collect();
    let z = |i: usize, j: usize| c64::new(sys.k[(i, j)] - w * w * sys.m[(i, j)], w * sys.d[(i, j)]);
    let zii = Mat::<c64>::from_fn(interior.len(), interior.len(), |a, b| {
        z(interior[a], interior[b])
    });
    let zib = Mat::<c64>::from_fn(interior.len(), boundary.len(), |a, b| {
        z(interior[a], boundary[b])
    });
    let zbi = Mat::<c64>::from_fn(boundary.len(), interior.len(), |a, b| {
        z(boundary[a], interior[b])
    });
    let zbb = Mat::<c64>::from_fn(boundary.len(), boundary.len(), |a, b| {
        z(boundary[a], boundary[b])
    });
    let x = zii.full_piv_lu().solve(&zib);
    zbb - zbi * x
}
