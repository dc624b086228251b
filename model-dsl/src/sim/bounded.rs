//! A [`Plant`] of run-time sizes as the stepping algorithm's plant of fixed
//! capacity: at most [`MOBILITY`] mobility velocities (there are never
//! more) and [`MAX_WHEELS`] actuated wheels, the arrays padded with zeros
//! and the mass matrices with the identity, so that nothing padded moves.

use super::{Plant, SimError};
use nalgebra::DMatrix;

/// The capacity for mobility velocities: `delta_m <= 3`.
pub const MOBILITY: usize = 3;

/// The most actuated wheels a model file's robot may have to be simulated.
pub const MAX_WHEELS: usize = 8;

/// `plant` with its constant matrices read and checked once.
#[derive(Clone)]
pub(crate) struct Bounded<'a> {
    plant: &'a dyn Plant,
    k: usize,
    n: usize,
    mass: [[f64; MOBILITY]; MOBILITY],
    mass_inv: [[f64; MOBILITY]; MOBILITY],
    map: [[f64; MAX_WHEELS]; MOBILITY],
    radius: [f64; MAX_WHEELS],
}

impl<'a> Bounded<'a> {
    /// Checks the plant's matrices: shapes, a symmetric positive definite
    /// mass matrix, a finite force map, positive radii.
    pub fn new(plant: &'a dyn Plant) -> Result<Bounded<'a>, SimError> {
        let k = plant.mobility();
        let n = plant.wheels();
        if k > MOBILITY {
            return Err(SimError::new(format!(
                "the plant has {k} mobility velocities; a planar body has at most {MOBILITY}"
            )));
        }
        if n > MAX_WHEELS {
            return Err(SimError::new(format!(
                "the robot has {n} actuated wheels; the simulator takes at most {MAX_WHEELS}"
            )));
        }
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
        let symmetric = (&mass - mass.transpose()).amax() <= 1e-12 * mass.amax();
        let mass_inv: DMatrix<f64> = match mass.clone().cholesky() {
            Some(ch) if symmetric && mass.iter().all(|m| m.is_finite()) => ch.inverse(),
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
            mass: identity(),
            mass_inv: identity(),
            map: [[0.0; MAX_WHEELS]; MOBILITY],
            radius: [1.0; MAX_WHEELS],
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

    /// The plant's force map, `k x n`.
    pub fn force_map(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.k, self.n, |r, i| self.map[r][i])
    }
}

fn identity() -> [[f64; MOBILITY]; MOBILITY] {
    let mut m = [[0.0; MOBILITY]; MOBILITY];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

impl chassis_sim::Plant<f64, MOBILITY, MAX_WHEELS> for Bounded<'_> {
    const BOUNDED: bool = true;

    fn mobility(&self) -> usize {
        self.k
    }

    fn wheels(&self) -> usize {
        self.n
    }

    fn mass_matrix(&self) -> [[f64; MOBILITY]; MOBILITY] {
        self.mass
    }

    fn mass_matrix_inverse(&self) -> [[f64; MOBILITY]; MOBILITY] {
        self.mass_inv
    }

    fn force_map(&self) -> [[f64; MAX_WHEELS]; MOBILITY] {
        self.map
    }

    fn wheel_radii(&self) -> [f64; MAX_WHEELS] {
        self.radius
    }

    fn bias(&self, eta: &[f64; MOBILITY]) -> [f64; MOBILITY] {
        let mut out = [0.0; MOBILITY];
        self.plant.bias(&eta[..self.k], &mut out[..self.k]);
        out
    }

    fn body_velocity(&self, eta: &[f64; MOBILITY]) -> [f64; 3] {
        self.plant.body_velocity(&eta[..self.k])
    }

    fn rim_speeds(&self, eta: &[f64; MOBILITY]) -> [f64; MAX_WHEELS] {
        let mut rim = [0.0; MAX_WHEELS];
        for (i, v) in rim.iter_mut().enumerate().take(self.n) {
            *v = (0..self.k).map(|r| self.map[r][i] * eta[r]).sum();
        }
        rim
    }

    fn acceleration(&self, eta: &[f64; MOBILITY], net: &[f64; MAX_WHEELS]) -> [f64; MOBILITY] {
        let mut general = self.bias(eta);
        for g in general.iter_mut() {
            *g = -*g;
        }
        for (i, &f) in net.iter().enumerate().take(self.n) {
            for (r, g) in general.iter_mut().enumerate().take(self.k) {
                *g += self.map[r][i] * f;
            }
        }
        let mut eta_dot = [0.0; MOBILITY];
        for (j, a) in eta_dot.iter_mut().enumerate().take(self.k) {
            *a = (0..self.k).map(|r| self.mass_inv[j][r] * general[r]).sum();
        }
        eta_dot
    }
}
