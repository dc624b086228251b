//! The command line of `../shared/spec/cli.md`: names, flags and defaults.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;

/// Derive, simulate and generate code for wheeled mobile robots.
#[derive(Debug, Parser)]
#[command(name = "chassis", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Derive the constraint matrix, mobility class and kinematic model.
    Derive {
        /// The model file (`*.chassis`).
        file: PathBuf,
        /// Values for parameters, pose and steering angles: `NAME=VALUE,...`.
        #[arg(long, value_name = "NAME=VALUE,...")]
        at: Vec<String>,
        /// Print one JSON object instead of the human-readable report.
        #[arg(long)]
        json: bool,
    },
}

/// Runs a parsed command line, writing its report to `out`. An `Err` is the
/// message for stderr; nothing has been written to `out` then.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), String> {
    let report = match cli.command {
        Command::Derive { file, at, json } => crate::derive::run(&file, &at, json)?,
    };
    out.write_all(report.as_bytes())
        .map_err(|e| format!("error: cannot write the report: {e}"))
}

/// Reads a model file and parses it, errors rendered with the file's positions.
pub fn load_model(path: &std::path::Path) -> Result<model_dsl::Model, String> {
    let src = std::fs::read_to_string(path)
        .map_err(|e| format!("error: cannot read `{}`: {e}", path.display()))?;
    model_dsl::parse_str(&src).map_err(|e| e.render(&path.display().to_string()))
}
