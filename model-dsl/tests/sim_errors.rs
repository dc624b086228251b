//! Bad input is an `Err` with a message naming the fault, never a panic;
//! and the friction law and force input on their own.

mod sim_support;

use model_dsl::model::LoopKind;
use model_dsl::sim::{
    simulate, Drive, FrictionLaw, InitialState, InitialVelocity, Integrator, PiConfig,
    PiecewiseLinear, Scenario, SimConfig,
};
use sim_support::*;

fn coast() -> Scenario {
    Scenario {
        drive: Drive::OpenLoop(vec![Vec::new(), Vec::new()]),
        friction: None,
        initial: InitialState::default(),
        angles: Default::default(),
    }
}

fn error(scenario: &Scenario, config: &SimConfig) -> String {
    simulate(&paper_robot(), scenario, config)
        .expect_err("the input is invalid")
        .message
}

#[test]
fn negative_duration_dt_and_step_are_errors() {
    let bad = SimConfig {
        duration: -1.0,
        ..SimConfig::default()
    };
    assert_eq!(
        error(&coast(), &bad),
        "duration -1 must be a finite number >= 0"
    );
    let bad = SimConfig {
        dt: 0.0,
        ..SimConfig::default()
    };
    assert_eq!(error(&coast(), &bad), "sample interval dt = 0 must be > 0");
    let bad = SimConfig {
        integrator: Integrator::Rk4 { step: -1e-3 },
        ..SimConfig::default()
    };
    assert_eq!(error(&coast(), &bad), "RK4 step -0.001 must be > 0");
    let bad = SimConfig {
        integrator: Integrator::DormandPrince {
            rtol: 0.0,
            atol: 0.0,
        },
        ..SimConfig::default()
    };
    assert!(error(&coast(), &bad).starts_with("tolerances rtol = 0, atol = 0"));
    let bad = SimConfig {
        dt: 1e-12,
        ..SimConfig::default()
    };
    assert_eq!(
        error(&coast(), &bad),
        "duration 5 s sampled every 0.000000000001 s gives more than 1e7 samples; increase dt"
    );
}

#[test]
fn force_knots_must_increase_in_time() {
    let scenario = Scenario {
        drive: Drive::OpenLoop(vec![vec![(0.0, 0.1), (1.0, 0.2), (0.5, 0.0)], Vec::new()]),
        ..coast()
    };
    assert_eq!(
        error(&scenario, &SimConfig::default()),
        "force knots of wheel 0 are not increasing in time: knot 2 at t = 0.5 follows t = 1"
    );
    let wrong_count = Scenario {
        drive: Drive::OpenLoop(vec![Vec::new()]),
        ..coast()
    };
    assert_eq!(
        error(&wrong_count, &SimConfig::default()),
        "open-loop forces are given for 1 wheels; the robot has 2 actuated wheels"
    );
}

#[test]
fn setpoints_and_initial_states_of_the_wrong_size_are_errors() {
    let controller = PiConfig {
        loop_kind: LoopKind::Body,
        kp: vec![10.0, 0.01],
        ki: vec![50.0, 0.05],
        force_limit: 1.0,
    };
    let scenario = Scenario {
        drive: Drive::ClosedLoop {
            setpoint: vec![0.5],
            controller: controller.clone(),
        },
        ..coast()
    };
    assert_eq!(
        error(&scenario, &SimConfig::default()),
        "the setpoint has 1 values; the loop needs one per channel (2 mobility velocities)"
    );
    let gains = Scenario {
        drive: Drive::ClosedLoop {
            setpoint: vec![0.5, 0.5],
            controller: PiConfig {
                kp: vec![1.0, 2.0, 3.0],
                ..controller.clone()
            },
        },
        ..coast()
    };
    assert_eq!(
        error(&gains, &SimConfig::default()),
        "`kp` has 3 gains; give one, or one per channel (2)"
    );
    let limit = Scenario {
        drive: Drive::ClosedLoop {
            setpoint: vec![0.5, 0.5],
            controller: PiConfig {
                force_limit: 0.0,
                ..controller
            },
        },
        ..coast()
    };
    assert_eq!(
        error(&limit, &SimConfig::default()),
        "`force_limit = 0` must be > 0"
    );
    let kinematic = Scenario {
        drive: Drive::Kinematic {
            setpoint: vec![0.5, 0.5, 0.5],
        },
        ..coast()
    };
    assert_eq!(
        error(&kinematic, &SimConfig::default()),
        "the kinematic setpoint has 3 values; the robot has 2 mobility velocities"
    );
    let eta = Scenario {
        initial: InitialState {
            pose: [0.0; 3],
            velocity: InitialVelocity::Eta(vec![1.0]),
        },
        ..coast()
    };
    assert_eq!(
        error(&eta, &SimConfig::default()),
        "the initial velocity has 1 values; the robot has 2 mobility velocities"
    );
    let pose = Scenario {
        initial: InitialState {
            pose: [f64::NAN, 0.0, 0.0],
            velocity: InitialVelocity::Rest,
        },
        ..coast()
    };
    assert_eq!(
        error(&pose, &SimConfig::default()),
        "the initial pose has the value NaN; it must be finite"
    );
}

