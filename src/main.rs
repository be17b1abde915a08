//! The `froth` binary: parses arguments, runs, turns the result into an exit code.

mod cli;

use clap::Parser;

fn main() {
    let parsed = cli::Cli::parse();
    let code = cli::execute(parsed).unwrap_or_else(|e| {
        eprintln!("error: {e}");
        cli::exit_code(&e)
    });
    std::process::exit(code);
}
