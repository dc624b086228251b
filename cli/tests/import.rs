//! `chassis import` (cli.md) as a user runs it: the model on stdout or in
//! `--out`, the warnings on stderr, an imported model simulated, and bad
//! input refused with a non-zero exit and nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn chassis(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_chassis"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("the chassis binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A scratch directory of this test's own.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chassis-import-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn import_prints_the_shipped_model_and_warns_of_massless_links() {
    let o = chassis(&[
        "import",
        "models/urdf/diff_drive.urdf",
        "--controllers",
        "models/urdf/diff_drive.yaml",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let shipped = std::fs::read_to_string(root().join("models/urdf/diff_drive.chassis")).unwrap();
    assert_eq!(text(&o.stdout), shipped);
    assert_eq!(
        text(&o.stderr),
        "warning: links without <inertial>, counted as massless: `base_footprint`, `lidar`\n"
    );
}

/// The imported differential drive under its wheel loops reaches the
/// rim speeds asked for, and moves as diff_drive_controller's odometry
/// says: `v = (v_r + v_l) / 2`, `omega = (v_r - v_l) / wheel_separation`.
#[test]
fn an_imported_model_simulates_to_its_controllers_odometry() {
    let dir = scratch("simulate");
    let model = dir.join("diff_drive.chassis");
    let csv = dir.join("run.csv");
    let o = chassis(&[
        "import",
        "models/urdf/diff_drive.urdf",
        "--controllers",
        "models/urdf/diff_drive.yaml",
        "--out",
        model.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(text(&o.stdout), format!("wrote {}\n", model.display()));
    let o = chassis(&[
        "simulate",
        model.to_str().unwrap(),
        "--duration",
        "3",
        "--dt",
        "0.01",
        "--setpoint",
        "left_wheel_joint=0.3,right_wheel_joint=0.5",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let table = std::fs::read_to_string(&csv).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let last: Vec<f64> = table
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let value = |name: &str| last[header.iter().position(|h| *h == name).unwrap()];
    assert!((value("t") - 3.0).abs() < 1e-12);
    assert!((value("v") - 0.4).abs() < 1e-4, "v = {}", value("v"));
    let omega = (0.5 - 0.3) / 0.30;
    assert!(
        (value("omega") - omega).abs() < 1e-4,
        "omega = {}",
        value("omega")
    );
    std::fs::remove_dir_all(dir).unwrap();
}

/// Runs `chassis import` on `urdf` (and `yaml`) written to files with
/// `--out`: the exit fails, stdout is empty, stderr holds `expected`, and
/// no model file (or its temporary) is left.
fn refused(name: &str, urdf: &str, yaml: Option<&str>, extra: &[&str], expected: &str) {
    let dir = scratch(name);
    let urdf_path = dir.join("robot.urdf");
    std::fs::write(&urdf_path, urdf).unwrap();
    let out = dir.join("robot.chassis");
    let mut args = vec![
        "import".to_string(),
        urdf_path.display().to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    if let Some(yaml) = yaml {
        let yaml_path = dir.join("controllers.yaml");
        std::fs::write(&yaml_path, yaml).unwrap();
        args.extend(["--controllers".into(), yaml_path.display().to_string()]);
    }
    args.extend(extra.iter().map(|a| a.to_string()));
    let o = chassis(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let stderr = text(&o.stderr);
    assert!(!o.status.success(), "{name}: exit {:?}", o.status);
    assert_eq!(text(&o.stdout), "", "{name}");
    assert!(
        stderr.contains(expected),
        "{name}: {stderr:?} lacks {expected:?}"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("chassis"))
        .collect();
    assert!(left.is_empty(), "{name}: left {left:?}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn bad_input_is_refused_with_its_position_and_nothing_is_written() {
    let diff_drive = std::fs::read_to_string(root().join("models/urdf/diff_drive.urdf")).unwrap();
    refused(
        "xml",
        "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n",
        None,
        &[],
        "robot.urdf:3:1: not well-formed XML",
    );
    refused(
        "xacro",
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  <xacro:include filename=\"w.xacro\"/>\n</robot>\n",
        None,
        &[],
        "robot.urdf:2:3: this is a xacro file, not a URDF; expand it first",
    );
    refused(
        "no-wheel",
        "<robot name=\"r\">\n  <link name=\"base_link\"/>\n</robot>\n",
        None,
        &[],
        "robot.urdf:2:3: no wheel below `base_link`",
    );
    refused(
        "no-radius",
        &diff_drive.replacen(
            "<cylinder radius=\"0.05\" length=\"0.03\"/>",
            "<box size=\"0.1 0.1 0.1\"/>",
            1,
        ),
        None,
        &[],
        "wheel joint `left_wheel_joint`: its link `left_wheel` has no `<cylinder>` or `<sphere>`",
    );
    refused(
        "loop",
        &diff_drive.replace(
            "<parent link=\"base_footprint\"/>",
            "<parent link=\"lidar\"/>",
        ),
        None,
        &[],
        "close a loop at link",
    );
    refused(
        "parent",
        &diff_drive.replace(
            "<parent link=\"base_footprint\"/>",
            "<parent link=\"chassis\"/>",
        ),
        None,
        &[],
        "joint `base_joint` names parent link `chassis`, which the URDF does not define",
    );
    refused(
        "yaml-joint",
        &diff_drive,
        Some("dd:\n  ros__parameters:\n    left_wheel_names: [left]\n    right_wheel_names: [right_wheel_joint]\n"),
        &[],
        "`dd.left_wheel_names` names joint `left`, which the URDF does not have",
    );
    refused(
        "swedish",
        &diff_drive,
        None,
        &["--swedish", "front=pi/4"],
        "error: `--swedish front=..`: ",
    );
    refused(
        "base",
        &diff_drive,
        None,
        &["--base", "chassis"],
        "error: `--base chassis`: ",
    );
}
