//! Where model files are: the one listing of a folder's models that the
//! generated code, `chassis verify` and the tests all enumerate.

use std::path::{Path, PathBuf};

/// The model files in `dir` (`*.chassis`), sorted by name.
pub fn model_files(dir: &Path) -> Result<Vec<PathBuf>, String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read `{}`: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "chassis"))
        .collect();
    files.sort();
    Ok(files)
}
