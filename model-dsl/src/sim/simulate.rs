//! The simulation API: configuration, inputs, initial state, trajectory.

use super::evaluated::{Evaluated, EvaluatedPlant};
use super::input::{Knots, PiecewiseLinear};
use super::pi_loop::{self, channel_names, check_setpoint, pseudo_inverse, PiConfig};
use super::stepping::{self, Stepper};
use super::{Event, FrictionLaw, Integrator, SimError};
use crate::model::LoopKind;
use chassis_sim::{AngleKind, Control, Initial, Robot};
use nalgebra::{DMatrix, DVector};

/// How the simulator steps.
#[derive(Clone, Debug, PartialEq)]
pub struct SimConfig {
    /// Simulated time in s, `>= 0`.
    pub duration: f64,
    /// Output sample interval in s, `> 0`: samples at `0, dt, 2 dt, ...` and
    /// at `duration`.
    pub dt: f64,
    pub integrator: Integrator,
    /// Locate mode switches inside a step (the default). Off, a switch
    /// happens at the end of the step that detected it, which costs the
    /// integrator its order; the switch exists to show that.
    pub locate_events: bool,
}

impl Default for SimConfig {
    /// 5 s sampled every 1 ms (cli.md's defaults), Dormand-Prince with
    /// `rtol = 1e-9`, `atol = 1e-12`, events located.
    fn default() -> SimConfig {
        SimConfig {
            duration: 5.0,
            dt: 1e-3,
            integrator: Integrator::DormandPrince {
                rtol: 1e-9,
                atol: 1e-12,
            },
            locate_events: true,
        }
    }
}

/// What drives the robot.
#[derive(Clone, Debug, PartialEq)]
pub enum Drive {
    /// Per actuated wheel (in the plant's order), its traction force in N
    /// through knots `(t, F)`, linear between them and held before the first
    /// and after the last; an empty list is zero force.
    OpenLoop(Vec<Vec<(f64, f64)>>),
    /// The internal PI loop with a constant setpoint: the mobility
    /// velocities `eta` for `LoopKind::Body`, the rim speeds (m/s) of the
    /// actuated wheels for `LoopKind::Wheels`.
    ClosedLoop {
        setpoint: Vec<f64>,
        controller: PiConfig,
    },
    /// The internal PI loop tracking a piecewise-constant setpoint: each
    /// knot `(t_i, w_i)` holds `w_i` from `t_i` until the next knot, the
    /// first knot's value also before it; times strictly increasing, each
    /// `w_i` as `ClosedLoop`'s setpoint. A jump is a mode switch at its
    /// time, located exactly (the knots are steps' ends).
    ClosedLoopSchedule {
        setpoints: Vec<(f64, Vec<f64>)>,
        controller: PiConfig,
    },
    /// The body loop of a robot with one mobility velocity (a car, a
    /// tricycle) tracking the forward speed of its reference point in m/s:
    /// the setpoint of `eta` is the speed converted through `Sigma(beta)` at
    /// each instant.
    Speed { speed: f64, controller: PiConfig },
    /// [`Drive::Speed`] tracking a piecewise-constant forward speed: knots
    /// `(t_i, v_i)` as [`Drive::ClosedLoopSchedule`]'s.
    SpeedSchedule {
        speeds: Vec<(f64, f64)>,
        controller: PiConfig,
    },
    /// The ideal kinematic model: `eta = setpoint` from `t = 0`, no forces,
    /// no friction.
    Kinematic { setpoint: Vec<f64> },
}

/// The initial velocity of the robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum InitialVelocity {
    /// Every velocity zero.
    #[default]
    Rest,
    /// The mobility velocities `eta` (for the paper `[v, omega]`).
    Eta(Vec<f64>),
    /// The actuated wheels' rim speeds in m/s; they must be consistent with
    /// an admissible motion.
    RimSpeeds(Vec<f64>),
    /// A robot with one mobility velocity: the forward speed of its
    /// reference point in m/s, converted through `Sigma` at the initial
    /// angles.
    Speed(f64),
}

/// The initial state; the wheels' rolling angles start at 0.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct InitialState {
    /// `[x, y, phi]` in m, m, rad.
    pub pose: [f64; 3],
    pub velocity: InitialVelocity,
}

