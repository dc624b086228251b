//! One simulation described by names: the run that `chassis simulate` takes
//! from its flags and `chassis dataset` draws for each trajectory, and the
//! columns both write. Sharing it is what makes every trajectory of a dataset
//! equal `chassis simulate` with its values.

use model_dsl::dynamics::AngleKind;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    Angles, Drive, InitialState, InitialVelocity, Integrator, PiConfig, Plant, Sample, Scenario,
    SimConfig,
};
use std::collections::BTreeMap;

/// A run's inputs by name, as `chassis simulate`'s flags give them.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Simulated seconds (`--duration`).
    pub duration: f64,
    /// Output sample interval in s (`--dt`).
    pub dt: f64,
    pub integrator: Integrator,
    pub input: Input,
    /// The initial state (`--initial`): `x`, `y`, `phi`, and either the
    /// mobility velocities (`v`, `omega`) or the rim speeds `v_<wheel>`;
    /// unnamed ones are 0.
    pub initial: BTreeMap<String, f64>,
    /// The model's friction block; `false` is `--no-friction`.
    pub friction: bool,
    /// Independent steered wheels' angles (`--steer`): knots `(t, angle)` of
    /// named wheels, piecewise linear, held after the last; an unnamed one
    /// keeps its initial angle.
    pub steer: Vec<(String, Knots)>,
}

/// Knots `(t, value)` in increasing time.
pub type Knots = Vec<(f64, f64)>;

/// Named values: setpoint components, initial values.
pub type Named = BTreeMap<String, f64>;

/// What drives a [`Run`].
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// Open loop (`--force`): knots `(t, F)` of named actuated wheels,
    /// piecewise linear, held after the last; unnamed wheels get 0 N.
    Forces(Vec<(String, Knots)>),
    /// Closed loop at one setpoint (`--setpoint v=..,omega=..`): the
    /// mobility velocities (`loop = body`) or rim speeds (`loop = wheels`)
    /// by name, unnamed ones 0.
    Setpoint(BTreeMap<String, f64>),
    /// Closed loop at a piecewise-constant setpoint (`--setpoint
    /// T:v=..,omega=..`, repeated): each knot's values held from its time to
    /// the next, the first also before it.
    Schedule(Vec<(f64, Named)>),
    /// The ideal kinematic model at a constant setpoint (`--kinematic`).
    Kinematic(BTreeMap<String, f64>),
}

impl Input {
    /// Whether the model's internal loop drives the robot.
    pub fn is_closed_loop(&self) -> bool {
        matches!(self, Input::Setpoint(_) | Input::Schedule(_))
    }
}

impl Run {
    /// The simulator's scenario and settings for this run of `runtime`,
    /// checked: names the robot has, a controller for a setpoint, every
    /// setpoint one the force limit can hold against friction.
    pub fn plan(&self, runtime: &Runtime) -> Result<(Scenario, SimConfig), String> {
        if !(self.duration.is_finite() && self.duration >= 0.0) {
            return Err(format!(
                "error: `--duration {}`: the duration must be a number of seconds >= 0",
                self.duration
            ));
        }
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(format!(
                "error: `--dt {}`: the sample interval must be a number of seconds > 0",
                self.dt
            ));
        }
        if let Integrator::Rk4 { step } = self.integrator {
            if !(step.is_finite() && step > 0.0) {
                return Err(format!(
                    "error: `--step {step}`: the RK4 step must be a number of seconds > 0"
                ));
            }
        }
        let kinematic = matches!(self.input, Input::Kinematic(_));
        let angles = angles(&self.initial, &self.steer, runtime)?;
        let drive = match &self.input {
            Input::Forces(knots) => Drive::OpenLoop(forces(knots, runtime.wheels())?),
            Input::Kinematic(setpoint) => Drive::Kinematic {
                setpoint: named_values(setpoint, runtime.eta(), "--setpoint", "mobility velocity")?,
            },
            Input::Setpoint(setpoint) if forward_speed(setpoint, runtime).is_some() => {
                let speed = forward_speed(setpoint, runtime).unwrap_or_default();
                if let Some(bad) = setpoint.keys().find(|k| *k != "v") {
                    return Err(format!(
                        "error: `--setpoint {bad}=..`: `{bad}` is not a mobility velocity of this robot; with its forward speed `v` it takes nothing else (its one mobility velocity is {})",
                        quoted(runtime.eta())
                    ));
                }
                let controller = controller(runtime)?;
                if controller.loop_kind != LoopKind::Body {
                    return Err(format!(
                        "error: `--setpoint v=..`: the forward speed is a setpoint of a body loop; `{}` has `loop = wheels`",
                        runtime.derivation.robot
                    ));
                }
                Drive::Speed { speed, controller }
            }
            Input::Setpoint(setpoint) => {
                let controller = controller(runtime)?;
                let setpoint = setpoint_values(setpoint, runtime, &controller)?;
                if self.friction && !runtime.dynamics.steered {
                    check_reachable(runtime, &controller, &setpoint)?;
                }
                Drive::ClosedLoop {
                    setpoint,
                    controller,
                }
            }
            Input::Schedule(knots) => {
                let controller = controller(runtime)?;
                let mut setpoints = Vec::with_capacity(knots.len());
                for (t, values) in knots {
                    let setpoint = setpoint_values(values, runtime, &controller)?;
                    if self.friction && !runtime.dynamics.steered {
                        check_reachable(runtime, &controller, &setpoint)?;
                    }
                    setpoints.push((*t, setpoint));
                }
                Drive::ClosedLoopSchedule {
                    setpoints,
                    controller,
                }
            }
        };
        let friction = if self.friction && !kinematic {
            runtime.friction.clone()
        } else {
            None
        };
        let scenario = Scenario {
            drive,
            friction,
            initial: initial_state(&self.initial, runtime)?,
            angles,
        };
        let config = SimConfig {
            duration: self.duration,
            dt: self.dt,
            integrator: self.integrator,
            locate_events: true,
        };
        Ok((scenario, config))
    }
}

