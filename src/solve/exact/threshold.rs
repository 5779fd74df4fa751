//! The regime a motion enters from a point on a threshold.
//!
//! On a threshold `s = τ` with `ṡ ≈ 0` the sign of `ṡ` says nothing. Inside each of the two
//! neighbouring regimes `a` (below) and `b` (above) the motion from the state `x` is analytic,
//! `s_R(t + δ) − τ = Σ_{p≥1} s_R^{(p)} δ^p / p!`, so for small `δ` its sign is the sign of the
//! first non-vanishing derivative `s_R^{(p)}`. Where the force is continuous the derivatives up
//! to that order agree in both regimes (the fields differ by `−M⁻¹wΔc ṡ` only, and every lower
//! derivative of `s` vanishes), so both regimes agree on the direction and the motion enters
//! the regime on that side. Where the force jumps, `s̈` differs: if `s̈_b < 0 < s̈_a` both fields
//! push into the surface (Filippov's attracting sliding condition) and the motion slides.
//!
//! Rather than forming derivatives (they can vanish to high order — a rotor at rest on the kink
//! is set moving through a chain of FE couplings — and their modal sums cancel), the rule
//! evaluates `s_R(t + δ) − τ` in closed form at `δ = dt/2^m`, `m = NLEV−1 … 0`, and takes the
//! first `δ` at which a sign stands clear of round-off: the same sign, without
//! differentiating. If no sign appears within one output step the motion stays on the
//! threshold to resolution and either regime describes it.

use super::search::Scratch;
use super::{ExactPropagator, NLEV};

/// The motion's way out of a point on a threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Entry {
    /// Into the regime below the threshold.
    Below,
    /// Into the regime above.
    Above,
    /// Both fields push into a force-jump threshold: Filippov sliding.
    Slide,
    /// No clear direction within one output step, or both fields push away.
    Undecided,
}

/// Relative round-off level of a closed-form `s − τ` against the size of its terms.
const ROUND_OFF: f64 = 1e-11;

impl ExactPropagator {
    /// The entry from physical state `x` at time `t`, on threshold `th` of law `l`, the other
    /// laws in the regimes of combination `reg`. Uses `sc.cand`, `sc.end` and `sc.xtmp`.
    pub(crate) fn entry_at(
        &self,
        l: usize,
        th: usize,
        reg: usize,
        x: &[f64],
        t: f64,
        sc: &mut Scratch,
    ) -> Entry {
        let law = &self.laws[l];
        let base = reg - self.regimes[reg].regime[l] * law.stride;
        let regs = [base + th * law.stride, base + (th + 1) * law.stride];
        let tau = law.thresholds()[th];
        let mut noise = [0.0; 2];
        for c in 0..2 {
            let rm = &self.regimes[regs[c]];
            rm.project(x, t, self.omega, &mut sc.xtmp, &mut sc.cand[c][..rm.nk()]);
            let (size, _) = self.term_sizes(regs[c], &sc.cand[c], l);
            noise[c] = law.noise + ROUND_OFF * (size + tau.abs());
        }
        let mut sign = [0i8; 2];
        for m in (0..NLEV).rev() {
            for c in 0..2 {
                if sign[c] != 0 {
                    continue;
                }
                let reg = regs[c];
                let tab = self.level(reg, m);
                let nk = self.regimes[reg].nk();
                for j in 0..nk {
                    sc.end[j] = tab.e[j] * sc.cand[c][j] + tab.pb[j];
                }
                let d = self.eval(reg, &sc.end, t + tab.len)[l].s - tau;
                if d.abs() > noise[c] {
                    sign[c] = if d > 0.0 { 1 } else { -1 };
                }
            }
            if let Some(e) = decide(sign, law.continuous[th], false) {
                return e;
            }
        }
        decide(sign, law.continuous[th], true).unwrap_or(Entry::Undecided)
    }
}

/// The entry from the signs `[below, above]` of `s − τ` in the two regimes (0: not yet
/// clear of round-off); `None` while more length is needed.
fn decide(sign: [i8; 2], continuous: bool, last: bool) -> Option<Entry> {
    match (sign[0], sign[1]) {
        (-1, 1) => Some(Entry::Undecided),
        (_, 1) => Some(Entry::Above),
        (-1, _) => Some(Entry::Below),
        (1, -1) if continuous => Some(Entry::Undecided),
        (1, -1) => Some(Entry::Slide),
        (0, -1) if last => Some(Entry::Below),
        (1, 0) if last => Some(Entry::Above),
        _ if last => Some(Entry::Undecided),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decision_table() {
        assert_eq!(decide([0, 1], false, false), Some(Entry::Above));
        assert_eq!(decide([-1, 0], false, false), Some(Entry::Below));
        assert_eq!(decide([1, -1], false, false), Some(Entry::Slide));
        assert_eq!(decide([1, -1], true, false), Some(Entry::Undecided));
        assert_eq!(decide([-1, 1], false, false), Some(Entry::Undecided));
        assert_eq!(decide([0, -1], false, false), None);
        assert_eq!(decide([0, -1], false, true), Some(Entry::Below));
        assert_eq!(decide([0, 0], false, true), Some(Entry::Undecided));
    }
}
