//! `chassis simulate FILE [options] --out FILE.csv` (cli.md).

use crate::at::{parse_assignments, parse_number};
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Drive, InitialState, InitialVelocity, Integrator, Plant, Scenario, SimConfig,
    Trajectory,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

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
    /// Closed loop: `v=V,omega=W` (`loop = body`) or `WHEEL=SPEED,...` (`loop = wheels`).
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    pub setpoint: Vec<String>,
    /// Initial state: `x, y, phi`, the mobility velocities (`v, omega`) or rim speeds `v_<wheel>`.
    #[arg(long, value_name = "NAME=VALUE,...", allow_hyphen_values = true)]
    pub initial: Vec<String>,
    /// Drop the model's friction block.
    #[arg(long)]
    pub no_friction: bool,
    /// The ideal kinematic model driven by the setpoint, no dynamics.
    #[arg(long)]
    pub kinematic: bool,
    /// Parameter values replacing the model's: `NAME=VALUE,...`.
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
    /// The CSV file to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the simulation and writes the CSV; returns a one-line summary.
pub fn run(args: &SimulateArgs) -> Result<String, String> {
    let model = crate::args::load_model(&args.file)?;
    let overrides = parse_assignments(&args.at, "--at")?;
    let runtime =
        Runtime::new(&model, &overrides).map_err(|e| e.render(&args.file.display().to_string()))?;
    let (scenario, config) = plan(args, &runtime)?;
    let trajectory = simulate(&runtime.plant, &scenario, &config)
        .map_err(|e| format!("error: {}", e.message))?;
    let csv = to_csv(&runtime, &trajectory);
    write_atomically(&args.out, &csv)?;
    Ok(format!(
        "wrote {} ({} samples, {} events)\n",
        args.out.display(),
        trajectory.samples.len(),
        trajectory.events.len()
    ))
}

/// The scenario and stepping the arguments ask for, checked.
pub fn plan(args: &SimulateArgs, runtime: &Runtime) -> Result<(Scenario, SimConfig), String> {
    if !(args.duration.is_finite() && args.duration >= 0.0) {
        return Err(format!(
            "error: `--duration {}`: the duration must be a number of seconds >= 0",
            args.duration
        ));
    }
    if !(args.dt.is_finite() && args.dt > 0.0) {
        return Err(format!(
            "error: `--dt {}`: the sample interval must be a number of seconds > 0",
            args.dt
        ));
    }
    let step = args.step.unwrap_or(args.dt);
    if !(step.is_finite() && step > 0.0) {
        return Err(format!(
            "error: `--step {step}`: the RK4 step must be a number of seconds > 0"
        ));
    }
    if !args.force.is_empty() && !args.setpoint.is_empty() {
        return Err(
            "error: `--force` and `--setpoint` exclude each other: open loop or closed loop".into(),
        );
    }
    if args.kinematic && !args.force.is_empty() {
        return Err("error: `--kinematic` is driven by `--setpoint`, not by `--force`".into());
    }
    let wheels = runtime.wheels();
    let drive = if args.kinematic {
        if args.setpoint.is_empty() {
            return Err("error: `--kinematic` needs `--setpoint v=..,omega=..`".into());
        }
        Drive::Kinematic {
            setpoint: body_setpoint(&args.setpoint, runtime)?,
        }
    } else if !args.setpoint.is_empty() {
        let controller = runtime.controller.clone().ok_or_else(|| {
            format!(
                "error: `--setpoint` needs the model's internal loop, but `{}` has no `controller` block",
                runtime.derivation.robot
            )
        })?;
        let setpoint = match controller.loop_kind {
            LoopKind::Body => body_setpoint(&args.setpoint, runtime)?,
            LoopKind::Wheels => {
                named_values(&args.setpoint, wheels, "--setpoint", "actuated wheel")?
            }
        };
        if !args.no_friction {
            check_reachable(runtime, &controller, &setpoint)?;
        }
        Drive::ClosedLoop {
            setpoint,
            controller,
        }
    } else {
        Drive::OpenLoop(forces(&args.force, wheels)?)
    };
    let friction = if args.no_friction || args.kinematic {
        None
    } else {
        runtime.friction.clone()
    };
    let scenario = Scenario {
        drive,
        friction,
        initial: initial_state(&args.initial, runtime)?,
        angles: Default::default(),
    };
    let integrator = match args.integrator {
        IntegratorName::Rk4 => Integrator::Rk4 { step },
        IntegratorName::Dopri => Integrator::DormandPrince {
            rtol: args.rtol,
            atol: args.atol,
        },
    };
    let config = SimConfig {
        duration: args.duration,
        dt: args.dt,
        integrator,
        locate_events: true,
    };
    Ok((scenario, config))
}

