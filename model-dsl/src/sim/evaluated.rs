//! A [`Plant`] for any model file: the derived [`Dynamics`] with the
//! parameters' numbers put in, the constant matrices evaluated once and the
//! velocity-dependent terms run on [`Tape`]s; a steered robot's matrices,
//! which move with its angles, on tapes too.

use super::plant::AngleKind;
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
/// Every tape reads the inputs `[eta, angles, steering rates]`, with the
/// parameters folded in. Their register file lives in a `RefCell` because
/// [`Plant`]'s methods take `&self`, so the plant is not `Sync`.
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
    /// A steered robot's matrices: `[mass (k x k), mass^-1 (k x k), force
    /// map (k x n), Sigma (3 x k)]`, row-major, over the angles.
    moving: Option<Tape>,
    scratch: RefCell<Scratch>,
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
            let mut es: Vec<Expr> = dynamics.mass_matrix.entries().to_vec();
            es.extend(inverse.entries().iter().cloned());
            es.extend(dynamics.force_map.entries().iter().cloned());
            es.extend(dynamics.sigma.entries().iter().cloned());
            Some(tape(&es)?)
        } else {
            None
        };
        Ok(EvaluatedPlant {
            k,
            n,
            sigma: dynamics.sigma.eval(&at).map_err(cannot)?,
            mass_matrix,
            force_map: dynamics.force_map.eval(&at).map_err(cannot)?,
            bias: tape(&dynamics.bias)?,
            radii: eval_all(radii).map_err(cannot)?,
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
}

impl Plant for EvaluatedPlant {
    fn mobility(&self) -> usize {
        self.k
    }

    fn wheels(&self) -> usize {
        self.n
    }

    fn mass_matrix(&self) -> DMatrix<f64> {
        self.mass_matrix.clone()
    }

    fn force_map(&self) -> DMatrix<f64> {
        self.force_map.clone()
    }

    fn bias(&self, eta: &[f64], out: &mut [f64]) {
        self.run(&self.bias, (eta, &[], &[]), |b| out.copy_from_slice(b));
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

    fn constant_bias(&self) -> Option<Vec<f64>> {
        self.bias.constant()
    }

    fn constant_sigma(&self) -> Option<DMatrix<f64>> {
        self.moving.is_none().then(|| self.sigma.clone())
    }

    fn wheel_radius(&self, i: usize) -> f64 {
        self.radii[i]
    }

    fn angle_kinds(&self) -> Vec<AngleKind> {
        self.kinds.clone()
    }

    fn angle_wheels(&self) -> Vec<String> {
        self.angle_wheels.clone()
    }

    fn coordination_start(&self, angles: &[f64], out: &mut [f64]) {
        self.run(&self.coordination_start, (&[], angles, &[]), |s| {
            out.copy_from_slice(s)
        });
    }

    fn steered(&self) -> bool {
        self.moving.is_some()
    }

    fn matrices_at(&self, angles: &[f64], mass: &mut [f64], inverse: &mut [f64], map: &mut [f64]) {
        let tape = self
            .moving
            .as_ref()
            .expect("a steered robot has its moving matrices");
        let kk = self.k * self.k;
        self.run(tape, (&[], angles, &[]), |out| {
            mass.copy_from_slice(&out[..kk]);
            inverse.copy_from_slice(&out[kk..2 * kk]);
            map.copy_from_slice(&out[2 * kk..2 * kk + self.k * self.n]);
        });
    }

    fn bias_at(&self, eta: &[f64], angles: &[f64], steering: &[f64], out: &mut [f64]) {
        self.run(&self.bias, (eta, angles, steering), |b| {
            out.copy_from_slice(b)
        });
    }

    fn body_velocity_at(&self, eta: &[f64], angles: &[f64]) -> [f64; 3] {
        let Some(tape) = &self.moving else {
            return self.body_velocity(eta);
        };
        let offset = 2 * self.k * self.k + self.k * self.n;
        self.run(tape, (&[], angles, &[]), |out| {
            let sigma = &out[offset..];
            let mut v = [0.0; 3];
            for (i, vi) in v.iter_mut().enumerate() {
                *vi = (0..self.k).map(|j| sigma[i * self.k + j] * eta[j]).sum();
            }
            v
        })
    }

    fn angle_rates(&self, eta: &[f64], angles: &[f64], steering: &[f64], out: &mut [f64]) {
        self.run(&self.angle_rates, (eta, angles, steering), |r| {
            out.copy_from_slice(r)
        });
    }

    fn coordination(&self, angles: &[f64], residual: &mut [f64], slope: &mut [f64]) {
        self.run(&self.coordination, (&[], angles, &[]), |c| {
            for (i, pair) in c.chunks(2).enumerate() {
                residual[i] = pair[0];
                slope[i] = pair[1];
            }
        });
    }

    fn forward_speed(&self, angles: &[f64], gradient: &mut [f64]) -> Option<f64> {
        let tape = self.forward_speed.as_ref()?;
        Some(self.run(tape, (&[], angles, &[]), |s| {
            gradient.copy_from_slice(&s[1..]);
            s[0]
        }))
    }
}
