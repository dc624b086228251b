//! What drives the robot during a stretch of steps.

use crate::real::Real;

/// Open-loop traction forces as a function of time.
pub trait Forces<F, const NA: usize> {
    /// Each actuated wheel's traction force in N at time `t` (s).
    fn at(&self, t: F) -> [F; NA];
}

/// Forces linear in time from `start` at `t = 0` to `end` at `t = duration`:
/// one step of a piecewise-linear input whose knots fall on step ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ramp<F, const NA: usize> {
    pub start: [F; NA],
    pub end: [F; NA],
    pub duration: F,
}

impl<F: Real, const NA: usize> Forces<F, NA> for Ramp<F, NA> {
    #[inline(always)]
    fn at(&self, t: F) -> [F; NA] {
        let mut force = [F::ZERO; NA];
        for i in 0..NA {
            force[i] = self.start[i] + (self.end[i] - self.start[i]) * t / self.duration;
        }
        force
    }
}

/// What drives the robot: open-loop forces `S`, the internal PI loop with a
/// setpoint, or the ideal kinematic model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive<S, F, const K: usize, const NC: usize> {
    /// Traction forces given in time; the integrators hold.
    Forces(S),
    /// The internal PI loop tracking a constant setpoint: the mobility
    /// velocities `eta` for a body loop, the rim speeds (m/s) of the actuated
    /// wheels for a wheel loop.
    Setpoint([F; NC]),
    /// The ideal kinematic model: `eta` is these velocities, no forces, no
    /// friction.
    Kinematic([F; K]),
}
