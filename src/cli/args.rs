//! Command-line flags: one definition per flag, with its help.

use super::{CliError, CliResult};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "rotorfault",
    version,
    about = "Nonlinear rotordynamics with faults: FE rotor models, exact piecewise-linear solvers, and the analyses of the trade."
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Damped natural frequencies, damping ratios, log decrements and whirl at one speed.
    Modal(ModalArgs),
    /// Critical speeds: forward-whirl crossings of the 1X line.
    Critical(CriticalArgs),
    /// Campbell diagram over a speed range.
    Campbell(CampbellArgs),
    /// Steady-state unbalance response vs speed, with API 617 margins.
    Unbalance(UnbalanceArgs),
    /// Nonlinear time response at one speed: orbit, spectrum, Poincaré map, verdict.
    Simulate(SimulateArgs),
    /// Reproduce a published study: every figure and table, with the comparison.
    Reproduce(ReproduceArgs),
    /// Sweep case parameters in parallel: verdict table, bifurcation diagram, cascade, 2-D map.
    Sweep(SweepArgs),
    /// Merge the shards of a sweep (`sweep --shard I/N`) into the files the unsharded sweep
    /// writes, after checking that every point is present exactly once.
    SweepMerge(SweepMergeArgs),
    /// Continue a periodic orbit over one case parameter by shooting: Floquet multipliers,
    /// stable and unstable parts, located bifurcations.
    Continue(ContinueArgs),
    /// Read a ROSS `Rotor.save()` file and write the equivalent case file.
    ImportRoss(ImportRossArgs),
    /// Write a case as a ROSS `Rotor.save()` file (what ROSS cannot hold is named in warnings).
    ExportRoss(ExportRossArgs),
    /// Run-up or coast-down at a constant rate: 1X Bode and polar plots by order tracking,
    /// orbits, resonance peaks with API 617 amplification factors.
    Runup(RunupArgs),
    /// Static equilibrium with gravity and the nonlinear bearings at a speed: eccentricity
    /// ratio, attitude angle, load and linearised coefficients of each bearing.
    Equilibrium(EquilibriumArgs),
    /// Update case values (bounded least squares) to match measured critical speeds, modal
    /// frequencies and damping, or unbalance-response peaks.
    Fit(FitArgs),
    /// Analyse two probe signals from a CSV file (a machine or another code): harmonics and
    /// phases, full spectrum, orbit shape, Poincaré section, verdict.
    Analyze(AnalyzeArgs),
    /// Fault atlas: the healthy rig and each fault at three severities, steady and in a
    /// run-up, with spectra, full spectra, orbits, Bode plots and the computed signature table.
    Atlas(AtlasArgs),
}

