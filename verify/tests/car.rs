//! The hand-written car (`verify::reference::car`) against closed forms: the
//! circle of a constant steering angle, the kinetic energy kept through a
//! steering manoeuvre, the speed where traction and friction balance, the
//! coast-down stop, stiction that holds while the front wheels steer, the
//! rim speeds of a rigid body, and Ackermann's front wheel angles.

use approx::assert_relative_eq;
use verify::reference::car::{
    effective_mass, front_wheel_angles, holding_limit, levers, rates, rim_speeds, steering_angle,
    step, turning_radius, yaw_rate, Input, Params, State,
};

fn run(p: &Params, s: &mut State, input: &Input, dt: f64, steps: usize) {
    for _ in 0..steps {
        step(p, s, input, dt);
    }
}

#[test]
fn constant_steering_coasts_on_the_circle_of_radius_l_over_tan_delta() {
    // No force, no friction, delta fixed: the longitudinal equation is
    // M v_dot = 0, so v stays v0 and phi = v0 tan(delta) t / L; P runs on the
    // circle of radius R = L / tan(delta) about (0, R):
    // x = R sin(phi), y = R (1 - cos(phi)).
    let p = Params::default().without_friction();
    let (v0, delta, dt) = (0.8, 0.35, 1e-3);
    let radius = turning_radius(&p, delta);
    assert_relative_eq!(radius, p.wheelbase / delta.tan());
    let mut s: State = [0.0, 0.0, 0.0, v0];
    for n in 1..=3000 {
        step(&p, &mut s, &Input::constant([0.0; 2], delta), dt);
        let phi = v0 * delta.tan() / p.wheelbase * (n as f64 * dt);
        assert_eq!(s[3], v0, "speed at step {n}");
        assert_relative_eq!(s[2], phi, epsilon = 1e-12);
        assert_relative_eq!(s[0], radius * phi.sin(), epsilon = 1e-12);
        assert_relative_eq!(s[1], radius * (1.0 - phi.cos()), epsilon = 1e-12);
    }
}

/// `delta(t)` of a manoeuvre: into a left turn, held, across to the right,
/// back to straight, as piecewise-linear knots `(t, delta)`.
const MANOEUVRE: [(f64, f64); 5] = [(0.0, 0.0), (0.5, 0.5), (1.0, 0.5), (2.0, -0.4), (2.5, 0.0)];

fn manoeuvre_angle(t: f64) -> f64 {
    let i = MANOEUVRE
        .windows(2)
        .position(|k| t <= k[1].0)
        .unwrap_or(MANOEUVRE.len() - 2);
    let ((t0, d0), (t1, d1)) = (MANOEUVRE[i], MANOEUVRE[i + 1]);
    d0 + (d1 - d0) * (t - t0) / (t1 - t0)
}

/// Runs the first `steps` steps of `dt` of the manoeuvre (knots on step
/// ends) from `v0`: the state, and the largest relative change of
/// `v^2 (m + J tan^2(delta)/L^2)` on the way.
fn manoeuvre(p: &Params, v0: f64, dt: f64, steps: usize) -> (State, f64) {
    let invariant = |v: f64, delta: f64| v * v * effective_mass(p, delta);
    let start = invariant(v0, 0.0);
    let mut s: State = [0.0, 0.0, 0.0, v0];
    let mut worst: f64 = 0.0;
    for n in 0..steps {
        let (a, b) = (
            manoeuvre_angle(n as f64 * dt),
            manoeuvre_angle((n + 1) as f64 * dt),
        );
        let input = Input {
            forces_start: [0.0; 2],
            forces_end: [0.0; 2],
            delta_start: a,
            delta_end: b,
        };
        step(p, &mut s, &input, dt);
        worst = worst.max((invariant(s[3], b) / start - 1.0).abs());
    }
    (s, worst)
}

/// The largest drift of the invariant over the whole manoeuvre.
fn manoeuvre_drift(p: &Params, v0: f64, dt: f64) -> f64 {
    manoeuvre(p, v0, dt, (MANOEUVRE[4].0 / dt).round() as usize).1
}

