//! A small cache of regime modal data (`RegimeModal`) across propagator set-ups.
//!
//! Continuation builds a new [`ExactPropagator`] at every parameter value it tries (every
//! Newton iterate, every finite difference in `p`), and each set-up diagonalises every regime
//! combination. A parameter usually enters only some of them: on the seed rig `k_b1` is the
//! stiffness of the "bolts" regime of the looseness law, so the "contact" regime's matrices are
//! the same at every `p`, and its eigendecomposition was recomputed ~5 times per branch point
//! for nothing. `RegimeModal::new` is a deterministic function of the regime's `(M, D_r, K_r,
//! f_r)`, `Ω`, the harmonic load and the laws' functionals, so when all of these are bitwise
//! equal to a cached entry's the cached modal data is exactly what it would compute again.
//!
//! [`ExactPropagator`]: super::ExactPropagator

use super::modal::RegimeModal;
use super::PiecewiseSystem;
use crate::error::Result;
use faer::{c64, Mat};

/// Entries kept (least recently used dropped): one per regime independent of the parameter,
/// plus a few for repeated values.
const CAPACITY: usize = 4;

/// Everything [`RegimeModal::new`] reads, as bits.
#[derive(PartialEq, Eq)]
struct Key {
    regime: Vec<usize>,
    omega: u64,
    mats: Vec<u64>,
    harmonic: Vec<u64>,
    functionals: Vec<(usize, u64)>,
}

fn bits(m: &Mat<f64>, out: &mut Vec<u64>) {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            out.push(m[(i, j)].to_bits());
        }
    }
}

impl Key {
    fn of(sys: &PiecewiseSystem, regime: &[usize]) -> Self {
        let (d, k, f) = sys.regime_matrices(regime);
        let n = sys.n();
        let mut mats = Vec::with_capacity(3 * n * n + n);
        bits(&sys.m, &mut mats);
        bits(&d, &mut mats);
        bits(&k, &mut mats);
        mats.extend(f.iter().map(|v| v.to_bits()));
        let harmonic = sys
            .f_harmonic
            .iter()
            .flat_map(|z: &c64| [z.re.to_bits(), z.im.to_bits()])
            .collect();
        let mut functionals = Vec::new();
        for law in &sys.laws {
            functionals.push((usize::MAX, law.functional.terms.len() as u64));
            functionals.extend(law.functional.terms.iter().map(|&(i, c)| (i, c.to_bits())));
        }
        Key {
            regime: regime.to_vec(),
            omega: sys.omega.to_bits(),
            mats,
            harmonic,
            functionals,
        }
    }
}

/// Modal data of recently built regimes, keyed by their exact inputs.
#[derive(Default)]
pub struct RegimeCache {
    entries: Vec<(Key, RegimeModal)>,
    /// Look-ups answered from the cache, and look-ups in all.
    pub hits: usize,
    pub lookups: usize,
}

impl std::fmt::Debug for RegimeCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "RegimeCache({} entries, {}/{} hits)",
            self.entries.len(),
            self.hits,
            self.lookups
        )
    }
}

impl RegimeCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// [`RegimeModal::new`]`(sys, regime)`, from the cache when its inputs are bitwise those
    /// of an entry (then the result is identical). Errors are not cached.
    pub(crate) fn get(&mut self, sys: &PiecewiseSystem, regime: &[usize]) -> Result<RegimeModal> {
        self.lookups += 1;
        let key = Key::of(sys, regime);
        if let Some(i) = self.entries.iter().position(|(k, _)| *k == key) {
            self.hits += 1;
            let e = self.entries.remove(i);
            let rm = e.1.clone();
            self.entries.push(e);
            return Ok(rm);
        }
        let rm = RegimeModal::new(sys, regime)?;
        if self.entries.len() >= CAPACITY {
            self.entries.remove(0);
        }
        self.entries.push((key, rm.clone()));
        Ok(rm)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::shooting::{PeriodicSystem, Shooter, ShootingOptions};
    use crate::fault::{Functional, Looseness, LoosenessModel};

    /// A 2-DOF chain whose second DOF has the looseness law; `kb1` is the parameter.
    fn chain(kb1: f64) -> PiecewiseSystem {
        let law = Looseness {
            model: LoosenessModel::Simplified,
            kb: 4.0,
            cb: 0.04,
            kb1,
            cb1: 0.02,
            kb2: 0.0,
            cb2: 0.0,
            clearance: f64::INFINITY,
        }
        .law("pedestal", Functional::dof(1));
        PiecewiseSystem {
            m: Mat::from_fn(2, 2, |i, j| if i == j { 1.0 + i as f64 } else { 0.0 }),
            d: Mat::from_fn(2, 2, |i, j| if i == j { 0.03 } else { -0.01 }),
            k: Mat::from_fn(2, 2, |i, j| if i == j { 2.0 } else { -1.0 }),
            laws: vec![law],
            omega: 1.3,
            f_harmonic: vec![c64::new(0.4, 0.0), c64::new(0.0, 0.0)],
            f_const: vec![0.0, 0.0],
        }
    }

    #[test]
    fn cached_regimes_give_the_same_map_and_are_reused_only_when_equal() {
        let opts = ShootingOptions::default();
        let x0 = [0.3, -0.2, 0.1, 0.25];
        let mut cache = RegimeCache::new();
        for (i, kb1) in [0.5, 0.5000001, 0.5].into_iter().enumerate() {
            let plain = Shooter::new(&chain(kb1), &opts).unwrap().eval(&x0).unwrap();
            let sh = Shooter::of_cached(PeriodicSystem::Exact(chain(kb1)), &opts, &mut cache);
            let cached = sh.unwrap().eval(&x0).unwrap();
            // The orbit switches, so both regimes take part in the map.
            assert!(plain.switches >= 2, "{}", plain.switches);
            let same =
                |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same(&plain.end, &cached.end), "kb1 = {kb1}");
            for j in 0..4 {
                let col = |m: &Mat<f64>| (0..4).map(|r| m[(r, j)]).collect::<Vec<_>>();
                assert!(same(&col(&plain.phi), &col(&cached.phi)));
            }
            // Set-up 1: nothing cached; 2: only the contact regime (kb1 changed); 3: both
            // (kb1 back to a cached value).
            assert_eq!((cache.lookups, cache.hits), [(2, 0), (4, 1), (6, 3)][i]);
        }
    }
}
