//! The plant of any model file: the derived [`Dynamics`] with the
//! parameters' numbers put in, the constant matrices evaluated once and the
//! velocity-dependent terms run on [`Tape`]s; a steered robot's matrices,
//! which move with its angles, on tapes too. [`Evaluated`] is it as the
//! stepping algorithm's `chassis_sim::Plant`.

use super::SimError;
use crate::dynamics::Dynamics;
use crate::error::Error;
use crate::eval::Tape;
use crate::expr::Expr;
use chassis_sim::{AngleKind, Angles};
use nalgebra::DMatrix;
use std::cell::RefCell;
use std::collections::BTreeMap;

/// The most mobility velocities: `delta_m <= 3` for a planar body.
pub const MOBILITY: usize = 3;

/// The most actuated wheels, and the most steered and castor wheels, a
/// model file's robot may have to be simulated.
pub const MAX_WHEELS: usize = 8;

/// The numeric dynamics of a derived model (paper eq. 21, 24 generalised).
///
/// Every tape reads the inputs `[eta, angles, steering rates]`, with the
/// parameters folded in. Their register file lives in a `RefCell` because
/// the plant's methods take `&self`, so the plant is not `Sync`.
#[derive(Debug)]
pub struct EvaluatedPlant {
    k: usize,
    n: usize,
    sigma: DMatrix<f64>,
    mass_matrix: DMatrix<f64>,
    force_map: DMatrix<f64>,
    bias: Tape,
    radii: Vec<f64>,
    normal_loads: Vec<f64>,
    kinds: Vec<AngleKind>,
    /// Each angle state's wheel.
    angle_wheels: Vec<String>,
    angle_rates: Tape,
    coordination_start: Tape,
    /// Per angle `[condition, slope]`.
    coordination: Tape,
    /// `[s, ds/dbeta..]` for one mobility velocity.
    forward_speed: Option<Tape>,
    /// A steered robot's matrices over the angles, row-major, one tape per
    /// matrix so that each is read alone.
    moving: Option<Moving>,
    /// The constant matrices at the algorithm's largest sizes.
    padded: Padded,
    scratch: RefCell<Scratch>,
}

/// A steered robot's matrices, each on its own tape.
#[derive(Debug)]
struct Moving {
    /// `k x k`.
    mass: Tape,
    /// `k x k`.
    inverse: Tape,
    /// `k x n`.
    map: Tape,
    /// `Sigma`, `3 x k`.
    sigma: Tape,
}

/// The constant matrices padded to [`MOBILITY`] and [`MAX_WHEELS`] (the
/// mass matrices with the identity, the radii with 1, the rest with 0), so
/// that the algorithm reads them at any sizes within those and nothing
/// padded moves. Only a robot within those sizes is stepped
/// ([`EvaluatedPlant::check`]).
#[derive(Debug)]
struct Padded {
    mass: [[f64; MOBILITY]; MOBILITY],
    mass_inv: [[f64; MOBILITY]; MOBILITY],
    map: [[f64; MAX_WHEELS]; MOBILITY],
    radius: [f64; MAX_WHEELS],
    kinds: [AngleKind; MAX_WHEELS],
    /// The bias where it depends on nothing (the paper's robot has none):
    /// read once, not evaluated at every step.
    bias: Option<[f64; MOBILITY]>,
    /// `Sigma` where it is constant (a robot without steering).
    sigma: Option<[[f64; MOBILITY]; 3]>,
}

#[derive(Debug, Default)]
struct Scratch {
    registers: Vec<f64>,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
}

