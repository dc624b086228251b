//! Fixed standard wheel: a constant `beta`; the paper's eq. (7) and (10).

use super::{Constraints, Rolling, Sliding};
use crate::expr::Expr;

/// Rolling row of a standard wheel, `[sin(a+b), -cos(a+b), -l cos(b)]`
/// (paper eq. 10), with `r theta_dot` on the right.
pub(super) fn rolling(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr) -> Rolling {
    let ab = alpha + beta;
    Rolling {
        row: [ab.sin(), -ab.cos(), -(l * &beta.cos())],
        rate: r.clone(),
        roller_cos: Expr::one(),
    }
}

/// Sliding row of a standard wheel, `[cos(a+b), sin(a+b), l sin(b)]`
/// (paper eq. 7).
pub(super) fn sliding_row(alpha: &Expr, beta: &Expr, l: &Expr) -> [Expr; 3] {
    let ab = alpha + beta;
    [ab.cos(), ab.sin(), l * &beta.sin()]
}

/// Both constraints of a fixed wheel; its sliding row belongs to `C1*`.
pub(super) fn constraints(alpha: &Expr, beta: &Expr, l: &Expr, r: &Expr) -> Constraints {
    Constraints {
        rolling: Some(rolling(alpha, beta, l, r)),
        sliding: Some(Sliding {
            row: sliding_row(alpha, beta, l),
            steering_rate: None,
        }),
    }
}
