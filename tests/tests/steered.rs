//! The derived dynamics of the steered robots (`models/car.chassis`,
//! `models/tricycle.chassis`) against closed-form physics: circles at a
//! constant steering angle, kinetic energy kept through steering, stiction
//! holding a steering car, the PI loop's steady state against friction, and
//! RK4's order through steering knots and stick/slip events.
//!
//! Angles: the car's bicycle angle `delta` (`verify::reference::car`) is
//! converted to the file's `beta_front_right` by the reference's Ackermann
//! geometry; the tricycle's front wheel points straight ahead at
//! `beta_front = pi/2`, so its steering angle is `beta_front - pi/2`.

use approx::assert_relative_eq;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Angles, Drive, InitialState, InitialVelocity, Integrator, Sample, Scenario,
    SimConfig, Trajectory,
};
use std::f64::consts::FRAC_PI_2;
use std::path::Path;
use verify::reference::car;

fn runtime(stem: &str) -> Runtime {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../models/{stem}.chassis"));
    let model = model_dsl::parse_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    Runtime::new(&model, &Default::default()).unwrap()
}

/// The car's `beta_front_right` for the bicycle angle `delta` (Ackermann).
fn car_beta(delta: f64) -> f64 {
    car::front_wheel_angles(&car::Params::default(), delta)[0]
}

/// The bicycle angle of a car sample.
fn car_delta(s: &Sample) -> f64 {
    car::steering_angle(&car::Params::default(), s.angles[0])
}

fn dopri(duration: f64, dt: f64) -> SimConfig {
    SimConfig {
        duration,
        dt,
        integrator: Integrator::DormandPrince {
            rtol: 1e-11,
            atol: 1e-14,
        },
        locate_events: true,
    }
}

fn run(runtime: &Runtime, scenario: &Scenario, config: &SimConfig) -> Trajectory {
    simulate(&runtime.plant, scenario, config).expect("the simulation runs")
}

/// Body-frame velocity `[x_dot_L, y_dot_L, phi_dot]` of a sample.
fn body(runtime: &Runtime, s: &Sample) -> [f64; 3] {
    runtime.plant.body_velocity_at(&s.eta, &s.angles)
}

/// A car (or tricycle) scenario: no force, the independent angle at
/// `beta` (held, or through `steering` knots), the forward speed `v0`.
fn coasting(
    beta: f64,
    steering: Vec<(f64, f64)>,
    v0: f64,
    friction: bool,
    rt: &Runtime,
) -> Scenario {
    let mut angles = vec![0.0; rt.dynamics.angles.len()];
    angles[0] = beta;
    let mut profiles = vec![Vec::new(); angles.len()];
    profiles[0] = steering;
    Scenario {
        drive: Drive::OpenLoop(vec![Vec::new(); rt.wheels().len()]),
        friction: if friction { rt.friction.clone() } else { None },
        initial: InitialState {
            pose: [0.0; 3],
            velocity: if v0 == 0.0 {
                InitialVelocity::Rest
            } else {
                InitialVelocity::Speed(v0)
            },
        },
        angles: Angles {
            initial: angles,
            steering: profiles,
        },
    }
}

/// The centre of a circle through the pose with the centre of rotation
/// `radius` to the robot's left on its rear axle line:
/// `(x - R sin(phi), y + R cos(phi))`.
fn centre(s: &Sample, radius: f64) -> [f64; 2] {
    let [x, y, phi] = s.pose;
    [x - radius * phi.sin(), y + radius * phi.cos()]
}

/// With no force and no friction at a constant bicycle angle `delta`, the
/// car coasts at constant speed `v0` (its kinetic energy
/// `1/2 (m + J tan^2(delta)/L^2) v^2` is constant and `delta` is) on the
/// circle of radius `R = L / tan(delta)` about the centre of rotation on its
/// rear axle line, `phi = v0 t / R`.
#[test]
fn a_coasting_car_at_constant_steering_runs_on_a_circle() {
    let rt = runtime("car");
    let p = car::Params::default();
    let (delta, v0) = (0.3, 0.5);
    let radius = car::turning_radius(&p, delta);
    assert_relative_eq!(radius, p.wheelbase / delta.tan());
    let traj = run(
        &rt,
        &coasting(car_beta(delta), Vec::new(), v0, false, &rt),
        &dopri(4.0, 0.05),
    );
    for s in &traj.samples {
        assert_relative_eq!(body(&rt, s)[0], v0, max_relative = 1e-9);
        let [cx, cy] = centre(s, radius);
        assert!(
            cx.abs() < 1e-8 && (cy - radius).abs() < 1e-8,
            "centre ({cx}, {cy}) at t = {}",
            s.t
        );
        assert_relative_eq!(s.pose[2], v0 * s.t / radius, epsilon = 1e-8);
    }
    assert!(traj.events.is_empty());
}

