//! The stepper's side of sliding ([`super::super::sliding`]): entering a set of held laws,
//! stepping the reduced motion, a free law joining the set, a held law leaving it.

use super::super::saltation::Tangent;
use super::super::search::Root;
use super::super::sliding::SlidingBase;
use super::super::{Side, StepEvent};
use super::ExactStepper;
use crate::error::{Error, Result};
use faer::Mat;

/// A sliding motion in progress: the reduced stepper and the set it slides on.
#[derive(Debug, Clone)]
pub(super) struct Slide<'p> {
    pub base: &'p SlidingBase,
    pub sub: ExactStepper<'p>,
    /// The full regime combination: free laws as the reduced stepper has them, held laws in
    /// the regime below their threshold.
    pub reg: usize,
    /// Start of the sliding episode (kept while laws join or leave the set).
    pub since: f64,
    /// The carried perturbations lifted to the full state (2n × p), for [`ExactStepper::tangent`].
    pub y: Mat<f64>,
}

/// A free law of a reduced stepper that reaches a sliding condition.
#[derive(Debug, Clone)]
pub(super) struct Join {
    /// Its index among the reduced stepper's laws, and the threshold.
    law: usize,
    th: usize,
    /// The reduced state and time.
    xr: Vec<f64>,
    t: f64,
    /// For an accumulation of impacts: the error if the larger set does not hold it.
    fail: Option<String>,
}

/// The regime combination of `base.prop` for the full regimes `full` (exit laws in 1).
pub(super) fn sub_index(base: &SlidingBase, full: &[usize]) -> usize {
    let mut r: Vec<usize> = base.free_laws.iter().map(|&l| full[l]).collect();
    r.resize(base.free_laws.len() + base.held.len(), 1);
    base.prop.regime_index(&r)
}

impl<'p> ExactStepper<'p> {
    /// The motion slides on threshold `th` of law `l` from state `x` at time `t`: in a full
    /// stepper, start sliding; in a reduced one, ask the full stepper to hold `l` as well.
    pub(super) fn begin_slide(
        &mut self,
        l: usize,
        th: usize,
        x: &[f64],
        t: f64,
    ) -> Result<StepEvent> {
        if self.exit_from.is_some() {
            return Ok(self.request_join(l, th, x, t, None));
        }
        let y = self.take_tangent_y();
        let full = self.prop.regimes[self.reg].regime.clone();
        let from = full[l];
        self.enter_set(vec![(l, th)], x, t, &full, y, t)?;
        self.switches += 1;
        self.switches_in_step = 0;
        Ok(StepEvent::Switch {
            t,
            law: l,
            from,
            to: from,
        })
    }

    /// A reduced stepper: record that free law `l` slides on `th` at state `xr`, time `t` (the
    /// tangent already aged to `t`).
    pub(super) fn request_join(
        &mut self,
        l: usize,
        th: usize,
        xr: &[f64],
        t: f64,
        fail: Option<String>,
    ) -> StepEvent {
        let from = self.prop.regimes[self.reg].regime[l];
        // The caller brought the tangent's age up to `t`.
        self.t = t;
        self.at_sample = false;
        self.join = Some(Join {
            law: l,
            th,
            xr: xr.to_vec(),
            t,
            fail,
        });
        StepEvent::Switch {
            t,
            law: l,
            from,
            to: from,
        }
    }

    /// The carried perturbations as physical vectors (the tangent taken out).
    fn take_tangent_y(&mut self) -> Option<Mat<f64>> {
        let mut tg = self.tangent.take()?;
        tg.materialise(self.prop, self.reg);
        Some(tg.y)
    }

    /// Slide on `set` from full state `x` at time `t`, the free laws in the regimes of `full`;
    /// `y`: perturbations at `t` (2n × p), mapped by the entry projection. A free law found on
    /// a sliding threshold at once joins the set.
    fn enter_set(
        &mut self,
        set: Vec<(usize, usize)>,
        x: &[f64],
        t: f64,
        full: &[usize],
        y: Option<Mat<f64>>,
        since: f64,
    ) -> Result<()> {
        self.enter_set_skip(set, x, t, full, y, since, None)
    }

