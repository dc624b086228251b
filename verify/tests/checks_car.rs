//! The checks of the derived steered dynamics against the hand-written
//! bicycle model (`verify::checks::car_reference_checks`,
//! `generated_turn_agrees`) pass on the shipped car, run in
//! `chassis verify`, and fail, naming the place, when the reference's
//! parameters are wrong.

mod failing;

use failing::assert_fails;
use model_dsl::runtime::Runtime;
use std::collections::BTreeMap;
use verify::checks::{
    body_velocity_matches, car_params, car_reference_checks, evaluator_turn_agrees,
    evaluator_turn_agrees_at, generated_turn_agrees, generated_turn_agrees_with, rates_match,
    CheckResult, DT,
};
use verify::points::Rng;
use verify::reference::car;
use verify::run::SEED;

const CAR: &str = include_str!("../../models/car.chassis");

fn runtime() -> Runtime {
    let model = model_dsl::parse_str(CAR).unwrap();
    Runtime::new(&model, &BTreeMap::new()).unwrap()
}

fn show(results: &[CheckResult]) {
    for r in results {
        eprintln!(
            "{} {} {:e} (tolerance {:e}): {}",
            r.check, r.passed, r.max_deviation, r.tolerance, r.detail
        );
    }
}

#[test]
fn the_shipped_car_agrees_with_the_bicycle_model() {
    let runtime = runtime();
    let reference = car_params(&runtime).unwrap();
    assert_eq!(reference, car::Params::default());
    let mut results = car_reference_checks(&runtime, &reference, &mut Rng::new(SEED));
    results.extend(generated_turn_agrees(CAR, &runtime, &reference));
    show(&results);
    let names: Vec<&str> = results.iter().map(|r| r.check.as_str()).collect();
    assert_eq!(
        names,
        [
            "reference-body-velocity",
            "reference-dynamics",
            "reference-dynamics/friction",
            "agreement/turn/evaluator-vs-reference",
            "agreement/turn/generated-vs-reference",
        ]
    );
    for r in &results {
        assert!(r.passed, "{r:?}");
    }
}

#[test]
fn chassis_verify_runs_the_car_checks() {
    let results = verify::check_source("models/car.chassis", CAR);
    for check in [
        "reference-body-velocity",
        "reference-dynamics",
        "reference-dynamics/friction",
        "agreement/turn/evaluator-vs-reference",
        "agreement/turn/generated-vs-reference",
    ] {
        let r = results
            .iter()
            .find(|r| r.check == check)
            .unwrap_or_else(|| panic!("no `{check}` in {results:?}"));
        assert!(r.passed, "{r:?}");
    }
}

#[test]
fn a_wrong_wheelbase_fails_the_body_velocity() {
    let runtime = runtime();
    let reference = car::Params {
        wheelbase: 1.01 * car_params(&runtime).unwrap().wheelbase,
        ..car::Params::default()
    };
    let r = body_velocity_matches(&runtime, &reference, &mut Rng::new(SEED));
    assert_fails(&r, "reference-body-velocity", "delta = ");
}

#[test]
fn a_wrong_inertia_fails_the_dynamics_and_the_turn() {
    // J enters only through the steered terms, J tan^2(delta)/L^2 and the
    // steering rate's coupling: a straight run would not see it.
    let runtime = runtime();
    let reference = car::Params {
        inertia: 1.01 * car::Params::default().inertia,
        ..car::Params::default()
    };
    let mut rng = Rng::new(SEED);
    assert_fails(
        &rates_match(
            &runtime,
            &reference.clone().without_friction(),
            false,
            &mut rng,
        ),
        "reference-dynamics",
        "v_dot",
    );
    assert_fails(
        &evaluator_turn_agrees(&runtime, &reference),
        "agreement/turn/evaluator-vs-reference",
        "at t = ",
    );
    assert_fails(
        &generated_turn_agrees_with("Car", &generated::car::Params::default(), &reference),
        "agreement/turn/generated-vs-reference",
        "at t = ",
    );
}