/// One simulation run's inputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub drive: Drive,
    /// One law per actuated wheel, or `None` for no friction.
    pub friction: Option<Vec<FrictionLaw>>,
    pub initial: InitialState,
    /// The steered and castor wheels' angles; none for a robot without.
    pub angles: Angles,
}

/// The angle states of a robot with steered or castor wheels
/// (`beta_<wheel>`, in declaration order, the plant's order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Angles {
    /// Each angle at `t = 0` in rad; missing ones are 0. An independent
    /// steered wheel with a profile starts where the profile does; a
    /// coordinated one at the root of its condition nearest the plane
    /// parallel to the first independent wheel's, whatever is given here.
    pub initial: Vec<f64>,
    /// Per angle, an independent steered wheel's steering profile: knots
    /// `(t, angle)`, linear between them and held after the last (their
    /// times are step ends); empty keeps the initial angle.
    pub steering: Vec<Vec<(f64, f64)>>,
}

/// The state at one output time. Per-wheel vectors follow the plant's
/// actuated wheels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time in s.
    pub t: f64,
    /// `[x, y, phi]` in m, m, rad.
    pub pose: [f64; 3],
    /// Mobility velocities (for the paper `[v, omega]` in m/s, rad/s).
    pub eta: Vec<f64>,
    /// Rim speeds in m/s; exactly 0 for a stuck wheel.
    pub rim_speed: Vec<f64>,
    /// Traction forces in N, after saturation.
    pub force: Vec<f64>,
    /// Friction forces in N, signed so that a wheel's net force is
    /// `force - friction`; for a stuck wheel the force holding it.
    pub friction: Vec<f64>,
    /// Whether static friction holds the wheel's rim speed at exactly 0.
    pub stuck: Vec<bool>,
    /// Rolling angles in rad (integrated rim speed over radius).
    pub wheel_angle: Vec<f64>,
    /// The steered and castor wheels' angles in rad, in the plant's order.
    pub angles: Vec<f64>,
    /// Closed loop: each wheel's command in N before saturation (the PI
    /// loop's `alloc (kp e + ki integral)`); empty otherwise.
    pub command: Vec<f64>,
}

/// A simulation's output.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// One sample per output time, from 0 to the duration inclusive.
    pub samples: Vec<Sample>,
    /// Every mode switch after `t = 0`, in time order.
    pub events: Vec<Event>,
}

/// Simulates `plant` under `scenario`: the robot's dynamics with friction
/// (hybrid stick/slip, `hybrid.rs`) or its kinematic model.
pub fn simulate(
    plant: &EvaluatedPlant,
    scenario: &Scenario,
    config: &SimConfig,
) -> Result<Trajectory, SimError> {
    let mut samples = Vec::new();
    let events = simulate_each(plant, scenario, config, &mut |s: &Sample| {
        samples.push(s.clone())
    })?;
    Ok(Trajectory { samples, events })
}

/// [`simulate`], handing each sample to `each` as soon as it is made
/// instead of collecting them, and returning the events: memory stays
/// bounded however long the run. The sample's buffers are reused from one
/// call to the next, so a caller that copies out what it needs allocates
/// nothing per sample. On an error, the samples before it have been handed
/// out.
pub fn simulate_each(
    plant: &EvaluatedPlant,
    scenario: &Scenario,
    config: &SimConfig,
    each: &mut dyn FnMut(&Sample),
) -> Result<Vec<Event>, SimError> {
    check_config(config)?;
    let (stepper, breakpoints) = Stepper::prepared(plant, scenario, config)?;
    stepping::run(stepper, config, &breakpoints, each)
}

/// What `scenario` makes of `plant`: the robot and its drive for the
/// stepping algorithm, the initial state, the setpoint schedule, the
/// open-loop inputs' breakpoints, at the sizes `K`, `NA`, `NC`, `NB`
/// (bounds where `BOUNDS`).
pub(crate) struct Prepared<
    'a,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
    const BOUNDS: bool,
> {
    pub robot: Robot<Evaluated<'a, BOUNDS>, f64, NA, NC>,
    pub drive: chassis_sim::Drive<Knots<NA, NB>, f64, K, NC>,
    pub initial: Initial<f64, K, NB>,
    /// A piecewise-constant setpoint's knots; empty for a constant one.
    pub setpoints: Vec<(f64, [f64; NC])>,
    /// Per angle state, its steering profile (`None`: not steered).
    pub steering: Vec<Option<PiecewiseLinear>>,
    pub breakpoints: Vec<f64>,
}

