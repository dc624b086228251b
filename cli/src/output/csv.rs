//! CSV files of runs held in memory (the experiments'), in `chassis
//! simulate`'s format, and the one way the command line writes a file.

use crate::error::message;
use chassis_runtime::columns::{body_velocity, columns};
use chassis_runtime::{csv, Runtime};
use model_dsl::sim::Trajectory;
use std::path::Path;

/// The CSV of cli.md for `trajectory`, a run of `runtime` ([`csv`]).
pub fn to_csv(runtime: &Runtime, trajectory: &Trajectory) -> String {
    let closed = trajectory.samples.iter().any(|s| !s.command.is_empty());
    let columns = columns(runtime, closed);
    let mut out = Vec::new();
    csv::header(&mut out, &columns);
    for s in &trajectory.samples {
        csv::row(&mut out, &columns, s, &body_velocity(runtime, s));
    }
    String::from_utf8(out).expect("the CSV is text")
}

/// Writes `contents` to `path` whole or not at all.
pub fn write_atomically(path: &Path, contents: &str) -> Result<(), String> {
    chassis_runtime::file::write_atomically(path, contents.as_bytes()).map_err(|e| message(&e))
}
