//! The simulation API: configuration, inputs, initial state, trajectory.

use super::friction::FrictionLaw;
use super::hybrid::{Forcing, Full, System};
use super::input::PiecewiseLinear;
use super::pi_loop::{pseudo_inverse, PiConfig, PiLoop};
use super::stepping::{self, Stepper};
use super::{Plant, SimError};
use nalgebra::DVector;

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

/// The integration method; both locate events the same way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with the fixed step `step` (s); each interval between
    /// output samples and input breakpoints is cut into equal steps no
    /// longer than `step`, and events split a step in two.
    Rk4 { step: f64 },
    /// Dormand-Prince 5(4) with step-size control on the local error
    /// `|err_i| <= atol + rtol |y_i|` (RMS norm); steps end exactly on output
    /// samples and input breakpoints.
    DormandPrince { rtol: f64, atol: f64 },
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
    /// Closed loop: each wheel's command in N before saturation (the PI
    /// loop's `alloc (kp e + ki integral)`); empty otherwise.
    pub command: Vec<f64>,
}

/// What changed at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A sliding wheel's rim speed reached 0 and static friction holds it.
    Stick,
    /// A stuck wheel's required friction reached `F_s`: it slides.
    Breakaway,
    /// A sliding wheel's rim speed reached 0 and it slides back.
    Reverse,
    /// A wheel's command reached the force limit.
    Saturate,
    /// A saturated wheel's command came back inside the limit.
    Desaturate,
    /// A controller channel's integrator stopped (anti-windup).
    Hold,
    /// A held integrator resumed.
    Release,
    /// A saturated wheel's command began to slide along the limit: the
    /// integrators it holds integrate the part of their errors that keeps
    /// it there (`pi_loop.rs`).
    Slide,
    /// A wheel's command left its slide along the limit.
    EndSlide,
}

/// A mode switch at time `t` (s). `index` is the wheel for the wheel kinds,
/// the controller channel for `Hold` and `Release`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
    pub index: usize,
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
    plant: &dyn Plant,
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
    plant: &dyn Plant,
    scenario: &Scenario,
    config: &SimConfig,
    each: &mut dyn FnMut(&Sample),
) -> Result<Vec<Event>, SimError> {
    check_config(config)?;
    let (system, initial, breakpoints) = prepare(plant, scenario)?;
    stepping::run(
        Stepper::start(system, initial, config)?,
        config,
        &breakpoints,
        each,
    )
}

/// The system `scenario` makes of `plant`, its initial state, and the
/// open-loop inputs' breakpoints.
pub(crate) fn prepare<'a>(
    plant: &'a dyn Plant,
    scenario: &Scenario,
) -> Result<(System<'a>, Full, Vec<f64>), SimError> {
    let k = plant.mobility();
    let n = plant.wheels();
    let force_map = plant.force_map();
    let mut breakpoints = Vec::new();
    let forcing = match &scenario.drive {
        Drive::OpenLoop(knots) => {
            if knots.len() != n {
                return Err(SimError::new(format!(
                    "open-loop forces are given for {} wheels; the robot has {n} actuated wheels",
                    knots.len()
                )));
            }
            let inputs = knots
                .iter()
                .enumerate()
                .map(|(i, k)| PiecewiseLinear::new(k.clone(), i))
                .collect::<Result<Vec<_>, _>>()?;
            breakpoints.extend(inputs.iter().flat_map(PiecewiseLinear::breakpoints));
            Forcing::Open(inputs)
        }
        Drive::ClosedLoop {
            setpoint,
            controller,
        } => Forcing::Closed(PiLoop::new(controller, setpoint, &force_map)?),
        Drive::ClosedLoopSchedule {
            setpoints,
            controller,
        } => {
            let Some((_, first)) = setpoints.first() else {
                return Err(SimError::new("the setpoint schedule has no knot"));
            };
            let mut pi = PiLoop::new(controller, first, &force_map)?;
            pi.schedule(setpoints)?;
            breakpoints.extend(setpoints.iter().map(|&(t, _)| t));
            Forcing::Closed(pi)
        }
        Drive::Kinematic { setpoint } => {
            check_len("kinematic setpoint", setpoint, k, "mobility velocities")?;
            Forcing::Kinematic(setpoint.clone())
        }
    };
    let system = System::new(plant, scenario.friction.clone(), forcing)?;
    let initial = initial_state(&system, &scenario.initial)?;
    Ok((system, initial, breakpoints))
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

fn initial_state(system: &System, initial: &InitialState) -> Result<Full, SimError> {
    check_len("initial pose", &initial.pose, 3, "pose coordinates")?;
    let k = system.k;
    let n = system.n;
    let eta = match &initial.velocity {
        InitialVelocity::Rest => vec![0.0; k],
        InitialVelocity::Eta(eta) => {
            check_len("initial velocity", eta, k, "mobility velocities")?;
            eta.clone()
        }
        InitialVelocity::RimSpeeds(rims) => {
            check_len("initial rim-speed list", rims, n, "actuated wheels")?;
            let rim_map = system.force_map().transpose();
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
    };
    Ok(Full {
        pose: initial.pose,
        eta,
        wheel_angle: vec![0.0; n],
        integral: vec![0.0; system.channels()],
    })
}