    #[allow(clippy::too_many_arguments)]
    fn enter_set_skip(
        &mut self,
        set: Vec<(usize, usize)>,
        x: &[f64],
        t: f64,
        full: &[usize],
        y: Option<Mat<f64>>,
        since: f64,
        released: Option<(usize, Side)>,
    ) -> Result<()> {
        let prop = self.prop;
        let base = prop.sliding_base(&set)?;
        let mut xr = vec![0.0; 2 * base.nr()];
        base.reduce(x, &mut xr);
        let mut sub = ExactStepper::new_in(&base.prop, self.t0, self.k, t, sub_index(base, full));
        sub.exit_from = Some(base.n_free());
        sub.place(&xr);
        let nn = 2 * prop.n;
        let mut ycols = 0;
        if let Some(y) = &y {
            sub.set_tangent(&base.reduce_cols(y));
            ycols = y.ncols();
        }
        // The law just released: its side is the crossed one, not a regime to choose.
        let skip = released.and_then(|(l, side)| {
            let j = base.free_laws.iter().position(|&f| f == l)?;
            sub.forced = Some((j, side));
            Some(j)
        });
        if let Some((j, th)) = sub.settle(&xr, skip) {
            let mut bigger = set.clone();
            bigger.push((base.free_laws[j], th));
            let full = base.full_regime(sub.reg, prop.laws.len());
            return self.enter_set_skip(bigger, x, t, &full, y, since, None);
        }
        self.slide = Some(Box::new(Slide {
            base,
            reg: prop.regime_index(&base.full_regime(sub.reg, prop.laws.len())),
            sub,
            since,
            y: Mat::zeros(nn, ycols),
        }));
        self.t = t;
        Ok(())
    }

    /// The reduced stepper's perturbations at its time `t`, lifted to the full state.
    fn slide_tangent_at(&mut self, t: f64) -> Option<Mat<f64>> {
        let sl = self.slide.as_mut()?;
        sl.sub.age_tangent(t);
        sl.sub.t = t;
        let nn = 2 * self.prop.n;
        let yr = sl.sub.tangent()?;
        let mut y = Mat::zeros(nn, yr.ncols());
        sl.base.lift_cols(yr, &mut y);
        Some(y)
    }