#[derive(Args, Debug)]
pub struct AtlasArgs {
    /// The case file (TOML): its rig carries the faults.
    pub case: PathBuf,
    /// Override a case value: dotted TOML path, e.g. `speed_rpm=2000`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Write the page (index.html), figures, signature_table.csv and summary.json here.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Print the summary as JSON on stdout instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Running speed (r/min); default: the case's `speed_rpm`.
    #[arg(long, value_name = "RPM")]
    pub speed: Option<f64>,
    /// Short runs for CI (24 revolutions, run-ups of 90): the signatures are rougher.
    #[arg(long)]
    pub quick: bool,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// CSV file with a header line: a time column and two probe displacements (docs/analyze.md).
    #[arg(value_name = "SIGNALS.csv")]
    pub signals: PathBuf,
    /// Constant running speed (r/min); the time origin t = 0 is the keyphasor (φ = 0).
    #[arg(long, value_name = "RPM", required_unless_present = "keyphasor")]
    pub rpm: Option<f64>,
    /// Keyphasor column (name or 1-based position): a once-per-revolution pulse, each rising
    /// crossing of the level halfway between its minimum and maximum is φ = 0.
    #[arg(long, value_name = "COL", conflicts_with = "rpm")]
    pub keyphasor: Option<String>,
    /// Time, y and z columns, by name or 1-based position.
    #[arg(long, value_name = "T,Y,Z", default_value = "1,2,3")]
    pub columns: String,
    /// Unit of the time column.
    #[arg(long = "time-unit", default_value = "s", value_parser = ["s", "ms", "us"])]
    pub time_unit: String,
    /// Unit of the displacement columns (results are in m).
    #[arg(long, default_value = "m", value_parser = ["m", "mm", "um"])]
    pub unit: String,
    /// Samples per revolution of the resampled record (default: the file's mean, rounded).
    #[arg(long = "samples-per-rev", value_name = "N")]
    pub samples_per_rev: Option<usize>,
    /// Highest order drawn in the spectra (default: from the content, at least 4.5).
    #[arg(long = "max-order", value_name = "ORDER")]
    pub max_order: Option<f64>,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write figures (spectrum, full spectrum, orbit, Poincaré), harmonics.csv and
    /// summary.json into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct ImportRossArgs {
    /// The ROSS file (TOML, from `Rotor.save()`).
    pub rotor: PathBuf,
    /// Write the case here (default: standard output).
    #[arg(long, value_name = "CASE.toml")]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct ExportRossArgs {
    #[command(flatten)]
    pub common: CaseArgs,
}

#[derive(Args, Debug)]
pub struct RunupArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Start speed (r/min).
    #[arg(long, value_name = "RPM", required_unless_present = "profile")]
    pub from: Option<f64>,
    /// End speed (r/min); below --from for a coast-down.
    #[arg(long, value_name = "RPM", required_unless_present = "profile")]
    pub to: Option<f64>,
    /// Acceleration (r/min per s).
    #[arg(long, value_name = "RPM_PER_S")]
    pub rate: Option<f64>,
    /// Duration of the ramp (s), instead of --rate.
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// A speed table instead of the ramp: a CSV file of `t_s,rpm` rows (a header line and `#`
    /// comments allowed), linear between rows (a measured start-up with dwells, a coast-down);
    /// a table whose speed reverses (up then down: a nonlinear jump's hysteresis) is split
    /// into segments, each tracked on its own; excludes --from, --to, --rate and --duration.
    #[arg(long, value_name = "CSV", conflicts_with_all = ["from", "to", "rate", "duration"])]
    pub profile: Option<std::path::PathBuf>,
    /// Node (1-based) recorded and tracked; default: the case's `record_node` (else the journal
    /// on the loosened pedestal, else the last node), as for `simulate`.
    #[arg(long)]
    pub node: Option<usize>,
    /// Output samples per revolution at the largest speed.
    #[arg(long = "samples-per-rev", default_value_t = 64)]
    pub samples_per_rev: usize,
    /// Relative tolerance of the implicit integrator.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Absolute tolerance on displacements (m).
    #[arg(long, default_value_t = 1e-9)]
    pub atol: f64,
    /// Speeds (r/min) at which orbits are drawn; default: the peaks.
    #[arg(long = "orbit-at", value_name = "RPM", value_delimiter = ',')]
    pub orbit_at: Vec<f64>,
    /// Further orders to track besides 1X (e.g. `2,3`: a crack's 2X and 3X at 1/2 and 1/3 of
    /// a critical speed; `1/2,1/3` sub-harmonics): fractions `p/q` with q ≤ 12, or decimals
    /// within 1e-3 of one (`0.3333` is taken as 1/3, and the output says so); reported under
    /// "orders" in the JSON and drawn in orders.png.
    #[arg(long, value_name = "ORDER", value_delimiter = ',')]
    pub orders: Vec<String>,
    #[command(flatten)]
    pub reduce: ReduceArgs,
}

