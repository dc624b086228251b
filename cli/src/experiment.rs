//! `chassis experiment open-loop|closed-loop|car-turn [--out DIR]` (cli.md):
//! runs one of [`crate::experiments`] and lists what it wrote.

use crate::args::{Experiment, IntegratorName};
use std::path::{Path, PathBuf};

/// Runs `experiment` into `out` (default `out/<name>`); the table and the
/// files written.
pub fn run(
    experiment: Experiment,
    out: Option<&Path>,
    integrator: IntegratorName,
) -> Result<String, String> {
    let dir = out.map_or_else(
        || PathBuf::from("out").join(experiment.name()),
        Path::to_path_buf,
    );
    let report = crate::experiments::run(experiment, &dir, integrator)?;
    let mut text = report.table;
    text.push_str("\nwrote:\n");
    for f in &report.files {
        text.push_str(&format!("  {}\n", f.display()));
    }
    Ok(text)
}
