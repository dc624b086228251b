//! The seed paper's two experiments (section 3) as data, in one place for
//! the checks, the CLI's `chassis experiment` and the tests.

/// The trapezoid of section 3.1 on the right wheel, knots `(t [s], F [N])`:
/// up from 0 at `t = 0` to the 0.5 N peak at 0.25 s, held, back to 0 at
/// `t = 1.5 s`. The paper gives the peak and the end; the 0.25 s ramps are
/// chosen.
pub const TRAPEZOID: [(f64, f64); 4] = [(0.0, 0.0), (0.25, 0.5), (1.25, 0.5), (1.5, 0.0)];

/// The left wheel gets 10 % less force than the right (section 3.1).
pub const LEFT_SHARE: f64 = 0.9;

/// Simulated seconds of the open-loop experiment.
pub const OPEN_LOOP_DURATION: f64 = 5.0;

/// The closed-loop setpoint of section 3.2: `v_w = 0.5 m/s`, `omega_w = 0.5
/// rad/s`, the unit circle.
pub const SETPOINT: [f64; 2] = [0.5, 0.5];

/// One lap of the unit circle at the setpoint: `2 pi / omega_w`.
pub const CLOSED_LOOP_DURATION: f64 = 4.0 * std::f64::consts::PI;

/// [`TRAPEZOID`] scaled by `share`, as knots.
pub fn trapezoid_knots(share: f64) -> Vec<(f64, f64)> {
    TRAPEZOID.iter().map(|&(t, f)| (t, share * f)).collect()
}

/// The piecewise-linear [`TRAPEZOID`] scaled by `share` at time `t`, held
/// at its end values outside the knots.
pub fn trapezoid(t: f64, share: f64) -> f64 {
    let k = TRAPEZOID;
    if t <= k[0].0 {
        return share * k[0].1;
    }
    for w in k.windows(2) {
        let ((t0, f0), (t1, f1)) = (w[0], w[1]);
        if t <= t1 {
            return share * (f0 + (f1 - f0) * (t - t0) / (t1 - t0));
        }
    }
    share * k[k.len() - 1].1
}

/// The open-loop forces `[right, left]` at `t` [N].
pub fn open_loop_forces(t: f64) -> [f64; 2] {
    [trapezoid(t, 1.0), trapezoid(t, LEFT_SHARE)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_trapezoid_interpolates_its_knots() {
        assert_eq!(trapezoid(-1.0, 1.0), 0.0);
        assert_eq!(trapezoid(0.125, 1.0), 0.25);
        assert_eq!(trapezoid(1.0, 1.0), 0.5);
        assert_eq!(trapezoid(1.375, 1.0), 0.25);
        assert_eq!(trapezoid(4.0, 1.0), 0.0);
        assert_eq!(open_loop_forces(1.0), [0.5, 0.45]);
        assert_eq!(trapezoid_knots(LEFT_SHARE)[1], (0.25, 0.45));
    }
}
