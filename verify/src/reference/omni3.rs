//! A three-wheel omnidirectional robot: Swedish wheels with 90-degree
//! rollers (`gamma = 0`) at distance `L` from the centre, at angles 0,
//! 2 pi/3, 4 pi/3, each driving along the clockwise tangent (model file
//! `models/omni3.chassis`, wheels `one`, `two`, `three`, `beta = 0`).
//! Coordinates `q = [x, y, phi, theta_one, theta_two, theta_three]`.
//!
//! Kinematics from Lynch & Park, "Modern Robotics" (2017), section 13.2.1,
//! eq. (13.5): a wheel at `(x_i, y_i)` driving along angle `b_i` (their
//! `beta_i`) with roller angle `g_i` has
//! `u_i = [x_i sin(b_i + g_i) - y_i cos(b_i + g_i), cos(b_i + g_i), sin(b_i + g_i)]
//! . [omega, v_x, v_y] / (r cos g_i)`; here `g_i = 0` and the clockwise
//! tangent of wheel `i` at angle `a_i` is `b_i = a_i - pi/2`, which gives
//! `u_i = (-L omega + sin(a_i) v_x - cos(a_i) v_y) / r` (same as their eq. 13.6
//! for wheels placed a quarter turn further round). The constraint matrix is
//! written separately from the Swedish-wheel rolling row of Campion et al.
//! (`conventions.md`), so that `A S = 0` checks one source against the other.

use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};

use super::frame::{rotation, to_robot_frame};

/// Geometry of the omnidirectional robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Wheel radius `r` [m].
    pub r: f64,
    /// Distance `L` of each wheel from the centre [m].
    pub l: f64,
}

impl Default for Params {
    /// The model file's `r = 0.03`, `L = 0.15`.
    fn default() -> Self {
        Params { r: 0.03, l: 0.15 }
    }
}

/// The mount angles `alpha` of wheels `one`, `two`, `three`.
const ALPHA: [f64; 3] = [
    0.0,
    2.0 * std::f64::consts::FRAC_PI_3,
    4.0 * std::f64::consts::FRAC_PI_3,
];

/// `A(q)` with `A(q) q_dot = 0`: each Swedish wheel's rolling row
/// `[sin(a+b+g), -cos(a+b+g), -l cos(b+g)] R(phi)^-1 xi_dot - r cos(g) theta_dot = 0`
/// with `b = g = 0`; Swedish wheels have no sliding row (their free rollers
/// take up the lateral motion).
pub fn constraint_matrix(p: &Params, q: &Vector6<f64>) -> SMatrix<f64, 3, 6> {
    let mut body = Matrix3::zeros();
    for (i, alpha) in ALPHA.iter().enumerate() {
        let (s, c) = alpha.sin_cos();
        body.set_row(i, &Vector3::new(s, -c, -p.l).transpose());
    }
    let mut a = SMatrix::<f64, 3, 6>::zeros();
    a.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(body * rotation(q[2]).transpose()));
    for i in 0..3 {
        a[(i, 3 + i)] = -p.r;
    }
    a
}

/// Lynch & Park's `H(0)` for this robot, columns reordered to the
/// robot-frame velocity `[x_dot_L, y_dot_L, phi_dot]`: wheel speeds
/// `u = H xi_dot_L`.
pub fn wheel_map(p: &Params) -> Matrix3<f64> {
    let h = 3f64.sqrt() / 2.0;
    Matrix3::new(
        0.0, -1.0, -p.l, //
        h, 0.5, -p.l, //
        -h, 0.5, -p.l,
    ) / p.r
}

/// `H^-1` in closed form: the columns of `H` are orthogonal, with squared
/// norms `3/2`, `3/2`, `3 L^2` (times `1/r^2`), so
/// `v_x = r (u_2 - u_3) / sqrt(3)`, `v_y = r (-2 u_1 + u_2 + u_3) / 3`,
/// `omega = -r (u_1 + u_2 + u_3) / (3 L)`.
fn body_velocity(p: &Params, u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        p.r * (u[1] - u[2]) / 3f64.sqrt(),
        p.r * (-2.0 * u[0] + u[1] + u[2]) / 3.0,
        -p.r * (u[0] + u[1] + u[2]) / (3.0 * p.l),
    )
}

/// `S(q)` with `q_dot = S(q) [theta_dot_one, theta_dot_two, theta_dot_three]`:
/// three actuated wheels for three degrees of mobility, so the input is the
/// wheel speeds.
pub fn kinematic_model(p: &Params, q: &Vector6<f64>) -> SMatrix<f64, 6, 3> {
    let mut s = SMatrix::<f64, 6, 3>::zeros();
    let rot = rotation(q[2]);
    for j in 0..3 {
        let column = rot * body_velocity(p, &Vector3::ith(j, 1.0));
        s.fixed_view_mut::<3, 1>(0, j).copy_from(&column);
        s[(3 + j, j)] = 1.0;
    }
    s
}

/// Global velocity from the three wheel speeds: `R(phi) H^-1 u`.
pub fn forward_kinematics(
    p: &Params,
    q: &Vector6<f64>,
    wheel_speeds: &Vector3<f64>,
) -> Vector3<f64> {
    rotation(q[2]) * body_velocity(p, wheel_speeds)
}

/// Wheel speeds from a global velocity: `H R(phi)^-1 xi_dot`.
pub fn inverse_kinematics(p: &Params, q: &Vector6<f64>, xi_dot: &Vector3<f64>) -> Vector3<f64> {
    wheel_map(p) * to_robot_frame(q[2], xi_dot)
}
