//! Issue 29: the linearisations of steered robots. The car's slipping-mode
//! Jacobians predict a small perturbation of a steady turn as the simulator
//! evolves it, the coordinated wheel follows the steering as the kinematic
//! model says, and the points where that breaks are clear errors. The
//! checks against finite differences of the plant are `verify`'s.

use model_dsl::eval::Tape;
use model_dsl::jacobians::{kinematic, slipping_mode, SlippingMode};
use model_dsl::runtime::Runtime;
use model_dsl::sim::{simulate, Angles, Drive, InitialState, InitialVelocity, Scenario, SimConfig};
use model_dsl::Model;
use std::collections::BTreeMap;
use std::f64::consts::PI;

fn load(stem: &str) -> Model {
    let path = format!("{}/../models/{stem}.chassis", env!("CARGO_MANIFEST_DIR"));
    model_dsl::parse_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn mode_of(model: &Model) -> SlippingMode {
    let d = model_dsl::derive(model).unwrap();
    slipping_mode(model, &d).unwrap().unwrap()
}

/// The car's parameters at the pose 0 with `beta_front_right` set.
fn car_values(model: &Model, beta_front_right: f64) -> BTreeMap<String, f64> {
    let mut values = model.values(&BTreeMap::new()).unwrap();
    for s in ["x", "y", "phi"] {
        values.insert(s.into(), 0.0);
    }
    values.insert("beta_front_right".into(), beta_front_right);
    values
}

/// The car's front right wheel straight ahead (`pi/2 - alpha`, conventions.md).
const STRAIGHT: f64 = 2.0 * PI / 3.0;

#[test]
fn the_car_state_ends_with_its_steering_angle_and_its_rate_is_an_input() {
    let mode = mode_of(&load("car"));
    let open = &mode.open_loop;
    assert_eq!(open.state, ["x", "y", "phi", "eta_1", "beta_front_right"]);
    assert_eq!(
        open.inputs,
        ["F_rear_right", "F_rear_left", "beta_front_right_dot"]
    );
    // beta_s_dot = zeta: its row is a unit row of B and a zero row of A.
    for j in 0..5 {
        assert_eq!(open.a.get(4, j).to_string(), "0");
    }
    assert_eq!(open.b.get(4, 2).to_string(), "1");
    let closed = &mode.closed_loop.as_ref().unwrap().linearisation;
    assert_eq!(closed.state[5], "int_eta_1");
    assert_eq!(closed.inputs, ["eta_1_w", "beta_front_right_dot"]);
    assert_eq!(mode.steering, ["beta_front_right"]);
    assert_eq!(mode.coordinated[0].angle, "beta_front_left");
}

/// The coordinated wheel's rate by the implicit function theorem is the
/// kinematic model's: `B`'s `beta_front_left_dot` row in the
/// `beta_front_right_dot` column, and the slope of the root that Newton's
/// method finds as the steering moves (central differences).
#[test]
fn the_coordinated_rate_is_the_kinematic_models_and_the_roots_slope() {
    let model = load("car");
    let d = model_dsl::derive(&model).unwrap();
    let mode = mode_of(&model);
    let k = kinematic(&model, &d).unwrap();
    let row = k.state.iter().position(|s| s == "beta_front_left").unwrap();
    let col = k
        .inputs
        .iter()
        .position(|s| s == "beta_front_right_dot")
        .unwrap();
    let solved = |beta: f64| {
        let mut v = car_values(&model, beta);
        mode.coordinate(&mut v, &|_| false).unwrap();
        v
    };
    for delta in [-0.6, -0.25, 0.1, 0.45, 0.7] {
        let at = solved(STRAIGHT + delta);
        let b = k.b.get(row, col).eval_map(&at).unwrap();
        let ift = mode.coordinated[0].by_steering[0].eval_map(&at).unwrap();
        let h = 1e-6;
        let slope = (solved(STRAIGHT + delta + h)["beta_front_left"]
            - solved(STRAIGHT + delta - h)["beta_front_left"])
            / (2.0 * h);
        assert!((b - ift).abs() < 1e-12, "delta {delta}: B {b}, IFT {ift}");
        assert!(
            (b - slope).abs() < 1e-8,
            "delta {delta}: B {b}, root {slope}"
        );
        // Ackermann: the inner (left) wheel turns more on a left turn.
        assert_eq!(b > 1.0, delta > 0.0, "delta {delta}: {b}");
    }
}

/// RK4 of the linear time-varying `dx_dot = A(t) dx` over the samples'
/// times, `A` at the nominal samples (linear between them).
fn propagate(
    a_at: &dyn Fn(usize, f64) -> Vec<f64>,
    dx: &[f64],
    steps: usize,
    dt: f64,
) -> Vec<Vec<f64>> {
    let n = dx.len();
    let rate = |i: usize, s: f64, x: &[f64]| -> Vec<f64> {
        let a = a_at(i, s);
        (0..n)
            .map(|r| (0..n).map(|c| a[r * n + c] * x[c]).sum())
            .collect()
    };
    let mut out = vec![dx.to_vec()];
    let mut x = dx.to_vec();
    for i in 0..steps {
        let shifted =
            |k: &[f64], c: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + c * b).collect() };
        let k1 = rate(i, 0.0, &x);
        let k2 = rate(i, 0.5, &shifted(&k1, dt / 2.0));
        let k3 = rate(i, 0.5, &shifted(&k2, dt / 2.0));
        let k4 = rate(i, 1.0, &shifted(&k3, dt));
        x = (0..n)
            .map(|j| x[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]))
            .collect();
        out.push(x.clone());
    }
    out
}

