//! The PI loop's sliding mode along the force limit, on the shipped
//! three-wheel omnidirectional model (`loop = wheels`, `kp = 5`, `ki = 20`,
//! `force_limit = 5 N`).
//!
//! From rest with a large rim-speed setpoint a wheel's command comes back
//! inside the limit while its integrator holds, and integrating would push
//! it straight back over: neither mode is consistent there. The exact
//! (Filippov) solution keeps the command on the limit with the integrator
//! integrating part of the error, until one of the two modes is consistent
//! again. Before this mode existed the run switched back and forth at one
//! instant and stopped with "the modes do not settle".

mod sim_support;

use model_dsl::runtime::Runtime;
use model_dsl::sim::{Drive, EventKind, Integrator, Trajectory};
use sim_support::simulate_shipped;
use std::collections::BTreeMap;

const OMNI3: &str = include_str!("../../models/omni3.chassis");

const LIMIT: f64 = 5.0;
const SETPOINT: [f64; 3] = [1.5, 0.0, -1.5];

fn run(integrator: Integrator, duration: f64) -> Trajectory {
    let model = model_dsl::parse_str(OMNI3).unwrap();
    let rt = Runtime::new(&model, &BTreeMap::new()).unwrap();
    let drive = Drive::ClosedLoop {
        setpoint: SETPOINT.to_vec(),
        controller: rt.controller.clone().unwrap(),
    };
    simulate_shipped(OMNI3, drive, duration, integrator).expect("every controller switch settles")
}

/// The `(start, end)` of each slide of `wheel`.
fn slides(traj: &Trajectory, wheel: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = None;
    for e in traj.events.iter().filter(|e| e.index == wheel) {
        match e.kind {
            EventKind::Slide => start = Some(e.t),
            EventKind::EndSlide => {
                out.push((start.take().expect("a slide ends after it began"), e.t))
            }
            _ => {}
        }
    }
    out
}

#[test]
fn a_wheel_slides_along_its_limit_with_the_command_on_it() {
    let traj = run(
        Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
        3.0,
    );
    let mut slid = 0;
    for wheel in 0..3 {
        for (start, end) in slides(&traj, wheel) {
            slid += 1;
            let inside: Vec<_> = traj
                .samples
                .iter()
                .filter(|s| s.t > start && s.t < end)
                .collect();
            assert!(
                !inside.is_empty(),
                "slide of {wheel} from {start} to {end} s"
            );
            for s in inside {
                // Saturated: the force is the limit itself.
                assert_eq!(s.force[wheel].abs(), LIMIT, "{s:?}");
                // Sliding: the command stays on the limit, neither winding
                // over it (integrating) nor falling back (holding).
                assert!(
                    (s.command[wheel].abs() - LIMIT).abs() < 1e-9,
                    "wheel {wheel} at t = {} s: command {}",
                    s.t,
                    s.command[wheel]
                );
            }
        }
    }
    assert!(slid >= 1, "no slide: {:?}", traj.events);
}

/// After its slides the loop settles on the setpoint, each moving wheel's
/// traction balancing its friction, `F_k + mu_v v` (eq. 25, 26) with
/// `F_k = mu_k m g / 3`; the wheel asked to stand still stays stuck with no
/// force at all.
#[test]
fn after_sliding_the_loop_reaches_its_setpoint() {
    let traj = run(
        Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
        10.0,
    );
    assert!(slides(&traj, 0).len() + slides(&traj, 2).len() >= 2);
    let last = traj.samples.last().unwrap();
    for (v, w) in last.rim_speed.iter().zip(SETPOINT) {
        assert!((v - w).abs() < 1e-6, "rim speeds {:?}", last.rim_speed);
    }
    let f_k = 0.05 * 2.0 * 9.81 / 3.0;
    for wheel in [0, 2] {
        let v = SETPOINT[wheel];
        let friction = f_k * v.signum() + 0.1 * v;
        assert!((last.force[wheel] - friction).abs() < 1e-6, "{last:?}");
    }
    assert!(last.stuck[1]);
    assert_eq!(last.force[1], 0.0);
}

#[test]
fn rk4_and_dormand_prince_slide_at_the_same_times() {
    let dopri = run(
        Integrator::DormandPrince {
            rtol: 1e-10,
            atol: 1e-12,
        },
        3.0,
    );
    let rk4 = run(Integrator::Rk4 { step: 1e-3 }, 3.0);
    for wheel in 0..3 {
        let (a, b) = (slides(&dopri, wheel), slides(&rk4, wheel));
        assert_eq!(a.len(), b.len(), "wheel {wheel}: {a:?} vs {b:?}");
        for ((s1, e1), (s2, e2)) in a.iter().zip(&b) {
            assert!(
                (s1 - s2).abs() < 1e-6 && (e1 - e2).abs() < 1e-6,
                "{a:?} vs {b:?}"
            );
        }
    }
}
