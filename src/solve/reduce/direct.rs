//! The full model's side of the certificate by direct sparse solves.
//!
//! At every frequency of the grid the boundary dynamic stiffness and the condensed loads are
//!
//! ```text
//! S(ω) = Z_bb − Z_bi X_b,   g(ω) = f_b − Z_bi X_f,   Z_ii [X_b  X_f] = [Z_ib  f_i],
//! Z = K − ω²M + iωD,
//! ```
//!
//! solved directly instead of through the interior's eigendecomposition
//! ([`BoundaryStiffness`](super::certificate::BoundaryStiffness), whose one-off
//! O((2n_i)³) eigenproblem dominates for the full model). The interior of an FE rotor is a
//! banded pattern once its DOFs are ordered along the shaft: the interior is permuted by
//! reverse Cuthill–McKee ([`reverse_cuthill_mckee`]; the natural order is kept when it is
//! already as narrow), and `Z_ii(ω)` of half-bandwidth `b` is factored per frequency by banded
//! LU with partial pivoting (`Z_ii` is complex and indefinite between resonances), at
//! O(n_i b²) per factorisation and O(n_i b) per right-hand side.
//!
//! Why a hand-written band solver and not faer's sparse LU: measured on the seed rig's full
//! system (n_i = 102, b = 7, 5 right-hand sides, the 270 frequencies of the 1680 r/min grid
//! sharing one symbolic analysis), faer 0.24's `Lu::try_new_with_symbolic` and its solve took
//! 71 µs per frequency against 20 µs here, 3.5× (its simplicial numeric LU and allocations
//! dominate at this size); both agree on `S` to 5e-14.

use super::certificate::BoundaryModel;
use crate::error::{Error, Result};
use faer::{c64, Mat};

const ZERO: c64 = c64 { re: 0.0, im: 0.0 };

/// `(K, M, D)` entries of one matrix position.
type Kmd = [f64; 3];

/// `S(ω)` and the condensed loads of a (large, sparse) system on its boundary DOFs, evaluated
/// by a banded LU of the permuted interior at every frequency.
#[derive(Debug, Clone)]
pub struct DirectBoundary {
    nb: usize,
    ni: usize,
    /// Half-bandwidth of the permuted interior pattern.
    b: usize,
    /// The first permuted interior DOF coupled to the boundary (`Z_bi` reads `X` from there on).
    stop: usize,
    /// `(K, M, D)_ii` of the permuted interior, compact band by columns: entry `(i, j)`,
    /// `|i − j| ≤ b`, at `j (2b + 1) + b + i − j`.
    band: Vec<Kmd>,
    /// `(K, M, D)_bb`, row-major n_b × n_b.
    bb: Vec<Kmd>,
    /// Per boundary DOF `a`: the non-zeros of row `a` of `Z_bi` (permuted interior index).
    rows: Vec<Vec<(usize, Kmd)>>,
    /// Per boundary DOF `a`: the non-zeros of column `a` of `Z_ib`.
    cols: Vec<Vec<(usize, Kmd)>>,
    /// Per load: its boundary part (n_b) and its permuted interior part (n_i).
    loads_b: Vec<Vec<c64>>,
    loads_i: Vec<Vec<c64>>,
}