/// The car on a steady left turn at 0.5 m/s (the front right wheel 0.3 rad
/// from straight ahead, each rear wheel's traction equal to its friction,
/// so that nothing but the heading moves), and the same run from a state
/// perturbed in speed, heading and steering angle: the open loop's `A`
/// along the turn predicts the difference over 0.5 s to within 1 % of its
/// size, as `chassis simulate` integrates it.
#[test]
fn the_linearised_car_predicts_a_perturbed_steady_turn() {
    let model = load("car");
    let runtime = Runtime::new(&model, &BTreeMap::new()).unwrap();
    let mode = mode_of(&model);
    let turn = mode
        .turn_point(&car_values(&model, STRAIGHT + 0.3), 0.5)
        .unwrap();
    let laws = runtime.friction.clone().unwrap();
    let rims: Vec<f64> = mode
        .rim_speeds
        .iter()
        .map(|v| v.eval_map(&turn).unwrap())
        .collect();
    let forces: Vec<f64> = rims
        .iter()
        .zip(&laws)
        .map(|(v, law)| law.sliding(*v))
        .collect();
    let open = &mode.open_loop;
    let mut point = turn.clone();
    for (name, f) in open.inputs.iter().zip(&forces) {
        point.insert(name.clone(), *f);
    }
    let eta_dot = open.rates[3].eval_map(&point).unwrap();
    assert!(
        eta_dot.abs() < 1e-12,
        "not a steady turn: eta_1_dot = {eta_dot}"
    );

    let (dt, duration) = (1e-3, 0.5);
    let run = |d_eta: f64, d_phi: f64, d_beta: f64| {
        let scenario = Scenario {
            drive: Drive::OpenLoop(forces.iter().map(|f| vec![(0.0, *f)]).collect()),
            friction: Some(laws.clone()),
            initial: InitialState {
                pose: [0.0, 0.0, d_phi],
                velocity: InitialVelocity::Eta(vec![turn["eta_1"] + d_eta]),
            },
            angles: Angles {
                initial: vec![turn["beta_front_right"] + d_beta, turn["beta_front_left"]],
                steering: Vec::new(),
            },
        };
        let config = SimConfig {
            duration,
            dt,
            ..SimConfig::default()
        };
        simulate(&runtime.plant, &scenario, &config)
            .unwrap()
            .samples
    };
    let nominal = run(0.0, 0.0, 0.0);
    let dx0 = [0.0, 0.0, 2e-3, 1e-3 * turn["eta_1"].abs(), 2e-3];
    let perturbed = run(dx0[3], dx0[2], dx0[4]);
    let state =
        |s: &model_dsl::sim::Sample| vec![s.pose[0], s.pose[1], s.pose[2], s.eta[0], s.angles[0]];

    let mut names = open.state.clone();
    names.extend(open.inputs.iter().cloned());
    names.push("beta_front_left".into());
    let tape = Tape::compile_with_constants(open.a.entries(), &names, &runtime.values).unwrap();
    let a_at = |i: usize, s: f64| -> Vec<f64> {
        let (x0, x1) = (
            state(&nominal[i]),
            state(&nominal[(i + 1).min(nominal.len() - 1)]),
        );
        let mut x: Vec<f64> = x0.iter().zip(&x1).map(|(a, b)| a + s * (b - a)).collect();
        x.extend(&forces);
        x.push(0.0);
        x.push(nominal[i].angles[1]);
        tape.eval_vec(&x)
    };
    let predicted = propagate(&a_at, &dx0, nominal.len() - 1, dt);
    let actual: Vec<Vec<f64>> = nominal
        .iter()
        .zip(&perturbed)
        .map(|(n, p)| state(p).iter().zip(state(n)).map(|(a, b)| a - b).collect())
        .collect();
    let size = actual.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = predicted
        .iter()
        .flatten()
        .zip(actual.iter().flatten())
        .fold(0.0_f64, |m, (p, a)| m.max((p - a).abs()));
    // The perturbation moves the pose by centimetres' fractions: the turn's
    // heading rate changes with the steering and the speed.
    assert!(size > 1e-3, "{size}");
    assert!(worst <= 0.01 * size, "prediction off by {worst} of {size}");
    eprintln!(
        "steady turn: linear prediction off by {:.2e} of {size:.3e}",
        worst / size
    );
}