pub(crate) fn prepare<
    'a,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
    const BOUNDS: bool,
>(
    plant: &'a EvaluatedPlant,
    scenario: &Scenario,
) -> Result<Prepared<'a, K, NA, NC, NB, BOUNDS>, SimError> {
    let k = plant.mobility();
    let n = plant.wheels();
    let (angles, steering) = initial_angles(plant, &scenario.angles)?;
    let force_map = force_map_at(plant, &angles);
    let mut breakpoints = Vec::new();
    for profile in steering.iter().flatten() {
        breakpoints.extend(profile.breakpoints());
    }
    let mut setpoints = Vec::new();
    let mut controller = None;
    let mut forces = Vec::new();
    let closed_loop = |config: &PiConfig, setpoint: &[f64]| {
        let channels = match config.loop_kind {
            LoopKind::Body => k,
            LoopKind::Wheels => n,
        };
        let w = check_setpoint(setpoint, channels, channel_names(config.loop_kind))?;
        Ok::<_, SimError>((pi_loop::controller(config, &force_map)?, w))
    };
    let control = match &scenario.drive {
        Drive::OpenLoop(knots) => {
            if knots.len() != n {
                return Err(SimError::new(format!(
                    "open-loop forces are given for {} wheels; the robot has {n} actuated wheels",
                    knots.len()
                )));
            }
            forces = knots
                .iter()
                .enumerate()
                .map(|(i, k)| PiecewiseLinear::new(k.clone(), i))
                .collect::<Result<Vec<_>, _>>()?;
            breakpoints.extend(forces.iter().flat_map(PiecewiseLinear::breakpoints));
            Control::Open
        }
        Drive::ClosedLoop {
            setpoint,
            controller: config,
        } => {
            let (c, w) = closed_loop(config, setpoint)?;
            controller = Some(c);
            Control::Setpoint(w)
        }
        Drive::ClosedLoopSchedule {
            setpoints: knots,
            controller: config,
        } => {
            let Some((_, first)) = knots.first() else {
                return Err(SimError::new("the setpoint schedule has no knot"));
            };
            let (c, w) = closed_loop(config, first)?;
            for (i, (t, w)) in knots.iter().enumerate() {
                knot_time(i, *t, i.checked_sub(1).map(|j| knots[j].0))?;
                let w = check_setpoint(w, c.channels, channel_names(config.loop_kind))?;
                setpoints.push((*t, w));
            }
            breakpoints.extend(knots.iter().map(|&(t, _)| t));
            controller = Some(c);
            Control::Setpoint(w)
        }
        Drive::Speed {
            speed,
            controller: config,
        } => {
            controller = Some(speed_loop(config, k, *speed, &closed_loop)?);
            Control::Speed(*speed)
        }
        Drive::SpeedSchedule {
            speeds,
            controller: config,
        } => {
            let Some(&(_, first)) = speeds.first() else {
                return Err(SimError::new("the speed schedule has no knot"));
            };
            controller = Some(speed_loop(config, k, first, &closed_loop)?);
            for (i, &(t, v)) in speeds.iter().enumerate() {
                knot_time(i, t, speeds.get(i.wrapping_sub(1)).map(|k| k.0))?;
                finite_speed(v)?;
                let mut w = [0.0; NC];
                w[0] = v;
                setpoints.push((t, w));
            }
            breakpoints.extend(speeds.iter().map(|&(t, _)| t));
            Control::Speed(first)
        }
        Drive::Kinematic { setpoint } => {
            check_len("kinematic setpoint", setpoint, k, "mobility velocities")?;
            let mut eta = [0.0; K];
            eta[..k].copy_from_slice(setpoint);
            Control::Kinematic(eta)
        }
    };
    let friction = match &scenario.friction {
        None => None,
        Some(laws) => {
            if laws.len() != n {
                return Err(SimError::new(format!(
                    "{} friction laws for {n} actuated wheels",
                    laws.len()
                )));
            }
            let mut padded = [FrictionLaw {
                mu_k: 0.0,
                mu_s: 0.0,
                mu_v: 0.0,
                c_s: 0.0,
                normal: 0.0,
            }; NA];
            for (p, law) in padded.iter_mut().zip(laws) {
                law.validate()?;
                *p = *law;
            }
            Some(padded)
        }
    };
    let initial = initial_state(plant, &force_map, &scenario.initial, &angles)?;
    let mut padded = [0.0; NB];
    padded[..angles.len()].copy_from_slice(&angles);
    Ok(Prepared {
        robot: Robot {
            plant: Evaluated(plant),
            friction,
            controller,
        },
        drive: chassis_sim::Drive {
            inputs: Knots {
                forces,
                steering: [0.0; NB],
            },
            control,
        },
        initial: Initial {
            angles: padded,
            ..initial
        },
        setpoints,
        steering,
        breakpoints,
    })
}