#[derive(Args, Debug)]
pub struct FitArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// `PATH=LO:HI`, a case value to fit between bounds, started from the case's value;
    /// comma-joined paths share one value (`shaft[0].length,shaft[2].length=0.01:0.04`).
    #[arg(long = "param", value_name = "PATH=LO:HI", required = true)]
    pub param: Vec<String>,
    /// `NAME=VALUE[±SIGMA]`: `critical[k]` (r/min), `mode[k]@RPM` (Hz, k-th forward mode),
    /// `damping[k]@RPM`, `peak_rpm[k]@NODE` (r/min), `peak_amplitude[k]@NODE` (m). SIGMA is
    /// absolute or `N%`; default 1 % of VALUE; `+-` for `±`.
    #[arg(long = "target", value_name = "NAME=VALUE", required = true)]
    pub target: Vec<String>,
    /// Speed grid of the unbalance responses behind `peak_*` targets (r/min), `START:STOP:STEP`.
    #[arg(long, default_value = "100:10000:50", value_name = "A:B:STEP")]
    pub speeds: String,
    /// Response direction of `peak_*` targets.
    #[arg(long, default_value = "y", value_parser = ["y", "z"])]
    pub dir: String,
    /// Iteration limit of the Levenberg–Marquardt loop.
    #[arg(long = "max-iter", default_value_t = 100)]
    pub max_iter: usize,
}

#[derive(Args, Debug)]
pub struct ContinueArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// `PATH=START:STOP`, e.g. `speed_rpm=1500:1900` or `pedestal[0].support.kb1=2e4:2e3`.
    #[arg(long = "param", value_name = "PATH=START:STOP")]
    pub param: String,
    /// Running speed (r/min) when the parameter is not `speed_rpm`; default: the case's.
    #[arg(long, value_name = "RPM")]
    pub speed: Option<f64>,
    /// Period of the orbit, in revolutions.
    #[arg(long, default_value_t = 1)]
    pub periods: usize,
    /// Revolutions of the time run at START that gives the first orbit guess.
    #[arg(long, default_value_t = 500)]
    pub transient: usize,
    /// Initial state of that time run, as in `simulate`: static equilibrium at rest, zero, or
    /// the linear steady state of the equilibrium's regime at t = 0. Default: `equilibrium` for
    /// a case with `[[fault]]` elements (as `simulate`), `linear` for the pedestal laws (a
    /// loose pedestal with gravity off rests exactly on its kink).
    #[arg(long, value_parser = ["equilibrium", "zero", "linear"])]
    pub initial: Option<String>,
    /// Node (1-based) whose vertical amplitude is reported and drawn; default: the case's
    /// `record_node` (else the journal on the loosened pedestal, else the last node).
    #[arg(long)]
    pub node: Option<usize>,
    /// Continuation method: `arclength` (pseudo-arclength, follows the branch through folds
    /// where it turns back) or `natural` (steps in the parameter, stops at a fold).
    #[arg(long, default_value = "arclength", value_parser = ["arclength", "natural"])]
    pub method: String,
    /// Engine of the period map and its monodromy: `auto` (the exact propagator where every
    /// law is piecewise affine, the implicit integrator when the case has `[[fault]]`
    /// elements), `exact` or `implicit`.
    #[arg(long, default_value = "auto", value_parser = ["auto", "exact", "implicit"])]
    pub integrator: String,
    /// Relative tolerance of the implicit integrator (shooting converges to 10× it).
    #[arg(long, default_value_t = 1e-9)]
    pub rtol: f64,
    /// Absolute tolerance of the implicit integrator on displacements (m); velocities use
    /// atol × the running speed in rad/s.
    #[arg(long, default_value_t = 1e-12)]
    pub atol: f64,
    #[command(flatten)]
    pub reduce: ReduceArgs,
}

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// `PATH=START:STOP:COUNT[:log]` or `PATH=[v1,v2,..]`; comma-joined specs move in lockstep;
    /// repeat the flag for a 2-D map. The speed is `speed_rpm`.
    #[arg(long = "param", value_name = "SPEC", required = true)]
    pub param: Vec<String>,
    #[command(flatten)]
    pub run: RunArgs,
    /// Continue a killed sweep in the same folder, skipping finished points.
    #[arg(long)]
    pub resume: bool,
    /// Replace a previous sweep in the folder.
    #[arg(long)]
    pub overwrite: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only shard I of N (0-based, like SLURM_ARRAY_TASK_ID) of an interleaved split of
    /// the points (point k belongs to shard k mod N), storing it in DIR/shards/ of the shared
    /// --out; `auto` reads SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT. Merge the shards
    /// with `rotorfault sweep-merge DIR`.
    #[arg(long, value_name = "I/N|auto")]
    pub shard: Option<String>,
    /// Instead of running, write DIR/sweep.sbatch (a Slurm array job of N tasks, one shard and
    /// one CPU each) and DIR/merge.sbatch (the merge, after all tasks succeed), and print the
    /// sbatch commands.
    #[arg(long, value_name = "N", conflicts_with = "shard")]
    pub sbatch: Option<usize>,
    /// sbatch options for both scripts, e.g. "--partition=short --time=2:00:00" (repeatable).
    #[arg(
        long = "sbatch-opt",
        value_name = "OPTS",
        allow_hyphen_values = true,
        requires = "sbatch"
    )]
    pub sbatch_opt: Vec<String>,
    /// With --sbatch: submit the array job and the merge job (afterok) with sbatch.
    #[arg(long, requires = "sbatch")]
    pub submit: bool,
}

