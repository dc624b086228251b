//! Inputs given in time: a traction force per wheel and a steering angle
//! per independent steered wheel, piecewise linear.

use super::SimError;

/// A force (or a steering angle) through knots `(t, F)` (s, N or rad),
/// linear between them, held at the first value before the first knot and
/// at the last one after the last. One knot is a constant; no knot is 0.
#[derive(Clone, Debug, PartialEq)]
pub struct PiecewiseLinear {
    knots: Vec<(f64, f64)>,
}

impl PiecewiseLinear {
    /// Checks that the knots are finite and strictly increasing in time;
    /// `wheel` names the wheel in the error message.
    pub fn new(knots: Vec<(f64, f64)>, wheel: usize) -> Result<PiecewiseLinear, SimError> {
        PiecewiseLinear::checked(knots, ("force", "forces"), &format!("wheel {wheel}"))
    }

    /// A steering angle's profile (rad), checked as [`PiecewiseLinear::new`]
    /// checks forces; `wheel` names the steered wheel in the message.
    pub fn steering(knots: Vec<(f64, f64)>, wheel: &str) -> Result<PiecewiseLinear, SimError> {
        PiecewiseLinear::checked(knots, ("steering", "angles"), &format!("wheel `{wheel}`"))
    }

    fn checked(
        knots: Vec<(f64, f64)>,
        (what, values): (&str, &str),
        owner: &str,
    ) -> Result<PiecewiseLinear, SimError> {
        for (i, &(t, f)) in knots.iter().enumerate() {
            if !t.is_finite() || !f.is_finite() {
                return Err(SimError::new(format!(
                    "{what} knot {i} of {owner} is ({t}, {f}); times and {values} must be finite"
                )));
            }
            if i > 0 && t <= knots[i - 1].0 {
                return Err(SimError::new(format!(
                    "{what} knots of {owner} are not increasing in time: knot {i} at t = {t} follows t = {}",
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

    /// The slope on the stretch that starts at `t` (0 before the first knot
    /// and from the last on).
    pub fn slope_after(&self, t: f64) -> f64 {
        let k = &self.knots;
        let i = k.partition_point(|&(ti, _)| ti <= t);
        if i == 0 || i >= k.len() {
            return 0.0;
        }
        let (t0, f0) = k[i - 1];
        let (t1, f1) = k[i];
        (f1 - f0) / (t1 - t0)
    }
}

/// The inputs given in time, as the stepping algorithm reads them: one
/// piecewise-linear force per actuated wheel, and the steering rates of the
/// stretch being stepped (constant: a stretch ends at every steering knot).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Knots<const NA: usize, const NB: usize> {
    pub forces: Vec<PiecewiseLinear>,
    pub steering: [f64; NB],
}

impl<const NA: usize, const NB: usize> chassis_sim::Inputs<f64, NA, NB> for Knots<NA, NB> {
    fn forces(&self, t: f64) -> [f64; NA] {
        let mut force = [0.0; NA];
        for (f, input) in force.iter_mut().zip(&self.forces) {
            *f = input.at(t);
        }
        force
    }

    fn steering(&self, _t: f64) -> [f64; NB] {
        self.steering
    }

    fn steering_holds(&self) -> bool {
        self.steering.iter().all(|&rate| rate == 0.0)
    }
}
