//! `chassis codegen FILE [--out FILE.rs] [--no-std] [--float f32]`: the
//! model's self-contained Rust step code.

use crate::args::FloatName;
use codegen::{Float, Math, Options, Target};
use std::path::{Path, PathBuf};

/// The emitted file for stdout, or (with `--out`) a line saying where it went.
pub fn run(
    file: &Path,
    out: Option<&PathBuf>,
    no_std: bool,
    float: FloatName,
) -> Result<String, String> {
    let src = std::fs::read_to_string(file)
        .map_err(|e| format!("error: cannot read `{}`: {e}", file.display()))?;
    let mut command = format!("chassis codegen {}", file.display());
    if let Some(out) = out {
        command.push_str(&format!(" --out {}", out.display()));
    }
    if no_std {
        command.push_str(" --no-std");
    }
    if float == FloatName::F32 {
        command.push_str(" --float f32");
    }
    let options = Options {
        target: Target {
            float: match float {
                FloatName::F64 => Float::F64,
                FloatName::F32 => Float::F32,
            },
            math: if no_std { Math::Libm } else { Math::Std },
        },
        command,
    };
    let code = codegen::generate_source(&src, &options)
        .map_err(|e| e.render(&file.display().to_string()))?;
    match out {
        None => Ok(code),
        Some(path) => {
            crate::output::csv::write_atomically(path, &code)?;
            Ok(format!("wrote {}\n", path.display()))
        }
    }
}