/// The omni robot's three rim speeds of four wheels are not independent: a
/// list that no admissible motion gives is refused; a consistent one gives
/// the motion. The paper robot's rim speeds `v +- b omega` give `v`, `omega`.
#[test]
fn initial_rim_speeds_must_be_admissible() {
    let config = SimConfig {
        duration: 0.0,
        ..SimConfig::default()
    };
    let rims = |r: Vec<f64>| Scenario {
        initial: InitialState {
            pose: [0.0; 3],
            velocity: InitialVelocity::RimSpeeds(r),
        },
        ..coast()
    };
    let traj = simulate(&paper_robot(), &rims(vec![0.525, 0.475]), &config).unwrap();
    let eta = &traj.samples[0].eta;
    assert!((eta[0] - 0.5).abs() < 1e-12 && (eta[1] - 0.5).abs() < 1e-12);
    let four = Scenario {
        drive: Drive::OpenLoop(vec![Vec::new(); 4]),
        ..rims(vec![1.0, 0.0, 0.0, 0.0])
    };
    let message = simulate(&omni(4), &four, &config).unwrap_err().message;
    assert!(
        message.starts_with(
            "the initial rim speeds [1.0, 0.0, 0.0, 0.0] are not an admissible motion"
        ),
        "{message}"
    );
}

#[test]
fn friction_coefficients_are_checked() {
    let law = FrictionLaw {
        mu_s: 0.04,
        ..paper_friction()
    };
    let scenario = Scenario {
        friction: Some(vec![law, law]),
        ..coast()
    };
    assert_eq!(
        error(&scenario, &SimConfig::default()),
        "friction `mu_s = 0.04` is below `mu_k = 0.05`; static friction must be at least kinetic friction"
    );
    let one = Scenario {
        friction: Some(vec![paper_friction()]),
        ..coast()
    };
    assert_eq!(
        error(&one, &SimConfig::default()),
        "1 friction laws for 2 actuated wheels"
    );
}

/// Eq. (25)-(29) with the Stribeck sign of conventions.md:
/// `F_fr(v) = sgn(v) (F_k + (F_s - F_k) exp(-c_s |v|)) + mu_v v`.
#[test]
fn friction_law_follows_eq_25_to_29() {
    let law = FrictionLaw {
        mu_k: 0.05,
        mu_s: 0.08,
        mu_v: 0.1,
        c_s: 20.0,
        normal: 2.0,
    };
    assert!((law.f_k() - 0.1).abs() < 1e-15);
    assert!((law.f_s() - 0.16).abs() < 1e-15);
    let v: f64 = 0.05;
    let expected = 0.1 + 0.06 * (-20.0 * v).exp() + 0.1 * v;
    assert!((law.sliding(v) - expected).abs() < 1e-15);
    assert_eq!(law.sliding(-v), -law.sliding(v));
    assert!((law.sliding(1e-12) - law.f_s()).abs() < 1e-10);
    assert!((law.sliding(10.0) - (law.f_k() + 1.0)).abs() < 1e-9);
    assert!(law.holds(0.16) && law.holds(-0.1) && !law.holds(0.1601));
    assert_eq!(law.force(0.0, 0.1), 0.1);
    assert_eq!(law.force(0.0, -0.3), -0.16);
    assert_eq!(law.force(v, 0.3), law.sliding(v));
}

#[test]
fn piecewise_linear_force_interpolates_and_holds() {
    let f = PiecewiseLinear::new(vec![(0.0, 0.0), (0.2, 0.5), (1.3, 0.5), (1.5, 0.0)], 0).unwrap();
    assert_eq!(f.at(-1.0), 0.0);
    assert!((f.at(0.1) - 0.25).abs() < 1e-15);
    assert_eq!(f.at(1.0), 0.5);
    assert!((f.at(1.4) - 0.25).abs() < 1e-12);
    assert_eq!(f.at(7.0), 0.0);
    let constant = PiecewiseLinear::new(vec![(0.0, 0.3)], 1).unwrap();
    assert_eq!(constant.at(5.0), 0.3);
    let none = PiecewiseLinear::new(Vec::new(), 1).unwrap();
    assert_eq!(none.at(1.0), 0.0);
    assert_eq!(
        PiecewiseLinear::new(vec![(0.0, 1.0), (0.0, 2.0)], 1)
            .unwrap_err()
            .message,
        "force knots of wheel 1 are not increasing in time: knot 1 at t = 0 follows t = 0"
    );
}
