//! Analysis of a Poincaré sequence: once-per-revolution samples `p_0, p_1, …, p_{N−1}` of a point
//! in a `d`-dimensional section (e.g. `(y, z)` of a node, or `(y, ẏ)`).
//!
//! # Tolerance
//! Two points are *the same* when their Euclidean distance is at most
//! `tol = rel_tol · scale`, where `scale` is a length of the motion:
//! * [`PoincareOptions::scale`] when the caller gives it — **pass the orbit's size** (e.g. the
//!   larger peak-to-peak amplitude of the continuous time history), which is the only scale
//!   that is meaningful for a P1 motion whose section is a single point;
//! * otherwise `max(D, R)`, with `D` the diagonal of the points' bounding box and `R` the root mean
//!   square of `|p_k|` (their distance from the origin of the coordinates, i.e. from the
//!   undeformed position). For a P1 motion `D ≈ 0` and `R` is the distance of the section point
//!   from the origin; this is the orbit radius when the coordinates are measured from the static
//!   equilibrium, but can be much larger when they include a static offset (gravity sag), making
//!   the tolerance loose. Hence: give `scale`.
//!
//! # Period
//! The period is the smallest `n ≤ max_period` with at least [`MIN_REPEATS`] repetitions in the
//! record (`N ≥ MIN_REPEATS · n`) such that, over the last `W = max(N/2, MIN_REPEATS·n)` samples,
//!
//! ```text
//! r_n = max_{N−W ≤ k < N−n} |p_{k+n} − p_k| ≤ tol          (recurrence residual)
//! ```
//!
//! The recurrence is then followed back to where it first holds (`settled_from`): an initial
//! transient the caller did not discard is excluded; `distinct` counts the window `W` (the
//! start of the settled part may still be up to `tol/(1−|μ|)` from the orbit).
//! The period must also pass a drift check: the orbit points must not move between the two
//! halves of the settled part (a slow drift per revolution below `tol` passes the first test):
//!
//! ```text
//! class drift = max_j |mean_{first half}(p_k : k ≡ j mod n) − mean_{second half}(…)| ≤ tol,
//! ```
//!
//! the halves of the settled part each holding a whole number of periods. A candidate that recurs but drifts (the
//! signature of a slow transient near a bifurcation, e.g. a decaying flip that looks like P2)
//! is reported as [`PoincareAnalysis::candidate_period`] with `drifting = true`, not as a period.
//!
//! # Transient indicator (non-periodic records)
//! With `c_A, c_B` the centroids of the first and second halves and `s_A, s_B` their root mean
//! square distances from their own centroid:
//! `centroid_shift = |c_B − c_A| / scale` and `spread_ratio = s_B / s_A`. A stationary motion
//! (periodic, quasi-periodic, chaotic) has `centroid_shift → 0` (as 1/N or 1/√N) and
//! `spread_ratio → 1`; a sequence converging to (or diverging from) an orbit has neither.
//! A difference between halves is only a drift when it is a **trend**: splitting the record into
//! quarters `Q1..Q4`, the quarter centroids approach the last one monotonically
//! (`|c_1 − c_4| > |c_2 − c_4| > |c_3 − c_4|`, `centroid_trend`), or the quarter spreads change
//! monotonically (`spread_trend`). A short record of a high-period or chaotic motion has
//! halves that differ by sampling alone, without a trend. `drifting` is set when
//! (`centroid_shift > DRIFT_TOL` and `centroid_trend`) or (`spread_ratio` outside
//! `[1/SPREAD_RATIO_TOL, SPREAD_RATIO_TOL]` and `spread_trend`).
//!
//! # Closed-curve test (quasi-periodic evidence)
//! On the first two coordinates, with at least [`MIN_CURVE_POINTS`] distinct points: order the
//! points by their angle around the centroid, and let `d_i` be the distances between consecutive
//! points in that order (closing the loop). Points on a closed star-shaped curve give short, even
//! steps (for an irrational rotation on an invariant circle the gaps take at most three values,
//! the three-distance theorem); a cloud gives radial jumps. Closed when
//! `gap_ratio = max d / median d ≤ MAX_GAP_RATIO` and
//! `length_ratio = Σ d / (π · D₂) ≤ MAX_LENGTH_RATIO` (`D₂` the 2-D bounding-box diagonal;
//! a convex curve has `length_ratio ≤ 1`, a cloud of `N` points roughly `N / 27`).
//! A curve that is not star-shaped about its centroid, or a torus section made of several
//! curves (a "P2 torus"), fails the test: the verdict then rests on other evidence.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Default relative tolerance: points closer than 10⁻⁴ of the orbit size are one point. It lies
/// far above the solvers' error (exact propagator ~10⁻¹², Newmark's map of a periodic orbit is
/// itself exactly periodic) and far below what a plot resolves (~10⁻³ of its width), so a
/// period is only claimed once the transient has decayed to invisibility.
pub const DEFAULT_REL_TOL: f64 = 1e-4;

