//! The symbolic core: an exact algebraic normal form for cancellation and
//! zero tests, an `egg` e-graph simplifier for compact forms, matrices on top,
//! and printers (plain text in the model language's syntax, and LaTeX).
//!
//! The pipeline for one expression is [`simplify`]: the normal form first
//! (exact: `sin(a)^2 + cos(a)^2` and `cos(pi/2)` vanish there), then the
//! e-graph, whose extraction picks the cheapest equivalent form. [`diff`]
//! differentiates, and takes Jacobians through the same pipeline.

pub(crate) mod build;
pub mod diff;
pub mod egraph;
pub mod exact;
pub mod latex;
pub mod matrix;
pub mod normal;
pub mod poly;
pub mod rules;

pub use matrix::{NullSpace, SymMatrix};

use crate::expr::Expr;

/// The simplified form of `e`: exact normal form, then the e-graph's
/// cheapest equivalent (`r*cos(phi)/2`, never a nested sum of zero terms).
pub fn simplify(e: &Expr) -> Expr {
    egraph::simplify(&normal::canonical(e))
}

/// Every entry simplified in one e-graph, so the results share the
/// subexpressions they have in common (`Expr::ptr_eq`).
pub fn simplify_all(es: &[Expr]) -> Vec<Expr> {
    let canonical: Vec<Expr> = es.iter().map(normal::canonical).collect();
    egraph::simplify_all(&canonical)
}

/// The e-graph pass over entries already in normal form. A product in
/// normal form (`r*cos(phi)/2`) is already the cheapest form of its value, so
/// only entries with a sum in them go through the e-graph, all in one; an
/// entry that one does not improve gets an e-graph of its own, because the
/// shared one can reach its node bound before a long entry saturates (a
/// steered robot's `sin(a)*cos(b) - sin(b)*cos(a)` becomes `sin(a - b)` only
/// alone). A form replaces an entry only when it needs fewer operations (the
/// normal form's term order reads better at equal cost).
pub fn polish_all(es: &[Expr]) -> Vec<Expr> {
    let sums: Vec<usize> = (0..es.len()).filter(|&i| has_sum(&es[i])).collect();
    let mut out = es.to_vec();
    if sums.is_empty() {
        return out;
    }
    let shared = egraph::simplify_all(&sums.iter().map(|&i| es[i].clone()).collect::<Vec<_>>());
    for (&i, e) in sums.iter().zip(shared) {
        let e = tidy(&e);
        if e.op_count() < out[i].op_count() {
            out[i] = e;
        } else if sums.len() > 1 {
            let own = tidy(&egraph::simplify(&es[i]));
            if own.op_count() < out[i].op_count() {
                out[i] = own;
            }
        }
    }
    out
}

/// Signs and numeric factors where a reader looks for them: `4*w`, not
/// `w*4`; `-2*x`, not `2*(-x)`; `-(a*x)`, not `(-a)*x`; `a - 4*x` and
/// `a - b*x`, not `a + (-4*x)` or `a + (-b*x)`. Same value,
/// never more operations.
fn tidy(e: &Expr) -> Expr {
    use crate::expr::ExprKind::*;
    use num_traits::Signed;
    let negative_num = |x: &Expr| x.as_rational().filter(|r| r.is_negative()).cloned();
    match e.kind() {
        Num(_) | Pi | Sym(_) => e.clone(),
        Neg(a) => -tidy(a),
        Pow(a, n) => tidy(a).pow(*n),
        Func(f, a) => Expr::func(*f, tidy(a)),
        Func2(f, a, b) => Expr::func2(*f, tidy(a), tidy(b)),
        Div(a, b) => tidy(a) / tidy(b),
        Mul(a, b) => {
            let (a, b) = (tidy(a), tidy(b));
            let (a, b) = if b.as_rational().is_some() && a.as_rational().is_none() {
                (b, a)
            } else {
                (a, b)
            };
            match (a.as_rational(), a.kind(), b.kind()) {
                (Some(c), _, Neg(inner)) => Expr::rational(-c.clone()) * inner.clone(),
                (_, _, Neg(inner)) => -(a.clone() * inner.clone()),
                (None, Neg(inner), _) => -(inner.clone() * b.clone()),
                (Some(c), _, _) if c == &-num_rational::BigRational::from_integer(1.into()) => -b,
                _ => a * b,
            }
        }
        Add(a, b) => {
            let (a, b) = (tidy(a), tidy(b));
            if let Neg(x) = b.kind() {
                return a - x.clone();
            }
            if let Mul(c, x) = b.kind() {
                if let Some(c) = negative_num(c) {
                    let magnitude = -c;
                    let term = if magnitude == num_rational::BigRational::from_integer(1.into()) {
                        x.clone()
                    } else {
                        Expr::rational(magnitude) * x.clone()
                    };
                    return a - term;
                }
            }
            a + b
        }
        Sub(a, b) => tidy(a) - tidy(b),
    }
}

