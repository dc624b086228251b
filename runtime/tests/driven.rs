//! `Driven`, a run whose input is chosen per control step: held constant,
//! it is the run `chassis simulate` makes with that input, step for step;
//! changed, it follows the new input from the step it is given at.

use chassis_runtime::driven::{Control, Driven};
use chassis_runtime::model_dsl::sim::Integrator;
use chassis_runtime::{Input, Run};
use std::collections::BTreeMap;

const PAPER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../models/paper_diff_drive.chassis"
);

fn paper() -> chassis_runtime::Runtime {
    let model = chassis_runtime::load(PAPER.as_ref()).unwrap();
    chassis_runtime::prepare(&model, PAPER, &BTreeMap::new()).unwrap()
}

/// Poses and mobility velocities of `run` at every 10 ms sample.
fn streamed(run: &Run, runtime: &chassis_runtime::Runtime) -> Vec<([f64; 3], Vec<f64>)> {
    let mut out = Vec::new();
    run.stream(runtime, &mut |s, _| out.push((s.pose, s.eta.clone())))
        .unwrap();
    out
}

fn simulated(input: Input) -> Run {
    Run {
        duration: 2.0,
        dt: 0.01,
        integrator: Integrator::Rk4 { step: 1e-3 },
        input,
        initial: BTreeMap::new(),
        friction: true,
        steer: Vec::new(),
        delta: Vec::new(),
    }
}

/// Every step of `driven` held at `input` against `expected`, within 1e-12
/// (the steps end at `t + dt` summed, the simulation's at `i dt`).
fn assert_follows(mut driven: Driven, input: &[f64], expected: &[([f64; 3], Vec<f64>)]) {
    for (i, (pose, eta)) in expected.iter().enumerate().skip(1) {
        let s = driven.step(input, 0.01).unwrap();
        for (a, b) in s.pose.iter().zip(pose).chain(s.eta.iter().zip(eta)) {
            assert!((a - b).abs() < 1e-12, "step {i}: {a} against {b}");
        }
    }
}

#[test]
fn a_held_setpoint_is_the_closed_loop_run() {
    let runtime = paper();
    let setpoint = BTreeMap::from([("v".to_string(), 0.5), ("omega".to_string(), 0.5)]);
    let expected = streamed(&simulated(Input::Setpoint(setpoint)), &runtime);
    let driven = Driven::new(&runtime, Control::Setpoint, 1e-3, &BTreeMap::new(), true).unwrap();
    assert_eq!(Control::Setpoint.inputs(&runtime).unwrap(), ["v", "omega"]);
    assert_follows(driven, &[0.5, 0.5], &expected);
}

#[test]
fn held_forces_are_the_open_loop_run() {
    let runtime = paper();
    let forces = vec![
        ("right".to_string(), vec![(0.0, 0.5)]),
        ("left".to_string(), vec![(0.0, 0.45)]),
    ];
    let expected = streamed(&simulated(Input::Forces(forces)), &runtime);
    let driven = Driven::new(&runtime, Control::Forces, 1e-3, &BTreeMap::new(), true).unwrap();
    assert_follows(driven, &[0.5, 0.45], &expected);
}

#[test]
fn a_new_setpoint_is_followed_from_its_step() {
    let runtime = paper();
    let mut driven =
        Driven::new(&runtime, Control::Setpoint, 1e-3, &BTreeMap::new(), true).unwrap();
    for _ in 0..300 {
        driven.step(&[0.5, 0.0], 0.01).unwrap();
    }
    assert!((driven.sample().eta[0] - 0.5).abs() < 1e-3);
    // The PI loop brings the robot from 0.5 m/s to rest: it stops and sticks.
    for _ in 0..300 {
        driven.step(&[0.0, 0.0], 0.01).unwrap();
    }
    let s = driven.sample();
    assert!(s.eta[0].abs() < 1e-3, "{:?}", s.eta);
    assert!((s.t - 6.0).abs() < 1e-9);
    let wrong = driven.step(&[0.5], 0.01).unwrap_err();
    assert_eq!(wrong.to_string(), "the run takes 2 input values, not 1");
}