/// Steering does no work (the wheels' lateral forces act across their
/// contacts' velocities), so with no force and no friction the kinetic
/// energy `1/2 (m + J tan^2(delta)/L^2) v^2` stays at its initial value
/// through a manoeuvre (conventions.md); the speed falls as the car turns in.
#[test]
fn a_coasting_car_keeps_its_kinetic_energy_through_a_steering_manoeuvre() {
    let rt = runtime("car");
    let p = car::Params::default();
    let profile = vec![
        (0.0, car_beta(0.0)),
        (1.0, car_beta(0.4)),
        (1.5, car_beta(0.4)),
        (2.5, car_beta(-0.3)),
    ];
    let traj = run(
        &rt,
        &coasting(car_beta(0.0), profile, 0.5, false, &rt),
        &dopri(3.0, 0.01),
    );
    let energy = |s: &Sample| car::kinetic_energy(&p, body(&rt, s)[0], car_delta(s));
    let e0 = energy(&traj.samples[0]);
    assert_relative_eq!(e0, 0.5 * p.m * 0.25, max_relative = 1e-12);
    for s in &traj.samples {
        assert_relative_eq!(energy(s), e0, max_relative = 1e-8);
    }
    let turned = traj.samples.iter().find(|s| s.t >= 1.2).unwrap();
    let slowed = (2.0 * e0 / car::effective_mass(&p, 0.4)).sqrt();
    assert_relative_eq!(body(&rt, turned)[0], slowed, max_relative = 1e-8);
    assert!(slowed < 0.49);
}

/// At rest with no force, each rear wheel's push is 0, below its breakaway
/// force `mu_s F_N`: static friction holds both (eq. 27), and the car stays
/// exactly where it is while its front wheels steer from straight ahead to
/// `delta = 0.4` and back.
#[test]
fn a_car_held_by_stiction_does_not_move_while_it_steers() {
    let rt = runtime("car");
    let profile = vec![
        (0.0, car_beta(0.0)),
        (0.5, car_beta(0.4)),
        (1.0, car_beta(-0.2)),
    ];
    let traj = run(
        &rt,
        &coasting(car_beta(0.0), profile, 0.0, true, &rt),
        &dopri(1.5, 0.01),
    );
    for s in &traj.samples {
        assert_eq!(s.pose, [0.0; 3], "t = {}", s.t);
        assert_eq!(s.eta, [0.0], "t = {}", s.t);
        assert_eq!(s.stuck, [true, true], "t = {}", s.t);
    }
    let last = traj.samples.last().unwrap();
    assert_relative_eq!(car_delta(last), -0.2, epsilon = 1e-12);
    assert!(traj.events.is_empty());
}

/// The forward-speed loop at a constant bicycle angle `delta`: in steady
/// state the PI integrator holds the generalised force the friction takes,
/// `Q = sum_i F_i lambda_i = sum_i F_fr,i(v lambda_i) lambda_i` with the
/// rear wheels' levers `lambda = 1 +- w tan(delta)/L` (the reference's
/// energy balance), and the body loop's least-squares allocation splits it
/// as `F_i = lambda_i Q / sum lambda^2`. Straight ahead (`lambda = 1, 1`)
/// that makes each driven wheel's force its own friction; in a turn the
/// outer wheel pushes more and the rigid axle carries the difference.
#[test]
fn the_cars_speed_loop_settles_with_the_forces_friction_takes() {
    let rt = runtime("car");
    let p = car::Params::default();
    let speed = 0.5;
    for delta in [0.0, 0.3] {
        let mut scenario = coasting(car_beta(delta), Vec::new(), 0.0, true, &rt);
        scenario.drive = Drive::Speed {
            speed,
            controller: rt.controller.clone().unwrap(),
        };
        let traj = run(&rt, &scenario, &dopri(6.0, 0.1));
        let s = traj.samples.last().unwrap();
        assert_relative_eq!(body(&rt, s)[0], speed, max_relative = 1e-8);
        let levers = car::levers(&p, delta);
        let friction = car::friction(&p, speed, delta);
        let q = car::generalised_force(&p, friction, delta);
        let norm: f64 = levers.iter().map(|l| l * l).sum();
        for (i, (lever, friction)) in levers.iter().zip(friction).enumerate() {
            assert_relative_eq!(s.friction[i].abs(), friction, max_relative = 1e-8);
            assert_relative_eq!(s.force[i].abs(), lever * q / norm, max_relative = 1e-6);
            assert!(!s.stuck[i]);
            if delta == 0.0 {
                assert_relative_eq!(s.force[i], s.friction[i], max_relative = 1e-6);
            }
        }
    }
}