impl DirectBoundary {
    /// From `M, D, K` (n × n), the boundary DOF indices (the order of `S`'s rows) and the loads
    /// (each of length n). The interior pattern is that of `|K| + |M| + |D|`, symmetrised.
    pub fn new(
        m: &Mat<f64>,
        d: &Mat<f64>,
        k: &Mat<f64>,
        boundary: &[usize],
        loads: &[Vec<c64>],
    ) -> Result<Self> {
        let n = m.nrows();
        let mut is_boundary = vec![false; n];
        for &p in boundary {
            is_boundary[p] = true;
        }
        let interior: Vec<usize> = (0..n).filter(|&p| !is_boundary[p]).collect();
        let (nb, ni) = (boundary.len(), interior.len());
        let kmd = |p: usize, q: usize| [k[(p, q)], m[(p, q)], d[(p, q)]];
        let nz = |x: Kmd| x != [0.0; 3];
        if !(0..n).all(|p| (0..n).all(|q| kmd(p, q).iter().all(|v| v.is_finite()))) {
            return Err(Error::numerical(
                "reduction certificate: non-finite entry of the full system's matrices",
            ));
        }
        let mut adj = vec![Vec::new(); ni];
        for (a, &p) in interior.iter().enumerate() {
            for (c, &q) in interior.iter().enumerate() {
                if a != c && (nz(kmd(p, q)) || nz(kmd(q, p))) {
                    adj[a].push(c);
                }
            }
        }
        let natural: Vec<usize> = (0..ni).collect();
        let rcm = reverse_cuthill_mckee(&adj);
        let order = if bandwidth(&adj, &rcm) < bandwidth(&adj, &natural) {
            rcm
        } else {
            natural
        };
        let b = bandwidth(&adj, &order);
        // S needs X only at the interior DOFs coupled to the boundary: with them late in the
        // order the back substitution stops early. A reversed order has the same bandwidth.
        let coupled = |o: &usize| boundary.iter().any(|&p| nz(kmd(p, interior[*o])));
        let late = |ord: &[usize]| ord.iter().position(coupled).unwrap_or(ni);
        let mut order = order;
        let mut reversed = order.clone();
        reversed.reverse();
        if late(&reversed) > late(&order) {
            order = reversed;
        }
        let stop = late(&order);
        let mut pos = vec![0; ni];
        for (new, &old) in order.iter().enumerate() {
            pos[old] = new;
        }
        let width = 2 * b + 1;
        let mut band = vec![[0.0; 3]; width * ni];
        for (j, &oj) in order.iter().enumerate() {
            for i in j.saturating_sub(b)..(j + b + 1).min(ni) {
                band[j * width + b + i - j] = kmd(interior[order[i]], interior[oj]);
            }
        }
        let bb = boundary
            .iter()
            .flat_map(|&p| boundary.iter().map(move |&q| kmd(p, q)))
            .collect();
        let sparse = |f: &dyn Fn(usize) -> Kmd| -> Vec<(usize, Kmd)> {
            let mut v: Vec<(usize, Kmd)> = (0..ni)
                .map(|o| (pos[o], f(interior[o])))
                .filter(|&(_, x)| nz(x))
                .collect();
            v.sort_by_key(|&(i, _)| i);
            v
        };
        let rows = boundary.iter().map(|&p| sparse(&|q| kmd(p, q))).collect();
        let cols = boundary.iter().map(|&p| sparse(&|q| kmd(q, p))).collect();
        let loads_b = loads
            .iter()
            .map(|f| boundary.iter().map(|&p| f[p]).collect())
            .collect();
        let loads_i = loads
            .iter()
            .map(|f| order.iter().map(|&o| f[interior[o]]).collect())
            .collect();
        Ok(DirectBoundary {
            nb,
            ni,
            b,
            stop,
            band,
            bb,
            rows,
            cols,
            loads_b,
            loads_i,
        })
    }

    /// Whether `n_freq` evaluations cost less than the modal evaluator's one eigendecomposition,
    /// by operation counts weighted with their measured cost on the seed rig (n_i = 102,
    /// b = 7, 270 frequencies: 5.3 ms direct against 15 ms for the eigenproblem alone): the band
    /// LU and solves `n_freq n_i (2b² + 3b (n_b + n_loads))` complex multiply-adds at ~1 ns
    /// against `(2n_i)³` at ~1.8 ns. A pattern that no ordering narrows (`b` near `n_i`) goes
    /// modal: there each factorisation alone costs about a seventh of the eigenproblem.
    pub fn cheaper_than_modal(&self, n_freq: usize) -> bool {
        let (ni, b, nr) = (
            self.ni as f64,
            self.b as f64,
            self.cols.len() + self.loads_i.len(),
        );
        let direct = n_freq as f64 * ni * (2.0 * b * b + 3.0 * b * nr as f64);
        direct < 1.8 * (2.0 * ni).powi(3)
    }

    /// The half-bandwidth of the permuted interior (the cost of a factorisation is
    /// O(n_i b²)).
    pub fn bandwidth(&self) -> usize {
        self.b
    }
}

