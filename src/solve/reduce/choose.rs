//! The model a piecewise run uses ([`choose`]): the smallest certified reduction under
//! `--reduce`, or the full model with the reason; reductions are cached per process.

use super::{ModelInfo, ReduceChoice, ReduceOptions, ReducedSystem, Reducer};
use crate::error::{Error, Result};
use crate::solve::PiecewiseSystem;

/// Reductions kept for reuse within one process (sweep points, study points and diagram
/// columns that share the system, the recorded DOFs, the resolution and the options: e.g.
/// points differing only in their start, revolutions or analyses). The key is the whole input
/// of [`choose`] compared exactly, so a hit returns what the computation would.
struct CacheEntry {
    sys: PiecewiseSystem,
    record: Vec<usize>,
    samples_per_rev: usize,
    opts: ReduceOptions,
    out: (Option<ReducedSystem>, ModelInfo),
}

/// At most this many reductions are kept (oldest dropped first).
const CACHE_SIZE: usize = 16;

static CACHE: std::sync::Mutex<Vec<CacheEntry>> = std::sync::Mutex::new(Vec::new());

fn same_system(a: &PiecewiseSystem, b: &PiecewiseSystem) -> bool {
    a.omega.to_bits() == b.omega.to_bits()
        && a.laws == b.laws
        && a.f_harmonic == b.f_harmonic
        && a.f_const == b.f_const
        && a.m == b.m
        && a.k == b.k
        && a.d == b.d
}

fn cached(
    sys: &PiecewiseSystem,
    record: &[usize],
    samples_per_rev: usize,
    opts: &ReduceOptions,
) -> Option<(Option<ReducedSystem>, ModelInfo)> {
    let cache = CACHE.lock().ok()?;
    cache
        .iter()
        .find(|e| {
            e.samples_per_rev == samples_per_rev
                && e.record == record
                && e.opts == *opts
                && same_system(&e.sys, sys)
        })
        .map(|e| e.out.clone())
}

fn remember(
    sys: &PiecewiseSystem,
    record: &[usize],
    samples_per_rev: usize,
    opts: &ReduceOptions,
    out: &(Option<ReducedSystem>, ModelInfo),
) {
    if let Ok(mut cache) = CACHE.lock() {
        if cache.len() >= CACHE_SIZE {
            cache.remove(0);
        }
        cache.push(CacheEntry {
            sys: sys.clone(),
            record: record.to_vec(),
            samples_per_rev,
            opts: *opts,
            out: out.clone(),
        });
    }
}

/// The model a run uses under `opts`: the reduced system (with its report) or `None` for the
/// full one, and what ran. `record` are the DOFs the run records; `samples_per_rev` its
/// resolution. A reduction that cannot be built (a singular interior) falls back to the full
/// model under `Auto` and is an error under `Modes`. Results are cached per process (see
/// `CacheEntry`): a sweep's points that share every input reduce once.
pub fn choose(
    sys: &PiecewiseSystem,
    record: &[usize],
    samples_per_rev: usize,
    opts: &ReduceOptions,
) -> Result<(Option<ReducedSystem>, ModelInfo)> {
    if opts.choice == ReduceChoice::Off {
        return Ok((None, ModelInfo::full(sys.n(), None)));
    }
    if let Some(hit) = cached(sys, record, samples_per_rev, opts) {
        return Ok(hit);
    }
    let out = choose_uncached(sys, record, samples_per_rev, opts)?;
    remember(sys, record, samples_per_rev, opts, &out);
    Ok(out)
}

fn choose_uncached(
    sys: &PiecewiseSystem,
    record: &[usize],
    samples_per_rev: usize,
    opts: &ReduceOptions,
) -> Result<(Option<ReducedSystem>, ModelInfo)> {
    let n = sys.n();
    match opts.choice {
        ReduceChoice::Off => Ok((None, ModelInfo::full(n, None))),
        ReduceChoice::Modes(m) => {
            let red = Reducer::new(sys, record, samples_per_rev)?;
            let ni = red.basis.n_interior();
            if m > ni {
                return Err(Error::input(format!(
                    "--reduce {m}: the model has only {ni} interior DOFs (at most {ni} modes)"
                )));
            }
            let r = red.reduce(m)?;
            let info = r.info();
            Ok((Some(r), info))
        }
        ReduceChoice::Auto => {
            if opts.tol.is_nan() || opts.tol <= 0.0 {
                return Err(Error::input(format!(
                    "--reduce-tol {}: must be positive",
                    opts.tol
                )));
            }
            let red = match Reducer::new(sys, record, samples_per_rev) {
                Ok(r) => r,
                Err(Error::Numerical(why)) => return Ok((None, ModelInfo::full(n, Some(why)))),
                Err(e) => return Err(e),
            };
            let mut found = red.smallest_certified(opts.tol)?;
            if found.0.is_none() {
                // The static load vectors were not enough: with the dynamic ones.
                if let Ok(Some(dynamic)) = red.with_dynamic_loads() {
                    let again = dynamic.smallest_certified(opts.tol)?;
                    let best = |b: Option<f64>| b.unwrap_or(f64::INFINITY);
                    if again.0.is_some() || best(again.1) < best(found.1) {
                        found = again;
                    }
                }
            }
            match found {
                (Some(r), _) => {
                    let info = r.info();
                    Ok((Some(r), info))
                }
                (None, best) => Ok((
                    None,
                    ModelInfo::full(
                        n,
                        Some(format!(
                            "no reduction of at most {} coordinates is certified below {:.1e} \
                             (best {:.1e})",
                            n / 2,
                            opts.tol,
                            best.unwrap_or(f64::INFINITY)
                        )),
                    ),
                )),
            }
        }
    }
}
