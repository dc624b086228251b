//! `chassis verify [FILE...] [--json]`: every check of the `verify` library
//! on each model, as a table with one row per check and model.

use crate::output::checks::{table, to_json};
use std::io::Write;
use std::path::{Path, PathBuf};
use verify::CheckResult;

/// Runs every check on `files` (every `models/*.chassis` when empty),
/// writes the table (or with `json` one JSON object) to `out`, and fails
/// with a one-line summary when any check failed.
pub fn run(files: &[PathBuf], json: bool, out: &mut dyn Write) -> Result<(), String> {
    let files = if files.is_empty() {
        let dir = Path::new("models");
        let found = model_dsl::model_files(dir).map_err(|e| {
            format!("error: {e}; name the model files, or run from the directory holding `models/`")
        })?;
        if found.is_empty() {
            return Err("error: `models/` holds no `*.chassis` file".to_string());
        }
        found
    } else {
        files.to_vec()
    };
    let results = verify::run_all(&files);
    let report = if json {
        to_json(&results)
    } else {
        table(&results)
    };
    out.write_all(report.as_bytes())
        .map_err(|e| format!("error: cannot write the report: {e}"))?;
    let failed = results.iter().filter(|r| !r.passed).count();
    if failed == 0 {
        Ok(())
    } else {
        Err(format!(
            "error: {failed} of {} checks failed: {}",
            results.len(),
            failed_names(&results)
        ))
    }
}

/// `check (model)` of every failed result.
fn failed_names(results: &[CheckResult]) -> String {
    let names: Vec<String> = results
        .iter()
        .filter(|r| !r.passed)
        .map(|r| format!("{} ({})", r.check, r.model))
        .collect();
    names.join(", ")
}
