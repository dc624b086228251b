//! `dataset.json`: what a dataset is (the spec as run, the model, the
//! chassis version, the columns with their units, the counts), and the
//! check that an output folder holds nothing of another run.

use crate::dataset::Dataset;
use crate::table::ColumnInfo;
use crate::Error;
use serde_json::{json, Value};
use std::path::Path;

/// The file's name in the output folder.
pub const FILE: &str = "dataset.json";

/// The manifest of `dataset`. It is the same for every shard and machine
/// (no paths, times or host names), so shards sharing a folder agree on it.
pub fn manifest(dataset: &Dataset) -> Value {
    let spec = &dataset.spec;
    let columns = |list: Vec<ColumnInfo>| -> Value {
        list.into_iter()
            .map(|c| json!({"name": c.name, "type": c.kind, "unit": c.unit}))
            .collect()
    };
    json!({
        "chassis_version": env!("CARGO_PKG_VERSION"),
        "spec": spec.to_json(),
        "model": {
            "name": dataset.model_name,
            "sha256": dataset.model_sha256,
            "source": dataset.model_source,
        },
        "trajectories": spec.trajectories,
        "part_size": spec.part_size,
        "parts": spec.parts(),
        "files": {
            "samples": "samples/part-PPPPP.parquet",
            "trajectory_parts": "trajectories/part-PPPPP.parquet",
            "trajectories": "trajectories.parquet, or trajectories-shard-I-of-N.parquet per shard",
        },
        "columns": {
            "samples": columns(dataset.samples_columns()),
            "trajectories": columns(dataset.trajectories_columns()),
        },
    })
}

/// Checks that `out` holds no dataset other than `manifest`'s; `true` when
/// it holds this one's `dataset.json` already. Parts without a
/// `dataset.json` are another program's, and an error too.
pub fn check_folder(dataset: &Dataset, manifest: &Value, out: &Path) -> Result<bool, Error> {
    let path = out.join(FILE);
    if !path.exists() {
        let parts = out.join("samples");
        if parts.is_dir() && std::fs::read_dir(&parts).is_ok_and(|mut d| d.next().is_some()) {
            return Err(Error::Taken {
                what: format!("`{}` holds parts but no `{FILE}`", parts.display()),
            });
        }
        return Ok(false);
    }
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Error::new(format!("error: cannot read `{}`: {e}", path.display())))?;
    let found: Value = serde_json::from_str(&text).map_err(|e| Error::Taken {
        what: format!("`{}` is not a dataset manifest ({e})", path.display()),
    })?;
    // The spec's text, not its value: entries in another order draw in
    // another order, so they are another spec.
    let differs = [
        ("the chassis version", "chassis_version"),
        ("the spec", "spec"),
        ("the model", "model"),
    ]
    .into_iter()
    .find(|(_, key)| {
        found.get(key).map(Value::to_string) != manifest.get(key).map(Value::to_string)
    });
    if let Some((what, key)) = differs {
        let detail = match key {
            "model" => format!(
                "model `{}` with SHA-256 {} there, `{}` with {} here",
                found["model"]["name"].as_str().unwrap_or("?"),
                found["model"]["sha256"].as_str().unwrap_or("?"),
                dataset.model_name,
                dataset.model_sha256
            ),
            "spec" => format!(
                "there {}, here {}",
                found.get("spec").map_or_else(String::new, Value::to_string),
                manifest["spec"]
            ),
            _ => format!(
                "{} there, {} here",
                found.get(key).map_or_else(String::new, Value::to_string),
                manifest[key]
            ),
        };
        return Err(Error::Taken {
            what: format!(
                "`{}` holds a dataset made with other inputs: {what} changed ({detail}); resume it with the spec and model it was made with",
                out.display()
            ),
        });
    }
    Ok(true)
}

/// Writes `manifest` as `out/dataset.json`, whole or not at all.
pub fn write(out: &Path, manifest: &Value) -> Result<(), Error> {
    let mut text = serde_json::to_string_pretty(manifest).expect("a JSON value");
    text.push('\n');
    Ok(chassis_runtime::file::write_atomically(
        &out.join(FILE),
        text.as_bytes(),
    )?)
}
