//! One step of the paper's closed-loop model with friction, three ways: the
//! generated `step`, the hand-written reference
//! (`verify::reference::paper_step`), and the evaluator (`model_dsl::sim`
//! through its public API); one of the car's, in a turn, generated and
//! evaluated; the F1TENTH car's against the shipped car's, open loop; and
//! the generated inverse kinematics of the mecanum robot.
//! Run with `cargo bench -p generated --bench step`.
//!
//! Every step starts from the same state on the unit circle, 2 s into the
//! closed-loop experiment (setpoint `v = 0.5 m/s`, `omega = 0.5 rad/s`,
//! `dt = 1 ms`). The evaluator steps through `model_dsl::sim::Stepper`, the
//! single-step form of `simulate`, cloned from the same start each time.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use generated::{car, mecanum4, paper_diff_drive as robot};
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    Drive, InitialState, InitialVelocity, Integrator, Scenario, SimConfig, Stepper,
};
use std::collections::BTreeMap;
use verify::reference::{car as car_reference, paper_step};

const DT: f64 = 1e-3;
const SETPOINT: [f64; 2] = [0.5, 0.5];

/// The generated state 2 s into the closed-loop experiment.
fn cruising() -> robot::State {
    let p = robot::Params::default();
    let input = robot::Input::Setpoint(SETPOINT);
    let mut s = robot::initial_state(&p, [0.0; 3], [0.0; 2], &input);
    for _ in 0..2000 {
        robot::step(&p, &mut s, &input, DT).expect("the closed-loop step succeeds");
    }
    s
}

