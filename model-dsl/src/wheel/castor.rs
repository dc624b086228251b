//! Castor (off-centred orientable) wheel with offset `d`: the fixed wheel's
//! rolling row (paper eq. 10) with `beta(t)` a state, and the sliding row
//! `[cos(a+b), sin(a+b), d + l sin(b)] . xi_dot_L + d beta_dot = 0`, which any
//! chassis velocity satisfies by turning `beta` (so it is not in `C1*`).

use super::{fixed, Constraints, Rolling, Sliding};
use crate::expr::Expr;

/// The constraints with `beta` the castor's steering-angle symbol.
pub(super) fn constraints(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr, d: &Expr) -> Constraints {
    with_offset(
        fixed::rolling(alpha, beta, l, r),
        fixed::sliding_row(alpha, beta, l),
        d,
    )
}

/// The constraints of a castor whose steering axis is at `(x, y)`, at
/// distance `l`.
pub(super) fn constraints_at(
    x: &Expr,
    y: &Expr,
    l: &Expr,
    beta: &Expr,
    r: &Expr,
    d: &Expr,
) -> Constraints {
    let (rolling, sliding) = fixed::rows_on_arm(x, y, l, beta, r);
    with_offset(rolling, sliding, d)
}

/// The standard wheel's rows with the offset `d` added to the sliding one.
fn with_offset(rolling: Rolling, sliding: [Expr; 3], d: &Expr) -> Constraints {
    let [c0, c1, c2] = sliding;
    Constraints {
        rolling: Some(rolling),
        sliding: Some(Sliding {
            row: [c0, c1, d + &c2],
            steering_rate: Some(d.clone()),
        }),
    }
}
