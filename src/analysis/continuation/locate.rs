//! Bifurcations between accepted points: turning points by regula falsi on `dp/ds`, changes
//! of the unstable multiplier count by bisection, and the record of a bracket (see the module
//! documentation of [`super`], "Bifurcations").

use super::corrector::{dot, sub, Attempt, Chord, Corrected, Ctx, Node, Probe};
use super::{outside, BranchBifurcation, BranchPoint};
use crate::analysis::floquet::{classify_multipliers, Bifurcation, FloquetOptions};
use crate::analysis::shooting::PeriodicSystem;
use crate::error::Result;
use faer::c64;

/// Bisect on `p` the stability change between `a` and `b` (consecutive natural points).
pub(super) fn locate_natural<F: Fn(f64) -> Result<PeriodicSystem>>(
    ctx: &Ctx<'_, F>,
    a: &BranchPoint,
    b: &BranchPoint,
    chord: &Chord,
) -> Result<BranchBifurcation> {
    let mut lo = a.clone();
    let mut hi = b.clone();
    let mut located = true;
    while (hi.p - lo.p).abs() > ctx.opts.locate_tol {
        let pm = 0.5 * (lo.p + hi.p);
        let pred: Vec<f64> = (0..lo.state.len())
            .map(|i| 0.5 * (lo.state[i] + hi.state[i]))
            .collect();
        match ctx.shoot(pm, &pred)? {
            Ok(s) => {
                let mut m = BranchPoint::from_shooting(pm, &s);
                m.s = chord.to(&m);
                if m.n_unstable == lo.n_unstable {
                    lo = m;
                } else {
                    hi = m;
                }
            }
            Err(_) => {
                located = false;
                break;
            }
        }
    }
    Ok(bifurcation(&lo, &hi, located, false))
}

/// Distance from the unit circle (from +1 at a turning point) beyond which the crossing
/// multiplier of a located bracket has jumped rather than crossed: at a smooth bifurcation it
/// is within `O(locate_tol)` of the circle (μ = −1.0000 or +1.0000 on the tests' branches), at
/// a border collision it jumps (e.g. +8.6 → −1.88 on the seed rig, `docs/validation.md`).
pub(super) const BORDER_JUMP: f64 = 0.05;

/// The record of a bracket `lo`–`hi` (a fold found by the tangent when `turning`).
pub(super) fn bifurcation(
    lo: &BranchPoint,
    hi: &BranchPoint,
    located: bool,
    turning: bool,
) -> BranchBifurcation {
    let unstable_end = if hi.n_unstable >= lo.n_unstable {
        hi
    } else {
        lo
    };
    let (mu, kind) = if turning {
        let mu = unstable_end
            .multipliers
            .iter()
            .copied()
            .min_by(|x, y| (*x - 1.0).norm().total_cmp(&(*y - 1.0).norm()))
            .unwrap_or(c64::new(f64::NAN, f64::NAN));
        (mu, Bifurcation::CyclicFold)
    } else {
        let mu = unstable_end
            .multipliers
            .iter()
            .copied()
            .filter(outside)
            .min_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap_or(c64::new(f64::NAN, f64::NAN));
        let r = mu.norm();
        let on_circle = [mu / r, (mu / r).conj()];
        let used = if mu.im.abs() > 0.0 {
            &on_circle[..]
        } else {
            &on_circle[..1]
        };
        let kind = classify_multipliers(used, &FloquetOptions::default())
            .leading_bifurcation()
            .unwrap_or(Bifurcation::CyclicFold);
        (mu, kind)
    };
    // A located crossing whose multiplier is still far from the circle at the end of a tight
    // bracket, or whose two ends switch a different number of times, jumped across it.
    let far = (mu.norm() - 1.0).abs() > BORDER_JUMP || (turning && (mu - 1.0).norm() > BORDER_JUMP);
    let border_collision = located && (far || lo.switches != hi.switches);
    BranchBifurcation {
        p: 0.5 * (lo.p + hi.p),
        s: 0.5 * (lo.s + hi.s),
        bracket: (lo.p, hi.p),
        s_bracket: (lo.s, hi.s),
        located,
        border_collision,
        kind,
        turning_point: turning,
        multiplier: mu,
        stable_before: lo.stable,
        stable_after: hi.stable,
        orbit: unstable_end.clone(),
    }
}

