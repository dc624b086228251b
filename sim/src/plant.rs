//! What the algorithm needs of a robot: its dynamics in its mobility
//! coordinates (paper eq. 21, 24, generalised to steered robots).

use crate::real::Real;

/// The angle states with their sines and cosines, taken once where the
/// angles are known: a steered robot's matrices are polynomials in them,
/// so that the plant's functions read them rather than each taking its own
/// (and a step whose angles hold takes them once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Angles<F, const NB: usize> {
    /// The angles, rad.
    pub value: [F; NB],
    /// `sin` of each.
    pub sin: [F; NB],
    /// `cos` of each.
    pub cos: [F; NB],
}

impl<F: Real, const NB: usize> Angles<F, NB> {
    /// `value` with its sines and cosines.
    #[inline(always)]
    pub fn new(value: [F; NB]) -> Self {
        Self::first(value, NB)
    }

    /// `value` with the sines and cosines of its first `n` entries, those
    /// of 0 for the rest: a plant whose [`Plant::angles`] is a bound pads
    /// with angles that never move.
    #[inline(always)]
    pub fn first(value: [F; NB], n: usize) -> Self {
        let mut sin = [F::ZERO; NB];
        let mut cos = [F::ONE; NB];
        for i in 0..n.min(NB) {
            (sin[i], cos[i]) = value[i].sin_cos();
        }
        Angles { value, sin, cos }
    }
}

/// What an angle state is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AngleKind {
    /// An independent steered wheel: its angle follows the prescribed
    /// steering.
    Steered,
    /// A steered wheel coordinated with the independent ones: its angle is
    /// the root of its coordination condition nearest its previous angle.
    Coordinated,
    /// A castor: its angle is a passive state driven by its sliding row.
    Castor,
}

/// The numeric rigid-body dynamics of a robot projected on its admissible
/// motions, `mass_matrix eta_dot + bias = force_map (F - F_fr)`, in the `K`
/// mobility velocities `eta` with `NA` actuated wheels and `NB` angle
/// states (the steering angles of steered wheels and the castors' angles,
/// in declaration order).
///
/// The rim speeds of the actuated wheels are `force_map^T eta` (by virtual
/// work, the map that gives a wheel force its generalised force is the
/// transpose of the one that gives the wheel its rim speed). A robot
/// without steered wheels has constant matrices (its angles are castors'),
/// read once per run; a [`steered`](Plant::steered) one has them read at
/// the angles wherever a mode with a stuck wheel needs them, and a bias
/// with the rate term `Sigma^T M (dSigma/dbeta_s zeta) eta` of the moving
/// basis (conventions.md, "Dynamics of steered and castor robots").
///
/// `K`, `NA` and `NB` are the sizes of the arrays. A plant whose sizes are
/// known at compile time (generated code) makes them its exact sizes; one
/// whose sizes come at run time makes them bounds ([`Plant::BOUNDED`]) and
/// returns its sizes from [`Plant::mobility`], [`Plant::wheels`] and
/// [`Plant::angles`], padding the arrays with zeros (the mass matrices with
/// the identity), so that no padded entry moves.
pub trait Plant<F: Real, const K: usize, const NA: usize, const NB: usize> {
    /// Whether the array sizes are bounds (the sizes come from
    /// [`Plant::mobility`], [`Plant::wheels`], [`Plant::angles`] and the
    /// controller's `channels`) rather than the sizes themselves, which
    /// every loop then runs to as a constant.
    const BOUNDED: bool = false;

    /// Whether the dynamics may depend on the angles: a robot with steered
    /// wheels. [`Plant::steered`] says whether this one does.
    const STEERED: bool = false;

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

    /// The number of angle states `<= NB`.
    #[inline(always)]
    fn angles(&self) -> usize {
        NB
    }

    /// Whether this robot's dynamics depend on its angles.
    #[inline(always)]
    fn steered(&self) -> bool {
        Self::STEERED
    }

    /// What each angle state is.
    fn angle_kinds(&self) -> [AngleKind; NB];

    /// `Sigma^T M Sigma` at the angles: symmetric positive definite.
    fn mass_matrix(&self, angles: &Angles<F, NB>) -> [[F; K]; K];

    /// The inverse of [`Plant::mass_matrix`].
    fn mass_matrix_inverse(&self, angles: &Angles<F, NB>) -> [[F; K]; K];

    /// `Sigma^T [d_1 .. d_n]` at the angles: the generalised force of a
    /// unit traction force on each actuated wheel, row `r` for `eta_r`.
    fn force_map(&self, angles: &Angles<F, NB>) -> [[F; NA]; K];

    /// Each actuated wheel's radius: its rolling rate is its rim speed over
    /// it.
    fn wheel_radii(&self) -> [F; NA];

    /// The velocity terms at `eta`, the angles and the steering rates
    /// `steering` (in the independent wheels' slots): `Sigma^T (omega x m
    /// v)`, and for a steered robot `Sigma^T M (dSigma/dbeta_s zeta) eta`.
    fn bias(&self, eta: &[F; K], angles: &Angles<F, NB>, steering: &[F; NB]) -> [F; K];

    /// [`Plant::bias`] with the steering holding still (every steering
    /// rate 0), what a step whose angles hold reads: a plant with closed
    /// forms writes it out without the rate terms.
    #[inline(always)]
    fn still_bias(&self, eta: &[F; K], angles: &Angles<F, NB>) -> [F; K] {
        self.bias(eta, angles, &[F::ZERO; NB])
    }

    /// The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.
    fn body_velocity(&self, eta: &[F; K], angles: &Angles<F, NB>) -> [F; 3];

    /// The rim speeds `force_map^T eta`.
    fn rim_speeds(&self, eta: &[F; K], angles: &Angles<F, NB>) -> [F; NA];

    /// The accelerations with no wheel stuck,
    /// `mass_matrix^-1 (force_map net - bias)`, for the net wheel forces
    /// `net = F - F_fr`: the hot path of a step, which a plant with closed
    /// forms writes out straight-line.
    fn acceleration(
        &self,
        eta: &[F; K],
        net: &[F; NA],
        angles: &Angles<F, NB>,
        steering: &[F; NB],
    ) -> [F; K];

    /// The angles' rates: a steered wheel's is its steering rate, a
    /// coordinated one's follows from its condition, a castor's from its
    /// sliding row at `eta`. The default, no angle moving, is a robot's
    /// without angle states.
    #[inline(always)]
    fn angle_rates(&self, _eta: &[F; K], _angles: &Angles<F, NB>, _steering: &[F; NB]) -> [F; NB] {
        [F::ZERO; NB]
    }

    /// Per coordinated wheel, its coordination condition at the angles and
    /// the condition's derivative by its own angle (0 in the other slots):
    /// Newton's method on these keeps it on the condition.
    #[inline(always)]
    fn coordination(&self, _angles: &Angles<F, NB>) -> ([F; NB], [F; NB]) {
        ([F::ZERO; NB], [F::ZERO; NB])
    }

    /// A robot with one mobility velocity: `s(beta)` with `v = s eta_1` the
    /// forward speed of the reference point, and its derivatives by the
    /// angles. `None` when the robot has no such speed.
    #[inline(always)]
    fn forward_speed(&self, _angles: &Angles<F, NB>) -> Option<(F, [F; NB])> {
        None
    }
}