#[test]
fn steering_without_force_keeps_the_kinetic_energy() {
    // No force, no friction: the constraints do no work, so
    // T = 1/2 v^2 (m + J tan^2(delta)/L^2) is constant and the car slows
    // into the turn to v0 sqrt(m / (m + J tan^2(delta)/L^2)) (conventions.md).
    let p = Params::default().without_friction();
    let v0 = 1.0;
    assert!(manoeuvre_drift(&p, v0, 1e-3) < 1e-10);
    // RK4's fourth order through the steering knots: halving the step
    // divides the drift by about 16.
    let (coarse, fine) = (
        manoeuvre_drift(&p, v0, 5e-2),
        manoeuvre_drift(&p, v0, 2.5e-2),
    );
    let ratio = coarse / fine;
    assert!(
        (12.0..20.0).contains(&ratio),
        "drift {coarse:e} then {fine:e}"
    );
    // Held at delta = 0.5 from t = 0.5 s to 1 s, the speed is the closed form.
    let (s, _) = manoeuvre(&p, v0, 1e-3, 750);
    let slowed = v0 * (p.m / effective_mass(&p, 0.5)).sqrt();
    assert_relative_eq!(s[3], slowed, max_relative = 1e-10);
    assert!(slowed < 0.95 * v0, "the inertia must be felt: {slowed}");
}

#[test]
fn a_constant_force_settles_where_it_balances_friction() {
    // With mu_s = mu_k (no Stribeck term) both wheels' frictions are
    // F_k + mu_v v_i at v_i = v k_i, so at a constant delta the net
    // generalised force sum_i k_i (F - F_k - mu_v v k_i) vanishes at
    // v* = 2 (F - F_k) / (mu_v (k_R^2 + k_L^2)) = (F - F_k) / (mu_v (1 + w^2 tan^2(delta)/L^2)).
    let p = Params {
        mu_s: 0.03,
        ..Params::default()
    };
    let (force, delta): (f64, f64) = (0.6, 0.3);
    let f_k = p.mu_k * p.normal;
    let turn = p.half_track * delta.tan() / p.wheelbase;
    let settled = (force - f_k) / (p.mu_v * (1.0 + turn * turn));
    let mut s: State = [0.0; 4];
    // The time constant is M / (mu_v (k_R^2 + k_L^2)), about 2.5 s: 40 s is 16 of them.
    run(&p, &mut s, &Input::constant([force; 2], delta), 1e-2, 4000);
    assert_relative_eq!(s[3], settled, max_relative = 1e-6);
    let net = rates(&p, &s, delta, 0.0, [force; 2])[3];
    assert!(net.abs() < 1e-6, "still accelerating at {net}");
    // With the Stribeck term of the model file's mu_s the balance moves by
    // (F_s - F_k) exp(-c_s v_i) on each wheel, under 1e-8 N at this speed.
    let mut t: State = [0.0; 4];
    let stribeck = Params::default();
    run(
        &stribeck,
        &mut t,
        &Input::constant([force; 2], delta),
        1e-2,
        4000,
    );
    assert_relative_eq!(t[3], settled, max_relative = 1e-6);
}

#[test]
fn coasting_down_stops_at_the_closed_form_time_and_stays() {
    // Straight ahead, no force, mu_s = mu_k: m v_dot = -2 (F_k + mu_v v), so
    // the car stops at t* = m / (2 mu_v) ln(1 + mu_v v0 / F_k) after
    // x* = m v0 / (2 mu_v) - F_k t* / mu_v, and stiction holds it there.
    let p = Params {
        mu_s: 0.03,
        ..Params::default()
    };
    let (v0, dt) = (0.5, 1e-3);
    let f_k = p.mu_k * p.normal;
    let t_stop = p.m / (2.0 * p.mu_v) * (1.0 + p.mu_v * v0 / f_k).ln();
    let x_stop = p.m * v0 / (2.0 * p.mu_v) - f_k * t_stop / p.mu_v;
    let coast = Input::constant([0.0; 2], 0.0);
    let whole = (t_stop / dt).floor() as usize;
    let mut s: State = [0.0, 0.0, 0.0, v0];
    run(&p, &mut s, &coast, dt, whole);
    step(&p, &mut s, &coast, t_stop - whole as f64 * dt - 1e-7);
    assert!(s[3] > 0.0, "still rolling just before t*: {s:?}");
    step(&p, &mut s, &coast, 2e-7);
    assert_eq!(s[3], 0.0, "stopped just after t*");
    assert_relative_eq!(s[0], x_stop, epsilon = 1e-9);
    let stopped = s;
    run(&p, &mut s, &coast, dt, 1000);
    assert_eq!(s, stopped);
}