/// Folds (sign changes of `dp/ds`) and changes of the unstable count between the accepted
/// points `a` and `b`, located by bisection on the step's arclength `σ`, in order.
pub(super) fn locate_arc<F: Fn(f64) -> Result<PeriodicSystem>>(
    ctx: &Ctx<'_, F>,
    a: &Node,
    b: &Node,
) -> Result<Vec<BranchBifurcation>> {
    let scale = ctx.scale(&a.pt);
    let ta = scale.unit(&a.t);
    let ya = a.pt.y();
    let sigma = |pt: &BranchPoint| ctx.p_scale * dot(&ta, &scale.z(&sub(&pt.y(), &ya)));
    let chord = Chord::new(ctx, &a.pt);
    let pa = Probe {
        pt: a.pt.clone(),
        sigma: 0.0,
    };
    let pb = Probe {
        pt: b.pt.clone(),
        sigma: sigma(&b.pt),
    };
    // A probe at σ between two probes.
    let probe = |lo: &Probe, hi: &Probe, sg: f64, fold: bool| -> Result<Attempt<Probe>> {
        let w = (sg - lo.sigma) / (hi.sigma - lo.sigma);
        let (yl, yh) = (lo.pt.y(), hi.pt.y());
        let pred: Vec<f64> = yl.iter().zip(&yh).map(|(l, h)| l + w * (h - l)).collect();
        let Corrected { s, p, end, .. } = attempt!(ctx.correct(&pred, &ta, &scale, &a.fp, false));
        let mut pt = BranchPoint::from_shooting(p, &s);
        pt.s = chord.to(&pt);
        if fold {
            pt.dp_ds = attempt!(ctx.tangent(&s, p, &pt, Some(&end), Some(&a.t))).dp_ds;
        }
        Ok(Ok(Probe { pt, sigma: sg }))
    };
    // Bracket the crossing to `locate_tol`: bisection on the unstable count; on `dp/ds`, which
    // is smooth through a smooth fold, the Illinois variant of regula falsi (Dahlquist & Björck,
    // *Numerical Methods*, 1974, §6.2.2) with its probes kept `locate_tol/2` inside the
    // bracket, so that a converged estimate closes the bracket from both sides.
    let bisect = |mut lo: Probe, mut hi: Probe, fold: bool| -> Result<(Probe, Probe, bool)> {
        let tol = ctx.opts.locate_tol;
        let (mut fl, mut fh) = (lo.pt.dp_ds, hi.pt.dp_ds);
        let mut last_side = 0i8;
        let mut located = true;
        while hi.sigma - lo.sigma > tol {
            let mid = 0.5 * (lo.sigma + hi.sigma);
            let sg = if fold {
                let r = (lo.sigma * fh - hi.sigma * fl) / (fh - fl);
                if r.is_finite() {
                    r.clamp(lo.sigma + 0.5 * tol, hi.sigma - 0.5 * tol)
                } else {
                    mid
                }
            } else {
                mid
            };
            match probe(&lo, &hi, sg, fold)? {
                Ok(m) => {
                    let same = if fold {
                        (m.pt.dp_ds > 0.0) == (lo.pt.dp_ds > 0.0)
                    } else {
                        m.pt.n_unstable == lo.pt.n_unstable
                    };
                    if same {
                        fl = m.pt.dp_ds;
                        lo = m;
                        if last_side == -1 {
                            fh *= 0.5;
                        }
                        last_side = -1;
                    } else {
                        fh = m.pt.dp_ds;
                        hi = m;
                        if last_side == 1 {
                            fl *= 0.5;
                        }
                        last_side = 1;
                    }
                }
                Err(_) => {
                    located = false;
                    break;
                }
            }
        }
        Ok((lo, hi, located))
    };
    let mut out = Vec::new();
    if pb.sigma.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        // The chord does not advance along t_a (a corner): nothing can be bisected.
        if a.pt.n_unstable != b.pt.n_unstable || a.pt.dp_ds * b.pt.dp_ds < 0.0 {
            out.push(bifurcation(
                &a.pt,
                &b.pt,
                false,
                a.pt.dp_ds * b.pt.dp_ds < 0.0,
            ));
        }
        return Ok(out);
    }
    let count = |lo: Probe, hi: Probe, out: &mut Vec<BranchBifurcation>| -> Result<()> {
        if lo.pt.n_unstable != hi.pt.n_unstable {
            let (l, h, located) = bisect(lo, hi, false)?;
            out.push(bifurcation(&l.pt, &h.pt, located, false));
        }
        Ok(())
    };
    if a.pt.dp_ds * b.pt.dp_ds < 0.0 {
        let (lo, hi, located) = bisect(pa.clone(), pb.clone(), true)?;
        count(pa, lo.clone(), &mut out)?;
        out.push(bifurcation(&lo.pt, &hi.pt, located, true));
        count(hi, pb, &mut out)?;
    } else {
        count(pa, pb, &mut out)?;
    }
    Ok(out)
}
