//! Steered standard wheel: the fixed wheel's rows (paper eq. 7, 10) with
//! `beta = beta_<wheel>(t)` a state; its sliding row belongs to `C1*` and
//! makes `C1*` depend on the steering angle.

use super::{fixed, Constraints};
use crate::expr::Expr;

/// The constraints with `beta` the wheel's steering-angle symbol.
pub(super) fn constraints(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr) -> Constraints {
    fixed::constraints(alpha, beta, l, r)
}

/// The constraints of a steered wheel at `(x, y)`, at distance `l`.
pub(super) fn constraints_at(x: &Expr, y: &Expr, l: &Expr, beta: &Expr, r: &Expr) -> Constraints {
    let (rolling, sliding) = fixed::rows_on_arm(x, y, l, beta, r);
    fixed::from_rows(rolling, sliding)
}
