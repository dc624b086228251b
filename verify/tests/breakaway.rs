//! Held wheels breaking away one at a time on the omni robot, with a wheel
//! still stuck beside them: the checked-in generated step follows the
//! evaluator through every breakaway, stuck flags step by step and the
//! motion to `1e-9`, on a model other than the paper's.

use generated::omni3 as robot;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{Drive, InitialState, Integrator, Scenario, SimConfig, Stepper};
use std::collections::BTreeMap;

#[test]
fn generated_omni_step_follows_the_evaluator_through_breakaways() {
    let forces = [0.709, 0.0, -0.062];
    let model = model_dsl::parse_str(include_str!("../../models/omni3.chassis")).unwrap();
    let rt = Runtime::new(&model, &BTreeMap::new()).unwrap();
    let scenario = Scenario {
        drive: Drive::OpenLoop(forces.iter().map(|&f| vec![(0.0, f)]).collect()),
        friction: rt.friction.clone(),
        initial: InitialState::default(),
    };
    let dt = 1e-3;
    let config = SimConfig {
        duration: 2.0,
        dt,
        integrator: Integrator::Rk4 { step: dt },
        locate_events: true,
    };
    let mut evaluator = Stepper::new(&rt.plant, &scenario, &config).unwrap();
    let p = robot::Params::default();
    let input = robot::Input::Forces {
        start: forces,
        end: forces,
    };
    let mut s = robot::initial_state(&p, [0.0; 3], [0.0; 3], &input);
    let mut worst: f64 = 0.0;
    let mut breakaways = 0;
    for _ in 0..2000 {
        let stuck_before = s.stuck;
        evaluator
            .step(dt)
            .expect("the evaluator settles every switch");
        robot::step(&p, &mut s, &input, dt);
        let e = evaluator.sample();
        assert_eq!(e.stuck, s.stuck, "at t = {} s", e.t);
        breakaways += (0..3).filter(|&i| stuck_before[i] && !s.stuck[i]).count();
        for (a, b) in e.pose.iter().chain(&e.eta).zip(s.pose.iter().chain(&s.eta)) {
            worst = worst.max((a - b).abs());
        }
    }
    assert_eq!(breakaways, 2, "wheels two and three break away");
    assert_eq!(s.stuck, [false; 3]);
    assert!(worst < 1e-9, "generated and evaluator differ by {worst:e}");
}