/// The tricycle's rear axle and its front wheel's plane meet at the centre
/// of rotation `R = L / tan(delta)` to the left of the rear axle's midpoint,
/// whatever the speed: driven by its front wheel from rest up to 0.5 m/s by
/// its PI loop, with friction, it runs on that circle, and its front wheel,
/// `L / sin(delta)` from the centre, rolls at `v / cos(delta)`.
#[test]
fn a_tricycle_driven_by_its_front_wheel_turns_about_its_rear_axle() {
    let rt = runtime("tricycle");
    let wheelbase = rt.values["L"];
    let delta: f64 = 0.4;
    let radius = wheelbase / delta.tan();
    let mut scenario = coasting(FRAC_PI_2 + delta, Vec::new(), 0.0, true, &rt);
    scenario.drive = Drive::Speed {
        speed: 0.5,
        controller: rt.controller.clone().unwrap(),
    };
    let traj = run(&rt, &scenario, &dopri(5.0, 0.05));
    for s in &traj.samples {
        let [cx, cy] = centre(s, radius);
        assert!(
            cx.abs() < 1e-9 && (cy - radius).abs() < 1e-9,
            "centre ({cx}, {cy}) at t = {}",
            s.t
        );
        let v = body(&rt, s)[0];
        assert_relative_eq!(s.rim_speed[0].abs(), v.abs() / delta.cos(), epsilon = 1e-12);
    }
    let last = traj.samples.last().unwrap();
    assert_relative_eq!(body(&rt, last)[0], 0.5, max_relative = 1e-6);
    assert!(last.pose[2] > 1.0, "it has turned: phi = {}", last.pose[2]);
}

