//! The heading's sine and cosine at a step's stages.
//!
//! Every stage of a step turns the body velocity into the world frame by
//! the stage's heading `phi` (the `cos(phi)` and `sin(phi)` of the
//! kinematic model, eq. 14 and 19). The stages lie within a fraction of the
//! step from its start, so the start's sine and cosine, turned by the small
//! difference `d`, give theirs by angle addition; `sin d` and `cos d` come
//! from their Taylor series, exact to rounding while `|d| <= 1/32`. Only a
//! stage farther away takes a sine and cosine of its own.

use crate::real::Real;

/// The largest turn taken by angle addition: the series below leave out
/// terms below `d^8 / 9! <= 2.6e-18` of `sin d` (relative) and
/// `d^10 / 10! <= 2.5e-22` of `cos d`.
const SMALL_TURN: f64 = 1.0 / 32.0;

/// The heading at a step's start, with its sine and cosine.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Heading<F> {
    phi: F,
    sin: F,
    cos: F,
}

impl<F: Real> Heading<F> {
    #[inline(always)]
    pub fn at(phi: F) -> Self {
        let (sin, cos) = phi.sin_cos();
        Heading { phi, sin, cos }
    }

    /// `(sin phi, cos phi)` of a stage's heading `phi`.
    #[inline(always)]
    pub fn sin_cos(&self, phi: F) -> (F, F) {
        // Exact while `phi` and the start are within a factor of 2 of each
        // other (Sterbenz), as a stage's heading is away from 0; near 0 its
        // rounding is below that of the result.
        let d = phi - self.phi;
        if d == F::ZERO {
            return (self.sin, self.cos);
        }
        if d.abs() > F::of(SMALL_TURN) {
            return phi.sin_cos();
        }
        let z = d * d;
        let sin_d =
            d + d * z * (F::of(-1.0 / 6.0) + z * (F::of(1.0 / 120.0) + z * F::of(-1.0 / 5040.0)));
        // `cos d - 1`, kept apart so that the turn adds a small correction
        // to the start's values.
        let cos_d_1 = z
            * (F::of(-0.5)
                + z * (F::of(1.0 / 24.0) + z * (F::of(-1.0 / 720.0) + z * F::of(1.0 / 40320.0))));
        (
            self.sin + (self.sin * cos_d_1 + self.cos * sin_d),
            self.cos + (self.cos * cos_d_1 - self.sin * sin_d),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against `phi`'s own sine and cosine: within rounding of the result
    /// and of the turn `d`, for steps far from 0 and near it, on both sides,
    /// and past the small turn.
    #[test]
    fn a_turned_heading_matches_its_own_sine_and_cosine() {
        for start in [0.0, 1e-9, 0.3, -0.7, 2.0, 3.1, 5.0, -40.0, 1500.0] {
            let heading = Heading::at(start);
            assert_eq!(heading.sin_cos(start), start.sin_cos());
            for d in [
                1e-12, -3e-7, 2.5e-4, -1e-3, 0.01, -0.03, 0.03125, 0.05, -0.4,
            ] {
                let phi: f64 = start + d;
                let (sin, cos) = heading.sin_cos(phi);
                let (s, c) = phi.sin_cos();
                let tol = |x: f64| f64::EPSILON * (2.0 * x.abs() + d.abs());
                assert!(
                    (sin - s).abs() <= tol(s),
                    "sin at {start} + {d}: {sin} vs {s}"
                );
                assert!(
                    (cos - c).abs() <= tol(c),
                    "cos at {start} + {d}: {cos} vs {c}"
                );
            }
        }
    }

    #[test]
    fn it_serves_f32_too() {
        let heading = Heading::at(0.8f32);
        let phi = 0.8f32 + 0.02;
        let (sin, cos) = heading.sin_cos(phi);
        assert!((sin - phi.sin()).abs() <= 2.0 * f32::EPSILON);
        assert!((cos - phi.cos()).abs() <= 2.0 * f32::EPSILON);
    }
}
