//! The generated `step` of the paper's robot reproduces the evaluator's
//! trajectories (`model_dsl::sim::simulate`, RK4 with step `dt`, the plant of
//! `Runtime::new`) sample by sample to 1e-9, stick/slip events included, on
//! the paper's two experiments (section 3.1 open loop, 3.2 closed loop).

use generated::paper_diff_drive as robot;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Drive, EventKind, InitialState, Integrator, Scenario, SimConfig, Trajectory,
};
use std::collections::BTreeMap;
use verify::checks::{evaluator_trajectory, generated_agrees, PaperExperiment};

const PAPER: &str = include_str!("../../models/paper_diff_drive.chassis");
const DT: f64 = verify::checks::DT;

fn runtime() -> Runtime {
    let model = model_dsl::parse_str(PAPER).unwrap();
    Runtime::new(&model, &BTreeMap::new()).unwrap()
}

fn evaluator(runtime: &Runtime, drive: Drive, duration: f64) -> Trajectory {
    let scenario = Scenario {
        drive,
        friction: runtime.friction.clone(),
        initial: InitialState::default(),
        angles: Default::default(),
    };
    let config = SimConfig {
        duration,
        dt: DT,
        integrator: Integrator::Rk4 { step: DT },
        locate_events: true,
    };
    simulate(&runtime.plant, &scenario, &config).unwrap()
}

/// `verify`'s agreement check of the generated step along one of the
/// paper's experiments, after `events` are seen in the evaluator's run.
fn agrees_along(experiment: PaperExperiment, events: [EventKind; 2]) {
    let reference = evaluator_trajectory(&runtime(), experiment).unwrap();
    let kinds: Vec<EventKind> = reference.events.iter().map(|e| e.kind).collect();
    for kind in events {
        assert!(kinds.contains(&kind), "{kinds:?}");
    }
    let result = generated_agrees(
        "PaperDiffDrive",
        &robot::Params::default(),
        &reference,
        experiment,
    );
    assert!(result.passed, "{result:?}");
    assert!(result.max_deviation < 1e-9, "{result:?}");
}

#[test]
fn open_loop_with_friction_matches_the_evaluator() {
    // The wheels break away under the ramp and stick again after it.
    agrees_along(
        PaperExperiment::OpenLoop,
        [EventKind::Breakaway, EventKind::Stick],
    );
}

#[test]
fn closed_loop_with_friction_matches_the_evaluator() {
    // The loop starts saturated with its integrators held, and leaves both.
    agrees_along(
        PaperExperiment::ClosedLoop,
        [EventKind::Desaturate, EventKind::Release],
    );
}

#[test]
fn a_step_that_is_not_positive_and_finite_changes_nothing() {
    let p = robot::Params::default();
    let input = robot::Input::Setpoint([0.5, 0.5]);
    let s0 = robot::initial_state(&p, [1.0, 2.0, 0.5], [0.1, 0.2], &input);
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let mut s = s0;
        let err = robot::step(&p, &mut s, &input, dt).expect_err("a bad step is an error");
        assert!(err.to_string().contains("must be > 0"), "dt = {dt}: {err}");
        assert_eq!(s, s0, "dt = {dt}");
    }
}

#[test]
fn non_finite_inputs_do_not_panic() {
    let p = robot::Params::default();
    for input in [
        robot::Input::Setpoint([f64::NAN, 1e300]),
        robot::Input::Forces {
            start: [f64::INFINITY, 0.0],
            end: [f64::NAN, -1e308],
        },
    ] {
        let mut s = robot::initial_state(&p, [0.0; 3], [0.0; 2], &input);
        for _ in 0..10 {
            let before = s;
            match robot::step(&p, &mut s, &input, 1e-3) {
                Ok(()) => assert!(s.pose.iter().chain(&s.eta).all(|v| v.is_finite())),
                Err(e) => {
                    assert!(e.to_string().contains("finite"), "{e}");
                    // Debug text, as NaN != NaN: the failed step left the state.
                    assert_eq!(format!("{s:?}"), format!("{before:?}"));
                }
            }
        }
    }
}

/// Runs `module::step` between the samples of `reference` and returns the
/// largest deviation of pose, velocities and wheel angles, checking the stuck
/// flags at every sample: the same comparison for any generated robot.
macro_rules! deviation {
    ($robot:ident, $reference:expr, $input_at:expr) => {{
        use generated::$robot as r;
        let reference: &Trajectory = $reference;
        let input_at = $input_at;
        let p = r::Params::default();
        let samples = &reference.samples;
        let mut s = r::initial_state(&p, [0.0; 3], [0.0; r::K], &input_at(0.0, samples[1].t));
        let mut worst: f64 = 0.0;
        for pair in samples.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            r::step(&p, &mut s, &input_at(a.t, b.t), b.t - a.t)
                .expect("the generated step succeeds");
            assert_eq!(s.stuck.to_vec(), b.stuck, "stuck flags at t = {}", b.t);
            let pairs = s
                .pose
                .iter()
                .zip(&b.pose)
                .chain(s.eta.iter().zip(&b.eta))
                .chain(s.wheel_angle.iter().zip(&b.wheel_angle));
            for (g, e) in pairs {
                worst = worst.max((g - e).abs());
            }
        }
        worst
    }};
}

