//! Every emission compiles on its own with `rustc -D warnings` and no
//! crates: the default (`std`, `f64`), `--float f32`, and `--no-std`
//! (`#![no_std]` against `libm` only, in both float types).

use codegen::{Float, Math, Options, Target};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The `liblibm-*.rlib` cargo built next to this test (a dev-dependency).
fn libm_rlib() -> (PathBuf, PathBuf) {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap().to_path_buf();
    let mut rlibs: Vec<PathBuf> = std::fs::read_dir(&deps)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.starts_with("liblibm-") && name.ends_with(".rlib")
        })
        .collect();
    rlibs.sort();
    let rlib = rlibs
        .pop()
        .expect("libm is a dev-dependency, so its rlib is built");
    (rlib, deps)
}

/// Compiles `crate_root` as a library; `Err` holds rustc's diagnostics.
fn rustc(crate_root: &Path, out_dir: &Path, libm: bool) -> Result<(), String> {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let mut cmd = Command::new(rustc);
    cmd.args(["--crate-type", "lib", "--edition", "2021", "-D", "warnings"])
        .arg("--out-dir")
        .arg(out_dir)
        .arg(crate_root);
    if libm {
        let (rlib, deps) = libm_rlib();
        cmd.arg("--extern")
            .arg(format!("libm={}", rlib.display()))
            .arg("-L")
            .arg(format!("dependency={}", deps.display()));
    }
    let output = cmd.output().map_err(|e| format!("cannot run rustc: {e}"))?;
    if output.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&output.stderr).into_owned())
    }
}

fn compile_every_model(float: Float, math: Math) {
    let target = Target { float, math };
    let dir = std::env::temp_dir().join(format!(
        "chassis-standalone-{}-{float:?}-{math:?}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let mut failures = Vec::new();
    for model in codegen::golden::model_files(&root()).unwrap() {
        let stem = model.file_stem().unwrap().to_string_lossy().into_owned();
        let src = std::fs::read_to_string(&model).unwrap();
        let options = Options {
            target,
            command: format!("chassis codegen models/{stem}.chassis"),
        };
        let code = codegen::generate_source(&src, &options).unwrap();
        let file = dir.join(format!("{stem}.rs"));
        std::fs::write(&file, &code).unwrap();
        let crate_root = match math {
            Math::Std => file,
            Math::Libm => {
                let root = dir.join(format!("{stem}_no_std.rs"));
                let wrapper = format!("#![no_std]\n#[path = \"{stem}.rs\"]\npub mod {stem};\n");
                std::fs::write(&root, wrapper).unwrap();
                root
            }
        };
        if let Err(e) = rustc(&crate_root, &dir, math == Math::Libm) {
            failures.push(format!("{stem} ({float:?}, {math:?}):\n{e}"));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn std_f64_compiles_alone() {
    compile_every_model(Float::F64, Math::Std);
}

#[test]
fn std_f32_compiles_alone() {
    compile_every_model(Float::F32, Math::Std);
}

#[test]
fn no_std_f64_compiles_against_libm_only() {
    compile_every_model(Float::F64, Math::Libm);
}

#[test]
fn no_std_f32_compiles_against_libm_only() {
    compile_every_model(Float::F32, Math::Libm);
}
