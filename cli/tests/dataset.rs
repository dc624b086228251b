//! `chassis dataset` against `../shared/spec/dataset.md`, through the real
//! binary: shards and thread counts give the same files, a trajectory is
//! `chassis simulate` with its values to the last bit, a killed run resumes
//! to the never-stopped one, PyArrow reads what `dataset.json` states, and
//! bad input is an error that writes nothing that looks complete.

mod common;

use arrow_array::cast::AsArray;
use arrow_array::types::{Float64Type, UInt64Type};
use arrow_array::{Array, RecordBatch};
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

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

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh scratch directory of this test's own.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("chassis-dataset-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a spec for the model `models/<model>.chassis` into `dir`.
fn spec(dir: &Path, name: &str, model: &str, body: &str) -> PathBuf {
    let path = dir.join(name);
    let model = root().join("models").join(format!("{model}.chassis"));
    std::fs::write(&path, format!("model = \"{}\"\n{body}", model.display())).unwrap();
    path
}

/// The paper's robot with sampled friction, mass, initial speed and forces:
/// 12 trajectories in 3 parts, short enough for a debug build.
const PAPER: &str = r#"
trajectories = 12
seed = 11
duration = 1.0
dt = 0.01
part_size = 4
[params]
m = { normal = [0.5, 0.05] }
"friction.mu_k" = { uniform = [0.03, 0.07] }
"friction.mu_s" = { uniform = [0.05, 0.09] }
"controller.force_limit" = 1.0
[initial]
v = { uniform = [-0.2, 0.2] }
phi = { choice = [0.0, 1.5] }
[input]
kind = "forces"
knot_interval = 0.25
range = [-0.6, 0.6]
"#;

fn run(spec: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "dataset",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend(extra);
    chassis(&args)
}

fn ok(o: Output) -> String {
    assert!(o.status.success(), "chassis failed: {}", stderr(&o));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Every file under `dir`, relative, sorted, with its bytes.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else {
                let name = path.strip_prefix(dir).unwrap().display().to_string();
                out.push((name, std::fs::read(&path).unwrap()));
            }
        }
    }
    out.sort();
    out
}

fn read(path: &Path) -> Vec<RecordBatch> {
    dataset::table::read_parquet(path).unwrap()
}

/// The values of a float64 column of `batches`, and a uint64 one.
fn floats(batches: &[RecordBatch], name: &str) -> Vec<f64> {
    batches
        .iter()
        .flat_map(|b| {
            b.column_by_name(name)
                .unwrap_or_else(|| panic!("no column {name}"))
                .as_primitive::<Float64Type>()
                .values()
                .to_vec()
        })
        .collect()
}

fn uints(batches: &[RecordBatch], name: &str) -> Vec<u64> {
    batches
        .iter()
        .flat_map(|b| {
            b.column_by_name(name)
                .unwrap()
                .as_primitive::<UInt64Type>()
                .values()
                .to_vec()
        })
        .collect()
}

