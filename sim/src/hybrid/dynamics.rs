//! The dynamics inside a mode: an evaluation's point and the rates a step's stages integrate.

use super::mode::Reduction;
use super::{Mode, System};
use crate::drive::{Control, Inputs};
use crate::friction::Decay;
use crate::heading::Heading;
use crate::pi_loop::{held_rates, Measured};
use crate::plant::{Angles, Plant};
use crate::real::Real;
use crate::state::Reduced;

/// Everything known at one instant of a mode.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Point<F, const K: usize, const NA: usize, const NC: usize> {
    pub eta: [F; K],
    pub rim: [F; NA],
    pub force: [F; NA],
    pub friction: [F; NA],
    pub err: [F; NC],
    pub commands: [F; NA],
    /// A free mode: the accelerations `eta_dot`; otherwise the generalised
    /// force `B (F - F_fr)_free - bias`.
    general: [F; K],
    /// Per wheel sliding along its limit: `(d_hold, d_int)` of
    /// `Loop::slide_rates`.
    pub(super) slide: [(F, F); NA],
    /// Per wheel: the fraction of their errors its held channels integrate
    /// while it slides.
    lambda: [F; NA],
    /// Closed loop: the force limit.
    pub(super) limit: F,
}

/// Where an evaluation is: its time, the angles there and the steering
/// rates then, and the Stribeck factors its friction is taken from.
struct At<'a, F, const NA: usize, const NB: usize> {
    t: F,
    angles: &'a Angles<F, NB>,
    steering: &'a [F; NB],
    decay: &'a [Decay<F>; NA],
}

