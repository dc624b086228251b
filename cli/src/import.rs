//! `chassis import ROBOT.urdf [--controllers FILE.yaml] [--base LINK] [--out
//! FILE.chassis] [--swedish WHEEL=GAMMA]` (cli.md): a model file from a URDF
//! and its ros2_control parameters, the warnings on stderr.

use crate::args::ImportArgs;
use crate::at;
use crate::error::import_message;
use chassis_import::{Options, Source};
use std::path::Path;

/// The model for stdout, or (with `--out`) a line saying where it went.
pub fn run(args: &ImportArgs) -> Result<String, String> {
    let read = |path: &Path| {
        std::fs::read_to_string(path)
            .map_err(|e| format!("error: cannot read `{}`: {e}", path.display()))
    };
    let urdf = read(&args.urdf)?;
    let urdf_file = args.urdf.display().to_string();
    let controllers = args.controllers.as_deref().map(read).transpose()?;
    let controllers_file = args.controllers.as_ref().map(|p| p.display().to_string());
    let swedish = at::parse_assignments(&args.swedish, "--swedish")?;
    let options = Options {
        controllers: controllers
            .as_deref()
            .zip(controllers_file.as_deref())
            .map(|(text, file)| Source { text, file }),
        base: args.base.as_deref(),
        swedish: swedish.into_iter().collect(),
    };
    let imported = chassis_import::import(
        Source {
            text: &urdf,
            file: &urdf_file,
        },
        &options,
    )
    .map_err(|e| import_message(&e))?;
    for warning in &imported.warnings {
        eprintln!("warning: {warning}");
    }
    match &args.out {
        None => Ok(imported.model),
        Some(path) => {
            crate::output::csv::write_atomically(path, &imported.model)?;
            Ok(format!("wrote {}\n", path.display()))
        }
    }
}
