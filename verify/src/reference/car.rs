//! A rear-wheel-drive car as the bicycle-type model of the vehicle dynamics
//! literature, with the longitudinal dynamics of its body, its rotational
//! inertia included, and the friction of eq. (25)-(29) on its driven rear
//! wheels. Written from the textbooks, never from the derivation code: it is
//! the yardstick for the derived steered dynamics of `models/car.chassis`.
//!
//! # Kinematics
//!
//! Rajamani, *Vehicle Dynamics and Control* (2nd ed., 2012), section 2.2,
//! the kinematic bicycle model with the reference point at the rear axle
//! (`l_r = 0`, no slip at either axle): the two front wheels are lumped into
//! one at the wheelbase `L` ahead, steered by `delta` (0 straight ahead,
//! positive to the left), the reference point `P` (the rear axle's midpoint)
//! moves along the body's X axis at the forward speed `v`, and the
//! instantaneous centre of rotation lies on the rear axle line at
//! `R = L / tan(delta)` to the left of `P`:
//!
//! `x_dot = v cos(phi)`, `y_dot = v sin(phi)`, `phi_dot = v tan(delta) / L`.
//!
//! The rear wheels sit at `(0, -w)` (right) and `(0, +w)` (left), half the
//! track `w` from `P`. A point at `(0, y)` of the body moves at
//! `v e_x + phi_dot e_z x y e_y = (v - phi_dot y) e_x`, so the rim speeds are
//!
//! `v_right = v (1 + w tan(delta) / L)`, `v_left = v (1 - w tan(delta) / L)`:
//!
//! the `+` belongs to the right wheel, the outer one in a left turn
//! (`delta > 0`), which runs on the larger circle `R + w`.
//!
//! # Longitudinal dynamics
//!
//! Kane's dynamical equations `F_r + F_r* = 0` (Kane & Levinson, *Dynamics:
//! Theory and Applications*, 1985) with the one generalised speed `v`; the body has mass `m`, its centre
//! of mass at `P` (conventions.md) and the moment of inertia `J` about `P`;
//! wheels and steering are massless. With `k = tan(delta) / L`:
//!
//! - partial velocities: `dv_P/dv = e_x`, `d omega/dv = k`, and for rear wheel
//!   `i` the contact velocity's `(1 +- w k) e_x` (the factors above);
//! - accelerations: `a_P = v_dot e_x + v omega e_y`,
//!   `alpha = d/dt (v k) = k v_dot + v sec^2(delta) delta_dot / L`;
//! - generalised inertia force: `-(m a_P . e_x + J alpha k) =
//!   -((m + J k^2) v_dot + J k sec^2(delta) delta_dot v / L)`;
//! - generalised active force: each driven wheel's net force `F_i'` along
//!   `e_x` times its partial velocity; the front wheels' lateral forces and
//!   the rear wheels' lateral forces do no work (they act across their
//!   contacts' velocities) and drop out.
//!
//! Their sum is zero:
//!
//! `(m + J tan^2(delta)/L^2) v_dot + (J tan(delta) sec^2(delta)/L^2) delta_dot v
//!  = F_right' (1 + w tan(delta)/L) + F_left' (1 - w tan(delta)/L)`,
//!
//! with `F_i' = F_i - F_fr,i`. Its energy form is the check: the kinetic
//! energy `T = 1/2 (m + J tan^2(delta)/L^2) v^2` changes at the rate
//! `v (F_right' (1 + w k) + F_left' (1 - w k))`, the wheels' power, so with no
//! force and no friction `v^2 (m + J tan^2(delta)/L^2)` is constant through
//! any steering manoeuvre (conventions.md, "Dynamics of steered and castor
//! robots").
//!
//! # Friction
//!
//! Each driven wheel's friction is eq. (28) with the sign (conventions.md) at
//! its own rim speed `v_i`: `F_fr,i = sgn(v_i) (F_k + (F_s - F_k) exp(-c_s
//! |v_i|)) + mu_v v_i`. Both rim speeds are proportional to `v`, so the
//! wheels stop together. At rest the car stays put while some pair of holding
//! forces, each at most `F_s` (eq. 27), balances the wheels' push: while the
//! generalised traction `Q = F_right (1 + w k) + F_left (1 - w k)` satisfies
//! `|Q| <= F_s (|1 + w k| + |1 - w k|)`. Beyond it both wheels break away
//! together, each friction `F_s` against its motion, so the net generalised
//! force is continuous through the breakaway.
//!
//! # Relation to `models/car.chassis`
//!
//! The file's rear axle passes through `P` with half track `w`, and its front
//! wheels sit at `(sqrt(3) w, -+w)`: the wheelbase is `L = sqrt(3) w`. Each of
//! its front wheels points straight ahead at `beta = pi/2 - alpha`, so
//! `delta_right = beta_front_right - 2 pi/3` and
//! `delta_left = beta_front_left - pi/3` are the wheels' own steering angles.
//! Neither is the bicycle's `delta`: Ackermann's geometry puts the front
//! right wheel square to the line from the centre of rotation `(0, R)`, so
//! `tan(delta_right) = L / (R + w)` and `tan(delta_left) = L / (R - w)` with
//! `R = L / tan(delta)` ([`steering_angle`], [`front_wheel_angles`]). The two
//! agree to first order: `delta = delta_right + O(delta_right^2)`.
//!
//! `delta` must stay inside `(-pi/2, pi/2)`, where `tan(delta)` is finite.

