//! Fixed standard wheel: a constant `beta`; the paper's eq. (7) and (10),
//! in Campion's polar placement and in the Cartesian one.

use super::{Constraints, Rolling, Sliding};
use crate::expr::Expr;

/// Rolling row of a standard wheel, `[sin(a+b), -cos(a+b), -l cos(b)]`
/// (paper eq. 10), with `r theta_dot` on the right.
pub(super) fn rolling(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr) -> Rolling {
    let ab = alpha + beta;
    rolling_row([ab.sin(), -ab.cos(), -(l * &beta.cos())], r)
}

/// Sliding row of a standard wheel, `[cos(a+b), sin(a+b), l sin(b)]`
/// (paper eq. 7).
pub(super) fn sliding_row(alpha: &Expr, beta: &Expr, l: &Expr) -> [Expr; 3] {
    let ab = alpha + beta;
    [ab.cos(), ab.sin(), l * &beta.sin()]
}

/// A standard wheel's rolling constraint with `row`, rim speed `r theta_dot`.
fn rolling_row(row: [Expr; 3], r: &Expr) -> Rolling {
    Rolling {
        row,
        rate: r.clone(),
        roller_cos: Expr::one(),
    }
}

/// The rolling row of a wheel at `(x, y)` whose positive rolling moves it
/// along `heading` (its `yaw`): eq. (10) with `alpha + beta = heading +
/// pi/2` and `l cos(alpha) = x`, `l sin(alpha) = y` substituted, so no
/// trigonometry of the position's angle appears:
/// `[cos(h), sin(h), x sin(h) - y cos(h)]`.
pub(super) fn rolling_row_at(x: &Expr, y: &Expr, heading: &Expr) -> [Expr; 3] {
    let (c, s) = (heading.cos(), heading.sin());
    [c.clone(), s.clone(), &(x * &s) - &(y * &c)]
}

/// The sliding row of eq. (7) at `(x, y)` likewise:
/// `[-sin(h), cos(h), x cos(h) + y sin(h)]`.
fn sliding_row_at(x: &Expr, y: &Expr, heading: &Expr) -> [Expr; 3] {
    let (c, s) = (heading.cos(), heading.sin());
    [-s.clone(), c.clone(), &(x * &c) + &(y * &s)]
}

/// Both constraints of a fixed wheel; its sliding row belongs to `C1*`.
pub(super) fn constraints(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr) -> Constraints {
    from_rows(rolling(alpha, beta, l, r), sliding_row(alpha, beta, l))
}

/// Both constraints of a fixed wheel at `(x, y)` rolling along `yaw`.
pub(super) fn constraints_at(x: &Expr, y: &Expr, yaw: &Expr, r: &Expr) -> Constraints {
    from_rows(
        rolling_row(rolling_row_at(x, y, yaw), r),
        sliding_row_at(x, y, yaw),
    )
}

/// A wheel at `(x, y)`, at distance `l` from the reference point, with
/// its angle `beta` (a state) measured from the mount line: eq. (7), (10)
/// with `l cos(alpha) = x`, `l sin(alpha) = y`, so `sin(a+b) = (y cos(b) +
/// x sin(b))/l` and `cos(a+b) = (x cos(b) - y sin(b))/l`: the rows read in
/// `x`, `y`, `l` and `beta` (for `l > 0`; the caller takes a wheel at the
/// reference point in the polar form).
pub(super) fn rows_on_arm(
    x: &Expr,
    y: &Expr,
    l: &Expr,
    beta: &Expr,
    r: &Expr,
) -> (Rolling, [Expr; 3]) {
    let (c, s) = (beta.cos(), beta.sin());
    let sin_ab = &(&(y * &c) + &(x * &s)) / l;
    let cos_ab = &(&(x * &c) - &(y * &s)) / l;
    let rolling = rolling_row([sin_ab.clone(), -cos_ab.clone(), -(l * &c)], r);
    (rolling, [cos_ab, sin_ab, l * &s])
}

/// A standard wheel's constraints from its two rows.
pub(super) fn from_rows(rolling: Rolling, sliding: [Expr; 3]) -> Constraints {
    Constraints {
        rolling: Some(rolling),
        sliding: Some(Sliding {
            row: sliding,
            steering_rate: None,
        }),
    }
}
