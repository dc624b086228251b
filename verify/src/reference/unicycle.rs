//! A unicycle: one fixed wheel whose contact point is the reference point,
//! rolling along the robot's X axis (model file `models/unicycle.chassis`:
//! `alpha = 0`, `beta = pi/2`, `l = 0`). Coordinates `q = [x, y, phi, theta_wheel]`.
//!
//! Kinematics from the textbook unicycle, e.g. Lynch & Park, "Modern
//! Robotics" (2017), section 13.3.1, eq. (13.17): the wheel rolls without
//! slipping, `x_dot = r theta_dot cos(phi)`, `y_dot = r theta_dot sin(phi)`,
//! and it turns on the spot at any rate `phi_dot`.

use nalgebra::{SMatrix, Vector1, Vector3, Vector4};

use super::frame::{rotation, to_robot_frame};

/// Geometry of the unicycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Wheel radius `r` [m].
    pub r: f64,
}

impl Default for Params {
    /// The model file's `r = 0.3`.
    fn default() -> Self {
        Params { r: 0.3 }
    }
}

/// `A(q)` with `A(q) q_dot = 0`: the rolling row
/// `cos(phi) x_dot + sin(phi) y_dot - r theta_dot = 0`, then the sliding row
/// `-sin(phi) x_dot + cos(phi) y_dot = 0` (no sideways motion of the contact).
pub fn constraint_matrix(p: &Params, q: &Vector4<f64>) -> SMatrix<f64, 2, 4> {
    let (s, c) = q[2].sin_cos();
    SMatrix::<f64, 2, 4>::from_row_slice(&[
        c, s, 0.0, -p.r, //
        -s, c, 0.0, 0.0,
    ])
}

/// `S(q)` with `q_dot = S(q) [v, omega]`: one wheel speed cannot fix the
/// turning rate, so the input is the mobility coordinates, taken as the
/// forward speed `v` and the turning rate `omega` (the paper's eq. 14 with
/// the wheel angle appended, `theta_dot = v / r`).
pub fn kinematic_model(p: &Params, q: &Vector4<f64>) -> SMatrix<f64, 4, 2> {
    let (s, c) = q[2].sin_cos();
    SMatrix::<f64, 4, 2>::from_row_slice(&[c, 0.0, s, 0.0, 0.0, 1.0, 1.0 / p.r, 0.0])
}

/// Global velocity from the wheel speed: `v = r theta_dot` along the
/// heading. The wheel says nothing about the turning rate; this returns the
/// minimum-norm answer `phi_dot = 0` (what `pinv(J1a Sigma)` gives with an
/// orthonormal `Sigma`).
pub fn forward_kinematics(
    p: &Params,
    q: &Vector4<f64>,
    wheel_speeds: &Vector1<f64>,
) -> Vector3<f64> {
    rotation(q[2]) * Vector3::new(p.r * wheel_speeds[0], 0.0, 0.0)
}

/// Wheel speed from a global velocity: the forward part over the radius.
pub fn inverse_kinematics(p: &Params, q: &Vector4<f64>, xi_dot: &Vector3<f64>) -> Vector1<f64> {
    Vector1::new(to_robot_frame(q[2], xi_dot)[0] / p.r)
}
