//! The hand-written step of the paper robot against closed forms: coast-down
//! stop time and distance, stiction that holds exactly, the pivot about a
//! stuck wheel, and the closed loop's steady state on the paper's circle.

use approx::assert_relative_eq;
use verify::reference::paper_diff_drive as robot;
use verify::reference::paper_step::{step, wheel_forces, Input, Params, State};

/// Coulomb force per wheel, `mu_k m g` with the paper's values [N].
const F_K: f64 = 0.05 * 0.5 * 9.81;
const NO_FORCE: Input = Input::Forces {
    right: 0.0,
    left: 0.0,
};

fn rolling_at(v: f64, omega: f64) -> State {
    State {
        v,
        omega,
        stuck_right: false,
        stuck_left: false,
        ..State::default()
    }
}

fn run(p: &Params, s: &mut State, input: &Input, dt: f64, steps: usize) {
    for _ in 0..steps {
        step(p, s, input, dt);
    }
}

#[test]
fn coast_down_stops_at_the_closed_form_time_and_place() {
    // Both wheels at v0, no force: m v_dot = -2 (F_k + mu_v v), so the robot
    // stops at t* = m/(2 mu_v) ln(1 + mu_v v0 / F_k) after
    // x* = m v0 / (2 mu_v) - F_k t* / mu_v.
    let p = Params::default();
    let (m, mu_v, v0) = (0.5, 0.1, 0.5);
    let t_stop = m / (2.0 * mu_v) * (1.0 + mu_v * v0 / F_K).ln();
    let x_stop = m * v0 / (2.0 * mu_v) - F_K * t_stop / mu_v;
    let dt = 1e-3;
    let whole = (t_stop / dt).floor() as usize;
    let mut s = rolling_at(v0, 0.0);
    run(&p, &mut s, &NO_FORCE, dt, whole);
    step(&p, &mut s, &NO_FORCE, t_stop - whole as f64 * dt - 1e-7);
    assert!(
        !s.stuck_right && !s.stuck_left && s.v > 0.0,
        "still rolling just before t*: {s:?}"
    );
    step(&p, &mut s, &NO_FORCE, 2e-7);
    assert!(s.stuck_right && s.stuck_left, "stuck just after t*: {s:?}");
    assert_eq!((s.v, s.omega), (0.0, 0.0));
    assert_relative_eq!(s.x, x_stop, epsilon = 1e-9);
    assert_eq!((s.y, s.phi), (0.0, 0.0));
    // Held by stiction, it stays exactly where it stopped.
    let stopped = s.clone();
    run(&p, &mut s, &NO_FORCE, dt, 1000);
    assert_eq!(s, stopped);
}

#[test]
fn a_stop_inside_one_long_step_is_located_without_drift() {
    // The same coast-down in a single 1 s step: the stop at t* = 0.46 s is
    // found inside it and nothing moves afterwards.
    let p = Params::default();
    let t_stop = 0.5 / 0.2 * (1.0 + 0.1 * 0.5 / F_K).ln();
    let x_stop = 0.5 * 0.5 / 0.2 - F_K * t_stop / 0.1;
    let mut s = rolling_at(0.5, 0.0);
    step(&p, &mut s, &NO_FORCE, 1.0);
    assert!(s.stuck_right && s.stuck_left);
    assert_eq!((s.v, s.omega), (0.0, 0.0));
    // The truncation error of one RK4 sub-step of 0.46 s on this decay is
    // about 1e-5 m; carrying the same friction on past the stop to 1 s would
    // end at x = -0.019 m instead.
    assert_relative_eq!(s.x, x_stop, epsilon = 5e-5);
}

#[test]
fn a_force_below_breakaway_moves_nothing() {
    let p = Params::default();
    let mut s = State::default();
    let push = Input::Forces {
        right: 0.2,
        left: -0.15,
    };
    run(&p, &mut s, &push, 1e-3, 2000);
    assert_eq!(s, State::default());
    let forces = wheel_forces(&p, &s, &push);
    assert_eq!(forces.friction, forces.traction);
}

#[test]
fn equal_forces_above_breakaway_follow_the_closed_form_speed() {
    // Both wheels at F = 0.3 N > F_s: m v_dot = 2 (F - F_k - mu_v v), so
    // v(t) = (F - F_k)/mu_v (1 - exp(-2 mu_v t / m)), straight ahead.
    let p = Params::default();
    let mut s = State::default();
    let force = 0.3;
    run(
        &p,
        &mut s,
        &Input::Forces {
            right: force,
            left: force,
        },
        1e-3,
        1000,
    );
    let v = (force - F_K) / 0.1 * (1.0 - f64::exp(-2.0 * 0.1 * 1.0 / 0.5));
    assert_relative_eq!(s.v, v, max_relative = 1e-9);
    assert_eq!((s.omega, s.phi, s.y), (0.0, 0.0, 0.0));
    assert!(!s.stuck_right && !s.stuck_left);
}

