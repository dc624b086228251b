//! The Dormand-Prince 5(4) pair (Dormand & Prince 1980; Hairer, Norsett &
//! Wanner, Solving ODEs I, Table 5.2): a fifth-order step with an embedded
//! fourth-order one whose difference estimates the local error.

use crate::real::Real;
use crate::rk4::Rates;
use crate::state::{Reduced, Sizes};

const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// Fifth-order weights (the last row of `A`, FSAL).
const B: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// Fifth-order minus fourth-order weights.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// `sum_j w_j k_j` over the first `count` weights, from `-0.0` (the empty
/// sum).
#[inline(always)]
fn weighted<F: Real>(w: &[f64], k: &[F; 7], count: usize) -> F {
    let mut s = -F::ZERO;
    for j in 0..count {
        s += F::of(w[j]) * k[j];
    }
    s
}

/// One Dormand-Prince step of size `h` from `(t, y)`: the fifth-order
/// solution, and the error norm
/// `sqrt(mean((err_i / (atol + rtol max(|y_i|, |out_i|)))^2))` over the
/// entries the mode integrates (`sizes`, in the order pose, `z`, rolling
/// angles, integrals); a step is acceptable when it is `<= 1`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn dopri_step<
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
    rtol: F,
    atol: F,
    sizes: Sizes,
) -> (Reduced<F, K, NA, NC, NB>, F) {
    let mut k = [Reduced::ZERO; 7];
    for s in 0..7 {
        let tmp = y.combine(&k, sizes, |y, ks| y + h * weighted(&A[s], &ks, s));
        k[s] = f.at(t + F::of(C[s]) * h, &tmp);
    }
    let out = y.combine(&k, sizes, |y, ks| y + h * weighted(&B, &ks, 7));
    let err = Reduced::ZERO.combine(&k, sizes, |_, ks| h * weighted(&E, &ks, 7));
    let mut sum = -F::ZERO;
    let mut count = 0usize;
    err.active(sizes, |e, part, i| {
        let scale = atol + rtol * y.get(part, i).abs().max(out.get(part, i).abs());
        let r = e / scale;
        sum += r * r;
        count += 1;
    });
    let norm = if count == 0 {
        F::ZERO
    } else {
        (sum / F::of(count as f64)).sqrt()
    };
    (out, norm)
}