#[test]
fn stiction_holds_the_car_while_its_front_wheels_steer() {
    // At rest, the wheels hold any generalised traction up to
    // F_s (|k_R| + |k_L|) = 2 F_s while |w tan(delta)/L| < 1: a push of 90 %
    // of it moves nothing, however the front wheels turn; 110 % moves it.
    let p = Params::default();
    let f_s = p.mu_s * p.normal;
    assert_relative_eq!(holding_limit(&p, 0.4), 2.0 * f_s);
    let mut s: State = [0.2, -0.1, 0.3, 0.0];
    let at_rest = s;
    for n in 0..200 {
        let a = 0.5 * (n as f64 * 0.05).sin();
        let b = 0.5 * ((n + 1) as f64 * 0.05).sin();
        let input = Input {
            forces_start: [0.9 * f_s; 2],
            forces_end: [0.9 * f_s; 2],
            delta_start: a,
            delta_end: b,
        };
        step(&p, &mut s, &input, 1e-2);
        assert_eq!(s, at_rest, "moved at step {n}");
    }
    // Pushed unevenly: the right wheel's 1.5 F_s and the left's 0.3 F_s
    // straight ahead sum to 1.8 F_s, still held; the limit is the sum.
    step(
        &p,
        &mut s,
        &Input::constant([1.5 * f_s, 0.3 * f_s], 0.0),
        1e-2,
    );
    assert_eq!(s, at_rest);
    step(&p, &mut s, &Input::constant([1.1 * f_s; 2], 0.2), 1e-2);
    assert!(s[3] > 0.0, "breaks away beyond the limit: {s:?}");
}

#[test]
fn breakaway_is_located_inside_the_step() {
    // A force ramping from 0 to 4 F_s per wheel over one step (s its
    // fraction) pushes with Q = 8 F_s s straight ahead and crosses the
    // holding limit 2 F_s at s = 1/4; with c_s = 0 and mu_v = 0 each wheel's
    // friction is F_s from there on, so m v_dot = 2 (4 F_s s - F_s) and
    // v(dt) = (2 F_s dt / m) [2 s^2 - s] from 1/4 to 1 = 9/4 F_s dt / m.
    let p = Params {
        mu_v: 0.0,
        c_s: 0.0,
        ..Params::default()
    };
    let f_s = p.mu_s * p.normal;
    let dt = 1e-3;
    let mut s: State = [0.0; 4];
    let ramp = Input {
        forces_start: [0.0; 2],
        forces_end: [4.0 * f_s; 2],
        delta_start: 0.0,
        delta_end: 0.0,
    };
    step(&p, &mut s, &ramp, dt);
    assert_relative_eq!(s[3], 2.25 * f_s * dt / p.m, max_relative = 1e-9);
}

#[test]
fn rim_speeds_are_the_contact_points_of_a_turning_rigid_body() {
    // A body point at (0, y) moves at v - phi_dot y along X: the right wheel
    // (y = -w) at v + w phi_dot, the left (y = w) at v - w phi_dot, with
    // phi_dot = v tan(delta) / L; the right wheel, outside a left turn,
    // rolls on the circle R + w at the same yaw rate.
    let p = Params::default();
    for (v, delta) in [(0.7, 0.3), (-0.4, -0.6), (1.2, 0.0)] {
        let omega = yaw_rate(&p, v, delta);
        let [right, left] = rim_speeds(&p, v, delta);
        assert_relative_eq!(right, v + p.half_track * omega, epsilon = 1e-15);
        assert_relative_eq!(left, v - p.half_track * omega, epsilon = 1e-15);
        if delta != 0.0 {
            let radius = turning_radius(&p, delta);
            assert_relative_eq!(right, omega * (radius + p.half_track), epsilon = 1e-14);
        }
        assert_eq!(levers(&p, delta).map(|k| k * v), [right, left]);
    }
}

#[test]
fn ackermann_front_wheels_of_the_model_file_meet_on_the_rear_axle_line() {
    // Each front wheel of models/car.chassis at (L, -+w) points square to
    // the line from the centre of rotation (0, R): its heading
    // beta + alpha - pi/2 is atan(L / (R +- w)); the right wheel's angle
    // gives delta back.
    let p = Params::default();
    for delta in [-0.7, -0.2, 0.05, 0.4, 0.9] {
        let radius = turning_radius(&p, delta);
        let [right, left] = front_wheel_angles(&p, delta);
        let heading_right = right + (-std::f64::consts::FRAC_PI_6) - std::f64::consts::FRAC_PI_2;
        let heading_left = left + std::f64::consts::FRAC_PI_6 - std::f64::consts::FRAC_PI_2;
        assert_relative_eq!(
            heading_right.tan(),
            p.wheelbase / (radius + p.half_track),
            epsilon = 1e-12
        );
        assert_relative_eq!(
            heading_left.tan(),
            p.wheelbase / (radius - p.half_track),
            epsilon = 1e-12
        );
        assert_relative_eq!(steering_angle(&p, right), delta, epsilon = 1e-12);
    }
    // Straight ahead is beta = pi/2 - alpha for both.
    assert_eq!(
        front_wheel_angles(&p, 0.0),
        [
            2.0 * std::f64::consts::FRAC_PI_3,
            std::f64::consts::FRAC_PI_3
        ]
    );
}