impl EvaluatedPlant {
    /// Evaluates `dynamics` at the parameter `values` (from
    /// [`crate::Model::values`]), with `radii` the actuated wheels' radii in
    /// the order of `dynamics.wheels`.
    ///
    /// Fails when a parameter has no value, when the number of radii is not
    /// the number of actuated wheels, or when the values make the mass matrix
    /// not positive definite (a mass or inertia overridden to zero or less).
    pub fn new(
        dynamics: &Dynamics,
        values: &BTreeMap<String, f64>,
        radii: &[Expr],
    ) -> Result<EvaluatedPlant, Error> {
        let cannot =
            |e: crate::expr::EvalError| Error::msg(format!("cannot evaluate the dynamics: {e}"));
        if radii.len() != dynamics.wheels.len() {
            return Err(Error::msg(format!(
                "{} wheel radii given for {} actuated wheels",
                radii.len(),
                dynamics.wheels.len()
            )));
        }
        let (k, n) = (dynamics.eta.len(), dynamics.wheels.len());
        let mut inputs = dynamics.eta.clone();
        inputs.extend(dynamics.angles.iter().cloned());
        inputs.extend(dynamics.angle_rate_names.iter().cloned());
        let tape = |es: &[Expr]| Tape::compile_with_constants(es, &inputs, values).map_err(cannot);
        // A steered robot's constant matrices are those at all angles 0,
        // which only its checks read.
        let mut env = values.clone();
        for beta in &dynamics.angles {
            env.insert(beta.clone(), 0.0);
        }
        let at = |s: &str| env.get(s).copied();
        let mass_matrix = dynamics.mass_matrix.eval(&at).map_err(cannot)?;
        if !dynamics.steered && mass_matrix.clone().cholesky().is_none() {
            return Err(Error::msg(
                "the mass matrix `Sigma^T M Sigma` is not positive definite at these values; \
                 the mass and the inertia must be positive",
            ));
        }
        let eval_all = |es: &[Expr]| {
            es.iter()
                .map(|e| e.eval(&at))
                .collect::<Result<Vec<_>, _>>()
        };
        let mut coordination = Vec::new();
        for (g, slope) in &dynamics.coordination {
            coordination.push(g.clone());
            coordination.push(slope.clone());
        }
        let forward_speed = match &dynamics.forward_speed {
            Some((s, ds)) => {
                let mut es = vec![s.clone()];
                es.extend(ds.iter().cloned());
                Some(tape(&es)?)
            }
            None => None,
        };
        let moving = if dynamics.steered {
            let inverse = dynamics.mass_matrix.inverse().ok_or_else(|| {
                Error::msg("the mass matrix `Sigma^T M Sigma` is singular at every angle")
            })?;
            Some(Moving {
                mass: tape(dynamics.mass_matrix.entries())?,
                inverse: tape(inverse.entries())?,
                map: tape(dynamics.force_map.entries())?,
                sigma: tape(dynamics.sigma.entries())?,
            })
        } else {
            None
        };
        let sigma = dynamics.sigma.eval(&at).map_err(cannot)?;
        let force_map = dynamics.force_map.eval(&at).map_err(cannot)?;
        let bias = tape(&dynamics.bias)?;
        let radii = eval_all(radii).map_err(cannot)?;
        let padded = Padded::new(
            (&mass_matrix, &force_map, &sigma),
            bias.constant(),
            &radii,
            &dynamics.angle_kinds,
            dynamics.steered,
        );
        Ok(EvaluatedPlant {
            k,
            n,
            padded,
            sigma,
            mass_matrix,
            force_map,
            bias,
            radii,
            normal_loads: eval_all(&dynamics.normal_loads).map_err(cannot)?,
            kinds: dynamics.angle_kinds.clone(),
            angle_wheels: dynamics
                .angles
                .iter()
                .map(|b| b.strip_prefix("beta_").unwrap_or(b).to_string())
                .collect(),
            angle_rates: tape(&dynamics.angle_rates)?,
            coordination_start: tape(&dynamics.coordination_start)?,
            coordination: tape(&coordination)?,
            forward_speed,
            moving,
            scratch: RefCell::new(Scratch::default()),
        })
    }

    /// Each actuated wheel's normal load `F_N` in newtons (paper eq. 25);
    /// empty when the model has no friction.
    pub fn normal_loads(&self) -> Vec<f64> {
        self.normal_loads.clone()
    }