#[test]
fn three_shards_write_the_whole_runs_files_and_threads_change_nothing() {
    let dir = scratch("shards");
    let spec = spec(&dir, "spec.toml", "paper_diff_drive", PAPER);
    let whole = dir.join("whole");
    ok(run(&spec, &whole, &["--jobs", "1"]));
    let two = dir.join("two-threads");
    ok(run(&spec, &two, &["--jobs", "2"]));
    assert_eq!(files(&whole), files(&two), "--jobs 1 and --jobs 2 differ");

    // Three shards sharing one folder, as on a cluster's file system.
    let shared = dir.join("shared");
    for i in 0..3 {
        ok(run(
            &spec,
            &shared,
            &["--shard", &format!("{i}/3"), "--jobs", "2"],
        ));
    }
    for p in 0..3 {
        for folder in ["samples", "trajectories"] {
            let name = format!("{folder}/part-{p:05}.parquet");
            assert_eq!(
                std::fs::read(whole.join(&name)).unwrap(),
                std::fs::read(shared.join(&name)).unwrap(),
                "{name} of shard {p}/3 differs from the whole run's"
            );
        }
    }
    assert_eq!(
        std::fs::read(whole.join("dataset.json")).unwrap(),
        std::fs::read(shared.join("dataset.json")).unwrap()
    );
    // The shards' trajectories files hold the whole run's rows.
    let whole_rows = read(&whole.join("trajectories.parquet"));
    let mut gathered: Vec<(u64, u64)> = Vec::new();
    for i in 0..3 {
        let b = read(&shared.join(format!("trajectories-shard-{i}-of-3.parquet")));
        let (k, m) = (uints(&b, "trajectory"), floats(&b, "m"));
        gathered.extend(k.iter().zip(&m).map(|(k, m)| (*k, m.to_bits())));
    }
    gathered.sort_by_key(|g| g.0);
    let expected: Vec<(u64, u64)> = uints(&whole_rows, "trajectory")
        .iter()
        .zip(floats(&whole_rows, "m"))
        .map(|(k, m)| (*k, m.to_bits()))
        .collect();
    assert_eq!(gathered, expected);
    assert_eq!(expected.len(), 12);
}

fn manifest(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("dataset.json")).unwrap()).unwrap()
}

/// A list column's values at `row`.
fn list(batches: &[RecordBatch], name: &str, row: usize) -> Vec<f64> {
    let column = batches[0].column_by_name(name).unwrap().as_list::<i32>();
    column
        .value(row)
        .as_primitive::<Float64Type>()
        .values()
        .to_vec()
}

