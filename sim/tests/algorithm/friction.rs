//! The friction law of eq. (25)-(29) as the stepper runs it on one wheel:
//! a coast-down to rest, a hold below `F_s = mu_s N`, and a breakaway at it.

use crate::plant::{advance, cart, coulomb_viscous, only_event, open, open_loop, rk4};
use chassis_sim::{
    initial_state, step, EventKind, FrictionLaw, Initial, Ramp, State, StepInput, Stepper,
};

/// A constant force `f` (N) on the wheel.
fn constant(f: f64) -> Ramp<f64, 1> {
    Ramp {
        start: [f],
        end: [f],
        duration: 1.0,
    }
}

/// Coulomb friction alone: `m v_dot = -F_k` while `v > 0`, so
/// `v(t) = v0 - (F_k / m) t`, the stop at `t* = m v0 / F_k` and the
/// distance `x(t*) = v0 t* / 2`; unpushed, the wheel then sticks (it needs no
/// friction to stay, eq. 29) and holds still for good. RK4 is exact on a
/// linear decay, so the speed and the stop agree to rounding.
#[test]
fn coulomb_coast_down_decays_linearly_and_stops_at_m_v0_over_f_k() {
    // F_k = 0.3 * 10 = 3 N, so the deceleration is 1.5 m/s^2 and
    // t* = 1.2345 / 1.5 = 0.823 s, inside a step of 1 ms.
    let (m, v0) = (2.0, 1.2345);
    let law = coulomb_viscous(0.3, 0.0, 10.0);
    let f_k = 3.0;
    let t_stop = m * v0 / f_k;
    let mut run = open_loop(m, law, constant(0.0), v0, rk4(1e-3));
    let mut events = Vec::new();
    for j in 1..=8 {
        let t = 0.1 * j as f64;
        advance(&mut run, t, &mut events);
        let o = run.observe();
        assert!((o.eta[0] - (v0 - f_k / m * t)).abs() <= 1e-13, "v({t})");
        // Sliding forward: F_fr = F_k (eq. 28 with no Stribeck drop).
        assert_eq!(o.friction[0], f_k);
        assert!(!o.stuck[0]);
    }
    advance(&mut run, 2.0, &mut events);
    let t = only_event(&events, EventKind::Stick);
    assert!(
        (t - t_stop).abs() <= 1e-12,
        "stopped at {t} instead of t* = {t_stop}"
    );
    let o = run.observe();
    assert!(o.stuck[0]);
    assert_eq!(o.eta[0].to_bits(), 0.0f64.to_bits());
    assert!((o.pose[0] - v0 * t_stop / 2.0).abs() <= 1e-13);
    // The rolling angle is the distance over the radius.
    assert!((o.wheel_angle[0] - o.pose[0] / 0.05).abs() <= 1e-12);
}

/// Coulomb and viscous friction: `m v_dot = -(F_k + mu_v v)` while `v > 0`,
/// so with `a = mu_v / m` and `v_c = F_k / mu_v`
/// `v(t) = (v0 + v_c) exp(-a t) - v_c`, at rest at
/// `t* = ln(1 + v0 / v_c) / a`, having gone `x(t*) = (m v0 - F_k t*) / mu_v`
/// (the integral of `v`, with `exp(-a t*) = v_c / (v0 + v_c)`).
#[test]
fn viscous_coast_down_decays_exponentially_and_stops_at_the_closed_form_time() {
    // F_k = 0.05 * 10 = 0.5 N, mu_v = 0.8 N s/m: a = 0.8 1/s, v_c = 0.625 m/s,
    // t* = ln(4.2) / 0.8 = 1.7938 s.
    let (m, v0, mu_v) = (1.0, 2.0, 0.8);
    let law = coulomb_viscous(0.05, mu_v, 10.0);
    let f_k = 0.5;
    let (a, v_c) = (mu_v / m, f_k / mu_v);
    let t_stop = (1.0 + v0 / v_c).ln() / a;
    let mut run = open_loop(m, law, constant(0.0), v0, rk4(1e-3));
    let mut events = Vec::new();
    for j in 1..=17 {
        let t = 0.1 * j as f64;
        advance(&mut run, t, &mut events);
        let o = run.observe();
        let v = (v0 + v_c) * (-a * t).exp() - v_c;
        assert!(
            (o.eta[0] - v).abs() <= 1e-12,
            "v({t}) = {} vs {v}",
            o.eta[0]
        );
        assert!((o.friction[0] - (f_k + mu_v * v)).abs() <= 1e-12);
    }
    advance(&mut run, 3.0, &mut events);
    let t = only_event(&events, EventKind::Stick);
    assert!(
        (t - t_stop).abs() <= 1e-11,
        "stopped at {t} instead of t* = {t_stop}"
    );
    let o = run.observe();
    assert!(o.stuck[0]);
    assert_eq!(o.eta[0].to_bits(), 0.0f64.to_bits());
    assert!((o.pose[0] - (m * v0 - f_k * t_stop) / mu_v).abs() <= 1e-11);
}

/// A law with a Stribeck drop: `F_s = 0.3 * 10 = 3 N` holds, `F_k = 2 N`.
fn stribeck() -> FrictionLaw {
    FrictionLaw {
        mu_k: 0.2,
        mu_s: 0.3,
        mu_v: 0.1,
        c_s: 20.0,
        normal: 10.0,
    }
}