/// The plant's force map at `angles`, `k x n`: a steered robot's there.
fn force_map_at(plant: &EvaluatedPlant, angles: &[f64]) -> DMatrix<f64> {
    let (k, n) = (plant.mobility(), plant.wheels());
    if !plant.steered() {
        return plant.force_map();
    }
    let mut mass = vec![0.0; k * k];
    let mut inverse = vec![0.0; k * k];
    let mut map = vec![0.0; k * n];
    plant.matrices_at(angles, &mut mass, &mut inverse, &mut map);
    DMatrix::from_row_slice(k, n, &map)
}

/// The angles at `t = 0` and the steering profiles, checked against the
/// plant's angle states: a profile only for an independent steered wheel.
#[allow(clippy::type_complexity)]
fn initial_angles(
    plant: &EvaluatedPlant,
    angles: &Angles,
) -> Result<(Vec<f64>, Vec<Option<PiecewiseLinear>>), SimError> {
    let kinds = plant.angle_kinds();
    let wheels = plant.angle_wheels();
    let nb = kinds.len();
    for (what, len) in [
        ("initial angles", angles.initial.len()),
        ("steering profiles", angles.steering.len()),
    ] {
        if len > nb {
            return Err(SimError::new(format!(
                "{len} {what} for {nb} steered and castor wheels"
            )));
        }
    }
    let mut steering = Vec::with_capacity(nb);
    let mut values = vec![0.0; nb];
    for i in 0..nb {
        if let Some(&a) = angles.initial.get(i) {
            if !a.is_finite() {
                return Err(SimError::new(format!(
                    "the initial angle of wheel `{}` is {a}; it must be finite",
                    wheels[i]
                )));
            }
            values[i] = a;
        }
        let knots = angles.steering.get(i).cloned().unwrap_or_default();
        if knots.is_empty() {
            steering.push(None);
            continue;
        }
        if kinds[i] != AngleKind::Steered {
            return Err(SimError::new(format!(
                "wheel `{}` is not an independent steered wheel; only those take a steering profile",
                wheels[i]
            )));
        }
        let profile = PiecewiseLinear::steering(knots, &wheels[i])?;
        values[i] = profile.at(0.0);
        steering.push(Some(profile));
    }
    let mut start = vec![0.0; nb];
    plant.coordination_start(&values, &mut start);
    for i in 0..nb {
        if kinds[i] == AngleKind::Coordinated {
            values[i] = start[i];
        }
    }
    Ok((values, steering))
}

/// Output samples one run may produce (each holds a few vectors).
const MAX_SAMPLES: f64 = 1e7;

/// Fixed steps one run may take.
const MAX_STEPS: f64 = 1e9;

pub(crate) fn check_config(config: &SimConfig) -> Result<(), SimError> {
    if !config.duration.is_finite() || config.duration < 0.0 {
        return Err(SimError::new(format!(
            "duration {} must be a finite number >= 0",
            config.duration
        )));
    }
    if !config.dt.is_finite() || config.dt <= 0.0 {
        return Err(SimError::new(format!(
            "sample interval dt = {} must be > 0",
            config.dt
        )));
    }
    if config.duration / config.dt > MAX_SAMPLES {
        return Err(SimError::new(format!(
            "duration {} s sampled every {} s gives more than {MAX_SAMPLES:e} samples; increase dt",
            config.duration, config.dt
        )));
    }
    match config.integrator {
        Integrator::Rk4 { step } if !step.is_finite() || step <= 0.0 => {
            Err(SimError::new(format!("RK4 step {step} must be > 0")))
        }
        Integrator::Rk4 { step } if config.duration / step > MAX_STEPS => {
            Err(SimError::new(format!(
                "duration {} s in RK4 steps of {step} s is more than {MAX_STEPS:e} steps; increase the step",
                config.duration
            )))
        }
        Integrator::DormandPrince { rtol, atol }
            if !(rtol.is_finite() && atol.is_finite() && rtol >= 0.0 && atol >= 0.0)
                || rtol + atol <= 0.0 =>
        {
            Err(SimError::new(format!(
                "tolerances rtol = {rtol}, atol = {atol} must be >= 0 and not both 0"
            )))
        }
        _ => Ok(()),
    }
}