impl BoundaryModel for DirectBoundary {
    fn nb(&self) -> usize {
        self.nb
    }

    fn n_loads(&self) -> usize {
        self.loads_b.len()
    }

    fn eval_into(&self, w: f64, s: &mut [c64], g: &mut [c64]) -> Result<()> {
        let (nb, ni, b, nl) = (self.nb, self.ni, self.b, self.loads_b.len());
        let w2 = w * w;
        let at = |x: &Kmd| c64::new(x[0] - w2 * x[1], w * x[2]);
        // The band of Z_ii in LU storage: b more rows above for the pivots' fill-in.
        let (width, ld) = (2 * b + 1, 3 * b + 1);
        let mut ab = vec![ZERO; ld * ni];
        for j in 0..ni {
            let (dst, src) = (&mut ab[j * ld + b..(j + 1) * ld], &self.band[j * width..]);
            for (z, x) in dst.iter_mut().zip(src) {
                *z = at(x);
            }
        }
        // Right-hand sides [Z_ib f_i], one contiguous column each.
        let nr = nb + nl;
        let mut x = vec![ZERO; ni * nr];
        for (a, col) in self.cols.iter().enumerate() {
            for (i, v) in col {
                x[a * ni + i] = at(v);
            }
        }
        for (l, f) in self.loads_i.iter().enumerate() {
            x[(nb + l) * ni..(nb + l + 1) * ni].copy_from_slice(f);
        }
        let mut piv = vec![0; ni];
        band_lu(&mut ab, ni, b, &mut piv).map_err(|j| {
            Error::numerical(format!(
                "reduction certificate: zero or non-finite pivot {j} of the interior dynamic \
                 stiffness at ω = {w} rad/s"
            ))
        })?;
        for c in x.chunks_exact_mut(ni.max(1)).take(nr) {
            band_solve(&ab, ni, b, &piv, c, self.stop);
        }
        for a in 0..nb {
            for c in 0..nb {
                s[a * nb + c] = at(&self.bb[a * nb + c]);
            }
            for l in 0..nl {
                g[a * nl + l] = self.loads_b[l][a];
            }
            for (i, v) in &self.rows[a] {
                let z = at(v);
                for c in 0..nb {
                    s[a * nb + c] -= z * x[c * ni + i];
                }
                for l in 0..nl {
                    g[a * nl + l] -= z * x[(nb + l) * ni + i];
                }
            }
        }
        Ok(())
    }
}

/// `|re| + |im|`, the pivot measure of LAPACK's `izamax`.
fn abs1(z: c64) -> f64 {
    z.re.abs() + z.im.abs()
}

/// In place LU with partial pivoting of the `n × n` band matrix of half-bandwidth `b` stored by
/// columns in `ab` (leading dimension `3b + 1`, entry `(i, j)` at `j(3b + 1) + 2b + i − j`, the
/// top `b` rows of each column zero on entry): LAPACK `zgbtf2`'s algorithm and layout. The row
/// interchanges push `U`'s upper bandwidth to `2b`; `L`'s multipliers stay below the diagonal
/// of their column, with the interchanges `piv` applied in sequence by [`band_solve`].
/// Returns the column of a zero or non-finite pivot.
fn band_lu(
    ab: &mut [c64],
    n: usize,
    b: usize,
    piv: &mut [usize],
) -> std::result::Result<(), usize> {
    let (kv, ld) = (2 * b, 3 * b + 1);
    let at = |i: usize, j: usize| j * ld + kv + i - j;
    let mut mult = vec![ZERO; b];
    // Last column that the interchanges so far have reached.
    let mut ju = 0;
    for j in 0..n {
        let km = b.min(n - 1 - j);
        let diag = at(j, j);
        let p = (0..=km)
            .max_by(|&x, &y| abs1(ab[diag + x]).total_cmp(&abs1(ab[diag + y])))
            .unwrap_or(0);
        piv[j] = j + p;
        let size = abs1(ab[diag + p]);
        if !(size > 0.0 && size.is_finite()) {
            return Err(j);
        }
        ju = ju.max((j + b + p).min(n - 1));
        if p != 0 {
            for c in j..=ju {
                ab.swap(at(j, c), at(j + p, c));
            }
        }
        if km == 0 {
            continue;
        }
        let inv = ab[diag].inv();
        for (l, z) in mult[..km].iter_mut().zip(&mut ab[diag + 1..diag + 1 + km]) {
            *z *= inv;
            *l = *z;
        }
        for c in j + 1..=ju {
            let u = ab[at(j, c)];
            if u == ZERO {
                continue;
            }
            let below = at(j + 1, c);
            for (z, &l) in ab[below..below + km].iter_mut().zip(&mult[..km]) {
                *z -= l * u;
            }
        }
    }
    Ok(())
}