    /// Runs `tape` on `[eta, angles, steering]` (missing parts 0) and hands
    /// its outputs to `take`.
    fn run<T>(
        &self,
        tape: &Tape,
        (eta, angles, steering): (&[f64], &[f64], &[f64]),
        take: impl FnOnce(&[f64]) -> T,
    ) -> T {
        let mut scratch = self.scratch.borrow_mut();
        let Scratch {
            registers,
            inputs,
            outputs,
        } = &mut *scratch;
        let nb = self.kinds.len();
        inputs.clear();
        inputs.extend_from_slice(eta);
        inputs.resize(self.k, 0.0);
        inputs.extend_from_slice(angles);
        inputs.resize(self.k + nb, 0.0);
        inputs.extend_from_slice(steering);
        inputs.resize(self.k + 2 * nb, 0.0);
        outputs.resize(tape.output_count(), 0.0);
        tape.eval(inputs, registers, outputs);
        take(outputs)
    }

    /// Whether the algorithm can step this robot: at most [`MOBILITY`]
    /// mobility velocities and [`MAX_WHEELS`] actuated and angle wheels, a
    /// symmetric positive definite mass matrix, a finite force map and
    /// positive radii.
    pub(crate) fn check(&self) -> Result<(), SimError> {
        let (k, n, nb) = (self.k, self.n, self.kinds.len());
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
        if nb > MAX_WHEELS {
            return Err(SimError::new(format!(
                "the robot has {nb} steered and castor wheels; the simulator takes at most \
                 {MAX_WHEELS}"
            )));
        }
        // A steered robot's matrices are read at its angles as it moves.
        if !self.steered() && !spd(&self.mass_matrix) {
            return Err(SimError::new(
                "the plant's mass matrix is not symmetric positive definite",
            ));
        }
        if !self.force_map.iter().all(|b| b.is_finite()) {
            return Err(SimError::new("the plant's force map is not finite"));
        }
        for (i, &r) in self.radii.iter().enumerate() {
            if !r.is_finite() || r <= 0.0 {
                return Err(SimError::new(format!(
                    "wheel {i} has radius {r}; it must be > 0"
                )));
            }
        }
        Ok(())
    }

    /// The number of mobility coordinates `k = delta_m`.
    pub fn mobility(&self) -> usize {
        self.k
    }

    /// The number of actuated wheels.
    pub fn wheels(&self) -> usize {
        self.n
    }

