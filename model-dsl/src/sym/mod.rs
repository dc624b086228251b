//! The symbolic core: an exact algebraic normal form for cancellation and
//! zero tests, an `egg` e-graph simplifier for compact forms, matrices on top,
//! and printers (plain text in the model language's syntax, and LaTeX).
//!
//! The pipeline for one expression is [`simplify`]: the normal form first
//! (exact: `sin(a)^2 + cos(a)^2` and `cos(pi/2)` vanish there), then the
//! e-graph, whose extraction picks the cheapest equivalent form.

pub mod egraph;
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

impl SymMatrix {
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
    fn the_pipeline_cancels_and_prints_compactly() {
        assert_eq!(simplified("r*cos(phi)*(1/2) + 0*r"), "r*cos(phi)/2");
        assert_eq!(simplified("sin(a)^2 + cos(a)^2"), "1");
        assert_eq!(simplified("-b*cos(pi)"), "b");
        assert_eq!(simplified("(-b*r)/(-2*b)"), "r/2");
        assert_eq!(simplified("r/2/b"), "r/(2*b)");
        assert_eq!(simplified("cos(pi/2)*x + sin(pi/2)*y"), "y");
    }
}
