//! Dierckx's cubic smoothing spline (FITPACK `curfit`, iopt = 0), the curve ROSS fits to a
//! bearing coefficient tabulated at four or more frequencies
//! (`scipy.interpolate.UnivariateSpline(frequency, coefficient)`: degree k = 3, unit weights,
//! smoothing factor `s = m`, the number of points, extrapolated with the end polynomials).
//!
//! The spline `s(x)` is the solution of (Dierckx 1975; P. Dierckx, *Curve and Surface Fitting
//! with Splines*, Oxford 1993, ch. 5):
//!
//! ```text
//! minimise  η = Σ_j (jump of s⁽ᵏ⁾ at interior knot t_j)²
//! subject to  F = Σ_i (y_i − s(x_i))² ≤ s.
//! ```
//!
//! It is found in two parts, which this module follows step by step so that its knots and
//! its value are those of FITPACK (tests/model/ross_bearing_table.rs checks them against scipy):
//!
//! 1. Knots: start from no interior knot (the least-squares cubic); while the least-squares
//!    spline's residual `F(∞)` exceeds `s`, add knots at data points in the intervals of the
//!    largest residual (`fpknot`), the count growing with the observed decrease of `F`; at
//!    `m + k + 1` knots the least-squares spline interpolates and the knots are those of
//!    interpolation (`x_3 … x_{m−2}`, not-a-knot).
//! 2. Smoothing: if `F(∞) < s`, find `p` with `F(p) = s` (to 0.1 %) for the spline minimising
//!    `F + η/p`, by FITPACK's rational interpolation `fprati` on a bracket of `p`.
//!
//! Least squares go through Givens rotations of the banded observation matrix (`fpgivs`,
//! `fprota`, `fpback`), the B-splines through de Boor's recurrence (`fpbspl`), the jumps of
//! the k-th derivative through `fpdisc`.

const K: usize = 3;
const K1: usize = K + 1;
const K2: usize = K + 2;
const TOL: f64 = 1e-3;
const MAXIT: usize = 20;

/// A cubic spline in B-spline form: knots `t` (with 4-fold end knots) and coefficients.
#[derive(Debug, Clone)]
pub struct SmoothingSpline {
    t: Vec<f64>,
    c: Vec<f64>,
    /// Sum of squared residuals at the data.
    pub residual: f64,
}

/// Givens rotation that zeroes `piv` against `ww` (FITPACK `fpgivs`): returns `(cos, sin)`
/// and replaces `ww` by the norm.
fn givens(piv: f64, ww: &mut f64) -> (f64, f64) {
    let store = piv.abs();
    let dd = if store >= *ww {
        store * (1.0 + (*ww / piv).powi(2)).sqrt()
    } else {
        *ww * (1.0 + (piv / *ww).powi(2)).sqrt()
    };
    let r = (*ww / dd, piv / dd);
    *ww = dd;
    r
}

/// Applies a Givens rotation to `(a, b)` (FITPACK `fprota`).
fn rotate(cos: f64, sin: f64, a: &mut f64, b: &mut f64) {
    let (s1, s2) = (*a, *b);
    *b = cos * s2 + sin * s1;
    *a = cos * s1 - sin * s2;
}

/// The `k + 1` non-zero B-splines at `x`, `t[l] ≤ x < t[l+1]` (0-based `l`; de Boor's
/// recurrence, FITPACK `fpbspl`).
fn bsplines(t: &[f64], l: usize, x: f64) -> [f64; K1] {
    let mut h = [0.0; K1];
    h[0] = 1.0;
    for j in 1..=K {
        let hh = h;
        h[0] = 0.0;
        for i in 1..=j {
            let li = l + i;
            let lj = li - j;
            if t[li] == t[lj] {
                h[i] = 0.0;
                continue;
            }
            let f = hh[i - 1] / (t[li] - t[lj]);
            h[i - 1] += f * (t[li] - x);
            h[i] = f * (x - t[lj]);
        }
    }
    h
}

/// Back substitution for an upper-triangular banded matrix `a` (`n` rows, band `k`,
/// FITPACK `fpback`).
fn back(a: &[Vec<f64>], z: &[f64], n: usize, k: usize) -> Vec<f64> {
    let mut c = vec![0.0; n];
    c[n - 1] = z[n - 1] / a[n - 1][0];
    for i in (0..n - 1).rev() {
        let mut store = z[i];
        let i1 = (k - 1).min(n - 1 - i);
        for l in 1..=i1 {
            store -= c[i + l] * a[i][l];
        }
        c[i] = store / a[i][0];
    }
    c
}

