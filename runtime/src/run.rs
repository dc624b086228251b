//! One simulation described by names: the run that `chassis simulate` takes
//! from its flags and `chassis dataset` draws for each trajectory. Sharing it
//! is what makes every trajectory of a dataset equal `chassis simulate` with
//! its values.

use crate::columns::{body_velocity, columns, Column};
use crate::names::{
    betas_of_deltas, controller, initial_names, rim_names, steered_wheels, straight_ahead,
    takes_speed, SPEED,
};
use crate::{Error, Field};
use model_dsl::dynamics::AngleKind;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate_each, Angles, Drive, Event, InitialState, InitialVelocity, Integrator, PiConfig,
    Sample, Scenario, SimConfig,
};
use std::collections::BTreeMap;

/// A run's inputs by name, as `chassis simulate`'s flags give them.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// Simulated seconds.
    pub duration: f64,
    /// Output sample interval in s.
    pub dt: f64,
    pub integrator: Integrator,
    pub input: Input,
    /// The initial state: `x`, `y`, `phi`, and either the mobility
    /// velocities (`v`, `omega`), the forward speed `v` of a robot with one
    /// mobility velocity, or the rim speeds `v_<wheel>`; unnamed ones are 0.
    /// The steered and castor wheels' angles `beta_<wheel>`, or a steered
    /// wheel's `delta_<wheel>` from straight ahead; an unnamed steered wheel
    /// starts straight ahead, an unnamed castor at `beta = 0`.
    pub initial: BTreeMap<String, f64>,
    /// The model's friction block; `false` drops it.
    pub friction: bool,
    /// Independent steered wheels' angles `beta`: knots `(t, angle)` of
    /// named wheels, piecewise linear, held after the last; a wheel named
    /// neither here nor in `delta` keeps its initial angle.
    pub steer: Vec<(String, Knots)>,
    /// [`Run::steer`] from straight ahead: knots `(t, delta)` of named
    /// wheels, `delta_<wheel>` as conventions.md counts it; a wheel is
    /// steered in one of the two.
    pub delta: Vec<(String, Knots)>,
}

/// Knots `(t, value)` in increasing time.
pub type Knots = Vec<(f64, f64)>;

/// Named values: setpoint components, initial values.
pub type Named = BTreeMap<String, f64>;

/// What drives a [`Run`].
#[derive(Clone, Debug, PartialEq)]
pub enum Input {
    /// Open loop: knots `(t, F)` of named actuated wheels, piecewise
    /// linear, held after the last; unnamed wheels get 0 N.
    Forces(Vec<(String, Knots)>),
    /// Closed loop at one setpoint: the mobility velocities (`loop = body`,
    /// or the forward speed `v` of a robot with one) or rim speeds (`loop =
    /// wheels`) by name, unnamed ones 0.
    Setpoint(Named),
    /// Closed loop at a piecewise-constant setpoint: each knot's values held
    /// from its time to the next, the first also before it.
    Schedule(Vec<(f64, Named)>),
    /// The ideal kinematic model at a constant setpoint.
    Kinematic(Named),
}

impl Input {
    /// Whether the model's internal loop drives the robot.
    pub fn is_closed_loop(&self) -> bool {
        matches!(self, Input::Setpoint(_) | Input::Schedule(_))
    }
}

/// What a streamed run made besides its samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    /// Samples handed out, from `t = 0` to the duration.
    pub samples: usize,
    /// Every mode switch after `t = 0`, in time order.
    pub events: Vec<Event>,
}

impl Run {
    /// The output columns of this run of `runtime`.
    pub fn columns(&self, runtime: &Runtime) -> Vec<Column> {
        columns(runtime, self.input.is_closed_loop())
    }

    /// Simulates this run of `runtime`, handing each sample to `each` with
    /// its robot-frame velocity `[v, v_y, omega]` as soon as it is made:
    /// memory stays bounded however long the run. On an error the samples
    /// before it have been handed out.
    pub fn stream(
        &self,
        runtime: &Runtime,
        each: &mut dyn FnMut(&Sample, &[f64; 3]),
    ) -> Result<Summary, Error> {
        let (scenario, config) = self.plan(runtime)?;
        stream(runtime, &scenario, &config, each)
    }

