//! The derived steered dynamics of `models/car.chassis` against the
//! hand-written bicycle model [`car`] (conventions.md, "Dynamics of steered
//! and castor robots"): the body velocity and rim speeds, the state rates
//! without and with friction, and a run through a turn stepped by the
//! evaluator and by the generated step (`generated::car`).
//!
//! The derivation's state is `[x, y, phi, eta_1]` with the front wheels'
//! angles `beta_front_right` (the independent steered wheel) and
//! `beta_front_left` (coordinated); the reference's is `[x, y, phi, v]` with
//! the bicycle's angle `delta`. Each point is drawn in the reference's
//! variables and carried over by the reference's own Ackermann geometry
//! ([`car::front_wheel_angles`], [`car::front_wheel_rates`],
//! [`car::steering_angle`]) and the derivation's forward speed
//! `v = s(beta) eta_1` (`EvaluatedPlant::forward_speed`), so `v_dot = s eta_1_dot +
//! (ds/dbeta . beta_dot) eta_1`.

use super::agreement::DT;
use super::kinematics::show;
use super::shipped::emitted_from;
use super::{CheckResult, Worst, KINEMATIC_TOLERANCE};
use crate::points::Rng;
use crate::reference::car;
use generated::car as robot;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Angles, Drive, EvaluatedPlant, InitialState, Integrator, Scenario, SimConfig,
};

/// The robot `generated::car` and [`car`] are written for (`robot Car { .. }`).
pub const CAR_ROBOT: &str = "Car";

/// Random points of each pointwise check.
pub const CAR_POINTS: usize = 200;

/// The largest bicycle angle of a random point [rad]: about 34 degrees, a
/// turn of 1.5 wheelbases' radius, well inside `(-pi/2, pi/2)` where
/// `Sigma` keeps its rank.
pub const MAX_DELTA: f64 = 0.6;

/// The smallest forward speed of a point with friction [m/s]: the reference's
/// friction is the rolling law, defined for `v != 0`.
pub const MIN_ROLLING_SPEED: f64 = 0.05;

/// The pointwise checks compare exact identities evaluated in floating
/// point (the derivation's entries against the reference's closed forms),
/// so they share the consistency checks' tolerance.
pub const CAR_TOLERANCE: f64 = KINEMATIC_TOLERANCE;

/// The evaluator against the reference along the turn. Both run classical
/// RK4 at [`DT`] with the same values at every step end, but the evaluator
/// integrates `eta_1` with `beta_front_right` linear inside each step while
/// the reference integrates `v` with `delta` linear, and neither change of
/// variables is linear: the two steering profiles differ inside a step by
/// `O(DT^2)`, and so do the runs (measured: `3.5e-7`, in `phi` at the end of
/// the turn, falling fourfold when `DT` halves, a test checks). The
/// tolerance leaves a factor 30; a 1 % error in `J` deviates by `1e-3`.
pub const TURN_TOLERANCE: f64 = 1e-5;

/// Seconds of the turn.
pub const TURN_DURATION: f64 = 2.0;

/// The bicycle angle `delta(t)` of the turn, piecewise linear `(t, delta)`:
/// into a left turn, held, across to the right, straight again.
pub const TURN: [(f64, f64); 5] = [(0.0, 0.0), (0.5, 0.5), (1.0, 0.5), (1.5, -0.3), (2.0, 0.0)];

/// The rear wheels' constant traction `[right, left]` [N] through the turn:
/// from rest, about three and two times the breakaway force `F_s = 0.12 N`
/// of the model file, unequal so that the levers `1 +- w tan(delta)/L`
/// matter.
pub const TURN_FORCES: [f64; 2] = [0.35, 0.25];

