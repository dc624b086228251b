//! The hand-written step of the paper robot's closed-loop model with
//! friction: kinematics (19), dynamics (21), (24), friction (25)-(29) with
//! stick/slip events located in time, and the internal PI loop of Fig. 1, 4.
//! It is the yardstick generated code is raced against, so it allocates
//! nothing and works on fixed-size arrays.
//!
//! # Modes
//!
//! Each wheel is stuck (rim speed exactly 0) or slipping in a direction
//! `d = +-1`. With net wheel forces `N_i = F_i - F_fr,i`, eq. (21), (24)
//! give the rim accelerations `a_R = v_dot + b omega_dot`,
//! `a_L = v_dot - b omega_dot` as `a_R = A N_R + B N_L`, `a_L = B N_R + A N_L`
//! with `A = 1/m + b^2/J`, `B = 1/m - b^2/J`.
//!
//! - both slipping: `F_fr,i = d_i (F_k + (F_s - F_k) exp(-c_s |v_i|)) + mu_v v_i`;
//! - one stuck: the stuck wheel's friction is whatever keeps `a = 0` there,
//!   `N_stuck = -(B/A) N_other`; the robot pivots about the stuck wheel's
//!   contact with `a_other = 4 b^2 N_other / (J + m b^2)` (inertia `J + m b^2`
//!   about the pivot, lever `2 b`);
//! - both stuck: nothing moves, the friction equals the traction force.
//!
//! A stuck wheel stays stuck while its holding friction satisfies
//! `|F_fr| <= F_s` (eq. 27 with `|F_e|`). The stuck forces of two wheels are
//! solved together: at every mode switch all stick/slip assignments of the
//! wheels at rest are tried, most stuck first, and the first consistent one
//! is taken (stuck wheels within `F_s`, wheels leaving rest accelerating in
//! their direction of slip).
//!
//! # Step
//!
//! One classical RK4 step over `dt`. Each mode has guards: a slipping
//! wheel's `d v_i`, a stuck wheel's `F_s - |F_fr,i|`. When a guard is
//! negative at the end of the step, its crossing is located by the Illinois
//! method on the sub-step size `h` (each trial an RK4 step of size `h` from
//! the step's start, to `1e-12 dt`); the earliest crossing is taken, the
//! mode switched there (a stopping wheel's rim speed set to exactly 0) and
//! the rest of the step integrated the same way, with at most
//! [`MAX_EVENTS`] switches per step.
//!
//! # Control loop
//!
//! `loop = body`: `F = kp_v e_v + ki_v I_v`, `tau = kp_w e_w + ki_w I_w`,
//! `F_R = F/2 + tau/(2b)`, `F_L = F/2 - tau/(2b)`, each clamped to
//! `[-force_limit, force_limit]`. Anti-windup by conditional integration: a
//! channel's integrator holds while some wheel force is saturated and that
//! channel's error would push it further into saturation.

use super::paper_diff_drive::{self as robot, breakaway_force, stribeck_magnitude};

/// The most mode switches located inside one step; the rest of a step
/// beyond them is integrated in the last mode.
pub const MAX_EVENTS: usize = 8;

/// The robot and its internal control loop.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Geometry, body and friction.
    pub robot: robot::Params,
    /// Proportional gains `[kp_v, kp_omega]`, N/(m/s) and N m/(rad/s).
    pub kp: [f64; 2],
    /// Integral gains `[ki_v, ki_omega]`, N/m and N m/rad.
    pub ki: [f64; 2],
    /// Saturation of each wheel's traction force [N].
    pub force_limit: f64,
}

impl Default for Params {
    /// The model file `models/paper_diff_drive.chassis`: the robot of
    /// [`robot::Params::default`], `kp = [10, 0.01]`, `ki = [50, 0.05]`,
    /// `force_limit = 1.0`.
    fn default() -> Self {
        Params {
            robot: robot::Params::default(),
            kp: [10.0, 0.01],
            ki: [50.0, 0.05],
            force_limit: 1.0,
        }
    }
}

