//! The rotation between the robot frame (LCS) and the global frame (GCS),
//! paper eq. (2)-(4).

use nalgebra::{Matrix3, Vector3};

/// `R(phi)` of paper eq. (3): maps robot-frame velocities to global ones,
/// `xi_dot_G = R(phi) xi_dot_L` (eq. 4), counter-clockwise positive.
pub fn rotation(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `xi_dot_L = R(phi)^-1 xi_dot_G`, the form every wheel constraint acts on
/// (paper eq. 5, 7, 10); `R^-1 = R^T` since `R` is a rotation.
pub fn to_robot_frame(phi: f64, xi_dot_global: &Vector3<f64>) -> Vector3<f64> {
    rotation(phi).transpose() * xi_dot_global
}