    /// Close the reduced stepper: carry its counters into this one.
    fn end_slide(&mut self) -> Box<Slide<'p>> {
        let sl = self.slide.take().expect("sliding");
        self.sc.touches += sl.sub.sc.touches;
        if self.tangent_lost.is_none() {
            self.tangent_lost = sl.sub.tangent_lost.clone();
        }
        sl
    }

    /// A step of the sliding motion: to the next output instant, a switch of a free law, a
    /// law joining the set, or a held law leaving it.
    pub(super) fn step_sliding(&mut self) -> Result<StepEvent> {
        let nl = self.prop.laws.len();
        let sl = self.slide.as_mut().expect("sliding");
        match sl.sub.step()? {
            StepEvent::Sample { k, t } => {
                self.k = k;
                self.t = t;
                self.at_sample = true;
                self.switches_in_step = 0;
                Ok(StepEvent::Sample { k, t })
            }
            StepEvent::Switch { t, law, from, to } => {
                if let Some(root) = sl.sub.exit_at.take() {
                    let q = law - sl.base.n_free();
                    return self.leave(root, q, to);
                }
                if let Some(join) = sl.sub.join.take() {
                    return self.join_set(join);
                }
                // A free law switched inside the sliding motion.
                sl.reg = self.prop.regime_index(&sl.base.full_regime(sl.sub.reg, nl));
                let law = sl.base.free_laws[law];
                self.t = t;
                self.at_sample = false;
                self.switches += 1;
                Ok(StepEvent::Switch { t, law, from, to })
            }
        }
    }

    /// Free law `j.law` of the reduced stepper joins the held set.
    fn join_set(&mut self, j: Join) -> Result<StepEvent> {
        let nl = self.prop.laws.len();
        let (base, sub_reg, since) = {
            let sl = self.slide.as_ref().expect("sliding");
            (sl.base, sl.sub.reg, sl.since)
        };
        let l = base.free_laws[j.law];
        let mut x = vec![0.0; 2 * self.prop.n];
        base.lift(&j.xr, &mut x);
        let full = base.full_regime(sub_reg, nl);
        let mut set: Vec<(usize, usize)> = base.held.iter().map(|h| (h.law, h.th)).collect();
        set.push((l, j.th));
        if let Some(fail) = j.fail {
            // An accumulation: the larger set must hold the new law's force in its interval.
            let big = self
                .prop
                .sliding_base(&set)
                .map_err(|_| Error::numerical(fail.clone()))?;
            let mut xr = vec![0.0; 2 * big.nr()];
            big.reduce(&x, &mut xr);
            let q = big.held.iter().position(|h| h.law == l).expect("held");
            let f = big.force(q, sub_index(big, &full), &xr, j.t);
            if !(f > big.held[q].f_lo && f < big.held[q].f_up) {
                return Err(Error::numerical(fail));
            }
        }
        let y = self.slide_tangent_at(j.t);
        self.end_slide();
        self.enter_set(set, &x, j.t, &full, y, since)?;
        self.t = j.t;
        self.at_sample = false;
        self.switches += 1;
        self.switches_in_step += 1;
        Ok(StepEvent::Switch {
            t: j.t,
            law: l,
            from: full[l],
            to: full[l],
        })
    }

    /// Held law `q` leaves the set at `root` through `F_a` (`to == 0`, into the regime below)
    /// or `F_b` (into the regime above).
    fn leave(&mut self, root: Root, q: usize, to: usize) -> Result<StepEvent> {
        let nl = self.prop.laws.len();
        let t = root.t;
        let (base, sub_reg, since) = {
            let sl = self.slide.as_ref().expect("sliding");
            (sl.base, sl.sub.reg, sl.since)
        };
        let mut x = vec![0.0; 2 * self.prop.n];
        {
            let sl = self.slide.as_ref().expect("sliding");
            let rm = &base.prop.regimes[sub_reg];
            let mut xr = vec![0.0; 2 * base.nr()];
            rm.physical(&sl.sub.sc.root_z[..rm.nk()], t, base.prop.omega, &mut xr);
            base.lift(&xr, &mut x);
        }
        // The tangent at the exit instant, lifted with δu_P = δv_P = 0: the saltation of a
        // sliding exit is the identity (F_q = F_a or F_b there: the fields agree).
        let y_exit = self.slide_tangent_at(t);
        self.end_slide();
        let h = &base.held[q];
        let l = h.law;
        // Out through F_a: the regime below; through F_b: the regime above.
        let (rnew, side) = if to == 0 {
            (h.th, Side::Upper)
        } else {
            (h.th + 1, Side::Lower)
        };
        let mut full = base.full_regime(sub_reg, nl);
        full[l] = rnew;
        let rest: Vec<(usize, usize)> = base
            .held
            .iter()
            .filter(|o| o.law != l)
            .map(|o| (o.law, o.th))
            .collect();
        self.t = t;
        self.at_sample = false;
        if rest.is_empty() {
            self.sliding_time += t - since;
            self.reg = self.prop.regime_index(&full);
            self.place(&x);
            if let Some(y) = y_exit {
                self.tangent = Some(Tangent::new(self.prop, self.reg, &y));
            }
            self.forced = Some((l, side));
        } else {
            self.enter_set_skip(rest, &x, t, &full, y_exit, since, Some((l, side)))?;
        }
        self.switches += 1;
        self.switches_in_step += 1;
        Ok(StepEvent::Switch {
            t,
            law: l,
            from: if rnew == h.th { h.th + 1 } else { h.th },
            to: rnew,
        })
    }
}
