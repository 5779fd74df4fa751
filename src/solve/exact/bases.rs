//! Regime bases of the exact propagator: per-regime step tables, the laws' static data, the
//! admissible band of each regime and the closed-form evaluation of `s`, `ṡ` and the curvature
//! bound along the motion.
//!
//! # Merged regimes
//! Two neighbouring regimes with the same `(k, c, f0)` give the same field, so the threshold
//! between them is no switch at all: it is *inactive*, and the band of a regime runs from the
//! nearest active threshold below to the nearest active one above. A linear limit
//! (`k_b1 = k_b`, `c_b1 = c_b`) thus has no event, and cannot chatter.
//!
//! # Continuous-force thresholds
//! At threshold `τ` between regimes `a` and `b` the restoring force jumps by
//! `Δk·τ + Δf0 + Δc·ṡ` (`Δ = b − a`). Where `Δk·τ + Δf0 = 0` (every threshold of the full looseness
//! law, `y_p = 0` of the simplified one) the force is continuous in the state, and only its
//! velocity part jumps, by `Δc·ṡ`.

use super::super::modal::RegimeModal;
use super::super::modal_step::step_terms;
use super::{ExactPropagator, Side, MAX_LAWS};
use crate::fault::{Regime, SwitchingLaw};
use faer::c64;

pub(crate) const ZERO: c64 = c64 { re: 0.0, im: 0.0 };

/// Relative size under which two regimes count as identical and a force jump as zero.
const SAME_REL: f64 = 1e-12;

/// `e^{λ_j h}` and `h φ₁(λ_j h) β_j` for one regime and one length `h`.
#[derive(Debug, Clone)]
pub(crate) struct LevelTable {
    pub len: f64,
    pub reg: usize,
    pub e: Vec<c64>,
    pub pb: Vec<c64>,
    pub growth: f64,
}

impl LevelTable {
    pub fn empty(nmax: usize) -> Self {
        LevelTable {
            len: f64::NAN,
            reg: usize::MAX,
            e: vec![ZERO; nmax],
            pb: vec![ZERO; nmax],
            growth: 1.0,
        }
    }
    pub fn fill(&mut self, rm: &RegimeModal, reg: usize, len: f64) {
        let nk = rm.nk();
        let mut growth = 1.0f64;
        for j in 0..nk {
            let (e, p) = step_terms(rm.lambda[j], rm.beta[j], rm.beta_per_lambda[j], len);
            self.e[j] = e;
            self.pb[j] = p;
            growth = growth.max(e.norm());
        }
        self.len = len;
        self.reg = reg;
        self.growth = growth;
    }
}

/// One step of every mode, `zb_j = e_j za_j + p_j` (`e_j = e^{λ_j h}`, `p_j = h φ₁(λ_j h) β_j`;
/// the lengths must agree): bitwise the complex arithmetic `e * za + p`. With AVX (detected
/// at run time) two modes per register, the products paired by `addsub` exactly as the complex
/// product forms them (`re = e.re z.re − e.im z.im`, `im = e.re z.im + e.im z.re`; no fused
/// multiply-add), so the motion is the same on every machine.
#[inline]
pub(crate) fn affine_step(e: &[c64], p: &[c64], za: &[c64], zb: &mut [c64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: AVX is available (just detected).
        unsafe { affine_step_avx(e, p, za, zb) };
        return;
    }
    affine_step_portable(e, p, za, zb);
}

#[inline]
fn affine_step_portable(e: &[c64], p: &[c64], za: &[c64], zb: &mut [c64]) {
    let n = zb.len();
    let (e, p, za) = (&e[..n], &p[..n], &za[..n]);
    for j in 0..n {
        zb[j] = e[j] * za[j] + p[j];
    }
}

/// [`affine_step`] on AVX registers.
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn affine_step_avx(e: &[c64], p: &[c64], za: &[c64], zb: &mut [c64]) {
    use std::arch::x86_64::{
        _mm256_add_pd, _mm256_addsub_pd, _mm256_loadu_pd, _mm256_movedup_pd, _mm256_mul_pd,
        _mm256_permute_pd, _mm256_storeu_pd,
    };
    // Chunks of two modes (no `step_by`: it was not reduced to a plain loop in this AVX
    // function, and the chunks need no bounds checks).
    let n = zb.len();
    let whole = n - n % 2;
    let (e, p, za) = (&e[..n], &p[..n], &za[..n]);
    let pairs = e
        .chunks_exact(2)
        .zip(p.chunks_exact(2))
        .zip(za.chunks_exact(2));
    for (((e2, p2), z2), out) in pairs.zip(zb.chunks_exact_mut(2)) {
        // SAFETY: every load and the store cover two adjacent `c64` (four f64) of a
        // two-element slice.
        unsafe {
            let ev = _mm256_loadu_pd(e2.as_ptr().cast::<f64>());
            let zv = _mm256_loadu_pd(z2.as_ptr().cast::<f64>());
            let pv = _mm256_loadu_pd(p2.as_ptr().cast::<f64>());
            // (e.re, e.re) · (z.re, z.im) and (e.im, e.im) · (z.im, z.re) per mode.
            let t1 = _mm256_mul_pd(_mm256_movedup_pd(ev), zv);
            let t2 = _mm256_mul_pd(
                _mm256_permute_pd::<0b1111>(ev),
                _mm256_permute_pd::<0b0101>(zv),
            );
            let prod = _mm256_addsub_pd(t1, t2);
            _mm256_storeu_pd(out.as_mut_ptr().cast::<f64>(), _mm256_add_pd(prod, pv));
        }
    }
    for j in whole..n {
        zb[j] = e[j] * za[j] + p[j];
    }
}