    /// `Sigma^T M Sigma`, `k x k`: a steered robot's at all angles 0.
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        self.mass_matrix.clone()
    }

    /// The generalised force of a unit traction force on each actuated
    /// wheel, `k x wheels`: a steered robot's at all angles 0.
    pub fn force_map(&self) -> DMatrix<f64> {
        self.force_map.clone()
    }

    /// The velocity-dependent terms `Sigma^T (omega x m v)` at `eta` (a
    /// steered robot's at all angles 0 and no steering), `k` entries.
    pub fn bias(&self, eta: &[f64], out: &mut [f64]) {
        self.run(&self.bias, (eta, &[], &[]), |b| out.copy_from_slice(b));
    }

    /// The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`
    /// (a steered robot's at all angles 0).
    pub fn body_velocity(&self, eta: &[f64]) -> [f64; 3] {
        let mut v = [0.0; 3];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = (0..self.sigma.ncols())
                .map(|j| self.sigma[(i, j)] * eta[j])
                .sum();
        }
        v
    }

    /// Radius of actuated wheel `i`: its rolling rate is its rim speed over this.
    pub fn wheel_radius(&self, i: usize) -> f64 {
        self.radii[i]
    }

    /// What each angle state is; none without steered or castor wheels.
    pub fn angle_kinds(&self) -> Vec<AngleKind> {
        self.kinds.clone()
    }

    /// Each angle state's wheel, for messages.
    pub fn angle_wheels(&self) -> Vec<String> {
        self.angle_wheels.clone()
    }

    /// Where each coordinated wheel's search for the root of its condition
    /// starts, at the independent angles in `angles`; the others' angles as
    /// they are.
    pub fn coordination_start(&self, angles: &[f64], out: &mut [f64]) {
        self.run(&self.coordination_start, (&[], angles, &[]), |s| {
            out.copy_from_slice(s)
        });
    }

    /// Whether the dynamics depend on the angles (steered wheels).
    pub fn steered(&self) -> bool {
        self.moving.is_some()
    }

    /// A steered robot's mass matrix, its inverse and its force map at the
    /// angles, row-major into `mass`, `inverse` (`k x k`) and `map`
    /// (`k x wheels`).
    ///
    /// # Panics
    ///
    /// For a robot without steering, which has no moving matrices.
    pub fn matrices_at(
        &self,
        angles: &[f64],
        mass: &mut [f64],
        inverse: &mut [f64],
        map: &mut [f64],
    ) {
        let moving = self.moving();
        for (tape, out) in [
            (&moving.mass, mass),
            (&moving.inverse, inverse),
            (&moving.map, map),
        ] {
            self.run(tape, (&[], angles, &[]), |m| out.copy_from_slice(m));
        }
    }

    fn moving(&self) -> &Moving {
        self.moving
            .as_ref()
            .expect("only a steered robot's matrices move")
    }

    /// [`EvaluatedPlant::bias`] at the angles and steering rates (in the
    /// independent wheels' slots of a slice as long as the angles).
    pub fn bias_at(&self, eta: &[f64], angles: &[f64], steering: &[f64], out: &mut [f64]) {
        self.run(&self.bias, (eta, angles, steering), |b| {
            out.copy_from_slice(b)
        });
    }

    /// [`EvaluatedPlant::body_velocity`] at the angles.
    pub fn body_velocity_at(&self, eta: &[f64], angles: &[f64]) -> [f64; 3] {
        let Some(moving) = &self.moving else {
            return self.body_velocity(eta);
        };
        self.run(&moving.sigma, (&[], angles, &[]), |sigma| {
            let mut v = [0.0; 3];
            for (i, vi) in v.iter_mut().enumerate() {
                *vi = (0..self.k).map(|j| sigma[i * self.k + j] * eta[j]).sum();
            }
            v
        })
    }

    /// The angles' rates (`chassis_sim::Plant::angle_rates`) into `out`.
    pub fn angle_rates(&self, eta: &[f64], angles: &[f64], steering: &[f64], out: &mut [f64]) {
        self.run(&self.angle_rates, (eta, angles, steering), |r| {
            out.copy_from_slice(r)
        });
    }

    /// Per coordinated wheel its condition and the condition's derivative by
    /// its angle, into `residual` and `slope` (`0, 1` for the others).
    pub fn coordination(&self, angles: &[f64], residual: &mut [f64], slope: &mut [f64]) {
        self.run(&self.coordination, (&[], angles, &[]), |c| {
            for (i, pair) in c.chunks(2).enumerate() {
                residual[i] = pair[0];
                slope[i] = pair[1];
            }
        });
    }

    /// One mobility velocity: `s` with `x_dot_L = s eta_1` at the angles,
    /// and its derivatives by the angles into `gradient`; `None` otherwise.
    pub fn forward_speed(&self, angles: &[f64], gradient: &mut [f64]) -> Option<f64> {
        let tape = self.forward_speed.as_ref()?;
        Some(self.run(tape, (&[], angles, &[]), |s| {
            gradient.copy_from_slice(&s[1..]);
            s[0]
        }))
    }
}

/// Whether `mass` is symmetric positive definite and finite.
fn spd(mass: &DMatrix<f64>) -> bool {
    let symmetric = (mass - mass.transpose()).amax() <= 1e-12 * mass.amax();
    symmetric && mass.iter().all(|m| m.is_finite()) && mass.clone().cholesky().is_some()
}

