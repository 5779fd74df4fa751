//! Event search of the exact propagator: branch-and-bound exclusion of crossings on a segment,
//! and root refinement by safeguarded Newton iteration (see the module documentation of
//! [`super`]).

use super::bases::{dist, fill_level, Bound, Pts};
use super::{ExactPropagator, Side, MAXDEPTH};
use crate::error::{Error, Result};
use crate::solve::modal_step::{advance_short, step_terms, SHORT_REACH};
use faer::c64;

/// A located crossing.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Root {
    pub t: f64,
    pub law: usize,
    pub bound: Bound,
    pub sd: f64,
    pub s: f64,
}

/// Scratch of the search: node start states, midpoints and level tables per depth.
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    pub start: Vec<Vec<c64>>,
    pub mid: Vec<Vec<c64>>,
    pub lev: Vec<super::bases::LevelTable>,
    pub end: Vec<c64>,
    pub root_z: Vec<c64>,
    pub x: Vec<f64>,
    pub xtmp: Vec<f64>,
    /// The accumulator of a switch's modal map (`transition`), 2 × the state length.
    pub acc: Vec<f64>,
    /// Modal states of the two candidate regimes at a threshold (regime choice).
    pub cand: [Vec<c64>; 2],
    pub touches: usize,
}

impl Scratch {
    pub fn new(nn: usize) -> Self {
        use super::bases::{LevelTable, ZERO};
        Scratch {
            start: vec![vec![ZERO; nn]; MAXDEPTH + 1],
            mid: vec![vec![ZERO; nn]; MAXDEPTH + 1],
            lev: (0..=MAXDEPTH).map(|_| LevelTable::empty(nn)).collect(),
            end: vec![ZERO; nn],
            root_z: vec![ZERO; nn],
            x: vec![0.0; nn],
            xtmp: vec![0.0; nn],
            acc: vec![0.0; 2 * nn],
            cand: [vec![ZERO; nn], vec![ZERO; nn]],
            touches: 0,
        }
    }
}

/// Largest `|λ δ|` of the Euler step that ends the event refinement.
const EULER_REACH: f64 = 1e-8;

/// Time over which `g0 + g1 τ − q τ²/2` stays positive (`g0 ≥ 0`).
fn reach(g0: f64, g1: f64, q: f64) -> f64 {
    if q <= 0.0 {
        return if g1 >= 0.0 { f64::INFINITY } else { g0 / -g1 };
    }
    let s = (g1 * g1 + 2.0 * q * g0).sqrt();
    if g1 <= 0.0 {
        let den = s - g1;
        if den > 0.0 {
            2.0 * g0 / den
        } else {
            0.0
        }
    } else {
        (g1 + s) / q
    }
}

enum Status {
    Excluded,
    CrossMono,
    Unknown,
}

pub(crate) struct Ctx<'a> {
    pub prop: &'a ExactPropagator,
    pub reg: usize,
    /// The segment has a precomputed length: its depth-`m` tables are `levels[reg][lev0 + m]`.
    pub full: bool,
    /// Index in `levels[reg]` of the segment's own length (when `full`).
    pub lev0: usize,
    pub seg: f64,
}

impl Ctx<'_> {
    /// The precomputed table of depth `m`, if the segment has one.
    fn table(&self, m: usize) -> Option<&super::bases::LevelTable> {
        if self.full {
            self.prop.levels[self.reg].get(self.lev0 + m)
        } else {
            None
        }
    }
}

/// True when no bound of regime `reg` can be crossed on a segment of length `h` that starts
/// at a sample (`fa`, no bound forced) and ends with `fb`, the curvature bound of the segment
/// being `fa.q · growth`: the exclusion test of [`search`] at its top node, alone.
pub(crate) fn excluded(
    prop: &ExactPropagator,
    reg: usize,
    growth: f64,
    fa: &Pts,
    fb: &Pts,
    h: f64,
) -> bool {
    for l in 0..prop.laws.len() {
        let q = fa[l].q * growth;
        let noise = prop.laws[l].noise;
        for b in prop.bounds(reg, l).into_iter().flatten() {
            let (da, dda) = dist(&fa[l], b.tau, b.side);
            let da = da.max(0.0);
            let (db, ddb) = dist(&fb[l], b.tau, b.side);
            if db < -noise || reach(da + noise, dda, q) + reach(db + noise, -ddb, q) < h {
                return false;
            }
        }
    }
    true
}

