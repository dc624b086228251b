//! Levenberg-Marquardt with bounds, in plain Rust on nalgebra: the step
//! solves `(J^T J + lambda D) dx = -J^T r` (`D` the diagonal of `J^T J`,
//! Marquardt's scaling, so the step does not depend on the values' units),
//! on the values not held at a bound, and is clipped into the bounds. A
//! trial point where the model does not run counts as a failed step, so
//! `lambda` grows and the step shrinks back into where it does.
//!
//! The residual is piecewise smooth: stick/slip events are located in time,
//! so a breakaway moves continuously with the values, and a kink in the
//! residual where a mode appears or disappears is one that the gain ratio
//! `rho` detects; the step then shrinks, as it does for any poor model.

use nalgebra::{DMatrix, DVector};
use std::fmt;

/// When the iteration stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Stop when an accepted step lowers the cost by less than this
    /// fraction.
    pub ftol: f64,
    /// Stop when the step is below this fraction of the values.
    pub xtol: f64,
    /// Stop when every column of `J` is within this cosine of orthogonal
    /// to the residual.
    pub gtol: f64,
    /// Steps tried, accepted or not, before giving up.
    pub max_iterations: usize,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            ftol: 1e-10,
            xtol: 1e-10,
            gtol: 1e-10,
            max_iterations: 200,
        }
    }
}

/// Why the iteration stopped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    /// Converged: the last accepted step's relative reduction was below
    /// `ftol`.
    Reduction(f64),
    /// Converged: the step was below `xtol` relative to the values.
    Step(f64),
    /// Converged: the gradient's cosine was below `gtol`.
    Gradient(f64),
    /// Not converged: `max_iterations` steps tried.
    Iterations(usize),
}

impl Stop {
    /// Whether the fit converged.
    pub fn converged(self) -> bool {
        !matches!(self, Stop::Iterations(_))
    }
}

impl fmt::Display for Stop {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Stop::Reduction(tol) => write!(f, "relative reduction below {tol:e}"),
            Stop::Step(tol) => write!(f, "relative step below {tol:e}"),
            Stop::Gradient(tol) => write!(f, "gradient below {tol:e}"),
            Stop::Iterations(n) => write!(f, "no convergence in {n} iterations"),
        }
    }
}

/// Where the iteration ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    pub x: Vec<f64>,
    pub residual: Vec<f64>,
    /// `J` at `x`, column by column.
    pub jacobian: Vec<Vec<f64>>,
    /// Steps tried.
    pub iterations: usize,
    pub stop: Stop,
}

/// The residual at a point; `None` where the model does not run.
pub type Residual<'a> = &'a dyn Fn(&[f64]) -> Option<Vec<f64>>;

/// The Jacobian's columns at a point whose residual is given.
pub type Jacobian<'a> = &'a dyn Fn(&[f64], &[f64]) -> Vec<Vec<f64>>;