#[test]
fn a_steering_angle_where_the_forward_speed_does_not_determine_the_motion_is_an_error() {
    let model = load("car");
    let mode = mode_of(&model);
    // At beta = pi the front right wheel's axle passes through the rear
    // axle's midpoint: the car turns on the spot, its forward speed 0.
    let err = mode.turn_point(&car_values(&model, PI), 0.5).unwrap_err();
    assert!(
        err.contains("steered wheel `front_right` at beta = 3.14159")
            && err.contains("the forward speed does not determine the motion"),
        "{err}"
    );
    let eta = mode.turn_point(&car_values(&model, STRAIGHT), 0.5).unwrap()["eta_1"];
    // Straight ahead, v = -2 sqrt(3) w eta_1 (the model file's comment).
    assert!(
        (eta + 0.5 / (2.0 * 3f64.sqrt() * 0.1)).abs() < 1e-12,
        "{eta}"
    );
}

/// A steered wheel on the fixed axle's line, coordinated with a front wheel:
/// where the front wheel's axle passes through it, every angle of it meets
/// the condition, which then says nothing of its angle.
const PIVOT: &str = "robot Pivot {
    params { r = 0.05, w = 0.1, L = 0.3, m = 1, g = 9.81 }
    wheels {
        front: steered { alpha = 0, l = L, radius = r },
        rear:  fixed   { alpha = -pi/2, beta = pi, l = w, radius = r, actuated = false },
        side:  steered { alpha = pi/2, l = w, radius = r, actuated = false },
    }
    body { mass = m, inertia = 0.01 }
}";

#[test]
fn a_point_where_the_coordination_has_no_root_is_an_error() {
    let model = model_dsl::parse_str(PIVOT).unwrap();
    let d = model_dsl::derive(&model).unwrap();
    assert_eq!(d.coordinated_steering, ["beta_side"]);
    let mode = slipping_mode(&model, &d).unwrap().unwrap();
    let mut values = model.values(&BTreeMap::new()).unwrap();
    // The front wheel's axle along (-L, w), through the side wheel.
    values.insert("beta_front".into(), 0.1f64.atan2(-0.3));
    let err = mode
        .coordinate(&mut values.clone(), &|_| false)
        .unwrap_err();
    assert!(
        err.contains("coordinated wheel `side`") && err.contains("beta_front = 2.81"),
        "{err}"
    );
    // Elsewhere the side wheel follows.
    values.insert("beta_front".into(), 2.0);
    mode.coordinate(&mut values, &|_| false).unwrap();
    let residual = mode.coordinated[0].condition.eval_map(&values).unwrap();
    assert!(residual.abs() < 1e-15, "{residual}");
}
