//! The `chassis` binary: a thin layer over the libraries. Argument parsing
//! and each command live in their own module so tests can call them.

mod args;
mod at;
mod car_turn;
mod codegen;
mod dataset;
mod derive;
mod error;
mod experiment;
mod jacobians;
mod paper;
mod plot;
mod simulate;
mod table;
mod verify;

use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = <args::Cli as clap::Parser>::parse();
    let mut stdout = std::io::stdout().lock();
    match args::run(cli, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}
