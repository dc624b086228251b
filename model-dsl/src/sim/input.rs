//! Open-loop inputs: a traction force per wheel, piecewise linear in time.

use super::bounded::MAX_WHEELS;
use super::SimError;

/// A force through knots `(t, F)` (s, N), linear between them, held at the
/// first value before the first knot and at the last one after the last.
/// One knot is a constant force; no knot is zero force.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    knots: Vec<(f64, f64)>,
}

impl PiecewiseLinear {
    /// Checks that the knots are finite and strictly increasing in time;
    /// `wheel` names the wheel in the error message.
    pub fn new(knots: Vec<(f64, f64)>, wheel: usize) -> Result<PiecewiseLinear, SimError> {
        for (i, &(t, f)) in knots.iter().enumerate() {
            if !t.is_finite() || !f.is_finite() {
                return Err(SimError::new(format!(
                    "force knot {i} of wheel {wheel} is ({t}, {f}); times and forces must be finite"
                )));
            }
            if i > 0 && t <= knots[i - 1].0 {
                return Err(SimError::new(format!(
                    "force knots of wheel {wheel} are not increasing in time: knot {i} at t = {t} follows t = {}",
                    knots[i - 1].0
                )));
            }
        }
        Ok(PiecewiseLinear { knots })
    }

    /// The force at time `t`.
    pub fn at(&self, t: f64) -> f64 {
        let k = &self.knots;
        match k.len() {
            0 => 0.0,
            _ if t <= k[0].0 => k[0].1,
            n if t >= k[n - 1].0 => k[n - 1].1,
            _ => {
                let i = k.partition_point(|&(ti, _)| ti <= t);
                let (t0, f0) = k[i - 1];
                let (t1, f1) = k[i];
                f0 + (f1 - f0) * (t - t0) / (t1 - t0)
            }
        }
    }

    /// The knot times: where the force has a kink, so steps must end there
    /// to keep the integrator's order.
    pub fn breakpoints(&self) -> impl Iterator<Item = f64> + '_ {
        self.knots.iter().map(|&(t, _)| t)
    }
}

/// One piecewise-linear force per actuated wheel, as the stepping
/// algorithm's open-loop input.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Knots(pub Vec<PiecewiseLinear>);

impl chassis_sim::Forces<f64, MAX_WHEELS> for Knots {
    fn at(&self, t: f64) -> [f64; MAX_WHEELS] {
        let mut force = [0.0; MAX_WHEELS];
        for (f, input) in force.iter_mut().zip(&self.0) {
            *f = input.at(t);
        }
        force
    }
}
