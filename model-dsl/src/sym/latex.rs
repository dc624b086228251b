//! LaTeX printing of expressions and matrices, for reports and for
//! comparing a derivation with the paper's typeset equations (eq. 13, 19).
//!
//! Quotients are `\frac{..}{..}`, functions `\cos(\varphi)`, powers of
//! trigonometric functions `\sin^{2}(\varphi)`, and symbol names are split
//! at their first `_` into a base (a Greek letter when it names one) and a
//! subscript: `theta_right` is `\theta_{right}`, `mu_k` is `\mu_{k}`.

use crate::expr::{Expr, ExprKind, Func, Func2};
use crate::sym::SymMatrix;
use num_traits::Signed;

/// The expression as LaTeX math (without surrounding `$`).
pub fn to_latex(e: &Expr) -> String {
    match e.kind() {
        ExprKind::Num(r) => {
            let sign = if r.is_negative() { "-" } else { "" };
            let r = r.abs();
            if r.is_integer() {
                format!("{sign}{}", r.numer())
            } else {
                format!("{sign}\\frac{{{}}}{{{}}}", r.numer(), r.denom())
            }
        }
        ExprKind::Pi => "\\pi".to_string(),
        ExprKind::Sym(s) => symbol(s),
        ExprKind::Neg(a) => format!("-{}", operand(a, |s| s == Shape::Sum, true)),
        ExprKind::Add(a, b) => match b.kind() {
            ExprKind::Neg(inner) => format!(
                "{} - {}",
                to_latex(a),
                operand(inner, |s| s == Shape::Sum, true)
            ),
            ExprKind::Num(r) if r.is_negative() => {
                format!(
                    "{} - {}",
                    to_latex(a),
                    to_latex(&Expr::rational(-r.clone()))
                )
            }
            _ => format!("{} + {}", to_latex(a), operand(b, |_| false, true)),
        },
        ExprKind::Sub(a, b) => format!(
            "{} - {}",
            to_latex(a),
            operand(b, |s| s == Shape::Sum, true)
        ),
        ExprKind::Mul(a, b) => {
            let left = operand(a, |s| s == Shape::Sum, false);
            let right = operand(b, |s| s == Shape::Sum, true);
            // Juxtaposed digits would read as one number: `2 \cdot 3`.
            let join = if right.starts_with(|c: char| c.is_ascii_digit()) {
                " \\cdot "
            } else {
                " "
            };
            format!("{left}{join}{right}")
        }
        ExprKind::Div(a, b) => format!("\\frac{{{}}}{{{}}}", to_latex(a), to_latex(b)),
        ExprKind::Pow(a, n) => match a.kind() {
            ExprKind::Func(f @ (Func::Sin | Func::Cos | Func::Tan), arg) if *n > 0 => {
                format!("\\{}^{{{n}}}({})", f.name(), to_latex(arg))
            }
            _ => format!("{}^{{{n}}}", operand(a, |s| s != Shape::Atom, true)),
        },
        ExprKind::Func(f, a) => match f {
            Func::Sqrt => format!("\\sqrt{{{}}}", to_latex(a)),
            Func::Abs => format!("\\left|{}\\right|", to_latex(a)),
            Func::Sin | Func::Cos | Func::Tan | Func::Exp => {
                format!("\\{}({})", f.name(), to_latex(a))
            }
            Func::Atan => format!("\\arctan({})", to_latex(a)),
            Func::Asin => format!("\\arcsin({})", to_latex(a)),
            Func::Acos => format!("\\arccos({})", to_latex(a)),
        },
        ExprKind::Func2(Func2::Atan2, a, b) => {
            format!("\\operatorname{{atan2}}({}, {})", to_latex(a), to_latex(b))
        }
        ExprKind::Func2(Func2::Hypot, a, b) => {
            format!("\\sqrt{{{}}}", to_latex(&(a.pow(2) + b.pow(2))))
        }
    }
}

/// The matrix as a LaTeX `bmatrix`, one row per line.
pub fn matrix_to_latex(m: &SymMatrix) -> String {
    let rows: Vec<String> = (0..m.nrows())
        .map(|i| {
            let entries: Vec<String> = (0..m.ncols()).map(|j| to_latex(m.get(i, j))).collect();
            entries.join(" & ")
        })
        .collect();
    format!(
        "\\begin{{bmatrix}}\n{}\n\\end{{bmatrix}}",
        rows.join(" \\\\\n")
    )
}

/// How a node prints at the top.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shape {
    /// `a + b`, `a - b`.
    Sum,
    /// Juxtaposed factors, a power, a quotient, a negation, a fraction:
    /// what a power's base must not be bare.
    Compound,
    /// A symbol, a non-negative integer, a function.
    Atom,
}

