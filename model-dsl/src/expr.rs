//! Symbolic expressions: the one expression type every derivation, printer,
//! simplifier and evaluator in chassis shares.
//!
//! An [`Expr`] is an immutable tree behind an `Rc`, so cloning is cheap and
//! common subtrees are shared by pointer. Numbers are exact rationals (`0.05`
//! in a model file is exactly `1/20`), `pi` is a constant of its own, so that
//! `cos(pi/2)` can be simplified to exactly `0`.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::BTreeSet;
use std::fmt;
use std::rc::Rc;

/// A unary function of the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    Sin,
    Cos,
    Tan,
    Sqrt,
    Exp,
    Abs,
    Atan,
    Asin,
    Acos,
}

impl Func {
    /// All functions, in the order the grammar lists them.
    pub const ALL: [Func; 9] = [
        Func::Sin,
        Func::Cos,
        Func::Tan,
        Func::Sqrt,
        Func::Exp,
        Func::Abs,
        Func::Atan,
        Func::Asin,
        Func::Acos,
    ];

    /// The name as written in a model file.
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Sqrt => "sqrt",
            Func::Exp => "exp",
            Func::Abs => "abs",
            Func::Atan => "atan",
            Func::Asin => "asin",
            Func::Acos => "acos",
        }
    }

    /// The function a model file names `name`, if any.
    pub fn from_name(name: &str) -> Option<Func> {
        Func::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The real domain, for the functions not defined everywhere.
    pub fn domain(self) -> Option<&'static str> {
        match self {
            Func::Sqrt => Some("[0, inf)"),
            Func::Asin | Func::Acos => Some("[-1, 1]"),
            _ => None,
        }
    }

    /// Whether `x` is outside the function's real domain (`asin(2)`,
    /// `sqrt(-1)`), where [`Func::apply`] gives NaN.
    pub fn outside_domain(self, x: f64) -> bool {
        match self {
            Func::Sqrt => x < 0.0,
            Func::Asin | Func::Acos => x.abs() > 1.0,
            _ => false,
        }
    }

    /// The function applied to a float.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Sqrt => x.sqrt(),
            Func::Exp => x.exp(),
            Func::Abs => x.abs(),
            Func::Atan => x.atan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
        }
    }
}

/// A function of two arguments in the expression language.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func2 {
    /// `atan2(a, b)`: the angle of the point `(b, a)`, as libm's.
    Atan2,
    /// `hypot(a, b) = sqrt(a^2 + b^2)`.
    Hypot,
}

impl Func2 {
    /// All functions of two arguments, in the order the grammar lists them.
    pub const ALL: [Func2; 2] = [Func2::Atan2, Func2::Hypot];

    /// The name as written in a model file.
    pub fn name(self) -> &'static str {
        match self {
            Func2::Atan2 => "atan2",
            Func2::Hypot => "hypot",
        }
    }

    /// The function a model file names `name`, if any.
    pub fn from_name(name: &str) -> Option<Func2> {
        Func2::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The function applied to two floats.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Func2::Atan2 => a.atan2(b),
            Func2::Hypot => a.hypot(b),
        }
    }
}

/// One node of an expression tree.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ExprKind {
    /// An exact rational number.
    Num(BigRational),
    /// The constant `pi`.
    Pi,
    /// A named symbol: a parameter, a coordinate, a velocity.
    Sym(String),
    Neg(Expr),
    Add(Expr, Expr),
    Sub(Expr, Expr),
    Mul(Expr, Expr),
    Div(Expr, Expr),
    /// An integer power.
    Pow(Expr, i32),
    Func(Func, Expr),
    Func2(Func2, Expr, Expr),
}

/// A symbolic expression (cheap to clone).
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Expr(Rc<ExprKind>);

/// Why an expression could not be evaluated to a number.
#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// A symbol had no value.
    Unbound(String),
    /// A function applied outside its real domain (`asin(2)`).
    Domain { func: Func, arg: f64 },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::Unbound(name) => write!(f, "`{name}` has no value"),
            EvalError::Domain { func, arg } => write!(
                f,
                "`{}` is not defined at {arg} (its domain is {})",
                func.name(),
                func.domain().unwrap_or("the reals")
            ),
        }
    }
}

impl std::error::Error for EvalError {}

impl Expr {
    pub fn new(kind: ExprKind) -> Expr {
        Expr(Rc::new(kind))
    }