/// The arguments of `chassis simulate` that re-run trajectory `row` of the
/// trajectories table `rows`, built as a user would from `dataset.json`
/// and the row: the model, duration, sample interval and integrator of the
/// spec; every `[params]` value as `--at`, every `[initial]` value as
/// `--initial`, the input's knots as `--force` or `--setpoint T:..`, the
/// steering's as `--steer` (`beta_` knots) or `--delta` (`delta_` knots).
fn simulate_args(
    manifest: &serde_json::Value,
    rows: &[RecordBatch],
    row: usize,
    csv: &Path,
) -> Vec<String> {
    let spec = &manifest["spec"];
    let number = |v: &serde_json::Value| v.as_f64().unwrap().to_string();
    let mut args: Vec<String> = vec![
        "simulate".into(),
        spec["model"].as_str().unwrap().into(),
        "--duration".into(),
        number(&spec["duration"]),
        "--dt".into(),
        number(&spec["dt"]),
        "--out".into(),
        csv.display().to_string(),
    ];
    match spec["integrator"].as_str().unwrap() {
        "dopri" => args.extend([
            "--rtol".into(),
            number(&spec["rtol"]),
            "--atol".into(),
            number(&spec["atol"]),
        ]),
        _ => args.extend([
            "--integrator".into(),
            "rk4".into(),
            "--step".into(),
            number(&spec["step"]),
        ]),
    }
    let values = |key: &str| -> Vec<String> {
        spec[key]
            .as_object()
            .unwrap()
            .keys()
            .map(|name| format!("{name}={}", floats(rows, name)[row]))
            .collect()
    };
    for (flag, key) in [("--at", "params"), ("--initial", "initial")] {
        let given = values(key);
        if !given.is_empty() {
            args.extend([flag.to_string(), given.join(",")]);
        }
    }
    let columns: Vec<String> = manifest["columns"]["trajectories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["name"].as_str().unwrap().to_string())
        .collect();
    let knot_t = list(rows, "knot_t", row);
    match spec["input"]["kind"].as_str() {
        Some("forces") => {
            for name in columns.iter().filter(|c| c.starts_with("F_")) {
                let knots: Vec<String> = knot_t
                    .iter()
                    .zip(list(rows, name, row))
                    .map(|(t, f)| format!("{t}:{f}"))
                    .collect();
                args.extend([
                    "--force".into(),
                    format!("{}={}", &name[2..], knots.join(",")),
                ]);
            }
        }
        Some("setpoints") => {
            let components: Vec<&String> = columns
                .iter()
                .filter(|c| c.starts_with("setpoint_"))
                .collect();
            for (i, t) in knot_t.iter().enumerate() {
                let values: Vec<String> = components
                    .iter()
                    .map(|c| format!("{}={}", &c["setpoint_".len()..], list(rows, c, row)[i]))
                    .collect();
                args.extend(["--setpoint".into(), format!("{t}:{}", values.join(","))]);
            }
        }
        _ => {}
    }
    let lists: Vec<&String> = columns
        .iter()
        .zip(manifest["columns"]["trajectories"].as_array().unwrap())
        .filter(|(_, c)| c["type"] == "list<float64>")
        .map(|(name, _)| name)
        .collect();
    for (flag, prefix) in [("--steer", "beta_"), ("--delta", "delta_")] {
        for name in lists.iter().filter(|c| c.starts_with(prefix)) {
            let knots: Vec<String> = knot_t
                .iter()
                .zip(list(rows, name, row))
                .map(|(t, angle)| format!("{t}:{angle}"))
                .collect();
            args.extend([
                flag.into(),
                format!("{}={}", &name[prefix.len()..], knots.join(",")),
            ]);
        }
    }
    args
}

/// Runs trajectory `k` of the dataset in `out` through `chassis simulate`
/// and compares its CSV with the trajectory's samples, every number to the
/// last bit.
fn assert_reproduced(out: &Path, k: u64) {
    let manifest = manifest(out);
    let part_size = manifest["part_size"].as_u64().unwrap();
    let p = k / part_size;
    let rows = read(&out.join(format!("trajectories/part-{p:05}.parquet")));
    let row = uints(&rows, "trajectory")
        .iter()
        .position(|t| *t == k)
        .unwrap();
    let status = rows[0]
        .column_by_name("status")
        .unwrap()
        .as_string::<i32>()
        .value(row)
        .to_string();
    assert_eq!(status, "ok", "trajectory {k}");
    let csv = out.join(format!("trajectory-{k}.csv"));
    let args = simulate_args(&manifest, &rows, row, &csv);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    ok(chassis(&refs));
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let expected: Vec<&str> = manifest["columns"]["samples"]
        .as_array()
        .unwrap()
        .iter()
        .skip(1)
        .map(|c| c["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        header, expected,
        "the samples' columns are chassis simulate's"
    );
    let samples = read(&out.join(format!("samples/part-{p:05}.parquet")));
    let trajectory = uints(&samples, "trajectory");
    let mine: Vec<usize> = (0..trajectory.len())
        .filter(|i| trajectory[*i] == k)
        .collect();
    let csv_rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(csv_rows.len(), mine.len(), "trajectory {k}: sample count");
    for (j, name) in header.iter().enumerate() {
        let column = samples[0].column_by_name(name).unwrap();
        for (csv_row, &i) in csv_rows.iter().zip(&mine) {
            let cell = csv_row[j];
            if let Some(flags) = column.as_boolean_opt() {
                assert_eq!(
                    cell == "1",
                    flags.value(i),
                    "trajectory {k}, {name}, row {i}"
                );
            } else {
                let value = column.as_primitive::<Float64Type>().value(i);
                let parsed: f64 = cell.parse().unwrap();
                assert_eq!(
                    parsed.to_bits(),
                    value.to_bits(),
                    "trajectory {k}, {name} at row {i}: chassis simulate {parsed}, the dataset {value}; run: chassis {}",
                    args.join(" ")
                );
            }
        }
    }
}

/// A trajectory picked at random (`CHASSIS_TEST_TRAJECTORY` picks it by
/// hand), printed so that a failure can be repeated.
fn pick(n: u64) -> u64 {
    let k = std::env::var("CHASSIS_TEST_TRAJECTORY")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| {
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .subsec_nanos();
            u64::from(nanos) % n
        });
    eprintln!("trajectory {k} of {n} (CHASSIS_TEST_TRAJECTORY={k} repeats this)");
    k
}

#[test]
fn a_random_trajectory_is_chassis_simulate_with_its_values_to_the_last_bit() {
    let dir = scratch("reproduce");
    let spec = spec(&dir, "spec.toml", "paper_diff_drive", PAPER);
    let out = dir.join("out");
    ok(run(&spec, &out, &["--jobs", "2"]));
    assert_reproduced(&out, pick(12));
}

/// Omnidirectional robots in closed loop: `omni3`'s wheel loop and
/// `mecanum4`'s body loop with three channels, tracking piecewise-constant
/// setpoints (and RK4 for one of them).
#[test]
fn omnidirectional_robots_track_sampled_setpoints_as_chassis_simulate_does() {
    let dir = scratch("setpoints");
    let cases = [
        (
            "omni3",
            r#"
trajectories = 4
seed = 3
duration = 1.0
dt = 0.02
integrator = "rk4"
step = 0.005
part_size = 2
[params]
"friction.mu_k" = { uniform = [0.03, 0.05] }
"controller.kp" = { choice = [4.0, 6.0] }
[input]
kind = "setpoints"
knot_interval = 0.4
setpoint = { one = [-0.5, 0.5], two = [-0.5, 0.5], three = [-0.5, 0.5] }
"#,
        ),
        (
            "mecanum4",
            r#"
trajectories = 4
seed = 5
duration = 1.0
dt = 0.02
part_size = 3
[params]
m = { uniform = [9.0, 11.0] }
"body.inertia" = { uniform = [0.3, 0.5] }
[initial]
v_y = { uniform = [-0.1, 0.1] }
[input]
kind = "setpoints"
knot_interval = 0.3
setpoint = { v = [-0.3, 0.3], v_y = [-0.3, 0.3], omega = [-0.5, 0.5] }
"#,
        ),
    ];
    for (i, (model, body)) in cases.into_iter().enumerate() {
        let spec = spec(&dir, &format!("{model}-{i}.toml"), model, body);
        let out = dir.join(format!("{model}-{i}"));
        ok(run(&spec, &out, &[]));
        let manifest = manifest(&out);
        let names: Vec<&str> = manifest["columns"]["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["name"].as_str().unwrap())
            .collect();
        assert!(
            names.iter().any(|n| n.starts_with("u_")),
            "closed loop has the commands: {names:?}"
        );
        assert_reproduced(&out, pick(4));
    }
}

/// Steered robots with sampled steering: the car pushed open loop, the
/// tricycle under its speed loop (its one mobility velocity `eta_1`), both
/// steered through angles drawn at every knot around straight ahead
/// (`beta_front_right = 2 pi/3` for the car, `beta_front = pi/2` for the
/// tricycle); then the same from straight ahead, `delta = { .. }`, and a
/// tricycle started at a sampled `delta_front` that it keeps.
#[test]
fn steered_robots_follow_sampled_steering_as_chassis_simulate_does() {
    let dir = scratch("steer");
    let cases = [
        (
            "car",
            r#"
trajectories = 4
seed = 7
duration = 1.0
dt = 0.02
part_size = 2
[params]
"friction.mu_k" = { uniform = [0.02, 0.04] }
[initial]
v = { uniform = [0.2, 0.4] }
[input]
kind = "forces"
knot_interval = 0.25
range = [0.0, 0.6]
steer = { front_right = [1.8, 2.4] }
"#,
        ),
        (
            "car",
            r#"
trajectories = 4
seed = 11
duration = 1.0
dt = 0.02
part_size = 4
[initial]
v = { uniform = [0.2, 0.4] }
[input]
kind = "setpoints"
knot_interval = 0.5
setpoint = { v = [0.2, 0.8] }
steer = { front_right = [1.8, 2.4] }
"#,
        ),
        (
            "tricycle",
            r#"
trajectories = 4
seed = 9
duration = 1.0
dt = 0.02
integrator = "rk4"
step = 0.005
part_size = 4
[input]
kind = "setpoints"
knot_interval = 0.5
setpoint = { eta_1 = [-2.0, -1.0] }
steer = { front = [1.2, 1.9] }
"#,
        ),
        (
            "car",
            r#"
trajectories = 4
seed = 13
duration = 1.0
dt = 0.02
part_size = 4
[initial]
v = { uniform = [0.2, 0.4] }
[input]
kind = "setpoints"
knot_interval = 0.5
setpoint = { v = [0.2, 0.8] }
delta = { front_right = [-0.3, 0.3] }
"#,
        ),
        (
            "tricycle",
            r#"
trajectories = 4
seed = 5
duration = 1.0
dt = 0.02
part_size = 4
[initial]
delta_front = { uniform = [-0.3, 0.3] }
[input]
kind = "setpoints"
knot_interval = 0.5
setpoint = { v = [0.2, 0.8] }
"#,
        ),
    ];
    for (i, (model, body)) in cases.into_iter().enumerate() {
        let spec = spec(&dir, &format!("{model}-{i}.toml"), model, body);
        let out = dir.join(format!("{model}-{i}"));
        ok(run(&spec, &out, &[]));
        let manifest = manifest(&out);
        let unit = manifest["columns"]["trajectories"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| {
                let name = c["name"].as_str().unwrap();
                name.starts_with("beta_") || name.starts_with("delta_")
            })
            .map(|c| c["unit"].as_str().unwrap().to_string());
        assert_eq!(unit.as_deref(), Some("rad"), "the steering column");
        if body.contains("setpoint = { v =") {
            // The car's forward speed, recorded under the spec's name (issue 30).
            let names: Vec<&str> = manifest["columns"]["trajectories"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| c["name"].as_str().unwrap())
                .collect();
            assert!(names.contains(&"setpoint_v"), "{names:?}");
        }
        assert_reproduced(&out, pick(4));
    }
}

/// A run killed (SIGKILL, nothing to clean up) after its first parts, then
/// resumed, gives the files of a run that was never stopped; the killed run
/// leaves no part under its final name that is not whole.
#[test]
fn a_killed_run_resumes_to_the_never_stopped_one() {
    let dir = scratch("resume");
    // 40 parts of 2 trajectories, a part a few tens of milliseconds in a
    // debug build: the kill lands after the second part, long before the end.
    let body = PAPER
        .replace("trajectories = 12", "trajectories = 80")
        .replace("part_size = 4", "part_size = 2");
    let spec = spec(&dir, "spec.toml", "paper_diff_drive", &body);
    let never = dir.join("never-stopped");
    ok(run(&spec, &never, &["--jobs", "2"]));

    let out = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_chassis"))
        .args([
            "dataset",
            spec.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--jobs",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let complete = |out: &Path| {
        std::fs::read_dir(out.join("samples")).map_or(0, |d| {
            d.filter(|e| {
                let name = e
                    .as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .into_owned();
                name.starts_with("part-") && name.ends_with(".parquet")
            })
            .count()
        })
    };
    let started = Instant::now();
    while complete(&out) < 2 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it was killed"
        );
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "no part after two minutes"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let at_kill = complete(&out);
    assert!(
        at_kill < 40,
        "killed in the middle, not after all {at_kill} parts"
    );
    assert!(!out.join("trajectories.parquet").exists());
    // Every part under its final name is whole: it reads back with its rows.
    for entry in std::fs::read_dir(out.join("samples")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with("part-") {
            let rows: usize = read(&path).iter().map(RecordBatch::num_rows).sum();
            assert_eq!(rows, 2 * 101, "{name}");
        } else {
            assert!(
                name.starts_with('.') && name.ends_with(".partial"),
                "{name} looks like a part"
            );
        }
    }
    let report = ok(run(&spec, &out, &["--resume", "--jobs", "2"]));
    assert!(
        report.contains(&format!("; {at_kill} parts already there;")),
        "the resumed run skips the {at_kill} complete parts: {report}"
    );
    assert_eq!(
        files(&out),
        files(&never),
        "resumed and never-stopped runs differ"
    );
}

/// PyArrow reads both tables with the names, types and units that
/// `dataset.json` states, and finds statistics on `trajectory` and `t` but on
/// no other float column of the samples. It needs Python with `pyarrow`: `CHASSIS_PYTHON`
/// names the interpreter (`.ci/run` sets up `target/pyvenv` and sets it);
/// without one the test says so and passes, except under CI (`CI` set),
/// where a missing PyArrow is a failure.
#[test]
fn pyarrow_reads_the_columns_dataset_json_states() {
    let Some(python) = common::pyarrow_python(&root()) else {
        return;
    };
    let dir = scratch("pyarrow");
    let spec = spec(&dir, "spec.toml", "paper_diff_drive", PAPER);
    let out = dir.join("out");
    ok(run(&spec, &out, &[]));
    let script = r#"
import json, sys
import pyarrow.parquet as pq
out = sys.argv[1]
manifest = json.load(open(f"{out}/dataset.json"))
types = {"uint64": "uint64", "float64": "double", "bool": "bool",
         "string": "string", "list<float64>": "list<item: double>"}
tables = {"samples": pq.read_table(f"{out}/samples"),
          "trajectories": pq.read_table(f"{out}/trajectories.parquet")}
for name, table in tables.items():
    stated = manifest["columns"][name]
    assert table.schema.names == [c["name"] for c in stated], (name, table.schema.names)
    for column in stated:
        field = table.schema.field(column["name"])
        assert str(field.type) == types[column["type"]], (column, str(field.type))
        unit = (field.metadata or {}).get(b"unit")
        assert unit == (column["unit"].encode() if column["unit"] else None), (column, unit)
assert tables["trajectories"].num_rows == manifest["trajectories"]
assert set(tables["samples"].column("trajectory").to_pylist()) == set(range(manifest["trajectories"]))
# Of the float columns only `t` carries statistics (docs/datasets.md, "Parts and resuming").
import glob
part = pq.ParquetFile(sorted(glob.glob(f"{out}/samples/part-*.parquet"))[0]).metadata.row_group(0)
stats = {part.column(i).path_in_schema: part.column(i).is_stats_set for i in range(part.num_columns)}
floats = [c["name"] for c in manifest["columns"]["samples"] if c["type"] == "float64"]
assert stats["trajectory"] and stats["t"], stats
assert not any(stats[name] for name in floats if name != "t"), stats
print(tables["samples"].num_rows, "samples of", tables["trajectories"].num_rows, "trajectories read back")
"#;
    let o = Command::new(&python)
        .args(["-c", script, out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "1212 samples of 12 trajectories read back"
    );
}

/// Fails with a non-zero exit, `expected` in stderr, nothing on stdout,
/// and no file in `out` that looks like a complete part or table.
fn assert_refused(o: &Output, expected: &str, out: &Path) {
    assert!(!o.status.success(), "exit status {:?}", o.status);
    assert_eq!(String::from_utf8_lossy(&o.stdout), "", "nothing on stdout");
    assert!(
        stderr(o).contains(expected),
        "stderr {:?} lacks {expected:?}",
        stderr(o)
    );
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
    let looks_complete: Vec<String> = if out.exists() {
        files(out)
            .into_iter()
            .map(|(name, _)| name)
            .filter(|name| name.ends_with(".parquet") || name.ends_with("dataset.json"))
            .collect()
    } else {
        Vec::new()
    };
    assert!(
        looks_complete.is_empty(),
        "{expected}: wrote {looks_complete:?}"
    );
}

#[test]
fn bad_specs_are_errors_at_their_line_and_column_and_write_nothing() {
    let dir = scratch("errors");
    let out = dir.join("out");
    let cases: Vec<(&str, &str, &str)> = vec![
        (
            "unknown-name",
            "trajectories = 2\n[params]\n\"friction.mu_x\" = { uniform = [0.1, 0.2] }\n",
            "unknown-name.toml:4:1: error: `friction.mu_x` is not a value of model `PaperDiffDrive`",
        ),
        (
            "empty-range",
            "trajectories = 2\n[params]\nm = { uniform = [0.5, 0.5] }\n",
            "empty-range.toml:4:17: error: `{ uniform = [0.5, 0.5] }` is an empty range",
        ),
        (
            "inverted-range",
            "trajectories = 2\n[params]\n\"friction.mu_k\" = { uniform = [0.08, 0.02] }\n",
            "inverted-range.toml:4:31: error: `{ uniform = [0.08, 0.02] }` is an inverted range; write it low to high: `{ uniform = [0.02, 0.08] }`",
        ),
        (
            "inverted-forces",
            "trajectories = 2\n[input]\nkind = \"forces\"\nknot_interval = 0.5\nrange = [0.6, -0.6]\n",
            "inverted-forces.toml:6:9: error: `[0.6, -0.6]` is an inverted range",
        ),
        (
            "malformed-value",
            "trajectories = 2\nseed = 7x\n",
            "malformed-value.toml:3:",
        ),
        (
            "wrong-type",
            "trajectories = \"ten\"\n",
            "wrong-type.toml:2:16: error: `\"ten\"` is not a whole number >= 1",
        ),
        (
            "unknown-initial",
            "trajectories = 2\n[initial]\nspeed = 0.3\n",
            "unknown-initial.toml:4:1: error: `speed` is not an initial value of this robot",
        ),
        (
            "steer",
            "trajectories = 2\n[input]\nkind = \"forces\"\nknot_interval = 0.5\nrange = [-1, 1]\nsteer = { front = [-0.4, 0.4] }\n",
            "steer.toml:7:11: error: `front`: model `PaperDiffDrive` has no independent steered wheel to steer; remove `steer`",
        ),
        (
            "always-broken",
            "trajectories = 2\n[params]\nm = { uniform = [-1.0, -0.5] }\n",
            "always-broken.toml:4:1: error: `m` broke the model's checks in 100 draws in a row for trajectory 0",
        ),
    ];
    for (name, body, expected) in cases {
        let spec = spec(&dir, &format!("{name}.toml"), "paper_diff_drive", body);
        assert_refused(&run(&spec, &out, &[]), expected, &out);
    }
    let coordinated = spec(
        &dir,
        "coordinated.toml",
        "car",
        "trajectories = 2\n[input]\nkind = \"forces\"\nknot_interval = 0.5\nrange = [0, 1]\nsteer = { front_left = [0.9, 1.2] }\n",
    );
    assert_refused(
        &run(&coordinated, &out, &[]),
        "coordinated.toml:7:11: error: `front_left` is not an independent steered wheel of this robot; expected one of `front_right`",
        &out,
    );
    // Steering from straight ahead: only a steered wheel has a `delta_`, and
    // a wheel is steered (or started) in one of the two forms.
    let car_cases: [(&str, &str, &str); 3] = [
        (
            "delta-fixed",
            "trajectories = 2\n[initial]\ndelta_rear_left = 0.1\n",
            "delta-fixed.toml:4:1: error: `delta_rear_left` is not an initial value of this robot",
        ),
        (
            "steer-and-delta",
            "trajectories = 2\n[input]\nkind = \"forces\"\nknot_interval = 0.5\nrange = [0, 1]\nsteer = { front_right = [1.9, 2.2] }\ndelta = { front_right = [-0.1, 0.1] }\n",
            "steer-and-delta.toml:8:11: error: `front_right` is steered both in `steer` and in `delta`",
        ),
        (
            "beta-and-delta",
            "trajectories = 2\n[initial]\nbeta_front_right = 2.0\ndelta_front_right = 0.1\n",
            "beta-and-delta.toml:5:1: error: `delta_front_right`: wheel `front_right`'s initial angle is given both as `beta_front_right` and from straight ahead",
        ),
    ];
    for (name, body, expected) in car_cases {
        let spec = spec(&dir, &format!("{name}.toml"), "car", body);
        assert_refused(&run(&spec, &out, &[]), expected, &out);
    }
    let spec = spec(&dir, "good.toml", "paper_diff_drive", PAPER);
    assert_refused(
        &run(&spec, &out, &["--shard", "3/3"]),
        "`--shard 3/3`: shard 3 does not exist among 3; shards count from 0, so the last is `2/3`",
        &out,
    );
    assert_refused(
        &run(&spec, &out, &["--shard", "auto"]),
        "neither Slurm (`SLURM_ARRAY_TASK_ID`) nor a Kubernetes indexed Job",
        &out,
    );
}

/// `--resume` against another spec, or a second run into a finished folder,
/// is refused and leaves the folder as it was.
#[test]
fn a_folder_of_another_spec_is_never_mixed_into() {
    let dir = scratch("mix");
    let spec = spec(&dir, "spec.toml", "paper_diff_drive", PAPER);
    let out = dir.join("out");
    ok(run(&spec, &out, &[]));
    let before = files(&out);
    let other = self::spec(
        &dir,
        "other.toml",
        "paper_diff_drive",
        &PAPER.replace("seed = 11", "seed = 12"),
    );
    let o = run(&other, &out, &["--resume"]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("holds a dataset made with other inputs: the spec changed"),
        "{}",
        stderr(&o)
    );
    let o = run(&spec, &out, &[]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("pass `--resume` to finish it"),
        "{}",
        stderr(&o)
    );
    assert_eq!(files(&out), before, "a refused run changed the folder");
    // A finished run resumed is a run with nothing left to do.
    let report = ok(run(&spec, &out, &["--resume"]));
    assert!(report.contains("; 3 parts already there;"), "{report}");
    assert_eq!(files(&out), before);
}

/// A trajectory the simulator cannot start (mecanum rim speeds that no
/// motion has) is recorded with its error and no samples; the others run.
#[test]
fn a_trajectory_the_simulator_cannot_finish_is_recorded_and_the_run_goes_on() {
    let dir = scratch("failed");
    let spec = spec(
        &dir,
        "spec.toml",
        "mecanum4",
        "trajectories = 8\nseed = 2\nduration = 0.2\ndt = 0.02\n[initial]\nv_front_left = { choice = [0.0, 0.1] }\n",
    );
    let out = dir.join("out");
    let report = ok(run(&spec, &out, &[]));
    let rows = read(&out.join("trajectories.parquet"));
    let status: Vec<String> = rows
        .iter()
        .flat_map(|b| {
            let s = b.column_by_name("status").unwrap().as_string::<i32>();
            (0..s.len())
                .map(|i| s.value(i).to_string())
                .collect::<Vec<_>>()
        })
        .collect();
    let failed: Vec<u64> = uints(&rows, "trajectory")
        .into_iter()
        .zip(&status)
        .filter(|(_, s)| *s != "ok")
        .map(|(k, _)| k)
        .collect();
    assert!(!failed.is_empty() && failed.len() < 8, "{status:?}");
    assert!(
        report.contains(&format!("; {} failed, with their errors in", failed.len())),
        "{report}"
    );
    for s in status.iter().filter(|s| *s != "ok") {
        assert!(s.contains("are not an admissible motion"), "{s}");
    }
    let samples = uints(&read(&out.join("samples/part-00000.parquet")), "trajectory");
    for k in 0..8 {
        let has = samples.contains(&k);
        assert_eq!(
            has,
            !failed.contains(&k),
            "trajectory {k}: samples only when it ran"
        );
    }
}