/// The names a setpoint of `runtime` takes: the mobility velocities for
/// `loop = body`, the actuated wheels for `loop = wheels`; an error naming
/// the model without a `controller` block.
pub fn setpoint_names(runtime: &Runtime) -> Result<&[String], String> {
    Ok(match controller(runtime)?.loop_kind {
        LoopKind::Body => runtime.eta(),
        LoopKind::Wheels => runtime.wheels(),
    })
}

/// The names `--initial` takes for `runtime`: `x, y, phi`, the mobility
/// velocities (and `v`, the forward speed, for a robot with one whose name
/// it is not), the rim speeds `v_<wheel>`, then the steered and castor
/// wheels' angles `beta_<wheel>`.
pub fn initial_names(runtime: &Runtime) -> Vec<String> {
    let mut known: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    known.extend(runtime.eta().iter().cloned());
    if speed_name(runtime) {
        known.push("v".into());
    }
    known.extend(rim_names(runtime));
    known.extend(runtime.dynamics.angles.iter().cloned());
    known
}

/// Whether `v` names the forward speed of `runtime`'s reference point: a
/// robot with one mobility velocity not itself called `v` (a car's is
/// `eta_1`, in the basis that stays finite at every steering angle).
fn speed_name(runtime: &Runtime) -> bool {
    runtime.eta().len() == 1 && runtime.eta()[0] != "v"
}

/// The forward speed a setpoint names as `v`, for a robot where `v` is not a
/// mobility velocity but its forward speed.
fn forward_speed(given: &BTreeMap<String, f64>, runtime: &Runtime) -> Option<f64> {
    if !speed_name(runtime) {
        return None;
    }
    given.get("v").copied()
}

/// The independent steered wheels of `runtime`, which `--steer` names.
pub fn steered_wheels(runtime: &Runtime) -> Vec<String> {
    let d = &runtime.dynamics;
    d.angles
        .iter()
        .zip(&d.angle_kinds)
        .filter(|(_, k)| **k == AngleKind::Steered)
        .map(|(b, _)| b.strip_prefix("beta_").unwrap_or(b).to_string())
        .collect()
}

/// The angle states at `t = 0` and the steering profiles, by the wheels'
/// names: `beta_<wheel>` in `initial`, the wheel in `steer`, which must be
/// an independent steered wheel.
fn angles(
    initial: &BTreeMap<String, f64>,
    steer: &[(String, Knots)],
    runtime: &Runtime,
) -> Result<Angles, String> {
    let d = &runtime.dynamics;
    let wheel_of = |beta: &str| beta.strip_prefix("beta_").unwrap_or(beta).to_string();
    let mut steering = vec![Vec::new(); d.angles.len()];
    for (wheel, knots) in steer {
        let beta = format!("beta_{wheel}");
        let Some(i) = d.angles.iter().position(|b| *b == beta) else {
            let steered = steered_wheels(runtime);
            return Err(format!(
                "error: `--steer {wheel}=..`: `{wheel}` is not a steered wheel of `{}`; its independent steered wheels: {}",
                runtime.derivation.robot,
                if steered.is_empty() { "none".to_string() } else { quoted(&steered) }
            ));
        };
        match d.angle_kinds[i] {
            AngleKind::Steered => {}
            AngleKind::Coordinated => {
                let leaders: Vec<String> = runtime
                    .derivation
                    .independent_steering
                    .iter()
                    .map(|b| wheel_of(b))
                    .collect();
                return Err(format!(
                    "error: `--steer {wheel}=..`: wheel `{wheel}` is coordinated: it follows {} through the coordination condition; steer {} instead",
                    quoted(&leaders),
                    quoted(&leaders)
                ));
            }
            AngleKind::Castor => {
                return Err(format!(
                    "error: `--steer {wheel}=..`: wheel `{wheel}` is a castor, whose angle follows the motion; only steered wheels take `--steer`"
                ))
            }
        }
        if !steering[i].is_empty() {
            return Err(format!("error: `--steer` names wheel `{wheel}` twice"));
        }
        for pair in knots.windows(2) {
            let (prev, t) = (pair[0].0, pair[1].0);
            if t <= prev {
                return Err(format!(
                    "error: `--steer {wheel}=..`: knot times must increase ({t} after {prev})"
                ));
            }
        }
        steering[i] = knots.clone();
    }
    Ok(Angles {
        initial: d
            .angles
            .iter()
            .map(|b| initial.get(b).copied().unwrap_or(0.0))
            .collect(),
        steering,
    })
}

