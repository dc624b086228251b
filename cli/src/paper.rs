//! `chassis paper [--out DIR]`: the project's main job for a newcomer. For
//! the seed paper's robot it prints the derived matrix (13) and model (19),
//! runs both experiments with their plots, writes the generated step code,
//! runs the verification, and ends with where every file went.

use crate::args::{Experiment, IntegratorName};
use crate::error::message;
use crate::experiments::{self, PAPER_MODEL};
use crate::output::checks::table;
use crate::output::csv::write_atomically;
use crate::output::derivation;
use chassis_runtime::report::Report;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const ORIGIN: &str = "models/paper_diff_drive.chassis";

/// Everything, written under `dir`; the printed report, or the first error.
pub fn run(dir: &Path) -> Result<String, String> {
    let mut out = String::from(
        "chassis paper: the seed paper's differential-drive robot, derived, simulated, \
         generated and verified\n\n",
    );
    let model = model_dsl::parse_str(PAPER_MODEL).map_err(|e| e.render(ORIGIN))?;
    let derived = Report::new(&model, ORIGIN, &BTreeMap::new()).map_err(|e| message(&e))?;
    for warning in &derived.warnings {
        eprintln!("warning: {warning}");
    }
    out.push_str(&derivation::text(
        &derived.derivation,
        &derived.point.values,
        &derived.numeric,
    ));

    let mut files: Vec<PathBuf> = Vec::new();
    for e in [Experiment::OpenLoop, Experiment::ClosedLoop] {
        let report = experiments::run(e, &dir.join(e.name()), IntegratorName::Dopri)?;
        out.push('\n');
        out.push_str(&report.table);
        files.extend(report.files);
    }

    let code_path = dir.join("paper_diff_drive.rs");
    let options = codegen::Options {
        target: codegen::Target::default(),
        command: format!("chassis paper --out {}", dir.display()),
    };
    let code = codegen::generate_source(PAPER_MODEL, &options).map_err(|e| e.render(ORIGIN))?;
    write_atomically(&code_path, &code)?;
    files.push(code_path);

    let results = verify::check_source(ORIGIN, PAPER_MODEL);
    let table = table(&results);
    let table_path = dir.join("verification.txt");
    write_atomically(&table_path, &table)?;
    files.push(table_path);
    out.push_str("\nverification against the hand-written reference\n");
    out.push_str(&table);
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.check.as_str())
        .collect();

    out.push_str(&format!("\nwrote {} files:\n", files.len()));
    for f in &files {
        out.push_str(&format!("  {}\n", f.display()));
    }
    if failed.is_empty() {
        Ok(out)
    } else {
        Err(format!(
            "{out}\nerror: {} verification checks failed: {}",
            failed.len(),
            failed.join(", ")
        ))
    }
}