    pub fn kind(&self) -> &ExprKind {
        &self.0
    }

    /// Whether two handles point at the same node (not just equal trees).
    pub fn ptr_eq(&self, other: &Expr) -> bool {
        Rc::ptr_eq(&self.0, &other.0)
    }

    /// The address of this node, an identity for memo tables that must not
    /// hash whole (possibly heavily shared) trees.
    pub fn as_ptr(&self) -> *const ExprKind {
        Rc::as_ptr(&self.0)
    }

    pub fn sym(name: impl Into<String>) -> Expr {
        Expr::new(ExprKind::Sym(name.into()))
    }

    pub fn int(n: i64) -> Expr {
        Expr::rational(BigRational::from_integer(BigInt::from(n)))
    }

    /// The exact fraction `p/q`; `q` must not be zero.
    pub fn frac(p: i64, q: i64) -> Expr {
        Expr::rational(BigRational::new(BigInt::from(p), BigInt::from(q)))
    }

    pub fn rational(r: BigRational) -> Expr {
        Expr::new(ExprKind::Num(r))
    }

    pub fn zero() -> Expr {
        Expr::int(0)
    }

    pub fn one() -> Expr {
        Expr::int(1)
    }

    pub fn pi() -> Expr {
        Expr::new(ExprKind::Pi)
    }

    pub fn func(f: Func, arg: Expr) -> Expr {
        Expr::new(ExprKind::Func(f, arg))
    }

    pub fn sin(&self) -> Expr {
        Expr::func(Func::Sin, self.clone())
    }

    pub fn cos(&self) -> Expr {
        Expr::func(Func::Cos, self.clone())
    }

    pub fn tan(&self) -> Expr {
        Expr::func(Func::Tan, self.clone())
    }

    pub fn sqrt(&self) -> Expr {
        Expr::func(Func::Sqrt, self.clone())
    }

    pub fn exp(&self) -> Expr {
        Expr::func(Func::Exp, self.clone())
    }

    pub fn abs(&self) -> Expr {
        Expr::func(Func::Abs, self.clone())
    }

    pub fn atan(&self) -> Expr {
        Expr::func(Func::Atan, self.clone())
    }

    pub fn asin(&self) -> Expr {
        Expr::func(Func::Asin, self.clone())
    }

    pub fn acos(&self) -> Expr {
        Expr::func(Func::Acos, self.clone())
    }

    pub fn func2(f: Func2, a: Expr, b: Expr) -> Expr {
        Expr::new(ExprKind::Func2(f, a, b))
    }

    /// `atan2(self, x)`: the angle of the point `(x, self)`.
    pub fn atan2(&self, x: &Expr) -> Expr {
        Expr::func2(Func2::Atan2, self.clone(), x.clone())
    }

    /// `hypot(self, b)`.
    pub fn hypot(&self, b: &Expr) -> Expr {
        Expr::func2(Func2::Hypot, self.clone(), b.clone())
    }

    pub fn pow(&self, n: i32) -> Expr {
        Expr::new(ExprKind::Pow(self.clone(), n))
    }

    /// The rational value, if this node is a number.
    pub fn as_rational(&self) -> Option<&BigRational> {
        match self.kind() {
            ExprKind::Num(r) => Some(r),
            _ => None,
        }
    }

    /// Whether this node is literally the number zero (no simplification).
    pub fn is_zero_literal(&self) -> bool {
        self.as_rational().is_some_and(Zero::is_zero)
    }

    /// Whether this node is literally the number one (no simplification).
    pub fn is_one_literal(&self) -> bool {
        self.as_rational().is_some_and(One::is_one)
    }

    /// Evaluates to a float, looking symbols up in `env`.
    pub fn eval(&self, env: &dyn Fn(&str) -> Option<f64>) -> Result<f64, EvalError> {
        Ok(match self.kind() {
            ExprKind::Num(r) => rational_to_f64(r),
            ExprKind::Pi => std::f64::consts::PI,
            ExprKind::Sym(s) => env(s).ok_or_else(|| EvalError::Unbound(s.clone()))?,
            ExprKind::Neg(a) => -a.eval(env)?,
            ExprKind::Add(a, b) => a.eval(env)? + b.eval(env)?,
            ExprKind::Sub(a, b) => a.eval(env)? - b.eval(env)?,
            ExprKind::Mul(a, b) => a.eval(env)? * b.eval(env)?,
            ExprKind::Div(a, b) => a.eval(env)? / b.eval(env)?,
            ExprKind::Pow(a, n) => a.eval(env)?.powi(*n),
            ExprKind::Func(f, a) => f.apply(a.eval(env)?),
            ExprKind::Func2(f, a, b) => f.apply(a.eval(env)?, b.eval(env)?),
        })
    }

