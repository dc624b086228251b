//! The velocity motion model of Thrun, Burgard & Fox, *Probabilistic
//! Robotics* (MIT Press 2005), written out from the book for the paper's
//! differential drive: the exact motion over `dt` at constant forward speed
//! `v` and turning rate `omega` (Table 5.3, eq. 5.9, without the final
//! rotation `gamma`, as the EKF of section 7.4 drops it), and its Jacobians
//! `G_t` by the pose (eq. 7.8) and `V_t` by the controls `(v, omega)`
//! (eq. 7.11, Table 7.2 line 4-5).
//!
//! The paper's robot is driven by its wheel speeds, so the controls are
//! `v = r (omega_R + omega_L) / 2` and `omega = r (omega_R - omega_L) / (2 b)`
//! (paper eq. 15-18), and `dG/d(omega_R, omega_L) = V_t d(v, omega)/d(omega_R,
//! omega_L)`; the wheels' rolling angles advance by `omega_i dt`. The model
//! divides by `omega`: it is defined for `omega != 0` only.

use super::paper_diff_drive::Params;
use nalgebra::{Matrix2, Matrix3, Matrix3x2, SMatrix, Vector2, Vector3, Vector5};

/// The pose after `dt` at constant `(v, omega)`, eq. (5.9) without `gamma`.
pub fn motion(pose: &Vector3<f64>, v: f64, omega: f64, dt: f64) -> Vector3<f64> {
    let (theta, ratio) = (pose[2], v / omega);
    let turned = theta + omega * dt;
    Vector3::new(
        pose[0] - ratio * theta.sin() + ratio * turned.sin(),
        pose[1] + ratio * theta.cos() - ratio * turned.cos(),
        turned,
    )
}

/// `G_t`, the Jacobian of [`motion`] by the pose (eq. 7.8).
pub fn jacobian_pose(pose: &Vector3<f64>, v: f64, omega: f64, dt: f64) -> Matrix3<f64> {
    let (theta, ratio) = (pose[2], v / omega);
    let turned = theta + omega * dt;
    Matrix3::new(
        1.0,
        0.0,
        -ratio * theta.cos() + ratio * turned.cos(),
        0.0,
        1.0,
        -ratio * theta.sin() + ratio * turned.sin(),
        0.0,
        0.0,
        1.0,
    )
}

/// `V_t`, the Jacobian of [`motion`] by the controls `(v, omega)` (eq. 7.11).
pub fn jacobian_controls(pose: &Vector3<f64>, v: f64, omega: f64, dt: f64) -> Matrix3x2<f64> {
    let theta = pose[2];
    let turned = theta + omega * dt;
    let (s0, c0, s1, c1) = (theta.sin(), theta.cos(), turned.sin(), turned.cos());
    Matrix3x2::new(
        (-s0 + s1) / omega,
        v * (s0 - s1) / (omega * omega) + v * c1 * dt / omega,
        (c0 - c1) / omega,
        -v * (c0 - c1) / (omega * omega) + v * s1 * dt / omega,
        0.0,
        dt,
    )
}

/// `d(v, omega) / d(omega_R, omega_L)` of the paper's eq. (15)-(18).
pub fn controls_by_wheel_speeds(p: &Params) -> Matrix2<f64> {
    let turn = p.r / (2.0 * p.b);
    Matrix2::new(p.r / 2.0, p.r / 2.0, turn, -turn)
}

/// The paper robot's discrete motion in `q = [x, y, phi, theta_right,
/// theta_left]` over `dt` at the wheel speeds `[omega_R, omega_L]`, with its
/// Jacobians `(q_next, F, G)` by `q` and by the wheel speeds.
pub fn discrete_kinematics_jacobians(
    p: &Params,
    q: &Vector5<f64>,
    wheel_speeds: &Vector2<f64>,
    dt: f64,
) -> (Vector5<f64>, SMatrix<f64, 5, 5>, SMatrix<f64, 5, 2>) {
    let controls = controls_by_wheel_speeds(p) * wheel_speeds;
    let (v, omega) = (controls[0], controls[1]);
    let pose = Vector3::new(q[0], q[1], q[2]);
    let next = motion(&pose, v, omega, dt);
    let q_next = Vector5::new(
        next[0],
        next[1],
        next[2],
        q[3] + wheel_speeds[0] * dt,
        q[4] + wheel_speeds[1] * dt,
    );
    let mut f = SMatrix::<f64, 5, 5>::identity();
    f.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&jacobian_pose(&pose, v, omega, dt));
    let mut g = SMatrix::<f64, 5, 2>::zeros();
    g.fixed_view_mut::<3, 2>(0, 0)
        .copy_from(&(jacobian_controls(&pose, v, omega, dt) * controls_by_wheel_speeds(p)));
    g[(3, 0)] = dt;
    g[(4, 1)] = dt;
    (q_next, f, g)
}