#[test]
fn a_wrong_friction_fails_the_dynamics_with_friction() {
    let runtime = runtime();
    let reference = car::Params {
        mu_v: 0.21,
        ..car::Params::default()
    };
    let r = rates_match(&runtime, &reference, true, &mut Rng::new(SEED));
    assert_fails(&r, "reference-dynamics/friction", "v_dot");
    // Without friction the same reference still agrees.
    let r = rates_match(
        &runtime,
        &reference.without_friction(),
        false,
        &mut Rng::new(SEED),
    );
    assert!(r.passed, "{r:?}");
}

#[test]
fn the_turn_converges_at_second_order_in_the_steering_profile() {
    // TURN_TOLERANCE's argument: the evaluator's and the reference's runs
    // differ through the steering profiles inside each step (linear in
    // beta against linear in delta), an O(dt^2) difference.
    let runtime = runtime();
    let p = car::Params::default();
    let coarse = evaluator_turn_agrees(&runtime, &p);
    let fine = evaluator_turn_agrees_at(&runtime, &p, DT / 2.0);
    assert!(coarse.passed && fine.passed, "{coarse:?} {fine:?}");
    let ratio = coarse.max_deviation / fine.max_deviation;
    assert!((3.5..4.5).contains(&ratio), "{coarse:?} {fine:?}");
    assert!(coarse.max_deviation < 0.1 * coarse.tolerance, "{coarse:?}");
}

#[test]
fn the_front_wheel_rates_are_the_derivatives_of_their_angles() {
    let p = car::Params::default();
    for delta in [-0.6, -0.2, 0.0, 0.3, 0.55] {
        let h = 1e-6;
        let (a, b) = (
            car::front_wheel_angles(&p, delta + h),
            car::front_wheel_angles(&p, delta - h),
        );
        let rates = car::front_wheel_rates(&p, delta, 0.7);
        for i in 0..2 {
            let expected = 0.7 * (a[i] - b[i]) / (2.0 * h);
            assert!((rates[i] - expected).abs() < 1e-8, "{delta} {i}");
        }
        // steering_angle inverts front_wheel_angles.
        let back = car::steering_angle(&p, car::front_wheel_angles(&p, delta)[0]);
        assert!((back - delta).abs() < 1e-14);
    }
}

#[test]
fn the_shipped_steered_steps_agree_with_the_evaluator_through_a_turn() {
    // verify::checks::shipped_step_agreement steers the car and the
    // tricycle through both runs and compares their angle states, the car's
    // coordinated front left wheel included.
    const TRICYCLE: &str = include_str!("../../models/tricycle.chassis");
    for (source, angles) in [
        (CAR, "beta_front_right, beta_front_left"),
        (TRICYCLE, "beta_front"),
    ] {
        let model = model_dsl::parse_str(source).unwrap();
        let runtime = Runtime::new(&model, &BTreeMap::new()).unwrap();
        let results = verify::checks::shipped_step_agreement(source, &runtime);
        show(&results);
        let names: Vec<&str> = results.iter().map(|r| r.check.as_str()).collect();
        assert_eq!(
            names,
            [
                "agreement/shipped-forces/generated-vs-evaluator",
                "agreement/shipped-setpoint/generated-vs-evaluator",
            ]
        );
        for r in &results {
            assert!(r.passed, "{r:?}");
            assert!(r.detail.contains(angles), "{r:?}");
        }
        // A model edited away from the checked-in code gets no comparison.
        let edited = source.replace("mu_v = 0.2", "mu_v = 0.25");
        let model = model_dsl::parse_str(&edited).unwrap();
        let runtime = Runtime::new(&model, &BTreeMap::new()).unwrap();
        assert!(verify::checks::shipped_step_agreement(&edited, &runtime).is_empty());
    }
}