/// Refuses a setpoint whose steady state needs more traction than the
/// force limit gives: the loop could never reach it.
fn check_reachable(
    runtime: &Runtime,
    controller: &model_dsl::sim::PiConfig,
    setpoint: &[f64],
) -> Result<(), String> {
    let Some(laws) = &runtime.friction else {
        return Ok(());
    };
    let b = runtime.plant.force_map();
    let rim: Vec<f64> = match controller.loop_kind {
        LoopKind::Body => (b.transpose() * nalgebra::DVector::from_column_slice(setpoint))
            .iter()
            .copied()
            .collect(),
        LoopKind::Wheels => setpoint.to_vec(),
    };
    let needed: Vec<f64> = match controller.loop_kind {
        LoopKind::Wheels => rim.iter().zip(laws).map(|(v, l)| l.sliding(*v)).collect(),
        LoopKind::Body => {
            let mut bias = vec![0.0; setpoint.len()];
            runtime.plant.bias(setpoint, &mut bias);
            let fr = nalgebra::DVector::from_iterator(
                rim.len(),
                rim.iter().zip(laws).map(|(v, l)| l.sliding(*v)),
            );
            let generalised = &b * fr + nalgebra::DVector::from_vec(bias);
            match b.clone().pseudo_inverse(1e-12) {
                Ok(pinv) => (pinv * generalised).iter().copied().collect(),
                Err(_) => return Ok(()),
            }
        }
    };
    for (w, f) in runtime.wheels().iter().zip(&needed) {
        if f.abs() > controller.force_limit {
            return Err(format!(
                "error: the setpoint cannot be held: in steady state wheel `{w}` needs {:.4} N against friction, above `force_limit = {}`",
                f.abs(),
                controller.force_limit
            ));
        }
    }
    Ok(())
}

/// A body-loop setpoint over the mobility velocities; unnamed ones are 0.
fn body_setpoint(args: &[String], runtime: &Runtime) -> Result<Vec<f64>, String> {
    named_values(args, runtime.eta(), "--setpoint", "mobility velocity")
}

/// Values for every name in `names` from `NAME=VALUE` lists; unnamed ones
/// are 0, unknown names are errors.
fn named_values(
    args: &[String],
    names: &[String],
    flag: &str,
    what: &str,
) -> Result<Vec<f64>, String> {
    let given = parse_assignments(args, flag)?;
    unknown_names(&given, names, flag, what)?;
    Ok(names
        .iter()
        .map(|n| given.get(n).copied().unwrap_or(0.0))
        .collect())
}

fn unknown_names(
    given: &BTreeMap<String, f64>,
    names: &[String],
    flag: &str,
    what: &str,
) -> Result<(), String> {
    match given.keys().find(|k| !names.contains(k)) {
        None => Ok(()),
        Some(bad) => Err(format!(
            "error: `{flag} {bad}=..`: `{bad}` is not a {what} of this robot; expected one of {}",
            quoted(names)
        )),
    }
}

fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `--force WHEEL=T:F,T:F,...`, one list of knots per actuated wheel.
fn forces(args: &[String], wheels: &[String]) -> Result<Vec<Vec<(f64, f64)>>, String> {
    let mut knots: Vec<Option<Vec<(f64, f64)>>> = vec![None; wheels.len()];
    for arg in args {
        let (wheel, list) = arg
            .split_once('=')
            .ok_or_else(|| format!("error: `--force {arg}`: expected `WHEEL=T:F,T:F,...`"))?;
        let wheel = wheel.trim();
        let i = wheels.iter().position(|w| w == wheel).ok_or_else(|| {
            format!(
                "error: `--force {arg}`: the robot has no actuated wheel `{wheel}`; actuated wheels: {}",
                quoted(wheels)
            )
        })?;
        if knots[i].is_some() {
            return Err(format!("error: `--force` names wheel `{wheel}` twice"));
        }
        let mut list_knots = Vec::new();
        for knot in list.split(',').map(str::trim) {
            let (t, f) = knot.split_once(':').ok_or_else(|| {
                format!("error: `--force {arg}`: knot `{knot}` is not `T:F` (time:force)")
            })?;
            let t = parse_number(t.trim()).map_err(|e| format!("error: `--force {arg}`: {e}"))?;
            let f = parse_number(f.trim()).map_err(|e| format!("error: `--force {arg}`: {e}"))?;
            if let Some(&(prev, _)) = list_knots.last() {
                if t <= prev {
                    return Err(format!(
                        "error: `--force {arg}`: knot times must increase ({t} after {prev})"
                    ));
                }
            }
            list_knots.push((t, f));
        }
        knots[i] = Some(list_knots);
    }
    Ok(knots.into_iter().map(Option::unwrap_or_default).collect())
}

