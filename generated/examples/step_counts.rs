//! The steps of `benches/step.rs` in a plain loop, for instruction counts
//! (`valgrind --tool=callgrind`), which do not depend on the host's load:
//!
//! ```text
//! cargo build --release -p generated --example step_counts
//! valgrind --tool=callgrind --callgrind-out-file=out \
//!     target/release/examples/step_counts paper evaluator 2000
//! callgrind_annotate --inclusive=yes out | grep one_step
//! ```
//!
//! `ROBOT` is `paper` (the closed loop 2 s in, as the benchmark's) or `car`
//! (its left turn), `STEP` is `generated` or `evaluator`; each of `STEPS`
//! steps starts from the same state, as the benchmark's do, through
//! `one_step`, which callgrind counts per call. The evaluator's step is
//! `Stepper::step` on a clone of one stepper (the clone outside `one_step`).

use generated::{car, paper_diff_drive as robot};
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    Angles, Drive, InitialState, InitialVelocity, Integrator, Scenario, SimConfig, Stepper,
};
use std::collections::BTreeMap;
use std::hint::black_box;
use verify::reference::car as car_reference;

const DT: f64 = 1e-3;

#[inline(never)]
fn one_step<S>(state: &mut S, step: &impl Fn(&mut S)) {
    step(state)
}

fn evaluator(
    source: &str,
    pose: [f64; 3],
    eta: &[f64],
    angles: &[f64],
    setpoint: &[f64],
    steps: usize,
) {
    let model = model_dsl::parse_str(source).expect("the model parses");
    let rt = Runtime::new(&model, &BTreeMap::new()).expect("the model has dynamics");
    let scenario = Scenario {
        drive: Drive::ClosedLoop {
            setpoint: setpoint.to_vec(),
            controller: rt.controller.clone().expect("the model has a controller"),
        },
        friction: rt.friction.clone(),
        initial: InitialState {
            pose,
            velocity: InitialVelocity::Eta(eta.to_vec()),
        },
        angles: Angles {
            initial: angles.to_vec(),
            steering: vec![Vec::new(); angles.len()],
        },
    };
    let config = SimConfig {
        duration: DT,
        dt: DT,
        integrator: Integrator::Rk4 { step: DT },
        locate_events: true,
    };
    let stepper = Stepper::new(&rt.plant, &scenario, &config).expect("the run starts");
    for _ in 0..steps {
        let mut s = stepper.clone();
        one_step(&mut s, &|s: &mut Stepper| {
            s.step(black_box(DT)).expect("the step succeeds")
        });
        black_box(s.time());
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [robot_name, which, steps] = args.as_slice() else {
        panic!("usage: step_counts paper|car generated|evaluator STEPS");
    };
    let steps: usize = steps.parse().expect("STEPS is a count");
    match (robot_name.as_str(), which.as_str()) {
        ("paper", which) => {
            let p = robot::Params::default();
            let input = robot::Input::Setpoint([0.5, 0.5]);
            let mut start = robot::initial_state(&p, [0.0; 3], [0.0; 2], &input);
            for _ in 0..2000 {
                robot::step(&p, &mut start, &input, DT).expect("the step succeeds");
            }
            if which == "generated" {
                for _ in 0..steps {
                    let mut s = black_box(start);
                    one_step(&mut s, &|s: &mut robot::State| {
                        robot::step(black_box(&p), s, black_box(&input), black_box(DT))
                            .expect("the step succeeds")
                    });
                    black_box(s);
                }
            } else {
                let source = include_str!("../../models/paper_diff_drive.chassis");
                evaluator(source, start.pose, &start.eta, &[], &[0.5, 0.5], steps);
            }
        }
        ("car", which) => {
            let beta = car_reference::front_wheel_angles(&car_reference::Params::default(), 0.2)[0];
            let steering = car::Steering {
                start: [beta],
                end: [beta],
            };
            let setpoint = [-0.5 / (2.0 * 3f64.sqrt() * 0.1)];
            let p = car::Params::default();
            let input = car::Input::Setpoint { setpoint, steering };
            let mut start = car::initial_state(&p, [0.0; 3], [0.0; car::K], &input);
            for _ in 0..2000 {
                car::step(&p, &mut start, &input, DT).expect("the step succeeds");
            }
            if which == "generated" {
                for _ in 0..steps {
                    let mut s = black_box(start);
                    one_step(&mut s, &|s: &mut car::State| {
                        car::step(black_box(&p), s, black_box(&input), black_box(DT))
                            .expect("the step succeeds")
                    });
                    black_box(s);
                }
            } else {
                let source = include_str!("../../models/car.chassis");
                evaluator(
                    source,
                    start.pose,
                    &start.eta,
                    &start.angles,
                    &setpoint,
                    steps,
                );
            }
        }
        _ => panic!("usage: step_counts paper|car generated|evaluator STEPS"),
    }
}