    /// The simulator's scenario and settings for this run of `runtime`,
    /// checked: names the robot has, a controller for a setpoint, every
    /// setpoint one the force limit can hold against friction.
    pub fn plan(&self, runtime: &Runtime) -> Result<(Scenario, SimConfig), Error> {
        let setting = |field, value: f64, ok: bool| match ok {
            true => Ok(()),
            false => Err(Error::Setting { field, value }),
        };
        setting(
            Field::Duration,
            self.duration,
            self.duration.is_finite() && self.duration >= 0.0,
        )?;
        setting(Field::Dt, self.dt, self.dt.is_finite() && self.dt > 0.0)?;
        if let Integrator::Rk4 { step } = self.integrator {
            setting(Field::Step, step, step.is_finite() && step > 0.0)?;
        }
        let kinematic = matches!(self.input, Input::Kinematic(_));
        let robot = &runtime.derivation.robot;
        let initial = betas_of_deltas(
            &self.initial,
            &straight_ahead(runtime),
            Field::Initial,
            robot,
        )?;
        let angles = angles(&initial, &self.steer, &self.delta, runtime)?;
        let drive = match &self.input {
            Input::Forces(knots) => Drive::OpenLoop(forces(knots, runtime.wheels())?),
            Input::Kinematic(setpoint) => Drive::Kinematic {
                setpoint: named_values(
                    setpoint,
                    runtime.eta(),
                    Field::Setpoint,
                    "mobility velocity",
                )?,
            },
            Input::Setpoint(setpoint) => {
                let controller = controller(runtime)?;
                match forward_speed(setpoint, runtime, &controller)? {
                    Some(speed) => Drive::Speed { speed, controller },
                    None => {
                        let setpoint = setpoint_values(setpoint, runtime, &controller)?;
                        if self.friction && !runtime.dynamics.steered {
                            check_reachable(runtime, &controller, &setpoint)?;
                        }
                        Drive::ClosedLoop {
                            setpoint,
                            controller,
                        }
                    }
                }
            }
            Input::Schedule(knots) => {
                let controller = controller(runtime)?;
                let speeds = knots
                    .iter()
                    .map(|(t, values)| {
                        Ok(forward_speed(values, runtime, &controller)?.map(|v| (*t, v)))
                    })
                    .collect::<Result<Option<Vec<_>>, Error>>()?;
                match speeds {
                    Some(speeds) => Drive::SpeedSchedule { speeds, controller },
                    None => {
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
            initial: initial_state(&initial, runtime)?,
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

/// [`Run::stream`] of a run already planned ([`Run::plan`]), for a caller
/// that checks a run before it opens its output.
pub fn stream(
    runtime: &Runtime,
    scenario: &Scenario,
    config: &SimConfig,
    each: &mut dyn FnMut(&Sample, &[f64; 3]),
) -> Result<Summary, Error> {
    let mut samples = 0;
    let events = simulate_each(&runtime.plant, scenario, config, &mut |s: &Sample| {
        samples += 1;
        each(s, &body_velocity(runtime, s));
    })?;
    Ok(Summary { samples, events })
}

/// The forward speed a setpoint names as `v`, for a robot that takes it
/// ([`takes_speed`]); `None` where it names the mobility velocities.
fn forward_speed(
    given: &Named,
    runtime: &Runtime,
    controller: &PiConfig,
) -> Result<Option<f64>, Error> {
    let Some(&speed) = given.get(SPEED).filter(|_| takes_speed(runtime)) else {
        return Ok(None);
    };
    if let Some(bad) = given.keys().find(|k| *k != SPEED) {
        return Err(Error::SpeedWithOthers {
            name: bad.clone(),
            eta: runtime.eta().to_vec(),
        });
    }
    if controller.loop_kind != LoopKind::Body {
        return Err(Error::SpeedNeedsBodyLoop {
            robot: runtime.derivation.robot.clone(),
        });
    }
    Ok(Some(speed))
}

/// The angle states at `t = 0` and the steering profiles, by the wheels'
/// names: `beta_<wheel>` in `initial` (an unnamed steered wheel straight
/// ahead, a castor at 0), the wheel in `steer` or, from straight ahead, in
/// `delta`, which must be an independent steered wheel.
fn angles(
    initial: &Named,
    steer: &[(String, Knots)],
    delta: &[(String, Knots)],
    runtime: &Runtime,
) -> Result<Angles, Error> {
    let d = &runtime.dynamics;
    let mut steering: Vec<Option<Field>> = vec![None; d.angles.len()];
    let mut profiles = vec![Vec::new(); d.angles.len()];
    let given = steer
        .iter()
        .map(|s| (Field::Steer, s))
        .chain(delta.iter().map(|s| (Field::Delta, s)));
    for (field, (wheel, knots)) in given {
        let beta = format!("beta_{wheel}");
        let Some(i) = d.angles.iter().position(|b| *b == beta) else {
            return Err(Error::NotSteered {
                field,
                wheel: wheel.clone(),
                robot: runtime.derivation.robot.clone(),
                steered: steered_wheels(runtime),
            });
        };
        match d.angle_kinds[i] {
            AngleKind::Steered => {}
            AngleKind::Coordinated => {
                return Err(Error::Coordinated {
                    field,
                    wheel: wheel.clone(),
                    leaders: runtime
                        .derivation
                        .independent_steering
                        .iter()
                        .map(|b| crate::names::wheel_of(b).to_string())
                        .collect(),
                })
            }
            AngleKind::Castor => {
                return Err(Error::Castor {
                    field,
                    wheel: wheel.clone(),
                })
            }
        }
        match steering[i] {
            None => {}
            Some(before) if before == field => {
                return Err(Error::Twice {
                    field,
                    wheel: wheel.clone(),
                })
            }
            Some(_) => {
                return Err(Error::BothForms {
                    field: Field::Delta,
                    wheel: wheel.clone(),
                })
            }
        }
        increasing(knots, field, wheel)?;
        steering[i] = Some(field);
        profiles[i] = match (field, runtime.straight_ahead[i]) {
            (Field::Delta, Some(straight)) => {
                knots.iter().map(|&(t, a)| (t, straight + a)).collect()
            }
            _ => knots.clone(),
        };
    }
    Ok(Angles {
        initial: d
            .angles
            .iter()
            .zip(&runtime.straight_ahead)
            .map(|(b, straight)| initial.get(b).copied().unwrap_or(straight.unwrap_or(0.0)))
            .collect(),
        steering: profiles,
    })
}

/// Refuses knots whose times do not increase.
fn increasing(knots: &Knots, field: Field, name: &str) -> Result<(), Error> {
    for pair in knots.windows(2) {
        let (before, after) = (pair[0].0, pair[1].0);
        if after <= before {
            return Err(Error::KnotOrder {
                field,
                name: name.to_string(),
                before,
                after,
            });
        }
    }
    Ok(())
}

fn setpoint_values(
    given: &Named,
    runtime: &Runtime,
    controller: &PiConfig,
) -> Result<Vec<f64>, Error> {
    match controller.loop_kind {
        LoopKind::Body => named_values(given, runtime.eta(), Field::Setpoint, "mobility velocity"),
        LoopKind::Wheels => {
            named_values(given, runtime.wheels(), Field::Setpoint, "actuated wheel")
        }
    }
}

/// Refuses a setpoint whose steady state needs more traction than the
/// force limit gives: the loop could never reach it.
fn check_reachable(
    runtime: &Runtime,
    controller: &PiConfig,
    setpoint: &[f64],
) -> Result<(), Error> {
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
            return Err(Error::Unreachable {
                wheel: w.clone(),
                needed: f.abs(),
                limit: controller.force_limit,
            });
        }
    }
    Ok(())
}

/// Values for every name in `names` from `given`; unnamed ones are 0,
/// unknown names are errors.
fn named_values(
    given: &Named,
    names: &[String],
    field: Field,
    what: &'static str,
) -> Result<Vec<f64>, Error> {
    unknown_names(given, names, field, what)?;
    Ok(names
        .iter()
        .map(|n| given.get(n).copied().unwrap_or(0.0))
        .collect())
}

fn unknown_names(
    given: &Named,
    names: &[String],
    field: Field,
    what: &'static str,
) -> Result<(), Error> {
    match given.keys().find(|k| !names.contains(k)) {
        None => Ok(()),
        Some(bad) => Err(Error::Unknown {
            field,
            name: bad.clone(),
            what,
            known: names.to_vec(),
        }),
    }
}

/// Per actuated wheel (in `wheels` order) its knots, from knots by name.
fn forces(given: &[(String, Knots)], wheels: &[String]) -> Result<Vec<Knots>, Error> {
    let mut knots: Vec<Option<Knots>> = vec![None; wheels.len()];
    for (wheel, list) in given {
        let i = wheels
            .iter()
            .position(|w| w == wheel)
            .ok_or_else(|| Error::Unknown {
                field: Field::Force,
                name: wheel.clone(),
                what: "actuated wheel",
                known: wheels.to_vec(),
            })?;
        if knots[i].is_some() {
            return Err(Error::Twice {
                field: Field::Force,
                wheel: wheel.clone(),
            });
        }
        increasing(list, Field::Force, wheel)?;
        knots[i] = Some(list.clone());
    }
    Ok(knots.into_iter().map(Option::unwrap_or_default).collect())
}

/// `x, y, phi`, and the mobility velocities, the forward speed or the rim
/// speeds `v_<wheel>`.
fn initial_state(given: &Named, runtime: &Runtime) -> Result<InitialState, Error> {
    unknown_names(
        given,
        &initial_names(runtime),
        Field::Initial,
        "pose coordinate, velocity or rim speed",
    )?;
    let rim_names = rim_names(runtime);
    let value = |n: &str| given.get(n).copied().unwrap_or(0.0);
    let pose = [value("x"), value("y"), value("phi")];
    if takes_speed(runtime) && given.contains_key(SPEED) {
        if runtime
            .eta()
            .iter()
            .chain(&rim_names)
            .any(|n| given.contains_key(n))
        {
            return Err(Error::InitialForms { speed: true });
        }
        return Ok(InitialState {
            pose,
            velocity: InitialVelocity::Speed(value(SPEED)),
        });
    }
    let eta_given = runtime.eta().iter().any(|n| given.contains_key(n));
    let rim_given = rim_names.iter().any(|n| given.contains_key(n));
    let velocity = match (eta_given, rim_given) {
        (true, true) => return Err(Error::InitialForms { speed: false }),
        (true, false) => InitialVelocity::Eta(runtime.eta().iter().map(|n| value(n)).collect()),
        (false, true) => InitialVelocity::RimSpeeds(rim_names.iter().map(|n| value(n)).collect()),
        (false, false) => InitialVelocity::Rest,
    };
    Ok(InitialState { pose, velocity })
}
