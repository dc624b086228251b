//! What the algorithm needs of a robot: its dynamics in its mobility
//! coordinates (paper eq. 21, 24, generalised).

use crate::real::Real;

/// The numeric rigid-body dynamics of a robot projected on its admissible
/// motions, `mass_matrix eta_dot + bias(eta) = force_map (F - F_fr)`, in the
/// `K` mobility velocities `eta` with `NA` actuated wheels.
///
/// The rim speeds of the actuated wheels are `force_map^T eta` (by virtual
/// work, the map that gives a wheel force its generalised force is the
/// transpose of the one that gives the wheel its rim speed). The constant
/// matrices are read once per run (per `step` of generated code); the
/// velocity terms at every evaluation.
///
/// `K` and `NA` are the sizes of the arrays. A plant whose sizes are known
/// at compile time (generated code) makes them its exact sizes; one whose
/// sizes come at run time makes them bounds and returns its sizes from
/// [`Plant::mobility`] and [`Plant::wheels`], padding the arrays with zeros
/// (the mass matrices with the identity), so that no padded entry moves.
pub trait Plant<F: Real, const K: usize, const NA: usize> {
    /// Whether the array sizes are bounds (the sizes come from
    /// [`Plant::mobility`], [`Plant::wheels`] and the controller's
    /// `channels`) rather than the sizes themselves, which every loop then
    /// runs to as a constant.
    const BOUNDED: bool = false;

    /// The number of mobility velocities `k <= K` (`delta_m`).
    #[inline(always)]
    fn mobility(&self) -> usize {
        K
    }

    /// The number of actuated wheels `n <= NA`.
    #[inline(always)]
    fn wheels(&self) -> usize {
        NA
    }

    /// `Sigma^T M Sigma`: constant, symmetric positive definite.
    fn mass_matrix(&self) -> [[F; K]; K];

    /// The inverse of [`Plant::mass_matrix`].
    fn mass_matrix_inverse(&self) -> [[F; K]; K];

    /// `Sigma^T [d_1 .. d_n]`: the generalised force of a unit traction
    /// force on each actuated wheel, row `r` for `eta_r`; constant.
    fn force_map(&self) -> [[F; NA]; K];

    /// Each actuated wheel's radius: its rolling rate is its rim speed over
    /// it.
    fn wheel_radii(&self) -> [F; NA];

    /// The velocity terms `Sigma^T (omega x m v)` at `eta`.
    fn bias(&self, eta: &[F; K]) -> [F; K];

    /// The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.
    fn body_velocity(&self, eta: &[F; K]) -> [F; 3];

    /// The rim speeds `force_map^T eta`.
    fn rim_speeds(&self, eta: &[F; K]) -> [F; NA];

    /// The accelerations with no wheel stuck,
    /// `mass_matrix^-1 (force_map net - bias(eta))`, for the net wheel
    /// forces `net = F - F_fr`: the hot path of a step, which a plant with
    /// closed forms writes out straight-line.
    fn acceleration(&self, eta: &[F; K], net: &[F; NA]) -> [F; K];
}