/// Jumps of the k-th derivative of the B-splines at the interior knots, scaled as FITPACK
/// `fpdisc` does (by the mean interval, so that `p` does not depend on the unit of x).
fn jumps(t: &[f64], n: usize) -> Vec<[f64; K2]> {
    let nk1 = n - K1;
    let nrint = nk1 - K;
    let fac = nrint as f64 / (t[nk1] - t[K1 - 1]);
    let mut b = Vec::new();
    // 1-based l = k2..=nk1 in FITPACK; here t is 0-based, so t(l) is t[l-1].
    for l in K2..=nk1 {
        let mut h = [0.0; 2 * K1];
        for j in 1..=K1 {
            let lj = l + j;
            let lk = lj - K2;
            h[j - 1] = t[l - 1] - t[lk - 1];
            h[j + K1 - 1] = t[l - 1] - t[lj - 1];
        }
        let lmk = l - K1;
        let mut row = [0.0; K2];
        for (j, r) in row.iter_mut().enumerate() {
            let lp = lmk + j;
            let mut prod = h[j];
            for i in 1..=K {
                prod *= h[j + i] * fac;
            }
            let lk = lp + K1;
            *r = (t[lk - 1] - t[lp - 1]) / prod;
        }
        b.push(row);
    }
    b
}

/// FITPACK `fprati`: the zero of the rational `r(p) = (u p + v)/(p + w)` through three points,
/// and the update of the bracket `(p1, f1) … (p3, f3)` (`f1 > 0 > f3`).
fn rational(p1: &mut f64, f1: &mut f64, p2: f64, f2: f64, p3: &mut f64, f3: &mut f64) -> f64 {
    let p = if *p3 <= 0.0 {
        (*p1 * (*f1 - *f3) * f2 - p2 * (f2 - *f3) * *f1) / ((*f1 - f2) * *f3)
    } else {
        let h1 = *f1 * (f2 - *f3);
        let h2 = f2 * (*f3 - *f1);
        let h3 = *f3 * (*f1 - f2);
        -(*p1 * p2 * h3 + p2 * *p3 * h1 + *p3 * *p1 * h2) / (*p1 * h1 + p2 * h2 + *p3 * h3)
    };
    if f2 < 0.0 {
        *p3 = p2;
        *f3 = f2;
    } else {
        *p1 = p2;
        *f1 = f2;
    }
    p
}

/// The least-squares spline on knots `t[..n]`: the triangularised observation matrix, the
/// rotated right-hand side, the B-spline values at each datum and the residual `F(∞)`.
struct LeastSquares {
    a: Vec<Vec<f64>>,
    z: Vec<f64>,
    q: Vec<[f64; K1]>,
    fp: f64,
}

fn least_squares(x: &[f64], y: &[f64], t: &[f64], n: usize) -> LeastSquares {
    let nk1 = n - K1;
    let mut a = vec![vec![0.0; K2]; nk1];
    let mut z = vec![0.0; nk1];
    let mut q = Vec::with_capacity(x.len());
    let mut fp = 0.0;
    let mut l = K1; // 1-based: t(l) <= x < t(l+1)
    for (&xi, &yv) in x.iter().zip(y) {
        let mut yi = yv;
        while !(xi < t[l] || l == nk1) {
            l += 1;
        }
        let mut h = bsplines(t, l - 1, xi);
        q.push(h);
        for i in 0..K1 {
            let j = l - K1 + i; // 0-based row of the i-th non-zero B-spline
            let piv = h[i];
            if piv != 0.0 {
                let (cos, sin) = givens(piv, &mut a[j][0]);
                rotate(cos, sin, &mut yi, &mut z[j]);
                if i == K {
                    break;
                }
                for (i2, i1) in (i + 1..K1).enumerate() {
                    let mut hv = h[i1];
                    rotate(cos, sin, &mut hv, &mut a[j][i2 + 1]);
                    h[i1] = hv;
                }
            }
        }
        fp += yi * yi;
    }
    LeastSquares { a, z, q, fp }
}

/// The spline's values at the data, from the B-spline values `q` of the data.
fn values_at_data(x: &[f64], t: &[f64], c: &[f64], q: &[[f64; K1]], nk1: usize) -> Vec<f64> {
    let mut l = K2; // 1-based, as in fpcurf's residual loops
    x.iter()
        .zip(q)
        .map(|(&xi, qi)| {
            if !(xi < t[l - 1] || l > nk1) {
                l += 1;
            }
            let l0 = l - K2;
            (0..K1).map(|j| c[l0 + j] * qi[j]).sum()
        })
        .collect()
}

