//! Model files, read and parsed with their errors' positions.

/// Reads a model file and parses it, errors rendered with the file's positions.
pub fn load_model(path: &std::path::Path) -> Result<model_dsl::Model, String> {
    chassis_runtime::load(path).map_err(|e| crate::error::message(&e))
}
