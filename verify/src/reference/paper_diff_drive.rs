//! The differential-drive robot of the seed paper, written out from the
//! paper's own equations: constraints (6), (12), (13), kinematics (14)-(19),
//! dynamics (21), (24) and friction (25)-(29), with the readings of
//! `conventions.md` where the paper is inconsistent (the sign of the Stribeck
//! term in (28), `|F_e|` in (27) and (29)).
//!
//! Model file `models/paper_diff_drive.chassis`: `right` then `left`, both
//! fixed, radius `r`, half axle `b`. Coordinates
//! `q = [x, y, phi, theta_right, theta_left]` (paper eq. 1).

use nalgebra::{SMatrix, Vector2, Vector3, Vector5};

use super::frame::{rotation, to_robot_frame};

/// Geometry, body and friction of the paper's robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Wheel radius `r` [m].
    pub r: f64,
    /// Half the axle length `b` [m]: each wheel is `b` from the reference point.
    pub b: f64,
    /// Mass `m` [kg].
    pub m: f64,
    /// Moment of inertia `J` about the reference point [kg m^2].
    pub inertia: f64,
    /// Normal force on each wheel `F_N` [N] (eq. 25 writes `F_N = m g`).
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
    /// The model file's values: `r = 0.02`, `b = 0.05` (chosen there) and the
    /// paper's section 3: `m = 0.5`, `J = 5e-4`, `mu_k = mu_s = 0.05`,
    /// `mu_v = 0.1`, `c_s = 20`, `F_N = m g` per wheel with `g = 9.81`.
    fn default() -> Self {
        let m = 0.5;
        Params {
            r: 0.02,
            b: 0.05,
            m,
            inertia: 5e-4,
            normal: m * 9.81,
            mu_k: 0.05,
            mu_s: 0.05,
            mu_v: 0.1,
            c_s: 20.0,
        }
    }
}

/// The paper's eq. (13) verbatim: the shared sliding row (6), then the right
/// and the left wheel's rolling rows (12), acting on `q_dot`.
pub fn eq13(p: &Params, q: &Vector5<f64>) -> SMatrix<f64, 3, 5> {
    let (s, c) = q[2].sin_cos();
    SMatrix::<f64, 3, 5>::from_row_slice(&[
        -s, c, 0.0, 0.0, 0.0, //
        c, s, p.b, -p.r, 0.0, //
        c, s, -p.b, 0.0, -p.r,
    ])
}

/// `A(q)` with `A(q) q_dot = 0`: each wheel's rolling row (12), then its
/// sliding row (6), right wheel first. This is eq. (13) with the sliding row
/// written once per wheel, as `conventions.md` orders the rows.
pub fn constraint_matrix(p: &Params, q: &Vector5<f64>) -> SMatrix<f64, 4, 5> {
    let (s, c) = q[2].sin_cos();
    SMatrix::<f64, 4, 5>::from_row_slice(&[
        c, s, p.b, -p.r, 0.0, //
        -s, c, 0.0, 0.0, 0.0, //
        c, s, -p.b, 0.0, -p.r, //
        -s, c, 0.0, 0.0, 0.0,
    ])
}

/// `S(q)` of eq. (19): `q_dot = S(q) [omega_R, omega_L]`, the input being the
/// wheels' angular speeds.
pub fn kinematic_model(p: &Params, q: &Vector5<f64>) -> SMatrix<f64, 5, 2> {
    let (s, c) = q[2].sin_cos();
    let half_r = p.r / 2.0;
    let turn = p.r / (2.0 * p.b);
    SMatrix::<f64, 5, 2>::from_row_slice(&[
        half_r * c,
        half_r * c,
        half_r * s,
        half_r * s,
        turn,
        -turn,
        1.0,
        0.0,
        0.0,
        1.0,
    ])
}

/// Global velocity `[x_dot, y_dot, phi_dot]` from the wheel speeds
/// `[omega_R, omega_L]`: eq. (18) substituted into eq. (14).
pub fn forward_kinematics(
    p: &Params,
    q: &Vector5<f64>,
    wheel_speeds: &Vector2<f64>,
) -> Vector3<f64> {
    let v = p.r * (wheel_speeds[0] + wheel_speeds[1]) / 2.0;
    let omega = p.r * (wheel_speeds[0] - wheel_speeds[1]) / (2.0 * p.b);
    rotation(q[2]) * Vector3::new(v, 0.0, omega)
}

/// Wheel speeds `[omega_R, omega_L]` from a global velocity: the rolling
/// rows (12), `r omega_R = v + b omega`, `r omega_L = v - b omega` with
/// `v = cos(phi) x_dot + sin(phi) y_dot` (any lateral part is ignored, as the
/// rolling rows do).
pub fn inverse_kinematics(p: &Params, q: &Vector5<f64>, xi_dot: &Vector3<f64>) -> Vector2<f64> {
    let local = to_robot_frame(q[2], xi_dot);
    let [right, left] = rim_speeds(p, local[0], local[2]);
    Vector2::new(right / p.r, left / p.r)
}

/// Rim speeds `[v_R, v_L] = [v + b omega, v - b omega]`, eq. (15), (17)
/// solved for the wheels.
pub fn rim_speeds(p: &Params, v: f64, omega: f64) -> [f64; 2] {
    [v + p.b * omega, v - p.b * omega]
}

/// `[v_dot, omega_dot]` of eq. (21), (24) for the net forces along the
/// wheels' rolling directions `[F_R, F_L]` (traction minus friction).
pub fn dynamics(p: &Params, forces: [f64; 2]) -> [f64; 2] {
    let [right, left] = forces;
    [(right + left) / p.m, p.b * (right - left) / p.inertia]
}

/// Coulomb force magnitude `F_k = mu_k F_N` (eq. 25).
pub fn kinetic_force(p: &Params) -> f64 {
    p.mu_k * p.normal
}

/// Breakaway force magnitude `F_s = mu_s F_N` (eq. 27).
pub fn breakaway_force(p: &Params) -> f64 {
    p.mu_s * p.normal
}

/// Magnitude of the Coulomb and Stribeck part of eq. (28),
/// `F_k + (F_s - F_k) exp(-c_s |v|)`: `F_s` at rest, decaying to `F_k`.
pub fn stribeck_magnitude(p: &Params, v: f64) -> f64 {
    let f_k = kinetic_force(p);
    f_k + (breakaway_force(p) - f_k) * (-p.c_s * v.abs()).exp()
}

/// Friction of a moving wheel, eq. (28) with the sign of `v` on the Coulomb
/// and Stribeck terms (conventions' reading of Fig. 5 d):
/// `sgn(v) (F_k + (F_s - F_k) exp(-c_s |v|)) + mu_v v`.
pub fn sliding_friction(p: &Params, v: f64) -> f64 {
    v.signum() * stribeck_magnitude(p, v) + p.mu_v * v
}

/// Friction of a wheel at rest under the excitation `F_e`, eq. (27): it
/// balances `F_e` while `|F_e| <= F_s`, and is `F_s sgn(F_e)` beyond.
pub fn stuck_friction(p: &Params, excitation: f64) -> f64 {
    let f_s = breakaway_force(p);
    if excitation.abs() <= f_s {
        excitation
    } else {
        f_s * excitation.signum()
    }
}

/// The general friction model, eq. (29): (27) at rest, (28) in motion.
pub fn friction(p: &Params, v: f64, excitation: f64) -> f64 {
    if v == 0.0 {
        stuck_friction(p, excitation)
    } else {
        sliding_friction(p, v)
    }
}