    /// Evaluates to a float like [`Expr::eval`], and refuses a function
    /// applied outside its real domain (`asin(2)`, `sqrt(-1)`) instead of
    /// giving NaN: the evaluation of a model's values at a point.
    pub fn eval_checked(&self, env: &dyn Fn(&str) -> Option<f64>) -> Result<f64, EvalError> {
        let go = |e: &Expr| e.eval_checked(env);
        Ok(match self.kind() {
            ExprKind::Func(f, a) => {
                let x = go(a)?;
                if f.outside_domain(x) {
                    return Err(EvalError::Domain { func: *f, arg: x });
                }
                f.apply(x)
            }
            ExprKind::Neg(a) => -go(a)?,
            ExprKind::Add(a, b) => go(a)? + go(b)?,
            ExprKind::Sub(a, b) => go(a)? - go(b)?,
            ExprKind::Mul(a, b) => go(a)? * go(b)?,
            ExprKind::Div(a, b) => go(a)? / go(b)?,
            ExprKind::Pow(a, n) => go(a)?.powi(*n),
            ExprKind::Func2(f, a, b) => f.apply(go(a)?, go(b)?),
            ExprKind::Num(_) | ExprKind::Pi | ExprKind::Sym(_) => self.eval(env)?,
        })
    }

    /// Evaluates with the values in a map.
    pub fn eval_map(
        &self,
        values: &std::collections::BTreeMap<String, f64>,
    ) -> Result<f64, EvalError> {
        self.eval(&|s| values.get(s).copied())
    }

    /// The symbols the expression mentions, sorted.
    pub fn symbols(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.collect_symbols(&mut out);
        out
    }

    fn collect_symbols(&self, out: &mut BTreeSet<String>) {
        match self.kind() {
            ExprKind::Num(_) | ExprKind::Pi => {}
            ExprKind::Sym(s) => {
                out.insert(s.clone());
            }
            ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Func(_, a) => a.collect_symbols(out),
            ExprKind::Add(a, b)
            | ExprKind::Sub(a, b)
            | ExprKind::Mul(a, b)
            | ExprKind::Div(a, b)
            | ExprKind::Func2(_, a, b) => {
                a.collect_symbols(out);
                b.collect_symbols(out);
            }
        }
    }

    /// Whether `name` occurs in the expression.
    pub fn mentions(&self, name: &str) -> bool {
        match self.kind() {
            ExprKind::Num(_) | ExprKind::Pi => false,
            ExprKind::Sym(s) => s == name,
            ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Func(_, a) => a.mentions(name),
            ExprKind::Add(a, b)
            | ExprKind::Sub(a, b)
            | ExprKind::Mul(a, b)
            | ExprKind::Div(a, b)
            | ExprKind::Func2(_, a, b) => a.mentions(name) || b.mentions(name),
        }
    }

    /// Replaces every symbol for which `f` returns an expression.
    pub fn substitute(&self, f: &dyn Fn(&str) -> Option<Expr>) -> Expr {
        match self.kind() {
            ExprKind::Num(_) | ExprKind::Pi => self.clone(),
            ExprKind::Sym(s) => f(s).unwrap_or_else(|| self.clone()),
            ExprKind::Neg(a) => -a.substitute(f),
            ExprKind::Add(a, b) => a.substitute(f) + b.substitute(f),
            ExprKind::Sub(a, b) => a.substitute(f) - b.substitute(f),
            ExprKind::Mul(a, b) => a.substitute(f) * b.substitute(f),
            ExprKind::Div(a, b) => a.substitute(f) / b.substitute(f),
            ExprKind::Pow(a, n) => a.substitute(f).pow(*n),
            ExprKind::Func(g, a) => Expr::func(*g, a.substitute(f)),
            ExprKind::Func2(g, a, b) => Expr::func2(*g, a.substitute(f), b.substitute(f)),
        }
    }

    /// The derivative with respect to the symbol `var`, exact and
    /// unsimplified ([`crate::sym::diff::derivative`]).
    pub fn diff(&self, var: &str) -> Expr {
        crate::sym::diff::derivative(self, var)
    }