/// Default largest period searched. The seed reports periods up to 16 (Table 4); 64 leaves room
/// for the next doublings while the search stays cheap (O(N · max_period)).
pub const DEFAULT_MAX_PERIOD: usize = 64;

/// A period `n` is only claimed if the record holds at least this many periods: two independent
/// recurrence checks per orbit point, and each half of the record holds a whole period for the
/// drift check.
pub const MIN_REPEATS: usize = 3;

/// Largest `centroid_shift` (relative to `scale`) of a stationary non-periodic sequence. Chaotic
/// records of ~10³ points have centroid fluctuations ~σ/√(N/2) ≈ 0.01 of the orbit size;
/// quasi-periodic ones ~1/N. Five times the chaotic fluctuation is called drift.
pub const DRIFT_TOL: f64 = 0.05;

/// Largest ratio (either way) of the point spreads of the two halves of a stationary
/// non-periodic sequence. Chaotic records of ~10³ points vary by a few percent; a sequence
/// converging with a multiplier of modulus ρ changes its spread by ρ^{N/2}, far more.
pub const SPREAD_RATIO_TOL: f64 = 1.25;

/// Counting distinct points stops here (the count is then a lower bound): beyond it the set is
/// "many points" for every purpose, and clustering costs O(N · count).
pub const MAX_DISTINCT: usize = 1000;

/// Fewest distinct points for the closed-curve test: a cloud of N points has
/// `length_ratio ≈ N / 27`, which must clear [`MAX_LENGTH_RATIO`] with margin.
pub const MIN_CURVE_POINTS: usize = 200;

/// Largest `max gap / median gap` along a closed curve. An invariant circle of an irrational
/// rotation has gap ratios ≤ φ² ≈ 2.6 (three-distance theorem); a non-uniform point density along
/// an ellipse adds a factor of a few. A missing arc (points on an open curve) exceeds it.
pub const MAX_GAP_RATIO: f64 = 10.0;

/// Largest path length, in units of π × bounding-box diagonal, of a closed curve: 1 for a convex
/// curve, a few for a wavy star-shaped one; a cloud gives ~N/27.
pub const MAX_LENGTH_RATIO: f64 = 4.0;

/// Options of [`analyse`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PoincareOptions {
    /// Relative tolerance (default [`DEFAULT_REL_TOL`]).
    pub rel_tol: f64,
    /// Length that makes the tolerance absolute (default `None`: derived from the points, see the
    /// module documentation; give the orbit size).
    pub scale: Option<f64>,
    /// Largest period searched (default [`DEFAULT_MAX_PERIOD`]).
    pub max_period: usize,
}

impl Default for PoincareOptions {
    fn default() -> Self {
        Self {
            rel_tol: DEFAULT_REL_TOL,
            scale: None,
            max_period: DEFAULT_MAX_PERIOD,
        }
    }
}

/// Result of the closed-curve test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveTest {
    /// Largest over median step between angle-ordered points.
    pub gap_ratio: f64,
    /// Path length over π × bounding-box diagonal.
    pub length_ratio: f64,
    /// Both ratios within their limits.
    pub closed: bool,
}