/// `--initial x=..,phi=..,v=..` or rim speeds `v_<wheel>=..`.
fn initial_state(args: &[String], runtime: &Runtime) -> Result<InitialState, String> {
    let given = parse_assignments(args, "--initial")?;
    let wheels = runtime.wheels();
    let rim_names: Vec<String> = wheels.iter().map(|w| format!("v_{w}")).collect();
    let mut known: Vec<String> = ["x", "y", "phi"].iter().map(|s| s.to_string()).collect();
    known.extend(runtime.eta().iter().cloned());
    known.extend(rim_names.iter().cloned());
    unknown_names(
        &given,
        &known,
        "--initial",
        "pose coordinate, velocity or rim speed",
    )?;
    let pose = [
        given.get("x").copied().unwrap_or(0.0),
        given.get("y").copied().unwrap_or(0.0),
        given.get("phi").copied().unwrap_or(0.0),
    ];
    let eta_given = runtime.eta().iter().any(|n| given.contains_key(n));
    let rim_given = rim_names.iter().any(|n| given.contains_key(n));
    let velocity = match (eta_given, rim_given) {
        (true, true) => {
            return Err(
                "error: `--initial`: give the velocities either as mobility velocities or as rim speeds, not both"
                    .into(),
            )
        }
        (true, false) => InitialVelocity::Eta(
            runtime
                .eta()
                .iter()
                .map(|n| given.get(n).copied().unwrap_or(0.0))
                .collect(),
        ),
        (false, true) => InitialVelocity::RimSpeeds(
            rim_names
                .iter()
                .map(|n| given.get(n).copied().unwrap_or(0.0))
                .collect(),
        ),
        (false, false) => InitialVelocity::Rest,
    };
    Ok(InitialState { pose, velocity })
}

/// The CSV of cli.md: `t, x, y, phi, v, omega` (and `v_y` for robots that
/// move sideways), then per actuated wheel `v_, F_, Ffr_, stuck_, theta_`,
/// and in closed loop, last, per wheel `u_`, its command before saturation
/// (it differs from `F_` while the wheel is saturated, and equals the limit
/// while it slides along it). Numbers in Rust's shortest round-trip form.
pub fn to_csv(runtime: &Runtime, trajectory: &Trajectory) -> String {
    let lateral = runtime.eta().iter().any(|n| n == "v_y");
    let mut header = vec!["t", "x", "y", "phi", "v", "omega"]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
    if lateral {
        header.push("v_y".into());
    }
    for w in runtime.wheels() {
        for prefix in ["v", "F", "Ffr", "stuck", "theta"] {
            header.push(format!("{prefix}_{w}"));
        }
    }
    let closed = trajectory.samples.iter().any(|s| !s.command.is_empty());
    if closed {
        header.extend(runtime.wheels().iter().map(|w| format!("u_{w}")));
    }
    let mut out = header.join(",");
    out.push('\n');
    for s in &trajectory.samples {
        let body = runtime.plant.body_velocity(&s.eta);
        let mut row: Vec<String> = [s.t, s.pose[0], s.pose[1], s.pose[2], body[0], body[2]]
            .iter()
            .map(f64::to_string)
            .collect();
        if lateral {
            row.push(body[1].to_string());
        }
        for i in 0..runtime.wheels().len() {
            row.push(s.rim_speed[i].to_string());
            row.push(s.force[i].to_string());
            row.push(s.friction[i].to_string());
            row.push(if s.stuck[i] { "1" } else { "0" }.to_string());
            row.push(s.wheel_angle[i].to_string());
        }
        if closed {
            row.extend(s.command.iter().map(f64::to_string));
        }
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
}

/// Writes `contents` to a temporary file beside `path` and renames it, so a
/// failure leaves nothing half-written.
pub fn write_atomically(path: &Path, contents: &str) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("error: cannot create `{}`: {e}", dir.display()))?;
    }
    let tmp = path.with_extension("partial");
    std::fs::write(&tmp, contents)
        .map_err(|e| format!("error: cannot write `{}`: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("error: cannot write `{}`: {e}", path.display())
    })
}
