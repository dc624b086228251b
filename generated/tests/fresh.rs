//! The checked-in files in `generated/src` are exactly what `cargo regen`
//! writes today, and the check that says so catches a hand edit.

use codegen::golden::{check, expected_files, stale_files};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn checked_in_files_are_fresh() {
    if let Err(message) = check(&root()) {
        panic!("{message}");
    }
}

#[test]
fn every_model_has_a_checked_in_file() {
    let expected = expected_files(&root()).unwrap();
    let models = model_dsl::model_files(&root().join("models")).unwrap();
    // One file per model plus `lib.rs`.
    assert_eq!(expected.len(), models.len() + 1);
    assert!(models.len() >= 9, "models/ ships at least nine robots");
}

#[test]
fn generation_is_deterministic() {
    assert_eq!(
        expected_files(&root()).unwrap(),
        expected_files(&root()).unwrap()
    );
}

/// A test of the freshness test: one byte changed in memory is reported,
/// with that file's path and nothing else.
#[test]
fn an_edited_file_is_stale_in_memory() {
    let expected = expected_files(&root()).unwrap();
    let edited = expected[0].path.clone();
    let read = |p: &Path| {
        let f = expected.iter().find(|f| f.path == p)?;
        Some(if p == edited {
            f.contents.replacen("pub fn", "pub  fn", 1)
        } else {
            f.contents.clone()
        })
    };
    assert_eq!(stale_files(&expected, &read), vec![edited.clone()]);
    let missing = |p: &Path| (p != expected[1].path).then(|| read(p)).flatten();
    assert_eq!(stale_files(&expected, &missing).len(), 2);
}

/// The same on disk: a copy of the workspace's models and generated files
/// with one file edited by hand fails the check, naming the file and
/// `cargo regen`.
#[test]
fn a_hand_edit_on_disk_fails_the_check_with_the_refresh_command() {
    let src = root();
    let copy = std::env::temp_dir().join(format!("chassis-fresh-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&copy);
    for dir in ["models", "generated/src"] {
        std::fs::create_dir_all(copy.join(dir)).unwrap();
        for entry in std::fs::read_dir(src.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            // models/urdf/ (the importer's URDFs) is no model file
            if path.is_dir() {
                continue;
            }
            std::fs::copy(&path, copy.join(dir).join(path.file_name().unwrap())).unwrap();
        }
    }
    assert_eq!(check(&copy), Ok(()));
    let target = copy.join("generated/src/paper_diff_drive.rs");
    let text = std::fs::read_to_string(&target).unwrap();
    std::fs::write(&target, text.replacen("0.5", "0.6", 1)).unwrap();
    let message = check(&copy).unwrap_err();
    std::fs::remove_dir_all(&copy).unwrap();
    assert!(
        message.contains("generated/src/paper_diff_drive.rs"),
        "{message}"
    );
    assert!(
        message.contains("run `cargo regen` to refresh it"),
        "{message}"
    );
    assert!(!message.contains("unicycle"), "{message}");
}