#[derive(Args, Debug)]
pub struct SweepMergeArgs {
    /// The sweep's folder: the --out of its shards.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Print the merged points as one JSON object on stdout (as `sweep --json` does).
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// The study: `ma2013` (Ma, Huang, Zhang & Niu 2013).
    pub paper: String,
    /// Output folder (default `out/<paper>`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
    /// Short runs and coarse bifurcation diagrams (for CI).
    #[arg(long)]
    pub quick: bool,
    #[command(flatten)]
    pub reduce: ReduceArgs,
    /// Override applied to every run, e.g. `gravity.enabled=false` or
    /// `pedestal[0].support.model=full` (a choice the seed leaves open).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
}

/// Flags every command on a case takes.
#[derive(Args, Debug, Clone)]
pub struct CaseArgs {
    /// The case file (TOML).
    pub case: PathBuf,
    /// Override a case value: dotted TOML path, e.g. `pedestal[0].support.kb1=2e4`.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Write data files and figures into this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Linear regime of looseness supports: `contact` (k_b, c_b) or `bolts` (k_b1, c_b1).
    #[arg(long, default_value = "contact", value_parser = ["contact", "bolts"])]
    pub regime: String,
}

#[derive(Args, Debug)]
pub struct EquilibriumArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Spin speed (r/min); default: the case's `speed_rpm`.
    #[arg(long, value_name = "RPM")]
    pub speed: Option<f64>,
    /// Also find the stability threshold (onset of oil whirl) of the linearised model in this
    /// speed range (r/min), `MIN:MAX`.
    #[arg(long, value_name = "MIN:MAX")]
    pub threshold: Option<String>,
}

#[derive(Args, Debug)]
pub struct ModalArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Spin speed (r/min).
    #[arg(long, value_name = "RPM")]
    pub speed: f64,
    /// Number of modes to report.
    #[arg(long, default_value_t = 10)]
    pub modes: usize,
}

#[derive(Args, Debug)]
pub struct CriticalArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Speed range searched (r/min), `MIN:MAX`.
    #[arg(long, default_value = "100:30000", value_name = "MIN:MAX")]
    pub range: String,
    /// Leave out the Rayleigh damping (bearing damping stays): the speeds the Rayleigh
    /// calibration (`[damping.rayleigh]` without n1/n2) is fitted at. Default: with it.
    #[arg(long)]
    pub no_rayleigh: bool,
}