/// Fill `t` for `(reg, len)` unless it already holds them.
pub(crate) fn fill_level(t: &mut LevelTable, rm: &RegimeModal, reg: usize, len: f64) {
    if t.len != len || t.reg != reg {
        t.fill(rm, reg, len);
    }
}

/// Static data of one switching law.
#[derive(Debug, Clone)]
pub(crate) struct LawInfo {
    /// The law itself (thresholds, regimes, functional); its [`SwitchingLaw::regime_at`] is the
    /// one regime rule.
    pub law: SwitchingLaw,
    /// Per threshold: the regimes on both sides differ (a switch happens there).
    pub active: Vec<bool>,
    /// Per threshold: the restoring force is continuous there (`Δk·τ + Δf0 = 0`).
    pub continuous: Vec<bool>,
    /// Index stride of this law in the regime-combination list.
    pub stride: usize,
    /// `M⁻¹ w` (length n).
    pub minv_w: Vec<f64>,
    /// Absolute size under which a distance `|s − τ|` is round-off (m).
    pub noise: f64,
}

impl LawInfo {
    pub fn new(law: &SwitchingLaw, stride: usize, minv_w: Vec<f64>, noise: f64) -> Self {
        let same = |a: &Regime, b: &Regime| {
            let close = |x: f64, y: f64| (x - y).abs() <= SAME_REL * x.abs().max(y.abs());
            close(a.k, b.k) && close(a.c, b.c) && close(a.f0, b.f0)
        };
        let active = (0..law.thresholds.len())
            .map(|i| !same(&law.regimes[i], &law.regimes[i + 1]))
            .collect();
        let continuous = law
            .thresholds
            .iter()
            .enumerate()
            .map(|(i, &tau)| {
                let (a, b) = (&law.regimes[i], &law.regimes[i + 1]);
                let jump = (b.k - a.k) * tau + (b.f0 - a.f0);
                let scale = (a.k.abs() + b.k.abs()) * tau.abs() + a.f0.abs() + b.f0.abs();
                jump.abs() <= SAME_REL * scale
            })
            .collect();
        LawInfo {
            law: law.clone(),
            active,
            continuous,
            stride,
            minv_w,
            noise,
        }
    }

    pub fn name(&self) -> &str {
        &self.law.name
    }
    pub fn thresholds(&self) -> &[f64] {
        &self.law.thresholds
    }
    pub fn regimes(&self) -> &[Regime] {
        &self.law.regimes
    }
    pub fn terms(&self) -> &[(usize, f64)] {
        &self.law.functional.terms
    }

    /// The band of regime `r`: the nearest active threshold below and above.
    pub fn band(&self, r: usize) -> [Option<Bound>; 2] {
        let th = self.thresholds();
        let lower = (0..r).rev().find(|&i| self.active[i]).map(|i| Bound {
            tau: th[i],
            side: Side::Lower,
            th: i,
            enter: i,
        });
        let upper = (r..th.len()).find(|&i| self.active[i]).map(|i| Bound {
            tau: th[i],
            side: Side::Upper,
            th: i,
            enter: i + 1,
        });
        [lower, upper]
    }
}

/// One side of a regime's admissible band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bound {
    pub tau: f64,
    pub side: Side,
    /// Index of the threshold.
    pub th: usize,
    /// The law's regime entered when the bound is crossed.
    pub enter: usize,
}

/// `(s, ṡ, q)` of one law at one instant: value, rate and the curvature-bound factor.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Pt {
    pub s: f64,
    pub sd: f64,
    pub q: f64,
}

pub(crate) type Pts = [Pt; MAX_LAWS];

/// `e^{iΩt}`, the phasor of the harmonic parts at time `t`.
pub(crate) fn rotation(omega: f64, t: f64) -> c64 {
    let (sn, cs) = (omega * t).sin_cos();
    c64::new(cs, sn)
}

/// Signed distance to a bound and its rate: positive inside the band.
pub(crate) fn dist(p: &Pt, tau: f64, side: Side) -> (f64, f64) {
    match side {
        Side::Lower => (p.s - tau, p.sd),
        Side::Upper => (tau - p.s, -p.sd),
    }
}

impl ExactPropagator {
    /// Evaluate `(s, ṡ, q)` of every law at modal state `z` (regime `reg`) and time `t`.
    pub(crate) fn eval(&self, reg: usize, z: &[c64], t: f64) -> Pts {
        self.eval_rot(reg, z, t).0
    }