use super::paper_step::locate;

/// Geometry, body and friction of the car.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Wheelbase `L` [m]: rear axle to front axle.
    pub wheelbase: f64,
    /// Half the rear track `w` [m]: each rear wheel is `w` from `P`.
    pub half_track: f64,
    /// Mass `m` [kg].
    pub m: f64,
    /// Moment of inertia `J` about the rear axle's midpoint `P` [kg m^2].
    pub inertia: f64,
    /// Normal force on each driven rear wheel `F_N` [N].
    pub normal: f64,
    /// Coulomb coefficient `mu_k` (eq. 25).
    pub mu_k: f64,
    /// Static coefficient `mu_s >= mu_k` (eq. 27).
    pub mu_s: f64,
    /// Viscous coefficient `mu_v` [N/(m/s)] (eq. 26).
    pub mu_v: f64,
    /// Stribeck decay `c_s` [1/(m/s)] (eq. 28).
    pub c_s: f64,
}

impl Default for Params {
    /// The model file's values: `w = 0.1`, `L = sqrt(3) w`, `m = 1`,
    /// `J = m (0.28^2 + (2 w)^2) / 12 + m (L/2)^2`, `F_N = m g / 4` with
    /// `g = 9.81`, `mu_k = 0.03`, `mu_s = 0.05`, `mu_v = 0.2`, `c_s = 20`.
    fn default() -> Self {
        let (w, m) = (0.1, 1.0);
        let wheelbase = 3f64.sqrt() * w;
        let (length, width) = (0.28, 2.0 * w);
        Params {
            wheelbase,
            half_track: w,
            m,
            inertia: m * (length * length + width * width) / 12.0 + m * (wheelbase / 2.0).powi(2),
            normal: m * 9.81 / 4.0,
            mu_k: 0.03,
            mu_s: 0.05,
            mu_v: 0.2,
            c_s: 20.0,
        }
    }
}

impl Params {
    /// The same car with no friction (every coefficient 0).
    pub fn without_friction(self) -> Params {
        Params {
            mu_k: 0.0,
            mu_s: 0.0,
            mu_v: 0.0,
            ..self
        }
    }
}

/// The state `[x, y, phi, v]`: the position [m] and heading [rad] of `P`
/// and its forward speed `v` [m/s].
pub type State = [f64; 4];

/// What acts during a step: the traction forces `[right, left]` [N] of the
/// rear wheels and the steering angle `delta` [rad], each linear in time
/// from its value at the step's start to its value at its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input {
    /// Traction forces at the start of the step.
    pub forces_start: [f64; 2],
    /// Traction forces at the end of the step.
    pub forces_end: [f64; 2],
    /// Steering angle at the start of the step.
    pub delta_start: f64,
    /// Steering angle at the end of the step.
    pub delta_end: f64,
}