/// The state of the closed-loop model.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Global position [m] and heading [rad] of the reference point.
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// See `x`.
    pub phi: f64,
    /// Forward speed `v` [m/s].
    pub v: f64,
    /// Turning rate `omega` [rad/s].
    pub omega: f64,
    /// Rolling angle of the right wheel [rad].
    pub theta_right: f64,
    /// Rolling angle of the left wheel [rad].
    pub theta_left: f64,
    /// Whether the right wheel is held by stiction (its rim speed is 0).
    pub stuck_right: bool,
    /// Whether the left wheel is held by stiction.
    pub stuck_left: bool,
    /// Integral of the speed error `e_v` [m].
    pub integral_v: f64,
    /// Integral of the turning-rate error `e_omega` [rad].
    pub integral_omega: f64,
}

impl Default for State {
    /// At rest at the origin, both wheels stuck, integrators empty.
    fn default() -> Self {
        State {
            x: 0.0,
            y: 0.0,
            phi: 0.0,
            v: 0.0,
            omega: 0.0,
            theta_right: 0.0,
            theta_left: 0.0,
            stuck_right: true,
            stuck_left: true,
            integral_v: 0.0,
            integral_omega: 0.0,
        }
    }
}

/// What drives the robot during a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Input {
    /// Closed loop: the PI loop tracks these setpoints `v_w` [m/s], `omega_w` [rad/s].
    Setpoint {
        /// Desired forward speed.
        v: f64,
        /// Desired turning rate.
        omega: f64,
    },
    /// Open loop: these traction forces [N] act on the wheels as given
    /// (not saturated); the integrators hold.
    Forces {
        /// Right wheel traction force.
        right: f64,
        /// Left wheel traction force.
        left: f64,
    },
    /// Open loop: traction forces `[right, left]` [N] linear in time from
    /// `start` at the step's beginning to `end` at its end, so that a
    /// piecewise-linear force whose knots fall on step boundaries (the
    /// paper's trapezoid) is followed exactly; the integrators hold.
    Ramp {
        /// Forces at the start of the step.
        start: [f64; 2],
        /// Forces at the end of the step.
        end: [f64; 2],
    },
}

/// The forces along each wheel's rolling direction, `[right, left]` [N].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelForces {
    /// Traction force `F_i` after saturation.
    pub traction: [f64; 2],
    /// Friction `F_fr,i`: eq. (28) when slipping, the holding force when stuck.
    pub friction: [f64; 2],
}

/// One wheel's mode.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Wheel {
    Stuck,
    /// Slipping with the given direction `+-1`.
    Slipping(f64),
}

type Mode = [Wheel; 2];

/// The integrated vector: `[x, y, phi, v_R, v_L, theta_R, theta_L, I_v, I_omega]`,
/// rim speeds rather than `v, omega` so that a stuck wheel's speed is exactly 0.
type Vector = [f64; 9];

const RIM: usize = 3;
const THETA: usize = 5;
const INTEGRAL: usize = 7;

/// Advance `s` by `dt` seconds under `input`: one RK4 step with the stick/slip
/// events inside it located and handled (see the module docs). A `dt` that is
/// not positive and finite leaves `s` unchanged.
pub fn step(p: &Params, s: &mut State, input: &Input, dt: f64) {
    if !(dt > 0.0 && dt.is_finite()) {
        return;
    }
    let input = |tau: f64| instant(input, tau / dt);
    let mut y = load(p, s);
    let mut mode = resolve(p, at_rest(s, &y), &y, &input(0.0));
    let mut left = dt;
    let tolerance = 1e-12 * dt;
    for _ in 0..MAX_EVENTS {
        let now = dt - left;
        let end = rk4(p, &mode, &y, &input, now, left);
        let guard = guards(p, &mode, &end, &input(dt));
        if guard.iter().all(|&g| g >= 0.0) {
            y = end;
            left = 0.0;
            break;
        }
        let mut first = left;
        for (wheel, &g) in guard.iter().enumerate() {
            if g < 0.0 {
                let h = locate(
                    |h| {
                        let end = rk4(p, &mode, &y, &input, now, h);
                        guards(p, &mode, &end, &input(now + h))[wheel]
                    },
                    left,
                    g,
                    tolerance,
                );
                first = first.min(h);
            }
        }
        y = rk4(p, &mode, &y, &input, now, first);
        let guard = guards(p, &mode, &y, &input(now + first));
        let mut rest = [false; 2];
        for wheel in 0..2 {
            match mode[wheel] {
                Wheel::Stuck => rest[wheel] = true,
                Wheel::Slipping(_) if guard[wheel] <= 0.0 => {
                    y[RIM + wheel] = 0.0;
                    rest[wheel] = true;
                }
                Wheel::Slipping(_) => {}
            }
        }
        mode = resolve(p, rest, &y, &input(now + first));
        left -= first;
        if left <= tolerance {
            left = 0.0;
            break;
        }
    }
    if left > 0.0 {
        y = rk4(p, &mode, &y, &input, dt - left, left);
    }
    store(p, &y, &mode, s);
}

