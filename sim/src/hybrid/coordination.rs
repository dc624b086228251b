//! The angle states: coordinated wheels kept on their conditions, and angles held over a step.

use super::{least_squares, System};
use crate::drive::Inputs;
use crate::error::Error;
use crate::plant::{AngleKind, Angles, Plant};
use crate::real::Real;

/// Newton iterations the coordination of a steered wheel may take.
const COORDINATION_ITERATIONS: usize = 32;

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    System<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    /// `values` with their sines and cosines: the held ones over a step
    /// whose angles hold, read in place, or else taken into `fresh`.
    #[inline(always)]
    pub fn angles<'a>(
        &'a self,
        values: &[F; NB],
        fresh: &'a mut Option<Angles<F, NB>>,
    ) -> &'a Angles<F, NB> {
        match &self.held {
            Some(held) => held,
            None => fresh.insert(Angles::first(*values, self.plant.angles())),
        }
    }

    /// Holds `angles` where none moves under the drive
    /// ([`System::holds_still`]), for one step or, in a [`Stepper`], until
    /// [`System::release`]. Their sines and cosines (`known`, if taken
    /// already), a steered robot's matrices and its body loop's allocation
    /// are then taken once, and no angle rate or coordination is
    /// evaluated. `angles` must be on their coordination conditions.
    ///
    /// [`Stepper`]: crate::Stepper
    #[inline(always)]
    fn hold(&mut self, angles: &[F; NB], known: Option<Angles<F, NB>>) {
        if self.holds_still() {
            let held = known.unwrap_or_else(|| Angles::first(*angles, self.plant.angles()));
            if self.steered() {
                self.mass_inv = self.plant.mass_matrix_inverse(&held);
                self.map = self.plant.force_map(&held);
                if self.steered_body_loop() {
                    self.held_alloc = Some(least_squares(&self.map, self.k(), self.n()));
                }
                for r in 0..self.k() {
                    for i in 0..self.n() {
                        let mut g = F::ZERO;
                        for c in 0..self.k() {
                            g += self.mass_inv[r][c] * self.map[c][i];
                        }
                        self.held_gain[r][i] = g;
                    }
                }
            }
            self.held = Some(held);
        }
    }

    /// Whether no angle moves under the drive: the steering holds still and
    /// no angle is a castor's (a coordinated wheel follows steering that
    /// holds).
    #[inline(always)]
    pub fn holds_still(&self) -> bool {
        let n = self.plant.angles();
        let castor = self.kinds.iter().take(n).any(|k| *k == AngleKind::Castor);
        n > 0 && !castor && self.drive.inputs.steering_holds()
    }

    /// Lets the angles move again after [`System::hold`]: the drive may
    /// steer from now on. A robot without angles holds them always.
    #[inline(always)]
    pub fn release(&mut self) {
        if self.plant.angles() > 0 {
            self.held = None;
            self.held_alloc = None;
        }
    }

    /// The angles [`System::hold`] holds, and with them the sines and
    /// cosines a step that starts at them can take as they are.
    #[inline(always)]
    pub fn held(&self) -> Option<Angles<F, NB>> {
        self.held
    }

    /// Whether a steered robot holds its angles over this step
    /// ([`System::hold`]): its matrices are then the stored ones, as a
    /// robot's without steering are.
    #[inline(always)]
    pub(super) fn frozen(&self) -> bool {
        self.steered() && self.held.is_some()
    }

    /// The coordinated wheels' angles in `angles` moved onto their
    /// coordination conditions by Newton's method from where they are: the
    /// root nearest the angle they had.
    #[inline(always)]
    pub fn coordinate(&self, angles: &mut [F; NB], t: F) -> Result<(), Error<F>> {
        if self.held.is_none() && self.coordinated() {
            self.newton(angles, None, t)?;
        }
        Ok(())
    }

    #[inline(always)]
    fn coordinated(&self) -> bool {
        self.plant.angles() > 0 && self.kinds.contains(&AngleKind::Coordinated)
    }

    /// [`System::coordinate`] at a step's start, and then [`System::hold`]
    /// with the sines and cosines Newton's method took last. `settled` are
    /// the angles the last step held, with their sines and cosines: where
    /// they are `angles`, those are not taken again.
    #[inline(always)]
    pub fn coordinate_and_hold(
        &mut self,
        angles: &mut [F; NB],
        settled: Option<Angles<F, NB>>,
        t: F,
    ) -> Result<(), Error<F>> {
        let settled = settled.filter(|s| s.value == *angles);
        let known = if self.coordinated() {
            Some(self.newton(angles, settled, t)?)
        } else {
            settled
        };
        self.hold(angles, known);
        Ok(())
    }

    /// [`System::coordinate`]'s iterations from `angles` (whose sines and
    /// cosines are `known`, if taken), and the angles where they stopped
    /// with their sines and cosines. A step below rounding is not taken, so
    /// those are the angles' own.
    #[inline(always)]
    fn newton(
        &self,
        angles: &mut [F; NB],
        mut known: Option<Angles<F, NB>>,
        t: F,
    ) -> Result<Angles<F, NB>, Error<F>> {
        for _ in 0..COORDINATION_ITERATIONS {
            let at = known
                .take()
                .unwrap_or_else(|| Angles::first(*angles, self.plant.angles()));
            let (g, slope) = self.plant.coordination(&at);
            let mut done = true;
            let mut next = *angles;
            for (i, kind) in self.kinds.iter().enumerate().take(self.plant.angles()) {
                if *kind != AngleKind::Coordinated {
                    continue;
                }
                let step = g[i] / slope[i];
                if !step.is_finite() {
                    return Err(Error::Coordination { angle: i, t });
                }
                next[i] -= step;
                if step.abs() > F::of(4.0) * F::EPSILON * (F::ONE + next[i].abs()) {
                    done = false;
                }
            }
            if done {
                return Ok(at);
            }
            *angles = next;
        }
        Err(Error::Coordination {
            angle: self
                .kinds
                .iter()
                .position(|k| *k == AngleKind::Coordinated)
                .unwrap_or(0),
            t,
        })
    }
}