impl Input {
    /// Forces and steering angle held over the step.
    pub fn constant(forces: [f64; 2], delta: f64) -> Input {
        Input {
            forces_start: forces,
            forces_end: forces,
            delta_start: delta,
            delta_end: delta,
        }
    }
}

/// `phi_dot = v tan(delta) / L`, the kinematic bicycle model's yaw rate.
pub fn yaw_rate(p: &Params, v: f64, delta: f64) -> f64 {
    v * delta.tan() / p.wheelbase
}

/// The radius `L / tan(delta)` of the circle `P` runs on at a constant
/// steering angle, positive to the left.
pub fn turning_radius(p: &Params, delta: f64) -> f64 {
    p.wheelbase / delta.tan()
}

/// The rear wheels' partial velocities `[1 + w tan(delta)/L, 1 - w
/// tan(delta)/L]`, `[right, left]`: rim speed per unit forward speed, and
/// the factor of each wheel's force in the generalised force.
pub fn levers(p: &Params, delta: f64) -> [f64; 2] {
    let turn = p.half_track * delta.tan() / p.wheelbase;
    [1.0 + turn, 1.0 - turn]
}

/// The rear wheels' rim speeds `[right, left]` = `v (1 +- w tan(delta)/L)`.
pub fn rim_speeds(p: &Params, v: f64, delta: f64) -> [f64; 2] {
    levers(p, delta).map(|k| v * k)
}

/// The mass the forward speed sees, `m + J tan^2(delta) / L^2`.
pub fn effective_mass(p: &Params, delta: f64) -> f64 {
    p.m + p.inertia * (delta.tan() / p.wheelbase).powi(2)
}

/// The kinetic energy `1/2 (m + J tan^2(delta)/L^2) v^2` [J].
pub fn kinetic_energy(p: &Params, v: f64, delta: f64) -> f64 {
    0.5 * effective_mass(p, delta) * v * v
}

/// Friction of a wheel rolling at the rim speed `v_rim != 0` in the
/// direction `direction = +-1` (its sign), eq. (28) with the sign:
/// `direction (F_k + (F_s - F_k) exp(-c_s |v|)) + mu_v v`.
fn rolling_friction(p: &Params, v_rim: f64, direction: f64) -> f64 {
    let (f_k, f_s) = (p.mu_k * p.normal, p.mu_s * p.normal);
    direction * (f_k + (f_s - f_k) * (-p.c_s * v_rim.abs()).exp()) + p.mu_v * v_rim
}

/// The friction `[right, left]` of the rear wheels rolling at the car's
/// forward speed `v != 0`, each eq. (28) at its own rim speed.
pub fn friction(p: &Params, v: f64, delta: f64) -> [f64; 2] {
    friction_rolling(p, v, delta, v.signum())
}

/// As [`friction`], with the car rolling in `direction` (`+-1`), which
/// fixes each wheel's sign even where its rim speed has reached 0.
fn friction_rolling(p: &Params, v: f64, delta: f64, direction: f64) -> [f64; 2] {
    levers(p, delta).map(|k| rolling_friction(p, v * k, direction * k.signum()))
}

/// The generalised force `sum_i F_i (1 +- w tan(delta)/L)` of forces
/// `[right, left]` along the rear wheels.
pub fn generalised_force(p: &Params, forces: [f64; 2], delta: f64) -> f64 {
    let [kr, kl] = levers(p, delta);
    forces[0] * kr + forces[1] * kl
}

/// The largest generalised traction stiction holds at rest,
/// `F_s (|1 + w k| + |1 - w k|)`: each wheel holds at most `F_s` (eq. 27).
pub fn holding_limit(p: &Params, delta: f64) -> f64 {
    let [kr, kl] = levers(p, delta);
    p.mu_s * p.normal * (kr.abs() + kl.abs())
}

/// `v_dot` from the longitudinal equation for the net generalised force
/// `q` (traction minus friction).
fn acceleration(p: &Params, v: f64, delta: f64, delta_dot: f64, q: f64) -> f64 {
    let (tan, l) = (delta.tan(), p.wheelbase);
    let coupling = p.inertia * tan * (1.0 + tan * tan) / (l * l);
    (q - coupling * delta_dot * v) / effective_mass(p, delta)
}