/// Minimises `|r(x)|^2 / 2` within `[lower, upper]` from `x` (inside the
/// bounds), `r(x0)` being `r0`. `residual` is `None` where the model does
/// not run; `jacobian(x, r)` gives `J`'s columns at `x`.
pub fn minimise(
    mut x: Vec<f64>,
    r0: Vec<f64>,
    (lower, upper): (&[f64], &[f64]),
    residual: Residual,
    jacobian: Jacobian,
    settings: &Settings,
) -> Solution {
    let p = x.len();
    let mut r = r0;
    let mut cost = half_squares(&r);
    let mut columns = jacobian(&x, &r);
    let mut lambda = 1e-3;
    let mut nu = 2.0;
    let mut iterations = 0;
    let stop = loop {
        let j = DMatrix::from_fn(r.len(), p, |i, k| columns[k][i]);
        let rv = DVector::from_column_slice(&r);
        let a = j.tr_mul(&j);
        let g = j.tr_mul(&rv);
        let norm = rv.norm();
        // A value at a bound whose descent points out of it stays there.
        let free: Vec<usize> = (0..p)
            .filter(|&k| !((x[k] <= lower[k] && g[k] > 0.0) || (x[k] >= upper[k] && g[k] < 0.0)))
            .collect();
        let cosine = free
            .iter()
            .map(|&k| match a[(k, k)] > 0.0 && norm > 0.0 {
                true => g[k].abs() / (a[(k, k)].sqrt() * norm),
                false => 0.0,
            })
            .fold(0.0, f64::max);
        if cosine <= settings.gtol {
            break Stop::Gradient(settings.gtol);
        }
        if iterations >= settings.max_iterations {
            break Stop::Iterations(iterations);
        }
        iterations += 1;
        let largest = (0..p).map(|k| a[(k, k)]).fold(0.0, f64::max);
        let m = free.len();
        let mut system = DMatrix::from_fn(m, m, |u, w| a[(free[u], free[w])]);
        for u in 0..m {
            // A value the outputs barely depend on still gets a damped step.
            system[(u, u)] += lambda * a[(free[u], free[u])].max(1e-12 * largest);
        }
        let rhs = DVector::from_fn(m, |u, _| -g[free[u]]);
        let Some(step) = system.cholesky().map(|c| c.solve(&rhs)) else {
            lambda *= nu;
            nu *= 2.0;
            continue;
        };
        let mut trial = x.clone();
        for (u, &k) in free.iter().enumerate() {
            trial[k] = (x[k] + step[u]).clamp(lower[k], upper[k]);
        }
        let dx = DVector::from_fn(p, |k, _| trial[k] - x[k]);
        let size = (0..p)
            .map(|k| dx[k].abs() / (x[k].abs() + settings.xtol))
            .fold(0.0, f64::max);
        if size <= settings.xtol {
            break Stop::Step(settings.xtol);
        }
        let predicted = -(g.dot(&dx) + 0.5 * dx.dot(&(&a * &dx)));
        let tried = residual(&trial).map(|rt| {
            let c = half_squares(&rt);
            (rt, c)
        });
        match tried {
            Some((rt, c)) if c < cost && predicted > 0.0 => {
                let rho = (cost - c) / predicted;
                lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / 3.0);
                nu = 2.0;
                let reduction = (cost - c) / cost;
                x = trial;
                r = rt;
                cost = c;
                columns = jacobian(&x, &r);
                if reduction <= settings.ftol {
                    break Stop::Reduction(settings.ftol);
                }
            }
            _ => {
                lambda *= nu;
                nu *= 2.0;
            }
        }
    };
    Solution {
        x,
        residual: r,
        jacobian: columns,
        iterations,
        stop,
    }
}

fn half_squares(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|e| e * e).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock's valley as a residual `[10 (y - x^2), 1 - x]`, whose
    /// least-squares minimum is `(1, 1)`; with `x <= 0.5` it is on the bound,
    /// at `(0.5, 0.25)`.
    #[test]
    fn rosenbrock_inside_and_on_a_bound() {
        let residual = |v: &[f64]| Some(vec![10.0 * (v[1] - v[0] * v[0]), 1.0 - v[0]]);
        let jacobian = |v: &[f64], _: &[f64]| vec![vec![-20.0 * v[0], -1.0], vec![10.0, 0.0]];
        let start = vec![-1.2, 1.0];
        let open = [f64::INFINITY; 2];
        let low = [f64::NEG_INFINITY; 2];
        let s = minimise(
            start.clone(),
            residual(&start).unwrap(),
            (&low, &open),
            &residual,
            &jacobian,
            &Settings::default(),
        );
        assert!(s.stop.converged(), "{:?}", s.stop);
        assert!(
            (s.x[0] - 1.0).abs() < 1e-8 && (s.x[1] - 1.0).abs() < 1e-8,
            "{:?}",
            s.x
        );
        let upper = [0.5, f64::INFINITY];
        let s = minimise(
            start.clone(),
            residual(&start).unwrap(),
            (&low, &upper),
            &residual,
            &jacobian,
            &Settings::default(),
        );
        assert!(s.stop.converged(), "{:?}", s.stop);
        assert_eq!(s.x[0], 0.5);
        assert!((s.x[1] - 0.25).abs() < 1e-8, "{:?}", s.x);
    }

    /// A region where the residual is undefined (`x > 2`) is stepped around:
    /// the minimum of `(x - 3)^2` within where it runs is at its edge.
    #[test]
    fn a_point_where_the_model_does_not_run_is_a_failed_step() {
        let residual = |v: &[f64]| (v[0] <= 2.0).then(|| vec![v[0] - 3.0]);
        let jacobian = |_: &[f64], _: &[f64]| vec![vec![1.0]];
        let s = minimise(
            vec![0.0],
            vec![-3.0],
            (&[f64::NEG_INFINITY], &[f64::INFINITY]),
            &residual,
            &jacobian,
            &Settings::default(),
        );
        assert!(s.x[0] <= 2.0 && s.x[0] > 1.999, "{:?}", s.x);
    }
}
