//! Sparse products and banded factorisations for the Radau stepper.
//!
//! The finite-element matrices of a rotor are banded (each beam node couples to its two
//! neighbours), with a few off-band couplings from pedestals, bearings and force elements; the
//! stepper's work per step is nine products with `M, C, K` and three solves with the Newton
//! matrices `E = M + hλC̃ + h²λ²K̃`. Stored dense, each product costs `n²` and each solve `n²`
//! (complex: four times that) at `n = 105`; here:
//!
//! * [`Op`] multiplies by a matrix stored in compressed rows when it is sparse (cost `nnz`),
//!   dense otherwise (a reduced model's modal matrices);
//! * [`BandLayout`] is a reverse Cuthill–McKee ordering of the union of every pattern the
//!   Newton matrix can take (`M, C, K, G` and each element's DOF block), and its bandwidths;
//! * [`BandLu`] is Gaussian elimination with partial (row) pivoting on the permuted band, as
//!   LAPACK's `gbtrf`/`gbtrs` (Golub & Van Loan, *Matrix Computations*, 4th ed., §4.3.5): the
//!   row interchanges widen the upper band from `ku` to `ku + kl`, so the factors cost
//!   `n·kl·(kl + ku)` and a solve `n·(2kl + ku)`, against `n³/3` and `n²` dense.
//!
//! The elimination is the same algorithm as the dense partial-pivoting LU on the permuted
//! matrix restricted to where its entries can be non-zero; `tests/solver/implicit_band.rs` compares
//! the two on random banded matrices.

use faer::{c64, Mat};
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Sub};

/// A scalar the band factorisation runs on (`f64` or `c64`).
pub trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    fn zero() -> Self;
    /// A magnitude for pivoting (`|re| + |im|`, as LAPACK's `cabs1`).
    fn mag(self) -> f64;
}
impl Scalar for f64 {
    fn zero() -> Self {
        0.0
    }
    fn mag(self) -> f64 {
        self.abs()
    }
}
impl Scalar for c64 {
    fn zero() -> Self {
        c64::new(0.0, 0.0)
    }
    fn mag(self) -> f64 {
        self.re.abs() + self.im.abs()
    }
}

/// A real matrix for products `out += α A x`: compressed rows when sparse, dense otherwise.
#[derive(Debug, Clone)]
pub enum Op {
    Dense(Mat<f64>),
    Sparse {
        ptr: Vec<usize>,
        idx: Vec<usize>,
        val: Vec<f64>,
    },
}

impl Op {
    /// Compressed rows when at most a quarter of the entries are non-zero (below that the
    /// indirect addressing costs less than the zeros it skips).
    pub fn new(a: &Mat<f64>) -> Self {
        let (n, m) = (a.nrows(), a.ncols());
        let nnz = (0..m)
            .map(|j| (0..n).filter(|&i| a[(i, j)] != 0.0).count())
            .sum::<usize>();
        if 4 * nnz > n * m {
            return Op::Dense(a.clone());
        }
        let mut ptr = Vec::with_capacity(n + 1);
        let (mut idx, mut val) = (Vec::with_capacity(nnz), Vec::with_capacity(nnz));
        ptr.push(0);
        for i in 0..n {
            for j in 0..m {
                if a[(i, j)] != 0.0 {
                    idx.push(j);
                    val.push(a[(i, j)]);
                }
            }
            ptr.push(idx.len());
        }
        Op::Sparse { ptr, idx, val }
    }

    /// `out += alpha · A x`.
    pub fn mul_add(&self, x: &[f64], alpha: f64, out: &mut [f64]) {
        match self {
            Op::Dense(a) => crate::solve::implicit::stepper::gemv_add(a, x, alpha, out),
            Op::Sparse { ptr, idx, val } => {
                for (i, o) in out.iter_mut().enumerate() {
                    let r = ptr[i]..ptr[i + 1];
                    let s: f64 = idx[r.clone()]
                        .iter()
                        .zip(&val[r])
                        .map(|(&j, &a)| a * x[j])
                        .sum();
                    *o += alpha * s;
                }
            }
        }
    }
}

