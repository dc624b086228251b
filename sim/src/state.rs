//! The state: between steps in full coordinates ([`State`]), inside a mode
//! reduced to the mode's coordinates (`Reduced`).

use crate::pi_loop::PiMode;
use crate::plant::Angles;
use crate::real::Real;

/// The robot between steps: the pose, the mobility velocities, the wheels'
/// rolling angles, the controller's integrals, and the hybrid mode carried
/// from step to step (stuck flags, sliding directions, the PI loop's
/// saturation and hold state). Make the first one with
/// [`initial_state`](crate::initial_state) or a [`Stepper`](crate::Stepper),
/// which resolve the mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    /// `[x, y, phi]` in m, m, rad.
    pub pose: [F; 3],
    /// The mobility velocities (for the paper `[v, omega]`).
    pub eta: [F; K],
    /// The actuated wheels' rolling angles in rad (integrated rim speed over
    /// radius).
    pub wheel_angle: [F; NA],
    /// The integrals of the controller channels' errors.
    pub integral: [F; NC],
    /// The steered wheels' and the castors' angles in rad, in declaration
    /// order (`beta_<wheel>`).
    pub angles: [F; NB],
    /// Whether static friction holds the wheel's rim speed at exactly 0.
    pub stuck: [bool; NA],
    /// A slipping wheel's sliding direction `+-1` (friction acts against
    /// it), `0` when stuck or without friction.
    pub slip_direction: [F; NA],
    /// A slipping wheel's rim speed times its direction when its mode
    /// began, if negative (a wheel that just broke away sits at a rim speed
    /// of rounding size): its stick event counts from there.
    pub rim_offset: [F; NA],
    /// The PI loop's saturation, hold and slide state (all linear in open
    /// loop).
    pub pi: PiMode<F, NA, NC>,
    /// The angles a generated `step` held still, with their sines and
    /// cosines: the next step, if it starts at these same angles, takes
    /// them from here instead of again. `None` where none were held (and
    /// for a state written by hand).
    pub settled: Option<Angles<F, NB>>,
}

/// The state in full coordinates.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Full<F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    pub pose: [F; 3],
    pub eta: [F; K],
    pub theta: [F; NA],
    pub angles: [F; NB],
    pub integral: [F; NC],
}

/// The integrated vector of a mode: `z` (`eta = N_S z`, the first `m`
/// entries used), the pose, the rolling angles, the steering and castor
/// angles and the integrals. `z` comes
/// first so that the stage updates hand it on whole: a load straddling two
/// stores would stall (no store-to-load forwarding), and it is the hottest
/// load. Unused entries stay 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub(crate) struct Reduced<F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    pub z: [F; K],
    pub pose: [F; 3],
    pub theta: [F; NA],
    pub angles: [F; NB],
    pub integral: [F; NC],
}

/// How many entries of each part of a [`Reduced`] a mode integrates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Sizes {
    pub m: usize,
    pub n: usize,
    pub angles: usize,
    pub channels: usize,
}

impl<F: Real, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    Reduced<F, K, NA, NC, NB>
{
    pub const ZERO: Reduced<F, K, NA, NC, NB> = Reduced {
        z: [F::ZERO; K],
        pose: [F::ZERO; 3],
        theta: [F::ZERO; NA],
        angles: [F::ZERO; NB],
        integral: [F::ZERO; NC],
    };

    /// `self + a k`, entry by entry, over the entries `sizes` integrates.
    #[inline(always)]
    pub fn plus(&self, a: F, k: &Self, sizes: Sizes) -> Self {
        self.combine(&[*k], sizes, |y, [k]| y + a * k)
    }

    /// `f(entry of self, entries of the stages)` for each entry `sizes`
    /// integrates; the others keep `self`'s. Where the sizes are bounds (the
    /// evaluator's plant), the entries past a robot's own sizes are skipped:
    /// their rates are 0, so `f` would hand them on unchanged.
    #[inline(always)]
    pub fn combine<const S: usize>(
        &self,
        stages: &[Self; S],
        sizes: Sizes,
        f: impl Fn(F, [F; S]) -> F,
    ) -> Self {
        let mut out = *self;
        for i in 0..K {
            out.z[i] = f(self.z[i], core::array::from_fn(|j| stages[j].z[i]));
        }
        for i in 0..3 {
            out.pose[i] = f(self.pose[i], core::array::from_fn(|j| stages[j].pose[i]));
        }
        for i in 0..sizes.n.min(NA) {
            out.theta[i] = f(self.theta[i], core::array::from_fn(|j| stages[j].theta[i]));
        }
        for i in 0..sizes.angles.min(NB) {
            out.angles[i] = f(
                self.angles[i],
                core::array::from_fn(|j| stages[j].angles[i]),
            );
        }
        for i in 0..sizes.channels.min(NC) {
            out.integral[i] = f(
                self.integral[i],
                core::array::from_fn(|j| stages[j].integral[i]),
            );
        }
        out
    }

    /// The integrated entries in the order `[pose, z, theta, angles,
    /// integral]`,
    /// each with `f(value, index)`: the order sums over the state take.
    #[inline(always)]
    pub fn active(&self, sizes: Sizes, mut f: impl FnMut(F, Part, usize)) {
        for (i, &v) in self.pose.iter().enumerate() {
            f(v, Part::Pose, i);
        }
        for (i, &v) in self.z.iter().enumerate().take(sizes.m) {
            f(v, Part::Z, i);
        }
        for (i, &v) in self.theta.iter().enumerate().take(sizes.n) {
            f(v, Part::Theta, i);
        }
        for (i, &v) in self.angles.iter().enumerate().take(sizes.angles) {
            f(v, Part::Angle, i);
        }
        for (i, &v) in self.integral.iter().enumerate().take(sizes.channels) {
            f(v, Part::Integral, i);
        }
    }

    /// The entry of `part` at `i`.
    #[inline(always)]
    pub fn get(&self, part: Part, i: usize) -> F {
        match part {
            Part::Pose => self.pose[i],
            Part::Z => self.z[i],
            Part::Theta => self.theta[i],
            Part::Angle => self.angles[i],
            Part::Integral => self.integral[i],
        }
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        let mut finite = true;
        let mut check = |v: F| finite &= v.is_finite();
        self.z.iter().for_each(|&v| check(v));
        self.pose.iter().for_each(|&v| check(v));
        self.theta.iter().for_each(|&v| check(v));
        self.angles.iter().for_each(|&v| check(v));
        self.integral.iter().for_each(|&v| check(v));
        finite
    }
}

/// A part of a [`Reduced`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    Pose,
    Z,
    Theta,
    Angle,
    Integral,
}
