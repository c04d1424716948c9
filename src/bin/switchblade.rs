//! The `switchblade` command line: run a scenario, write its MCAP log and plots; record an
//! excitation run and identify the robot's parameters from logs.
//!
//! `switchblade balance|traverse|climb|descend [options]` (sb-sim) and
//! `switchblade excite|ident [options]` (sb-ident); see `switchblade --help`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(code) = sb_ident::cli::main(&args) {
        return code;
    }
    if matches!(args.first().map(String::as_str), None | Some("--help" | "-h")) {
        print!("{}\n{}", switchblade::sim::cli::HELP, sb_ident::cli::SUMMARY);
        return if args.is_empty() { ExitCode::from(2) } else { ExitCode::SUCCESS };
    }
    switchblade::sim::cli::main(&args)
}