/// Ordering and bandwidths of the Newton matrices: row/column `k` of the permuted matrix is
/// `perm[k]` of the original; `kl` (`ku`) bounds the sub- (super-) diagonals of the permuted
/// pattern.
#[derive(Debug, Clone)]
pub struct BandLayout {
    pub n: usize,
    pub kl: usize,
    pub ku: usize,
    pub perm: Vec<usize>,
    /// `inv[perm[k]] = k`.
    pub inv: Vec<usize>,
    /// The symmetric pattern the layout was made for (`pattern[i·n + j]`).
    pattern: Vec<bool>,
}

impl BandLayout {
    /// Reverse Cuthill–McKee (George & Liu, *Computer Solution of Large Sparse Positive
    /// Definite Systems*, 1981, §4.3) on the symmetrised pattern, each component started at a
    /// vertex of least degree. `None` when the band would not save work (`2kl + ku` above
    /// `n/3`: the dense factorisation is then as cheap, and better blocked).
    pub fn new(n: usize, pattern: Vec<bool>) -> Option<Self> {
        let mut sym = pattern;
        for i in 0..n {
            sym[i * n + i] = true;
            for j in 0..i {
                let s = sym[i * n + j] || sym[j * n + i];
                sym[i * n + j] = s;
                sym[j * n + i] = s;
            }
        }
        let adj: Vec<Vec<usize>> = (0..n)
            .map(|i| (0..n).filter(|&j| j != i && sym[i * n + j]).collect())
            .collect();
        let mut order = Vec::with_capacity(n);
        let mut seen = vec![false; n];
        while order.len() < n {
            let start = (0..n)
                .filter(|&i| !seen[i])
                .min_by_key(|&i| (adj[i].len(), i))
                .unwrap();
            seen[start] = true;
            let mut head = order.len();
            order.push(start);
            while head < order.len() {
                let v = order[head];
                head += 1;
                let mut next: Vec<usize> = adj[v].iter().copied().filter(|&w| !seen[w]).collect();
                next.sort_by_key(|&w| (adj[w].len(), w));
                for w in next {
                    seen[w] = true;
                    order.push(w);
                }
            }
        }
        order.reverse();
        // The model's own numbering is kept when its band is as narrow (an FE rotor numbered
        // node by node already is banded).
        let bands = |order: &[usize]| {
            let mut inv = vec![0; n];
            for (k, &i) in order.iter().enumerate() {
                inv[i] = k;
            }
            let (mut kl, mut ku) = (0, 0);
            for i in 0..n {
                for j in 0..n {
                    if sym[i * n + j] {
                        let (a, b) = (inv[i], inv[j]);
                        if a > b {
                            kl = kl.max(a - b);
                        } else {
                            ku = ku.max(b - a);
                        }
                    }
                }
            }
            (kl, ku, inv)
        };
        let natural: Vec<usize> = (0..n).collect();
        let (mut kl, mut ku, mut inv) = bands(&order);
        let (nkl, nku, ninv) = bands(&natural);
        if 2 * nkl + nku <= 2 * kl + ku {
            (kl, ku, inv, order) = (nkl, nku, ninv, natural);
        }
        if 3 * (2 * kl + ku + 1) > n {
            return None;
        }
        Some(BandLayout {
            n,
            kl,
            ku,
            perm: order,
            inv,
            pattern: sym,
        })
    }

    /// True when the dense matrix `a` has no non-zero outside the pattern of the layout.
    pub fn covers(&self, a: &Mat<f64>) -> bool {
        let n = self.n;
        (0..n).all(|j| (0..n).all(|i| self.pattern[i * n + j] || a[(i, j)] == 0.0))
    }

    /// Width of a stored row: `kl` below the diagonal, `ku + kl` above (pivoting fill).
    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }
}