    /// The number of operations (each `+ - * /`, negation, power and function counts one).
    pub fn op_count(&self) -> usize {
        match self.kind() {
            ExprKind::Num(_) | ExprKind::Pi | ExprKind::Sym(_) => 0,
            ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Func(_, a) => 1 + a.op_count(),
            ExprKind::Add(a, b)
            | ExprKind::Sub(a, b)
            | ExprKind::Mul(a, b)
            | ExprKind::Div(a, b)
            | ExprKind::Func2(_, a, b) => 1 + a.op_count() + b.op_count(),
        }
    }
}

/// The nearest float to an exact rational.
pub fn rational_to_f64(r: &BigRational) -> f64 {
    match (r.numer().to_f64(), r.denom().to_f64()) {
        (Some(n), Some(d)) if n.is_finite() && d.is_finite() => n / d,
        _ => r.to_f64().unwrap_or(f64::NAN),
    }
}

/// The exact rational of a decimal literal such as `0.05`, `5e-4` or `20`.
pub fn parse_decimal(text: &str) -> Option<BigRational> {
    let text = text.trim().replace('_', "");
    let (mantissa, exponent) = match text.find(['e', 'E']) {
        Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
        None => (&text[..], 0),
    };
    let (int_part, frac_part) = match mantissa.find('.') {
        Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
        None => (mantissa, ""),
    };
    if int_part.is_empty() && frac_part.is_empty() {
        return None;
    }
    if !int_part
        .chars()
        .chain(frac_part.chars())
        .all(|c| c.is_ascii_digit())
    {
        return None;
    }
    let digits: BigInt = format!("{int_part}{frac_part}0").parse::<BigInt>().ok()? / 10;
    let scale = exponent - frac_part.len() as i64;
    let ten = BigInt::from(10);
    let pow = num_traits::pow(ten, scale.unsigned_abs() as usize);
    Some(if scale >= 0 {
        BigRational::from_integer(digits * pow)
    } else {
        BigRational::new(digits, pow)
    })
}

macro_rules! binary_op {
    ($trait:ident, $method:ident, $variant:ident) => {
        impl std::ops::$trait for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr {
                Expr::new(ExprKind::$variant(self, rhs))
            }
        }
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr {
                Expr::new(ExprKind::$variant(self.clone(), rhs.clone()))
            }
        }
    };
}

binary_op!(Add, add, Add);
binary_op!(Sub, sub, Sub);
binary_op!(Mul, mul, Mul);
binary_op!(Div, div, Div);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::new(ExprKind::Neg(self))
    }
}

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::new(ExprKind::Neg(self.clone()))
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Expr {
        Expr::int(n)
    }
}

/// Where an operand is printed, for deciding its parentheses.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Slot {
    /// The left of `+` or `-`.
    Sum,
    /// The right of `+`.
    Addend,
    /// The right of `-`.
    Subtrahend,
    /// The left of `*` or `/`.
    Factor,
    /// The right of `*`.
    Multiplier,
    /// The right of `/`.
    Divisor,
    /// The operand of unary minus.
    Negated,
    /// The base of `^`.
    Base,
}

/// How a node prints at the top: what its text starts or is joined with.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shape {
    /// `a + b`, `a - b`.
    Sum,
    /// `a*b`, `a/b`, and a positive literal fraction `p/q`.
    Product,
    /// `-a`, and a negative literal.
    Negation,
    /// `a^n`.
    Power,
    /// A symbol, `pi`, a non-negative integer, `f(a)`.
    Atom,
}

fn shape(e: &Expr) -> Shape {
    match e.kind() {
        ExprKind::Add(..) | ExprKind::Sub(..) => Shape::Sum,
        ExprKind::Mul(..) | ExprKind::Div(..) => Shape::Product,
        ExprKind::Neg(_) => Shape::Negation,
        ExprKind::Num(r) if r.is_negative() => Shape::Negation,
        ExprKind::Num(r) if !r.is_integer() => Shape::Product,
        ExprKind::Pow(..) => Shape::Power,
        _ => Shape::Atom,
    }
}

