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
    /// Record an excitation run for identification (`switchblade excite --help` for its options)
    #[command(disable_help_flag = true)]
    Excite {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<String>,
    },
    /// Identify the robot's parameters from logs (`switchblade ident --help` for its options)
    #[command(disable_help_flag = true)]
    Ident {
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<String>,
    },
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
        Top::Excite { args } => forward("excite", args),
        Top::Ident { args } => forward("ident", args),
        Top::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "switchblade", &mut std::io::stdout());
            ExitCode::SUCCESS
        }
    }
}

/// The identification commands keep their own parser (sb-ident's `cli`).
fn forward(name: &str, args: Vec<String>) -> ExitCode {
    let all: Vec<String> = std::iter::once(name.to_string()).chain(args).collect();
    sb_ident::cli::main(&all).unwrap_or(ExitCode::from(2))
}
