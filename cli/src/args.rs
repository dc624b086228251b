//! The command line of `../shared/spec/cli.md`: names, flags and defaults.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// Derive, simulate and generate code for wheeled mobile robots.
#[derive(Debug, Parser)]
#[command(name = "chassis", version, about)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Derive the constraint matrix, mobility class and kinematic model.
    Derive {
        /// The model file (`*.chassis`).
        file: PathBuf,
        /// Values for parameters, pose and steering angles (`beta_<wheel>`, or
        /// `delta_<wheel>` from straight ahead; an unnamed `beta` is 0): `NAME=VALUE,...`.
        #[arg(long, value_name = "NAME=VALUE,...")]
        at: Vec<String>,
        /// Print one JSON object instead of the human-readable report.
        #[arg(long)]
        json: bool,
        /// Add the Jacobians for estimation and control (kinematic, and the
        /// slipping-mode dynamics); `--at` then also names their inputs.
        #[arg(long)]
        jacobians: bool,
    },
    /// Simulate the dynamics with friction and the internal loop; writes a CSV.
    Simulate(SimulateArgs),
    /// Simulate many trajectories with sampled values and inputs; writes Parquet.
    Dataset(DatasetArgs),
    /// Emit the model's self-contained Rust code (kinematics, dynamics, step).
    Codegen {
        /// The model file (`*.chassis`).
        file: PathBuf,
        /// The Rust file to write (default: stdout).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Emit `#![no_std]`-ready code that calls `libm` for float functions.
        #[arg(long)]
        no_std: bool,
        /// The floating-point type of the emitted code.
        #[arg(long, value_enum, default_value = "f64")]
        float: FloatName,
    },
    /// The seed paper end to end: derivation, experiments, code, verification.
    Paper {
        /// The directory for everything it writes.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
    },
    /// Run an experiment: the seed paper's (Fig. 7-10) or the car's turn.
    Experiment {
        /// Which experiment.
        #[arg(value_enum)]
        name: Experiment,
        /// The directory for the CSV files and plots (default `out/<name>`).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The integrator: `dopri` (Dormand-Prince at `rtol = 1e-10`, `atol =
        /// 1e-12`) or `rk4` (classical RK4 at the 1 ms sample interval), to
        /// compare the two.
        #[arg(long, value_enum, default_value = "dopri", hide_possible_values = true)]
        integrator: IntegratorName,
    },
    /// Fit friction, body and controller values to measured runs, with their uncertainty.
    Identify(IdentifyArgs),
    /// Write a model file from a URDF and, optionally, its ros2_control parameters.
    Import(ImportArgs),
    /// Check derived models against the hand-written references; non-zero exit on any failure.
    Verify {
        /// Model files (default: every `models/*.chassis`).
        files: Vec<PathBuf>,
        /// Print one JSON object instead of the table.
        #[arg(long)]
        json: bool,
    },
}

/// Which integrator `--integrator` names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorName {
    /// Fixed-step classical Runge-Kutta (step `--step`, default `--dt`).
    Rk4,
    /// Adaptive Dormand-Prince 5(4) (tolerances `--rtol`, `--atol`).
    Dopri,
}

/// The options of one simulation, as parsed from the command line.
#[derive(Clone, Debug, clap::Args)]
pub struct SimulateArgs {
    /// The model file (`*.chassis`).
    pub file: PathBuf,
    /// Simulated seconds.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub duration: f64,
    /// Output sample interval in seconds.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub dt: f64,
    /// Open loop: a wheel's traction force through `T:F` knots, repeat per wheel.
    #[arg(long, value_name = "WHEEL=T:F,T:F,...", allow_hyphen_values = true)]
    pub force: Vec<String>,
    /// Closed loop: `v=V,omega=W` (`loop = body`) or `WHEEL=SPEED,...` (`loop = wheels`);
    /// a piecewise-constant setpoint as knots `T:v=V,omega=W`, repeated, each held from
    /// its time `T` to the next knot's (the first also before it).
    #[arg(long, value_name = "[T:]NAME=VALUE,...", allow_hyphen_values = true)]
    pub setpoint: Vec<String>,
    /// Initial state: `x, y, phi`, the mobility velocities (`v, omega`) or rim speeds
    /// `v_<wheel>`, the steered and castor wheels' angles `beta_<wheel>` or a steered wheel's
    /// `delta_<wheel>` from straight ahead (its default 0); a robot with one mobility velocity
    /// (a car) also takes its forward speed `v`.
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    pub initial: Vec<String>,
    /// A steered robot: an independent steered wheel's angle in rad through `T:ANGLE`
    /// knots, piecewise linear, held after the last; repeat per wheel.
    #[arg(
        long,
        value_name = "WHEEL=T:ANGLE,T:ANGLE,...",
        allow_hyphen_values = true
    )]
    pub steer: Vec<String>,
    /// `--steer` from straight ahead: an independent steered wheel's `delta` in rad
    /// (positive to the left, 0 straight ahead) through `T:ANGLE` knots; repeat per wheel.
    #[arg(
        long,
        value_name = "WHEEL=T:ANGLE,T:ANGLE,...",
        allow_hyphen_values = true
    )]
    pub delta: Vec<String>,
    /// Drop the model's friction block.
    #[arg(long)]
    pub no_friction: bool,
    /// The ideal kinematic model driven by the setpoint, no dynamics.
    #[arg(long)]
    pub kinematic: bool,
    /// Values replacing the model's: parameters, or `block.key` for a value of the
    /// `body`, `friction` or `controller` block (`friction.mu_k=0.03`, `controller.kp.v=8`).
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    pub at: Vec<String>,
    /// The integrator.
    #[arg(long, value_enum, default_value = "dopri")]
    pub integrator: IntegratorName,
    /// RK4's step in seconds (default: `--dt`).
    #[arg(long, allow_hyphen_values = true)]
    pub step: Option<f64>,
    /// Dormand-Prince's relative tolerance.
    #[arg(long, default_value_t = 1e-9)]
    pub rtol: f64,
    /// Dormand-Prince's absolute tolerance.
    #[arg(long, default_value_t = 1e-12)]
    pub atol: f64,
    /// The file to write: CSV, or Parquet for a name ending in `.parquet`.
    #[arg(long)]
    pub out: PathBuf,
    /// The output's format where `--out`'s extension says neither.
    #[arg(long, value_enum)]
    pub format: Option<Format>,
}