/// Whether `e` needs parentheses in `slot`. The grammar binds `^` tightest,
/// then unary minus, then `* /`, then `+ -`, all binary operators to the
/// left; an operand is parenthesized when reading the text back would
/// change its value, and a leading minus after an operator always is, for
/// legibility and so that the text reads back to a tree that prints the
/// same (`a*(-b)`, `a - (-b)`, `a + (-b*c)`). Associativity is used freely:
/// `a + (b + c)` prints as `a + b + c`, `a*(b/c)` as `a*b/c`.
fn needs_parens(e: &Expr, slot: Slot) -> bool {
    let s = shape(e);
    match slot {
        Slot::Sum => false,
        Slot::Addend => starts_with_minus(e),
        Slot::Factor => s == Shape::Sum,
        Slot::Subtrahend | Slot::Multiplier | Slot::Negated => {
            s == Shape::Sum || starts_with_minus(e)
        }
        Slot::Divisor => matches!(s, Shape::Sum | Shape::Product | Shape::Negation),
        Slot::Base => s != Shape::Atom,
    }
}

/// Whether the printed text of `e` begins with a unary minus (`-a`, `-2`,
/// `-a*b`, `-1/2`).
fn starts_with_minus(e: &Expr) -> bool {
    match e.kind() {
        ExprKind::Neg(_) => true,
        ExprKind::Num(r) => r.is_negative(),
        ExprKind::Add(a, _) | ExprKind::Sub(a, _) | ExprKind::Mul(a, _) | ExprKind::Div(a, _) => {
            !needs_parens(a, Slot::Sum) && starts_with_minus(a)
        }
        _ => false,
    }
}

fn write_operand(f: &mut fmt::Formatter<'_>, e: &Expr, slot: Slot) -> fmt::Result {
    if needs_parens(e, slot) {
        write!(f, "({e})")
    } else {
        write!(f, "{e}")
    }
}

/// Prints in the model language's expression syntax, which the parser reads
/// back to an expression of the same value (and printing that again gives
/// the same text): `+ - * /`, unary minus, `^` with an integer exponent
/// (`x^(-1)` for a negative one), `pi`, functions as `sin(..)`, rationals as
/// `p/q`.
impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind() {
            ExprKind::Num(r) => {
                if r.is_integer() {
                    write!(f, "{}", r.numer())
                } else {
                    write!(f, "{}/{}", r.numer(), r.denom())
                }
            }
            ExprKind::Pi => write!(f, "pi"),
            ExprKind::Sym(s) => write!(f, "{s}"),
            ExprKind::Neg(a) => {
                write!(f, "-")?;
                write_operand(f, a, Slot::Negated)
            }
            ExprKind::Add(a, b) => {
                write_operand(f, a, Slot::Sum)?;
                match b.kind() {
                    ExprKind::Neg(inner) => {
                        write!(f, " - ")?;
                        write_operand(f, inner, Slot::Subtrahend)
                    }
                    ExprKind::Num(r) if r.is_negative() => {
                        write!(f, " - {}", Expr::rational(-r.clone()))
                    }
                    _ => {
                        write!(f, " + ")?;
                        write_operand(f, b, Slot::Addend)
                    }
                }
            }
            ExprKind::Sub(a, b) => {
                write_operand(f, a, Slot::Sum)?;
                write!(f, " - ")?;
                write_operand(f, b, Slot::Subtrahend)
            }
            ExprKind::Mul(a, b) => {
                write_operand(f, a, Slot::Factor)?;
                write!(f, "*")?;
                write_operand(f, b, Slot::Multiplier)
            }
            ExprKind::Div(a, b) => {
                write_operand(f, a, Slot::Factor)?;
                write!(f, "/")?;
                write_operand(f, b, Slot::Divisor)
            }
            ExprKind::Pow(a, n) => {
                write_operand(f, a, Slot::Base)?;
                if *n < 0 {
                    write!(f, "^({n})")
                } else {
                    write!(f, "^{n}")
                }
            }
            ExprKind::Func(g, a) => write!(f, "{}({a})", g.name()),
            ExprKind::Func2(g, a, b) => write!(f, "{}({a}, {b})", g.name()),
        }
    }
}

