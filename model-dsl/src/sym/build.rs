//! Arithmetic that does not write literal zeros and ones, so that derived
//! trees (products of matrices, derivatives, stages of a step) stay the size
//! a person would write them before any simplification.

use crate::expr::{Expr, ExprKind};

/// `a + b`; `a - x` when `b` is `-x`.
pub(crate) fn add(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero_literal() {
        b.clone()
    } else if b.is_zero_literal() {
        a.clone()
    } else if let ExprKind::Neg(x) = b.kind() {
        a - x
    } else {
        a + b
    }
}

/// `a - b`.
pub(crate) fn sub(a: &Expr, b: &Expr) -> Expr {
    if b.is_zero_literal() {
        a.clone()
    } else if a.is_zero_literal() {
        neg(b)
    } else {
        a - b
    }
}

/// `-a`; `x` when `a` is `-x`.
pub(crate) fn neg(a: &Expr) -> Expr {
    match a.kind() {
        _ if a.is_zero_literal() => a.clone(),
        ExprKind::Neg(x) => x.clone(),
        _ => -a,
    }
}

/// `a * b`.
pub(crate) fn mul(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero_literal() || b.is_zero_literal() {
        Expr::zero()
    } else if a.is_one_literal() {
        b.clone()
    } else if b.is_one_literal() {
        a.clone()
    } else {
        a * b
    }
}

/// `a / b`.
pub(crate) fn div(a: &Expr, b: &Expr) -> Expr {
    if a.is_zero_literal() || b.is_one_literal() {
        a.clone()
    } else {
        a / b
    }
}