/// First crossing in `[a, a+h]` (node at depth `m`, start state in `sc.start[m]`). A distance
/// counts as crossed only when it is below minus the law's round-off size `ε_l`, and an
/// interval is excluded when `d > −ε_l` is shown on it: a motion that stays on a threshold to
/// round-off (at rest on a kink) is neither a crossing nor an unresolvable tangency.
#[allow(clippy::too_many_arguments)]
pub(crate) fn search(
    ctx: &Ctx,
    sc: &mut Scratch,
    m: usize,
    a: f64,
    h: f64,
    fa: Pts,
    fb: Pts,
    forced: Option<(usize, Side)>,
) -> Result<Option<Root>> {
    let prop = ctx.prop;
    // Level tables of a depth without a precomputed one were filled by the parent (or by
    // `step` for m = 0).
    let growth = ctx.table(m).map_or(sc.lev[m].growth, |t| t.growth);
    let mut n_open = 0;
    let mut mono: Option<(usize, Bound)> = None;
    let mut crossing: Option<(usize, Bound)> = None;
    for l in 0..prop.laws.len() {
        let q = fa[l].q * growth;
        let noise = prop.laws[l].noise;
        for b in prop.bounds(ctx.reg, l).into_iter().flatten() {
            let (mut da, dda) = dist(&fa[l], b.tau, b.side);
            if forced == Some((l, b.side)) || da < 0.0 {
                da = 0.0;
            }
            let (db, ddb) = dist(&fb[l], b.tau, b.side);
            let status = if db < -noise {
                if crossing.is_none() {
                    crossing = Some((l, b));
                }
                if dda.abs() > q * h {
                    Status::CrossMono
                } else {
                    Status::Unknown
                }
            } else if reach(da + noise, dda, q) + reach(db + noise, -ddb, q) >= h {
                Status::Excluded
            } else {
                Status::Unknown
            };
            match status {
                Status::Excluded => {}
                Status::CrossMono => {
                    n_open += 1;
                    mono = Some((l, b));
                }
                Status::Unknown => n_open += 1,
            }
        }
    }
    if n_open == 0 {
        return Ok(None);
    }
    if n_open == 1 {
        if let Some((l, b)) = mono {
            return refine(ctx, sc, m, a, h, l, b, &fa, &fb).map(Some);
        }
    }
    if h <= prop.tol_t || m >= MAXDEPTH {
        return match crossing {
            Some((l, b)) => refine(ctx, sc, m, a, h, l, b, &fa, &fb).map(Some),
            None => {
                sc.touches += 1;
                Ok(None)
            }
        };
    }
    // Halve: the midpoint state from the level-(m+1) table.
    let h2 = 0.5 * h;
    let rm = &prop.regimes[ctx.reg];
    let nk = rm.nk();
    if ctx.table(m + 1).is_none() {
        let len = ctx.seg / f64::powi(2.0, (m + 1) as i32);
        fill_level(&mut sc.lev[m + 1], rm, ctx.reg, len);
    }
    {
        let tab = ctx.table(m + 1).unwrap_or(&sc.lev[m + 1]);
        let (za, zm) = (&sc.start[m], &mut sc.mid[m]);
        for j in 0..nk {
            zm[j] = tab.e[j] * za[j] + tab.pb[j];
        }
    }
    let amid = a + h2;
    let fm = prop.eval(ctx.reg, &sc.mid[m], amid);
    {
        let (lo, hi) = sc.start.split_at_mut(m + 1);
        hi[0][..nk].copy_from_slice(&lo[m][..nk]);
    }
    if let Some(r) = search(ctx, sc, m + 1, a, h2, fa, fm, forced)? {
        return Ok(Some(r));
    }
    {
        let (za, zm) = (&mut sc.start[m + 1], &sc.mid[m]);
        za[..nk].copy_from_slice(&zm[..nk]);
    }
    search(ctx, sc, m + 1, amid, h2, fm, fb, None)
}

