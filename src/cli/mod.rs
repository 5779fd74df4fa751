//! Command-line interface: a thin layer over the library. Parsing (clap) is separate from
//! building the model and from running; every command returns a `Result` and `main` maps errors
//! to exit codes: 2 for usage and input errors, 1 for runtime failures.

mod analyze;
pub mod args;
mod atlas;
mod continuation;
mod equilibrium;
mod figures;
mod fit;
pub mod linear_cmds;
mod output;
mod provenance;
mod reproduce;
mod ross;
mod runup;
pub mod simulate;
pub mod sweep;
mod sweep_merge;
mod sweep_slurm;

use args::{Cli, Command};
use clap::Parser;
use std::process::ExitCode;

/// A CLI error with its exit code.
#[derive(Debug)]
pub struct CliError {
    pub code: u8,
    pub message: String,
}

impl From<crate::Error> for CliError {
    fn from(e: crate::Error) -> Self {
        // A missing or unreadable file named by the user is bad input, not a runtime failure.
        let user_file = matches!(&e, crate::Error::Io { source, .. }
            if matches!(source.kind(), std::io::ErrorKind::NotFound
                | std::io::ErrorKind::PermissionDenied
                | std::io::ErrorKind::IsADirectory));
        CliError {
            code: if e.is_input() || user_file { 2 } else { 1 },
            message: e.to_string(),
        }
    }
}

impl CliError {
    pub fn usage(msg: impl Into<String>) -> Self {
        CliError {
            code: 2,
            message: msg.into(),
        }
    }
}

pub type CliResult<T> = std::result::Result<T, CliError>;

/// Let a closed stdout end the process quietly, as it ends `cat` or `grep`.
///
/// Rust ignores SIGPIPE, so `rotorfault … --json | head` made `println!` panic with a backtrace.
/// Restoring the default disposition makes the kernel end the process when the reader has gone,
/// which is what a pipeline expects (exit status 128 + 13 in the shell).
fn quiet_broken_pipe() {
    #[cfg(unix)]
    {
        extern "C" {
            fn signal(signum: i32, handler: usize) -> usize;
        }
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        // SAFETY: `signal` from the C library the binary already links; SIG_DFL installs no
        // handler of ours, so no Rust code runs in signal context.
        unsafe {
            signal(SIGPIPE, SIG_DFL);
        }
    }
}

/// Entry point of the `rotorfault` binary.
pub fn main() -> ExitCode {
    crate::deterministic();
    quiet_broken_pipe();
    provenance::start();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Modal(a) => linear_cmds::modal(a),
        Command::Critical(a) => linear_cmds::critical(a),
        Command::Campbell(a) => linear_cmds::campbell(a),
        Command::Unbalance(a) => linear_cmds::unbalance(a),
        Command::Simulate(a) => simulate::simulate(a),
        Command::Reproduce(a) => reproduce::reproduce(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::SweepMerge(a) => sweep_merge::sweep_merge(a),
        Command::Continue(a) => continuation::continuation(a),
        Command::ImportRoss(a) => ross::import_ross(a),
        Command::ExportRoss(a) => ross::export_ross(a),
        Command::Runup(a) => runup::runup(a),
        Command::Fit(a) => fit::fit(a),
        Command::Analyze(a) => analyze::analyze(a),
        Command::Equilibrium(a) => equilibrium::equilibrium(a),
        Command::Atlas(a) => atlas::atlas(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rotorfault: error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