fn check_len(what: &str, values: &[f64], expected: usize, unit: &str) -> Result<(), SimError> {
    if values.len() != expected {
        return Err(SimError::new(format!(
            "the {what} has {} values; the robot has {expected} {unit}",
            values.len()
        )));
    }
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(SimError::new(format!(
            "the {what} has the value {bad}; it must be finite"
        )));
    }
    Ok(())
}

fn initial_state<const K: usize, const NB: usize>(
    plant: &EvaluatedPlant,
    force_map: &DMatrix<f64>,
    initial: &InitialState,
    angles: &[f64],
) -> Result<Initial<f64, K, NB>, SimError> {
    check_len("initial pose", &initial.pose, 3, "pose coordinates")?;
    let (k, n) = force_map.shape();
    let eta = match &initial.velocity {
        InitialVelocity::Rest => vec![0.0; k],
        InitialVelocity::Eta(eta) => {
            check_len("initial velocity", eta, k, "mobility velocities")?;
            eta.clone()
        }
        InitialVelocity::RimSpeeds(rims) => {
            check_len("initial rim-speed list", rims, n, "actuated wheels")?;
            let rim_map = force_map.transpose();
            let rims = DVector::from_column_slice(rims);
            let eta = pseudo_inverse(&rim_map)? * &rims;
            let residual = (&rim_map * &eta - &rims).amax();
            if residual > 1e-9 * (1.0 + rims.amax()) {
                return Err(SimError::new(format!(
                    "the initial rim speeds {:?} are not an admissible motion (least-squares residual {residual:e} m/s)",
                    rims.as_slice()
                )));
            }
            eta.iter().copied().collect()
        }
        InitialVelocity::Speed(v) => {
            let mut gradient = vec![0.0; angles.len()];
            match plant.forward_speed(angles, &mut gradient) {
                Some(s) if s != 0.0 && (v / s).is_finite() => vec![v / s],
                Some(_) => {
                    return Err(SimError::new(format!(
                        "the initial speed v = {v} m/s cannot be had at the initial angles {angles:?}: \
                         there the reference point cannot move forward"
                    )))
                }
                None => {
                    return Err(SimError::new(
                        "an initial forward speed needs a robot with one mobility velocity",
                    ))
                }
            }
        }
    };
    let mut padded = [0.0; K];
    padded[..k].copy_from_slice(&eta);
    Ok(Initial {
        pose: initial.pose,
        eta: padded,
        angles: [0.0; NB],
    })
}

/// Refuses a setpoint knot `i` at a time that is not finite or does not
/// follow the previous knot's.
fn knot_time(i: usize, t: f64, previous: Option<f64>) -> Result<(), SimError> {
    if !t.is_finite() {
        return Err(SimError::new(format!(
            "setpoint knot {i} is at t = {t}; times must be finite"
        )));
    }
    match previous {
        Some(before) if t <= before => Err(SimError::new(format!(
            "setpoint knots are not increasing in time: knot {i} at t = {t} follows t = {before}"
        ))),
        _ => Ok(()),
    }
}

/// The controller of a forward-speed loop, checked: a body loop on one
/// mobility velocity, a finite speed.
fn speed_loop<Cl, W>(
    config: &PiConfig,
    k: usize,
    speed: f64,
    closed_loop: &impl Fn(&PiConfig, &[f64]) -> Result<(Cl, W), SimError>,
) -> Result<Cl, SimError> {
    if config.loop_kind != LoopKind::Body || k != 1 {
        return Err(SimError::new(format!(
            "a speed setpoint needs a body loop on one mobility velocity; the robot has {k} \
             and a loop on its {}",
            channel_names(config.loop_kind)
        )));
    }
    finite_speed(speed)?;
    Ok(closed_loop(config, &[0.0])?.0)
}

fn finite_speed(speed: f64) -> Result<(), SimError> {
    match speed.is_finite() {
        true => Ok(()),
        false => Err(SimError::new(format!(
            "the speed setpoint {speed} is not a finite number"
        ))),
    }
}