/// What a Poincaré sequence says, with the numbers behind it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoincareAnalysis {
    /// Number of points analysed.
    pub n_samples: usize,
    /// Dimension of each point.
    pub dim: usize,
    /// Length the tolerance is relative to.
    pub scale: f64,
    /// Relative tolerance used.
    pub rel_tol: f64,
    /// Distinct points (greedy clusters of radius `tol`) of the recurrence window (the whole
    /// record without a candidate period); a lower bound if `distinct_capped`.
    pub distinct: usize,
    /// The count reached [`MAX_DISTINCT`].
    pub distinct_capped: bool,
    /// The detected period: recurs within tolerance and does not drift.
    pub period: Option<usize>,
    /// The smallest `n` whose recurrence residual is within tolerance (even if drifting).
    pub candidate_period: Option<usize>,
    /// First sample of the settled part: from here on `|p_{k+n} − p_k| ≤ tol` for the candidate
    /// period (0 without a candidate).
    pub settled_from: usize,
    /// Largest period searched: `min(max_period, n_samples / MIN_REPEATS)`.
    pub max_period_searched: usize,
    /// The `n` of least recurrence residual among those searched (the candidate if any).
    pub best_n: usize,
    /// Recurrence residual `r_n / scale` of `best_n`.
    pub recurrence_residual: f64,
    /// Class drift of `best_n`, relative to `scale`.
    pub class_drift: f64,
    /// Distance between the centroids of the two halves, relative to `scale`.
    pub centroid_shift: f64,
    /// Spread of the second half over spread of the first.
    pub spread_ratio: f64,
    /// The quarter centroids approach the last quarter's monotonically.
    pub centroid_trend: bool,
    /// The quarter spreads change monotonically.
    pub spread_trend: bool,
    /// The sequence is still changing (see the module documentation).
    pub drifting: bool,
    /// Closed-curve test (needs `dim ≥ 2` and [`MIN_CURVE_POINTS`] distinct points).
    pub curve: Option<CurveTest>,
    /// The last `period` points (the orbit's section points) when a period is detected.
    pub orbit_points: Vec<Vec<f64>>,
}

fn dist<P: AsRef<[f64]>>(a: &P, b: &P) -> f64 {
    a.as_ref()
        .iter()
        .zip(b.as_ref())
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

fn dist_slice(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Centroid and RMS distance to it of `points[range]`.
fn centroid_spread<P: AsRef<[f64]>>(points: &[P], dim: usize) -> (Vec<f64>, f64) {
    let mut c = vec![0.0; dim];
    for p in points {
        for (ci, x) in c.iter_mut().zip(p.as_ref()) {
            *ci += x;
        }
    }
    let n = points.len().max(1) as f64;
    c.iter_mut().for_each(|ci| *ci /= n);
    let s2 = points
        .iter()
        .map(|p| {
            let d = dist_slice(p.as_ref(), &c);
            d * d
        })
        .sum::<f64>()
        / n;
    (c, s2.sqrt())
}

/// The once-per-revolution section of a record sampled `spr` times per revolution whose last
/// sample of each revolution sits on the keyphasor (φ = 2πk): `(y, z)` at those samples.
pub fn once_per_rev(y: &[f64], z: &[f64], spr: usize) -> Vec<[f64; 2]> {
    (0..y.len().min(z.len()) / spr)
        .map(|r| [y[(r + 1) * spr - 1], z[(r + 1) * spr - 1]])
        .collect()
}

/// The plane a Poincaré figure shows of the once-per-revolution samples: the orbit plane
/// `(z, y)` (the default, z horizontal as seen along the shaft) or a phase plane, `(y, ẏ)` or
/// `(z, ż)`. The verdict is taken in `(y, z)` whatever is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SectionPlane {
    #[default]
    YZ,
    YVy,
    ZVz,
}

impl SectionPlane {
    /// Parse `y,z`, `y,vy` or `z,vz` (spaces ignored); the error lists the choices.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let t: String = s.chars().filter(|c| !c.is_whitespace()).collect();
        match t.to_ascii_lowercase().as_str() {
            "y,z" | "z,y" => Ok(SectionPlane::YZ),
            "y,vy" => Ok(SectionPlane::YVy),
            "z,vz" => Ok(SectionPlane::ZVz),
            _ => Err(format!(
                "`{s}` is not a section plane: use y,z (the orbit plane), y,vy or z,vz (phase planes)"
            )),
        }
    }

    /// Horizontal and vertical axis labels, displacements in µm and velocities in mm/s.
    pub fn labels(self) -> (&'static str, &'static str) {
        match self {
            SectionPlane::YZ => ("z (µm)", "y (µm)"),
            SectionPlane::YVy => ("y (µm)", "ẏ (mm/s)"),
            SectionPlane::ZVz => ("z (µm)", "ż (mm/s)"),
        }
    }

    /// The drawn coordinates of the once-per-revolution samples of a record (m, m/s in; µm,
    /// mm/s out), horizontal then vertical, sampled as [`once_per_rev`].
    pub fn points(self, [y, z, vy, vz]: [&[f64]; 4], spr: usize) -> (Vec<f64>, Vec<f64>) {
        let (h, v, kh, kv) = match self {
            SectionPlane::YZ => (z, y, 1e6, 1e6),
            SectionPlane::YVy => (y, vy, 1e6, 1e3),
            SectionPlane::ZVz => (z, vz, 1e6, 1e3),
        };
        once_per_rev(h, v, spr)
            .into_iter()
            .map(|[a, b]| (a * kh, b * kv))
            .unzip()
    }
}