/// What `--out` holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// cli.md's CSV.
    Csv,
    /// The same columns as Parquet, with a dataset's types and units.
    Parquet,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }
}

/// The options of `chassis identify`.
#[derive(Clone, Debug, clap::Args)]
pub struct IdentifyArgs {
    /// The model file (`*.chassis`).
    pub file: PathBuf,
    /// The measured runs: CSV or Parquet files with `t` and `chassis simulate`'s columns
    /// (`F_<wheel>` or `setpoint_<name>` inputs, `beta_<wheel>` steering, outputs).
    #[arg(long, value_name = "FILE,...", value_delimiter = ',', required = true)]
    pub data: Vec<PathBuf>,
    /// The values to fit (`--at`'s names, or `initial.<name>`), each with optional bounds
    /// and start: `friction.mu_k=0..1@0.03`.
    #[arg(
        long,
        value_name = "NAME[=LO..HI][@GUESS],...",
        allow_hyphen_values = true,
        required = true
    )]
    pub fit: Vec<String>,
    /// The outputs to match (default: those present among `v`, `omega`, `v_<wheel>`, `x`,
    /// `y`, `phi`).
    #[arg(long, value_name = "COL,...", value_delimiter = ',')]
    pub outputs: Vec<String>,
    /// Each output's measurement standard deviation (default: estimated from its data).
    #[arg(long, value_name = "COL=SIGMA,...")]
    pub weights: Vec<String>,
    /// The fit's RK4 step in seconds.
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    pub step: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also write a plot per data file and the fitted model file into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The options of `chassis dataset`.
#[derive(Clone, Debug, clap::Args)]
pub struct DatasetArgs {
    /// The spec file (TOML, `../shared/spec/dataset.md`).
    pub spec: PathBuf,
    /// The output folder.
    #[arg(long)]
    pub out: PathBuf,
    /// Write only shard I of N (`0 <= I < N`): the parts P with P mod N = I. `auto` takes I
    /// and N from a Slurm array task (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`);
    /// `auto/N` takes I from Slurm or a Kubernetes indexed Job (`JOB_COMPLETION_INDEX`).
    #[arg(long, value_name = "I/N|auto|auto/N")]
    pub shard: Option<String>,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Finish a stopped run in `--out`: skip its complete parts (refused if the spec or the
    /// model changed).
    #[arg(long)]
    pub resume: bool,
    /// No progress on stderr.
    #[arg(long)]
    pub quiet: bool,
}

/// The options of `chassis import`.
#[derive(Clone, Debug, clap::Args)]
pub struct ImportArgs {
    /// The URDF (expanded: run `xacro` on a xacro file first).
    pub urdf: PathBuf,
    /// The ros2_control parameters file (YAML) whose controllers name the wheels.
    #[arg(long, value_name = "FILE.yaml")]
    pub controllers: Option<PathBuf>,
    /// The base link, the model's reference point (default `base_link`, else `base_footprint`).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// The model file to write (default: stdout).
    #[arg(long, value_name = "FILE.chassis")]
    pub out: Option<PathBuf>,
    /// Make a wheel (its joint's name) Swedish with rollers at GAMMA rad (`-pi/4`).
    #[arg(long, value_name = "WHEEL=GAMMA,...", allow_hyphen_values = true)]
    pub swedish: Vec<String>,
}

/// The floating-point type `--float` names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FloatName {
    F64,
    F32,
}

/// The experiments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Experiment {
    /// Fig. 7, 8: a trapezoid force, with and without friction.
    OpenLoop,
    /// Fig. 9, 10: the PI loop on the unit circle, kinematic vs dynamic models.
    ClosedLoop,
    /// The car's PI loop to a cruising speed, a turn and out again, with and
    /// without friction.
    CarTurn,
}

impl Experiment {
    pub fn name(self) -> &'static str {
        match self {
            Experiment::OpenLoop => "open-loop",
            Experiment::ClosedLoop => "closed-loop",
            Experiment::CarTurn => "car-turn",
        }
    }
}