/// Whether the car rolls (and which way) or stands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Motion {
    /// Rolling with the sign `+-1` of `v`.
    Rolling(f64),
    /// At rest, held by stiction.
    Rest,
}

/// `[x_dot, y_dot, phi_dot, v_dot]` at `state` for the steering angle
/// `delta`, its rate `delta_dot` [rad/s] and the traction forces `forces`
/// `[right, left]` [N]: the kinematics and the longitudinal equation of the
/// module docs. At `v = 0` the car stays at rest (`v_dot = 0`) while
/// stiction holds it ([`holding_limit`]) and accelerates from rest with the
/// frictions at `F_s` beyond it.
pub fn rates(p: &Params, state: &State, delta: f64, delta_dot: f64, forces: [f64; 2]) -> [f64; 4] {
    let motion = motion_at(p, state[3], delta, forces);
    rates_in(p, motion, state, delta, delta_dot, forces)
}

fn motion_at(p: &Params, v: f64, delta: f64, forces: [f64; 2]) -> Motion {
    if v != 0.0 {
        return Motion::Rolling(v.signum());
    }
    let q = generalised_force(p, forces, delta);
    if q.abs() <= holding_limit(p, delta) {
        Motion::Rest
    } else {
        Motion::Rolling(q.signum())
    }
}

fn rates_in(
    p: &Params,
    motion: Motion,
    state: &State,
    delta: f64,
    delta_dot: f64,
    forces: [f64; 2],
) -> [f64; 4] {
    let direction = match motion {
        Motion::Rest => return [0.0; 4],
        Motion::Rolling(direction) => direction,
    };
    let [_, _, phi, v] = *state;
    let f = friction_rolling(p, v, delta, direction);
    let net = [forces[0] - f[0], forces[1] - f[1]];
    let q = generalised_force(p, net, delta);
    [
        v * phi.cos(),
        v * phi.sin(),
        yaw_rate(p, v, delta),
        acceleration(p, v, delta, delta_dot, q),
    ]
}

/// The most stop and breakaway events located inside one step.
pub const MAX_EVENTS: usize = 8;

/// Advances `state` by `dt` seconds under `input`: classical RK4 with the
/// forces and the steering angle linear over the step (so the steering rate
/// is `(delta_end - delta_start) / dt` throughout). A rolling car whose `v`
/// reaches 0 inside the step stops there (located by regula falsi on the
/// sub-step size, as [`super::paper_step`] locates its events), and a
/// standing car breaks away where its traction first exceeds the holding
/// limit (looked for at the step's end: the traction must not cross the
/// limit and fall back inside one step); at most [`MAX_EVENTS`] such switches
/// per step. A `dt` that is not positive and finite leaves `state` unchanged.
pub fn step(p: &Params, state: &mut State, input: &Input, dt: f64) {
    if !(dt > 0.0 && dt.is_finite()) {
        return;
    }
    let delta_dot = (input.delta_end - input.delta_start) / dt;
    let at = |tau: f64| {
        let s = tau / dt;
        let force =
            |i: usize| input.forces_start[i] + s * (input.forces_end[i] - input.forces_start[i]);
        (
            input.delta_start + s * (input.delta_end - input.delta_start),
            [force(0), force(1)],
        )
    };
    let tolerance = 1e-12 * dt;
    let mut now = 0.0;
    for _ in 0..MAX_EVENTS {
        let left = dt - now;
        if left <= tolerance {
            return;
        }
        let (delta, forces) = at(now);
        match motion_at(p, state[3], delta, forces) {
            Motion::Rolling(direction) => {
                let motion = Motion::Rolling(direction);
                let end = rk4(p, motion, state, &at, delta_dot, now, left);
                if direction * end[3] >= 0.0 {
                    *state = end;
                    return;
                }
                let guard = |h: f64| direction * rk4(p, motion, state, &at, delta_dot, now, h)[3];
                let h = locate(guard, left, direction * end[3], tolerance);
                *state = rk4(p, motion, state, &at, delta_dot, now, h);
                state[3] = 0.0;
                now += h;
            }
            Motion::Rest => {
                let slack = |tau: f64| {
                    let (delta, forces) = at(tau);
                    holding_limit(p, delta) - generalised_force(p, forces, delta).abs()
                };
                let at_end = slack(dt);
                if at_end >= 0.0 {
                    return;
                }
                now += locate(|h| slack(now + h), left, at_end, tolerance);
            }
        }
    }
    let (delta, forces) = at(now);
    let motion = motion_at(p, state[3], delta, forces);
    *state = rk4(p, motion, state, &at, delta_dot, now, dt - now);
}

