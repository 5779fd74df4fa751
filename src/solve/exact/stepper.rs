//! [`ExactStepper`]: the state of an exact run and its step to the next output instant or
//! switch.

use super::bases::{fill_level, rotation, Pts, ZERO};
use super::saltation::Tangent;
use super::search::{search, Ctx, Root, Scratch};
use super::sliding::SlidingBase;
use super::threshold::Entry;
use super::{ExactPropagator, Side, StepEvent};
use crate::error::{Error, Result};
use faer::{c64, Mat};

/// A root with `|ṡ|` below this fraction of the size of its terms is a grazing: the regime is
/// then chosen from the motion ([`ExactPropagator::entry_at`]) rather than the sign of `ṡ`.
const GRAZING_REL: f64 = 1e-6;

/// A sliding motion in progress: the reduced stepper and where it slides.
#[derive(Debug, Clone)]
struct Slide<'p> {
    base: &'p SlidingBase,
    sub: ExactStepper<'p>,
    law: usize,
    th: usize,
    /// Regimes of the other laws (a combination index with this law's regime at `th`).
    reg: usize,
    since: f64,
    /// The carried perturbations lifted to the full state (2n × p), for [`ExactStepper::tangent`].
    y: Mat<f64>,
}

/// The state of an exact run: position in time, regime, modal coordinates, scratch.
#[derive(Debug, Clone)]
pub struct ExactStepper<'p> {
    prop: &'p ExactPropagator,
    reg: usize,
    t0: f64,
    k: u64,
    t: f64,
    at_sample: bool,
    /// The bound crossed at the current instant (its distance is taken as exactly 0).
    forced: Option<(usize, Side)>,
    zeta: Vec<c64>,
    last: Option<Pts>,
    /// `(t, e^{iΩt})` of the last evaluation at an output instant, for [`Self::dof`].
    rot: (f64, c64),
    sc: Scratch,
    switches: usize,
    switches_in_step: usize,
    tangent: Option<Tangent>,
    tangent_lost: Option<String>,
    slide: Option<Box<Slide<'p>>>,
    sliding_time: f64,
    /// A reduced stepper of a sliding motion: a crossing ends the step, with no switch.
    exit_only: bool,
    exit_at: Option<Root>,
}

impl<'p> ExactStepper<'p> {
    /// See [`ExactPropagator::stepper`].
    pub(crate) fn start(prop: &'p ExactPropagator, t0: f64, x0: &[f64]) -> Result<Self> {
        let n = prop.n;
        if x0.len() != 2 * n {
            return Err(Error::input(format!(
                "initial state has length {}, expected 2n = {}",
                x0.len(),
                2 * n
            )));
        }
        if !x0.iter().all(|v| v.is_finite()) {
            return Err(Error::input("initial state is not finite"));
        }
        let regime: Vec<usize> = prop
            .laws
            .iter()
            .map(|l| {
                let f = &l.law.functional;
                l.law.regime_at(f.eval(&x0[..n]), f.eval(&x0[n..]))
            })
            .collect();
        let mut st = Self::new_in(prop, t0, 0, t0, prop.regime_index(&regime));
        st.place(x0);
        // A start on an active threshold: the regime the motion enters.
        for l in 0..prop.laws.len() {
            let law = &prop.laws[l];
            let s = law.law.functional.eval(&x0[..n]);
            let on = (0..law.thresholds().len()).find(|&i| {
                law.active[i]
                    && (s - law.thresholds()[i]).abs()
                        <= law.noise.max(1e-14 * law.thresholds()[i].abs())
            });
            let Some(th) = on else { continue };
            let reg = st.reg;
            let entry = prop.entry_at(l, th, reg, x0, t0, &mut st.sc);
            let r = match entry {
                Entry::Above => th + 1,
                Entry::Below => th,
                Entry::Undecided => prop.regimes[reg].regime[l],
                Entry::Slide => {
                    st.enter_sliding(l, th, x0, t0)?;
                    return Ok(st);
                }
            };
            let base = reg - prop.regimes[reg].regime[l] * law.stride;
            st.reg = base + r * law.stride;
            st.place(x0);
            st.forced = Some((l, if r > th { Side::Lower } else { Side::Upper }));
        }
        Ok(st)
    }

