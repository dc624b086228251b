//! The numeric dynamics a simulator steps: paper eq. (21), (24), generalised
//! to any robot, in its mobility coordinates `eta`.

use nalgebra::DMatrix;

pub use chassis_sim::AngleKind;

/// Numeric rigid-body dynamics projected on the admissible motions:
/// `mass_matrix * eta_dot + bias(eta) = force_map * (F - F_fr)`.
///
/// The rim speeds of the actuated wheels are `force_map^T * eta` (the map
/// that gives a wheel force its generalised force is, by virtual work, the
/// transpose of the one that gives the wheel its rim speed).
///
/// A robot with steered or castor wheels has angle states (`beta_<w>`, in
/// declaration order); a steered one's matrices depend on them, and its
/// bias on the steering rates `zeta` too (in the independent wheels' slots
/// of a slice as long as the angles). The `_at` methods take them; their
/// defaults are the constant dynamics of a robot without steering.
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
    /// The bias when it depends on nothing (the paper's robot has none):
    /// read once, not evaluated at every step. `None` otherwise.
    fn constant_bias(&self) -> Option<Vec<f64>> {
        None
    }
    /// `Sigma` (`3 x k`) when it is constant (a robot without steering),
    /// so that `Sigma eta` is a product of arrays; `None` otherwise.
    fn constant_sigma(&self) -> Option<DMatrix<f64>> {
        None
    }
    /// Radius of actuated wheel `i`: its rolling rate is its rim speed over this.
    fn wheel_radius(&self, i: usize) -> f64;

    /// What each angle state is; none without steered or castor wheels.
    fn angle_kinds(&self) -> Vec<AngleKind> {
        Vec::new()
    }
    /// Each angle state's wheel, for messages.
    fn angle_wheels(&self) -> Vec<String> {
        (0..self.angle_kinds().len())
            .map(|i| format!("angle {i}"))
            .collect()
    }
    /// Where each coordinated wheel's search for the root of its condition
    /// starts, at the independent angles in `angles`; the others' angles as
    /// they are.
    fn coordination_start(&self, angles: &[f64], out: &mut [f64]) {
        out.copy_from_slice(angles);
    }
    /// Whether the dynamics depend on the angles (steered wheels).
    fn steered(&self) -> bool {
        false
    }
    /// A steered robot's mass matrix, its inverse and its force map at the
    /// angles, row-major into `mass`, `inverse` (`k x k`) and `map`
    /// (`k x wheels`); a robot without steering has no moving matrices.
    fn matrices_at(
        &self,
        _angles: &[f64],
        _mass: &mut [f64],
        _inverse: &mut [f64],
        _map: &mut [f64],
    ) {
        unreachable!("only a steered robot's matrices move")
    }
    /// [`Plant::bias`] at the angles and steering rates.
    fn bias_at(&self, eta: &[f64], _angles: &[f64], _steering: &[f64], out: &mut [f64]) {
        self.bias(eta, out)
    }
    /// [`Plant::body_velocity`] at the angles.
    fn body_velocity_at(&self, eta: &[f64], _angles: &[f64]) -> [f64; 3] {
        self.body_velocity(eta)
    }
    /// The angles' rates (`chassis_sim::Plant::angle_rates`) into `out`.
    fn angle_rates(&self, _eta: &[f64], _angles: &[f64], _steering: &[f64], _out: &mut [f64]) {}
    /// Per coordinated wheel its condition and the condition's derivative by
    /// its angle, into `residual` and `slope` (`0, 1` for the others).
    fn coordination(&self, _angles: &[f64], _residual: &mut [f64], _slope: &mut [f64]) {}
    /// One mobility velocity: `s` with `x_dot_L = s eta_1` at the angles,
    /// and its derivatives by the angles into `gradient`; `None` otherwise.
    fn forward_speed(&self, _angles: &[f64], _gradient: &mut [f64]) -> Option<f64> {
        None
    }
}