/// One classical RK4 step of size `h` from `state` at `tau` seconds into the
/// step, in `motion`, with `at(t)` the steering angle and forces at `t`.
fn rk4(
    p: &Params,
    motion: Motion,
    state: &State,
    at: &impl Fn(f64) -> (f64, [f64; 2]),
    delta_dot: f64,
    tau: f64,
    h: f64,
) -> State {
    let rate = |s: &State, t: f64| {
        let (delta, forces) = at(t);
        rates_in(p, motion, s, delta, delta_dot, forces)
    };
    let along =
        |k: &[f64; 4], scale: f64| -> State { std::array::from_fn(|i| state[i] + scale * k[i]) };
    let k1 = rate(state, tau);
    let k2 = rate(&along(&k1, h / 2.0), tau + h / 2.0);
    let k3 = rate(&along(&k2, h / 2.0), tau + h / 2.0);
    let k4 = rate(&along(&k3, h), tau + h);
    std::array::from_fn(|i| state[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The bicycle's `delta` from the front right wheel's angle
/// `beta_front_right` of `models/car.chassis`: with its own steering angle
/// `delta_right = beta_front_right - 2 pi/3` and `tan(delta_right) = L / (R +
/// w)`, `tan(delta) = L / R = L tan(delta_right) / (L - w tan(delta_right))`.
pub fn steering_angle(p: &Params, beta_front_right: f64) -> f64 {
    let own = beta_front_right - 2.0 * std::f64::consts::FRAC_PI_3;
    let (s, c) = own.sin_cos();
    (p.wheelbase * s).atan2(p.wheelbase * c - p.half_track * s)
}

/// The front wheels' angles `[beta_front_right, beta_front_left]` of
/// `models/car.chassis` for the bicycle's `delta`: each wheel square to the
/// line from the centre of rotation `(0, R)`, `R = L / tan(delta)`, so
/// `tan(delta_right) = L / (R + w)`, `tan(delta_left) = L / (R - w)`
/// (Ackermann), and `beta = delta_wheel + pi/2 - alpha` with
/// `alpha = -+pi/6`.
pub fn front_wheel_angles(p: &Params, delta: f64) -> [f64; 2] {
    let (s, c) = delta.sin_cos();
    let (l, w) = (p.wheelbase, p.half_track);
    let right = (l * s).atan2(l * c + w * s);
    let left = (l * s).atan2(l * c - w * s);
    [
        right + 2.0 * std::f64::consts::FRAC_PI_3,
        left + std::f64::consts::FRAC_PI_3,
    ]
}

/// The rates `[beta_front_right_dot, beta_front_left_dot]` of the front
/// wheels' angles ([`front_wheel_angles`]) while the bicycle's angle moves
/// at `delta_dot`: from `tan(delta_wheel) = L tan(delta) / (L +- w
/// tan(delta))`, `d delta_wheel / d delta = L^2 / ((L cos(delta) +- w
/// sin(delta))^2 + L^2 sin^2(delta))` (`+` the right wheel, `-` the left).
pub fn front_wheel_rates(p: &Params, delta: f64, delta_dot: f64) -> [f64; 2] {
    let (s, c) = delta.sin_cos();
    let (l, w) = (p.wheelbase, p.half_track);
    let rate = |side: f64| {
        let across = l * c + side * w * s;
        l * l / (across * across + (l * s).powi(2)) * delta_dot
    };
    [rate(1.0), rate(-1.0)]
}
