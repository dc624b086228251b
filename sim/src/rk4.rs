//! The classical fourth-order Runge-Kutta step.

use crate::real::Real;
use crate::state::{Reduced, Sizes};

/// The right-hand side `y' = f(t, y)` an integrator steps.
pub(crate) trait Rates<F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    fn at(&self, t: F, y: &Reduced<F, K, NA, NC, NB>) -> Reduced<F, K, NA, NC, NB>;
}

/// One RK4 step of size `h` from `(t, y)` for `y' = f(t, y)`, over the
/// entries `sizes` integrates.
#[inline(always)]
pub(crate) fn rk4_step<
    F: Real,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
>(
    f: &impl Rates<F, K, NA, NC, NB>,
    t: F,
    y: &Reduced<F, K, NA, NC, NB>,
    h: F,
    sizes: Sizes,
) -> Reduced<F, K, NA, NC, NB> {
    let half = F::of(0.5) * h;
    let k1 = f.at(t, y);
    let k2 = f.at(t + F::of(0.5) * h, &y.plus(half, &k1, sizes));
    let k3 = f.at(t + F::of(0.5) * h, &y.plus(half, &k2, sizes));
    let k4 = f.at(t + h, &y.plus(h, &k3, sizes));
    let sixth = h / F::of(6.0);
    let two = F::of(2.0);
    y.combine(&[k1, k2, k3, k4], sizes, |y, [a, b, c, d]| {
        y + sixth * (a + two * b + two * c + d)
    })
}