    /// [`Self::eval`] and the harmonic phasor `e^{iΩt}` it used (reused by the recorded DOFs
    /// at an output instant: one `sin_cos` per sample instead of one per DOF).
    pub(crate) fn eval_rot(&self, reg: usize, z: &[c64], t: f64) -> (Pts, c64) {
        let rm = &self.regimes[reg];
        let nk = rm.nk();
        let rot = rotation(self.omega, t);
        let mut out = [Pt::default(); MAX_LAWS];
        for (l, lm) in rm.laws.iter().enumerate() {
            // Each sum in two lanes (the real and the imaginary parts of the products): six
            // independent chains the compiler packs in pairs, instead of three sequential sums
            // of mixed terms (a re-association: `s` moves at round-off, far below ε_l).
            let ([mut s_re, mut s_im], [mut d_re, mut d_im], [mut q_re, mut q_im]) =
                ([0.0f64; 2], [0.0f64; 2], [0.0f64; 2]);
            let c = &lm.c[..nk];
            let clam = &lm.clam[..nk];
            let lam = &rm.lambda[..nk];
            let beta = &rm.beta[..nk];
            let z = &z[..nk];
            for j in 0..nk {
                let zd = lam[j] * z[j] + beta[j];
                s_re += c[j].re * z[j].re;
                s_im += c[j].im * z[j].im;
                d_re += c[j].re * zd.re;
                d_im += c[j].im * zd.im;
                q_re += clam[j] * zd.re.abs();
                q_im += clam[j] * zd.im.abs();
            }
            let (mut s, mut sd, q) = (s_re - s_im, d_re - d_im, q_re + q_im);
            let h = lm.ah * rot;
            s += h.re;
            sd -= self.omega * h.im;
            out[l] = Pt {
                s,
                sd,
                q: q + lm.qh,
            };
        }
        (out, rot)
    }

    /// Sizes of the terms of `s` and `ṡ` of law `l` at modal state `z` (regime `reg`): the
    /// scales against which round-off in `s − τ` and `ṡ` is judged.
    pub(crate) fn term_sizes(&self, reg: usize, z: &[c64], l: usize) -> (f64, f64) {
        let rm = &self.regimes[reg];
        let lm = &rm.laws[l];
        let (mut s, mut sd) = (lm.ah.norm(), self.omega * lm.ah.norm());
        for j in 0..rm.nk() {
            s += (lm.c[j] * z[j]).norm();
            sd += (lm.c[j] * (rm.lambda[j] * z[j] + rm.beta[j])).norm();
        }
        (s, sd)
    }

    /// `|ṡ| ≤ rel · σ` with `σ` the size of the terms of `ṡ` of law `l` ([`Self::term_sizes`]),
    /// decided first on the upper bound `σ ≤ Ω(|a_h.re| + |a_h.im|) + Σ (|p_j.re| + |p_j.im|)`
    /// (`p_j = c_j ζ̇_j`; `|w| ≤ |w.re| + |w.im|`, no `hypot`): the same decision, and a
    /// transversal crossing — most of them — costs no `hypot`.
    pub(crate) fn sd_within(&self, reg: usize, z: &[c64], l: usize, sd: f64, rel: f64) -> bool {
        let rm = &self.regimes[reg];
        let lm = &rm.laws[l];
        let l1 = |w: c64| w.re.abs() + w.im.abs();
        let mut ub = self.omega * l1(lm.ah);
        for j in 0..rm.nk() {
            ub += l1(lm.c[j] * (rm.lambda[j] * z[j] + rm.beta[j]));
        }
        // The factor covers the round-off of both sums (≤ 2n ulps, relative).
        if sd.abs() > rel * ub * (1.0 + 1e-10) {
            return false;
        }
        sd.abs() <= rel * self.term_sizes(reg, z, l).1
    }

    /// The admissible band of law `l` in regime combination `reg`.
    pub(crate) fn bounds(&self, reg: usize, l: usize) -> [Option<Bound>; 2] {
        self.bands[reg][l]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vector kernel bitwise against the complex arithmetic, on every length to 9 (whole
    /// pairs and a remainder), values spanning many decades.
    #[test]
    fn affine_step_is_the_complex_arithmetic() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            let u = (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            u * 10f64.powi((seed % 13) as i32 - 6)
        };
        for n in 0..10 {
            let mut v = |_| c64::new(next(), next());
            let e: Vec<c64> = (0..n).map(&mut v).collect();
            let p: Vec<c64> = (0..n).map(&mut v).collect();
            let za: Vec<c64> = (0..n).map(&mut v).collect();
            let mut zb = vec![ZERO; n];
            affine_step(&e, &p, &za, &mut zb);
            for j in 0..n {
                let want = e[j] * za[j] + p[j];
                assert_eq!(zb[j].re.to_bits(), want.re.to_bits(), "n = {n}, j = {j}");
                assert_eq!(zb[j].im.to_bits(), want.im.to_bits(), "n = {n}, j = {j}");
            }
        }
    }
}
