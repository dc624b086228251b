//! Property tests over random wheel configurations: for every robot of two
//! or three fixed, steered and Swedish wheels that can move, the derived
//! kinematic model satisfies the constraints (`A S = 0`) and, when it has
//! forward kinematics (`delta_s = 0`), `forward(inverse(xi)) = xi` on
//! admissible velocities.
//!
//! CASES random robots from the fixed SEED (ChaCha), so CI runs the same
//! robots every time; failures are not persisted (the seed replays them).

use model_dsl::builder::{Robot, Wheel};
use model_dsl::{derive, Model};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::collections::BTreeMap;
use verify::checks::{constraint_consistency, forward_inverse_roundtrip};
use verify::points::{configurations, Rng};

/// Random robots per run.
const CASES: u32 = 256;
/// The runner's seed.
const SEED: [u8; 32] = *b"chassis verify proptest seed 001";

/// One wheel: kind (0 fixed, 1 steered, 2 Swedish), alpha and beta in
/// twelfths of pi, distance `l` in tenths of a metre, radius in
/// hundredths, Swedish roller angle index.
type WheelSpec = (u8, i32, i32, u32, u32, usize);

fn wheel_spec() -> impl Strategy<Value = WheelSpec> {
    (
        0u8..3,
        -11i32..=12,
        -11i32..=12,
        1u32..=10,
        2u32..=10,
        0usize..4,
    )
}

/// The roller angles a Swedish wheel may have (`cos(gamma) != 0`).
const GAMMAS: [&str; 4] = ["0", "pi/4", "-pi/4", "pi/6"];

fn build(specs: &[WheelSpec]) -> Model {
    let mut robot = Robot::new("Random");
    for (i, &(kind, alpha, beta, l, r, g)) in specs.iter().enumerate() {
        let wheel = match kind {
            0 => Wheel::fixed(),
            1 => Wheel::steered(),
            _ => Wheel::swedish().gamma_expr(GAMMAS[g]).unwrap(),
        };
        let mut wheel = wheel
            .alpha_expr(format!("{alpha}*pi/12").as_str())
            .unwrap()
            .l(f64::from(l) / 10.0)
            .radius(f64::from(r) / 100.0);
        if kind != 1 {
            wheel = wheel.beta_expr(format!("{beta}*pi/12").as_str()).unwrap();
        }
        robot = robot.wheel(&format!("w{i}"), wheel);
    }
    robot
        .build()
        .expect("every generated robot is a valid model")
}

#[test]
fn random_robots_satisfy_their_constraints_and_invert_their_kinematics() {
    let config = Config {
        cases: CASES,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &SEED));
    let derived = std::cell::Cell::new(0usize);
    let result = runner.run(&prop::collection::vec(wheel_spec(), 2..=3), |specs| {
        let model = build(&specs);
        // A locked robot (no admissible motion) is an error, not a case.
        let Ok(derivation) = derive(&model) else {
            return Ok(());
        };
        derived.set(derived.get() + 1);
        let values = model.values(&BTreeMap::new()).unwrap();
        let mut rng = Rng::new(11);
        let points = configurations(&derivation, &values, 20, &mut rng);
        prop_assume!(!points.is_empty());
        let consistency = constraint_consistency(&derivation, &values, &points);
        prop_assert!(consistency.passed, "{specs:?}: {consistency:?}");
        if let Some(roundtrip) = forward_inverse_roundtrip(&derivation, &values, &points, &mut rng)
        {
            prop_assert!(roundtrip.passed, "{specs:?}: {roundtrip:?}");
        }
        Ok(())
    });
    result.unwrap();
    let derived = derived.get();
    assert!(
        derived >= CASES as usize / 2,
        "only {derived} of the random robots can move"
    );
}
