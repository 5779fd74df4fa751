//! Command-line interface (thin layer over the library).

use std::process::ExitCode;

/// Entry point of the `rotorfault` binary.
pub fn main() -> ExitCode {
    eprintln!("rotorfault: not yet implemented");
    ExitCode::from(1)
}
