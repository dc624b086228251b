//! Castor (off-centred orientable) wheel with offset `d`: the fixed wheel's
//! rolling row (paper eq. 10) with `beta(t)` a state, and the sliding row
//! `[cos(a+b), sin(a+b), d + l sin(b)] . xi_dot_L + d beta_dot = 0`, which any
//! chassis velocity satisfies by turning `beta` (so it is not in `C1*`).

use super::{fixed, Constraints, Sliding};
use crate::expr::Expr;

/// The constraints with `beta` the castor's steering-angle symbol.
pub(super) fn constraints(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr, d: &Expr) -> Constraints {
    let [c0, c1, c2] = fixed::sliding_row(alpha, beta, l);
    Constraints {
        rolling: Some(fixed::rolling(alpha, beta, l, r)),
        sliding: Some(Sliding {
            row: [c0, c1, d + &c2],
            steering_rate: Some(d.clone()),
        }),
    }
}
