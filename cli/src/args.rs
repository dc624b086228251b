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
        /// Add the Jacobians for estimation and control (kinematic, and the
        /// slipping-mode dynamics); `--at` then also names their inputs.
        #[arg(long)]
        jacobians: bool,
    },
    /// Simulate the dynamics with friction and the internal loop; writes a CSV.
    Simulate(crate::simulate::SimulateArgs),
    /// Simulate many trajectories with sampled values and inputs; writes Parquet.
    Dataset(crate::dataset::DatasetArgs),
    /// Emit the model's self-contained Rust code (kinematics, dynamics, step).
    Codegen {
        /// The model file (`*.chassis`).
        file: PathBuf,
        /// The Rust file to write (default: stdout).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Emit `#![no_std]`-ready code that calls `libm` for float functions.
        #[arg(long)]
        no_std: bool,
        /// The floating-point type of the emitted code.
        #[arg(long, value_enum, default_value = "f64")]
        float: crate::codegen::FloatName,
    },
    /// The seed paper end to end: derivation, experiments, code, verification.
    Paper {
        /// The directory for everything it writes.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
    },
    /// Run an experiment: the seed paper's (Fig. 7-10) or the car's turn.
    Experiment {
        /// Which experiment.
        #[arg(value_enum)]
        name: crate::experiment::Experiment,
        /// The directory for the CSV files and plots (default `out/<name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The integrator: `dopri` (Dormand-Prince at `rtol = 1e-10`, `atol =
        /// 1e-12`) or `rk4` (classical RK4 at the 1 ms sample interval), to
        /// compare the two.
        #[arg(long, value_enum, default_value = "dopri", hide_possible_values = true)]
        integrator: crate::simulate::IntegratorName,
    },
    /// Check derived models against the hand-written references; non-zero exit on any failure.
    Verify {
        /// Model files (default: every `models/*.chassis`).
        files: Vec<PathBuf>,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
    },
}

/// Runs a parsed command line, writing its report to `out`. An `Err` is the
/// message for stderr; nothing has been written to `out` then, except by
/// `verify`, which prints its table before reporting failed checks.
pub fn run(cli: Cli, out: &mut dyn Write) -> Result<(), String> {
    let report = match cli.command {
        Command::Derive {
            file,
            at,
            json,
            jacobians,
        } => crate::derive::run(&file, &at, crate::derive::Extras { json, jacobians })?,
        Command::Simulate(args) => crate::simulate::run(&args)?,
        Command::Dataset(args) => crate::dataset::run(&args)?,
        Command::Paper { out } => crate::paper::run(&out)?,
        Command::Codegen {
            file,
            out,
            no_std,
            float,
        } => crate::codegen::run(&file, out.as_ref(), no_std, float)?,
        Command::Experiment {
            name,
            out,
            integrator,
        } => {
            let dir = out.unwrap_or_else(|| PathBuf::from("out").join(name.name()));
            let report = crate::experiment::run(name, &dir, integrator)?;
            let mut text = report.table;
            text.push_str("\nwrote:\n");
            for f in &report.files {
                text.push_str(&format!("  {}\n", f.display()));
            }
            text
        }
        Command::Verify { files, json } => return crate::verify::run(&files, json, out),
    };
    out.write_all(report.as_bytes())
        .map_err(|e| format!("error: cannot write the report: {e}"))
}

/// Reads a model file and parses it, errors rendered with the file's positions.
pub fn load_model(path: &std::path::Path) -> Result<model_dsl::Model, String> {
    chassis_runtime::load(path).map_err(|e| crate::error::message(&e))
}