/// Peak-to-peak value of a signal (0 for an empty one).
pub fn peak_to_peak(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if v.is_empty() {
        0.0
    } else {
        hi - lo
    }
}

/// Analyse a Poincaré sequence. Accepts `&[[f64; 2]]`, `&[Vec<f64>]`, or any slice of points
/// viewable as `&[f64]`. Errors on an empty sequence, inconsistent or zero dimensions, or
/// non-finite values.
pub fn analyse<P: AsRef<[f64]>>(points: &[P], opts: &PoincareOptions) -> Result<PoincareAnalysis> {
    let n = points.len();
    if n == 0 {
        return Err(Error::input("poincare: no points"));
    }
    let dim = points[0].as_ref().len();
    if dim == 0 {
        return Err(Error::input("poincare: points have dimension 0"));
    }
    for (k, p) in points.iter().enumerate() {
        let p = p.as_ref();
        if p.len() != dim {
            return Err(Error::input(format!(
                "poincare: point {k} has dimension {}, point 0 has {dim}",
                p.len()
            )));
        }
        if p.iter().any(|x| !x.is_finite()) {
            return Err(Error::numerical(format!(
                "poincare: point {k} is not finite"
            )));
        }
    }
    if opts.rel_tol.is_nan() || opts.rel_tol < 0.0 {
        return Err(Error::input("poincare: rel_tol must be ≥ 0"));
    }

    // Scale.
    let mut lo = vec![f64::INFINITY; dim];
    let mut hi = vec![f64::NEG_INFINITY; dim];
    let mut sq = 0.0;
    for p in points {
        for (i, &x) in p.as_ref().iter().enumerate() {
            lo[i] = lo[i].min(x);
            hi[i] = hi[i].max(x);
            sq += x * x;
        }
    }
    let diag = lo
        .iter()
        .zip(&hi)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt();
    let rms = (sq / n as f64).sqrt();
    let scale = match opts.scale {
        Some(s) if s > 0.0 && s.is_finite() => s,
        Some(s) => {
            return Err(Error::input(format!(
                "poincare: scale must be positive and finite, got {s}"
            )))
        }
        None => diag.max(rms),
    };
    let tol = opts.rel_tol * scale;
    let rel = |x: f64| if scale > 0.0 { x / scale } else { 0.0 };

    // Recurrence residuals over the last max(N/2, MIN_REPEATS·m) samples.
    let n_max = opts.max_period.min(n / MIN_REPEATS);
    let mut best_n = 1;
    let mut best_r = f64::INFINITY;
    let mut candidate = None;
    for m in 1..=n_max {
        let from = n - (n / 2).max(MIN_REPEATS * m);
        let r = (from..n - m)
            .map(|k| dist(&points[k + m], &points[k]))
            .fold(0.0_f64, f64::max);
        if r < best_r {
            best_r = r;
            best_n = m;
        }
        if r <= tol {
            candidate = Some(m);
            best_n = m;
            best_r = r;
            break;
        }
    }
    if n_max == 0 {
        best_r = f64::NAN;
    }

    // Where the recurrence starts to hold: the settled part [settled_from, N).
    let settled_from = match candidate {
        Some(m) => {
            let mut s = n - (n / 2).max(MIN_REPEATS * m);
            while s > 0 && dist(&points[s - 1 + m], &points[s - 1]) <= tol {
                s -= 1;
            }
            s
        }
        None => 0,
    };

    // Distinct points of the recurrence window (the whole record without a candidate): greedy
    // clusters represented by their first member.
    let count_from = candidate.map_or(0, |m| n - (n / 2).max(MIN_REPEATS * m));
    let mut reps: Vec<usize> = Vec::new();
    let mut distinct_capped = false;
    for k in count_from..n {
        if !reps.iter().any(|&r| dist(&points[r], &points[k]) <= tol) {
            if reps.len() == MAX_DISTINCT {
                distinct_capped = true;
                break;
            }
            reps.push(k);
        }
    }

    // Class drift of best_n between the two halves of the settled part, each holding whole
    // periods.
    let class_drift = if n_max == 0 {
        f64::NAN
    } else {
        let m = best_n;
        let len = n - settled_from;
        let h = (len / 2) / m * m;
        let start_a = settled_from;
        let start_b = settled_from + (len - h) / m * m;
        let mut worst = 0.0_f64;
        let mut ma = vec![0.0; dim];
        let mut mb = vec![0.0; dim];
        let reps_per_half = (h / m) as f64;
        for j in 0..m {
            ma.iter_mut().for_each(|x| *x = 0.0);
            mb.iter_mut().for_each(|x| *x = 0.0);
            for q in 0..h / m {
                let pa = points[start_a + q * m + j].as_ref();
                let pb = points[start_b + q * m + j].as_ref();
                for i in 0..dim {
                    ma[i] += pa[i] / reps_per_half;
                    mb[i] += pb[i] / reps_per_half;
                }
            }
            worst = worst.max(dist_slice(&ma, &mb));
        }
        rel(worst)
    };

    // Halves for the transient indicator.
    let (ca, sa) = centroid_spread(&points[..n / 2], dim);
    let (cb, sb) = centroid_spread(&points[n / 2..], dim);
    let centroid_shift = rel(dist_slice(&ca, &cb));
    let spread_ratio = if sa > 0.0 {
        sb / sa
    } else if sb > 0.0 {
        f64::INFINITY
    } else {
        1.0
    };

    // Quarters: is the change a trend or a fluctuation?
    let trending = if n >= 8 {
        let q: Vec<(Vec<f64>, f64)> = (0..4)
            .map(|i| centroid_spread(&points[i * n / 4..(i + 1) * n / 4], dim))
            .collect();
        let d: Vec<f64> = (0..3).map(|i| dist_slice(&q[i].0, &q[3].0)).collect();
        let centroid_trend = d[0] > d[1] && d[1] > d[2];
        let s: Vec<f64> = q.iter().map(|x| x.1).collect();
        let spread_trend = s.windows(2).all(|w| w[1] < w[0]) || s.windows(2).all(|w| w[1] > w[0]);
        (centroid_trend, spread_trend)
    } else {
        (true, true)
    };

    let (period, drifting) = match candidate {
        Some(m) => {
            let drifting = class_drift > opts.rel_tol;
            ((!drifting).then_some(m), drifting)
        }
        None => (
            None,
            (centroid_shift > DRIFT_TOL && trending.0)
                || ((spread_ratio.is_nan() || spread_ratio.ln().abs() > SPREAD_RATIO_TOL.ln())
                    && trending.1),
        ),
    };

    let curve = if dim >= 2 && reps.len() >= MIN_CURVE_POINTS {
        Some(curve_test(points))
    } else {
        None
    };

    let orbit_points = match period {
        Some(m) => points[n - m..]
            .iter()
            .map(|p| p.as_ref().to_vec())
            .collect(),
        None => Vec::new(),
    };

    Ok(PoincareAnalysis {
        n_samples: n,
        dim,
        scale,
        rel_tol: opts.rel_tol,
        distinct: reps.len(),
        distinct_capped,
        period,
        candidate_period: candidate,
        max_period_searched: n_max,
        settled_from,
        best_n,
        recurrence_residual: rel(best_r),
        class_drift,
        centroid_shift,
        spread_ratio,
        centroid_trend: trending.0,
        spread_trend: trending.1,
        drifting,
        curve,
        orbit_points,
    })
}