/// The largest pose, velocity or angle difference over all samples.
fn distance(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(s, r)| {
            let pose = s.pose.iter().zip(&r.pose).map(|(x, y)| (x - y).abs());
            let eta = s.eta.iter().zip(&r.eta).map(|(x, y)| (x - y).abs());
            let angles = s.angles.iter().zip(&r.angles).map(|(x, y)| (x - y).abs());
            pose.chain(eta).chain(angles).collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

/// The car pushed from rest by its rear wheels (a trapezoid to 0.3 N,
/// beyond breakaway, and back to 0, so it stops and sticks again), steered
/// in and out meanwhile at knots off the output grid.
fn car_manoeuvre(rt: &Runtime) -> Scenario {
    let push = vec![(0.0, 0.0), (0.2, 0.3), (1.3, 0.3), (1.5, 0.0)];
    let profile = vec![
        (0.0, car_beta(0.0)),
        (0.37, car_beta(0.0)),
        (0.81, car_beta(0.35)),
        (1.23, car_beta(-0.2)),
        (1.9, car_beta(0.0)),
    ];
    let mut scenario = coasting(car_beta(0.0), profile, 0.0, true, rt);
    scenario.drive = Drive::OpenLoop(vec![push.clone(), push]);
    scenario
}

/// RK4's error falls by `2^4 = 16` per halving of its step (12.8 to 20
/// accepted) through the steering knots, which are step boundaries, and the
/// located breakaway and stick events.
#[test]
fn rk4_keeps_fourth_order_through_steering_knots_and_stick_slip() {
    let rt = runtime("car");
    let scenario = car_manoeuvre(&rt);
    let config = |integrator| SimConfig {
        duration: 4.0,
        dt: 0.1,
        integrator,
        locate_events: true,
    };
    let exact = run(
        &rt,
        &scenario,
        &config(Integrator::DormandPrince {
            rtol: 1e-13,
            atol: 1e-16,
        }),
    );
    assert!(
        exact.events.len() >= 2,
        "it breaks away and sticks again: {:?}",
        exact.events
    );
    let last = exact.samples.last().unwrap();
    assert_eq!(last.stuck, [true, true]);
    assert!(last.pose[0] > 0.05, "it has moved forward: {:?}", last.pose);
    let errors: Vec<f64> = [0.02, 0.01, 0.005, 0.0025]
        .iter()
        .map(|&step| {
            distance(
                &run(&rt, &scenario, &config(Integrator::Rk4 { step })),
                &exact,
            )
        })
        .collect();
    let ratios: Vec<f64> = errors.windows(2).map(|w| w[0] / w[1]).collect();
    for r in &ratios {
        assert!(
            (12.8..=20.0).contains(r),
            "ratios {ratios:?} of errors {errors:?}"
        );
    }
}

/// Straight ahead both front wheels turn alike to first order (Ackermann:
/// `tan(delta_right) = L/(R + w)`, `tan(delta_left) = L/(R - w)`, both
/// `~ L/R` as `R -> oo`), so the coordinated wheel's rate equals the steered
/// one's there. The rate is `-(dg/dbeta_right)/(dg/dbeta_left)` of the
/// coordination condition `g`, finite wherever `dg/dbeta_left` is not 0;
/// a simplification that rationalised its `sqrt(3)` would put a 0/0 here.
#[test]
fn straight_ahead_the_coordinated_wheel_steers_as_fast_as_the_steered_one() {
    let rt = runtime("car");
    let angles = car::front_wheel_angles(&car::Params::default(), 0.0);
    let mut rates = [0.0; 2];
    rt.plant
        .angle_rates(&[0.0], &angles, &[1.0, 0.0], &mut rates);
    assert_relative_eq!(rates[0], 1.0);
    assert_relative_eq!(rates[1], 1.0, max_relative = 1e-12);
    let mut scenario = coasting(car_beta(0.0), Vec::new(), 0.0, true, &rt);
    scenario.drive = Drive::Speed {
        speed: 0.5,
        controller: rt.controller.clone().unwrap(),
    };
    let traj = run(&rt, &scenario, &dopri(2.0, 0.5));
    assert_relative_eq!(
        body(&rt, traj.samples.last().unwrap())[0],
        0.5,
        max_relative = 1e-6
    );
}

/// The car with one PI channel per rear wheel (`loop = wheels`), asked for
/// rim speeds its one mobility velocity cannot give both wheels (`[1, -1]`
/// m/s in a turn): the right wheel's loop ends up sliding along its force
/// limit. While it slides the car still obeys its longitudinal equation
/// at the steering angle it has, `(m + J tan^2(delta)/L^2) v_dot =
/// sum_i (F_i - Ffr_i) (1 +- w tan(delta)/L)`, with `v_dot` from central
/// differences of the samples (error `O(dt^2)`).
#[test]
fn a_steered_wheel_loop_sliding_along_its_force_limit_obeys_newtons_law_at_its_angle() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/car.chassis");
    let text = std::fs::read_to_string(path).unwrap();
    let start = text.find("controller {").unwrap();
    let end = start + text[start..].find('}').unwrap() + 1;
    let text = format!(
        "{}controller {{ loop = wheels, kp = 2, ki = 20, force_limit = 1.5 }}{}",
        &text[..start],
        &text[end..]
    );
    let rt = Runtime::new(&model_dsl::parse_str(&text).unwrap(), &Default::default()).unwrap();
    let p = car::Params::default();
    let delta = 0.3;
    let mut scenario = coasting(car_beta(delta), Vec::new(), 0.0, true, &rt);
    scenario.drive = Drive::ClosedLoop {
        setpoint: vec![1.0, -1.0],
        controller: rt.controller.clone().unwrap(),
    };
    let dt = 1e-4;
    let traj = run(&rt, &scenario, &dopri(1.5, dt));
    let slide = traj
        .events
        .iter()
        .find(|e| e.kind == model_dsl::sim::EventKind::Slide)
        .expect("a wheel slides along its limit");
    let inside: Vec<_> = traj
        .samples
        .windows(3)
        .filter(|w| {
            w[0].t > slide.t + dt && traj.events.iter().all(|e| e.t <= slide.t || e.t > w[2].t)
        })
        .collect();
    assert!(inside.len() > 100, "{} samples in the slide", inside.len());
    for w in inside {
        let v_dot = (body(&rt, &w[2])[0] - body(&rt, &w[0])[0]) / (2.0 * dt);
        let s = &w[1];
        let net = [s.force[0] - s.friction[0], s.force[1] - s.friction[1]];
        let q = car::generalised_force(&p, net, car_delta(s));
        assert_relative_eq!(
            car::effective_mass(&p, car_delta(s)) * v_dot,
            q,
            epsilon = 1e-6,
            max_relative = 1e-6
        );
    }
}