/// The root in `(0, h)` of the cubic Hermite interpolant of a distance with values `d0 > 0 > d1`
/// and rates `g0`, `g1` at the ends of `[0, h]`: Newton's method on the cubic, kept inside its
/// sign-change bracket by bisection.
fn hermite_root(d0: f64, g0: f64, d1: f64, g1: f64, h: f64) -> f64 {
    let (m0, m1) = (h * g0, h * g1);
    let p = |u: f64| {
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * d0
            + (u3 - 2.0 * u2 + u) * m0
            + (3.0 * u2 - 2.0 * u3) * d1
            + (u3 - u2) * m1
    };
    let dp = |u: f64| {
        let u2 = u * u;
        6.0 * (u2 - u) * (d0 - d1) + (3.0 * u2 - 4.0 * u + 1.0) * m0 + (3.0 * u2 - 2.0 * u) * m1
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let mut u = d0 / (d0 - d1);
    for _ in 0..60 {
        let v = p(u);
        if v >= 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        let next = u - v / dp(u);
        let next = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
        if (next - u).abs() <= 1e-15 || hi - lo <= 1e-15 {
            u = next;
            break;
        }
        u = next;
    }
    u * h
}

/// Evaluate the modal state at `a + tau` from the node start `start` into `out`, and return
/// `(s, ṡ)` of law `l`.
fn eval_at(ctx: &Ctx, start: &[c64], a: f64, tau: f64, l: usize, out: &mut [c64]) -> (f64, f64) {
    let rm = &ctx.prop.regimes[ctx.reg];
    let nk = rm.nk();
    for j in 0..nk {
        let (e, p) = step_terms(rm.lambda[j], rm.beta[j], rm.beta_per_lambda[j], tau);
        out[j] = e * start[j] + p;
    }
    let p = ctx.prop.eval(ctx.reg, out, a + tau);
    (p[l].s, p[l].sd)
}

/// Locate the root of the distance to bound `b` of law `l` in `[a, a+h]`, where it is
/// non-negative at `a` and negative at `a + h`: safeguarded Newton with the analytic
/// derivative, bisection when Newton leaves the bracket. The modal state at the root is left in
/// `sc.root_z`.
#[allow(clippy::too_many_arguments)]
fn refine(
    ctx: &Ctx,
    sc: &mut Scratch,
    m: usize,
    a: f64,
    h: f64,
    l: usize,
    b: Bound,
    fa: &Pts,
    fb: &Pts,
) -> Result<Root> {
    let prop = ctx.prop;
    let (tau_th, side) = (b.tau, b.side);
    let (da, _) = dist(&fa[l], tau_th, side);
    let (db, _) = dist(&fb[l], tau_th, side);
    // The level whose downward crossing is located. The search counts the start as inside when
    // `d(a) > −ε_l` or the bound was crossed (or touched) at `a` (`forced`), so a start on the
    // wrong side within round-off (`d(a) < 0`: just after a grazing touch or a sliding exit)
    // is inside too, and the crossing sought is a further drop by `ε_l`, to `d(a) − ε_l`.
    // Locating `d = 0` there returned `a` itself (the first trial point has d(a) < 0); locating
    // `−ε_l` returned it as soon as a touch had been located just below `−ε_l`: the same root,
    // touched again at the same instant, for ever (issue 10, two loose pedestals hovering
    // within 4e-17 m of δ1 after a sliding exit). From a start with `d(a) ≥ 0` — every
    // transversal crossing — the level is 0, as before.
    let level = if da < 0.0 {
        da - prop.laws[l].noise
    } else {
        0.0
    };
    let (da, db) = ((da - level).max(0.0), db - level);
    let (mut lo, mut hi) = (0.0f64, h);
    // Start from the root of the cubic Hermite interpolant of the distance on the node (its
    // values and rates at both ends are at hand): an error O(h⁴) instead of the secant's O(h²),
    // one or two Newton corrections fewer per switch. A start on the bound (da = 0) keeps the
    // secant start, 0.
    let (_, dda) = dist(&fa[l], tau_th, side);
    let (_, ddb) = dist(&fb[l], tau_th, side);
    let mut x = if da > 0.0 && da - db > 0.0 {
        hermite_root(da, dda, db, ddb, h)
    } else if da - db > 0.0 {
        h * da / (da - db)
    } else {
        0.5 * h
    };
    let tol = prop.tol_t;
    let mut last = (f64::NAN, f64::NAN);
    let rm = &prop.regimes[ctx.reg];
    // The instant (from `a`) whose state `sc.root_z` holds: a trial point this close to it
    // is reached by the short series from there ([`advance_short`]), without the 24
    // exponentials of an evaluation from the node's start (every Newton correction after
    // the first evaluation on the seed rig).
    let mut held: Option<f64> = None;
    for _ in 0..100 {
        let (s, sd) = match held {
            Some(xp) if (x - xp).abs() * rm.lambda_max <= SHORT_REACH => {
                advance_short(&rm.lambda, &rm.beta, &mut sc.root_z, x - xp);
                let p = prop.eval(ctx.reg, &sc.root_z, a + x);
                (p[l].s, p[l].sd)
            }
            _ => eval_at(ctx, &sc.start[m], a, x, l, &mut sc.root_z),
        };
        held = Some(x);
        let (d, dd) = match side {
            Side::Lower => (s - tau_th - level, sd),
            Side::Upper => (tau_th - s - level, -sd),
        };
        last = (s, sd);
        if d >= 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        if hi - lo <= tol {
            break;
        }
        let newton = x - d / dd;
        if newton.is_finite() && (newton - x).abs() <= 0.25 * tol {
            // Converged: the Newton point (kept inside the bracket), its state from the last
            // one by one Euler step `ζ + δ ζ̇` where the neglected `(λδ)²/2` of ζ is below
            // `EULER_REACH²/2` = 5e-17 for every mode (|δ| ≤ tol/4 ≈ 1e-14 s: modes up to
            // 1e6 rad/s), by the short series beyond.
            let next = newton.clamp(lo, hi);
            let delta = next - x;
            if delta.abs() * rm.lambda_max <= EULER_REACH {
                for j in 0..rm.nk() {
                    let z = sc.root_z[j];
                    sc.root_z[j] = z + (rm.lambda[j] * z + rm.beta[j]) * delta;
                }
            } else {
                advance_short(&rm.lambda, &rm.beta, &mut sc.root_z, delta);
            }
            x = next;
            let p = prop.eval(ctx.reg, &sc.root_z, a + x);
            last = (p[l].s, p[l].sd);
            break;
        }
        x = if newton > lo && newton < hi && newton.is_finite() {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    if !(last.0.is_finite() && last.1.is_finite()) {
        return Err(Error::numerical(format!(
            "{}: event location produced a non-finite value near t = {} s",
            prop.laws[l].name(),
            a + x
        )));
    }
    Ok(Root {
        t: a + x,
        law: l,
        bound: b,
        s: last.0,
        sd: last.1,
    })
}
