//! [`ExactStepper`]: the state of an exact run and its step to the next output instant or
//! switch.

use super::super::modal::re_dot_many;
use super::bases::{affine_step, fill_level, rotation, Pts, ZERO};
use super::saltation::Tangent;
use super::search::{excluded, search, Ctx, Root, Scratch};
use super::threshold::Entry;
use super::{ExactPropagator, Side, StepEvent};
use crate::error::{Error, Result};
use faer::{c64, Mat};

/// A root with `|ṡ|` below this fraction of the size of its terms is a grazing: the regime is
/// then chosen from the motion ([`ExactPropagator::entry_at`]) rather than the sign of `ṡ`.
const GRAZING_REL: f64 = 1e-6;

#[path = "sliding_step.rs"]
mod sliding_step;
use sliding_step::{Join, Slide};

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
    /// A reduced stepper of a sliding motion: laws from this index on are exit laws, whose
    /// crossing ends the step with no switch.
    exit_from: Option<usize>,
    exit_at: Option<Root>,
    /// A reduced stepper of a sliding motion: a free law asks to be held too.
    join: Option<Join>,
    /// Steps of [`super::StepOptions::transient_stride`] output steps while they end at or
    /// before this sample ([`Self::coarse_until`]); 0: every step is one output step.
    coarse_to: u64,
    /// Look-ahead over the recorded samples ([`Self::step_in_window`]).
    win: Window,
}

