//! The internal PI loop of Fig. 1 and 4 on one wheel (`loop = wheels`):
//! saturation at the force limit, conditional integration, and the slide
//! along the limit (`chassis_sim::pi_loop`).

use crate::plant::{coulomb_viscous, moving, rk4, Cart};
use chassis_sim::{Control, Controller, Drive, Event, EventKind, Measured, Ramp, Robot, Stepper};

/// A setpoint far above what the limit lets the wheel reach at once.
///
/// With `m = 1 kg`, Coulomb friction `F_k = 1 N` (no viscous term) and the
/// limit `L = 5 N`, a saturated wheel accelerates at `A = (L - F_k) / m =
/// 4 m/s^2` from rest: `v = A t`. The command is `u = kp e + ki I` with
/// `e = w - v`, `kp = 2`, `ki = 20`, `w = 3 m/s`:
///
/// - at the start `u = kp w = 6 > L`: saturated, and integrating `e > 0`
///   would push it further, so the integrator holds and `I` stays exactly 0
///   (it would be `w t - A t^2 / 2` without anti-windup);
/// - `u = kp (w - A t)` reaches `L` at `v_1 = w - L / kp = 0.5`,
///   `t_1 = 0.125 s`. There holding brings `u` inside the limit
///   (`d_hold = -kp A < 0`) and integrating takes it straight back over
///   (`d_int = -kp A + ki e = -8 + 50 > 0`): the wheel slides along the
///   limit. Its force stays `L`, so `v = A t` goes on, and `I` takes the
///   share of `e` that keeps `u = L`: `ki I_dot = kp A`, so
///   `I = (kp A / ki) (t - t_1)`;
/// - the slide ends where integrating alone no longer lifts `u`,
///   `d_int = 0`: `e = kp A / ki = 0.4`, at `v_2 = 2.6`, `t_2 = 0.65 s`, and
///   the loop turns linear there (desaturates, the integrator released).
///
/// The step, 3 ms, puts both switches inside a step.
#[test]
fn a_large_setpoint_saturates_holds_the_integrator_and_slides_along_the_limit() {
    let (kp, ki, limit, w, accel) = (2.0, 20.0, 5.0, 3.0, 4.0);
    let (t_1, t_2) = (0.125, 0.65);
    let robot = Robot {
        plant: Cart { m: 1.0, r: 0.05 },
        friction: Some([coulomb_viscous(0.1, 0.0, 10.0)]),
        controller: Some(Controller::new(
            Measured::Wheels,
            1,
            [[kp], [ki]],
            limit,
            [[1.0]],
        )),
    };
    // The loop reads no open-loop force.
    let drive = Drive {
        inputs: Ramp {
            start: [0.0],
            end: [0.0],
            duration: 1.0,
        },
        control: Control::Setpoint([w]),
    };
    let mut run = Stepper::new(robot, drive, moving(0.0), rk4(3e-3));
    let mut events: Vec<Event> = Vec::new();
    let mut advance = |run: &mut Stepper<_, _, _, 1, 1, 1, 0>, t: f64| {
        run.advance_to(t, &mut |e| events.push(e))
            .expect("the loop steps")
    };
    let state = run.state();
    assert_eq!((state.pi.sat, state.pi.hold), ([1], [true]));
    for t in [0.03, 0.06, 0.09, 0.12] {
        advance(&mut run, t);
        let (o, s) = (run.observe(), run.state());
        assert!((o.eta[0] - accel * t).abs() <= 1e-13, "v({t})");
        assert_eq!(o.force[0], limit, "the force is clamped to the limit");
        assert!((o.command[0] - kp * (w - accel * t)).abs() <= 1e-12);
        assert!(o.command[0] > limit);
        assert_eq!(s.integral[0].to_bits(), 0.0f64.to_bits(), "no windup");
        assert_eq!((s.pi.sat, s.pi.hold, s.pi.slide), ([1], [true], [false]));
    }
    for t in [0.2, 0.3, 0.4, 0.5, 0.6] {
        advance(&mut run, t);
        let (o, s) = (run.observe(), run.state());
        assert!((o.eta[0] - accel * t).abs() <= 1e-12, "v({t})");
        assert_eq!(o.force[0], limit);
        assert!(
            (o.command[0] - limit).abs() <= 1e-12,
            "u({t}) = {}",
            o.command[0]
        );
        let integral = kp * accel / ki * (t - t_1);
        assert!((s.integral[0] - integral).abs() <= 1e-12, "I({t})");
        assert_eq!((s.pi.sat, s.pi.slide), ([1], [true]));
    }
    advance(&mut run, 0.8);
    let s = run.state();
    assert_eq!((s.pi.sat, s.pi.hold, s.pi.slide), ([0], [false], [false]));
    let o = run.observe();
    assert!(o.command[0] < limit);
    assert_eq!(o.force[0], o.command[0], "linear: the force is the command");

    let at = |t: f64| -> Vec<EventKind> {
        let mut kinds: Vec<_> = events
            .iter()
            .filter(|e| (e.t - t).abs() <= 1e-12)
            .map(|e| e.kind)
            .collect();
        kinds.sort_by_key(|k| *k as u8);
        kinds
    };
    assert_eq!(at(t_1), [EventKind::Slide], "{events:?}");
    assert_eq!(
        at(t_2),
        [
            EventKind::Desaturate,
            EventKind::Release,
            EventKind::EndSlide
        ],
        "{events:?}"
    );
    assert_eq!(events.len(), 4, "{events:?}");
}
