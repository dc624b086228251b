//! Symbolic differentiation: `d/dx` of an expression, exact, and the
//! Jacobian of a list of expressions simplified like every derived matrix.
//!
//! [`derivative`] applies the rules of calculus node by node (sum, product,
//! quotient and power rules, the chain rule through `sin cos tan sqrt exp
//! abs`), sharing the work for sub-trees shared by pointer, so the derivative
//! of a derivation's DAG stays a DAG. Two functions of the language are not
//! smooth everywhere, and are differentiated on their smooth branches:
//!
//! - `abs(a)' = sgn(a) a'`, exact wherever `a != 0`;
//! - the sign, written `a/abs(a)` ([`sgn`]: the language has no `sgn`, and
//!   this is its value wherever it is defined), has derivative `0`: it is
//!   constant on each side of `a = 0`. The friction law of eq. (28) is
//!   written with it, so its derivative in a slipping mode is exact.
//!
//! [`jacobian`] takes every entry through the normal form, then the e-graph
//! ([`super::polish_all`]), the pipeline `derive` uses for its matrices; the
//! normal form knows `abs(u)^2 = u^2`, so `sgn(v)^2` cancels to `1`.

use super::build::{add, div, mul, neg};
use super::normal::canonical;
use super::SymMatrix;
use crate::expr::{Expr, ExprKind, Func, Func2};
use std::collections::HashMap;

/// The sign of `a` on its smooth branches, as the language writes it:
/// `a/abs(a)` (`+1` for `a > 0`, `-1` for `a < 0`, undefined at `0`).
pub fn sgn(a: &Expr) -> Expr {
    a / &a.abs()
}

/// `d e / d var`, exact and unsimplified (literal zeros and ones are not
/// written, so the tree stays the size a person would write it).
pub fn derivative(e: &Expr, var: &str) -> Expr {
    Differentiator {
        var,
        memo: HashMap::new(),
    }
    .run(e)
}

/// The Jacobian `d outputs_i / d vars_j` (`outputs.len() x vars.len()`),
/// every entry in the normal form and then through the e-graph pass.
pub fn jacobian(outputs: &[Expr], vars: &[String]) -> SymMatrix {
    let entries: Vec<Expr> = outputs
        .iter()
        .flat_map(|e| vars.iter().map(move |v| canonical(&derivative(e, v))))
        .collect();
    SymMatrix::new(outputs.len(), vars.len(), entries).polished()
}

/// Whether `e` is `a/abs(a)`, the sign of `a`.
fn is_sign(e: &Expr) -> bool {
    match e.kind() {
        ExprKind::Div(a, b) => matches!(b.kind(), ExprKind::Func(Func::Abs, inner) if inner == a),
        _ => false,
    }
}

struct Differentiator<'a> {
    var: &'a str,
    memo: HashMap<*const ExprKind, Expr>,
}