/// A band LU factorisation `P E Pᵀ = Π L U` (see the module documentation).
#[derive(Debug)]
pub struct BandLu<T> {
    lay: std::rc::Rc<BandLayout>,
    /// Rows of the permuted matrix, then of `U`: entry `(i, j)` at `i·w + (j + kl − i)`.
    a: Vec<T>,
    /// Multipliers of elimination step `k` for rows `k+1..=k+kl`: `l[k·kl + r − k − 1]`.
    l: Vec<T>,
    piv: Vec<usize>,
    work: RefCell<Vec<T>>,
}

impl<T: Scalar> BandLu<T> {
    /// Factorise the matrix whose entry `(i, j)` (original numbering) is `entry(i, j)`, read
    /// only inside the layout's band.
    pub fn new(lay: std::rc::Rc<BandLayout>, entry: impl Fn(usize, usize) -> T) -> Self {
        let (n, kl, ku, w) = (lay.n, lay.kl, lay.ku, lay.width());
        let mut a = vec![T::zero(); n * w];
        for i in 0..n {
            let lo = i.saturating_sub(kl);
            let hi = (i + ku).min(n - 1);
            for j in lo..=hi {
                a[i * w + (j + kl - i)] = entry(lay.perm[i], lay.perm[j]);
            }
        }
        let mut l = vec![T::zero(); n * kl];
        let mut piv = vec![0; n];
        for k in 0..n {
            let last = (k + kl).min(n - 1);
            let cols = (k + ku + kl).min(n - 1);
            let at = |i: usize, j: usize| i * w + (j + kl - i);
            let p = (k..=last)
                .max_by(|&x, &y| a[at(x, k)].mag().total_cmp(&a[at(y, k)].mag()))
                .unwrap();
            piv[k] = p;
            if p != k {
                for j in k..=cols {
                    a.swap(at(k, j), at(p, j));
                }
            }
            let d = a[at(k, k)];
            for r in k + 1..=last {
                let m = a[at(r, k)] / d;
                l[k * kl + r - k - 1] = m;
                a[at(r, k)] = T::zero();
                for j in k + 1..=cols {
                    let x = a[at(k, j)];
                    a[at(r, j)] = a[at(r, j)] - m * x;
                }
            }
        }
        BandLu {
            work: RefCell::new(vec![T::zero(); n]),
            lay,
            a,
            l,
            piv,
        }
    }

    /// Solve `E x = b` in place (original numbering).
    pub fn solve_in_place(&self, b: &mut [T]) {
        let lay = &*self.lay;
        let (n, kl, w) = (lay.n, lay.kl, lay.width());
        let mut work = self.work.borrow_mut();
        let y = &mut work[..n];
        for (yk, &p) in y.iter_mut().zip(&lay.perm) {
            *yk = b[p];
        }
        // Forward: the interchanges and multipliers of each elimination step in turn.
        for k in 0..n {
            let p = self.piv[k];
            if p != k {
                y.swap(k, p);
            }
            let yk = y[k];
            let (_, below) = y.split_at_mut(k + 1);
            let cnt = kl.min(below.len());
            for (yr, &m) in below[..cnt].iter_mut().zip(&self.l[k * kl..k * kl + cnt]) {
                *yr = *yr - m * yk;
            }
        }
        // Backward with the rows of U (diagonal at offset kl, kl + ku entries to its right).
        let reach = lay.ku + kl;
        for k in (0..n).rev() {
            let row = &self.a[k * w + kl..(k + 1) * w];
            let (head, tail) = y.split_at_mut(k + 1);
            let cnt = reach.min(tail.len());
            let mut s = head[k];
            for (&u, &x) in row[1..=cnt].iter().zip(&tail[..cnt]) {
                s = s - u * x;
            }
            head[k] = s / row[0];
        }
        for (yk, &p) in y.iter().zip(&lay.perm) {
            b[p] = *yk;
        }
    }
}