#[test]
fn one_driven_wheel_pivots_about_the_stuck_one() {
    // Right wheel pushed at 0.5 N, left unpushed: the left wheel's holding
    // force 3/7 of the right's net force stays below F_s, so the robot turns
    // about the left contact point with inertia J + m b^2 and lever 2b:
    // v_R_dot = 4 b^2 (F_R - F_k - mu_v v_R) / (J + m b^2).
    let p = Params::default();
    let b = 0.05;
    let mut s = State::default();
    let push = Input::Forces {
        right: 0.5,
        left: 0.0,
    };
    for _ in 0..500 {
        step(&p, &mut s, &push, 1e-3);
        assert!(s.stuck_left && !s.stuck_right);
        assert_eq!(s.theta_left, 0.0);
        // The left contact point, at (0, b) in the robot frame, stays put.
        assert_relative_eq!(s.x - b * s.phi.sin(), 0.0, epsilon = 1e-12);
        assert_relative_eq!(s.y + b * s.phi.cos(), b, epsilon = 1e-12);
    }
    let rate = 4.0 * b * b * 0.1 / (5e-4 + 0.5 * b * b);
    let v_right = (0.5 - F_K) / 0.1 * (1.0 - f64::exp(-rate * 0.5));
    let [rim_right, rim_left] = robot::rim_speeds(&p.robot, s.v, s.omega);
    assert_relative_eq!(rim_right, v_right, max_relative = 1e-9);
    assert_relative_eq!(rim_left, 0.0, epsilon = 1e-15);
    let forces = wheel_forces(&p, &s, &push);
    let net_right = 0.5 - forces.friction[0];
    assert_relative_eq!(
        forces.friction[1],
        -3.0 / 7.0 * net_right,
        max_relative = 1e-9
    );
}

#[test]
fn breakaway_under_a_growing_integral_is_located_in_time() {
    // A small setpoint from rest: while stuck, e_v stays 0.01 and each
    // wheel's force F/2 = (kp e + ki e t)/2 grows until it reaches F_s at
    // t_b = (2 F_s - kp e) / (ki e) = 0.781 s.
    let p = Params::default();
    let e = 0.01;
    let t_break = (2.0 * F_K - 10.0 * e) / (50.0 * e);
    let creep = Input::Setpoint { v: e, omega: 0.0 };
    let dt = 1e-2;
    let whole = (t_break / dt).floor() as usize;
    let mut s = State::default();
    run(&p, &mut s, &creep, dt, whole);
    step(&p, &mut s, &creep, t_break - whole as f64 * dt - 1e-7);
    assert!(s.stuck_right && s.stuck_left);
    assert_eq!((s.x, s.v), (0.0, 0.0));
    assert_relative_eq!(s.integral_v, e * (t_break - 1e-7), max_relative = 1e-12);
    step(&p, &mut s, &creep, 2e-7);
    assert!(
        !s.stuck_right && !s.stuck_left,
        "moving just after t_b: {s:?}"
    );
    assert!(s.v > 0.0 && s.omega.abs() < 1e-15);
}

#[test]
fn closed_loop_reaches_the_papers_circle_with_traction_balancing_friction() {
    // v_w = 0.5 m/s, omega_w = 0.5 rad/s (paper section 3.2) from rest.
    let p = Params::default();
    let mut s = State::default();
    let circle = Input::Setpoint { v: 0.5, omega: 0.5 };
    run(&p, &mut s, &circle, 1e-3, 10_000);
    assert!((s.v - 0.5).abs() < 1e-6, "v = {}", s.v);
    assert!((s.omega - 0.5).abs() < 1e-6, "omega = {}", s.omega);
    assert!(!s.stuck_right && !s.stuck_left);
    // In steady state the PI output equals the friction at each rim speed
    // v +- b omega = 0.525, 0.475: F_k + mu_v v_i.
    let forces = wheel_forces(&p, &s, &circle);
    for (i, rim) in [0.525, 0.475].into_iter().enumerate() {
        assert_relative_eq!(forces.traction[i], F_K + 0.1 * rim, epsilon = 1e-6);
        assert_relative_eq!(forces.traction[i], forces.friction[i], epsilon = 1e-6);
        assert!(forces.traction[i].abs() < p.force_limit);
    }
}

#[test]
fn paper_open_loop_run_stops_and_stays_stopped() {
    // Section 3.1: a trapezoid force of 0.5 N peak on the right wheel, 10 %
    // less on the left, back to zero at 1.5 s; friction then stops the robot.
    let p = Params::default();
    let mut s = State::default();
    let dt = 1e-3;
    let trapezoid = |t: f64| 0.5 * (t / 0.25).min(1.0).min((1.5 - t) / 0.25).max(0.0);
    for k in 0..4000 {
        let f = trapezoid(k as f64 * dt);
        step(
            &p,
            &mut s,
            &Input::Forces {
                right: f,
                left: 0.9 * f,
            },
            dt,
        );
    }
    // The harder-pushed right wheel turned the robot counter-clockwise.
    assert!(s.theta_right > s.theta_left && s.theta_left > 0.0 && s.phi > 0.0);
    assert!(s.stuck_right && s.stuck_left);
    let stopped = s.clone();
    run(&p, &mut s, &NO_FORCE, dt, 1000);
    assert_eq!(s, stopped);
}

#[test]
fn a_step_that_is_not_positive_and_finite_changes_nothing() {
    let p = Params::default();
    let start = rolling_at(0.3, 0.1);
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let mut s = start.clone();
        step(&p, &mut s, &Input::Setpoint { v: 1.0, omega: 0.0 }, dt);
        assert_eq!(s, start);
    }
}
