//! The numeric dynamics a simulator steps: paper eq. (21), (24), generalised
//! to any robot with `delta_s = 0`, in its mobility coordinates `eta`.

use nalgebra::DMatrix;

/// Numeric rigid-body dynamics projected on the admissible motions:
/// `mass_matrix * eta_dot + bias(eta) = force_map * (F - F_fr)`.
///
/// The rim speeds of the actuated wheels are `force_map^T * eta` (the map
/// that gives a wheel force its generalised force is, by virtual work, the
/// transpose of the one that gives the wheel its rim speed).
pub trait Plant {
    /// The number of mobility coordinates `k = delta_m`.
    fn mobility(&self) -> usize;
    /// The number of actuated wheels.
    fn wheels(&self) -> usize;
    /// `Sigma^T M Sigma`, `k x k`, constant, symmetric positive definite.
    fn mass_matrix(&self) -> DMatrix<f64>;
    /// Generalised force of a unit traction force on each actuated wheel,
    /// `k x wheels`, constant.
    fn force_map(&self) -> DMatrix<f64>;
    /// The velocity-dependent terms `Sigma^T (omega x m v)`, `k` entries.
    fn bias(&self, eta: &[f64], out: &mut [f64]);
    /// The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.
    fn body_velocity(&self, eta: &[f64]) -> [f64; 3];
    /// Radius of actuated wheel `i`: its rolling rate is its rim speed over this.
    fn wheel_radius(&self, i: usize) -> f64;
}