/// A wheel at rest pushed by a force that sweeps from `-0.97 F_s` to
/// `+0.97 F_s` stays stuck (eq. 27, 29: `|F_fr| <= F_s`) with static friction
/// equal to the push to the bit, and neither its speed nor its position
/// moves by a single bit over 10,000 steps: the stuck constraint is exact,
/// not a force balance that rounding would violate.
#[test]
fn a_wheel_pushed_below_mu_s_n_holds_with_exactly_zero_drift() {
    let law = stribeck();
    let f_max = 0.97 * law.f_s();
    let sweep = Ramp {
        start: [-f_max],
        end: [f_max],
        duration: 10.0,
    };
    let pose = [0.3, -0.2, 0.1];
    let at_rest = Initial {
        pose,
        eta: [0.0],
        angles: [],
    };
    let mut run = Stepper::new(cart(1.0, law), open(sweep), at_rest, rk4(1e-3));
    let mut events = Vec::new();
    for j in 1..=100 {
        run.advance_to(0.1 * j as f64, &mut |e| events.push(e))
            .expect("the held wheel steps");
        let o = run.observe();
        assert!(o.stuck[0], "at {}", o.t);
        assert_eq!(o.eta[0].to_bits(), 0.0f64.to_bits(), "at {}", o.t);
        assert_eq!(o.rim_speed[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(o.pose.map(f64::to_bits), pose.map(f64::to_bits));
        assert_eq!(o.wheel_angle[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(o.friction[0], o.force[0], "the hold is the push itself");
        assert!(o.force[0].abs() < law.f_s());
    }
    assert!(events.is_empty(), "{events:?}");
}

/// The same hold through the single [`step`] a generated `step` runs, each
/// step's force linear between knots of `0.97 F_s sin(t)`, both signs: the
/// state that comes back is the state that went in, bit for bit.
#[test]
fn single_steps_below_mu_s_n_leave_the_state_bit_for_bit() {
    let law = stribeck();
    let robot = cart(1.0, law);
    let push = |t: f64| [0.97 * law.f_s() * t.sin()];
    let dt = 1e-3;
    let first = StepInput::Forces {
        start: push(0.0),
        end: push(dt),
    };
    let initial = Initial {
        pose: [1.5, 0.25, -2.0],
        eta: [0.0],
        angles: [],
    };
    let mut s: State<f64, 1, 1, 1, 0> = initial_state(robot, first.drive(dt), initial);
    let start = s;
    assert!(s.stuck[0]);
    for j in 0..10_000 {
        let t = j as f64 * dt;
        let input = StepInput::Forces {
            start: push(t),
            end: push(t + dt),
        };
        step(robot, &mut s, input.drive(dt), dt).expect("the held wheel steps");
        assert_eq!(s, start, "step {j}");
        assert_eq!(s.eta[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(s.pose.map(f64::to_bits), start.pose.map(f64::to_bits));
    }
}

/// From rest under `F = k t`, the wheel is held by `F_fr = F` until
/// `|F| = F_s` (eq. 27, 29), at `t_b = mu_s N / k` whatever `mu_k`; the
/// breakaway event is located there. Without a Stribeck drop it then slides
/// with `m v_dot = k t - F_k - mu_v v = k tau - mu_v v` (`tau = t - t_b`,
/// `F_k = F_s = k t_b`), whose solution from rest is, with `a = mu_v / m`,
/// `v = k / (m a) (tau - (1 - exp(-a tau)) / a)` and
/// `x = k / (m a) (tau^2 / 2 - tau / a + (1 - exp(-a tau)) / a^2)`.
#[test]
fn a_force_ramp_breaks_the_wheel_away_at_mu_s_n_over_k() {
    let (m, k, duration) = (1.0, 3.0, 2.0);
    let ramp = Ramp {
        start: [0.0],
        end: [k * duration],
        duration,
    };
    // F_s = 0.25 * 8 = 2 N: t_b = 2/3 s for both laws, although the first's
    // kinetic friction is 1.2 N.
    let stribeck = FrictionLaw {
        mu_k: 0.15,
        mu_s: 0.25,
        mu_v: 0.5,
        c_s: 20.0,
        normal: 8.0,
    };
    let flat = coulomb_viscous(0.25, 0.5, 8.0);
    let t_b = 0.25 * 8.0 / k;
    for law in [stribeck, flat] {
        let mut run = open_loop(m, law, ramp, 0.0, rk4(1e-3));
        let mut events = Vec::new();
        advance(&mut run, 0.6, &mut events);
        let o = run.observe();
        assert!(o.stuck[0] && events.is_empty());
        assert_eq!(o.eta[0].to_bits(), 0.0f64.to_bits());
        assert_eq!(o.friction[0], o.force[0]);
        assert!((o.force[0] - k * 0.6).abs() <= 1e-15);
        advance(&mut run, duration, &mut events);
        let t = only_event(&events, EventKind::Breakaway);
        assert!(
            (t - t_b).abs() <= 1e-13,
            "broke away at {t} instead of {t_b}"
        );
        assert!(!run.observe().stuck[0]);
    }
    let mut run = open_loop(m, flat, ramp, 0.0, rk4(1e-3));
    let mut events = Vec::new();
    let a = 0.5 / m;
    for j in 7..=20 {
        let t = 0.1 * j as f64;
        advance(&mut run, t, &mut events);
        let tau = t - t_b;
        let decay = (1.0 - (-a * tau).exp()) / a;
        let v = k / (m * a) * (tau - decay);
        let x = k / (m * a) * (tau * tau / 2.0 - tau / a + decay / a);
        let o = run.observe();
        assert!(
            (o.eta[0] - v).abs() <= 1e-12,
            "v({t}) = {} vs {v}",
            o.eta[0]
        );
        assert!(
            (o.pose[0] - x).abs() <= 1e-12,
            "x({t}) = {} vs {x}",
            o.pose[0]
        );
    }
}