/// FITPACK `fpknot`: one more knot, at the middle datum of the interval of largest
/// residual that still holds a datum. `nrdata[j]` counts the data strictly inside interval
/// `j`, `fpint[j]` its share of the residual.
fn add_knot(x: &[f64], t: &mut Vec<f64>, fpint: &mut Vec<f64>, nrdata: &mut Vec<usize>) {
    let nrint = nrdata.len();
    let mut fpmax = 0.0;
    let (mut number, mut maxpt, mut maxbeg) = (0, 0, 0);
    let mut jbegin = 0; // 0-based index of the datum at the interval's left end
    for j in 0..nrint {
        let jpoint = nrdata[j];
        if !(fpmax >= fpint[j] || jpoint == 0) {
            fpmax = fpint[j];
            number = j;
            maxpt = jpoint;
            maxbeg = jbegin;
        }
        jbegin += jpoint + 1;
    }
    let ihalf = maxpt / 2 + 1;
    let nrx = maxbeg + ihalf;
    let (am, left, right) = (maxpt as f64, ihalf - 1, maxpt - ihalf);
    nrdata[number] = left;
    nrdata.insert(number + 1, right);
    fpint[number] = fpmax * left as f64 / am;
    fpint.insert(number + 1, fpmax * right as f64 / am);
    // The new interior knot goes after the `number`-th interval's left knot.
    t.insert(K1 + number, x[nrx]);
}

impl SmoothingSpline {
    /// The spline of `y` over strictly increasing `x` (at least 4 points) with smoothing `s`.
    pub fn fit(x: &[f64], y: &[f64], s: f64) -> SmoothingSpline {
        let m = x.len();
        assert!(m > K && y.len() == m, "smoothing spline: at least 4 points");
        let (xb, xe) = (x[0], x[m - 1]);
        let acc = TOL * s;
        let nmin = 2 * K1;
        let nmax = m + K1;
        // Interior knots only; the 4-fold ends are added by `full`.
        let mut interior: Vec<f64> = Vec::new();
        let full = |interior: &[f64]| -> Vec<f64> {
            let mut t = vec![xb; K1];
            t.extend_from_slice(interior);
            t.extend(std::iter::repeat_n(xe, K1));
            t
        };
        let mut nrdata = vec![m - 2];
        let mut fpint = vec![0.0];
        let (mut fp0, mut fpold, mut nplus) = (0.0, 0.0, 0usize);
        let mut first = true;
        loop {
            let t = full(&interior);
            let n = t.len();
            let nk1 = n - K1;
            let ls = least_squares(x, y, &t, n);
            let c = back(&ls.a, &ls.z, nk1, K1);
            let fp = ls.fp;
            if n == nmin {
                fp0 = fp;
            }
            let fpms = fp - s;
            if fpms.abs() < acc || (fpms >= 0.0 && n == nmax) {
                return SmoothingSpline { t, c, residual: fp };
            }
            if fpms < 0.0 && n == nmin {
                // The least-squares cubic already meets s (FITPACK's ier = -2).
                return SmoothingSpline { t, c, residual: fp };
            }
            if fpms < 0.0 {
                return Self::smooth(x, y, s, t, ls, fp0, fpms);
            }
            // More knots: how many, from the decrease of F so far (fpcurf's heuristic).
            if first {
                nplus = 1;
                first = false;
            } else {
                let mut npl1 = nplus * 2;
                if fpold - fp > acc {
                    npl1 = (nplus as f64 * fpms / (fpold - fp)) as usize;
                }
                nplus = (nplus * 2).min(npl1.max(nplus / 2).max(1));
            }
            fpold = fp;
            // The residual of each knot interval, shared half-half at a datum on a knot.
            let v = values_at_data(x, &t, &c, &ls.q, nk1);
            let nrint = n - nmin + 1;
            let mut fpart = 0.0;
            let mut i = 0;
            let mut l = K2;
            fpint = vec![0.0; nrint];
            for it in 0..m {
                let mut new = false;
                if !(x[it] < t[l - 1] || l > nk1) {
                    new = true;
                    l += 1;
                }
                let term = (v[it] - y[it]).powi(2);
                fpart += term;
                if new {
                    let store = term * 0.5;
                    fpint[i] = fpart - store;
                    i += 1;
                    fpart = store;
                }
            }
            fpint[nrint - 1] = fpart;
            let mut tt = t;
            for _ in 0..nplus {
                add_knot(x, &mut tt, &mut fpint, &mut nrdata);
                if tt.len() == nmax {
                    // As for interpolation: interior knots at x_3 … x_{m−2} (1-based).
                    tt = full(&x[2..m - 2]);
                    break;
                }
            }
            interior = tt[K1..tt.len() - K1].to_vec();
        }
    }