#[derive(Args, Debug)]
pub struct CampbellArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Speeds (r/min), `START:STOP:STEP`.
    #[arg(long, value_name = "A:B:STEP")]
    pub speeds: String,
    /// Number of modes drawn.
    #[arg(long, default_value_t = 8)]
    pub modes: usize,
}

#[derive(Args, Debug)]
pub struct UnbalanceArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    /// Speeds (r/min), `START:STOP:STEP`.
    #[arg(long, value_name = "A:B:STEP")]
    pub speeds: String,
    /// Response node (1-based). Default: the case's `record_node`, else the node of the first
    /// bearing on a pedestal (the faulted support), else the last node
    #[arg(long)]
    pub node: Option<usize>,
    /// Response direction.
    #[arg(long, default_value = "y", value_parser = ["y", "z"])]
    pub dir: String,
    /// Operating speed range for API 617 separation margins (r/min), `MIN:MAX`.
    #[arg(long, value_name = "MIN:MAX")]
    pub operating: Option<String>,
}

/// Flags of one nonlinear run (shared by `simulate` and `sweep`).
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Running speed (r/min); default: the case's `speed_rpm`.
    #[arg(long, value_name = "RPM")]
    pub speed: Option<f64>,
    /// Recorded revolutions (1200: lines of P1–P6, P8, P10, P12, P16 fall on spectrum bins, and
    /// the 0–1 test has its 1000 samples).
    #[arg(long, default_value_t = 1200)]
    pub revs: usize,
    /// Revolutions discarded before recording.
    #[arg(long, default_value_t = 500)]
    pub transient: usize,
    /// Samples per revolution.
    #[arg(long = "samples-per-rev", default_value_t = 256)]
    pub samples_per_rev: usize,
    /// Node recorded and classified (1-based). Default: the case's `record_node`, else the
    /// node of the first bearing on a pedestal (the faulted support), else the last node.
    #[arg(long)]
    pub node: Option<usize>,
    /// Integration method: `auto` (exact where every law is piecewise affine and the speed
    /// constant, implicit otherwise), `exact`, `implicit` (Radau IIA, error-controlled), or
    /// `newmark`.
    #[arg(long, default_value = "auto", value_parser = ["auto", "exact", "implicit", "newmark"])]
    pub method: String,
    /// Relative tolerance of the implicit integrator.
    #[arg(long, default_value_t = 1e-6)]
    pub rtol: f64,
    /// Absolute tolerance of the implicit integrator on displacements (m); velocities use
    /// atol × the running speed in rad/s.
    #[arg(long, default_value_t = 1e-9)]
    pub atol: f64,
    /// Newmark steps per revolution (with `--method newmark`).
    #[arg(long = "newmark-steps", default_value_t = 4096)]
    pub newmark_steps: usize,
    /// Initial state: static equilibrium at rest, zero, or the linear steady state of the
    /// equilibrium's regime at t = 0.
    #[arg(long, default_value = "equilibrium", value_parser = ["equilibrium", "zero", "linear"])]
    pub initial: String,
    /// Skip the Lyapunov exponent (about 40 % of a default run; chaos can then not be
    /// confirmed).
    #[arg(long = "no-lyapunov")]
    pub no_lyapunov: bool,
    /// Skip the shooting/Floquet confirmation of periodic candidates.
    #[arg(long = "no-floquet")]
    pub no_floquet: bool,
    #[command(flatten)]
    pub reduce: ReduceArgs,
}

/// Full or certified reduced model (every command that runs the nonlinear model).
#[derive(Args, Debug, Clone)]
pub struct ReduceArgs {
    /// `auto`: the smallest Craig–Bampton reduction whose certificate (receptance error at the
    /// fault and recorded DOFs, every regime, up to the Nyquist frequency) is below
    /// --reduce-tol, else the full model; `off`: the full model; `N`: N interior modes.
    #[arg(long, default_value = "auto", value_name = "auto|off|N")]
    pub reduce: crate::solve::reduce::ReduceChoice,
    /// Certificate below which `--reduce auto` reduces.
    #[arg(long = "reduce-tol", default_value_t = crate::solve::reduce::DEFAULT_TOL)]
    pub reduce_tol: f64,
}

