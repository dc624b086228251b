//! The `chassis` command line (`../shared/spec/cli.md`) as a library, so
//! that tests call commands in-process; `main.rs` is the binary around it.
//!
//! Each command is one module that imports shared helpers and never another
//! command (ripgrep's shape): [`args`] holds only the clap types, the
//! commands are `derive`, `simulate`, `dataset`, `codegen`, `paper`,
//! `experiment`, `identify`, `import` and `verify`; what they share is the runtime's errors in the
//! command line's words (`error`), `--at` and number parsing (`at`), model
//! files (`load`), the output (`output`: CSV, tables, plots, check tables)
//! and the experiments (`experiments`).
//!
//! ```
//! use clap::Parser;
//! let cli = chassis_cli::args::Cli::parse_from(["chassis", "derive", "../models/unicycle.chassis"]);
//! let mut out = Vec::new();
//! chassis_cli::run(cli, &mut out).unwrap();
//! assert!(String::from_utf8(out).unwrap().contains("mobility class"));
//! ```

pub mod args;
mod at;
mod codegen;
mod dataset;
mod derive;
mod error;
mod experiment;
mod experiments;
mod identify;
mod import;
mod jacobians;
mod load;
mod output;
mod paper;
mod simulate;
mod verify;

use args::{Cli, Command};
use std::io::Write;

/// Runs a parsed command line, writing its report to `out`. An `Err` is the
/// message for stderr; nothing has been written to `out` then, except by
/// `verify` and `identify`, which print their reports before reporting
/// failed checks or a fit that did not converge.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), String> {
    let report = match cli.command {
        Command::Derive {
            file,
            at,
            json,
            jacobians,
        } => derive::run(&file, &at, derive::Extras { json, jacobians })?,
        Command::Simulate(args) => simulate::run(&args)?,
        Command::Dataset(args) => dataset::run(&args)?,
        Command::Paper { out } => paper::run(&out)?,
        Command::Codegen {
            file,
            out,
            no_std,
            float,
        } => codegen::run(&file, out.as_ref(), no_std, float)?,
        Command::Experiment {
            name,
            out,
            integrator,
        } => experiment::run(name, out.as_deref(), integrator)?,
        Command::Identify(args) => return identify::run(&args, out),
        Command::Import(args) => import::run(&args)?,
        Command::Verify { files, json } => return verify::run(&files, json, out),
    };
    out.write_all(report.as_bytes())
        .map_err(|e| format!("error: cannot write the report: {e}"))
}