fn rim_names(runtime: &Runtime) -> Vec<String> {
    runtime.wheels().iter().map(|w| format!("v_{w}")).collect()
}

fn controller(runtime: &Runtime) -> Result<PiConfig, String> {
    runtime.controller.clone().ok_or_else(|| {
        format!(
            "error: `--setpoint` needs the model's internal loop, but `{}` has no `controller` block",
            runtime.derivation.robot
        )
    })
}

fn setpoint_values(
    given: &BTreeMap<String, f64>,
    runtime: &Runtime,
    controller: &PiConfig,
) -> Result<Vec<f64>, String> {
    match controller.loop_kind {
        LoopKind::Body => named_values(given, runtime.eta(), "--setpoint", "mobility velocity"),
        LoopKind::Wheels => named_values(given, runtime.wheels(), "--setpoint", "actuated wheel"),
    }
}

/// Refuses a setpoint whose steady state needs more traction than the
/// force limit gives: the loop could never reach it.
fn check_reachable(
    runtime: &Runtime,
    controller: &PiConfig,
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

/// Values for every name in `names` from `given`; unnamed ones are 0,
/// unknown names are errors.
fn named_values(
    given: &BTreeMap<String, f64>,
    names: &[String],
    flag: &str,
    what: &str,
) -> Result<Vec<f64>, String> {
    unknown_names(given, names, flag, what)?;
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

/// `` `a`, `b`, `c` ``.
pub fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Per actuated wheel (in `wheels` order) its knots, from knots by name.
fn forces(
    given: &[(String, Vec<(f64, f64)>)],
    wheels: &[String],
) -> Result<Vec<Vec<(f64, f64)>>, String> {
    let mut knots: Vec<Option<Vec<(f64, f64)>>> = vec![None; wheels.len()];
    for (wheel, list) in given {
        let i = wheels.iter().position(|w| w == wheel).ok_or_else(|| {
            format!(
                "error: `--force {wheel}=..`: the robot has no actuated wheel `{wheel}`; actuated wheels: {}",
                quoted(wheels)
            )
        })?;
        if knots[i].is_some() {
            return Err(format!("error: `--force` names wheel `{wheel}` twice"));
        }
        for pair in list.windows(2) {
            let (prev, t) = (pair[0].0, pair[1].0);
            if t <= prev {
                return Err(format!(
                    "error: `--force {wheel}=..`: knot times must increase ({t} after {prev})"
                ));
            }
        }
        knots[i] = Some(list.clone());
    }
    Ok(knots.into_iter().map(Option::unwrap_or_default).collect())
}

/// `x, y, phi`, and the mobility velocities or the rim speeds `v_<wheel>`.
fn initial_state(given: &BTreeMap<String, f64>, runtime: &Runtime) -> Result<InitialState, String> {
    unknown_names(
        given,
        &initial_names(runtime),
        "--initial",
        "pose coordinate, velocity or rim speed",
    )?;
    let rim_names = rim_names(runtime);
    let value = |n: &str| given.get(n).copied().unwrap_or(0.0);
    let pose = [value("x"), value("y"), value("phi")];
    if speed_name(runtime) && given.contains_key("v") {
        if runtime
            .eta()
            .iter()
            .chain(&rim_names)
            .any(|n| given.contains_key(n))
        {
            return Err(
                "error: `--initial`: give the velocity as the forward speed `v`, a mobility velocity or rim speeds, one of them"
                    .into(),
            );
        }
        return Ok(InitialState {
            pose,
            velocity: InitialVelocity::Speed(value("v")),
        });
    }
    let eta_given = runtime.eta().iter().any(|n| given.contains_key(n));
    let rim_given = rim_names.iter().any(|n| given.contains_key(n));
    let velocity = match (eta_given, rim_given) {
        (true, true) => {
            return Err(
                "error: `--initial`: give the velocities either as mobility velocities or as rim speeds, not both"
                    .into(),
            )
        }
        (true, false) => InitialVelocity::Eta(runtime.eta().iter().map(|n| value(n)).collect()),
        (false, true) => InitialVelocity::RimSpeeds(rim_names.iter().map(|n| value(n)).collect()),
        (false, false) => InitialVelocity::Rest,
    };
    Ok(InitialState { pose, velocity })
}

/// One output column: its name, its unit, and what it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: String,
    /// SI unit (`m/s`, `N`, `rad`), empty for a flag.
    pub unit: &'static str,
    pub quantity: Quantity,
}

/// What a [`Column`] holds of a [`Sample`]; the index is the actuated
/// wheel's, or the body velocity's in `[v, v_y, omega]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Time,
    Pose(usize),
    BodyVelocity(usize),
    RimSpeed(usize),
    Force(usize),
    Friction(usize),
    Stuck(usize),
    WheelAngle(usize),
    /// A steered or castor wheel's angle.
    Angle(usize),
    Command(usize),
}

