//! Every emission builds on its own, in a scratch crate whose
//! `[dependencies]` are exactly the lines its header names, under
//! `-D warnings`: the default (`std`, `f64`), `--float f32`, and `--no-std`
//! (a `#![no_std]` crate, in both float types) for every model.

use codegen::{Float, Math, Options, Target, SIM_PATH};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .canonicalize()
        .unwrap()
}

/// The `[dependencies]` lines of an emitted file's header.
fn header_dependencies(code: &str) -> Vec<String> {
    code.lines()
        .skip_while(|l| !l.starts_with("// Dependencies"))
        .skip(1)
        .take_while(|l| l.starts_with("//   "))
        .map(|l| l.trim_start_matches("//   ").to_string())
        .collect()
}

/// Builds every model's emission for `target` as modules of one crate whose
/// dependencies are the union of their headers' lines; `Err` holds cargo's
/// diagnostics.
fn build_every_model(float: Float, math: Math) -> Result<(), String> {
    let target = Target { float, math };
    let root = root();
    let name = format!("standalone-{float:?}-{math:?}").to_lowercase();
    let dir = root.join("target").join("standalone").join(&name);
    let src = dir.join("src");
    std::fs::create_dir_all(&src).unwrap();
    let mut dependencies = std::collections::BTreeSet::new();
    let mut lib = String::new();
    if math == Math::Libm {
        lib.push_str("#![no_std]\n");
    }
    for model in model_dsl::model_files(&root.join("models")).unwrap() {
        let stem = model.file_stem().unwrap().to_string_lossy().into_owned();
        let options = Options {
            target,
            command: format!("chassis codegen models/{stem}.chassis"),
        };
        let code =
            codegen::generate_source(&std::fs::read_to_string(&model).unwrap(), &options).unwrap();
        dependencies.extend(header_dependencies(&code));
        std::fs::write(src.join(format!("{stem}.rs")), &code).unwrap();
        lib.push_str(&format!("pub mod {stem};\n"));
    }
    std::fs::write(src.join("lib.rs"), lib).unwrap();
    let chassis = root.to_string_lossy();
    let lines: Vec<String> = dependencies
        .iter()
        .map(|l| l.replace(SIM_PATH.trim_end_matches("/sim"), &chassis))
        .collect();
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"{name}\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
             [workspace]\n\n[dependencies]\n{}\n",
            lines.join("\n")
        ),
    )
    .unwrap();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args(["build", "--quiet", "--offline"])
        .current_dir(&dir)
        .env(
            "CARGO_TARGET_DIR",
            root.join("target").join("standalone").join("build"),
        )
        .env("RUSTFLAGS", "-D warnings")
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if output.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&output.stderr).into_owned())
    }
}

fn builds(float: Float, math: Math) {
    if let Err(e) = build_every_model(float, math) {
        panic!("the {float:?} {math:?} emissions do not build alone:\n{e}");
    }
}

#[test]
fn std_f64_builds_alone() {
    builds(Float::F64, Math::Std);
}

#[test]
fn std_f32_builds_alone() {
    builds(Float::F32, Math::Std);
}

#[test]
fn no_std_f64_builds_against_its_header_only() {
    builds(Float::F64, Math::Libm);
}

#[test]
fn no_std_f32_builds_against_its_header_only() {
    builds(Float::F32, Math::Libm);
}

/// The header names the stepping crate for a robot with a step, and `libm`
/// exactly for `--no-std`.
#[test]
fn the_header_names_the_dependencies() {
    let paper = std::fs::read_to_string(root().join("models/paper_diff_drive.chassis")).unwrap();
    let kinematic = std::fs::read_to_string(root().join("models/two_steered.chassis")).unwrap();
    let emit = |src: &str, math| {
        let options = Options {
            target: Target {
                float: Float::F64,
                math,
            },
            command: String::new(),
        };
        header_dependencies(&codegen::generate_source(src, &options).unwrap())
    };
    assert_eq!(
        emit(&paper, Math::Std),
        ["chassis-sim = { path = \"<chassis>/sim\" }"]
    );
    assert_eq!(
        emit(&paper, Math::Libm),
        [
            "chassis-sim = { path = \"<chassis>/sim\", default-features = false }",
            "libm = \"0.2\""
        ]
    );
    assert!(
        emit(&kinematic, Math::Std).is_empty(),
        "kinematics need no crate"
    );
    assert_eq!(emit(&kinematic, Math::Libm), ["libm = \"0.2\""]);
}