impl Differentiator<'_> {
    fn run(&mut self, e: &Expr) -> Expr {
        let key = e.as_ptr();
        if let Some(d) = self.memo.get(&key) {
            return d.clone();
        }
        let d = self.rule(e);
        self.memo.insert(key, d.clone());
        d
    }

    fn rule(&mut self, e: &Expr) -> Expr {
        match e.kind() {
            ExprKind::Num(_) | ExprKind::Pi => Expr::zero(),
            ExprKind::Sym(s) if s == self.var => Expr::one(),
            ExprKind::Sym(_) => Expr::zero(),
            ExprKind::Neg(a) => neg(&self.run(a)),
            ExprKind::Add(a, b) => add(&self.run(a), &self.run(b)),
            ExprKind::Sub(a, b) => {
                let (da, db) = (self.run(a), self.run(b));
                add(&da, &neg(&db))
            }
            ExprKind::Mul(a, b) => {
                let (da, db) = (self.run(a), self.run(b));
                add(&mul(&da, b), &mul(a, &db))
            }
            ExprKind::Div(..) if is_sign(e) => Expr::zero(),
            ExprKind::Div(a, b) => {
                let (da, db) = (self.run(a), self.run(b));
                if db.is_zero_literal() {
                    div(&da, b)
                } else {
                    div(&add(&mul(&da, b), &neg(&mul(a, &db))), &b.pow(2))
                }
            }
            ExprKind::Pow(a, n) => {
                let da = self.run(a);
                let outer = match n {
                    0 => Expr::zero(),
                    1 => Expr::one(),
                    2 => Expr::int(2) * a.clone(),
                    _ => Expr::int(i64::from(*n)) * a.pow(n - 1),
                };
                mul(&outer, &da)
            }
            ExprKind::Func(f, a) => {
                let da = self.run(a);
                if da.is_zero_literal() {
                    return da;
                }
                let outer = match f {
                    Func::Sin => a.cos(),
                    Func::Cos => -a.sin(),
                    Func::Tan => Expr::one() + a.tan().pow(2),
                    Func::Sqrt => Expr::one() / (Expr::int(2) * a.sqrt()),
                    Func::Exp => e.clone(),
                    Func::Abs => sgn(a),
                    Func::Atan => Expr::one() / (Expr::one() + a.pow(2)),
                    Func::Asin => Expr::one() / (Expr::one() - a.pow(2)).sqrt(),
                    Func::Acos => -(Expr::one() / (Expr::one() - a.pow(2)).sqrt()),
                };
                mul(&outer, &da)
            }
            ExprKind::Func2(f, a, b) => {
                let (da, db) = (self.run(a), self.run(b));
                match f {
                    // d atan2(a, b) = (b da - a db) / (a^2 + b^2)
                    Func2::Atan2 => div(
                        &add(&mul(b, &da), &neg(&mul(a, &db))),
                        &(a.pow(2) + b.pow(2)),
                    ),
                    // d hypot(a, b) = (a da + b db) / hypot(a, b)
                    Func2::Hypot => div(&add(&mul(a, &da), &mul(b, &db)), e),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_expr;

    fn d(src: &str, var: &str) -> Expr {
        derivative(&parse_expr(src).unwrap(), var)
    }

    /// `d/dvar src` simplified prints as `expected`.
    macro_rules! derivative_case {
        ($name:ident, $src:expr, $var:expr => $expected:expr) => {
            #[test]
            fn $name() {
                let m = jacobian(&[parse_expr($src).unwrap()], &[$var.to_string()]);
                assert_eq!(m.get(0, 0).to_string(), $expected, "d/d{} {}", $var, $src);
            }
        };
    }

    derivative_case!(constant, "r*cos(phi)/2", "x" => "0");
    derivative_case!(chain_through_cos, "r*cos(phi)/2", "phi" => "-r*sin(phi)/2");
    derivative_case!(product, "x*sin(x)", "x" => "x*cos(x) + sin(x)");
    derivative_case!(quotient, "1/x", "x" => "-1/x^2");
    derivative_case!(power, "(x + 1)^3", "x" => "3*x^2 + 6*x + 3");
    derivative_case!(tangent, "tan(x)", "x" => "1/cos(x)^2");
    derivative_case!(square_root, "sqrt(x)", "x" => "1/(2*sqrt(x))");
    derivative_case!(exponential, "exp(-c*x)", "x" => "-c*exp(-c*x)");
    derivative_case!(absolute_value, "abs(x)", "x" => "x/abs(x)");
    derivative_case!(arc_tangent, "atan(x)", "x" => "1/(x^2 + 1)");
    derivative_case!(arc_tangent_of_a_point, "atan2(y, x)", "x" => "-y/(x^2 + y^2)");
    derivative_case!(hypotenuse, "hypot(x, y)", "x" => "x/hypot(x, y)");
    derivative_case!(sign_is_flat, "x/abs(x)", "x" => "0");
    derivative_case!(
        friction_law_on_its_smooth_branch,
        "v/abs(v)*(fk + (fs - fk)*exp(-c*abs(v))) + mu*v", "v" => "c*exp(-c*abs(v))*(fk - fs) + mu"
    );

    /// Every rule against a central difference at a point off every kink.
    #[test]
    fn derivatives_match_central_differences() {
        let cases = [
            "sin(x)*cos(2*x) - tan(x/3)",
            "sqrt(1 + x^2)*exp(-x)",
            "abs(x - 2)*x^(-2)",
            "(x - 2)/abs(x - 2)*(3 + exp(-abs(x - 2))) + x",
            "y*x^4/(1 + y*x)",
            "atan(x^2)*asin(x/2) + acos(x - 1/2)",
            "atan2(y*x, 1 - x)*hypot(x, y^2)",
        ];
        let (x0, y0, step) = (0.7, 1.3, 1e-5);
        for src in cases {
            let e = parse_expr(src).unwrap();
            let at = |x: f64| e.eval(&|s| Some(if s == "x" { x } else { y0 })).unwrap();
            let fd = (at(x0 + step) - at(x0 - step)) / (2.0 * step);
            let exact = d(src, "x")
                .eval(&|s| Some(if s == "x" { x0 } else { y0 }))
                .unwrap();
            assert!(
                (exact - fd).abs() <= 1e-8 * (1.0 + fd.abs()),
                "{src}: {exact} vs {fd}"
            );
        }
    }

    /// A tree with 2^40 paths but 80 distinct nodes: differentiated node by
    /// node it would never finish; its derivative is again a small DAG.
    #[test]
    fn shared_subtrees_are_differentiated_once() {
        let x = Expr::sym("x");
        let mut e = x.clone();
        for _ in 0..40 {
            e = &e * &e.sin();
        }
        let tape = crate::eval::Tape::compile(&[derivative(&e, "x")], &["x".into()]).unwrap();
        assert!(tape.op_counts().total() < 1000);
        let mut small = x.clone();
        for _ in 0..3 {
            small = &small * &small.sin();
        }
        let small_tape = crate::eval::Tape::compile(&[derivative(&small, "x")], &["x".into()]);
        let value = small_tape.unwrap().eval_vec(&[0.4])[0];
        let step = 1e-6;
        let at = |v: f64| small.eval(&|_| Some(v)).unwrap();
        assert!((value - (at(0.4 + step) - at(0.4 - step)) / (2.0 * step)).abs() < 1e-8);
    }
}