fn runtime_of(src: &str) -> Runtime {
    let model = model_dsl::parse_str(src).unwrap();
    Runtime::new(&model, &BTreeMap::new()).unwrap()
}

/// A three-wheel omnidirectional robot under its wheel loop: three mobility
/// velocities, a Coriolis bias, one PI channel per wheel.
#[test]
fn omni3_closed_loop_matches_the_evaluator() {
    let rt = runtime_of(include_str!("../../models/omni3.chassis"));
    let setpoint = vec![0.3, -0.1, 0.2];
    let drive = Drive::ClosedLoop {
        setpoint: setpoint.clone(),
        controller: rt.controller.clone().unwrap(),
    };
    let reference = evaluator(&rt, drive, 2.0);
    let w = [setpoint[0], setpoint[1], setpoint[2]];
    let deviation = deviation!(omni3, &reference, |_, _| generated::omni3::Input::Setpoint(
        w
    ));
    assert!(deviation < 1e-9, "max deviation {deviation:e}");
}

/// Four mecanum wheels: a fully stuck robot has four stuck rows of rank
/// three, so the holding forces take the pseudo-inverse path.
#[test]
fn mecanum4_open_loop_with_sticking_matches_the_evaluator() {
    let rt = runtime_of(include_str!("../../models/mecanum4.chassis"));
    let pulse = |share: f64| {
        vec![
            (0.0, 0.0),
            (0.2, 6.0 * share),
            (0.6, 6.0 * share),
            (0.8, 0.0),
        ]
    };
    let shares = [1.0, 0.5, -0.25, 0.8];
    let knots: Vec<Vec<(f64, f64)>> = shares.iter().map(|&s| pulse(s)).collect();
    let reference = evaluator(&rt, Drive::OpenLoop(knots.clone()), 2.0);
    let kinds: Vec<EventKind> = reference.events.iter().map(|e| e.kind).collect();
    assert!(kinds.contains(&EventKind::Breakaway), "{kinds:?}");
    assert!(kinds.contains(&EventKind::Stick), "{kinds:?}");
    let at = |t: f64| -> [f64; 4] {
        std::array::from_fn(|i| {
            let k = &knots[i];
            let j = k.iter().position(|&(tk, _)| tk >= t).unwrap_or(k.len() - 1);
            if j == 0 || t >= k[k.len() - 1].0 {
                return k[j].1;
            }
            let ((t0, f0), (t1, f1)) = (k[j - 1], k[j]);
            f0 + (f1 - f0) * (t - t0) / (t1 - t0)
        })
    };
    let deviation = deviation!(mecanum4, &reference, |t0, t1| {
        generated::mecanum4::Input::Forces {
            start: at(t0),
            end: at(t1),
        }
    });
    assert!(deviation < 1e-9, "max deviation {deviation:e}");
}

/// The car's PI loop at 0.5 m/s with its steering held at the bicycle angle
/// 0.2 rad (a left turn).
fn car_turning() -> generated::car::Input {
    let beta = verify::reference::car::front_wheel_angles(&Default::default(), 0.2)[0];
    generated::car::Input::Setpoint {
        setpoint: [-0.5 / (2.0 * 3f64.sqrt() * 0.1)],
        steering: generated::car::Steering {
            start: [beta],
            end: [beta],
        },
    }
}

/// The car's steering inputs, said to move: a `chassis_sim::Stepper` driven
/// by them never holds its angles, and takes their sines and cosines at every
/// stage.
struct Unheld(chassis_sim::SteeredRamp<f64, { generated::car::NA }, { generated::car::NB }>);

impl chassis_sim::Inputs<f64, { generated::car::NA }, { generated::car::NB }> for Unheld {
    fn forces(&self, t: f64) -> [f64; generated::car::NA] {
        self.0.forces(t)
    }

    fn steering(&self, t: f64) -> [f64; generated::car::NB] {
        chassis_sim::Inputs::<f64, { generated::car::NA }, { generated::car::NB }>::steering(
            &self.0, t,
        )
    }

    fn start_angles(&self, angles: [f64; generated::car::NB]) -> [f64; generated::car::NB] {
        self.0.start_angles(angles)
    }
}

