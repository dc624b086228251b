//! Accuracy of the integrators: RK4 against Dormand-Prince on the paper's
//! experiments, and RK4's fourth order kept through located stick/slip
//! events (and lost without event location).

mod sim_support;

use model_dsl::sim::{simulate, Drive, InitialState, Integrator, Scenario, SimConfig, Trajectory};
use sim_support::*;

/// The paper's open-loop excitation (section 3.1): a trapezoid rising from
/// 0 at t = 0 to 0.5 N at t = 0.2 s on the right wheel (0.45 N, 10 % less,
/// on the left), held until t = 1.3 s, back to 0 at t = 1.5 s. The knots
/// sit on the 0.1 s output grid, so halving the step nests the grids.
fn open_loop(friction: bool) -> Scenario {
    let wheel = |peak: f64| vec![(0.0, 0.0), (0.2, peak), (1.3, peak), (1.5, 0.0)];
    let law = paper_friction();
    Scenario {
        drive: Drive::OpenLoop(vec![wheel(0.5), wheel(0.45)]),
        friction: friction.then(|| vec![law, law]),
        initial: InitialState::default(),
        angles: Default::default(),
    }
}

fn run(
    scenario: &Scenario,
    integrator: Integrator,
    locate_events: bool,
    duration: f64,
) -> Trajectory {
    let config = SimConfig {
        duration,
        dt: 0.1,
        integrator,
        locate_events,
    };
    simulate(&paper_robot(), scenario, &config).expect("simulation runs")
}

fn reference(scenario: &Scenario, duration: f64) -> Trajectory {
    let dopri = Integrator::DormandPrince {
        rtol: 1e-13,
        atol: 1e-16,
    };
    run(scenario, dopri, true, duration)
}

/// The largest pose or velocity difference over all samples.
fn distance(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.samples.len(), b.samples.len());
    a.samples
        .iter()
        .zip(&b.samples)
        .flat_map(|(s, r)| {
            let pose = s.pose.iter().zip(&r.pose).map(|(x, y)| (x - y).abs());
            let eta = s.eta.iter().zip(&r.eta).map(|(x, y)| (x - y).abs());
            pose.chain(eta).collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

fn errors(scenario: &Scenario, steps: &[f64], locate: bool, duration: f64) -> Vec<f64> {
    let exact = reference(scenario, duration);
    steps
        .iter()
        .map(|&step| {
            distance(
                &run(scenario, Integrator::Rk4 { step }, locate, duration),
                &exact,
            )
        })
        .collect()
}

/// Halving ratios of the errors of RK4 at steps `h, h/2, h/4, h/8`.
fn ratios(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| w[0] / w[1]).collect()
}

const STEPS: [f64; 4] = [0.02, 0.01, 0.005, 0.0025];

/// A fourth-order method's error falls by `2^4 = 16` per halving; the
/// margin accepts 12.8 to 20 (16 / 1.25 to 16 * 1.25).
fn assert_fourth_order(errors: &[f64]) {
    for r in ratios(errors) {
        assert!(
            (12.8..=20.0).contains(&r),
            "ratios {:?} of errors {errors:?}",
            ratios(errors)
        );
    }
}

/// Without friction the open-loop experiment is smooth between the force
/// knots, which are step boundaries: RK4 is fourth order.
#[test]
fn rk4_is_fourth_order_on_a_smooth_case() {
    assert_fourth_order(&errors(&open_loop(false), &STEPS, true, 3.0));
}

/// With friction the open-loop experiment has four stick/slip events (two
/// breakaways, two sticks). Located to `1e-13` of the step, they keep RK4
/// at fourth order; switched at the end of the detecting step instead, the
/// error shrinks far less than the `16^3 = 4096` of three halvings (it is
/// first order at best: the switch is late by up to a step), and stays
/// above 1e-3.
#[test]
fn rk4_keeps_fourth_order_through_located_stick_slip_events() {
    let located = errors(&open_loop(true), &STEPS, true, 3.0);
    assert_fourth_order(&located);
    assert!(located[3] < 1e-10);
    let unlocated = errors(&open_loop(true), &STEPS, false, 3.0);
    assert!(unlocated[0] / unlocated[3] < 100.0, "{unlocated:?}");
    assert!(unlocated[3] > 1e-3, "{unlocated:?}");
}

/// With `mu_s = 0.08 > mu_k` the Stribeck term of eq. (28) is active (and
/// friction drops from `F_s` as a wheel breaks away); it is smooth inside a
/// mode, so the order holds as well.
#[test]
fn rk4_keeps_fourth_order_with_the_stribeck_effect() {
    let mut scenario = open_loop(true);
    let law = model_dsl::sim::FrictionLaw {
        mu_s: 0.08,
        ..paper_friction()
    };
    scenario.friction = Some(vec![law, law]);
    assert_fourth_order(&errors(&scenario, &STEPS, true, 3.0));
}

/// The closed loop with friction switches saturation and anti-windup modes
/// as well as stick/slip ones; located, RK4 stays fourth order.
#[test]
fn rk4_keeps_fourth_order_through_saturation_events() {
    assert_fourth_order(&errors(&paper_closed_loop(true), &STEPS, true, 3.0));
}

/// RK4 with a 1 ms step and Dormand-Prince at `rtol = 1e-10` give the same
/// trajectories of the paper's experiments with friction, to within 1e-8
/// (m, rad, m/s, rad/s) at every 0.1 s sample over 5 s.
#[test]
fn rk4_and_dormand_prince_agree_on_the_paper_experiments() {
    for scenario in [open_loop(true), paper_closed_loop(true)] {
        let rk4 = run(&scenario, Integrator::Rk4 { step: 1e-3 }, true, 5.0);
        let dopri = Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        };
        let dopri = run(&scenario, dopri, true, 5.0);
        let gap = distance(&rk4, &dopri);
        assert!(gap < 1e-8, "{gap}");
        assert_eq!(rk4.events.len(), dopri.events.len());
        for (a, b) in rk4.events.iter().zip(&dopri.events) {
            assert_eq!((a.kind, a.index), (b.kind, b.index));
            assert!((a.t - b.t).abs() < 1e-8);
        }
    }
}
