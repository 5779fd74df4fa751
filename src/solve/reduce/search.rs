//! The search of the certified mode count: a ladder of trial counts, entered near a guess and
//! walked to the first passing rung, then bisection down to the smallest passing count.

use crate::error::Result;

/// The mode counts the search of [`smallest_passing`] tries before bisecting: 2, then ×1.5 (at
/// least +2), while the reduced model has at most half the `n` coordinates of the full one.
fn trial_counts(n: usize, nb: usize, ni: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut m = 2usize;
    while m <= ni && nb + m <= n / 2 {
        out.push(m);
        m = (m * 3).div_ceil(2).max(m + 2);
    }
    out
}

/// The smallest mode count that `passes`, found on the ladder of [`trial_counts`] and by
/// bisecting down between the last failing count and the first passing one (the certificate
/// falls with the mode count); `None` when no trial count passes.
///
/// The ladder is entered at its largest count not above `guess` (the fixed-interface modes
/// below the top of the certified band: [`super::basis::CbBasis::modes_below`]) and walked down while the
/// counts pass, up while they fail. Where the certificate falls monotonically along the
/// ladder this is the bracket a walk up from the bottom finds, in fewer trials: on the seed
/// rig 5–6 instead of 8–11 (the low counts, far below the band, always failed).
pub(crate) fn smallest_passing(
    n: usize,
    nb: usize,
    ni: usize,
    guess: usize,
    mut passes: impl FnMut(usize) -> Result<bool>,
) -> Result<Option<usize>> {
    let ladder = trial_counts(n, nb, ni);
    if ladder.is_empty() {
        return Ok(None);
    }
    let mut i = ladder.iter().rposition(|&m| m <= guess).unwrap_or(0);
    let (lo, hi) = if passes(ladder[i])? {
        let mut hi = ladder[i];
        loop {
            if i == 0 {
                break (0, hi);
            }
            i -= 1;
            if passes(ladder[i])? {
                hi = ladder[i];
            } else {
                break (ladder[i], hi);
            }
        }
    } else {
        loop {
            i += 1;
            let Some(&m) = ladder.get(i) else {
                return Ok(None);
            };
            if passes(m)? {
                break (ladder[i - 1], m);
            }
        }
    };
    let (mut lo, mut hi) = (lo, hi);
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if passes(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(Some(hi))
}

/// The largest count [`smallest_passing`] tries.
pub(crate) fn largest_tried(n: usize, nb: usize, ni: usize) -> Option<usize> {
    trial_counts(n, nb, ni).last().copied()
}
