//! The `switchblade` command line: run a scenario, write its MCAP log and plots.
//!
//! `switchblade balance|traverse|climb|descend [options]` (see `switchblade --help`).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    switchblade::sim::cli::main(&args)
}
