//! The branch as it is reported and drawn: stable and unstable segments split at the located
//! bifurcations, and the points of each.

use super::{Branch, BranchBifurcation, BranchPoint, StopReason};

/// A stretch of the branch with one stability.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BranchSegment {
    /// Parameter at its ends (not the extent: past a fold `p` runs back inside a segment).
    pub p_from: f64,
    pub p_to: f64,
    /// Arclength at its ends.
    pub s_from: f64,
    pub s_to: f64,
    pub stable: bool,
}

/// The points of one [`BranchSegment`], for drawing.
#[derive(Debug, Clone)]
pub struct BranchPiece {
    pub stable: bool,
    /// The segment's points in order, each end closed by the orbit of the bifurcation there.
    pub points: Vec<BranchPoint>,
}

impl Branch {
    /// Stable and unstable parts, split at the located bifurcations where stability changes
    /// (matched by arclength; at a point's own arclength where stability changed without a
    /// located bifurcation).
    pub fn segments(&self) -> Vec<BranchSegment> {
        let mut out: Vec<BranchSegment> = Vec::new();
        let mut split = self.splits().into_iter().peekable();
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            if out.is_empty() {
                out.push(BranchSegment {
                    p_from: a.p,
                    p_to: a.p,
                    s_from: a.s,
                    s_to: a.s,
                    stable: a.stable,
                });
            }
            if a.stable != b.stable {
                let found = match split.peek() {
                    Some(&(k, bb)) if k == i => {
                        split.next();
                        bb
                    }
                    _ => None,
                };
                let (pc, sc) = found.map_or((b.p, b.s), |bb| (bb.p, bb.s));
                let last = out.last_mut().expect("non-empty");
                last.p_to = pc;
                last.s_to = sc;
                out.push(BranchSegment {
                    p_from: pc,
                    p_to: b.p,
                    s_from: sc,
                    s_to: b.s,
                    stable: b.stable,
                });
            } else {
                let last = out.last_mut().expect("non-empty");
                last.p_to = b.p;
                last.s_to = b.s;
            }
        }
        if out.is_empty() {
            if let Some(a) = self.points.first() {
                out.push(BranchSegment {
                    p_from: a.p,
                    p_to: a.p,
                    s_from: a.s,
                    s_to: a.s,
                    stable: a.stable,
                });
            }
        }
        out
    }

    /// The points of each segment ([`Branch::segments`]), the bifurcation orbit closing each
    /// split so that consecutive pieces meet.
    pub fn pieces(&self) -> Vec<BranchPiece> {
        let mut out: Vec<BranchPiece> = Vec::new();
        let splits = self.splits();
        let mut split = splits.iter().peekable();
        for (i, p) in self.points.iter().enumerate() {
            match out.last_mut() {
                Some(last) if last.stable == p.stable => last.points.push(p.clone()),
                Some(last) => {
                    let found = match split.peek() {
                        Some(&&(k, bb)) if k + 1 == i => {
                            split.next();
                            bb
                        }
                        _ => None,
                    };
                    let joint = found.map_or_else(|| p.clone(), |bb| bb.orbit.clone());
                    last.points.push(joint.clone());
                    let mut pts = vec![joint];
                    if pts[0].s != p.s {
                        pts.push(p.clone());
                    }
                    out.push(BranchPiece {
                        stable: p.stable,
                        points: pts,
                    });
                }
                None => out.push(BranchPiece {
                    stable: p.stable,
                    points: vec![p.clone()],
                }),
            }
        }
        out
    }

    /// For every window `(i, i+1)` with a change of stability, the located bifurcation with the
    /// same stability change inside it (by arclength), if any.
    fn splits(&self) -> Vec<(usize, Option<&BranchBifurcation>)> {
        let mut out = Vec::new();
        for (i, w) in self.points.windows(2).enumerate() {
            let (a, b) = (&w[0], &w[1]);
            if a.stable != b.stable {
                let bb = self.bifurcations.iter().find(|bb| {
                    bb.stable_before == a.stable
                        && bb.stable_after == b.stable
                        && bb.s >= a.s
                        && bb.s <= b.s
                });
                out.push((i, bb));
            }
        }
        out
    }
}

impl BranchPoint {
    /// The branch runs towards `p_end` here: `dp/ds` has the sign of `p_end − p_start`
    /// (`dir`). Always true for the natural-parameter method.
    pub fn runs_forward(&self, dir: f64) -> bool {
        self.dp_ds.is_nan() || self.dp_ds * dir > 0.0
    }
}

/// `v` to 7 significant digits in its shortest form (`195969.9`, `2e5`), for messages; the
/// JSON keeps full precision.
pub fn sig7(v: f64) -> String {
    match format!("{v:.6e}").parse::<f64>() {
        Ok(r) if v.is_finite() => format!("{r}"),
        _ => format!("{v}"),
    }
}

impl StopReason {
    /// The run did not end as asked (a failed step or start).
    pub fn is_failure(&self) -> bool {
        matches!(self, StopReason::Failed { .. } | StopReason::StartFailed(_))
    }

    /// The variant's name: `End`, `MaxPoints`, `Failed`, `LeftRange`, `StartFailed`.
    pub fn name(&self) -> &'static str {
        match self {
            StopReason::End => "End",
            StopReason::MaxPoints => "MaxPoints",
            StopReason::Failed { .. } => "Failed",
            StopReason::LeftRange { .. } => "LeftRange",
            StopReason::StartFailed(_) => "StartFailed",
        }
    }

    /// One sentence for people.
    pub fn describe(&self) -> String {
        match self {
            StopReason::End => "reached the end of the range".into(),
            StopReason::MaxPoints => "stopped after the maximum number of points".into(),
            StopReason::Failed {
                p_last,
                reason,
                near_fold,
            } => format!(
                "FAILED after p = {}: the step fell below its minimum ({}){}",
                sig7(*p_last),
                if reason.is_empty() {
                    "no reason recorded"
                } else {
                    reason
                },
                if *near_fold {
                    "; the leading multiplier is near +1, a cyclic fold: try --method arclength"
                } else {
                    ""
                }
            ),
            StopReason::LeftRange { p_last } => {
                format!(
                    "the branch turned back and left the range at p = {}",
                    sig7(*p_last)
                )
            }
            StopReason::StartFailed(f) => {
                format!("FAILED at the start: shooting did not converge ({f})")
            }
        }
    }
}
