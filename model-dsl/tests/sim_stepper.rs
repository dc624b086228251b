//! `Stepper`, the single-step form of `simulate`: stepping it yourself gives
//! `simulate`'s trajectory, events included, and a bad step is an error.

mod sim_support;

use model_dsl::sim::{simulate, Integrator, SimConfig, Stepper};
use sim_support::*;

fn rk4(duration: f64, dt: f64) -> SimConfig {
    SimConfig {
        duration,
        dt,
        integrator: Integrator::Rk4 { step: dt },
        locate_events: true,
    }
}

#[test]
fn stepping_reproduces_simulate_sample_by_sample() {
    let robot = paper_robot();
    // From rest both wheels are stuck and saturated: the first steps switch
    // modes.
    let scenario = paper_closed_loop(true);
    let dt = 1e-3;
    let config = rk4(0.5, dt);
    let whole = simulate(&robot, &scenario, &config).expect("simulation runs");
    let mut stepper = Stepper::new(&robot, &scenario, &config).expect("stepper starts");
    assert_eq!(stepper.sample().t, 0.0);
    for expected in &whole.samples[1..] {
        stepper
            .step(expected.t - stepper.time())
            .expect("step succeeds");
        let got = stepper.sample();
        assert!(
            (got.t - expected.t).abs() < 1e-15,
            "t {} against {}",
            got.t,
            expected.t
        );
        let pairs = got
            .pose
            .iter()
            .zip(&expected.pose)
            .chain(got.eta.iter().zip(&expected.eta));
        for (a, b) in pairs {
            assert!((a - b).abs() <= 1e-12, "at t = {}: {a} against {b}", got.t);
        }
        assert_eq!(got.stuck, expected.stuck, "at t = {}", got.t);
    }
    assert!(!whole.events.is_empty(), "the closed loop switches modes");
    assert_eq!(stepper.events().len(), whole.events.len());
    for (a, b) in stepper.events().iter().zip(&whole.events) {
        assert!(
            (a.t - b.t).abs() <= 1e-12,
            "event at {} against {}",
            a.t,
            b.t
        );
    }
}

#[test]
fn a_step_that_does_not_advance_the_time_is_an_error() {
    let robot = paper_robot();
    let mut stepper =
        Stepper::new(&robot, &paper_closed_loop(true), &rk4(1.0, 1e-3)).expect("starts");
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let err = stepper.step(dt).expect_err("a bad step is refused");
        assert!(err.message.contains("must be > 0"), "{}", err.message);
    }
    assert_eq!(stepper.time(), 0.0, "a refused step leaves the time");
}