/// `delta` of [`TURN`] at `t`.
pub fn turn_angle(t: f64) -> f64 {
    let i = TURN
        .windows(2)
        .position(|k| t <= k[1].0)
        .unwrap_or(TURN.len() - 2);
    let ((t0, d0), (t1, d1)) = (TURN[i], TURN[i + 1]);
    d0 + (d1 - d0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
}

/// The reference's parameters for the model behind `runtime`: the half
/// track `w` and `L = sqrt(3) w` (the front wheels at `(sqrt(3) w, -+w)`,
/// [`car`]'s "Relation to `models/car.chassis`"), `m`, `J`, and the rear
/// wheels' friction law, which must be the same on both. Without a
/// `friction` block the reference has none.
pub fn car_params(runtime: &Runtime) -> Result<car::Params, String> {
    if runtime.wheels() != robot::ACTUATED_WHEELS {
        return Err(format!(
            "the car's reference drives the wheels {:?}, the model has {:?}",
            robot::ACTUATED_WHEELS,
            runtime.wheels()
        ));
    }
    let get = |name: &str| {
        runtime
            .values
            .get(name)
            .copied()
            .ok_or_else(|| format!("the car's reference needs the parameter `{name}`"))
    };
    let w = get("w")?;
    let p = car::Params {
        wheelbase: 3f64.sqrt() * w,
        half_track: w,
        m: get("m")?,
        inertia: get("J")?,
        ..car::Params::default()
    };
    match runtime.friction.as_deref() {
        None => Ok(p.without_friction()),
        Some([right, left]) if right == left => Ok(car::Params {
            normal: right.normal,
            mu_k: right.mu_k,
            mu_s: right.mu_s,
            mu_v: right.mu_v,
            c_s: right.c_s,
            ..p
        }),
        Some(_) => Err("the car's reference needs the same friction on both rear wheels".into()),
    }
}

/// Every check of this module but the generated step's: check names
/// `reference-body-velocity`, `reference-dynamics`,
/// `reference-dynamics/friction` (where the model has friction) and
/// `agreement/turn/evaluator-vs-reference`. Take `reference` from
/// [`car_params`] to check a model; change it to see the checks fail.
pub fn car_reference_checks(
    runtime: &Runtime,
    reference: &car::Params,
    rng: &mut Rng,
) -> Vec<CheckResult> {
    let mut results = vec![
        body_velocity_matches(runtime, reference, rng),
        rates_match(runtime, &reference.clone().without_friction(), false, rng),
    ];
    if runtime.friction.is_some() {
        results.push(rates_match(runtime, reference, true, rng));
    }
    results.push(evaluator_turn_agrees(runtime, reference));
    results
}

/// The plant's quantities at one point: angles, the forward speed per unit
/// `eta_1` and its gradient by the angles.
struct At {
    angles: Vec<f64>,
    speed: f64,
    gradient: Vec<f64>,
}

fn at(plant: &EvaluatedPlant, reference: &car::Params, delta: f64) -> Result<At, String> {
    let angles = car::front_wheel_angles(reference, delta).to_vec();
    if plant.angle_kinds().len() != angles.len() {
        return Err(format!(
            "the car's reference has 2 steered wheels, the model {} angle states",
            plant.angle_kinds().len()
        ));
    }
    let mut gradient = vec![0.0; angles.len()];
    let speed = plant
        .forward_speed(&angles, &mut gradient)
        .ok_or("the derived dynamics have no forward speed `x_dot_L = s eta_1`")?;
    if speed == 0.0 {
        return Err(format!(
            "the forward speed per unit eta_1 is 0 at delta = {delta}"
        ));
    }
    Ok(At {
        angles,
        speed,
        gradient,
    })
}

/// `reference-body-velocity`: at random bicycle angles in
/// `[-MAX_DELTA, MAX_DELTA)` (every tenth point straight ahead) and forward
/// speeds in `[-1, 1)` m/s, the derived body velocity `Sigma(beta) eta` is
/// the bicycle's `[v, 0, v tan(delta)/L]`, the derived rim speeds
/// `force_map^T eta` are [`car::rim_speeds`], and Ackermann's front left
/// angle satisfies the derived coordination condition (its residual over its
/// slope, the angle error in rad, is 0). Relative to `max(1, |reference|)`.
pub fn body_velocity_matches(
    runtime: &Runtime,
    reference: &car::Params,
    rng: &mut Rng,
) -> CheckResult {
    const CHECK: &str = "reference-body-velocity";
    let model = runtime.derivation.robot.as_str();
    let plant = &runtime.plant;
    let (k, na) = (plant.mobility(), plant.wheels());
    let mut worst = Worst::new(CAR_TOLERANCE);
    let (mut mass, mut inverse, mut map) = (vec![0.0; k * k], vec![0.0; k * k], vec![0.0; k * na]);
    for n in 0..CAR_POINTS {
        let delta = if n % 10 == 0 {
            0.0
        } else {
            rng.uniform(-MAX_DELTA, MAX_DELTA)
        };
        let v = rng.uniform(-1.0, 1.0);
        let point = match at(plant, reference, delta) {
            Ok(p) => p,
            Err(e) => return CheckResult::failed(CHECK, model, CAR_TOLERANCE, e),
        };
        let eta = [v / point.speed];
        let place = || format!("delta = {delta}, v = {v}");
        let body = plant.body_velocity_at(&eta, &point.angles);
        let expected = [v, 0.0, car::yaw_rate(reference, v, delta)];
        let scale = expected.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for (i, name) in ["x_dot_L", "y_dot_L", "phi_dot"].iter().enumerate() {
            worst.compare(body[i], expected[i], scale, || {
                format!("{name}, {}", place())
            });
        }
        plant.matrices_at(&point.angles, &mut mass, &mut inverse, &mut map);
        let rims = car::rim_speeds(reference, v, delta);
        for (i, wheel) in runtime.wheels().iter().enumerate() {
            let derived = map[i] * eta[0];
            worst.compare(derived, rims[i], rims[i].abs().max(1.0), || {
                format!("rim speed of `{wheel}`, {}", place())
            });
        }
        let (mut residual, mut slope) = (vec![0.0; 2], vec![0.0; 2]);
        plant.coordination(&point.angles, &mut residual, &mut slope);
        worst.compare(residual[1] / slope[1], 0.0, 1.0, || {
            format!("coordination of `beta_front_left`, {}", place())
        });
    }
    worst.result(
        CHECK,
        model,
        &format!(
            "body velocity, rim speeds and Ackermann's front left angle equal the bicycle \
             model's at {CAR_POINTS} random steering angles and speeds"
        ),
    )
}

/// `reference-dynamics` (`friction = false`) and
/// `reference-dynamics/friction`: at random states (heading in `[-pi, pi)`,
/// forward speed in `[-1, 1)` m/s, with friction at least
/// [`MIN_ROLLING_SPEED`] in size), bicycle angles in `[-MAX_DELTA,
/// MAX_DELTA)`, steering rates in `[-1, 1)` rad/s and rear traction forces
/// in `[-1, 1)` N, the derived state rates `[x_dot, y_dot, phi_dot, v_dot]`
/// equal [`car::rates`]. Derived: the pose rates from `Sigma(beta) eta`
/// rotated by `phi`, `eta_dot = M(beta)^-1 (force_map(beta) F' - bias(eta,
/// beta, zeta))` with `F' = F - F_fr`, the friction of the model's laws
/// (eq. 28) at the derived rim speeds, and `v_dot` by the chain rule (module
/// docs). Relative to `max(1, |reference|)`.
pub fn rates_match(
    runtime: &Runtime,
    reference: &car::Params,
    friction: bool,
    rng: &mut Rng,
) -> CheckResult {
    let check = if friction {
        "reference-dynamics/friction"
    } else {
        "reference-dynamics"
    };
    let model = runtime.derivation.robot.as_str();
    let plant = &runtime.plant;
    let (k, na) = (plant.mobility(), plant.wheels());
    let laws = match (friction, runtime.friction.as_deref()) {
        (false, _) => None,
        (true, Some(laws)) => Some(laws),
        (true, None) => {
            return CheckResult::failed(check, model, CAR_TOLERANCE, "the model has no friction")
        }
    };
    let mut worst = Worst::new(CAR_TOLERANCE);
    let (mut mass, mut inverse, mut map) = (vec![0.0; k * k], vec![0.0; k * k], vec![0.0; k * na]);
    let (mut bias, mut angle_rates) = (vec![0.0; k], vec![0.0; 2]);
    for _ in 0..CAR_POINTS {
        let phi = rng.uniform(-std::f64::consts::PI, std::f64::consts::PI);
        let mut v = rng.uniform(-1.0, 1.0);
        if friction && v.abs() < MIN_ROLLING_SPEED {
            v = MIN_ROLLING_SPEED.copysign(v);
        }
        let delta = rng.uniform(-MAX_DELTA, MAX_DELTA);
        let delta_dot = rng.uniform(-1.0, 1.0);
        let forces = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
        let point = match at(plant, reference, delta) {
            Ok(p) => p,
            Err(e) => return CheckResult::failed(check, model, CAR_TOLERANCE, e),
        };
        let eta = [v / point.speed];
        let steering = [car::front_wheel_rates(reference, delta, delta_dot)[0], 0.0];
        plant.matrices_at(&point.angles, &mut mass, &mut inverse, &mut map);
        plant.bias_at(&eta, &point.angles, &steering, &mut bias);
        plant.angle_rates(&eta, &point.angles, &steering, &mut angle_rates);
        let net: Vec<f64> = (0..na)
            .map(|i| {
                let rim = map[i] * eta[0];
                forces[i] - laws.map_or(0.0, |laws| laws[i].sliding(rim))
            })
            .collect();
        let generalised: f64 = (0..na).map(|i| map[i] * net[i]).sum();
        let eta_dot = inverse[0] * (generalised - bias[0]);
        let speed_rate: f64 = (0..2).map(|j| point.gradient[j] * angle_rates[j]).sum();
        let body = plant.body_velocity_at(&eta, &point.angles);
        let (sin, cos) = phi.sin_cos();
        let derived = [
            cos * body[0] - sin * body[1],
            sin * body[0] + cos * body[1],
            body[2],
            point.speed * eta_dot + speed_rate * eta[0],
        ];
        let expected = car::rates(reference, &[0.0, 0.0, phi, v], delta, delta_dot, forces);
        let scale = expected.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for (i, name) in ["x_dot", "y_dot", "phi_dot", "v_dot"].iter().enumerate() {
            worst.compare(derived[i], expected[i], scale, || {
                format!(
                    "{name}, phi = {phi}, v = {v}, delta = {delta}, delta_dot = {delta_dot}, \
                     forces = {}",
                    show(&forces)
                )
            });
        }
    }
    let with = if friction {
        "with the model's friction"
    } else {
        "without friction"
    };
    worst.result(
        check,
        model,
        &format!(
            "x_dot, y_dot, phi_dot, v_dot equal the bicycle model's {with} at {CAR_POINTS} \
             random states, steering angles and rates, and forces"
        ),
    )
}

/// What a run shows at a step end: `[x, y, phi, v, delta,
/// beta_front_left]`.
type Shown = [f64; 6];

const SHOWN: [&str; 6] = ["x", "y", "phi", "v", "delta", "beta_front_left"];

/// The front right wheel's angle at `t` of the turn.
fn turn_beta(reference: &car::Params, t: f64) -> f64 {
    car::front_wheel_angles(reference, turn_angle(t))[0]
}

/// Steps [`car::step`] through the turn at `dt` and compares the end of
/// step `n` with `advance(n, t0, t1)`, another implementation's state there.
fn compare_with_reference(
    (check, model): (&str, &str),
    reference: &car::Params,
    (what, dt): (&str, f64),
    mut advance: impl FnMut(usize, f64, f64) -> Result<Shown, String>,
) -> CheckResult {
    let steps = (TURN_DURATION / dt).round() as usize;
    let mut worst = Worst::new(TURN_TOLERANCE);
    let mut s: car::State = [0.0; 4];
    let mut last = [0.0; 6];
    for n in 0..steps {
        let (t0, t1) = (n as f64 * dt, (n + 1) as f64 * dt);
        let input = car::Input {
            forces_start: TURN_FORCES,
            forces_end: TURN_FORCES,
            delta_start: turn_angle(t0),
            delta_end: turn_angle(t1),
        };
        car::step(reference, &mut s, &input, dt);
        let got = match advance(n, t0, t1) {
            Ok(got) => got,
            Err(e) => {
                let detail = format!("{what} failed from t = {t0} s: {e}");
                return CheckResult::failed(check, model, TURN_TOLERANCE, detail);
            }
        };
        let expected = [
            s[0],
            s[1],
            s[2],
            s[3],
            input.delta_end,
            car::front_wheel_angles(reference, input.delta_end)[1],
        ];
        for i in 0..6 {
            worst.compare(got[i], expected[i], expected[i].abs().max(1.0), || {
                format!("{} at t = {t1}", SHOWN[i])
            });
        }
        last = std::array::from_fn(|i| got[i] - expected[i]);
    }
    let detail = format!(
        "{what} against verify::reference::car::step through the turn (delta knots {TURN:?}, \
         forces {TURN_FORCES:?} N from rest), RK4 at dt = {dt:e}: x, y, phi, v, delta, \
         beta_front_left at every step, relative to max(1, |reference|); final differences \
         [{}]",
        last.map(|d| format!("{d:.1e}")).join(", ")
    );
    worst.result(check, model, &detail)
}

/// `agreement/turn/evaluator-vs-reference`: the evaluator
/// (`model_dsl::sim::simulate`, RK4 at [`DT`], events located) through the
/// turn, the front right wheel's angle given at every step end by Ackermann
/// ([`car::front_wheel_angles`]), against [`car::step`]; see
/// [`TURN_TOLERANCE`].
pub fn evaluator_turn_agrees(runtime: &Runtime, reference: &car::Params) -> CheckResult {
    evaluator_turn_agrees_at(runtime, reference, DT)
}

/// [`evaluator_turn_agrees`] with the step `dt` [s] for both.
pub fn evaluator_turn_agrees_at(
    runtime: &Runtime,
    reference: &car::Params,
    dt: f64,
) -> CheckResult {
    const CHECK: &str = "agreement/turn/evaluator-vs-reference";
    let model = runtime.derivation.robot.as_str();
    let steps = (TURN_DURATION / dt).round() as usize;
    let knots = (0..=steps)
        .map(|n| (n as f64 * dt, turn_beta(reference, n as f64 * dt)))
        .collect();
    let scenario = Scenario {
        drive: Drive::OpenLoop(TURN_FORCES.iter().map(|&f| vec![(0.0, f)]).collect()),
        friction: runtime.friction.clone(),
        initial: InitialState::default(),
        angles: Angles {
            initial: Vec::new(),
            steering: vec![knots, Vec::new()],
        },
    };
    let config = SimConfig {
        duration: TURN_DURATION,
        dt,
        integrator: Integrator::Rk4 { step: dt },
        locate_events: true,
    };
    let trajectory = match simulate(&runtime.plant, &scenario, &config) {
        Ok(t) => t,
        Err(e) => return CheckResult::failed(CHECK, model, TURN_TOLERANCE, e.message),
    };
    let plant = &runtime.plant;
    compare_with_reference(
        (CHECK, model),
        reference,
        ("model_dsl::sim::simulate", dt),
        |n, _, _| {
            let b = trajectory
                .samples
                .get(n + 1)
                .ok_or("the trajectory ended early")?;
            let mut gradient = vec![0.0; b.angles.len()];
            let speed = plant
                .forward_speed(&b.angles, &mut gradient)
                .ok_or("no forward speed")?;
            Ok([
                b.pose[0],
                b.pose[1],
                b.pose[2],
                speed * b.eta[0],
                car::steering_angle(reference, b.angles[0]),
                b.angles[1],
            ])
        },
    )
}

/// `agreement/turn/generated-vs-reference`: the checked-in
/// `generated::car::step` through the turn (its `Input` carries the front
/// right wheel's angle at each step's start and end) against [`car::step`],
/// when `source`, the model behind `runtime`, emitted `generated/src/car.rs`;
/// none for any other model. See [`TURN_TOLERANCE`].
pub fn generated_turn_agrees(
    source: &str,
    runtime: &Runtime,
    reference: &car::Params,
) -> Option<CheckResult> {
    let model = runtime.derivation.robot.as_str();
    let checked_in = include_str!("../../../generated/src/car.rs");
    if !emitted_from(source, model, "car", checked_in) {
        return None;
    }
    Some(generated_turn_agrees_with(
        model,
        &robot::Params::default(),
        reference,
    ))
}

/// [`generated_turn_agrees`] with the generated module's parameters `p`.
pub fn generated_turn_agrees_with(
    model: &str,
    p: &robot::Params,
    reference: &car::Params,
) -> CheckResult {
    const CHECK: &str = "agreement/turn/generated-vs-reference";
    let input = |t0: f64, t1: f64| robot::Input::Forces {
        start: TURN_FORCES,
        end: TURN_FORCES,
        steering: robot::Steering {
            start: [turn_beta(reference, t0)],
            end: [turn_beta(reference, t1)],
        },
    };
    let mut s = robot::initial_state(p, [0.0; 3], [0.0; robot::K], &input(0.0, DT));
    compare_with_reference(
        (CHECK, model),
        reference,
        ("generated::car::step", DT),
        |_, t0, t1| {
            robot::step(p, &mut s, &input(t0, t1), t1 - t0).map_err(|e| e.to_string())?;
            let speed = robot::forward_speed(p, &robot::Angles::new(s.angles))[0];
            Ok([
                s.pose[0],
                s.pose[1],
                s.pose[2],
                speed * s.eta[0],
                car::steering_angle(reference, s.angles[0]),
                s.angles[1],
            ])
        },
    )
}