/// Traction and friction forces at the state `s` under `input` (a ramp at its
/// start), with the stick/slip mode `step` would start from.
pub fn wheel_forces(p: &Params, s: &State, input: &Input) -> WheelForces {
    let input = &instant(input, 0.0);
    let y = load(p, s);
    let mode = resolve(p, at_rest(s, &y), &y, input);
    let (traction, _) = traction(p, &y, input);
    let (_, friction) = accelerations(p, &mode, &y, traction);
    WheelForces { traction, friction }
}

fn load(p: &Params, s: &State) -> Vector {
    let [right, left] = robot::rim_speeds(&p.robot, s.v, s.omega);
    [
        s.x,
        s.y,
        s.phi,
        if s.stuck_right { 0.0 } else { right },
        if s.stuck_left { 0.0 } else { left },
        s.theta_right,
        s.theta_left,
        s.integral_v,
        s.integral_omega,
    ]
}

fn store(p: &Params, y: &Vector, mode: &Mode, s: &mut State) {
    let (v, omega) = body_velocity(p, y);
    *s = State {
        x: y[0],
        y: y[1],
        phi: y[2],
        v,
        omega,
        theta_right: y[THETA],
        theta_left: y[THETA + 1],
        stuck_right: mode[0] == Wheel::Stuck,
        stuck_left: mode[1] == Wheel::Stuck,
        integral_v: y[INTEGRAL],
        integral_omega: y[INTEGRAL + 1],
    };
}

/// The wheels whose mode must be decided afresh: stuck ones and any at
/// exactly zero rim speed.
fn at_rest(s: &State, y: &Vector) -> [bool; 2] {
    [
        s.stuck_right || y[RIM] == 0.0,
        s.stuck_left || y[RIM + 1] == 0.0,
    ]
}

/// `v = (v_R + v_L)/2`, `omega = (v_R - v_L)/(2b)`, eq. (15), (17).
fn body_velocity(p: &Params, y: &Vector) -> (f64, f64) {
    let (right, left) = (y[RIM], y[RIM + 1]);
    ((right + left) / 2.0, (right - left) / (2.0 * p.robot.b))
}

/// The input at the fraction `s` of the step: a ramp's forces there, any
/// other input as it is.
fn instant(input: &Input, s: f64) -> Input {
    match *input {
        Input::Ramp { start, end } => Input::Forces {
            right: start[0] + s * (end[0] - start[0]),
            left: start[1] + s * (end[1] - start[1]),
        },
        other => other,
    }
}

