//! Swedish wheel with rollers at angle `gamma`: the rolling row of eq. (10)
//! turned by `gamma`, `[sin(a+b+g), -cos(a+b+g), -l cos(b+g)] . xi_dot_L =
//! r theta_dot cos(g)`; the free rollers take up any lateral velocity, so
//! there is no sliding constraint on the chassis.

use super::{fixed, Constraints, Rolling};
use crate::expr::Expr;

/// The rolling constraint only.
pub(super) fn constraints(
    alpha: &Expr,
    beta: &Expr,
    gamma: &Expr,
    l: &Expr,
    r: &Expr,
) -> Constraints {
    let abg = &(alpha + beta) + gamma;
    let bg = beta + gamma;
    with_row([abg.sin(), -abg.cos(), -(l * &bg.cos())], gamma, r)
}

/// The rolling constraint of a Swedish wheel at `(x, y)` rolling along
/// `yaw`: the fixed wheel's Cartesian row turned by `gamma`.
pub(super) fn constraints_at(
    x: &Expr,
    y: &Expr,
    yaw: &Expr,
    gamma: &Expr,
    r: &Expr,
) -> Constraints {
    with_row(fixed::rolling_row_at(x, y, &(yaw + gamma)), gamma, r)
}

/// The constraint `row . xi_dot_L = r theta_dot cos(gamma)`.
fn with_row(row: [Expr; 3], gamma: &Expr, r: &Expr) -> Constraints {
    let roller_cos = gamma.cos();
    Constraints {
        rolling: Some(Rolling {
            row,
            rate: r * &roller_cos,
            roller_cos,
        }),
        sliding: None,
    }
}
