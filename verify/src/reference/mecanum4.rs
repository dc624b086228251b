//! A four-wheel mecanum robot on a square footprint: wheels at `(+-a, +-a)`,
//! every wheel driving along the robot's X axis, rollers at `-+pi/4`
//! (model file `models/mecanum4.chassis`: `front_left`, `front_right`,
//! `rear_left`, `rear_right` with `gamma = -pi/4, pi/4, pi/4, -pi/4`).
//! Coordinates `q = [x, y, phi, theta_front_left, theta_front_right,
//! theta_rear_left, theta_rear_right]`.
//!
//! Kinematics from Lynch & Park, "Modern Robotics" (2017), section 13.2.1,
//! eq. (13.10): with half wheelbase `l` and half track `w`,
//! `u = (1/r) [[-l-w, 1, -1], [l+w, 1, 1], [l+w, 1, -1], [-l-w, 1, 1]] [omega, v_x, v_y]`,
//! their wheels numbered front left, front right, rear right, rear left, and
//! their roller angle (the free sliding direction against the driving one)
//! `-pi/4, pi/4, -pi/4, pi/4` in that order, the same sign as the model
//! file's `gamma` (front left `-pi/4` in both). Forward kinematics is its
//! pseudo-inverse, eq. (13.11). The constraint matrix is written separately
//! from the Swedish-wheel rolling row of Campion et al. (`conventions.md`).

use nalgebra::{SMatrix, SVector, Vector3, Vector4};

use super::frame::{rotation, to_robot_frame};

/// The mecanum robot's coordinates, `[x, y, phi, theta_front_left,
/// theta_front_right, theta_rear_left, theta_rear_right]`.
pub type Coordinates = SVector<f64, 7>;

/// Geometry of the mecanum robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Wheel radius `r` [m].
    pub r: f64,
    /// Half wheelbase = half track `a` [m] (Lynch & Park's `l = w = a`).
    pub a: f64,
}

impl Default for Params {
    /// The model file's `r = 0.05`, `a = 0.2`.
    fn default() -> Self {
        Params { r: 0.05, a: 0.2 }
    }
}

/// Lynch & Park's row of each of our wheels (front left, front right, rear
/// left, rear right): their rows are front left, front right, rear right,
/// rear left.
const LYNCH_PARK_ROW: [usize; 4] = [0, 1, 3, 2];

/// The model file's `[alpha, beta, gamma]` of each wheel, declaration order.
const MOUNTS: [[f64; 3]; 4] = {
    use std::f64::consts::FRAC_PI_4 as Q;
    [
        [Q, Q, -Q],
        [-Q, 3.0 * Q, Q],
        [3.0 * Q, -Q, Q],
        [-3.0 * Q, 5.0 * Q, -Q],
    ]
};

/// `A(q)` with `A(q) q_dot = 0`: each Swedish wheel's rolling row
/// `[sin(a+b+g), -cos(a+b+g), -l cos(b+g)] R(phi)^-1 xi_dot - r cos(g) theta_dot = 0`
/// with `l = sqrt(2) a`; Swedish wheels have no sliding row.
pub fn constraint_matrix(p: &Params, q: &Coordinates) -> SMatrix<f64, 4, 7> {
    let l = 2f64.sqrt() * p.a;
    let rot_inv = rotation(q[2]).transpose();
    let mut a = SMatrix::<f64, 4, 7>::zeros();
    for (i, [alpha, beta, gamma]) in MOUNTS.iter().enumerate() {
        let (s, c) = (alpha + beta + gamma).sin_cos();
        let row = Vector3::new(s, -c, -l * (beta + gamma).cos()).transpose() * rot_inv;
        a.fixed_view_mut::<1, 3>(i, 0).copy_from(&row);
        a[(i, 3 + i)] = -p.r * gamma.cos();
    }
    a
}

/// Lynch & Park's `H(0)`, eq. (13.10), in our wheel order and with columns
/// reordered to the robot-frame velocity `[x_dot_L, y_dot_L, phi_dot]`:
/// wheel speeds `u = H xi_dot_L`.
pub fn wheel_map(p: &Params) -> SMatrix<f64, 4, 3> {
    let lw = 2.0 * p.a;
    // Their matrix, rows FL, FR, RR, RL, columns [omega, v_x, v_y].
    let theirs = [
        [-lw, 1.0, -1.0],
        [lw, 1.0, 1.0],
        [lw, 1.0, -1.0],
        [-lw, 1.0, 1.0],
    ];
    let mut h = SMatrix::<f64, 4, 3>::zeros();
    for (i, &row) in LYNCH_PARK_ROW.iter().enumerate() {
        let [omega, v_x, v_y] = theirs[row];
        h.set_row(i, &Vector3::new(v_x, v_y, omega).transpose());
    }
    h / p.r
}

/// Lynch & Park's `F = pinv(H(0))`, eq. (13.11), in our wheel order and
/// velocity order: `v_x = r/4 (u_1 + u_2 + u_3 + u_4)`,
/// `v_y = r/4 (-u_fl + u_fr + u_rl - u_rr)`,
/// `omega = r/(4 (l + w)) (-u_fl + u_fr - u_rl + u_rr)`.
/// The columns of `H` are orthogonal, so this is `(H^T H)^-1 H^T`; every
/// wheel has `|cos(gamma)| = 1/sqrt(2)`, so it is also the least-squares fit
/// in rim-speed units that `conventions.md` asks for.
fn body_velocity(p: &Params, u: &Vector4<f64>) -> Vector3<f64> {
    let q = p.r / 4.0;
    Vector3::new(
        q * (u[0] + u[1] + u[2] + u[3]),
        q * (-u[0] + u[1] + u[2] - u[3]),
        q / (2.0 * p.a) * (-u[0] + u[1] - u[2] + u[3]),
    )
}

/// `S(q)` with `q_dot = S(q) [x_dot_L, y_dot_L, phi_dot]`: four actuated
/// wheels for three degrees of mobility, so the input is the mobility
/// coordinates, taken as the robot-frame velocity (`Sigma = I`); the wheel
/// rows are `H`.
pub fn kinematic_model(p: &Params, q: &Coordinates) -> SMatrix<f64, 7, 3> {
    let mut s = SMatrix::<f64, 7, 3>::zeros();
    s.fixed_view_mut::<3, 3>(0, 0).copy_from(&rotation(q[2]));
    s.fixed_view_mut::<4, 3>(3, 0).copy_from(&wheel_map(p));
    s
}

/// Global velocity from the four wheel speeds: `R(phi) pinv(H) u`.
pub fn forward_kinematics(
    p: &Params,
    q: &Coordinates,
    wheel_speeds: &Vector4<f64>,
) -> Vector3<f64> {
    rotation(q[2]) * body_velocity(p, wheel_speeds)
}

/// Wheel speeds from a global velocity: `H R(phi)^-1 xi_dot`.
pub fn inverse_kinematics(p: &Params, q: &Coordinates, xi_dot: &Vector3<f64>) -> Vector4<f64> {
    wheel_map(p) * to_robot_frame(q[2], xi_dot)
}