/// Traction forces (saturated in closed loop) and the integrators' rates;
/// a ramp counts with its starting forces (callers pass [`instant`]'s).
fn traction(p: &Params, y: &Vector, input: &Input) -> ([f64; 2], [f64; 2]) {
    match *input {
        Input::Forces { right, left } => ([right, left], [0.0, 0.0]),
        Input::Ramp { start, .. } => (start, [0.0, 0.0]),
        Input::Setpoint { v, omega } => {
            let (v_now, omega_now) = body_velocity(p, y);
            let error = [v - v_now, omega - omega_now];
            let force = p.kp[0] * error[0] + p.ki[0] * y[INTEGRAL];
            let torque = p.kp[1] * error[1] + p.ki[1] * y[INTEGRAL + 1];
            let axle = 2.0 * p.robot.b;
            let raw = [force / 2.0 + torque / axle, force / 2.0 - torque / axle];
            // How each wheel force moves with each channel: dF_i/dF, dF_i/dtau.
            let gain = [[1.0, 1.0], [1.0, -1.0]];
            let mut rate = error;
            for (channel, rate) in rate.iter_mut().enumerate() {
                let winds_up = (0..2).any(|i| {
                    raw[i].abs() > p.force_limit && raw[i] * gain[channel][i] * error[channel] > 0.0
                });
                if winds_up {
                    *rate = 0.0;
                }
            }
            let limit = p.force_limit;
            (
                [raw[0].clamp(-limit, limit), raw[1].clamp(-limit, limit)],
                rate,
            )
        }
    }
}

/// Rim accelerations `[a_R, a_L]` and friction forces `[F_fr,R, F_fr,L]` in
/// `mode` (see the module docs).
fn accelerations(p: &Params, mode: &Mode, y: &Vector, traction: [f64; 2]) -> ([f64; 2], [f64; 2]) {
    let r = &p.robot;
    let a = 1.0 / r.m + r.b * r.b / r.inertia;
    let b = 1.0 / r.m - r.b * r.b / r.inertia;
    let sliding = |wheel: usize, direction: f64| {
        let v = y[RIM + wheel];
        direction * stribeck_magnitude(r, v) + r.mu_v * v
    };
    match *mode {
        [Wheel::Slipping(dr), Wheel::Slipping(dl)] => {
            let friction = [sliding(0, dr), sliding(1, dl)];
            let net = [traction[0] - friction[0], traction[1] - friction[1]];
            ([a * net[0] + b * net[1], b * net[0] + a * net[1]], friction)
        }
        [Wheel::Stuck, Wheel::Slipping(dl)] => {
            let friction_left = sliding(1, dl);
            let net_left = traction[1] - friction_left;
            let net_right = -b / a * net_left;
            (
                [0.0, b * net_right + a * net_left],
                [traction[0] - net_right, friction_left],
            )
        }
        [Wheel::Slipping(dr), Wheel::Stuck] => {
            let friction_right = sliding(0, dr);
            let net_right = traction[0] - friction_right;
            let net_left = -b / a * net_right;
            (
                [a * net_right + b * net_left, 0.0],
                [friction_right, traction[1] - net_left],
            )
        }
        [Wheel::Stuck, Wheel::Stuck] => ([0.0, 0.0], traction),
    }
}

/// `y_dot` in `mode`: kinematics (19) from the rim speeds, dynamics (21),
/// (24) as rim accelerations, and the integrators.
fn derivative(p: &Params, mode: &Mode, y: &Vector, input: &Input) -> Vector {
    let (traction, rate) = traction(p, y, input);
    let (accel, _) = accelerations(p, mode, y, traction);
    let (v, omega) = body_velocity(p, y);
    let (s, c) = y[2].sin_cos();
    [
        v * c,
        v * s,
        omega,
        accel[0],
        accel[1],
        y[RIM] / p.robot.r,
        y[RIM + 1] / p.robot.r,
        rate[0],
        rate[1],
    ]
}

