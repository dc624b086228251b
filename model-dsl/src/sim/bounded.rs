//! A [`Plant`] of run-time sizes as the stepping algorithm's plant of fixed
//! capacity: at most [`MOBILITY`] mobility velocities (there are never
//! more), and `C` actuated wheels, controller channels and angle states
//! each, the arrays padded with zeros and the mass matrices with the
//! identity, so that nothing padded moves.
//!
//! The capacity is the smallest of 2, 4 and [`MAX_WHEELS`] that holds the
//! robot ([`size`]): the algorithm zeroes, copies and checks its arrays
//! whole, so that a robot of two wheels stepped at a capacity of eight
//! would pay for eight in every stage.

use super::plant::AngleKind;
use super::{Plant, SimError};
use chassis_sim::Angles;
use nalgebra::DMatrix;

/// The capacity for mobility velocities: `delta_m <= 3`.
pub const MOBILITY: usize = 3;

/// The most actuated wheels, and the most steered and castor wheels, a
/// model file's robot may have to be simulated: the largest capacity.
pub const MAX_WHEELS: usize = 8;

/// The most entries any of `plant`'s arrays needs: its actuated wheels, its
/// angle states, its mobility velocities (a body loop's channels). The
/// simulator runs it at the smallest capacity that holds as many.
pub(crate) fn size(plant: &dyn Plant) -> usize {
    plant
        .wheels()
        .max(plant.angle_kinds().len())
        .max(plant.mobility())
}

/// `plant` with its constant matrices read and checked once.
#[derive(Clone)]
pub(crate) struct Bounded<'a, const C: usize> {
    plant: &'a dyn Plant,
    k: usize,
    n: usize,
    nb: usize,
    kinds: [AngleKind; C],
    steered: bool,
    mass: [[f64; MOBILITY]; MOBILITY],
    mass_inv: [[f64; MOBILITY]; MOBILITY],
    map: [[f64; C]; MOBILITY],
    radius: [f64; C],
    /// The bias where it is constant ([`Plant::constant_bias`]).
    bias: Option<[f64; MOBILITY]>,
    /// `Sigma` where it is constant ([`Plant::constant_sigma`]).
    sigma: Option<[[f64; MOBILITY]; 3]>,
}