fn paper_closed_loop(c: &mut Criterion) {
    let start = cruising();
    let mut group = c.benchmark_group("step/paper_closed_loop");

    let p = robot::Params::default();
    let input = robot::Input::Setpoint(SETPOINT);
    group.bench_function("generated", |b| {
        b.iter(|| {
            let mut s = black_box(start);
            robot::step(black_box(&p), &mut s, black_box(&input), black_box(DT))
                .expect("the closed-loop step succeeds");
            s
        })
    });

    let hp = paper_step::Params::default();
    let hs = paper_step::State {
        x: start.pose[0],
        y: start.pose[1],
        phi: start.pose[2],
        v: start.eta[0],
        omega: start.eta[1],
        theta_right: start.wheel_angle[0],
        theta_left: start.wheel_angle[1],
        stuck_right: start.stuck[0],
        stuck_left: start.stuck[1],
        integral_v: start.integral[0],
        integral_omega: start.integral[1],
    };
    let hinput = paper_step::Input::Setpoint {
        v: SETPOINT[0],
        omega: SETPOINT[1],
    };
    group.bench_function("hand_written", |b| {
        b.iter(|| {
            let mut s = black_box(hs.clone());
            paper_step::step(black_box(&hp), &mut s, black_box(&hinput), black_box(DT));
            s
        })
    });

    let model = model_dsl::parse_str(include_str!("../../models/paper_diff_drive.chassis"))
        .expect("the paper's model parses");
    let rt = Runtime::new(&model, &BTreeMap::new()).expect("the paper's model has dynamics");
    let scenario = Scenario {
        drive: Drive::ClosedLoop {
            setpoint: SETPOINT.to_vec(),
            controller: rt
                .controller
                .clone()
                .expect("the paper's model has a controller"),
        },
        friction: rt.friction.clone(),
        initial: InitialState {
            pose: start.pose,
            velocity: InitialVelocity::Eta(start.eta.to_vec()),
        },
        angles: Default::default(),
    };
    let config = SimConfig {
        duration: DT,
        dt: DT,
        integrator: Integrator::Rk4 { step: DT },
        locate_events: true,
    };
    let stepper = Stepper::new(&rt.plant, &scenario, &config).expect("the closed-loop run starts");
    group.bench_function("evaluator", |b| {
        b.iter_batched_ref(
            || stepper.clone(),
            |s| {
                s.step(black_box(DT))
                    .expect("the closed-loop step succeeds")
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

/// The car's setpoint: `eta_1` for 0.5 m/s straight ahead
/// (`v = -2 sqrt(3) w eta_1`, `w = 0.1`), held through a left turn at the
/// bicycle angle 0.2 rad, its front right wheel at `beta_front_right`.
fn car_turning() -> (car::Params, car::Input) {
    let beta = car_reference::front_wheel_angles(&car_reference::Params::default(), 0.2)[0];
    let steering = car::Steering {
        start: [beta],
        end: [beta],
    };
    let setpoint = [-0.5 / (2.0 * 3f64.sqrt() * 0.1)];
    (
        car::Params::default(),
        car::Input::Setpoint { setpoint, steering },
    )
}

fn car_closed_loop(c: &mut Criterion) {
    let (p, input) = car_turning();
    let mut start = car::initial_state(&p, [0.0; 3], [0.0; car::K], &input);
    for _ in 0..2000 {
        car::step(&p, &mut start, &input, DT).expect("the car's closed-loop step succeeds");
    }
    let mut group = c.benchmark_group("step/car_closed_loop");
    group.bench_function("generated", |b| {
        b.iter(|| {
            let mut s = black_box(start);
            car::step(black_box(&p), &mut s, black_box(&input), black_box(DT))
                .expect("the car's closed-loop step succeeds");
            s
        })
    });

    let model = model_dsl::parse_str(include_str!("../../models/car.chassis"))
        .expect("the car's model parses");
    let rt = Runtime::new(&model, &BTreeMap::new()).expect("the car has dynamics");
    let car::Input::Setpoint { setpoint, .. } = input else {
        unreachable!("the car runs closed loop")
    };
    let scenario = Scenario {
        drive: Drive::ClosedLoop {
            setpoint: setpoint.to_vec(),
            controller: rt.controller.clone().expect("the car has a controller"),
        },
        friction: rt.friction.clone(),
        initial: InitialState {
            pose: start.pose,
            velocity: InitialVelocity::Eta(start.eta.to_vec()),
        },
        angles: model_dsl::sim::Angles {
            initial: start.angles.to_vec(),
            steering: vec![Vec::new(); car::NB],
        },
    };
    let config = SimConfig {
        duration: DT,
        dt: DT,
        integrator: Integrator::Rk4 { step: DT },
        locate_events: true,
    };
    let stepper = Stepper::new(&rt.plant, &scenario, &config).expect("the car's run starts");
    group.bench_function("evaluator", |b| {
        b.iter_batched_ref(
            || stepper.clone(),
            |s| {
                s.step(black_box(DT))
                    .expect("the car's closed-loop step succeeds")
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

/// `f1tenth::step` and `car::step` in one group: each car pushed open loop
/// (0.5 N on each rear wheel), its front right wheel held 0.2 rad left of
/// straight ahead, one step from its state 0.5 s after rest. The F1TENTH
/// car is placed by `x, y` with a centre of mass; the shipped car by
/// Campion's `(alpha, l)` (issue 24: positions must not cost speed).
fn steered_open_loop(c: &mut Criterion) {
    use generated::f1tenth;
    const DELTA: f64 = 0.2;
    let forces = [0.5; 2];
    let mut group = c.benchmark_group("step/steered_open_loop");

    let p = f1tenth::Params::default();
    let straight = std::f64::consts::FRAC_PI_2 + p.w.atan2(p.L);
    let input = f1tenth::Input::Forces {
        start: forces,
        end: forces,
        steering: f1tenth::Steering {
            start: [straight + DELTA],
            end: [straight + DELTA],
        },
    };
    let mut start = f1tenth::initial_state(&p, [0.0; 3], [0.0; f1tenth::K], &input);
    for _ in 0..500 {
        f1tenth::step(&p, &mut start, &input, DT).expect("the F1TENTH car's step succeeds");
    }
    group.bench_function("f1tenth", |b| {
        b.iter(|| {
            let mut s = black_box(start);
            f1tenth::step(black_box(&p), &mut s, black_box(&input), black_box(DT))
                .expect("the F1TENTH car's step succeeds");
            s
        })
    });

    let p = car::Params::default();
    let straight = 2.0 * std::f64::consts::FRAC_PI_3;
    let input = car::Input::Forces {
        start: forces,
        end: forces,
        steering: car::Steering {
            start: [straight + DELTA],
            end: [straight + DELTA],
        },
    };
    let mut start = car::initial_state(&p, [0.0; 3], [0.0; car::K], &input);
    for _ in 0..500 {
        car::step(&p, &mut start, &input, DT).expect("the car's step succeeds");
    }
    group.bench_function("car", |b| {
        b.iter(|| {
            let mut s = black_box(start);
            car::step(black_box(&p), &mut s, black_box(&input), black_box(DT))
                .expect("the car's step succeeds");
            s
        })
    });
    group.finish();
}

fn mecanum_kinematics(c: &mut Criterion) {
    let p = mecanum4::Params::default();
    let q = [0.1; mecanum4::NQ];
    let xi_dot = [0.3, -0.2, 0.5];
    c.bench_function("kinematics/mecanum4/generated", |b| {
        b.iter(|| mecanum4::inverse_kinematics(black_box(&p), black_box(&q), black_box(&xi_dot)))
    });
}

criterion_group!(
    benches,
    paper_closed_loop,
    car_closed_loop,
    steered_open_loop,
    mecanum_kinematics
);
criterion_main!(benches);