/// What the stages of a step take from its start: the heading's sine and
/// cosine and each wheel's Stribeck factor.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Start<F, const NA: usize> {
    heading: Heading<F>,
    decay: [Decay<F>; NA],
}

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    System<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    /// The mode at `(t, y)`. `FREE` promises a mode without stuck wheels
    /// and without a wheel sliding along its force limit, and the code for
    /// it drops their branches. Without `forces` the friction and the
    /// dynamics are left at 0 (the event functions of a free mode read
    /// neither).
    #[inline(always)]
    pub fn evaluate<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
        forces: bool,
    ) -> Point<F, K, NA, NC> {
        let steering = self.steering(t);
        let mut fresh = None;
        let angles = self.angles(&y.angles, &mut fresh);
        let mut slot = None;
        let reduction = self.reduction_in::<FREE>(mode, angles, &mut slot);
        let moving = self.moving_alloc(angles);
        let at = At {
            t,
            angles,
            steering: &steering,
            decay: &[Decay::NONE; NA],
        };
        let mut p = self.point::<FREE>(mode, reduction, &at, y);
        self.fill::<FREE>(&mut p, mode, reduction, moving.as_ref(), &at, y, forces);
        p
    }

    /// The point's velocities at `y`: `eta` and the rim speeds, the rest
    /// at 0 for [`System::fill`].
    #[inline(always)]
    fn point<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        r: &Reduction<F, K, NA>,
        at: &At<'_, F, NA, NB>,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Point<F, K, NA, NC> {
        let eta = self.eta_of::<FREE>(mode, Some(r), y);
        let rim = if FREE {
            self.free_rim_speeds(&eta, at.angles)
        } else {
            self.rim_speeds(&eta, at.angles, &mode.stuck)
        };
        Point {
            eta,
            rim,
            force: [F::ZERO; NA],
            friction: [F::ZERO; NA],
            err: [F::ZERO; NC],
            commands: [F::ZERO; NA],
            general: [F::ZERO; K],
            slide: [(F::ZERO, F::ZERO); NA],
            lambda: [F::ZERO; NA],
            limit: F::INFINITY,
        }
    }

    /// The controller's, the friction's and the dynamics' part of `p`
    /// (from [`System::point`]), in place: a stage reads it where it was
    /// filled, with no copy of the point on the way.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn fill<const FREE: bool>(
        &self,
        p: &mut Point<F, K, NA, NC>,
        mode: &Mode<F, K, NA, NC>,
        r: &Reduction<F, K, NA>,
        moving: Option<&[[F; NC]; NA]>,
        at: &At<'_, F, NA, NB>,
        y: &Reduced<F, K, NA, NC, NB>,
        forces: bool,
    ) {
        let n = self.n();
        let (t, angles, steering) = (at.t, at.angles, at.steering);
        let stuck = if FREE { [false; NA] } else { mode.stuck };
        match self.drive.control {
            Control::Open => {
                if !forces {
                    return;
                }
                p.force = self.drive.inputs.forces(t);
            }
            Control::Setpoint(_) | Control::Speed(_) => {
                if let Some((pi, w, _)) = self.closed(moving, angles, steering) {
                    p.err = pi.errors(&w, &p.eta, &p.rim);
                    p.commands = pi.commands(&p.err, &y.integral);
                    p.limit = pi.c.limit;
                    if !forces {
                        return;
                    }
                    p.force = pi.forces(&p.commands, &mode.pi);
                }
            }
            Control::Kinematic(_) => return,
        }
        if !forces {
            return;
        }
        if let Some(laws) = &self.friction {
            for i in 0..n {
                if !stuck[i] {
                    p.friction[i] = laws[i].sliding_from(mode.dir[i], p.rim[i], &at.decay[i]);
                }
            }
        }
        let mut net = [F::ZERO; NA];
        for i in 0..n {
            net[i] = p.force[i] - p.friction[i];
        }
        let k = self.k();
        if FREE && !self.frozen() {
            p.general = self.plant.acceleration(&p.eta, &net, angles, steering);
            return;
        }
        let bias = if self.frozen() {
            self.plant.still_bias(&p.eta, angles)
        } else {
            self.plant.bias(&p.eta, angles, steering)
        };
        if FREE {
            // `mass_matrix^-1 (force_map net - bias)` at the held angles.
            for r in 0..k {
                let mut a = F::ZERO;
                for i in 0..n {
                    a += self.held_gain[r][i] * net[i];
                }
                for c in 0..k {
                    a -= self.mass_inv[r][c] * bias[c];
                }
                p.general[r] = a;
            }
            return;
        }
        let map = self.map_at(angles);
        for r in 0..k {
            p.general[r] = -bias[r];
        }
        for i in 0..n {
            if !stuck[i] {
                for r in 0..k {
                    p.general[r] += map[r][i] * net[i];
                }
            }
        }
        if mode.ns > 0 {
            // Independent stuck rows: `hold_map B_S = I`, so each stuck
            // wheel's own traction passes into its friction exactly (a
            // wheel pushed below breakaway is held by exactly the push).
            // Redundant ones: the least-squares share of the whole.
            let independent = r.rank == mode.ns;
            let mut with_stuck = p.general;
            if !independent {
                for &i in mode.stuck_idx.iter().take(mode.ns) {
                    for row in 0..k {
                        with_stuck[row] += map[row][i] * p.force[i];
                    }
                }
            }
            for s in 0..mode.ns {
                let i = mode.stuck_idx[s];
                let mut v = -F::ZERO;
                for row in 0..k {
                    v += r.hold_map[s][row] * with_stuck[row];
                }
                p.friction[i] = if independent { p.force[i] + v } else { v };
            }
        }
        self.sliding(mode, r, moving, angles, steering, p);
    }

    /// The reduced accelerations `z_dot` at `p`.
    #[inline(always)]
    fn z_rates<const FREE: bool>(
        &self,
        r: &Reduction<F, K, NA>,
        p: &Point<F, K, NA, NC>,
    ) -> [F; K] {
        if FREE {
            return p.general;
        }
        let mut z_dot = [F::ZERO; K];
        for (j, rate) in z_dot.iter_mut().enumerate().take(r.m) {
            let mut s = -F::ZERO;
            for row in 0..self.k() {
                s += r.reduced[j][row] * p.general[row];
            }
            *rate = s;
        }
        z_dot
    }

    /// The sliding wheels' rates (`Loop::slide_rates`) and integration
    /// fractions into `p`, from the generalised force already in it.
    fn sliding(
        &self,
        mode: &Mode<F, K, NA, NC>,
        r: &Reduction<F, K, NA>,
        moving: Option<&[[F; NC]; NA]>,
        angles: &Angles<F, NB>,
        steering: &[F; NB],
        p: &mut Point<F, K, NA, NC>,
    ) {
        if !mode.pi.slides() {
            return;
        }
        let Some((pi, _, w_rate)) = self.closed(moving, angles, steering) else {
            return;
        };
        let k = self.k();
        let z_dot = self.z_rates::<false>(r, p);
        let mut eta_dot = [F::ZERO; K];
        for (row, e) in eta_dot.iter_mut().enumerate().take(k) {
            let mut s = -F::ZERO;
            for j in 0..r.m {
                s += r.basis[row][j] * z_dot[j];
            }
            *e = s;
        }
        // The errors change as the setpoint and the measurements do (a
        // steered robot's rolling directions turn too, which a wheel loop's
        // rates leave out).
        let mut measured_rate = [F::ZERO; NC];
        match pi.c.measured {
            Measured::Body => measured_rate[..k].copy_from_slice(&eta_dot[..k]),
            Measured::Wheels => {
                let rim_rate = self.rim_speeds(&eta_dot, angles, &mode.stuck);
                measured_rate[..self.n()].copy_from_slice(&rim_rate[..self.n()]);
            }
        }
        let mut err_rate = [F::ZERO; NC];
        for c in 0..NC {
            err_rate[c] = w_rate[c] - measured_rate[c];
        }
        for i in 0..self.n() {
            let (d_hold, d_int) = if mode.pi.slide[i] {
                pi.slide_rates(i, &p.err, &err_rate, &mode.pi)
            } else {
                (F::ZERO, F::ZERO)
            };
            p.slide[i] = (d_hold, d_int);
            p.lambda[i] = if d_int > d_hold {
                (-d_hold / (d_int - d_hold)).clamp(F::ZERO, F::ONE)
            } else {
                F::ZERO
            };
        }
    }

    /// What the stages of a step from `(t, y)` in `mode` take from its start
    /// (the friction's Stribeck factors where a wheel slides).
    #[inline(always)]
    pub fn start<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Start<F, NA> {
        let mut decay = [Decay::NONE; NA];
        if let Some(laws) = &self.friction {
            let p = self.evaluate::<FREE>(mode, t, y, false);
            for i in 0..self.n() {
                if FREE || !mode.stuck[i] {
                    decay[i] = laws[i].decay(mode.dir[i], p.rim[i]);
                }
            }
        }
        Start {
            heading: Heading::at(y.pose[2]),
            decay,
        }
    }

    /// `y'` in `mode` at `(t, y)`: the pose rate from `Sigma eta`, the
    /// reduced dynamics, the rolling rates, the angles' rates and the
    /// integrators, at a stage of the step that began at `start`.
    #[inline(always)]
    pub fn derivative<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
        start: &Start<F, NA>,
    ) -> Reduced<F, K, NA, NC, NB> {
        let (sin, cos) = start.heading.sin_cos(y.pose[2]);
        let steering = &self.steering(t);
        let mut fresh = None;
        let angles = self.angles(&y.angles, &mut fresh);
        let mut slot = None;
        let reduction = self.reduction_in::<FREE>(mode, angles, &mut slot);
        // A steered body loop's allocation at the angles, once for the
        // forces and the integrators' rates.
        let moving = self.moving_alloc(angles);
        let at = At {
            t,
            angles,
            steering,
            decay: &start.decay,
        };
        let mut p = self.point::<FREE>(mode, reduction, &at, y);
        self.fill::<FREE>(&mut p, mode, reduction, moving.as_ref(), &at, y, true);
        let mut rate = Reduced::ZERO;
        let [vx, vy, w] = self.plant.body_velocity(&p.eta, angles);
        rate.pose = [cos * vx - sin * vy, sin * vx + cos * vy, w];
        if !self.kinematic() {
            rate.z = self.z_rates::<FREE>(reduction, &p);
        }
        for i in 0..self.n() {
            rate.theta[i] = p.rim[i] / self.radius[i];
        }
        // Held angles have no rates.
        if self.plant.angles() > 0 && self.held.is_none() {
            rate.angles = self.plant.angle_rates(&p.eta, angles, steering);
        }
        if self.closed_loop() {
            rate.integral = if FREE {
                held_rates(&p.err, &mode.pi, self.nc())
            } else {
                match self.closed(moving.as_ref(), angles, steering) {
                    Some((pi, _, _)) => pi.integral_rates(&p.err, &mode.pi, &p.lambda),
                    None => held_rates(&p.err, &mode.pi, self.nc()),
                }
            };
        }
        rate
    }

    /// What a sample shows of `(t, y)` in `mode`.
    pub fn observe(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Point<F, K, NA, NC> {
        self.evaluate::<false>(mode, t, y, true)
    }
}
