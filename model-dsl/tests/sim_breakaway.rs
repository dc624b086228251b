//! A wheel breaking away while another stays stuck, on the shipped
//! three-wheel omnidirectional model: the mode switch happens once and the
//! run goes on.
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

use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Drive, EventKind, InitialState, Integrator, Scenario, SimConfig, Trajectory,
};
use std::collections::BTreeMap;

const MU_S: f64 = 0.06;
const M: f64 = 2.0;
const G: f64 = 9.81;

fn run(integrator: Integrator) -> Trajectory {
    let model = model_dsl::parse_str(include_str!("../../models/omni3.chassis"))
        .expect("the omni3 model parses");
    let rt = Runtime::new(&model, &BTreeMap::new()).expect("the omni3 model has dynamics");
    let scenario = Scenario {
        drive: Drive::OpenLoop(vec![
            vec![(0.0, 0.0), (1.0, 0.8)],
            vec![(0.0, 0.5)],
            Vec::new(),
        ]),
        friction: rt.friction.clone(),
        initial: InitialState::default(),
    };
    let config = SimConfig {
        duration: 1.0,
        dt: 1e-3,
        integrator,
        locate_events: true,
    };
    simulate(&rt.plant, &scenario, &config).expect("the run settles every mode switch")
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
