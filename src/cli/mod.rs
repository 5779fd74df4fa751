//! Command-line interface: a thin layer over the library. Parsing (clap) is separate from
//! building the model and from running; every command returns a `Result` and `main` maps errors
//! to exit codes: 2 for usage and input errors, 1 for runtime failures.

mod args;
mod continuation;
mod figures;
mod fit;
mod linear_cmds;
mod output;
mod reproduce;
mod simulate;
mod sweep;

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
            if matches!(source.kind(), std::io::ErrorKind::NotFound | std::io::ErrorKind::PermissionDenied));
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

/// Entry point of the `rotorfault` binary.
pub fn main() -> ExitCode {
    crate::deterministic();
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
        Command::Continue(a) => continuation::continuation(a),
        Command::Fit(a) => fit::fit(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("rotorfault: error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