impl Quantity {
    /// Whether the column is a flag (`stuck_*`) rather than a number.
    pub fn is_flag(self) -> bool {
        matches!(self, Quantity::Stuck(_))
    }

    /// The value of a number column at `sample`, whose body velocity
    /// `[v, v_y, omega]` is `body` (`Plant::body_velocity`); a flag as 1 or 0.
    pub fn number(self, sample: &Sample, body: &[f64; 3]) -> f64 {
        match self {
            Quantity::Time => sample.t,
            Quantity::Pose(i) => sample.pose[i],
            Quantity::BodyVelocity(i) => body[i],
            Quantity::RimSpeed(i) => sample.rim_speed[i],
            Quantity::Force(i) => sample.force[i],
            Quantity::Friction(i) => sample.friction[i],
            Quantity::Stuck(i) => f64::from(u8::from(sample.stuck[i])),
            Quantity::WheelAngle(i) => sample.wheel_angle[i],
            Quantity::Angle(i) => sample.angles[i],
            Quantity::Command(i) => sample.command[i],
        }
    }
}

/// The columns of `chassis simulate`'s CSV for `runtime` (cli.md): `t, x,
/// y, phi, v, omega` (and `v_y` for robots that move sideways), then per
/// actuated wheel `v_, F_, Ffr_, stuck_, theta_`, per steered and castor
/// wheel `beta_`, and in closed loop, last,
/// per wheel `u_`, its command before saturation (it differs from `F_` while
/// the wheel is saturated, and equals the limit while it slides along it).
pub fn columns(runtime: &Runtime, closed_loop: bool) -> Vec<Column> {
    let column = |name: &str, unit, quantity| Column {
        name: name.to_string(),
        unit,
        quantity,
    };
    let mut columns = vec![
        column("t", "s", Quantity::Time),
        column("x", "m", Quantity::Pose(0)),
        column("y", "m", Quantity::Pose(1)),
        column("phi", "rad", Quantity::Pose(2)),
        column("v", "m/s", Quantity::BodyVelocity(0)),
        column("omega", "rad/s", Quantity::BodyVelocity(2)),
    ];
    if runtime.eta().iter().any(|n| n == "v_y") {
        columns.push(column("v_y", "m/s", Quantity::BodyVelocity(1)));
    }
    for (i, w) in runtime.wheels().iter().enumerate() {
        columns.push(column(&format!("v_{w}"), "m/s", Quantity::RimSpeed(i)));
        columns.push(column(&format!("F_{w}"), "N", Quantity::Force(i)));
        columns.push(column(&format!("Ffr_{w}"), "N", Quantity::Friction(i)));
        columns.push(column(&format!("stuck_{w}"), "", Quantity::Stuck(i)));
        columns.push(column(
            &format!("theta_{w}"),
            "rad",
            Quantity::WheelAngle(i),
        ));
    }
    for (i, beta) in runtime.dynamics.angles.iter().enumerate() {
        columns.push(column(beta, "rad", Quantity::Angle(i)));
    }
    if closed_loop {
        for (i, w) in runtime.wheels().iter().enumerate() {
            columns.push(column(&format!("u_{w}"), "N", Quantity::Command(i)));
        }
    }
    columns
}

/// The robot-frame velocity `[v, v_y, omega] = Sigma eta` of `sample`, at
/// its angles for a steered robot.
pub fn body_velocity(runtime: &Runtime, sample: &Sample) -> [f64; 3] {
    runtime.plant.body_velocity_at(&sample.eta, &sample.angles)
}
