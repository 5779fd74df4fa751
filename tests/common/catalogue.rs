//! Small reference systems shared by the tests and the solver benchmark (independent of the FE
//! model), and the slow RK4 oracle of the propagators. Test code, outside the library's API:
//! the benchmark includes this file by path.

use faer::{c64, Mat};
use rotorfault::fault::{Functional, Regime, SwitchingLaw};
use rotorfault::solve::PiecewiseSystem;

/// A chain of masses `m_i` linked by springs `k_i` (spring 0 ties mass 0 to ground), with
/// Rayleigh damping `αM + βK`, a skew-symmetric "gyroscopic" damping `g` between consecutive
/// pairs `(2j, 2j+1)`, and one switching spring-damper from `switch_dof` to ground.
#[derive(Debug, Clone)]
pub struct ChainSpec {
    pub masses: Vec<f64>,
    /// Springs: `k[0]` to ground from mass 0, `k[i]` between masses `i−1` and `i`.
    pub springs: Vec<f64>,
    pub alpha: f64,
    pub beta: f64,
    /// Skew damping coefficient (adds `+g` at `(2j, 2j+1)` and `−g` at `(2j+1, 2j)`).
    pub gyro: f64,
    /// DOF carrying the switching law (`s = u[switch_dof]`).
    pub switch_dof: usize,
    pub thresholds: Vec<f64>,
    pub regimes: Vec<Regime>,
    pub omega: f64,
    /// Harmonic load amplitude per DOF (complex).
    pub f_harmonic: Vec<c64>,
    pub f_const: Vec<f64>,
}

impl ChainSpec {
    /// A 3-DOF chain with a bilinear contact spring at DOF 2: stiff "contact" below 0, soft
    /// above, with damping switching too; forced at DOF 0 near the first resonance.
    pub fn three_dof() -> Self {
        ChainSpec {
            masses: vec![1.0, 0.8, 0.5],
            springs: vec![4.0e4, 3.0e4, 2.0e4],
            alpha: 2.0,
            beta: 2e-5,
            gyro: 5.0,
            switch_dof: 2,
            thresholds: vec![0.0],
            regimes: vec![
                Regime {
                    k: 8.0e4,
                    c: 20.0,
                    f0: 0.0,
                },
                Regime {
                    k: 1.0e3,
                    c: 2.0,
                    f0: 0.0,
                },
            ],
            omega: 120.0,
            f_harmonic: vec![c64::new(50.0, 0.0), c64::new(0.0, 0.0), c64::new(0.0, 0.0)],
            f_const: vec![0.0, 0.0, -5.0],
        }
    }

    /// Build the system.
    pub fn build(&self) -> PiecewiseSystem {
        let n = self.masses.len();
        let mut m = Mat::<f64>::zeros(n, n);
        let mut k = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            m[(i, i)] = self.masses[i];
        }
        for (i, &ks) in self.springs.iter().enumerate().take(n) {
            if i == 0 {
                k[(0, 0)] += ks;
            } else {
                k[(i - 1, i - 1)] += ks;
                k[(i, i)] += ks;
                k[(i - 1, i)] -= ks;
                k[(i, i - 1)] -= ks;
            }
        }
        let mut d =
            Mat::<f64>::from_fn(n, n, |i, j| self.alpha * m[(i, j)] + self.beta * k[(i, j)]);
        let mut j = 0;
        while j + 1 < n {
            d[(j, j + 1)] += self.gyro;
            d[(j + 1, j)] -= self.gyro;
            j += 2;
        }
        PiecewiseSystem {
            m,
            d,
            k,
            laws: vec![SwitchingLaw {
                name: "chain switch".into(),
                functional: Functional::dof(self.switch_dof),
                thresholds: self.thresholds.clone(),
                regimes: self.regimes.clone(),
            }],
            omega: self.omega,
            f_harmonic: self.f_harmonic.clone(),
            f_const: self.f_const.clone(),
        }
    }
}

/// A single-DOF oscillator `m ü + c_r u̇ + k_r u = f_c + F cos Ωt` with the given law on `u`.
pub fn oscillator(
    m: f64,
    thresholds: Vec<f64>,
    regimes: Vec<Regime>,
    omega: f64,
    force: f64,
    f_const: f64,
) -> PiecewiseSystem {
    PiecewiseSystem {
        m: Mat::from_fn(1, 1, |_, _| m),
        d: Mat::zeros(1, 1),
        k: Mat::zeros(1, 1),
        laws: vec![SwitchingLaw {
            name: "oscillator".into(),
            functional: Functional::dof(0),
            thresholds,
            regimes,
        }],
        omega,
        f_harmonic: vec![c64::new(force, 0.0)],
        f_const: vec![f_const],
    }
}

/// The regime of one law at `(s, ṡ)`, found here without the library's `regime_at`: the
/// number of thresholds below `s` (binary search), plus one for a threshold `s` sits exactly
/// on while moving up (`ṡ ≥ 0`), the convention of `fault/law.rs`.
fn oracle_regime(thresholds: &[f64], s: f64, sd: f64) -> usize {
    let below = thresholds.partition_point(|&tau| tau < s);
    let on = thresholds
        .get(below)
        .is_some_and(|&tau| tau == s && sd >= 0.0);
    below + usize::from(on)
}

