//! A [`Plant`] for any model file: the derived [`Dynamics`] with the
//! parameters' numbers put in, the constant matrices evaluated once and the
//! velocity-dependent bias run on a [`Tape`].

use crate::dynamics::Dynamics;
use crate::error::Error;
use crate::eval::Tape;
use crate::expr::Expr;
use crate::sim::Plant;
use nalgebra::DMatrix;
use std::cell::RefCell;
use std::collections::BTreeMap;

/// The numeric dynamics of a derived model (paper eq. 21, 24 generalised).
///
/// The bias is the only term that changes during a simulation; it is
/// compiled with the parameters folded in, over the mobility velocities
/// alone. Its register file lives in a `RefCell` because [`Plant::bias`]
/// takes `&self`, so the plant is not `Sync`.
#[derive(Debug)]
pub struct EvaluatedPlant {
    sigma: DMatrix<f64>,
    mass_matrix: DMatrix<f64>,
    force_map: DMatrix<f64>,
    bias: Tape,
    scratch: RefCell<Vec<f64>>,
    radii: Vec<f64>,
    normal_loads: Vec<f64>,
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
        let env = |s: &str| values.get(s).copied();
        let mass_matrix = dynamics.mass_matrix.eval(&env).map_err(cannot)?;
        if mass_matrix.clone().cholesky().is_none() {
            return Err(Error::msg(
                "the mass matrix `Sigma^T M Sigma` is not positive definite at these values; \
                 the mass and the inertia must be positive",
            ));
        }
        let bias =
            Tape::compile_with_constants(&dynamics.bias, &dynamics.eta, values).map_err(cannot)?;
        let eval_all = |es: &[Expr]| {
            es.iter()
                .map(|e| e.eval(&env))
                .collect::<Result<Vec<_>, _>>()
        };
        Ok(EvaluatedPlant {
            sigma: dynamics.sigma.eval(&env).map_err(cannot)?,
            mass_matrix,
            force_map: dynamics.force_map.eval(&env).map_err(cannot)?,
            bias,
            scratch: RefCell::new(Vec::new()),
            radii: eval_all(radii).map_err(cannot)?,
            normal_loads: eval_all(&dynamics.normal_loads).map_err(cannot)?,
        })
    }

    /// Each actuated wheel's normal load `F_N` in newtons (paper eq. 25);
    /// empty when the model has no friction.
    pub fn normal_loads(&self) -> Vec<f64> {
        self.normal_loads.clone()
    }
}

impl Plant for EvaluatedPlant {
    fn mobility(&self) -> usize {
        self.mass_matrix.nrows()
    }

    fn wheels(&self) -> usize {
        self.force_map.ncols()
    }

    fn mass_matrix(&self) -> DMatrix<f64> {
        self.mass_matrix.clone()
    }

    fn force_map(&self) -> DMatrix<f64> {
        self.force_map.clone()
    }

    fn bias(&self, eta: &[f64], out: &mut [f64]) {
        self.bias.eval(eta, &mut self.scratch.borrow_mut(), out);
    }

    fn body_velocity(&self, eta: &[f64]) -> [f64; 3] {
        let mut v = [0.0; 3];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = (0..self.sigma.ncols())
                .map(|j| self.sigma[(i, j)] * eta[j])
                .sum();
        }
        v
    }

    fn wheel_radius(&self, i: usize) -> f64 {
        self.radii[i]
    }
}
