//! Piecewise-constant setpoints (`Drive::ClosedLoopSchedule`) and streamed
//! samples (`simulate_each`, `Stepper::sample_into`).

mod sim_support;

use model_dsl::sim::{
    simulate, simulate_each, Drive, Integrator, Sample, Scenario, SimConfig, Stepper,
};
use sim_support::*;

fn rk4(duration: f64) -> SimConfig {
    SimConfig {
        duration,
        dt: 1e-3,
        integrator: Integrator::Rk4 { step: 1e-3 },
        locate_events: true,
    }
}

/// The paper's closed loop with its setpoint replaced by `setpoints`.
fn scheduled(setpoints: Vec<(f64, Vec<f64>)>) -> Scenario {
    let mut scenario = paper_closed_loop(true);
    let Drive::ClosedLoop { controller, .. } = scenario.drive else {
        unreachable!("paper_closed_loop is closed loop")
    };
    scenario.drive = Drive::ClosedLoopSchedule {
        setpoints,
        controller,
    };
    scenario
}

/// One knot is a constant setpoint: the run is `Drive::ClosedLoop`'s to the
/// bit, whatever the knot's time.
#[test]
fn a_single_knot_is_the_constant_setpoint() {
    let robot = paper_robot();
    let constant = simulate(&robot, &paper_closed_loop(true), &rk4(1.0)).expect("runs");
    let one = simulate(&robot, &scheduled(vec![(0.0, vec![0.5, 0.5])]), &rk4(1.0)).expect("runs");
    assert_eq!(one, constant);
}

/// Before its first jump a schedule is the constant run of its first value
/// to the bit; after each jump the loop settles at the new value (the PI
/// loop has no steady-state error), and the jump is a switch at its time.
#[test]
fn the_loop_follows_each_setpoint_of_a_schedule() {
    let robot = paper_robot();
    let first = vec![0.3, 0.0];
    let second = vec![-0.2, 0.8];
    let jump = 2.0;
    let run = simulate(
        &robot,
        &scheduled(vec![(0.0, first.clone()), (jump, second.clone())]),
        &rk4(4.0),
    )
    .expect("runs");
    let mut constant = paper_closed_loop(true);
    if let Drive::ClosedLoop { setpoint, .. } = &mut constant.drive {
        setpoint.clone_from(&first);
    }
    let before = simulate(&robot, &constant, &rk4(jump)).expect("runs");
    assert_eq!(&run.samples[..before.samples.len()], &before.samples[..]);
    let at = |t: f64| {
        run.samples
            .iter()
            .find(|s| (s.t - t).abs() < 1e-9)
            .expect("a sample at t")
    };
    for (t, w) in [(jump - 1e-3, &first), (4.0, &second)] {
        let eta = &at(t).eta;
        for (e, w) in eta.iter().zip(w) {
            assert!(
                (e - w).abs() < 1e-3,
                "at t = {t}: eta {eta:?} against {w:?}"
            );
        }
    }
    assert!(
        run.events.iter().any(|e| e.t == jump),
        "the jump switches the mode at t = {jump}: {:?}",
        run.events
    );
}

/// A `Stepper` step across a jump ends an RK4 step at it, as `simulate`
/// does, so one long step gives `simulate`'s state.
#[test]
fn a_stepper_step_ends_at_a_jump() {
    let robot = paper_robot();
    let scenario = scheduled(vec![(0.0, vec![0.4, 0.2]), (0.0105, vec![0.1, -0.3])]);
    let config = rk4(0.02);
    let whole = simulate(&robot, &scenario, &config).expect("runs");
    let mut stepper = Stepper::new(&robot, &scenario, &config).expect("starts");
    for _ in 0..20 {
        stepper.step(1e-3).expect("steps");
    }
    let got = stepper.sample();
    let expected = whole.samples.last().expect("samples");
    for (a, b) in got.eta.iter().zip(&expected.eta) {
        assert!((a - b).abs() <= 1e-12, "{a} against {b}");
    }
}

/// `simulate_each` hands out `simulate`'s samples in order and returns its
/// events; `sample_into` fills a reused sample as `sample` makes one.
#[test]
fn streamed_samples_are_simulates() {
    let robot = paper_robot();
    let scenario = paper_closed_loop(true);
    let config = rk4(0.5);
    let whole = simulate(&robot, &scenario, &config).expect("runs");
    let mut streamed = Vec::new();
    let events = simulate_each(&robot, &scenario, &config, &mut |s: &Sample| {
        streamed.push(s.clone())
    })
    .expect("runs");
    assert_eq!(streamed, whole.samples);
    assert_eq!(events, whole.events);
    let mut stepper = Stepper::new(&robot, &scenario, &config).expect("starts");
    stepper.step(0.25).expect("steps");
    let mut reused = whole.samples[10].clone();
    stepper.sample_into(&mut reused);
    assert_eq!(reused, stepper.sample());
}

/// Knots out of order, or of the wrong length, are errors naming them.
#[test]
fn bad_schedules_are_errors() {
    let robot = paper_robot();
    let cases = [
        (vec![], "no knot"),
        (
            vec![(1.0, vec![0.1, 0.0]), (0.5, vec![0.2, 0.0])],
            "knot 1 at t = 0.5 follows t = 1",
        ),
        (
            vec![(0.0, vec![0.1, 0.0]), (1.0, vec![0.2])],
            "the setpoint has 1 values",
        ),
    ];
    for (knots, message) in cases {
        let err = simulate(&robot, &scheduled(knots), &rk4(1.0)).expect_err("bad schedule");
        assert!(err.message.contains(message), "{}", err.message);
    }
}