impl Padded {
    /// The constant matrices `(mass, force map, Sigma)`, the bias where it
    /// is constant, padded; all padding for a robot beyond the sizes.
    fn new(
        (mass, map, sigma): (&DMatrix<f64>, &DMatrix<f64>, &DMatrix<f64>),
        bias: Option<Vec<f64>>,
        radii: &[f64],
        kinds: &[AngleKind],
        steered: bool,
    ) -> Padded {
        let mut identity = [[0.0; MOBILITY]; MOBILITY];
        for (i, row) in identity.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        let mut padded = Padded {
            mass: identity,
            mass_inv: identity,
            map: [[0.0; MAX_WHEELS]; MOBILITY],
            radius: [1.0; MAX_WHEELS],
            kinds: [AngleKind::Castor; MAX_WHEELS],
            bias: None,
            sigma: None,
        };
        let (k, n) = map.shape();
        if k > MOBILITY || n > MAX_WHEELS || kinds.len() > MAX_WHEELS {
            return padded;
        }
        padded.kinds[..kinds.len()].copy_from_slice(kinds);
        padded.radius[..n].copy_from_slice(radii);
        // A steered robot's inverse is read at its angles as it moves.
        let inverse = match spd(mass) {
            true => mass.clone().cholesky().map(|ch| ch.inverse()),
            false => None,
        };
        for r in 0..k {
            for c in 0..k {
                padded.mass[r][c] = mass[(r, c)];
                if let Some(inverse) = &inverse {
                    padded.mass_inv[r][c] = inverse[(r, c)];
                }
            }
            for i in 0..n {
                padded.map[r][i] = map[(r, i)];
            }
        }
        padded.bias = bias.filter(|b| b.len() == k).map(|b| {
            let mut padded = [0.0; MOBILITY];
            padded[..k].copy_from_slice(&b);
            padded
        });
        padded.sigma = (!steered).then(|| {
            let mut padded = [[0.0; MOBILITY]; 3];
            for (i, row) in padded.iter_mut().enumerate() {
                for (j, v) in row.iter_mut().enumerate().take(k) {
                    *v = sigma[(i, j)];
                }
            }
            padded
        });
        padded
    }
}

/// The evaluated plant as the stepping algorithm's plant: at the array
/// sizes `K`, `NA`, `NB` of one of the shapes it is instantiated at
/// exactly (`BOUNDS = false`), or with those sizes bounds and the plant's
/// own sizes read at run time (`BOUNDS = true`, `chassis_sim::Plant::BOUNDED`).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Evaluated<'a, const BOUNDS: bool>(pub &'a EvaluatedPlant);

/// `$f::<M, ..>(..)` with `M` the plant's mobility count as a constant,
/// `$k` where the sizes are exact: the sums over the mobility velocities
/// then unroll rather than loop to a length known only at run time.
macro_rules! at_mobility {
    ($plant:expr, $k:ident, $f:ident::<$($g:ident),*>($($arg:expr),*)) => {
        match (BOUNDS, $plant.k) {
            (true, 0) => $f::<0, $($g),*>($($arg),*),
            (true, 1) => $f::<1, $($g),*>($($arg),*),
            (true, 2) => $f::<2, $($g),*>($($arg),*),
            _ => $f::<$k, $($g),*>($($arg),*),
        }
    };
}

/// `sum_{j < M} a(j) b(j)`, added in order from `-0.0` as the tapes' sums
/// are.
#[inline(always)]
fn dot<const M: usize>(a: impl Fn(usize) -> f64, b: impl Fn(usize) -> f64) -> f64 {
    (0..M).map(|j| a(j) * b(j)).sum()
}

/// `Sigma eta` for a constant `Sigma`.
#[inline(always)]
fn sigma_eta<const M: usize, const K: usize>(
    sigma: &[[f64; MOBILITY]; 3],
    eta: &[f64; K],
) -> [f64; 3] {
    sigma.map(|row| dot::<M>(|j| row[j], |j| eta[j]))
}

/// The first `n` rim speeds `map^T eta`.
#[inline(always)]
fn rims<const M: usize, const K: usize, const NA: usize>(
    map: impl Fn(usize, usize) -> f64,
    eta: &[f64; K],
    n: usize,
) -> [f64; NA] {
    let mut rim = [0.0; NA];
    for (i, v) in rim.iter_mut().enumerate().take(n) {
        *v = dot::<M>(|r| map(r, i), |r| eta[r]);
    }
    rim
}