impl<'a, const C: usize> Bounded<'a, C> {
    /// Checks the plant's matrices: shapes, a symmetric positive definite
    /// mass matrix, a finite force map, positive radii.
    pub fn new(plant: &'a dyn Plant) -> Result<Bounded<'a, C>, SimError> {
        let k = plant.mobility();
        let n = plant.wheels();
        if k > MOBILITY {
            return Err(SimError::new(format!(
                "the plant has {k} mobility velocities; a planar body has at most {MOBILITY}"
            )));
        }
        if n > C {
            return Err(SimError::new(format!(
                "the robot has {n} actuated wheels; the simulator takes at most {C}"
            )));
        }
        let angle_kinds = plant.angle_kinds();
        let nb = angle_kinds.len();
        if nb > C {
            return Err(SimError::new(format!(
                "the robot has {nb} steered and castor wheels; the simulator takes at most \
                 {C}"
            )));
        }
        let mut kinds = [AngleKind::Castor; C];
        kinds[..nb].copy_from_slice(&angle_kinds);
        let mass = plant.mass_matrix();
        let force_map = plant.force_map();
        if mass.shape() != (k, k) {
            return Err(SimError::new(format!(
                "the plant's mass matrix is {}x{}; expected {k}x{k}",
                mass.nrows(),
                mass.ncols()
            )));
        }
        if force_map.shape() != (k, n) {
            return Err(SimError::new(format!(
                "the plant's force map is {}x{}; expected {k}x{n}",
                force_map.nrows(),
                force_map.ncols()
            )));
        }
        let steered = plant.steered();
        let symmetric = (&mass - mass.transpose()).amax() <= 1e-12 * mass.amax();
        let mass_inv: DMatrix<f64> = match mass.clone().cholesky() {
            Some(ch) if symmetric && mass.iter().all(|m| m.is_finite()) => ch.inverse(),
            // A steered robot's matrices are read at its angles as it moves.
            _ if steered => DMatrix::identity(k, k),
            _ => {
                return Err(SimError::new(
                    "the plant's mass matrix is not symmetric positive definite",
                ))
            }
        };
        if !force_map.iter().all(|b| b.is_finite()) {
            return Err(SimError::new("the plant's force map is not finite"));
        }
        let mut bounded = Bounded {
            plant,
            k,
            n,
            nb,
            kinds,
            steered,
            mass: identity(),
            mass_inv: identity(),
            map: [[0.0; C]; MOBILITY],
            radius: [1.0; C],
            bias: plant.constant_bias().filter(|b| b.len() == k).map(|b| {
                let mut padded = [0.0; MOBILITY];
                padded[..k].copy_from_slice(&b);
                padded
            }),
            sigma: plant
                .constant_sigma()
                .filter(|s| s.shape() == (3, k))
                .map(|s| {
                    let mut padded = [[0.0; MOBILITY]; 3];
                    for (i, row) in padded.iter_mut().enumerate() {
                        for (j, v) in row.iter_mut().enumerate().take(k) {
                            *v = s[(i, j)];
                        }
                    }
                    padded
                }),
        };
        for r in 0..k {
            for c in 0..k {
                bounded.mass[r][c] = mass[(r, c)];
                bounded.mass_inv[r][c] = mass_inv[(r, c)];
            }
            for i in 0..n {
                bounded.map[r][i] = force_map[(r, i)];
            }
        }
        for i in 0..n {
            let r = plant.wheel_radius(i);
            if !r.is_finite() || r <= 0.0 {
                return Err(SimError::new(format!(
                    "wheel {i} has radius {r}; it must be > 0"
                )));
            }
            bounded.radius[i] = r;
        }
        Ok(bounded)
    }

    /// The wheel of angle state `slot`.
    pub fn angle_wheel(&self, slot: usize) -> String {
        self.plant
            .angle_wheels()
            .into_iter()
            .nth(slot)
            .unwrap_or_else(|| format!("angle {slot}"))
    }

    /// The plant's force map at `angles`, `k x n`.
    pub fn force_map_at(&self, angles: &[f64]) -> DMatrix<f64> {
        let map = if self.steered {
            let mut padded = [0.0; C];
            padded[..angles.len()].copy_from_slice(angles);
            self.moving(&padded).2
        } else {
            self.map
        };
        DMatrix::from_fn(self.k, self.n, |r, i| map[r][i])
    }
}

/// `$body` with the plant's mobility count `$k` as the constant `K`: the
/// sums over the mobility velocities then unroll rather than loop to a
/// length known only at run time.
macro_rules! at_mobility {
    ($k:expr, $body:expr) => {
        match $k {
            0 => {
                const K: usize = 0;
                $body
            }
            1 => {
                const K: usize = 1;
                $body
            }
            2 => {
                const K: usize = 2;
                $body
            }
            _ => {
                const K: usize = MOBILITY;
                $body
            }
        }
    };
}

/// `sum_{j < K} a(j) b(j)`, added in order from `-0.0` as the evaluated
/// plant's sums are.
#[inline(always)]
fn dot<const K: usize>(a: impl Fn(usize) -> f64, b: impl Fn(usize) -> f64) -> f64 {
    (0..K).map(|j| a(j) * b(j)).sum()
}

/// `Sigma eta` for a constant `Sigma`.
fn sigma_eta<const K: usize>(sigma: &[[f64; MOBILITY]; 3], eta: &[f64; MOBILITY]) -> [f64; 3] {
    sigma.map(|row| dot::<K>(|j| row[j], |j| eta[j]))
}

/// The first `n` rim speeds `force_map^T eta`.
fn rims<const K: usize, const C: usize>(
    map: &[[f64; C]; MOBILITY],
    eta: &[f64; MOBILITY],
    n: usize,
) -> [f64; C] {
    let mut rim = [0.0; C];
    for (i, v) in rim.iter_mut().enumerate().take(n) {
        *v = dot::<K>(|r| map[r][i], |r| eta[r]);
    }
    rim
}

/// `mass_inv (force_map net - bias)` over the first `n` wheels.
fn accelerate<const K: usize, const C: usize>(
    mass_inv: &[[f64; MOBILITY]; MOBILITY],
    map: &[[f64; C]; MOBILITY],
    bias: [f64; MOBILITY],
    net: &[f64; C],
    n: usize,
) -> [f64; MOBILITY] {
    let mut general = bias.map(|b| -b);
    for (i, &f) in net.iter().enumerate().take(n) {
        for r in 0..K {
            general[r] += map[r][i] * f;
        }
    }
    let mut eta_dot = [0.0; MOBILITY];
    for j in 0..K {
        eta_dot[j] = dot::<K>(|r| mass_inv[j][r], |r| general[r]);
    }
    eta_dot
}

fn identity() -> [[f64; MOBILITY]; MOBILITY] {
    let mut m = [[0.0; MOBILITY]; MOBILITY];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

/// The padded matrices of a steered robot at its angles.
type Moving<const C: usize> = (
    [[f64; MOBILITY]; MOBILITY],
    [[f64; MOBILITY]; MOBILITY],
    [[f64; C]; MOBILITY],
);

impl<const C: usize> Bounded<'_, C> {
    /// A steered robot's mass matrix, its inverse and its force map at
    /// `angles`, padded.
    fn moving(&self, angles: &[f64; C]) -> Moving<C> {
        let (k, n) = (self.k, self.n);
        let mut mass = [0.0; MOBILITY * MOBILITY];
        let mut inverse = [0.0; MOBILITY * MOBILITY];
        let mut map = [0.0; MOBILITY * MAX_WHEELS];
        self.plant.matrices_at(
            &angles[..self.nb],
            &mut mass[..k * k],
            &mut inverse[..k * k],
            &mut map[..k * n],
        );
        let mut out = (identity(), identity(), [[0.0; C]; MOBILITY]);
        for r in 0..k {
            for c in 0..k {
                out.0[r][c] = mass[r * k + c];
                out.1[r][c] = inverse[r * k + c];
            }
            for i in 0..n {
                out.2[r][i] = map[r * n + i];
            }
        }
        out
    }
}

impl<const C: usize> chassis_sim::Plant<f64, MOBILITY, C, C> for Bounded<'_, C> {
    const BOUNDED: bool = true;
    const STEERED: bool = true;

