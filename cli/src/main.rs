//! The `chassis` binary: the command line of [`chassis_cli`], its report
//! on stdout, its error on stderr and a non-zero exit.

use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = <chassis_cli::args::Cli as clap::Parser>::parse();
    let mut stdout = std::io::stdout().lock();
    match chassis_cli::run(cli, &mut stdout) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}