    /// A stepper on the output grid `t0 + k·dt`, at time `t`, in regime combination `reg`, with
    /// a zero state (set it with [`Self::place`]).
    fn new_in(prop: &'p ExactPropagator, t0: f64, k: u64, t: f64, reg: usize) -> Self {
        let nn = 2 * prop.n;
        ExactStepper {
            prop,
            reg,
            t0,
            k,
            t,
            at_sample: t == t0 + k as f64 * prop.dt,
            forced: None,
            zeta: vec![ZERO; nn],
            last: None,
            rot: (f64::NAN, ZERO),
            sc: Scratch::new(nn),
            switches: 0,
            switches_in_step: 0,
            tangent: None,
            tangent_lost: None,
            slide: None,
            sliding_time: 0.0,
            exit_only: false,
            exit_at: None,
        }
    }

    /// Set the modal coordinates from the physical state `x` in the current regime.
    fn place(&mut self, x: &[f64]) {
        let rm = &self.prop.regimes[self.reg];
        let nk = rm.nk();
        rm.project(
            x,
            self.t,
            self.prop.omega,
            &mut self.sc.xtmp,
            &mut self.zeta[..nk],
        );
        self.last = None;
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Index of the last output instant reached (`t₀ + k·dt`).
    pub fn sample_index(&self) -> u64 {
        self.k
    }
    /// Length of the state `[u; v]` (2n).
    pub fn state_len(&self) -> usize {
        2 * self.prop.n
    }
    /// Current regimes, one per law (while sliding: the regime below the threshold).
    pub fn regime(&self) -> &[usize] {
        let reg = self.slide.as_ref().map_or(self.reg, |s| s.reg);
        &self.prop.regimes[reg].regime
    }
    /// Switches made so far (entering and leaving a sliding motion included).
    pub fn switches(&self) -> usize {
        self.switches
    }
    /// Intervals shorter than the time tolerance where a tangency could be neither excluded
    /// nor resolved into two crossings (no switch was made there).
    pub fn unresolved_touches(&self) -> usize {
        self.sc.touches + self.slide.as_ref().map_or(0, |s| s.sub.sc.touches)
    }
    /// Time spent sliding on a switching surface so far (s).
    pub fn sliding_time(&self) -> f64 {
        self.sliding_time + self.slide.as_ref().map_or(0.0, |s| self.t - s.since)
    }
    /// True while the motion slides on a threshold.
    pub fn is_sliding(&self) -> bool {
        self.slide.is_some()
    }
    /// Why the tangent dynamics stopped being carried (a grazing of a force jump that the
    /// motion crosses), if they did. A sliding motion carries them ([`super::sliding`]).
    pub fn tangent_lost(&self) -> Option<&str> {
        self.tangent_lost.as_deref()
    }

    /// Physical state `[u; v]` at the current time into `x` (length 2n). O(n²).
    pub fn state(&self, x: &mut [f64]) {
        if let Some(sl) = &self.slide {
            let mut xr = vec![0.0; sl.sub.state_len()];
            sl.sub.state(&mut xr);
            sl.base.lift(&xr, x);
            return;
        }
        let rm = &self.prop.regimes[self.reg];
        rm.physical(&self.zeta[..rm.nk()], self.t, self.prop.omega, x);
    }

    /// Displacement and velocity of DOF `dof` at the current time. O(n).
    pub fn dof(&self, dof: usize) -> (f64, f64) {
        if let Some(sl) = &self.slide {
            return match sl.base.reduced_dof(dof) {
                Some(j) => sl.sub.dof(j),
                None => (sl.base.u_p, 0.0),
            };
        }
        let rm = &self.prop.regimes[self.reg];
        let n = self.prop.n;
        // The phasor of the last sample's evaluation when at that sample (the same value).
        let rot = if self.rot.0 == self.t {
            self.rot.1
        } else {
            rotation(self.prop.omega, self.t)
        };
        // Two-lane dot products over the contiguous rows of V_w (the motion is untouched; the
        // recorded value moves at round-off against a sequential sum, see `row_dot`).
        let u = (rm.xh[dof] * rot).re + rm.row_dot(dof, &self.zeta);
        let v = (rm.xh[n + dof] * rot).re + rm.row_dot(n + dof, &self.zeta);
        (u, v)
    }

    /// Start carrying `p` perturbation vectors, the columns of `y0` (2n × p), from now. While
    /// sliding they are first mapped by the entry projection (their `δu_p`, `δv_p` removed, see
    /// [`super::sliding`]).
    pub fn set_tangent(&mut self, y0: &Mat<f64>) {
        if let Some(sl) = self.slide.as_mut() {
            sl.sub.set_tangent(&sl.base.reduce_cols(y0));
            sl.y = Mat::zeros(y0.nrows(), y0.ncols());
            return;
        }
        self.tangent = Some(Tangent::new(self.prop, self.reg, y0));
    }

    /// The perturbation vectors at the current time (2n × p), or `None` if none are carried
    /// (never set, or lost: [`Self::tangent_lost`]).
    pub fn tangent(&mut self) -> Option<&Mat<f64>> {
        if let Some(sl) = self.slide.as_mut() {
            let yr = sl.sub.tangent()?;
            sl.base.lift_cols(yr, &mut sl.y);
            return Some(&sl.y);
        }
        let tg = self.tangent.as_mut()?;
        tg.materialise(self.prop, self.reg);
        Some(&tg.y)
    }

    /// Scale every carried perturbation vector by `f` (renormalisation).
    pub fn scale_tangent(&mut self, f: f64) {
        if let Some(sl) = self.slide.as_mut() {
            sl.sub.scale_tangent(f);
            return;
        }
        if let Some(tg) = self.tangent.as_mut() {
            for j in 0..tg.z.ncols() {
                for i in 0..tg.z.nrows() {
                    tg.z[(i, j)] *= f;
                }
            }
        }
    }

    fn lose_tangent(&mut self, why: String) {
        self.tangent = None;
        if self.tangent_lost.is_none() {
            self.tangent_lost = Some(why);
        }
    }

    /// Advance to the next output instant or to the first switch before it, whichever comes
    /// first.
    pub fn step(&mut self) -> Result<StepEvent> {
        loop {
            if self.slide.is_some() {
                return self.step_sliding();
            }
            let prop = self.prop;
            let t_next = self.t0 + (self.k + 1) as f64 * prop.dt;
            let h = t_next - self.t;
            let reg = self.reg;
            let rm = &prop.regimes[reg];
            let nk = rm.nk();
            if h <= 0.0 {
                return Ok(self.finish_sample(t_next, None));
            }
            let full = self.at_sample;
            // ζ at the end of the segment.
            if !full {
                fill_level(&mut self.sc.lev[0], rm, reg, h);
            }
            {
                let tab = if full {
                    &prop.levels[reg][0]
                } else {
                    &self.sc.lev[0]
                };
                let za = &self.zeta[..nk];
                let zb = &mut self.sc.end[..nk];
                for j in 0..nk {
                    zb[j] = tab.e[j] * za[j] + tab.pb[j];
                }
            }
            let fa = match (full, self.last) {
                (true, Some(p)) => p,
                _ => prop.eval(reg, &self.zeta, self.t),
            };
            let (fb, rot_b) = prop.eval_rot(reg, &self.sc.end, t_next);
            self.sc.start[0][..nk].copy_from_slice(&self.zeta[..nk]);
            let ctx = Ctx {
                prop,
                reg,
                full,
                seg: h,
            };
            match search(&ctx, &mut self.sc, 0, self.t, h, fa, fb, self.forced)? {
                None => {
                    std::mem::swap(&mut self.zeta, &mut self.sc.end);
                    if let Some(tg) = self.tangent.as_mut() {
                        tg.age += h;
                    }
                    self.check_state(t_next, &fb)?;
                    self.rot = (t_next, rot_b);
                    return Ok(self.finish_sample(t_next, Some(fb)));
                }
                Some(r) if self.exit_only => {
                    self.exit_at = Some(r);
                    return Ok(StepEvent::Switch {
                        t: r.t,
                        law: r.law,
                        from: prop.regimes[reg].regime[r.law],
                        to: r.bound.enter,
                    });
                }
                Some(r) => {
                    if let Some(ev) = self.switch(r)? {
                        return Ok(ev);
                    }
                }
            }
        }
    }

    fn finish_sample(&mut self, t_next: f64, fb: Option<Pts>) -> StepEvent {
        self.k += 1;
        self.t = t_next;
        self.at_sample = true;
        self.forced = None;
        self.switches_in_step = 0;
        self.last = fb;
        StepEvent::Sample {
            k: self.k,
            t: t_next,
        }
    }

    fn check_state(&self, t: f64, pts: &Pts) -> Result<()> {
        let nk = self.prop.regimes[self.reg].nk();
        let bad_s = pts[..self.prop.laws.len()]
            .iter()
            .any(|p| !(p.s.is_finite() && p.sd.is_finite()));
        let check_all = bad_s || self.k % 64 == 0;
        if check_all {
            let norm: f64 = self.zeta[..nk]
                .iter()
                .map(|z| z.re.abs() + z.im.abs())
                .sum();
            if !norm.is_finite() || norm > self.prop.opts.max_state_norm {
                return Err(Error::numerical(format!(
                    "exact propagator: the state diverged (modal norm {norm:.3e} > {:.1e}) at \
                     t = {t:.9} s in regime {}",
                    self.prop.opts.max_state_norm,
                    self.regime()
                        .iter()
                        .map(|r| r.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
        }
        Ok(())
    }

    /// Act on the root `r`: switch regime (returns the event), or — at a grazing touch that
    /// the motion does not cross — continue in the same regime (returns `None`).
    fn switch(&mut self, r: Root) -> Result<Option<StepEvent>> {
        let prop = self.prop;
        let old = self.reg;
        let l = r.law;
        let law = &prop.laws[l];
        let rold = prop.regimes[old].regime[l];
        let th = r.bound.th;
        let rm_old = &prop.regimes[old];
        rm_old.physical(
            &self.sc.root_z[..rm_old.nk()],
            r.t,
            prop.omega,
            &mut self.sc.x,
        );
        let grazing = prop.sd_within(old, &self.sc.root_z, l, r.sd, GRAZING_REL);
        let mut rnew = r.bound.enter;
        if grazing {
            let x = std::mem::take(&mut self.sc.x);
            let entry = prop.entry_at(l, th, old, &x, r.t, &mut self.sc);
            self.sc.x = x;
            match entry {
                Entry::Above => rnew = th + 1,
                Entry::Below => rnew = th,
                Entry::Undecided => {}
                Entry::Slide => {
                    let x = self.sc.x.clone();
                    self.age_tangent(r.t);
                    return self.enter_sliding(l, th, &x, r.t).map(Some);
                }
            }
            let stays = (r.bound.side == Side::Upper) == (rnew <= th);
            if stays {
                // A touch: the motion returns into its band.
                std::mem::swap(&mut self.zeta, &mut self.sc.root_z);
                self.age_tangent(r.t);
                self.t = r.t;
                self.at_sample = false;
                self.forced = Some((l, r.bound.side));
                self.last = None;
                return Ok(None);
            }
        }
        let new = old - rold * law.stride + rnew * law.stride;
        self.switches_in_step += 1;
        self.switches += 1;
        if self.switches_in_step > prop.opts.max_switches_per_step {
            return self.accumulation(r, rold, rnew).map(Some);
        }
        // The new regime's modal coordinates.
        let rm_new = &prop.regimes[new];
        let nk_new = rm_new.nk();
        rm_new.project(
            &self.sc.x,
            r.t,
            prop.omega,
            &mut self.sc.xtmp,
            &mut self.zeta[..nk_new],
        );
        // Tangent: bring to the switch instant, apply the saltation matrix, re-project.
        if let Some(tg) = self.tangent.as_mut() {
            tg.age += r.t - self.t;
            tg.materialise(prop, old);
            if let Err(why) = tg.jump(prop, law, &r, rold, rnew, new, grazing) {
                self.lose_tangent(why);
            }
        }
        self.reg = new;
        self.t = r.t;
        self.at_sample = false;
        self.forced = Some((
            l,
            match r.bound.side {
                Side::Lower => Side::Upper,
                Side::Upper => Side::Lower,
            },
        ));
        self.last = None;
        Ok(Some(StepEvent::Switch {
            t: r.t,
            law: l,
            from: rold,
            to: rnew,
        }))
    }

    fn age_tangent(&mut self, t: f64) {
        if let Some(tg) = self.tangent.as_mut() {
            tg.age += t - self.t;
        }
    }

    /// Too many switches within one output step: an accumulation of impacts. On a force jump
    /// where the sliding condition holds it ends in sliding; otherwise the run stops.
    fn accumulation(&mut self, r: Root, rold: usize, rnew: usize) -> Result<StepEvent> {
        let prop = self.prop;
        let l = r.law;
        let law = &prop.laws[l];
        let th = r.bound.th;
        if !law.continuous[th] {
            if let Ok(base) = prop.sliding_base(l, th) {
                let mut xr = vec![0.0; base.prop.n * 2];
                base.reduce(&self.sc.x, &mut xr);
                let f = base.force(&xr, r.t);
                if f > base.f_lo && f < base.f_up {
                    let x = self.sc.x.clone();
                    self.age_tangent(r.t);
                    return self.enter_sliding(l, th, &x, r.t);
                }
            }
        }
        Err(Error::numerical(format!(
            "{} switched more than {} times within one output step near t = {:.12} s \
             (threshold {:.6e}, regime {} ↔ {}) and no sliding motion holds there; if the run \
             starts on the threshold, --initial linear starts it away from it",
            law.name(),
            prop.opts.max_switches_per_step,
            r.t,
            r.bound.tau,
            rold,
            rnew
        )))
    }

    /// Start sliding on threshold `th` of law `l` from state `x` (projected onto the surface) at
    /// time `t`.
    fn enter_sliding(&mut self, l: usize, th: usize, x: &[f64], t: f64) -> Result<StepEvent> {
        let prop = self.prop;
        let base = prop.sliding_base(l, th)?;
        let mut xr = vec![0.0; 2 * base.prop.n];
        base.reduce(x, &mut xr);
        let mut sub = ExactStepper::new_in(&base.prop, self.t0, self.k, t, 1);
        sub.exit_only = true;
        sub.place(&xr);
        let law = &prop.laws[l];
        let rcur = prop.regimes[self.reg].regime[l];
        let reg = self.reg - rcur * law.stride + th * law.stride;
        // Tangent: the entry projection (δu_p, δv_p removed), then the reduced propagator's.
        let mut y = Mat::zeros(0, 0);
        if let Some(mut tg) = self.tangent.take() {
            tg.materialise(prop, self.reg);
            sub.set_tangent(&base.reduce_cols(&tg.y));
            y = Mat::zeros(tg.y.nrows(), tg.y.ncols());
        }
        self.slide = Some(Box::new(Slide {
            base,
            sub,
            law: l,
            th,
            reg,
            since: t,
            y,
        }));
        self.t = t;
        self.switches += 1;
        self.switches_in_step = 0;
        Ok(StepEvent::Switch {
            t,
            law: l,
            from: rcur,
            to: rcur,
        })
    }

    /// A step of the sliding motion: to the next output instant, or out of the surface.
    fn step_sliding(&mut self) -> Result<StepEvent> {
        let sl = self.slide.as_mut().expect("sliding");
        match sl.sub.step()? {
            StepEvent::Sample { k, t } => {
                self.k = k;
                self.t = t;
                self.at_sample = true;
                self.switches_in_step = 0;
                Ok(StepEvent::Sample { k, t })
            }
            StepEvent::Switch { t, to, .. } => {
                let root = sl.sub.exit_at.take().expect("exit root");
                let rm = &sl.base.prop.regimes[sl.sub.reg];
                let mut xr = vec![0.0; 2 * sl.base.prop.n];
                rm.physical(
                    &sl.sub.sc.root_z[..rm.nk()],
                    root.t,
                    sl.base.prop.omega,
                    &mut xr,
                );
                let mut x = vec![0.0; 2 * self.prop.n];
                sl.base.lift(&xr, &mut x);
                // Tangent at the exit instant, lifted with δu_p = δv_p = 0: the saltation of a
                // sliding exit is the identity (the field is continuous there, F_* = F_a or F_b).
                sl.sub.age_tangent(root.t);
                let nn = 2 * self.prop.n;
                let y_exit = sl.sub.tangent().map(|yr| {
                    let mut y = Mat::zeros(nn, yr.ncols());
                    sl.base.lift_cols(yr, &mut y);
                    y
                });
                let (l, th, reg_below, since) = (sl.law, sl.th, sl.reg, sl.since);
                let touches = sl.sub.sc.touches;
                self.slide = None;
                self.sc.touches += touches;
                self.sliding_time += t - since;
                let law = &self.prop.laws[l];
                // Out through F_a: the regime below; through F_b: the regime above.
                let (rnew, side) = if to == 0 {
                    (th, Side::Upper)
                } else {
                    (th + 1, Side::Lower)
                };
                self.reg = reg_below + (rnew - th) * law.stride;
                self.t = t;
                self.at_sample = false;
                self.place(&x);
                if let Some(y) = y_exit {
                    self.tangent = Some(Tangent::new(self.prop, self.reg, &y));
                }
                self.forced = Some((l, side));
                self.switches += 1;
                self.switches_in_step += 1;
                Ok(StepEvent::Switch {
                    t,
                    law: l,
                    from: if rnew == th { th + 1 } else { th },
                    to: rnew,
                })
            }
        }
    }
}