    fn mobility(&self) -> usize {
        self.k
    }

    fn wheels(&self) -> usize {
        self.n
    }

    fn angles(&self) -> usize {
        self.nb
    }

    fn steered(&self) -> bool {
        self.steered
    }

    fn angle_kinds(&self) -> [AngleKind; C] {
        self.kinds
    }

    fn mass_matrix(&self, angles: &Angles<f64, C>) -> [[f64; MOBILITY]; MOBILITY] {
        if self.steered {
            self.moving(&angles.value).0
        } else {
            self.mass
        }
    }

    fn mass_matrix_inverse(&self, angles: &Angles<f64, C>) -> [[f64; MOBILITY]; MOBILITY] {
        if self.steered {
            self.moving(&angles.value).1
        } else {
            self.mass_inv
        }
    }

    fn force_map(&self, angles: &Angles<f64, C>) -> [[f64; C]; MOBILITY] {
        if self.steered {
            self.moving(&angles.value).2
        } else {
            self.map
        }
    }

    fn wheel_radii(&self) -> [f64; C] {
        self.radius
    }

    #[inline(always)]
    fn bias(
        &self,
        eta: &[f64; MOBILITY],
        angles: &Angles<f64, C>,
        steering: &[f64; C],
    ) -> [f64; MOBILITY] {
        if let Some(bias) = self.bias {
            return bias;
        }
        let mut out = [0.0; MOBILITY];
        let (k, nb) = (self.k, self.nb);
        self.plant.bias_at(
            &eta[..k],
            &angles.value[..nb],
            &steering[..nb],
            &mut out[..k],
        );
        out
    }

    #[inline(always)]
    fn body_velocity(&self, eta: &[f64; MOBILITY], angles: &Angles<f64, C>) -> [f64; 3] {
        if let Some(sigma) = &self.sigma {
            // The evaluated plant's sum, in its order.
            return at_mobility!(self.k, sigma_eta::<K>(sigma, eta));
        }
        self.plant
            .body_velocity_at(&eta[..self.k], &angles.value[..self.nb])
    }

    #[inline(always)]
    fn rim_speeds(&self, eta: &[f64; MOBILITY], angles: &Angles<f64, C>) -> [f64; C] {
        // The fixed map by reference: a copy at the bounded size would cost
        // more than the product.
        let moved;
        let map = if self.steered {
            moved = self.moving(&angles.value).2;
            &moved
        } else {
            &self.map
        };
        at_mobility!(self.k, rims::<K, C>(map, eta, self.n))
    }

    #[inline(always)]
    fn acceleration(
        &self,
        eta: &[f64; MOBILITY],
        net: &[f64; C],
        angles: &Angles<f64, C>,
        steering: &[f64; C],
    ) -> [f64; MOBILITY] {
        let moved;
        let (mass_inv, map) = if self.steered {
            moved = self.moving(&angles.value);
            (&moved.1, &moved.2)
        } else {
            (&self.mass_inv, &self.map)
        };
        let bias = chassis_sim::Plant::bias(self, eta, angles, steering);
        at_mobility!(self.k, accelerate::<K, C>(mass_inv, map, bias, net, self.n))
    }

    fn angle_rates(
        &self,
        eta: &[f64; MOBILITY],
        angles: &Angles<f64, C>,
        steering: &[f64; C],
    ) -> [f64; C] {
        let mut out = [0.0; C];
        let (k, nb) = (self.k, self.nb);
        self.plant.angle_rates(
            &eta[..k],
            &angles.value[..nb],
            &steering[..nb],
            &mut out[..nb],
        );
        out
    }

    fn coordination(&self, angles: &Angles<f64, C>) -> ([f64; C], [f64; C]) {
        let mut residual = [0.0; C];
        let mut slope = [1.0; C];
        let nb = self.nb;
        self.plant
            .coordination(&angles.value[..nb], &mut residual[..nb], &mut slope[..nb]);
        (residual, slope)
    }

    fn forward_speed(&self, angles: &Angles<f64, C>) -> Option<(f64, [f64; C])> {
        let mut gradient = [0.0; C];
        let nb = self.nb;
        let s = self
            .plant
            .forward_speed(&angles.value[..nb], &mut gradient[..nb])?;
        Some((s, gradient))
    }
}