/// Slow oracle: classical RK4 on the first-order form with fixed step `dt/substeps`, and event
/// location by bisection on re-steps of the step fraction (to `1e-15` of the step). Returns the
/// states `[u; v]` at `t0 + k·dt`, `k = 1..=n_samples`, and the number of switches.
///
/// It shares no code with the propagators: the right-hand side is written from the definition
/// of a law (`fault/law.rs`: the connection exerts `f = −w (k_r s + c_r ṡ + f0_r)`), evaluated
/// directly from `s = wᵀu` and `ṡ = wᵀv` at every stage (no regime matrices are assembled), and
/// the regimes are picked by [`oracle_regime`] and tracked by the sign of the crossing.
pub fn rk4_reference(
    sys: &PiecewiseSystem,
    x0: &[f64],
    t0: f64,
    dt: f64,
    substeps: usize,
    n_samples: usize,
) -> (Vec<Vec<f64>>, usize) {
    use faer::linalg::solvers::DenseSolveCore;
    let n = sys.m.nrows();
    let minv = sys.m.partial_piv_lu().inverse();
    let weights: Vec<Vec<f64>> = sys
        .laws
        .iter()
        .map(|law| {
            let mut w = vec![0.0; n];
            for &(i, c) in &law.functional.terms {
                w[i] += c;
            }
            w
        })
        .collect();
    let dotw = |w: &[f64], u: &[f64]| -> f64 { w.iter().zip(u).map(|(a, b)| a * b).sum() };
    let field = |regime: &[usize], t: f64, x: &[f64], out: &mut [f64]| {
        let (u, v) = x.split_at(n);
        let (sn, cs) = (sys.omega * t).sin_cos();
        let mut g: Vec<f64> = (0..n)
            .map(|i| {
                let mut gi = sys.f_const[i] + sys.f_harmonic[i].re * cs - sys.f_harmonic[i].im * sn;
                for j in 0..n {
                    gi -= sys.k[(i, j)] * u[j] + sys.d[(i, j)] * v[j];
                }
                gi
            })
            .collect();
        for ((law, w), &r) in sys.laws.iter().zip(&weights).zip(regime) {
            let reg = &law.regimes[r];
            let force = reg.k * dotw(w, u) + reg.c * dotw(w, v) + reg.f0;
            for (gi, wi) in g.iter_mut().zip(w) {
                *gi -= wi * force;
            }
        }
        for i in 0..n {
            out[i] = v[i];
            out[n + i] = (0..n).map(|j| minv[(i, j)] * g[j]).sum();
        }
    };
    let rk4 = |reg: &[usize], t: f64, x: &[f64], h: f64| -> Vec<f64> {
        let m = x.len();
        let (mut k1, mut k2, mut k3, mut k4) =
            (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        field(reg, t, x, &mut k1);
        let y: Vec<f64> = (0..m).map(|i| x[i] + 0.5 * h * k1[i]).collect();
        field(reg, t + 0.5 * h, &y, &mut k2);
        let y: Vec<f64> = (0..m).map(|i| x[i] + 0.5 * h * k2[i]).collect();
        field(reg, t + 0.5 * h, &y, &mut k3);
        let y: Vec<f64> = (0..m).map(|i| x[i] + h * k3[i]).collect();
        field(reg, t + h, &y, &mut k4);
        (0..m)
            .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
            .collect()
    };
    // Which law leaves its band (first one found) and in which direction.
    let leaves = |reg: &[usize], x: &[f64]| -> Option<(usize, bool)> {
        for (l, (law, w)) in sys.laws.iter().zip(&weights).enumerate() {
            let s = dotw(w, &x[..n]);
            let r = reg[l];
            if r > 0 && s < law.thresholds[r - 1] {
                return Some((l, false));
            }
            if r < law.thresholds.len() && s >= law.thresholds[r] {
                return Some((l, true));
            }
        }
        None
    };
    let mut regime: Vec<usize> = sys
        .laws
        .iter()
        .zip(&weights)
        .map(|(law, w)| oracle_regime(&law.thresholds, dotw(w, &x0[..n]), dotw(w, &x0[n..])))
        .collect();
    let mut x = x0.to_vec();
    let mut t = t0;
    let mut out = Vec::with_capacity(n_samples);
    let mut switches = 0;
    let h = dt / substeps as f64;
    for k in 1..=n_samples {
        let t_end = t0 + k as f64 * dt;
        while t_end - t > 1e-14 * dt {
            let hs = h.min(t_end - t);
            let y = rk4(&regime, t, &x, hs);
            if let Some((l, up)) = leaves(&regime, &y) {
                let (mut lo, mut hi) = (0.0, hs);
                while hi - lo > 1e-15 * hs.max(1e-300) && hi - lo > 1e-18 {
                    let mid = 0.5 * (lo + hi);
                    if leaves(&regime, &rk4(&regime, t, &x, mid)).is_some() {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                x = rk4(&regime, t, &x, hi);
                t += hi;
                if up {
                    regime[l] += 1;
                } else {
                    regime[l] -= 1;
                }
                switches += 1;
            } else {
                x = y;
                t += hs;
            }
        }
        t = t_end;
        out.push(x.clone());
    }
    (out, switches)
}