/// `mass_inv (map net - bias)` over the first `n` wheels.
#[inline(always)]
fn accelerate<const M: usize, const K: usize, const NA: usize>(
    (mass_inv, map): (impl Fn(usize, usize) -> f64, impl Fn(usize, usize) -> f64),
    bias: [f64; K],
    net: &[f64; NA],
    n: usize,
) -> [f64; K] {
    let mut general = bias.map(|b| -b);
    for (i, &f) in net.iter().enumerate().take(n) {
        for (r, g) in general.iter_mut().enumerate().take(M) {
            *g += map(r, i) * f;
        }
    }
    let mut eta_dot = [0.0; K];
    for (j, e) in eta_dot.iter_mut().enumerate().take(M) {
        *e = dot::<M>(|r| mass_inv(j, r), |r| general[r]);
    }
    eta_dot
}

/// A steered robot's matrices at its angles: the mass matrix, its inverse
/// (the identity beyond `k`) and the force map (zero beyond `k x n`).
#[inline(always)]
fn moving_matrix<const R: usize, const C: usize>(
    plant: &EvaluatedPlant,
    tape: &Tape,
    angles: &[f64],
    (rows, columns): (usize, usize),
    padding: f64,
) -> [[f64; C]; R] {
    plant.run(tape, (&[], angles, &[]), |m| {
        let mut out = [[0.0; C]; R];
        for (r, row) in out.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = match r < rows && c < columns {
                    true => m[r * columns + c],
                    false if r == c => padding,
                    false => 0.0,
                };
            }
        }
        out
    })
}

impl<const BOUNDS: bool> Evaluated<'_, BOUNDS> {
    /// The plant's own angles of `angles`.
    #[inline(always)]
    fn angles_of<'b, const NB: usize>(&self, angles: &'b Angles<f64, NB>) -> &'b [f64] {
        &angles.value[..self.0.kinds.len()]
    }
}

