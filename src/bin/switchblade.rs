//! The `switchblade` command line (clap): run a scenario, write its MCAP log and plots; the
//! estimator study; record an excitation run and identify the robot's parameters from logs;
//! shell completions.
//!
//! `switchblade balance|traverse|climb|descend [options]` and `switchblade estimator-table`
//! (sb-sim), `switchblade excite|ident [options]` (sb-ident); `switchblade --help`,
//! `switchblade <command> --help`.

use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "switchblade",
    version,
    about = "Stair climbing via successive perching (Morozovsky & Bewley): closed-loop simulations, the estimator study, identification",
    arg_required_else_help = true,
    after_help = sb_ident::cli::SUMMARY
)]
struct Cli {
    #[command(subcommand)]
    command: Top,
}

#[derive(Subcommand, Debug)]
enum Top {
    #[command(flatten)]
    Sim(switchblade::sim::cli::Command),
    /// Record an excitation run for identification: the robot on a fixture, then on the edge,
    /// driven by multisines
    Excite(sb_ident::cli::ExciteArgs),
    /// Identify sigma, zeta, J, mu_k and c_T from logged runs (least squares and bounded least
    /// squares) and write a parameter file
    Ident(sb_ident::cli::IdentArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell)
    Completions {
        /// The shell
        shell: clap_complete::Shell,
    },
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    match cli.command {
        Top::Sim(command) => switchblade::sim::cli::run(command),
        Top::Excite(args) => sb_ident::cli::excite_main(&args),
        Top::Ident(args) => sb_ident::cli::ident_main(&args),
        Top::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "switchblade", &mut std::io::stdout());
            ExitCode::SUCCESS
        }
    }
}