impl ReduceArgs {
    /// The library's options.
    pub fn options(&self) -> crate::solve::reduce::ReduceOptions {
        crate::solve::reduce::ReduceOptions {
            choice: self.reduce,
            tol: self.reduce_tol,
        }
    }
}

#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub common: CaseArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Highest order drawn in spectrum.png (default: from the content, at least 4.5).
    #[arg(long = "max-order", value_name = "ORDER")]
    pub max_order: Option<f64>,
    /// Plane of poincare.png: `y,z` (the orbit plane) or a phase plane `y,vy` / `z,vz`; the
    /// verdict is taken in (y, z) either way, and poincare.csv holds all four.
    #[arg(long, default_value = "y,z", value_name = "y,z|y,vy|z,vz")]
    pub section: String,
}

/// Parse `A:B:STEP` (inclusive of B when it falls on the grid).
pub fn parse_step_range(flag: &str, s: &str) -> CliResult<Vec<f64>> {
    let parts: Vec<&str> = s.split(':').collect();
    let bad = |why: &str| CliError::usage(format!("{flag} {s}: {why} (expected START:STOP:STEP)"));
    if parts.len() != 3 {
        return Err(bad("three numbers needed"));
    }
    let v: Vec<f64> = parts
        .iter()
        .map(|p| {
            p.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{p}` is not a number")))
        })
        .collect::<CliResult<_>>()?;
    let (a, b, step) = (v[0], v[1], v[2]);
    if !(a.is_finite() && b.is_finite() && step.is_finite()) {
        return Err(bad("values must be finite"));
    }
    if a < 0.0 {
        return Err(bad("speeds must be non-negative"));
    }
    if step <= 0.0 || b <= a {
        return Err(bad("empty range: need STOP > START and STEP > 0"));
    }
    let n = ((b - a) / step + 1e-9).floor() as usize + 1;
    if n > 1_000_000 {
        return Err(bad("more than a million points"));
    }
    Ok((0..n).map(|i| a + step * i as f64).collect())
}

/// Parse `MIN:MAX`.
pub fn parse_pair(flag: &str, s: &str) -> CliResult<(f64, f64)> {
    let bad = |why: &str| CliError::usage(format!("{flag} {s}: {why} (expected MIN:MAX)"));
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 2 {
        return Err(bad("two numbers needed"));
    }
    let a: f64 = parts[0].trim().parse().map_err(|_| bad("not a number"))?;
    let b: f64 = parts[1].trim().parse().map_err(|_| bad("not a number"))?;
    if !(a.is_finite() && b.is_finite()) || a < 0.0 || b <= a {
        return Err(bad("need 0 <= MIN < MAX"));
    }
    Ok((a, b))
}

/// Parse `START:STOP` (any order, finite).
pub fn parse_any_pair(flag: &str, s: &str) -> CliResult<(f64, f64)> {
    let bad = |why: &str| CliError::usage(format!("{flag} {s}: {why} (expected START:STOP)"));
    let (a, b) = s.split_once(':').ok_or_else(|| bad("two numbers needed"))?;
    let a: f64 = a.trim().parse().map_err(|_| bad("not a number"))?;
    let b: f64 = b.trim().parse().map_err(|_| bad("not a number"))?;
    if !(a.is_finite() && b.is_finite()) || a == b {
        return Err(bad("need two different finite values"));
    }
    Ok((a, b))
}

/// Check a speed given on the command line.
pub fn check_speed(flag: &str, rpm: f64) -> CliResult<f64> {
    if !rpm.is_finite() || rpm < 0.0 {
        return Err(CliError::usage(format!(
            "{flag} {rpm}: speed must be a finite, non-negative r/min"
        )));
    }
    Ok(rpm)
}