/// Solve `A x = rhs` in place with the factors of [`band_lu`] (LAPACK `zgbtrs`, no transpose):
/// `L` with its interchanges, then `U` by columns, the latter only down to row `stop`
/// (`x[stop..]` is the solution's, the rest is left partial).
fn band_solve(ab: &[c64], n: usize, b: usize, piv: &[usize], x: &mut [c64], stop: usize) {
    let (kv, ld) = (2 * b, 3 * b + 1);
    for j in 0..n {
        if piv[j] != j {
            x.swap(j, piv[j]);
        }
        let xj = x[j];
        if xj == ZERO {
            continue;
        }
        let km = b.min(n - 1 - j);
        let l = &ab[j * ld + kv + 1..j * ld + kv + 1 + km];
        for (xi, &lij) in x[j + 1..j + 1 + km].iter_mut().zip(l) {
            *xi -= lij * xj;
        }
    }
    for j in (stop..n).rev() {
        let xj = x[j] / ab[j * ld + kv];
        x[j] = xj;
        let top = j.saturating_sub(kv);
        let u = &ab[j * ld + kv - (j - top)..j * ld + kv];
        for (xi, &uij) in x[top..j].iter_mut().zip(u) {
            *xi -= uij * xj;
        }
    }
}

/// Half-bandwidth `max |pos(u) − pos(v)|` over the edges of `adj` in the ordering `order`
/// (`order[new] = old`).
fn bandwidth(adj: &[Vec<usize>], order: &[usize]) -> usize {
    let mut pos = vec![0; order.len()];
    for (new, &old) in order.iter().enumerate() {
        pos[old] = new;
    }
    (0..adj.len())
        .flat_map(|v| adj[v].iter().map(move |&u| (v, u)))
        .map(|(v, u)| pos[v].abs_diff(pos[u]))
        .max()
        .unwrap_or(0)
}

/// Reverse Cuthill–McKee ordering (`order[new] = old`) of the symmetric pattern `adj`
/// (`adj[v]`: the neighbours of `v`): per connected component, a breadth-first search from a
/// pseudo-peripheral node (George–Liu: the least-degree node of the last level, until the
/// depth stops growing) that numbers each node's unnumbered neighbours by increasing degree,
/// the whole order then reversed. Neighbours of a node land within one level of it, so the
/// bandwidth is about a level's width: a shaft's DOFs come back in order along the shaft.
///
/// Source: E. Cuthill & J. McKee, *Proc. 24th ACM National Conference*, 1969; A. George &
/// J. W. H. Liu, *Computer Solution of Large Sparse Positive Definite Systems*, 1981, §4.3.
pub fn reverse_cuthill_mckee(adj: &[Vec<usize>]) -> Vec<usize> {
    let n = adj.len();
    let degree = |v: usize| adj[v].len();
    let mut order = Vec::with_capacity(n);
    let mut numbered = vec![false; n];
    while order.len() < n {
        let start = (0..n)
            .filter(|&v| !numbered[v])
            .min_by_key(|&v| (degree(v), v))
            .unwrap_or(0);
        let root = pseudo_peripheral(adj, start);
        numbered[root] = true;
        let mut head = order.len();
        order.push(root);
        while head < order.len() {
            let v = order[head];
            head += 1;
            let mut next: Vec<usize> = adj[v].iter().copied().filter(|&u| !numbered[u]).collect();
            next.sort_by_key(|&u| (degree(u), u));
            for u in next {
                if !numbered[u] {
                    numbered[u] = true;
                    order.push(u);
                }
            }
        }
    }
    order.reverse();
    order
}