impl fmt::Debug for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Expr({self})")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(
            parse_decimal("0.05"),
            Some(BigRational::new(1.into(), 20.into()))
        );
        assert_eq!(
            parse_decimal("5e-4"),
            Some(BigRational::new(1.into(), 2000.into()))
        );
        assert_eq!(
            parse_decimal("20"),
            Some(BigRational::from_integer(20.into()))
        );
        assert_eq!(
            parse_decimal("1.5e3"),
            Some(BigRational::from_integer(1500.into()))
        );
        assert_eq!(parse_decimal("abc"), None);
    }

    #[test]
    fn printing_keeps_precedence() {
        let r = Expr::sym("r");
        let phi = Expr::sym("phi");
        let e = r.clone() * phi.cos() / Expr::int(2);
        assert_eq!(e.to_string(), "r*cos(phi)/2");
        let e = r.clone() / (Expr::int(2) * Expr::sym("b"));
        assert_eq!(e.to_string(), "r/(2*b)");
        let e = -(r.clone() + phi.clone());
        assert_eq!(e.to_string(), "-(r + phi)");
        let e = (r.clone() - phi.clone()) - (r.clone() - phi);
        assert_eq!(e.to_string(), "r - phi - (r - phi)");
        assert_eq!((r.clone() + Expr::int(1)).pow(2).to_string(), "(r + 1)^2");
        assert_eq!((Expr::frac(1, 2) * r).to_string(), "1/2*r");
    }

    /// Printing the text read from `text` gives `text` back.
    fn reprints(text: &str) {
        let e = crate::sym::egraph::reader::expr(text);
        assert_eq!(e.to_string(), text);
    }

    #[test]
    fn printing_round_trips_precedence() {
        reprints("-x^2");
        reprints("(-x)^2");
        reprints("(a + b)^2");
        reprints("a/(b*c)");
        reprints("a - (b - c)");
        reprints("a - b + c");
        reprints("a*b/c");
        reprints("a/b/c");
        reprints("a/(b/c)");
        reprints("-a*b");
        reprints("a*(-b)");
        reprints("a - (-b)");
        reprints("-(-a)");
        reprints("(x^2)^3");
        reprints("x^(-1)");
        reprints("sin(phi + pi/2)*r");
        reprints("-(a + b)*c");
    }

    #[test]
    fn negative_and_fractional_literals_print_readably() {
        let x = Expr::sym("x");
        assert_eq!((&x * &Expr::frac(-1, 2)).to_string(), "x*(-1/2)");
        assert_eq!(Expr::frac(-1, 2).pow(2).to_string(), "(-1/2)^2");
        assert_eq!((&x - &Expr::int(-3)).to_string(), "x - (-3)");
        assert_eq!((&x + &Expr::int(-3)).to_string(), "x - 3");
        assert_eq!((&x / &Expr::frac(1, 2)).to_string(), "x/(1/2)");
        assert_eq!((-Expr::int(-1)).to_string(), "-(-1)");
    }

    /// Random expressions over a few symbols, the operators and functions.
    fn arb_expr() -> impl proptest::strategy::Strategy<Value = Expr> {
        use proptest::prelude::*;
        let leaf = prop_oneof![
            (-3i64..4).prop_map(Expr::int),
            (-3i64..4, 2i64..4).prop_map(|(p, q)| Expr::frac(p, q)),
            Just(Expr::pi()),
            prop::sample::select(vec!["a", "b", "phi"]).prop_map(Expr::sym),
        ];
        leaf.prop_recursive(4, 24, 2, |inner| {
            prop_oneof![
                inner.clone().prop_map(|a| -a),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a + b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a - b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a * b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a / b),
                (inner.clone(), -2i32..4).prop_map(|(a, n)| a.pow(n)),
                (inner, prop::sample::select(Func::ALL.to_vec()))
                    .prop_map(|(a, f)| Expr::func(f, a)),
            ]
        })
    }

    proptest::proptest! {
        /// The printed text reads back to the same value, and prints the same again.
        #[test]
        fn printed_text_reads_back(e in arb_expr()) {
            let text = e.to_string();
            let back = crate::sym::egraph::reader::expr(&text);
            proptest::prop_assert_eq!(back.to_string(), text.clone());
            let env = |s: &str| Some(match s { "a" => 0.7, "b" => -1.3, _ => 0.4 });
            let (x, y) = (e.eval(&env).unwrap(), back.eval(&env).unwrap());
            let same = (x.is_nan() && y.is_nan()) || x == y || (x - y).abs() <= 1e-9 * x.abs().max(1.0);
            proptest::prop_assert!(same, "{} = {} but {} = {}", text, x, back, y);
        }
    }

    #[test]
    fn derivative_of_product() {
        let x = Expr::sym("x");
        let e = x.sin() * x.clone();
        let d = e.diff("x");
        let v = d.eval(&|_| Some(0.3)).unwrap();
        assert!((v - (0.3f64.cos() * 0.3 + 0.3f64.sin())).abs() < 1e-15);
    }
}