/// One classical RK4 step of size `h` from `y` at `tau` seconds into the
/// step, `input(tau)` giving the input at each stage's time.
fn rk4(
    p: &Params,
    mode: &Mode,
    y: &Vector,
    input: &impl Fn(f64) -> Input,
    tau: f64,
    h: f64,
) -> Vector {
    let along = |k: &Vector, scale: f64| -> Vector { std::array::from_fn(|i| y[i] + scale * k[i]) };
    let k1 = derivative(p, mode, y, &input(tau));
    let k2 = derivative(p, mode, &along(&k1, h / 2.0), &input(tau + h / 2.0));
    let k3 = derivative(p, mode, &along(&k2, h / 2.0), &input(tau + h / 2.0));
    let k4 = derivative(p, mode, &along(&k3, h), &input(tau + h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Each wheel's guard in `mode`: negative once the mode no longer holds.
fn guards(p: &Params, mode: &Mode, y: &Vector, input: &Input) -> [f64; 2] {
    let (traction, _) = traction(p, y, input);
    let (_, friction) = accelerations(p, mode, y, traction);
    let f_s = breakaway_force(&p.robot);
    std::array::from_fn(|wheel| match mode[wheel] {
        Wheel::Slipping(direction) => direction * y[RIM + wheel],
        Wheel::Stuck => f_s - friction[wheel].abs(),
    })
}

/// The sub-step size in `(0, end]` where `guard` crosses zero, given
/// `guard(end) = at_end < 0` and `guard(0) >= 0`: Illinois regula falsi,
/// returning the bracket's far side (where the guard has crossed) once the
/// bracket is narrower than `tolerance`.
pub(super) fn locate(guard: impl Fn(f64) -> f64, end: f64, at_end: f64, tolerance: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, end);
    let (mut g_lo, mut g_hi) = (guard(0.0).max(0.0), at_end);
    let mut side = 0;
    for _ in 0..100 {
        if hi - lo <= tolerance {
            break;
        }
        let mut h = if g_lo - g_hi > 0.0 {
            hi - g_hi * (hi - lo) / (g_hi - g_lo)
        } else {
            0.5 * (lo + hi)
        };
        if !(h > lo && h < hi) {
            h = 0.5 * (lo + hi);
        }
        let g = guard(h);
        if g < 0.0 {
            hi = h;
            g_hi = g;
            if side == -1 {
                g_lo /= 2.0;
            }
            side = -1;
        } else {
            lo = h;
            g_lo = g;
            if side == 1 {
                g_hi /= 2.0;
            }
            side = 1;
        }
    }
    hi
}

/// The consistent mode for wheels `rest` at rest (the others slip in the
/// direction of their rim speed): assignments with more stuck wheels first,
/// the first whose stuck wheels hold within `F_s` and whose wheels leaving
/// rest accelerate in their direction of slip. Should rounding leave none
/// consistent, wheels whose holding force exceeds `F_s` are released towards
/// it.
fn resolve(p: &Params, rest: [bool; 2], y: &Vector, input: &Input) -> Mode {
    const CHOICES: [Wheel; 3] = [Wheel::Stuck, Wheel::Slipping(1.0), Wheel::Slipping(-1.0)];
    let moving = |wheel: usize| Wheel::Slipping(if y[RIM + wheel] < 0.0 { -1.0 } else { 1.0 });
    let choices = |wheel: usize| -> ([Wheel; 3], usize) {
        if rest[wheel] {
            (CHOICES, 3)
        } else {
            ([moving(wheel); 3], 1)
        }
    };
    let (traction, _) = traction(p, y, input);
    let f_s = breakaway_force(&p.robot);
    let consistent = |mode: &Mode| {
        let (accel, friction) = accelerations(p, mode, y, traction);
        (0..2).all(|wheel| match mode[wheel] {
            Wheel::Stuck => friction[wheel].abs() <= f_s,
            Wheel::Slipping(direction) => !rest[wheel] || direction * accel[wheel] > 0.0,
        })
    };
    let ((right, n_right), (left, n_left)) = (choices(0), choices(1));
    let mut best: Option<(usize, Mode)> = None;
    for &r in &right[..n_right] {
        for &l in &left[..n_left] {
            let mode = [r, l];
            let stuck = mode.iter().filter(|w| **w == Wheel::Stuck).count();
            if consistent(&mode) && best.iter().all(|(most, _)| stuck > *most) {
                best = Some((stuck, mode));
            }
        }
    }
    best.map(|(_, mode)| mode).unwrap_or_else(|| {
        let all_stuck: Mode =
            std::array::from_fn(|w| if rest[w] { Wheel::Stuck } else { moving(w) });
        let (_, friction) = accelerations(p, &all_stuck, y, traction);
        std::array::from_fn(|w| match all_stuck[w] {
            Wheel::Stuck if friction[w].abs() > f_s => Wheel::Slipping(friction[w].signum()),
            other => other,
        })
    })
}