/// A node of `root`'s component far from the others (George–Liu).
fn pseudo_peripheral(adj: &[Vec<usize>], mut root: usize) -> usize {
    let (mut depth, mut last) = last_level(adj, root);
    loop {
        let Some(&far) = last.iter().min_by_key(|&&v| (adj[v].len(), v)) else {
            return root;
        };
        let (d, l) = last_level(adj, far);
        if d <= depth {
            return root;
        }
        (root, depth, last) = (far, d, l);
    }
}

/// The depth of the breadth-first level structure from `root` and its last level.
fn last_level(adj: &[Vec<usize>], root: usize) -> (usize, Vec<usize>) {
    let mut level = vec![usize::MAX; adj.len()];
    level[root] = 0;
    let mut queue = vec![root];
    let mut head = 0;
    while head < queue.len() {
        let v = queue[head];
        head += 1;
        for &u in &adj[v] {
            if level[u] == usize::MAX {
                level[u] = level[v] + 1;
                queue.push(u);
            }
        }
    }
    let depth = level[queue[queue.len() - 1]];
    (
        depth,
        queue.into_iter().filter(|&v| level[v] == depth).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A full band of half-bandwidth 3 on 40 nodes, numbered by a scrambling permutation, comes
    /// back to half-bandwidth 3 (from 36 scrambled), and a second component is ordered too.
    #[test]
    fn rcm_restores_a_scrambled_band() {
        let (n, b) = (40, 3);
        // 17 is prime to 40: v ↦ 17 v mod 40 scrambles the band.
        let label = |v: usize| (17 * v) % n;
        let mut adj = vec![Vec::new(); n + 2];
        for v in 0..n {
            for u in 0..n {
                if u != v && u.abs_diff(v) <= b {
                    adj[label(v)].push(label(u));
                }
            }
        }
        // A separate pair.
        adj[n].push(n + 1);
        adj[n + 1].push(n);
        let natural: Vec<usize> = (0..n + 2).collect();
        assert!(bandwidth(&adj, &natural) > 30);
        let order = reverse_cuthill_mckee(&adj);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, natural, "a permutation");
        assert_eq!(bandwidth(&adj, &order), b);
    }

    /// The band LU with pivoting solves a band system whose leading entries vanish (no pivoting
    /// would divide by zero) to round-off.
    #[test]
    fn band_lu_pivots() {
        let (n, b) = (12, 2);
        let a = |i: usize, j: usize| -> c64 {
            if i.abs_diff(j) > b {
                ZERO
            } else if i == j {
                c64::new(if i % 3 == 0 { 0.0 } else { 0.1 * i as f64 }, 0.0)
            } else {
                c64::new(
                    1.0 + (i + 2 * j) as f64 * 0.1,
                    0.3 * i as f64 - 0.2 * j as f64,
                )
            }
        };
        let (kv, ld) = (2 * b, 3 * b + 1);
        let mut ab = vec![ZERO; ld * n];
        for j in 0..n {
            for i in j.saturating_sub(b)..(j + b + 1).min(n) {
                ab[j * ld + kv + i - j] = a(i, j);
            }
        }
        let truth: Vec<c64> = (0..n).map(|i| c64::new(i as f64, 1.0 - i as f64)).collect();
        let mut x: Vec<c64> = (0..n)
            .map(|i| (0..n).map(|j| a(i, j) * truth[j]).sum())
            .collect();
        let mut piv = vec![0; n];
        band_lu(&mut ab, n, b, &mut piv).unwrap();
        band_solve(&ab, n, b, &piv, &mut x, 0);
        for (xi, ti) in x.iter().zip(&truth) {
            assert!((xi - ti).norm() < 1e-12 * 12.0, "{xi} vs {ti}");
        }
        // A zero column is reported.
        let mut zero = vec![ZERO; ld * n];
        assert_eq!(band_lu(&mut zero, n, b, &mut piv), Err(0));
    }
}
