//! The Dormand-Prince 5(4) pair (Dormand & Prince 1980; Hairer, Norsett &
//! Wanner, Solving ODEs I, Table 5.2): a fifth-order step with an embedded
//! fourth-order one whose difference estimates the local error.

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

/// One Dormand-Prince step of size `h` from `(t, y)`: the fifth-order
/// solution goes to `out`, and the return value is the error norm
/// `sqrt(mean((err_i / (atol + rtol max(|y_i|, |out_i|)))^2))` (a step is
/// acceptable when it is `<= 1`). `work` holds the stages; it is resized
/// as needed, so a caller that keeps it between steps allocates nothing.
#[allow(clippy::too_many_arguments)]
pub fn dopri_step<F>(
    f: &mut F,
    t: f64,
    y: &[f64],
    h: f64,
    rtol: f64,
    atol: f64,
    out: &mut [f64],
    work: &mut Vec<f64>,
) -> f64
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let n = y.len();
    work.resize(8 * n, 0.0);
    let (k, tmp) = work.split_at_mut(7 * n);
    for s in 0..7 {
        let (done, rest) = k.split_at_mut(s * n);
        for i in 0..n {
            tmp[i] = y[i] + h * (0..s).map(|j| A[s][j] * done[j * n + i]).sum::<f64>();
        }
        f(t + C[s] * h, tmp, &mut rest[..n]);
    }
    let k = &*k;
    for i in 0..n {
        out[i] = y[i] + h * (0..7).map(|s| B[s] * k[s * n + i]).sum::<f64>();
    }
    if n == 0 {
        return 0.0;
    }
    let sum: f64 = (0..n)
        .map(|i| {
            let err = h * (0..7).map(|s| E[s] * k[s * n + i]).sum::<f64>();
            let scale = atol + rtol * y[i].abs().max(out[i].abs());
            (err / scale).powi(2)
        })
        .sum();
    (sum / n as f64).sqrt()
}