/// The closed-curve test on the first two coordinates (see the module documentation).
pub fn curve_test<P: AsRef<[f64]>>(points: &[P]) -> CurveTest {
    let n = points.len();
    let xy = |p: &P| {
        let p = p.as_ref();
        (p[0], p[1])
    };
    let (mut cx, mut cy) = (0.0, 0.0);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in points {
        let (x, y) = xy(p);
        cx += x;
        cy += y;
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    cx /= n as f64;
    cy /= n as f64;
    let mut order: Vec<(f64, f64, f64)> = points
        .iter()
        .map(|p| {
            let (x, y) = xy(p);
            ((y - cy).atan2(x - cx), x, y)
        })
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut steps: Vec<f64> = (0..n)
        .map(|i| {
            let a = order[i];
            let b = order[(i + 1) % n];
            ((b.1 - a.1).powi(2) + (b.2 - a.2).powi(2)).sqrt()
        })
        .collect();
    let length: f64 = steps.iter().sum();
    let max = steps.iter().copied().fold(0.0_f64, f64::max);
    steps.sort_by(f64::total_cmp);
    let median = steps[n / 2];
    let diag = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    let gap_ratio = if median > 0.0 {
        max / median
    } else {
        f64::INFINITY
    };
    let length_ratio = if diag > 0.0 {
        length / (std::f64::consts::PI * diag)
    } else {
        f64::INFINITY
    };
    CurveTest {
        gap_ratio,
        length_ratio,
        closed: gap_ratio <= MAX_GAP_RATIO && length_ratio <= MAX_LENGTH_RATIO,
    }
}