fn has_sum(e: &Expr) -> bool {
    use crate::expr::ExprKind::*;
    match e.kind() {
        Num(_) | Pi | Sym(_) => false,
        Add(..) | Sub(..) => true,
        Neg(a) | Pow(a, _) | Func(_, a) => has_sum(a),
        Mul(a, b) | Div(a, b) | Func2(_, a, b) => has_sum(a) || has_sum(b),
    }
}

impl SymMatrix {
    /// Every entry through [`polish_all`] (entries already in normal form).
    pub fn polished(&self) -> SymMatrix {
        SymMatrix::new(self.nrows(), self.ncols(), polish_all(self.entries()))
    }

    /// Every entry through [`simplify_all`], in one e-graph.
    pub fn simplified(&self) -> SymMatrix {
        SymMatrix::new(self.nrows(), self.ncols(), simplify_all(self.entries()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_expr;

    fn simplified(src: &str) -> String {
        simplify(&parse_expr(src).unwrap()).to_string()
    }

    #[test]
    fn tidy_moves_a_factor_sign_in_front_of_the_term() {
        let (x, y, z) = (Expr::sym("x"), Expr::sym("y"), Expr::sym("z"));
        let raw = x.clone() + (-y.clone()) * z.clone();
        assert_eq!(raw.to_string(), "x + (-y*z)");
        assert_eq!(tidy(&raw).to_string(), "x - y*z");
        assert_eq!(tidy(&((-y) * z)).to_string(), "-y*z");
        assert!(tidy(&raw).op_count() <= raw.op_count());
    }

    #[test]
    fn polishing_keeps_products_and_values() {
        let es: Vec<Expr> = ["r*cos(phi)/2", "cos(phi)/r - sin(phi)/r", "x*y + x*z"]
            .iter()
            .map(|s| normal::canonical(&parse_expr(s).unwrap()))
            .collect();
        let out = polish_all(&es);
        assert_eq!(out[0].to_string(), "r*cos(phi)/2");
        for (a, b) in es.iter().zip(&out) {
            assert!(normal::equivalent(a, b), "{a} vs {b}");
            assert!(b.op_count() <= a.op_count(), "{a} vs {b}");
        }
    }

    #[test]
    fn the_pipeline_cancels_and_prints_compactly() {
        assert_eq!(simplified("r*cos(phi)*(1/2) + 0*r"), "r*cos(phi)/2");
        assert_eq!(simplified("sin(a)^2 + cos(a)^2"), "1");
        assert_eq!(simplified("-b*cos(pi)"), "b");
        assert_eq!(simplified("(-b*r)/(-2*b)"), "r/2");
        assert_eq!(simplified("r/2/b"), "r/(2*b)");
        assert_eq!(simplified("cos(pi/2)*x + sin(pi/2)*y"), "y");
    }
}
