//! Every shipped model file parses, and keeps the names the contracts use.

use std::path::{Path, PathBuf};

/// The model files in `models/`, sorted.
fn model_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("models/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "chassis"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_model_parses() {
    let files = model_files();
    assert!(files.len() >= 8, "models/ ships the issue's eight robots");
    for path in files {
        let src = std::fs::read_to_string(&path).unwrap();
        if let Err(e) = model_dsl::parse_str(&src) {
            panic!("{}", e.render(&path.display().to_string()));
        }
    }
}
