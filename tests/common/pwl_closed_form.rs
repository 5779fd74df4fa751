//! The one-DOF piecewise-linear oscillator in closed form, as an oracle that shares no code with
//! the library: in each regime `ü + c u̇ + k u = c₀ + F cos Ωt` is solved exactly (the harmonic
//! particular solution plus the damped free motion), crossings of a threshold are found by
//! scanning the closed form and bisecting, and small systems are solved by Newton's method with
//! a difference Jacobian and Gaussian elimination. Nothing here calls `rotorfault`.

/// One regime: `ü + c u̇ + k u = c0 + F cos Ωt` (underdamped: `k > c²/4`).
#[derive(Clone, Copy, Debug)]
pub struct Regime {
    pub k: f64,
    pub c: f64,
    pub c0: f64,
}

/// The state `[u, u̇]` at `t0 + dt` from `(u0, v0)` at `t0`, exactly.
pub fn flow(r: Regime, force: f64, omega: f64, t0: f64, u0: f64, v0: f64, dt: f64) -> [f64; 2] {
    let d = (r.k - omega * omega).powi(2) + (r.c * omega).powi(2);
    let (x, y) = (force * (r.k - omega * omega) / d, force * r.c * omega / d);
    let up = |t: f64| r.c0 / r.k + x * (omega * t).cos() + y * (omega * t).sin();
    let vp = |t: f64| omega * (y * (omega * t).cos() - x * (omega * t).sin());
    let z = 0.5 * r.c;
    let wd = (r.k - z * z).sqrt();
    let a = u0 - up(t0);
    let b = (v0 - vp(t0) + z * a) / wd;
    let e = (-z * dt).exp();
    let (s, c) = (wd * dt).sin_cos();
    let uh = e * (a * c + b * s);
    let vh = e * ((b * wd - z * a) * c - (a * wd + z * b) * s);
    [up(t0 + dt) + uh, vp(t0 + dt) + vh]
}

/// The first `s` in `(0, s_max]` at which `u` returns to `threshold`, starting from
/// `(threshold, v0)` at `t0` (`v0 ≠ 0`): a scan of `n` steps, then bisection to round-off.
#[allow(clippy::too_many_arguments)]
pub fn first_return(
    r: Regime,
    force: f64,
    omega: f64,
    threshold: f64,
    t0: f64,
    v0: f64,
    s_max: f64,
    n: usize,
) -> Option<f64> {
    let side = v0.signum();
    let g = |s: f64| side * (flow(r, force, omega, t0, threshold, v0, s)[0] - threshold);
    let ds = s_max / n as f64;
    let mut a = 0.0;
    for i in 1..=n {
        let b = i as f64 * ds;
        if g(b) <= 0.0 {
            let (mut lo, mut hi) = (a, b);
            // From the start itself, `g(0) = 0`: bisect on (lo, hi] with g(lo) > 0 inside.
            if lo == 0.0 {
                lo = 1e-3 * ds;
                if g(lo) <= 0.0 {
                    return None;
                }
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if g(mid) > 0.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            return Some(0.5 * (lo + hi));
        }
        a = b;
    }
    None
}

/// Newton's method for `f(z) = 0`, difference Jacobian (relative step 1e-7), until
/// `max |f| < tol`.
pub fn newton<const N: usize>(
    f: impl Fn([f64; N]) -> [f64; N],
    mut z: [f64; N],
    tol: f64,
) -> Result<[f64; N], String> {
    for _ in 0..50 {
        let r = f(z);
        if r.iter().map(|x| x.abs()).fold(0.0, f64::max) < tol {
            return Ok(z);
        }
        let mut jac = [[0.0; N]; N];
        for j in 0..N {
            let h = 1e-7 * z[j].abs().max(1.0);
            let mut zp = z;
            zp[j] += h;
            let rp = f(zp);
            for i in 0..N {
                jac[i][j] = (rp[i] - r[i]) / h;
            }
        }
        let dz = solve(jac, r.map(|x| -x));
        for i in 0..N {
            z[i] += dz[i];
        }
    }
    Err(format!(
        "Newton did not converge: z = {z:?}, f = {:?}",
        f(z)
    ))
}

/// `A x = b` by Gaussian elimination with partial pivoting.
pub fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> [f64; N] {
    for c in 0..N {
        let p = (c..N)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for i in c + 1..N {
            let f = a[i][c] / a[c][c];
            for j in c..N {
                a[i][j] -= f * a[c][j];
            }
            b[i] -= f * b[c];
        }
    }
    let mut x = [0.0; N];
    for i in (0..N).rev() {
        let s: f64 = (i + 1..N).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x
}

/// The extremum (`max` or min) of `f` on `[a, b]` by golden section, 80 reductions.
pub fn golden(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, max: bool) -> f64 {
    let sign = if max { -1.0 } else { 1.0 };
    let f = |x: f64| sign * f(x);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..80 {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - g * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}