impl<const K: usize, const NA: usize, const NB: usize, const BOUNDS: bool>
    chassis_sim::Plant<f64, K, NA, NB> for Evaluated<'_, BOUNDS>
{
    const BOUNDED: bool = BOUNDS;
    const STEERED: bool = NB > 0;

    #[inline(always)]
    fn mobility(&self) -> usize {
        if BOUNDS {
            self.0.k
        } else {
            K
        }
    }

    #[inline(always)]
    fn wheels(&self) -> usize {
        if BOUNDS {
            self.0.n
        } else {
            NA
        }
    }

    #[inline(always)]
    fn angles(&self) -> usize {
        if BOUNDS {
            self.0.kinds.len()
        } else {
            NB
        }
    }

    #[inline(always)]
    fn steered(&self) -> bool {
        self.0.moving.is_some()
    }

    fn angle_kinds(&self) -> [AngleKind; NB] {
        std::array::from_fn(|i| self.0.padded.kinds[i])
    }

    fn mass_matrix(&self, angles: &Angles<f64, NB>) -> [[f64; K]; K] {
        let p = self.0;
        match &p.moving {
            Some(m) => moving_matrix(p, &m.mass, self.angles_of(angles), (p.k, p.k), 1.0),
            None => std::array::from_fn(|r| std::array::from_fn(|c| p.padded.mass[r][c])),
        }
    }

    fn mass_matrix_inverse(&self, angles: &Angles<f64, NB>) -> [[f64; K]; K] {
        let p = self.0;
        match &p.moving {
            Some(m) => moving_matrix(p, &m.inverse, self.angles_of(angles), (p.k, p.k), 1.0),
            None => std::array::from_fn(|r| std::array::from_fn(|c| p.padded.mass_inv[r][c])),
        }
    }

    fn force_map(&self, angles: &Angles<f64, NB>) -> [[f64; NA]; K] {
        let p = self.0;
        match &p.moving {
            Some(m) => moving_matrix(p, &m.map, self.angles_of(angles), (p.k, p.n), 0.0),
            None => std::array::from_fn(|r| std::array::from_fn(|i| p.padded.map[r][i])),
        }
    }

    fn wheel_radii(&self) -> [f64; NA] {
        std::array::from_fn(|i| self.0.padded.radius[i])
    }

    #[inline(always)]
    fn bias(&self, eta: &[f64; K], angles: &Angles<f64, NB>, steering: &[f64; NB]) -> [f64; K] {
        let p = self.0;
        if let Some(bias) = &p.padded.bias {
            return std::array::from_fn(|i| bias[i]);
        }
        let mut out = [0.0; K];
        let nb = p.kinds.len();
        p.bias_at(
            &eta[..p.k],
            self.angles_of(angles),
            &steering[..nb],
            &mut out[..p.k],
        );
        out
    }

    #[inline(always)]
    fn body_velocity(&self, eta: &[f64; K], angles: &Angles<f64, NB>) -> [f64; 3] {
        let p = self.0;
        if let Some(sigma) = &p.padded.sigma {
            // The evaluated plant's sum, in its order.
            return at_mobility!(p, K, sigma_eta::<K>(sigma, eta));
        }
        p.body_velocity_at(&eta[..p.k], self.angles_of(angles))
    }

    #[inline(always)]
    fn rim_speeds(&self, eta: &[f64; K], angles: &Angles<f64, NB>) -> [f64; NA] {
        let p = self.0;
        let n = chassis_sim::Plant::<f64, K, NA, NB>::wheels(self);
        if p.moving.is_some() {
            let map = chassis_sim::Plant::<f64, K, NA, NB>::force_map(self, angles);
            return at_mobility!(p, K, rims::<K, NA>(|r, i| map[r][i], eta, n));
        }
        // The fixed map by reference: a copy would cost more than the product.
        let map = &p.padded.map;
        at_mobility!(p, K, rims::<K, NA>(|r, i| map[r][i], eta, n))
    }

    #[inline(always)]
    fn acceleration(
        &self,
        eta: &[f64; K],
        net: &[f64; NA],
        angles: &Angles<f64, NB>,
        steering: &[f64; NB],
    ) -> [f64; K] {
        let p = self.0;
        let n = chassis_sim::Plant::<f64, K, NA, NB>::wheels(self);
        let bias = chassis_sim::Plant::<f64, K, NA, NB>::bias(self, eta, angles, steering);
        if p.moving.is_some() {
            let inverse = chassis_sim::Plant::<f64, K, NA, NB>::mass_matrix_inverse(self, angles);
            let map = chassis_sim::Plant::<f64, K, NA, NB>::force_map(self, angles);
            let matrices = (
                |j: usize, r: usize| inverse[j][r],
                |r: usize, i: usize| map[r][i],
            );
            return at_mobility!(p, K, accelerate::<K, NA>(matrices, bias, net, n));
        }
        let (inverse, map) = (&p.padded.mass_inv, &p.padded.map);
        let matrices = (
            |j: usize, r: usize| inverse[j][r],
            |r: usize, i: usize| map[r][i],
        );
        at_mobility!(p, K, accelerate::<K, NA>(matrices, bias, net, n))
    }

    fn angle_rates(
        &self,
        eta: &[f64; K],
        angles: &Angles<f64, NB>,
        steering: &[f64; NB],
    ) -> [f64; NB] {
        let p = self.0;
        let mut out = [0.0; NB];
        let nb = p.kinds.len();
        p.angle_rates(
            &eta[..p.k],
            self.angles_of(angles),
            &steering[..nb],
            &mut out[..nb],
        );
        out
    }

    fn coordination(&self, angles: &Angles<f64, NB>) -> ([f64; NB], [f64; NB]) {
        let p = self.0;
        let mut residual = [0.0; NB];
        let mut slope = [1.0; NB];
        let nb = p.kinds.len();
        p.coordination(
            self.angles_of(angles),
            &mut residual[..nb],
            &mut slope[..nb],
        );
        (residual, slope)
    }

    fn forward_speed(&self, angles: &Angles<f64, NB>) -> Option<(f64, [f64; NB])> {
        let p = self.0;
        let mut gradient = [0.0; NB];
        let nb = p.kinds.len();
        let s = p.forward_speed(self.angles_of(angles), &mut gradient[..nb])?;
        Some((s, gradient))
    }
}