    /// Part 2 of `fpcurf`: the `p` with `F(p) = s` on the knots `t`.
    fn smooth(
        x: &[f64],
        y: &[f64],
        s: f64,
        t: Vec<f64>,
        ls: LeastSquares,
        fp0: f64,
        fpms0: f64,
    ) -> SmoothingSpline {
        const CON1: f64 = 0.1;
        const CON9: f64 = 0.9;
        const CON4: f64 = 0.04;
        let acc = TOL * s;
        let n = t.len();
        let nk1 = n - K1;
        let n8 = n - 2 * K1;
        let b = jumps(&t, n);
        let (mut p1, mut f1, mut p3, mut f3) = (0.0, fp0 - s, -1.0, fpms0);
        let mut p = nk1 as f64 / ls.a.iter().map(|r| r[0]).sum::<f64>();
        let (mut ich1, mut ich3) = (false, false);
        let mut last;
        let mut iter = 1;
        loop {
            let pinv = 1.0 / p;
            let mut c = ls.z.clone();
            let mut g: Vec<Vec<f64>> =
                ls.a.iter()
                    .map(|r| {
                        let mut g = r.clone();
                        g[K2 - 1] = 0.0;
                        g
                    })
                    .collect();
            for (it, brow) in b.iter().enumerate().take(n8) {
                let mut h = brow.map(|v| v * pinv);
                let mut yi = 0.0;
                for j in it..nk1 {
                    let piv = h[0];
                    let (cos, sin) = givens(piv, &mut g[j][0]);
                    rotate(cos, sin, &mut yi, &mut c[j]);
                    if j == nk1 - 1 {
                        break;
                    }
                    let i2 = if j + 1 > n8 { nk1 - 1 - j } else { K1 };
                    for i in 0..i2 {
                        let mut hv = h[i + 1];
                        rotate(cos, sin, &mut hv, &mut g[j][i + 1]);
                        h[i] = hv;
                    }
                    h[i2] = 0.0;
                }
            }
            let coef = back(&g, &c, nk1, K2);
            let v = values_at_data(x, &t, &coef, &ls.q, nk1);
            let fp: f64 = v.iter().zip(y).map(|(a, b)| (a - b).powi(2)).sum();
            last = SmoothingSpline {
                t: t.clone(),
                c: coef,
                residual: fp,
            };
            let fpms = fp - s;
            if fpms.abs() < acc || iter == MAXIT {
                return last;
            }
            let (p2, f2) = (p, fpms);
            iter += 1;
            if !ich3 {
                if f2 - f3 <= acc {
                    // The initial p is too large.
                    p3 = p2;
                    f3 = f2;
                    p *= CON4;
                    if p <= p1 {
                        p = p1 * CON9 + p2 * CON1;
                    }
                    continue;
                }
                if f2 < 0.0 {
                    ich3 = true;
                }
            }
            if !ich1 {
                if f1 - f2 <= acc {
                    // The initial p is too small.
                    p1 = p2;
                    f1 = f2;
                    p /= CON4;
                    if p3 >= 0.0 && p >= p3 {
                        p = p2 * CON1 + p3 * CON9;
                    }
                    continue;
                }
                if f2 > 0.0 {
                    ich1 = true;
                }
            }
            if f2 >= f1 || f2 <= f3 {
                // Not the expected monotone behaviour (FITPACK's ier = 2): keep this spline.
                return last;
            }
            p = rational(&mut p1, &mut f1, p2, f2, &mut p3, &mut f3);
        }
    }

    /// Value at `x`, extrapolated with the end polynomials (FITPACK `splev`, ext = 0).
    pub fn at(&self, x: f64) -> f64 {
        let t = &self.t;
        let nk1 = t.len() - K1;
        // 1-based interval l with t(l) <= x < t(l+1), clamped to k1..=nk1.
        let mut l = K1;
        while !(x < t[l] || l == nk1) {
            l += 1;
        }
        let h = bsplines(t, l - 1, x);
        let l0 = l - K1;
        (0..K1).map(|j| self.c[l0 + j] * h[j]).sum()
    }

    /// The distinct knots, ends included (scipy's `get_knots`).
    pub fn knots(&self) -> Vec<f64> {
        let mut k: Vec<f64> = self.t[K..self.t.len() - K].to_vec();
        k.dedup();
        k
    }
}
