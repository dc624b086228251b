//! Model files and sources, read and parsed with their errors' positions.

use crate::Error;
use model_dsl::Model;
use std::path::Path;

/// Reads the model file at `path` and parses it; errors name the file.
pub fn load(path: &Path) -> Result<Model, Error> {
    parse(&read(path)?, &path.display().to_string())
}

/// The text of the model file at `path`, for a caller that keeps it (to
/// parse it again on other threads: a [`Model`] stays on its thread).
pub fn read(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        doing: "read",
        message: e.to_string(),
    })
}

/// Parses model text; errors name `origin` (a path, or a name the caller
/// chose for text that comes from no file).
pub fn parse(source: &str, origin: &str) -> Result<Model, Error> {
    model_dsl::parse_str(source).map_err(|e| Error::model(origin, e))
}
