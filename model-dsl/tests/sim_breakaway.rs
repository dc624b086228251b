//! Wheels breaking away while others stay stuck, on the shipped models with
//! friction: every mode switch happens once and the run goes on.
//!
//! Wheel `one` is driven by a ramp `F = 0.8 t` N, wheel `two` by a constant
//! 0.5 N, wheel `three` by nothing. `two` slides from the start, `three`
//! stays stuck throughout, and `one` is held until the friction holding it
//! reaches `F_s = mu_s m g / 3` (eq. 27, the normal load shared by the three
//! wheels), then slides. At that instant the breakaway wheel's rim speed is
//! zero to rounding; the stuck wheel makes the mode's basis non-trivial, so
//! a state carried through full coordinates and back moves that rim speed
//! by rounding. The slipping wheel's event must be measured on the very
//! state the mode starts from, or it fires at once and the wheel sticks and
//! breaks away again at one instant until the simulator gives up.

mod sim_support;

use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{Drive, EventKind, Integrator, Trajectory};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use sim_support::simulate_shipped;
use std::collections::BTreeMap;

const MU_S: f64 = 0.06;
const M: f64 = 2.0;
const G: f64 = 9.81;

const OMNI3: &str = include_str!("../../models/omni3.chassis");

fn run(integrator: Integrator) -> Trajectory {
    let drive = Drive::OpenLoop(vec![
        vec![(0.0, 0.0), (1.0, 0.8)],
        vec![(0.0, 0.5)],
        Vec::new(),
    ]);
    simulate_shipped(OMNI3, drive, 1.0, integrator).expect("the run settles every mode switch")
}

#[test]
fn one_wheel_breaks_away_once_while_another_stays_stuck() {
    let f_s = MU_S * M * G / 3.0;
    let mut breakaway_times = Vec::new();
    for integrator in [
        Integrator::Rk4 { step: 1e-3 },
        Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
    ] {
        let traj = run(integrator);
        let of_one: Vec<_> = traj.events.iter().filter(|e| e.index == 0).collect();
        assert_eq!(of_one.len(), 1, "{integrator:?}: {:?}", traj.events);
        assert_eq!(of_one[0].kind, EventKind::Breakaway);
        let t_b = of_one[0].t;
        breakaway_times.push(t_b);
        for s in &traj.samples {
            assert!(s.stuck[2], "{integrator:?}: wheel three slipped at {}", s.t);
            if s.t < t_b {
                assert!(s.stuck[0]);
                assert!(s.friction[0].abs() <= f_s);
            } else if s.t > t_b {
                assert!(!s.stuck[0]);
                assert!(s.rim_speed[0] > 0.0, "{integrator:?}: {s:?}");
            }
        }
        // The holding force grows continuously up to F_s: the sample just
        // before the breakaway is within one sample's growth of it.
        let before = traj.samples.iter().rfind(|s| s.t < t_b).unwrap();
        assert!(f_s - before.friction[0] < 1e-3, "{before:?}");
    }
    let (rk4, dopri) = (breakaway_times[0], breakaway_times[1]);
    assert!(
        (rk4 - dopri).abs() < 1e-6,
        "RK4 {rk4} s, Dormand-Prince {dopri} s"
    );
}

/// Constant forces on wheels `one` and `three` of the omni robot: `two`
/// and `three` are held from rest until each in turn needs more than `F_s`.
/// At the located instant a held wheel's event says "more than `F_s`"; the
/// switch must decide on that very state, or the wheel holds there by
/// rounding, the event fires again at once, and the run never settles.
#[test]
fn held_wheels_break_away_one_at_a_time() {
    let drive = Drive::OpenLoop(vec![vec![(0.25, 0.709)], Vec::new(), vec![(1.0, -0.062)]]);
    let traj = simulate_shipped(OMNI3, drive, 2.0, DOPRI).expect("the run settles");
    let kinds: Vec<_> = traj.events.iter().map(|e| (e.kind, e.index)).collect();
    assert_eq!(
        kinds,
        [(EventKind::Breakaway, 1), (EventKind::Breakaway, 2)],
        "{:?}",
        traj.events
    );
    let last = traj.samples.last().unwrap();
    assert_eq!(last.stuck, [false; 3]);
}

const DOPRI: Integrator = Integrator::DormandPrince {
    rtol: 1e-9,
    atol: 1e-12,
};

/// Random piecewise-linear forces or random setpoints of the model's own
/// PI loop, on every shipped model with friction, from rest for 2 s, RK4
/// and Dormand-Prince: the stick/slip and controller modes always settle
/// (no "do not settle" error), whatever sticks, breaks away, saturates or
/// slides along the force limit when. A fixed ChaCha seed makes CI run the
/// same cases every time.
#[test]
fn random_drives_on_the_shipped_models_always_settle() {
    const SEED: [u8; 32] = *b"chassis breakaway proptest seed1";
    let models = [
        include_str!("../../models/paper_diff_drive.chassis"),
        include_str!("../../models/paper_diff_drive_castor.chassis"),
        OMNI3,
        include_str!("../../models/mecanum4.chassis"),
    ];
    let knots = prop::collection::vec((0u8..=6, -1.5f64..1.5), 0..=3);
    let setpoint = prop::collection::vec(-2.0f64..2.0, 4);
    let case = (
        0..models.len(),
        prop::collection::vec(knots, 4),
        prop::option::of(setpoint),
        any::<bool>(),
    );
    let config = Config {
        cases: 64,
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &SEED));
    let result = runner.run(&case, |(m, wheels, setpoint, rk4)| {
        let source = models[m];
        let model = model_dsl::parse_str(source).unwrap();
        let rt = Runtime::new(&model, &BTreeMap::new()).unwrap();
        let n = rt.dynamics.wheels.len();
        let drive = match (setpoint, &rt.controller) {
            (Some(w), Some(controller)) => {
                let channels = match controller.loop_kind {
                    LoopKind::Body => rt.dynamics.eta.len(),
                    LoopKind::Wheels => n,
                };
                Drive::ClosedLoop {
                    setpoint: w[..channels].to_vec(),
                    controller: controller.clone(),
                }
            }
            _ => Drive::OpenLoop(
                wheels[..n]
                    .iter()
                    .map(|ks| {
                        let mut ks: Vec<(f64, f64)> =
                            ks.iter().map(|&(t, f)| (0.25 * f64::from(t), f)).collect();
                        ks.sort_by(|a, b| a.0.total_cmp(&b.0));
                        ks.dedup_by(|a, b| a.0 == b.0);
                        ks
                    })
                    .collect(),
            ),
        };
        let integrator = if rk4 {
            Integrator::Rk4 { step: 1e-3 }
        } else {
            DOPRI
        };
        let run = simulate_shipped(source, drive, 2.0, integrator);
        prop_assert!(run.is_ok(), "{}: {:?}", model.name, run.err());
        Ok(())
    });
    result.unwrap();
}
