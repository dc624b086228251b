//! What the experiments share: the sample interval, runs, their CSV files
//! and their series for plots.

use crate::output::csv::{to_csv, write_atomically};
use crate::output::plot::Series;
use chassis_runtime::Run;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{simulate, Sample, Trajectory};
use std::path::{Path, PathBuf};

/// What an experiment wrote and printed.
pub struct Report {
    pub table: String,
    pub files: Vec<PathBuf>,
}

/// The experiments' output sample interval [s]; every knot of their inputs
/// falls on it, so it is also RK4's step.
pub const SAMPLE_INTERVAL: f64 = 1e-3;

pub fn wheel_index(runtime: &Runtime, name: &str) -> Result<usize, String> {
    runtime
        .wheels()
        .iter()
        .position(|w| w == name)
        .ok_or_else(|| format!("error: the paper's model has no actuated wheel `{name}`"))
}

/// Simulates `scenario` on the runtime's plant, the error as a message.
/// Simulates `run` of `runtime`, keeping its samples for the plots and
/// tables.
pub fn run_one(runtime: &Runtime, run: &Run) -> Result<Trajectory, String> {
    let (scenario, config) = run.plan(runtime).map_err(|e| crate::error::message(&e))?;
    simulate(&runtime.plant, &scenario, &config).map_err(|e| format!("error: {}", e.message))
}

/// Writes the run `t` as `dir/name` in `chassis simulate`'s CSV format and
/// lists the file in `files`.
pub fn save_csv(
    runtime: &Runtime,
    dir: &Path,
    name: &str,
    t: &Trajectory,
    files: &mut Vec<PathBuf>,
) -> Result<(), String> {
    let path = dir.join(name);
    write_atomically(&path, &to_csv(runtime, t))?;
    files.push(path);
    Ok(())
}

/// The path of `t` in the plane.
pub fn path_series(label: &str, t: &Trajectory) -> Series {
    Series {
        label: label.to_string(),
        points: t.samples.iter().map(|s| (s.pose[0], s.pose[1])).collect(),
    }
}

/// `f` of each of `samples` over time.
pub fn time_series(label: &str, samples: &[Sample], f: impl Fn(&Sample) -> f64) -> Series {
    Series {
        label: label.to_string(),
        points: samples.iter().map(|s| (s.t, f(s))).collect(),
    }
}
