//! Held wheels breaking away one at a time on the omni robot, with a wheel
//! still stuck beside them: the checked-in generated step follows the
//! evaluator through every breakaway, stuck flags step by step and the
//! motion to `1e-9`, on a model other than the paper's; and along the force
//! limit where its PI loop slides.

use generated::omni3 as robot;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{Drive, InitialState, Integrator, Sample, Scenario, SimConfig, Stepper};
use std::collections::BTreeMap;

/// Steps the evaluator (RK4, `dt = 1 ms`) and the generated step side by
/// side from rest for `steps` steps, the evaluator under `drive` and the
/// generated step under `input`; checks that the stuck flags agree at every
/// step and hands both states to `each`. Returns the largest pose or
/// velocity difference.
fn lockstep(
    drive: impl FnOnce(&Runtime) -> Drive,
    input: robot::Input,
    steps: usize,
    mut each: impl FnMut(&Sample, &robot::State),
) -> f64 {
    let model = model_dsl::parse_str(include_str!("../../models/omni3.chassis")).unwrap();
    let rt = Runtime::new(&model, &BTreeMap::new()).unwrap();
    let scenario = Scenario {
        drive: drive(&rt),
        friction: rt.friction.clone(),
        initial: InitialState::default(),
        angles: Default::default(),
    };
    let dt = 1e-3;
    let config = SimConfig {
        duration: steps as f64 * dt,
        dt,
        integrator: Integrator::Rk4 { step: dt },
        locate_events: true,
    };
    let mut evaluator = Stepper::new(&rt.plant, &scenario, &config).unwrap();
    let p = robot::Params::default();
    let mut s = robot::initial_state(&p, [0.0; 3], [0.0; 3], &input);
    let mut worst: f64 = 0.0;
    for _ in 0..steps {
        evaluator
            .step(dt)
            .expect("the evaluator settles every switch");
        robot::step(&p, &mut s, &input, dt).expect("the generated step succeeds");
        let e = evaluator.sample();
        assert_eq!(e.stuck, s.stuck, "at t = {} s", e.t);
        each(&e, &s);
        for (a, b) in e.pose.iter().chain(&e.eta).zip(s.pose.iter().chain(&s.eta)) {
            worst = worst.max((a - b).abs());
        }
    }
    worst
}

#[test]
fn generated_omni_step_follows_the_evaluator_through_breakaways() {
    let forces = [0.709, 0.0, -0.062];
    let drive = |_: &Runtime| Drive::OpenLoop(forces.iter().map(|&f| vec![(0.0, f)]).collect());
    let input = robot::Input::Forces {
        start: forces,
        end: forces,
    };
    // Wheel one slides from the start; two and three break away in turn.
    let p = robot::Params::default();
    let mut stuck_before = robot::initial_state(&p, [0.0; 3], [0.0; 3], &input).stuck;
    assert_eq!(stuck_before, [false, true, true]);
    let mut breakaways = 0;
    let worst = lockstep(drive, input, 2000, |_, s| {
        breakaways += (0..3).filter(|&i| stuck_before[i] && !s.stuck[i]).count();
        stuck_before = s.stuck;
    });
    assert_eq!(breakaways, 2, "wheels two and three break away");
    assert_eq!(stuck_before, [false; 3]);
    assert!(worst < 1e-9, "generated and evaluator differ by {worst:e}");
}

/// A large rim-speed setpoint of the omni robot's wheel loop: wheels slide
/// along the force limit (the PI loop's Filippov mode), and the generated
/// step slides exactly when the evaluator does.
#[test]
fn generated_omni_step_follows_the_evaluator_along_the_force_limit() {
    let setpoint = [1.5, 0.0, -1.5];
    let drive = |rt: &Runtime| Drive::ClosedLoop {
        setpoint: setpoint.to_vec(),
        controller: rt.controller.clone().unwrap(),
    };
    let mut sliding_steps = 0;
    let worst = lockstep(drive, robot::Input::Setpoint(setpoint), 3000, |e, s| {
        for i in 0..3 {
            if s.pi.slide[i] {
                sliding_steps += 1;
                assert_eq!(e.force[i].abs(), 5.0, "at t = {} s", e.t);
            }
        }
    });
    assert!(
        sliding_steps > 10,
        "the generated step slid for {sliding_steps} steps"
    );
    assert!(worst < 1e-9, "generated and evaluator differ by {worst:e}");
}
