//! Random wheel sets: 2-4 fixed, steered or Swedish wheels at random
//! placements. Every set either derives with `A(q) S(q) = 0` (and, when
//! `delta_s = 0`, forward kinematics inverting the inverse kinematics on
//! admissible velocities) or fails with the no-motion error. 64 cases from a
//! fixed seed, so a failure reproduces.

mod common;

use common::*;
use model_dsl::model::{Model, WheelKind};
use model_dsl::{derive, Expr};
use nalgebra::DVector;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

#[derive(Clone, Debug)]
struct Spec {
    kind: u8,
    alpha: i64,
    beta: i64,
    gamma: i64,
    l: i64,
    actuated: bool,
}

fn spec() -> impl Strategy<Value = Spec> {
    (
        0u8..3,
        -314i64..314,
        -314i64..314,
        -100i64..100,
        5i64..50,
        any::<bool>(),
    )
        .prop_map(|(kind, alpha, beta, gamma, l, actuated)| Spec {
            kind,
            alpha,
            beta,
            gamma,
            l,
            actuated,
        })
}

/// Angles and lengths in hundredths, exact rationals.
fn robot(specs: &[Spec]) -> Model {
    let hundredths = |n: i64| Expr::frac(n, 100);
    let wheels = specs
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let kind = match s.kind {
                0 => WheelKind::Fixed {
                    beta: hundredths(s.beta),
                },
                1 => WheelKind::Steered,
                _ => WheelKind::Swedish {
                    beta: hundredths(s.beta),
                    gamma: hundredths(s.gamma),
                },
            };
            wheel(
                &format!("w{i}"),
                kind,
                hundredths(s.alpha),
                hundredths(s.l),
                "r",
                s.actuated,
            )
        })
        .collect();
    model("Random", &[("r", Expr::frac(1, 20))], wheels)
}

proptest! {
    #![proptest_config(Config { cases: 64, rng_seed: RngSeed::Fixed(0x5eed_c4a5), ..Config::default() })]

    #[test]
    fn random_wheel_sets_satisfy_their_constraints(specs in prop::collection::vec(spec(), 2..=4)) {
        let m = robot(&specs);
        let d = match derive(&m) {
            Ok(d) => d,
            Err(e) => {
                prop_assert!(e.to_string().contains("has no admissible motion"), "{e}");
                return Ok(());
            }
        };
        for seed in 0..3 {
            let Some(env) = point(&m, &d, seed) else { continue };
            assert_a_s_zero(&d, &env);
            let Some(fwd) = &d.forward_kinematics else { continue };
            // An admissible velocity: xi_dot_G = R(phi) Sigma eta.
            let sigma = numeric(&d.sigma, &env);
            let eta = DVector::from_fn(sigma.ncols(), |i, _| 0.3 + 0.7 * i as f64);
            let phi = env["phi"];
            let (c, s) = (phi.cos(), phi.sin());
            let local = &sigma * &eta;
            let xi = DVector::from_vec(vec![c * local[0] - s * local[1], s * local[0] + c * local[1], local[2]]);
            let theta = numeric(&d.inverse_kinematics, &env) * &xi;
            let actuated: Vec<usize> = fwd
                .cols
                .iter()
                .map(|c| d.inverse_kinematics.rows.iter().position(|r| r == c).unwrap())
                .collect();
            let theta_a = DVector::from_iterator(actuated.len(), actuated.iter().map(|&i| theta[i]));
            let back = numeric(fwd, &env) * theta_a;
            prop_assert!((&back - &xi).amax() < 1e-9 * (1.0 + xi.amax()), "{back} vs {xi}");
        }
    }
}