/// A step whose steering holds still holds the car's angles: their sines and
/// cosines and its body loop's allocation are taken once, at the step's start
/// (`chassis_sim::step`). A `chassis_sim::Stepper` that does not hold them
/// takes them at every stage and integrates the same equations, so the two
/// agree to rounding (2.6e-15 here), from rest under the PI loop into the
/// turn at the bicycle angle 0.2 rad.
#[test]
fn a_step_with_held_steering_matches_a_stepper_that_does_not_hold() {
    use generated::car;
    let p = car::Params::default();
    let input = car_turning();
    let mut held = car::initial_state(&p, [0.0; 3], [0.0; car::K], &input);
    let config = chassis_sim::Config {
        integrator: chassis_sim::Integrator::Rk4 { step: DT },
        first_step: DT,
        locate_events: true,
    };
    let drive = input.drive(DT, &car::STEERING_SLOTS);
    let drive = chassis_sim::Drive {
        inputs: Unheld(drive.inputs),
        control: drive.control,
    };
    let mut stepper = chassis_sim::Stepper::resume(car::robot(&p), drive, &held, 0.0, config);
    let mut deviation: f64 = 0.0;
    for k in 1..=1500 {
        car::step(&p, &mut held, &input, DT).expect("the held step succeeds");
        stepper
            .advance_to(k as f64 * DT, &mut |_| {})
            .expect("the stepper steps");
        let s = stepper.state();
        let pairs = held
            .pose
            .iter()
            .zip(&s.pose)
            .chain(held.eta.iter().zip(&s.eta));
        for (a, b) in pairs.chain(held.angles.iter().zip(&s.angles)) {
            deviation = deviation.max((a - b).abs());
        }
    }
    assert!(
        held.eta[0] < -1.0,
        "the loop drives the car: eta {:?}",
        held.eta
    );
    assert!(
        deviation < 1e-12,
        "held and stepped differ by {deviation:e}"
    );
}

/// A held step leaves its angles with their sines and cosines in
/// `State::settled`, and the next step, starting at them, takes those
/// instead of new ones. That changes no bit: a car stepped with `settled`
/// cleared before every step, so that each step takes them again, stays
/// equal to the one stepped as it is, from rest into the turn.
#[test]
fn settled_angles_change_no_bit_of_the_next_step() {
    use generated::car;
    let p = car::Params::default();
    let input = car_turning();
    let mut settled = car::initial_state(&p, [0.0; 3], [0.0; car::K], &input);
    let mut taken = settled;
    for _ in 0..500 {
        car::step(&p, &mut settled, &input, DT).expect("the step succeeds");
        taken.settled = None;
        car::step(&p, &mut taken, &input, DT).expect("the step succeeds");
        assert_eq!(settled, taken);
    }
    let held = settled.settled.expect("a held step settles its angles");
    assert_eq!(held.value, settled.angles);
    assert!(settled.eta[0] < -1.0, "the loop drives the car");
}

/// A car step that fails leaves the state as it was, its angles included,
/// though the input starts the steering elsewhere: a bad `dt`, and a
/// steering angle that is not finite.
#[test]
fn a_failed_car_step_leaves_the_angles_where_they_were() {
    use generated::car;
    let p = car::Params::default();
    let input = |beta: f64| car::Input::Setpoint {
        setpoint: [-1.0],
        steering: car::Steering {
            start: [beta],
            end: [beta],
        },
    };
    let beta = verify::reference::car::front_wheel_angles(&Default::default(), 0.2)[0];
    let mut s0 = car::initial_state(&p, [0.0; 3], [0.0; car::K], &input(beta));
    for _ in 0..10 {
        car::step(&p, &mut s0, &input(beta), DT).expect("the step succeeds");
    }
    let mut s = s0;
    car::step(&p, &mut s, &input(beta + 0.1), -DT).expect_err("a bad step is an error");
    assert_eq!(s, s0);
    let err = car::step(&p, &mut s, &input(f64::NAN), DT).expect_err("no finite angle");
    assert_eq!(format!("{s:?}"), format!("{s0:?}"), "{err}");
}

/// A `chassis_sim::Stepper` resumed under a drive that starts the steering
/// elsewhere starts there: the independent wheel at the drive's angle, the
/// coordinated one moved onto its condition at it.
#[test]
fn a_stepper_resumed_under_new_steering_starts_coordinated_there() {
    use generated::car;
    let p = car::Params::default();
    let s = car::initial_state(&p, [0.0; 3], [0.0; car::K], &car_turning());
    let car::Input::Setpoint { setpoint, steering } = car_turning() else {
        unreachable!("the turning input is a setpoint")
    };
    let turned = steering.start[0] + 0.1;
    let input = car::Input::Setpoint {
        setpoint,
        steering: car::Steering {
            start: [turned],
            end: [turned],
        },
    };
    let config = chassis_sim::Config {
        integrator: chassis_sim::Integrator::Rk4 { step: DT },
        first_step: DT,
        locate_events: true,
    };
    let drive = input.drive(DT, &car::STEERING_SLOTS);
    let stepper = chassis_sim::Stepper::resume(car::robot(&p), drive, &s, 0.0, config);
    let angles = stepper.state().angles;
    assert_eq!(angles[car::STEERING_SLOTS[0]], turned);
    let [g, _] = car::coordination(&p, &car::Angles::new(angles));
    assert!(g.iter().all(|g| g.abs() < 1e-12), "residual {g:?}");
}