/// The states at the next `len` samples, computed ahead when the segment they span was shown
/// free of crossings by one bound evaluation at its end.
#[derive(Debug, Clone)]
struct Window {
    /// `len` modal states, one per sample, `nk` apart.
    z: Vec<c64>,
    len: usize,
    pos: usize,
    /// The laws at the last state and its harmonic phasor.
    end: Option<(Pts, c64)>,
    /// No window is tried before this sample (the last one could not be excluded).
    retry_at: u64,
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
        if let Some((l, th)) = st.settle(x0, None) {
            st.begin_slide(l, th, x0, t0)?;
        }
        Ok(st)
    }

    /// On an active threshold at the current instant (a start, or a sliding motion just
    /// entered): choose the regime the motion enters for every law (but `skip`) that is on one.
    /// Returns the first law and threshold on which the motion slides instead, if any (the
    /// laws after it are then left to the sliding motion). Exit laws are not looked at.
    fn settle(&mut self, x0: &[f64], skip: Option<usize>) -> Option<(usize, usize)> {
        let prop = self.prop;
        let n = prop.n;
        let t0 = self.t;
        for l in 0..self.exit_from.unwrap_or(prop.laws.len()) {
            let law = &prop.laws[l];
            if Some(l) == skip {
                continue;
            }
            let s = law.law.functional.eval(&x0[..n]);
            let on = (0..law.thresholds().len()).find(|&i| {
                law.active[i]
                    && (s - law.thresholds()[i]).abs()
                        <= law.noise.max(1e-14 * law.thresholds()[i].abs())
            });
            let Some(th) = on else { continue };
            let reg = self.reg;
            let entry = prop.entry_at(l, th, reg, x0, t0, &mut self.sc);
            let r = match entry {
                Entry::Above => th + 1,
                Entry::Below => th,
                Entry::Undecided => prop.regimes[reg].regime[l],
                Entry::Slide => return Some((l, th)),
            };
            let base = reg - prop.regimes[reg].regime[l] * law.stride;
            self.reg = base + r * law.stride;
            self.place(x0);
            self.forced = Some((l, if r > th { Side::Lower } else { Side::Upper }));
        }
        None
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
            exit_from: None,
            exit_at: None,
            join: None,
            coarse_to: 0,
            win: Window {
                z: Vec::new(),
                len: 0,
                pos: 0,
                end: None,
                retry_at: 0,
            },
        }
    }

    /// Step over the samples up to index `k_end` in strides of
    /// [`super::StepOptions::transient_stride`] output steps: the samples inside a stride are
    /// not visited (no [`StepEvent::Sample`], no state to read there), for a transient that is
    /// not recorded. The motion is the same exact solution (the event search is exact on any
    /// segment); only its round-off differs. Switches and sliding are handled as on single
    /// steps: after a switch the motion goes on to the next output instant.
    pub fn coarse_until(&mut self, k_end: u64) {
        self.coarse_to = k_end;
        self.win.len = 0;
        self.win.pos = 0;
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
        self.win.len = 0;
        self.win.pos = 0;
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
    /// The laws on whose thresholds the motion slides now (ascending; empty when it does not).
    pub fn sliding_laws(&self) -> Vec<usize> {
        self.slide
            .as_ref()
            .map_or_else(Vec::new, |s| s.base.held.iter().map(|h| h.law).collect())
    }
    /// Why the tangent dynamics stopped being carried (a grazing of a force jump that the
    /// motion crosses), if they did. A sliding motion carries them (`exact::sliding`).
    pub fn tangent_lost(&self) -> Option<&str> {
        self.tangent_lost
            .as_deref()
            .or_else(|| self.slide.as_ref()?.sub.tangent_lost.as_deref())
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
                None => (sl.base.held_value(dof), 0.0),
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
        // Eight-lane dot products over the contiguous rows of V_w (the motion is untouched; the
        // recorded value moves at round-off against a sequential sum, see `modal::re_dot`).
        let u = (rm.xh[dof] * rot).re + rm.row_dot(dof, &self.zeta);
        let v = (rm.xh[n + dof] * rot).re + rm.row_dot(n + dof, &self.zeta);
        (u, v)
    }

    /// [`Self::dof`] of every DOF of `dofs` into `out` (the same length), bitwise: the
    /// displacement and velocity rows of `V_w` of three DOFs are read in one pass over `ζ`
    /// (`re_dot_many`; the rest two at a time).
    pub fn dofs(&self, dofs: &[usize], out: &mut [(f64, f64)]) {
        if self.slide.is_some() {
            for (o, &d) in out.iter_mut().zip(dofs) {
                *o = self.dof(d);
            }
            return;
        }
        let rm = &self.prop.regimes[self.reg];
        let (n, nk) = (self.prop.n, rm.nk());
        let rot = if self.rot.0 == self.t {
            self.rot.1
        } else {
            rotation(self.prop.omega, self.t)
        };
        let z = &self.zeta[..nk];
        let rows = &rm.vw_rows[..];
        let row = |r: usize| &rows[r * nk..(r + 1) * nk];
        // `(X_r e^{iΩt}).re`, as the complex product forms it (the same value).
        let harmonic = |r: usize| rm.xh[r].re * rot.re - rm.xh[r].im * rot.im;
        let out = &mut out[..dofs.len()];
        // The displacement and velocity rows of three DOFs in one pass over ζ, then pairs.
        let mut i = 0;
        while i + 3 <= dofs.len() {
            let (a, b, c) = (dofs[i], dofs[i + 1], dofs[i + 2]);
            let d = re_dot_many([a, n + a, b, n + b, c, n + c].map(row), z);
            out[i] = (harmonic(a) + d[0], harmonic(n + a) + d[1]);
            out[i + 1] = (harmonic(b) + d[2], harmonic(n + b) + d[3]);
            out[i + 2] = (harmonic(c) + d[4], harmonic(n + c) + d[5]);
            i += 3;
        }
        for (o, &a) in out[i..].iter_mut().zip(&dofs[i..]) {
            let d = re_dot_many([row(a), row(n + a)], z);
            *o = (harmonic(a) + d[0], harmonic(n + a) + d[1]);
        }
    }

    /// Start carrying `p` perturbation vectors, the columns of `y0` (2n × p), from now. While
    /// sliding they are first mapped by the entry projection (their `δu_p`, `δv_p` removed, see
    /// `exact::sliding`).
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
            let stride = u64::from(prop.opts.transient_stride);
            let coarse = self.at_sample && stride > 1 && self.k + stride <= self.coarse_to;
            let k_next = if coarse {
                self.k + stride
            } else {
                self.next_sample()
            };
            if !coarse && self.exit_from.is_none() {
                if let Some(ev) = self.step_in_window()? {
                    return Ok(ev);
                }
            }
            let t_next = self.t0 + k_next as f64 * prop.dt;
            let h = t_next - self.t;
            let reg = self.reg;
            let rm = &prop.regimes[reg];
            let nk = rm.nk();
            if h <= 0.0 {
                return Ok(self.finish_sample(k_next, t_next, None));
            }
            let full = self.at_sample;
            let lev0 = if coarse { 0 } else { prop.coarse };
            // ζ at the end of the segment.
            if !full {
                fill_level(&mut self.sc.lev[0], rm, reg, h);
            }
            {
                let tab = if full {
                    &prop.levels[reg][lev0]
                } else {
                    &self.sc.lev[0]
                };
                affine_step(&tab.e, &tab.pb, &self.zeta[..nk], &mut self.sc.end[..nk]);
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
                lev0,
                seg: h,
            };
            match search(&ctx, &mut self.sc, 0, self.t, h, fa, fb, self.forced)? {
                None => {
                    std::mem::swap(&mut self.zeta, &mut self.sc.end);
                    if let Some(tg) = self.tangent.as_mut() {
                        tg.age += h;
                    }
                    self.check_state(k_next, t_next, &fb)?;
                    self.rot = (t_next, rot_b);
                    return Ok(self.finish_sample(k_next, t_next, Some(fb)));
                }
                Some(r) if self.exit_from.is_some_and(|e| r.law >= e) => {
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

    /// The next sample from a window of [`super::StepOptions::transient_stride`] samples
    /// computed ahead, if there is one or one can be opened here: at a sample, the states at
    /// the next `w` samples are the same sequential steps `ζ ← e^{λ dt} ζ + dt φ₁ β` as single
    /// steps take, and when the laws at the last one exclude a crossing on the whole segment
    /// ([`search::excluded`]) the samples are handed out without evaluating the laws at each.
    /// The motion is bitwise that of single steps; a segment not excluded is stepped singly,
    /// and no window is tried again before its end.
    fn step_in_window(&mut self) -> Result<Option<StepEvent>> {
        let prop = self.prop;
        let rm = &prop.regimes[self.reg];
        let nk = rm.nk();
        if self.win.pos >= self.win.len {
            let w = prop.opts.transient_stride as usize;
            // Not on a bound crossed or touched at this instant (a start on a threshold): the
            // search takes its distance as 0 there, the window test does not.
            if w <= 1 || !self.at_sample || self.forced.is_some() || self.k < self.win.retry_at {
                return Ok(None);
            }
            let tab = prop.level(self.reg, 0);
            self.win.z.resize(w * 2 * prop.n, ZERO);
            for i in 0..w {
                let (done, rest) = self.win.z.split_at_mut(i * nk);
                let za = if i == 0 {
                    &self.zeta[..nk]
                } else {
                    &done[(i - 1) * nk..]
                };
                affine_step(&tab.e, &tab.pb, za, &mut rest[..nk]);
            }
            let t_end = self.t0 + (self.k + w as u64) as f64 * prop.dt;
            let fa = match self.last {
                Some(p) => p,
                None => prop.eval(self.reg, &self.zeta, self.t),
            };
            let (fb, rot) = prop.eval_rot(self.reg, &self.win.z[(w - 1) * nk..w * nk], t_end);
            let growth = prop.levels[self.reg][0].growth;
            if !excluded(prop, self.reg, growth, &fa, &fb, t_end - self.t) {
                self.win.retry_at = self.k + w as u64;
                return Ok(None);
            }
            self.win.len = w;
            self.win.pos = 0;
            self.win.end = Some((fb, rot));
        }
        let i = self.win.pos;
        self.win.pos += 1;
        let k_next = self.k + 1;
        let t_next = self.t0 + k_next as f64 * prop.dt;
        self.zeta[..nk].copy_from_slice(&self.win.z[i * nk..(i + 1) * nk]);
        if let Some(tg) = self.tangent.as_mut() {
            tg.age += t_next - self.t;
        }
        let last = if self.win.pos == self.win.len {
            self.win.end.take()
        } else {
            None
        };
        let rot = match last {
            Some((fb, rot)) => {
                self.check_state(k_next, t_next, &fb)?;
                rot
            }
            None => {
                if k_next / 64 != self.k / 64 {
                    self.check_norm(t_next)?;
                }
                rotation(prop.omega, t_next)
            }
        };
        self.rot = (t_next, rot);
        Ok(Some(self.finish_sample(k_next, t_next, last.map(|l| l.0))))
    }

    /// The index of the first output instant after the current time: `k + 1`, unless a switch
    /// inside a stride ([`Self::coarse_until`]) left the motion past it.
    fn next_sample(&self) -> u64 {
        let mut k = self.k + 1;
        while self.t0 + k as f64 * self.prop.dt < self.t && !self.at_sample {
            k += 1;
        }
        k
    }

    fn finish_sample(&mut self, k_next: u64, t_next: f64, fb: Option<Pts>) -> StepEvent {
        self.k = k_next;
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

    fn check_state(&self, k_next: u64, t: f64, pts: &Pts) -> Result<()> {
        // The full modal norm every 64 samples (it costs as much as a sample); in between, the
        // law values already at hand: a functional beyond the norm bound means the state is too,
        // and a state that grows by decades per sample makes the event search of the next steps
        // thrash (22 s before the 64th sample of a diverging seed rig without gravity).
        let bound = self.prop.opts.max_state_norm;
        let bad_s = pts[..self.prop.laws.len()]
            .iter()
            .any(|p| !(p.s.is_finite() && p.sd.is_finite()) || p.s.abs() > bound);
        if bad_s || k_next / 64 != self.k / 64 {
            self.check_norm(t)?;
        }
        Ok(())
    }

    /// The modal-norm bound on the state.
    fn check_norm(&self, t: f64) -> Result<()> {
        let nk = self.prop.regimes[self.reg].nk();
        {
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
        let grazing = prop.sd_within(old, &self.sc.root_z, l, r.sd, GRAZING_REL);
        let mut rnew = r.bound.enter;
        if grazing {
            self.form_root_state(old, r.t);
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
                    return self.begin_slide(l, th, &x, r.t).map(Some);
                }
            }
            let stays = (r.bound.side == Side::Upper) == (rnew <= th);
            if stays {
                // A touch: the motion returns into its band. It must move on: a touch found
                // again at the instant of the last one is a search that re-finds the root it
                // has just passed (see `search::refine`), reported rather than looped on.
                if r.t <= self.t && self.forced == Some((l, r.bound.side)) {
                    return Err(Error::numerical(format!(
                        "{}: the event search found the grazing touch at t = {:.15} s again",
                        law.name(),
                        r.t
                    )));
                }
                // Touch after touch of one bound within one output step: the motion hovers on
                // the threshold (within round-off, ṡ ≈ 0), an accumulation like chatter; it is
                // counted with the switches, so that it ends in sliding where that holds. Where
                // it does not (the force on the edge of its interval after a sliding exit) the
                // hover is free motion in the regime chosen, and the touches go on.
                if self.forced == Some((l, r.bound.side)) {
                    self.switches_in_step += 1;
                    if self.switches_in_step > prop.opts.max_switches_per_step
                        && !law.continuous[th]
                    {
                        if self.exit_from.is_some() {
                            return self.accumulation(r, rold, rold).map(Some);
                        }
                        if self.sliding_holds(l, th, r.t) {
                            let x = self.sc.x.clone();
                            self.age_tangent(r.t);
                            return self.begin_slide(l, th, &x, r.t).map(Some);
                        }
                    }
                }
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
            if !grazing {
                self.form_root_state(old, r.t);
            }
            return self.accumulation(r, rold, rnew).map(Some);
        }
        // The new regime's modal coordinates: from the physical state where a grazing formed
        // it, else by the pair's map (no physical state: `transition`).
        let rm_new = &prop.regimes[new];
        let nk_new = rm_new.nk();
        if grazing {
            rm_new.project(
                &self.sc.x,
                r.t,
                prop.omega,
                &mut self.sc.xtmp,
                &mut self.zeta[..nk_new],
            );
        } else {
            let nk_old = prop.regimes[old].nk();
            prop.transition(old, new).apply(
                &self.sc.root_z[..nk_old],
                rotation(prop.omega, r.t),
                &mut self.sc.acc,
                &mut self.zeta[..nk_new],
            );
        }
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

    /// The sliding condition on threshold `th` of law `l` alone at the root state `sc.x`:
    /// its constraint force inside `(F_a, F_b)`.
    fn sliding_holds(&self, l: usize, th: usize, t: f64) -> bool {
        let prop = self.prop;
        let Ok(base) = prop.sliding_base(&[(l, th)]) else {
            return false;
        };
        let mut xr = vec![0.0; 2 * base.nr()];
        base.reduce(&self.sc.x, &mut xr);
        let full = &prop.regimes[self.reg].regime;
        let f = base.force(0, sliding_step::sub_index(base, full), &xr, t);
        f > base.held[0].f_lo && f < base.held[0].f_up
    }

    /// Too many switches within one output step: an accumulation of impacts. On a force jump
    /// where the sliding condition holds it ends in sliding; otherwise the run stops.
    /// The physical state at the located root (`sc.root_z`, regime `reg`, time `t`) into `sc.x`.
    fn form_root_state(&mut self, reg: usize, t: f64) {
        let rm = &self.prop.regimes[reg];
        rm.physical(
            &self.sc.root_z[..rm.nk()],
            t,
            self.prop.omega,
            &mut self.sc.x,
        );
    }

    /// An accumulation of switches (`sc.x` holds the root state).
    fn accumulation(&mut self, r: Root, rold: usize, rnew: usize) -> Result<StepEvent> {
        let prop = self.prop;
        let l = r.law;
        let law = &prop.laws[l];
        let th = r.bound.th;
        let fail = format!(
            "{} switched more than {} times within one output step near t = {:.12} s \
             (threshold {:.6e}, regime {} ↔ {}) and no sliding motion holds there; if the run \
             starts on the threshold, --initial linear starts it away from it",
            law.name(),
            prop.opts.max_switches_per_step,
            r.t,
            r.bound.tau,
            rold,
            rnew
        );
        if law.continuous[th] {
            return Err(Error::numerical(fail));
        }
        let x = self.sc.x.clone();
        self.age_tangent(r.t);
        if self.exit_from.is_some() {
            // A reduced stepper: the full stepper checks the force of the larger set.
            return Ok(self.request_join(l, th, &x, r.t, Some(fail)));
        }
        if self.sliding_holds(l, th, r.t) {
            return self.begin_slide(l, th, &x, r.t);
        }
        Err(Error::numerical(fail))
    }
}
