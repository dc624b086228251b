//! The shipped F1TENTH car (`models/f1tenth.chassis`, written with `x, y`
//! and a centre of mass): its turning circle at a held steering angle by
//! hand, and its Ackermann condition in its wheelbase and track.

use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Angles, Drive, InitialState, InitialVelocity, Integrator, Scenario, SimConfig,
};
use model_dsl::{derive, parse_str, Model};
use std::collections::BTreeMap;

const L: f64 = 0.3302;
const W: f64 = 0.12;

fn f1tenth() -> Model {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/f1tenth.chassis");
    parse_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The front right wheel (at `(L, -w)`) steered `delta_R` to the left of
/// straight ahead turns the car about a point on the rear axle line with
/// `tan(delta_R) = L / (R + w)`: the rear axle's midpoint runs on a circle
/// of radius `R = L / tan(delta_R) - w`.
#[test]
fn the_turning_radius_at_a_held_steering_angle() {
    let model = f1tenth();
    let runtime = Runtime::new(&model, &BTreeMap::new()).unwrap();
    for delta in [0.05, 0.2, 0.35] {
        // beta = delta + (pi/2 - alpha) with alpha = atan2(-w, L) (conventions.md).
        let beta = delta + std::f64::consts::FRAC_PI_2 - (-W).atan2(L);
        let mut initial = vec![0.0; runtime.dynamics.angles.len()];
        initial[0] = beta;
        let scenario = Scenario {
            drive: Drive::OpenLoop(vec![Vec::new(); runtime.wheels().len()]),
            friction: None,
            initial: InitialState {
                pose: [0.0; 3],
                velocity: InitialVelocity::Speed(1.0),
            },
            angles: Angles {
                steering: vec![Vec::new(); initial.len()],
                initial,
            },
        };
        let config = SimConfig {
            duration: 1.0,
            dt: 0.1,
            integrator: Integrator::DormandPrince {
                rtol: 1e-11,
                atol: 1e-14,
            },
            locate_events: true,
        };
        let traj = simulate(&runtime.plant, &scenario, &config).unwrap();
        let radius = L / delta.tan() - W;
        for s in &traj.samples {
            let [vx, vy, omega] = runtime.plant.body_velocity_at(&s.eta, &s.angles);
            assert!(vy.abs() < 1e-12, "the rear axle slips sideways: {vy}");
            assert!(
                (vx / omega - radius).abs() < 1e-12,
                "delta {delta}: R = {} vs {radius}",
                vx / omega
            );
        }
    }
}

/// The condition that the two front wheels share one centre of rotation
/// reads in `L` and `w` and the two angles only: no angle of the wheels'
/// positions, no decimal of one.
#[test]
fn the_ackermann_condition_reads_in_the_wheelbase_and_the_track() {
    let d = derive(&f1tenth()).unwrap();
    assert_eq!(d.steering_coordination.len(), 1);
    let condition = &d.steering_coordination[0];
    let names: Vec<String> = condition.symbols().into_iter().collect();
    assert_eq!(
        names,
        ["L", "beta_front_left", "beta_front_right", "w"],
        "{condition}"
    );
    let text = condition.to_string();
    assert!(!text.contains("atan") && !text.contains('.'), "{text}");
}
