//! Swedish wheel with rollers at angle `gamma`: the rolling row of eq. (10)
//! turned by `gamma`, `[sin(a+b+g), -cos(a+b+g), -l cos(b+g)] . xi_dot_L =
//! r theta_dot cos(g)`; the free rollers take up any lateral velocity, so
//! there is no sliding constraint on the chassis.

use super::{Constraints, Rolling};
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
    let roller_cos = gamma.cos();
    Constraints {
        rolling: Some(Rolling {
            row: [abg.sin(), -abg.cos(), -(l * &bg.cos())],
            rate: r * &roller_cos,
            roller_cos,
        }),
        sliding: None,
    }
}