fn shape(e: &Expr) -> Shape {
    match e.kind() {
        ExprKind::Add(..) | ExprKind::Sub(..) => Shape::Sum,
        ExprKind::Num(r) if r.is_integer() && !r.is_negative() => Shape::Atom,
        ExprKind::Pi | ExprKind::Sym(_) | ExprKind::Func(..) | ExprKind::Func2(..) => Shape::Atom,
        _ => Shape::Compound,
    }
}

/// `e` in LaTeX, in parentheses when `parens` says so of its shape, or when
/// `minus` is set and the text starts with a minus (`a \left(-b\right)`).
fn operand(e: &Expr, parens: impl Fn(Shape) -> bool, minus: bool) -> String {
    let text = to_latex(e);
    if parens(shape(e)) || (minus && text.starts_with('-')) {
        format!("\\left({text}\\right)")
    } else {
        text
    }
}

/// Greek letter names, spelled as in LaTeX; `phi` and `epsilon` take their
/// `\var` forms, as the paper typesets them.
const GREEK: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "zeta", "eta", "theta", "iota", "kappa", "lambda", "mu",
    "nu", "xi", "rho", "sigma", "tau", "upsilon", "chi", "psi", "omega", "Gamma", "Delta", "Theta",
    "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi", "Psi", "Omega",
];

/// A symbol name as LaTeX: `phi -> \varphi`, `theta_right ->
/// \theta_{right}`, `omega -> \omega`, `x -> x`, `force -> \mathrm{force}`.
fn symbol(name: &str) -> String {
    let (base, sub) = match name.split_once('_') {
        Some((base, sub)) if !base.is_empty() && !sub.is_empty() => (base, Some(sub)),
        _ => (name, None),
    };
    let base = match base {
        "phi" => "\\varphi".to_string(),
        "epsilon" => "\\varepsilon".to_string(),
        g if GREEK.contains(&g) => format!("\\{g}"),
        one if one.chars().count() == 1 => one.to_string(),
        word => format!("\\mathrm{{{}}}", word.replace('_', "\\_")),
    };
    match sub {
        Some(sub) => format!("{base}_{{{}}}", sub.replace('_', "\\_")),
        None => base,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::egraph::reader::expr;

    fn latex(text: &str) -> String {
        to_latex(&expr(text))
    }

    #[test]
    fn eq_19_entry() {
        assert_eq!(latex("r*cos(phi)/2"), "\\frac{r \\cos(\\varphi)}{2}");
    }

    #[test]
    fn symbols_become_greek_with_subscripts() {
        assert_eq!(latex("theta_right"), "\\theta_{right}");
        assert_eq!(latex("beta_front"), "\\beta_{front}");
        assert_eq!(latex("omega*mu_k"), "\\omega \\mu_{k}");
        assert_eq!(latex("x_dot_G"), "x_{dot\\_G}");
        assert_eq!(latex("force"), "\\mathrm{force}");
        assert_eq!(latex("pi/2"), "\\frac{\\pi}{2}");
    }

    #[test]
    fn operators_and_functions() {
        assert_eq!(
            latex("sin(phi)^2 + cos(phi)^2"),
            "\\sin^{2}(\\varphi) + \\cos^{2}(\\varphi)"
        );
        assert_eq!(latex("-(a + b)*c"), "-\\left(a + b\\right) c");
        assert_eq!(latex("a - (b - c)"), "a - \\left(b - c\\right)");
        assert_eq!(latex("2*3"), "2 \\cdot 3");
        assert_eq!(latex("a*(-b)"), "a \\left(-b\\right)");
        assert_eq!(
            latex("sqrt(2)/2 - abs(x)"),
            "\\frac{\\sqrt{2}}{2} - \\left|x\\right|"
        );
        assert_eq!(latex("(a/b)^2"), "\\left(\\frac{a}{b}\\right)^{2}");
        assert_eq!(latex("a + -b*c"), "a + \\left(-b c\\right)");
        assert_eq!(to_latex(&Expr::frac(-1, 2)), "-\\frac{1}{2}");
        assert_eq!(latex("x^(-1)"), "x^{-1}");
        assert_eq!(
            latex("atan2(y, x) + asin(a) - acos(b)*atan(c)"),
            "\\operatorname{atan2}(y, x) + \\arcsin(a) - \\arccos(b) \\arctan(c)"
        );
        assert_eq!(
            latex("hypot(L, 2*w)"),
            "\\sqrt{L^{2} + \\left(2 w\\right)^{2}}"
        );
    }

    #[test]
    fn two_by_two_matrix() {
        let m = SymMatrix::from_rows(
            vec![
                vec![expr("r*cos(phi)/2"), expr("r*cos(phi)/2")],
                vec![expr("r/(2*b)"), expr("-r/(2*b)")],
            ],
            2,
        );
        assert_eq!(
            matrix_to_latex(&m),
            "\\begin{bmatrix}\n\
             \\frac{r \\cos(\\varphi)}{2} & \\frac{r \\cos(\\varphi)}{2} \\\\\n\
             \\frac{r}{2 b} & \\frac{-r}{2 b}\n\
             \\end{bmatrix}"
        );
    }
}
