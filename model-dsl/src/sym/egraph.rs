//! The `egg` e-graph simplifier: the expression language as an e-graph
//! language, an analysis that folds exact constants and multiples of `pi`,
//! bounded equality saturation over the rule tables of [`super::rules`], and a
//! DAG-aware extraction that keeps shared subterms shared.
//!
//! Saturation is always bounded by [`Limits`] (iterations, e-nodes and wall
//! time): the commutativity and associativity rules make the e-graph grow
//! without end on long sums (egraphs-good/egg #334), so the simplifier returns
//! the best form found when a limit is hit instead of hanging. egg's default
//! extractor counts tree cost and ignores sharing (egg #127); the extraction
//! here counts every e-class it uses once, and builds one [`Expr`] per e-class,
//! so a subterm the extraction shares comes back as one `Rc` node.

use super::exact::{self, Exact};
use super::rules;
use crate::expr::{Expr, ExprKind, Func, Func2};
use egg::{
    define_language, Analysis, CostFunction, DidMerge, EGraph, Extractor, Id, Language, RecExpr,
    Rewrite, Runner,
};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Pow, Signed, ToPrimitive, Zero};
use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;
use std::sync::OnceLock;
use std::time::Duration;

/// An exact rational constant as an e-graph leaf, written `p` or `p/q`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rational(pub BigRational);

impl FromStr for Rational {
    type Err = String;

    /// Reads `p` or `p/q` (integers, `p` may be negative, `q` not zero).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let not_a_number = || format!("`{s}` is not a rational number");
        let (p, q) = match s.split_once('/') {
            Some((p, q)) => (p, q),
            None => (s, "1"),
        };
        let is_integer = |t: &str| {
            let digits = t.strip_prefix('-').unwrap_or(t);
            !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
        };
        if !is_integer(p) || !is_integer(q) {
            return Err(not_a_number());
        }
        let p: BigInt = p.parse().map_err(|_| not_a_number())?;
        let q: BigInt = q.parse().map_err(|_| not_a_number())?;
        if q.is_zero() {
            return Err(format!("`{s}` divides by zero"));
        }
        Ok(Rational(BigRational::new(p, q)))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.is_integer() {
            write!(f, "{}", self.0.numer())
        } else {
            write!(f, "{}/{}", self.0.numer(), self.0.denom())
        }
    }
}

define_language! {
    /// The expression language of [`Expr`] as an e-graph language. `pow`
    /// takes its exponent as an e-class that always holds an integer
    /// constant (the rules only build exponents from constants, which
    /// [`ConstantFold`] folds).
    pub enum Math {
        "+" = Add([Id; 2]),
        "-" = Sub([Id; 2]),
        "*" = Mul([Id; 2]),
        "/" = Div([Id; 2]),
        "neg" = Neg(Id),
        "pow" = Pow([Id; 2]),
        "sin" = Sin(Id),
        "cos" = Cos(Id),
        "tan" = Tan(Id),
        "sqrt" = Sqrt(Id),
        "exp" = Exp(Id),
        "abs" = Abs(Id),
        "atan" = Atan(Id),
        "asin" = Asin(Id),
        "acos" = Acos(Id),
        "atan2" = Atan2([Id; 2]),
        "hypot" = Hypot([Id; 2]),
        "pi" = Pi,
        Num(Rational),
        Symbol(egg::Symbol),
    }
}

/// The e-graph the simplifier works on.
pub type MathEGraph = EGraph<Math, ConstantFold>;

/// A rewrite rule of the simplifier.
pub type MathRewrite = Rewrite<Math, ConstantFold>;

/// A value [`ConstantFold`] knows exactly.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Known {
    /// An exact rational number.
    Rational(BigRational),
    /// `q * pi` for a non-zero rational `q` (zero is `Rational(0)`).
    PiMultiple(BigRational),
}

impl Known {
    fn pi_times(q: BigRational) -> Known {
        if q.is_zero() {
            Known::Rational(q)
        } else {
            Known::PiMultiple(q)
        }
    }

    fn is_zero(&self) -> bool {
        matches!(self, Known::Rational(r) if r.is_zero())
    }

    fn add(&self, other: &Known) -> Option<Known> {
        match (self, other) {
            (Known::Rational(a), Known::Rational(b)) => Some(Known::Rational(a + b)),
            (Known::PiMultiple(a), Known::PiMultiple(b)) => Some(Known::pi_times(a + b)),
            _ => None,
        }
    }

    fn neg(&self) -> Known {
        match self {
            Known::Rational(a) => Known::Rational(-a),
            Known::PiMultiple(a) => Known::PiMultiple(-a),
        }
    }

    fn mul(&self, other: &Known) -> Option<Known> {
        match (self, other) {
            (Known::Rational(a), Known::Rational(b)) => Some(Known::Rational(a * b)),
            (Known::Rational(a), Known::PiMultiple(b))
            | (Known::PiMultiple(b), Known::Rational(a)) => Some(Known::pi_times(a * b)),
            (Known::PiMultiple(_), Known::PiMultiple(_)) => None,
        }
    }

    fn div(&self, other: &Known) -> Option<Known> {
        if other.is_zero() {
            return None;
        }
        match (self, other) {
            (Known::Rational(a), Known::Rational(b)) => Some(Known::Rational(a / b)),
            (Known::PiMultiple(a), Known::Rational(b)) => Some(Known::PiMultiple(a / b)),
            (Known::PiMultiple(a), Known::PiMultiple(b)) => Some(Known::Rational(a / b)),
            (Known::Rational(a), Known::PiMultiple(_)) if a.is_zero() => Some(self.clone()),
            (Known::Rational(_), Known::PiMultiple(_)) => None,
        }
    }

    /// The angle as a rational multiple of `pi`, if it is one (`0` is `0*pi`).
    pub fn pi_multiple(&self) -> Option<BigRational> {
        match self {
            Known::Rational(r) if r.is_zero() => Some(r.clone()),
            Known::Rational(_) => None,
            Known::PiMultiple(q) => Some(q.clone()),
        }
    }
}

/// The largest exponent a constant power is folded for, so that a rule
/// chain building `x^n` cannot make the analysis compute huge numbers.
const MAX_FOLDED_EXPONENT: i32 = 64;

/// `c * sqrt(radicand)` with a square-free `radicand`; `radicand == 1` is
/// the rational `c`. Exact sines and cosines of multiples of `pi/4` and
/// `pi/6` have this form.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Surd {
    pub coeff: BigRational,
    pub radicand: u32,
}

impl Surd {
    fn rational(c: BigRational) -> Surd {
        Surd {
            coeff: c,
            radicand: 1,
        }
    }

    /// `self / other` for the radicands 1, 2 and 3 that exact angles give;
    /// `None` when `other` is zero.
    fn div(&self, other: &Surd) -> Option<Surd> {
        if other.coeff.is_zero() {
            return None;
        }
        // c1 sqrt(r1) / (c2 sqrt(r2)) = c1 / (c2 r2) * sqrt(r1 r2)
        let coeff = &self.coeff / (&other.coeff * BigRational::from_integer(other.radicand.into()));
        Some(if self.radicand == other.radicand {
            Surd::rational(coeff * BigRational::from_integer(self.radicand.into()))
        } else {
            Surd {
                coeff,
                radicand: self.radicand * other.radicand,
            }
        })
    }

    /// The rational value, when the radicand is 1.
    pub fn as_rational(&self) -> Option<&BigRational> {
        (self.radicand == 1).then_some(&self.coeff)
    }

    /// The value as an e-graph term: `sqrt(2)/2`, `-sqrt(3)`, `1/2`, ...
    pub fn to_rec_expr(&self) -> RecExpr<Math> {
        let mut out = RecExpr::default();
        let num = |out: &mut RecExpr<Math>, n: BigRational| out.add(Math::Num(Rational(n)));
        if self.radicand == 1 {
            num(&mut out, self.coeff.clone());
            return out;
        }
        let radicand = num(&mut out, BigRational::from_integer(self.radicand.into()));
        let mut top = out.add(Math::Sqrt(radicand));
        let magnitude = self.coeff.abs();
        if !magnitude.numer().is_one() {
            let p = num(
                &mut out,
                BigRational::from_integer(magnitude.numer().clone()),
            );
            top = out.add(Math::Mul([p, top]));
        }
        // The sign goes on the numerator, so `-sqrt(2)/2` prints without parentheses.
        if self.coeff.is_negative() {
            top = out.add(Math::Neg(top));
        }
        if !magnitude.denom().is_one() {
            let q = num(
                &mut out,
                BigRational::from_integer(magnitude.denom().clone()),
            );
            out.add(Math::Div([top, q]));
        }
        out
    }
}

/// The exact value of `sin`, `cos` or `tan` at `q * pi` when it is a
/// single surd (`q` a multiple of `1/4` or `1/6`, from the one table of
/// [`exact`]); `None` for other angles, other functions, and `tan` where it
/// is undefined.
pub fn exact_trig(f: Func, q: &BigRational) -> Option<Surd> {
    // The angle in steps of 15 degrees, reduced to one turn.
    let steps = q * BigRational::from_integer(12.into());
    if !steps.is_integer() {
        return None;
    }
    let steps = (steps.numer() % BigInt::from(24)).to_i64()?;
    let surd = |v: Exact| {
        let (coeff, radicand) = v.as_single_surd()?;
        Some(Surd { coeff, radicand })
    };
    match f {
        Func::Sin => surd(exact::sin_twelfths(steps)),
        Func::Cos => surd(exact::cos_twelfths(steps)),
        Func::Tan => surd(exact::sin_twelfths(steps))?.div(&surd(exact::cos_twelfths(steps))?),
        _ => None,
    }
}

/// `j pi/12` as a known value.
fn twelfths(j: i64) -> Known {
    Known::pi_times(BigRational::new(j.into(), 12.into()))
}

/// Folds exact rationals, and tracks rational multiples of `pi` so that
/// `sin`, `cos` and `tan` of them fold to their exact rational values
/// (`cos(pi/2) = 0`, `cos(pi) = -1`, `sin(pi/6) = 1/2`); the surd values
/// (`sin(pi/4) = sqrt(2)/2`) come from [`rules::exact_angle_rules`].
#[derive(Default)]
pub struct ConstantFold;

impl ConstantFold {
    fn fold(egraph: &MathEGraph, enode: &Math) -> Option<Known> {
        let known = |i: &Id| egraph[*i].data.as_ref();
        let rational = |i: &Id| match known(i) {
            Some(Known::Rational(r)) => Some(r),
            _ => None,
        };
        let trig = |f: Func, a: &Id| {
            let q = known(a)?.pi_multiple()?;
            exact_trig(f, &q)?
                .as_rational()
                .cloned()
                .map(Known::Rational)
        };
        match enode {
            Math::Num(c) => Some(Known::Rational(c.0.clone())),
            Math::Pi => Some(Known::PiMultiple(BigRational::one())),
            Math::Symbol(_) => None,
            Math::Add([a, b]) => known(a)?.add(known(b)?),
            Math::Sub([a, b]) => known(a)?.add(&known(b)?.neg()),
            Math::Mul([a, b]) => {
                let (ka, kb) = (known(a), known(b));
                if ka.is_some_and(Known::is_zero) || kb.is_some_and(Known::is_zero) {
                    return Some(Known::Rational(BigRational::zero()));
                }
                ka?.mul(kb?)
            }
            Math::Div([a, b]) => known(a)?.div(known(b)?),
            Math::Neg(a) => Some(known(a)?.neg()),
            Math::Pow([a, n]) => {
                let (base, n) = (rational(a)?, rational(n)?);
                let n = n.is_integer().then(|| n.numer().to_i32())??;
                if n.abs() > MAX_FOLDED_EXPONENT || (base.is_zero() && n < 0) {
                    return None;
                }
                Some(Known::Rational(Pow::pow(base, n)))
            }
            Math::Sin(a) => trig(Func::Sin, a),
            Math::Cos(a) => trig(Func::Cos, a),
            Math::Tan(a) => trig(Func::Tan, a),
            Math::Sqrt(a) => {
                let r = rational(a)?;
                let root = |n: &BigInt| Some(n.sqrt()).filter(|s| s * s == *n);
                if r.is_negative() {
                    return None;
                }
                Some(Known::Rational(BigRational::new(
                    root(r.numer())?,
                    root(r.denom())?,
                )))
            }
            Math::Exp(a) => rational(a)
                .filter(|r| r.is_zero())
                .map(|_| Known::Rational(BigRational::one())),
            Math::Abs(a) => Some(match known(a)? {
                Known::Rational(r) => Known::Rational(r.abs()),
                Known::PiMultiple(q) => Known::PiMultiple(q.abs()),
            }),
            Math::Atan(a) => exact::angle_twelfths(
                &Exact::rational(rational(a)?.clone()),
                &Exact::rational(BigRational::one()),
            )
            .map(twelfths),
            Math::Asin(a) => {
                exact::asin_twelfths(&Exact::rational(rational(a)?.clone())).map(twelfths)
            }
            Math::Acos(a) => {
                exact::acos_twelfths(&Exact::rational(rational(a)?.clone())).map(twelfths)
            }
            Math::Atan2([y, x]) => exact::angle_twelfths(
                &Exact::rational(rational(y)?.clone()),
                &Exact::rational(rational(x)?.clone()),
            )
            .map(twelfths),
            Math::Hypot([a, b]) => {
                let square = rational(a)?.pow(2) + rational(b)?.pow(2);
                let root = |n: &BigInt| Some(n.sqrt()).filter(|s| s * s == *n);
                Some(Known::Rational(BigRational::new(
                    root(square.numer())?,
                    root(square.denom())?,
                )))
            }
        }
    }
}

impl Analysis<Math> for ConstantFold {
    type Data = Option<Known>;

    fn make(egraph: &mut MathEGraph, enode: &Math, _id: Id) -> Self::Data {
        ConstantFold::fold(egraph, enode)
    }

    /// Two classes with different known values can only meet through a
    /// rule applied outside its domain (such as `x/x = 1` at `x = 0`); the
    /// value already there is kept rather than failing.
    fn merge(&mut self, to: &mut Self::Data, from: Self::Data) -> DidMerge {
        match (to.as_ref(), from) {
            (None, Some(value)) => {
                *to = Some(value);
                DidMerge(true, false)
            }
            (Some(_), None) => DidMerge(false, true),
            (None, None) => DidMerge(false, false),
            (Some(a), Some(b)) => DidMerge(false, *a != b),
        }
    }

    /// A rational class becomes its number alone (the other nodes are only
    /// ways of computing it); a multiple of `pi` gains its plain form
    /// `p*pi/q` and keeps the others, which the shift rules match.
    fn modify(egraph: &mut MathEGraph, id: Id) {
        match egraph[id].data.clone() {
            Some(Known::Rational(c)) => {
                let leaf = egraph.add(Math::Num(Rational(c)));
                egraph.union(id, leaf);
                egraph[id].nodes.retain(Language::is_leaf);
            }
            Some(Known::PiMultiple(q)) => {
                let plain = egraph.add_expr(&pi_multiple_rec_expr(&q));
                egraph.union(id, plain);
            }
            None => {}
        }
    }
}

/// `q * pi` written `p*pi/d` (`pi/2`, `-pi`, `3*pi/4`).
fn pi_multiple_rec_expr(q: &BigRational) -> RecExpr<Math> {
    let mut out = RecExpr::default();
    let num = |out: &mut RecExpr<Math>, n: &BigInt| {
        out.add(Math::Num(Rational(BigRational::from_integer(n.clone()))))
    };
    let mut top = out.add(Math::Pi);
    let p = q.numer().abs();
    if !p.is_one() {
        let p = num(&mut out, &p);
        top = out.add(Math::Mul([p, top]));
    }
    if !q.denom().is_one() {
        let d = num(&mut out, q.denom());
        top = out.add(Math::Div([top, d]));
    }
    if q.is_negative() {
        out.add(Math::Neg(top));
    }
    out
}

/// Bounds on one saturation run; whichever is hit first stops it, and the
/// best form found so far is extracted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Rounds of rule application.
    pub iterations: usize,
    /// E-nodes in the e-graph.
    pub nodes: usize,
    /// Wall-clock time of the saturation.
    pub time: Duration,
}

impl Default for Limits {
    /// Five rounds are what the rule tables need on the paper robot's
    /// entries (an identity buried in a four-term sum takes that many
    /// rounds of associativity); the node and time bounds are safety nets
    /// that small entries never reach. A release build simplifies 36 entries
    /// shaped like the paper robot's in one [`simplify_all`] call in 2.7 ms
    /// on a loaded two-core machine (load average 5); one [`simplify`] call
    /// per entry costs about twice that, since every call searches every
    /// rule in every round.
    fn default() -> Limits {
        Limits {
            iterations: 5,
            nodes: 10_000,
            // Only a safety net: the round and node bounds bind first, so the
            // result never depends on how busy the machine is. At 2 s it bound
            // in debug builds on a two-core machine under a load of five
            // compilers, and the Jacobians of the checked-in files changed.
            time: Duration::from_secs(60),
        }
    }
}

/// Why a [`RecExpr`] is not an [`Expr`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotAnExpr(pub String);

impl fmt::Display for NotAnExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl std::error::Error for NotAnExpr {}

/// The e-graph term of an expression. Subtrees that are shared (by `Rc`)
/// or equal become one node, so a heavily shared expression converts in
/// time proportional to its number of distinct nodes.
pub fn to_rec_expr(e: &Expr) -> RecExpr<Math> {
    let mut conv = ToRecExpr::default();
    conv.add(e);
    conv.out
}

#[derive(Default)]
struct ToRecExpr {
    out: RecExpr<Math>,
    by_ptr: HashMap<*const ExprKind, Id>,
    by_node: HashMap<Math, Id>,
}

impl ToRecExpr {
    fn add(&mut self, e: &Expr) -> Id {
        if let Some(&id) = self.by_ptr.get(&e.as_ptr()) {
            return id;
        }
        let node = match e.kind() {
            ExprKind::Num(r) => Math::Num(Rational(r.clone())),
            ExprKind::Pi => Math::Pi,
            ExprKind::Sym(s) => Math::Symbol(s.as_str().into()),
            ExprKind::Neg(a) => Math::Neg(self.add(a)),
            ExprKind::Add(a, b) => Math::Add([self.add(a), self.add(b)]),
            ExprKind::Sub(a, b) => Math::Sub([self.add(a), self.add(b)]),
            ExprKind::Mul(a, b) => Math::Mul([self.add(a), self.add(b)]),
            ExprKind::Div(a, b) => Math::Div([self.add(a), self.add(b)]),
            ExprKind::Pow(a, n) => {
                let base = self.add(a);
                let n = self.node(Math::Num(Rational(BigRational::from_integer((*n).into()))));
                Math::Pow([base, n])
            }
            ExprKind::Func(f, a) => {
                let a = self.add(a);
                match f {
                    Func::Sin => Math::Sin(a),
                    Func::Cos => Math::Cos(a),
                    Func::Tan => Math::Tan(a),
                    Func::Sqrt => Math::Sqrt(a),
                    Func::Exp => Math::Exp(a),
                    Func::Abs => Math::Abs(a),
                    Func::Atan => Math::Atan(a),
                    Func::Asin => Math::Asin(a),
                    Func::Acos => Math::Acos(a),
                }
            }
            ExprKind::Func2(f, a, b) => {
                let (a, b) = (self.add(a), self.add(b));
                match f {
                    Func2::Atan2 => Math::Atan2([a, b]),
                    Func2::Hypot => Math::Hypot([a, b]),
                }
            }
        };
        let id = self.node(node);
        self.by_ptr.insert(e.as_ptr(), id);
        id
    }

    fn node(&mut self, node: Math) -> Id {
        if let Some(&id) = self.by_node.get(&node) {
            return id;
        }
        let id = self.out.add(node.clone());
        self.by_node.insert(node, id);
        id
    }
}

/// The expression of an e-graph term (its root is the last node). A node
/// used twice in the term is one shared `Rc` node in the result.
pub fn from_rec_expr(r: &RecExpr<Math>) -> Result<Expr, NotAnExpr> {
    let nodes = r.as_ref();
    let mut built: Vec<Expr> = Vec::with_capacity(nodes.len());
    for node in nodes {
        let child = |i: Id| built[usize::from(i)].clone();
        let exponent = |i: Id| {
            built[usize::from(i)]
                .as_rational()
                .filter(|n| n.is_integer())
                .and_then(|n| n.numer().to_i32())
                .ok_or_else(|| {
                    NotAnExpr(format!(
                        "`pow` needs an integer exponent, found `{}`",
                        built[usize::from(i)]
                    ))
                })
        };
        let e = make_expr(node, child, exponent)?;
        built.push(e);
    }
    built
        .pop()
        .ok_or_else(|| NotAnExpr("the term is empty".into()))
}

/// The [`Expr`] node of an e-graph node whose children are already built.
fn make_expr(
    node: &Math,
    child: impl Fn(Id) -> Expr,
    exponent: impl Fn(Id) -> Result<i32, NotAnExpr>,
) -> Result<Expr, NotAnExpr> {
    Ok(match node {
        Math::Num(c) => Expr::rational(c.0.clone()),
        Math::Pi => Expr::pi(),
        Math::Symbol(s) => Expr::sym(s.as_str()),
        Math::Add([a, b]) => child(*a) + child(*b),
        Math::Sub([a, b]) => child(*a) - child(*b),
        Math::Mul([a, b]) => child(*a) * child(*b),
        Math::Div([a, b]) => child(*a) / child(*b),
        Math::Neg(a) => -child(*a),
        Math::Pow([a, n]) => child(*a).pow(exponent(*n)?),
        Math::Sin(a) => child(*a).sin(),
        Math::Cos(a) => child(*a).cos(),
        Math::Tan(a) => child(*a).tan(),
        Math::Sqrt(a) => child(*a).sqrt(),
        Math::Exp(a) => child(*a).exp(),
        Math::Abs(a) => child(*a).abs(),
        Math::Atan(a) => child(*a).atan(),
        Math::Asin(a) => child(*a).asin(),
        Math::Acos(a) => child(*a).acos(),
        Math::Atan2([y, x]) => child(*y).atan2(&child(*x)),
        Math::Hypot([a, b]) => child(*a).hypot(&child(*b)),
    })
}

/// The rule tables, built once.
fn all_rules() -> &'static [MathRewrite] {
    static RULES: OnceLock<Vec<MathRewrite>> = OnceLock::new();
    RULES.get_or_init(|| {
        let mut all = rules::arith_rules();
        all.extend(rules::trig_rules());
        all.extend(rules::inverse_trig_rules());
        all.extend(rules::exact_angle_rules());
        all
    })
}

/// The simplest equivalent form of `e` the rules find within the default
/// [`Limits`].
pub fn simplify(e: &Expr) -> Expr {
    simplify_with(e, &Limits::default())
}

/// The simplest equivalent form of `e` the rules find within `limits`.
pub fn simplify_with(e: &Expr, limits: &Limits) -> Expr {
    simplify_all_with(std::slice::from_ref(e), limits)
        .pop()
        .unwrap_or_else(|| e.clone())
}

/// Simplifies all entries (of a matrix, say) in one e-graph with the
/// default [`Limits`]; see [`simplify_all_with`].
pub fn simplify_all(es: &[Expr]) -> Vec<Expr> {
    simplify_all_with(es, &Limits::default())
}

/// Simplifies all entries in one e-graph and extracts them together with a
/// DAG-aware cost: a subterm used by several entries (or twice in one) is
/// counted once, and is one shared `Rc` node (`Expr::ptr_eq`) in the
/// results, so code generation can compute it once.
pub fn simplify_all_with(es: &[Expr], limits: &Limits) -> Vec<Expr> {
    // Numbers, `pi` and symbols are as simple as they get; a matrix after
    // the normal form is mostly zeros and ones, so they skip the e-graph.
    let is_leaf = |e: &Expr| matches!(e.kind(), ExprKind::Num(_) | ExprKind::Pi | ExprKind::Sym(_));
    if es.iter().all(is_leaf) {
        return es.to_vec();
    }
    let mut egraph = MathEGraph::new(ConstantFold);
    let roots: Vec<Id> = es
        .iter()
        .map(|e| egraph.add_expr(&to_rec_expr(e)))
        .collect();
    let runner = Runner::default()
        .with_egraph(egraph)
        .with_iter_limit(limits.iterations)
        .with_node_limit(limits.nodes)
        .with_time_limit(limits.time)
        .run(all_rules());
    let roots: Vec<Id> = roots.iter().map(|&r| runner.egraph.find(r)).collect();
    match extract_dag(&runner.egraph, &roots) {
        Some(out) => es
            .iter()
            .zip(out)
            .map(|(e, s)| if is_leaf(e) { e.clone() } else { s })
            .collect(),
        None => es.to_vec(),
    }
}

/// The weight of one operation; penalties below it only break ties between
/// forms with the same number of operations.
const OP: u64 = 100;
/// Prefer fewer divisions: `r/(2*b)` over `r/2/b`, `x/2` over `x*(1/2)`.
const DIV_PENALTY: u64 = 2;
/// Prefer `x^2` over `x*x`, and a product over a quotient of equal size.
const MUL_PENALTY: u64 = 1;
/// Prefer `-x` over `0 - x`.
const SUB_PENALTY: u64 = 1;
/// Prefer the division outermost: `r*cos(phi)/2` over `r*(cos(phi)/2)`.
const QUOTIENT_OPERAND_PENALTY: u64 = 2;

/// The cost of an e-node alone (its children not included), counting
/// operations as [`Expr::op_count`] does, and a literal fraction or negative
/// number as the division or negation it prints as. `None` for a node that
/// cannot be extracted (a power whose exponent is not an integer).
fn node_cost(egraph: &MathEGraph, node: &Math) -> Option<u64> {
    let is_quotient = |id: &Id| {
        egraph[*id].nodes.iter().any(|n| match n {
            Math::Div(_) => true,
            Math::Num(c) => !c.0.is_integer(),
            _ => false,
        })
    };
    Some(match node {
        Math::Num(c) => {
            let sign = if c.0.is_negative() { OP } else { 0 };
            let fraction = if c.0.is_integer() {
                0
            } else {
                OP + DIV_PENALTY
            };
            sign + fraction
        }
        Math::Pi | Math::Symbol(_) => 0,
        Math::Mul(children) => {
            let quotient = if children.iter().any(is_quotient) {
                QUOTIENT_OPERAND_PENALTY
            } else {
                0
            };
            OP + MUL_PENALTY + quotient
        }
        Math::Div(_) => OP + DIV_PENALTY,
        Math::Pow([_, n]) => {
            integer_exponent(egraph, *n)?;
            OP
        }
        Math::Sin(a) => OP + exact_angle_penalty(egraph, Func::Sin, *a),
        Math::Cos(a) => OP + exact_angle_penalty(egraph, Func::Cos, *a),
        Math::Tan(a) => OP + exact_angle_penalty(egraph, Func::Tan, *a),
        Math::Sub(_) => OP + SUB_PENALTY,
        Math::Atan(_) | Math::Asin(_) | Math::Acos(_) | Math::Atan2(_) | Math::Hypot(_) => {
            OP + exact_inverse_penalty(egraph, node)
        }
        Math::Add(_) | Math::Neg(_) | Math::Sqrt(_) | Math::Exp(_) | Math::Abs(_) => OP,
    })
}

/// An unevaluated `sin`, `cos` or `tan` of an angle with an exact value
/// counts as one more operation, so `sqrt(2)/2` wins over `sin(pi/4)`.
fn exact_angle_penalty(egraph: &MathEGraph, f: Func, arg: Id) -> u64 {
    let exact = egraph[arg]
        .data
        .as_ref()
        .and_then(Known::pi_multiple)
        .and_then(|q| exact_trig(f, &q));
    if exact.is_some() {
        OP
    } else {
        0
    }
}

/// An unevaluated inverse function (or `hypot`) of exact arguments whose
/// value is known counts as one more operation, so `pi/4` wins over
/// `atan(1)`.
fn exact_inverse_penalty(egraph: &MathEGraph, node: &Math) -> u64 {
    if ConstantFold::fold(egraph, node).is_some() {
        OP
    } else {
        0
    }
}

/// The exponent class of a `pow` as an `i32`, if it is an integer constant.
fn integer_exponent(egraph: &MathEGraph, id: Id) -> Option<i32> {
    match &egraph[id].data {
        Some(Known::Rational(n)) if n.is_integer() => n.numer().to_i32(),
        _ => None,
    }
}

/// The classes an e-node's value depends on: a `pow`'s exponent is printed
/// inline, so only its base counts.
fn operands(egraph: &MathEGraph, node: &Math) -> Vec<Id> {
    match node {
        Math::Pow([a, _]) => vec![egraph.find(*a)],
        _ => node.children().iter().map(|&c| egraph.find(c)).collect(),
    }
}

/// What the greedy DAG extraction chose for one class: the node, and the
/// classes (with their costs) its expression uses, sorted by id, so a class
/// used twice is counted once.
struct Choice {
    node: Math,
    total: u64,
    uses: Vec<(Id, u64)>,
}

/// Extracts the roots together, DAG-aware, and builds one [`Expr`] per
/// e-class so that every use of a class shares its node.
///
/// First a greedy DAG pass: every class takes the node whose expression
/// uses the cheapest set of classes (each counted once), repeated until no
/// class improves. Then the roots are built in order, top-down, each class
/// taking the node that adds the least cost beyond the classes already
/// built (for an earlier root or elsewhere in this one), so an entry reuses
/// a subterm another entry computes. Should those choices meet in a cycle
/// (the greedy sets can be stale), egg's acyclic tree extraction is used
/// instead, still with one node per class.
fn extract_dag(egraph: &MathEGraph, roots: &[Id]) -> Option<Vec<Expr>> {
    let best = greedy_dag_choices(egraph);
    let mut built = HashMap::new();
    let dag: Option<Vec<Expr>> = roots
        .iter()
        .map(|&r| {
            let mut choose = |c: Id, visiting: &[Id], built: &HashMap<Id, Expr>| {
                marginal_choice(egraph, &best, c, visiting, built)
            };
            build(egraph, r, &mut built, &mut Vec::new(), &mut choose)
        })
        .collect();
    if dag.is_some() {
        return dag;
    }
    let tree = Extractor::new(egraph, TreeCost(egraph));
    let mut built = HashMap::new();
    roots
        .iter()
        .map(|&r| {
            let mut choose =
                |c: Id, _: &[Id], _: &HashMap<Id, Expr>| Some(tree.find_best_node(c).clone());
            build(egraph, r, &mut built, &mut Vec::new(), &mut choose)
        })
        .collect()
}

/// The greedy DAG choice of every extractable class.
fn greedy_dag_choices(egraph: &MathEGraph) -> HashMap<Id, Choice> {
    let mut classes: Vec<Id> = egraph.classes().map(|c| c.id).collect();
    classes.sort_unstable();
    let costs: HashMap<Id, Vec<Option<u64>>> = classes
        .iter()
        .map(|&c| {
            (
                c,
                egraph[c]
                    .nodes
                    .iter()
                    .map(|n| node_cost(egraph, n))
                    .collect(),
            )
        })
        .collect();
    let mut best: HashMap<Id, Choice> = HashMap::new();
    // Every pass that changes something lowers a total; the bound on passes
    // only guards against a slow crawl on a large e-graph.
    for _ in 0..=classes.len() {
        let mut changed = false;
        for &c in &classes {
            for (node, cost) in egraph[c].nodes.iter().zip(&costs[&c]) {
                let Some(cost) = *cost else { continue };
                let Some(uses) = operand_uses(egraph, node, &best, &[c]) else {
                    continue;
                };
                let uses = merge_sorted(&uses, &[(c, cost)]);
                let total = uses.iter().map(|(_, w)| w).sum();
                if !matches!(best.get(&c), Some(b) if b.total <= total) {
                    best.insert(
                        c,
                        Choice {
                            node: node.clone(),
                            total,
                            uses,
                        },
                    );
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    best
}

/// The node of `class` that adds the least cost to what is already built:
/// its own cost plus that of the classes its operands use and nobody has
/// built yet. The greedy choice is tried first and wins ties; nodes whose
/// operands use a class on the path from the root are skipped.
fn marginal_choice(
    egraph: &MathEGraph,
    best: &HashMap<Id, Choice>,
    class: Id,
    visiting: &[Id],
    built: &HashMap<Id, Expr>,
) -> Option<Math> {
    let greedy = &best.get(&class)?.node;
    let mut choice: Option<(u64, &Math)> = None;
    for node in std::iter::once(greedy).chain(&egraph[class].nodes) {
        let Some(cost) = node_cost(egraph, node) else {
            continue;
        };
        let Some(uses) = operand_uses(egraph, node, best, visiting) else {
            continue;
        };
        let added: u64 = cost
            + uses
                .iter()
                .filter(|(c, _)| !built.contains_key(c))
                .map(|(_, w)| w)
                .sum::<u64>();
        if !matches!(choice, Some((least, _)) if least <= added) {
            choice = Some((added, node));
        }
    }
    choice.map(|(_, node)| node.clone())
}

/// The union of the classes a node's operands use under the greedy
/// choices; `None` if an operand has no choice yet or uses one of `avoid`.
fn operand_uses(
    egraph: &MathEGraph,
    node: &Math,
    best: &HashMap<Id, Choice>,
    avoid: &[Id],
) -> Option<Vec<(Id, u64)>> {
    let mut uses: Vec<(Id, u64)> = Vec::new();
    for operand in operands(egraph, node) {
        let other = &best.get(&operand)?.uses;
        let cycles = avoid
            .iter()
            .any(|a| other.binary_search_by_key(a, |u| u.0).is_ok());
        if cycles {
            return None;
        }
        uses = merge_sorted(&uses, other);
    }
    Some(uses)
}

/// The union of two id-sorted use lists.
fn merge_sorted(a: &[(Id, u64)], b: &[(Id, u64)]) -> Vec<(Id, u64)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].0.cmp(&b[j].0) {
            std::cmp::Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                out.push(a[i]);
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

/// A node chooser for [`build`]: the class, the classes on the path from
/// the root, and what is built so far.
type Chooser<'a> = dyn FnMut(Id, &[Id], &HashMap<Id, Expr>) -> Option<Math> + 'a;

/// The expression of a class under the nodes `choose` picks, built once per
/// class; `None` if a class has no choice or the choices meet in a cycle.
fn build(
    egraph: &MathEGraph,
    class: Id,
    built: &mut HashMap<Id, Expr>,
    visiting: &mut Vec<Id>,
    choose: &mut Chooser<'_>,
) -> Option<Expr> {
    let class = egraph.find(class);
    if let Some(e) = built.get(&class) {
        return Some(e.clone());
    }
    if visiting.contains(&class) {
        return None;
    }
    visiting.push(class);
    let node = choose(class, visiting, built)?;
    let mut children: HashMap<Id, Expr> = HashMap::new();
    for operand in operands(egraph, &node) {
        let e = build(egraph, operand, built, visiting, choose)?;
        children.insert(operand, e);
    }
    visiting.pop();
    let e = make_expr(
        &node,
        |i| children[&egraph.find(i)].clone(),
        |n| integer_exponent(egraph, n).ok_or_else(|| NotAnExpr("non-integer exponent".into())),
    )
    .ok()?;
    built.insert(class, e.clone());
    Some(e)
}

/// Tree cost with the weights of [`node_cost`], for egg's extractor.
struct TreeCost<'a>(&'a MathEGraph);

impl CostFunction<Math> for TreeCost<'_> {
    type Cost = u64;

    fn cost<C>(&mut self, enode: &Math, mut costs: C) -> u64
    where
        C: FnMut(Id) -> u64,
    {
        let Some(own) = node_cost(self.0, enode) else {
            return u64::MAX;
        };
        operands(self.0, enode)
            .into_iter()
            .fold(own, |sum, c| sum.saturating_add(costs(c)))
    }
}

/// A small reader of the model language's expression syntax for tests (the
/// real parser lives with the model language): numbers, symbols, `pi`,
/// `+ - * /`, unary minus, `^` with an integer exponent (binding tighter
/// than unary minus), parentheses and the functions of [`Func`] and [`Func2`].
#[cfg(test)]
pub(crate) mod reader {
    use crate::expr::{parse_decimal, Expr, Func, Func2};

    /// The expression `text` denotes; panics on malformed test input.
    pub(crate) fn expr(text: &str) -> Expr {
        let tokens = tokenize(text);
        let mut p = Reader { tokens, at: 0 };
        let e = p.sum();
        assert_eq!(p.at, p.tokens.len(), "trailing input in `{text}`");
        e
    }

    fn tokenize(text: &str) -> Vec<String> {
        let mut tokens = Vec::new();
        let mut chars = text.chars().peekable();
        while let Some(&c) = chars.peek() {
            if c.is_whitespace() {
                chars.next();
            } else if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
                let mut word = String::new();
                while let Some(&c) = chars.peek() {
                    if c.is_ascii_alphanumeric() || c == '_' || c == '.' {
                        word.push(c);
                        chars.next();
                    } else {
                        break;
                    }
                }
                tokens.push(word);
            } else {
                tokens.push(c.to_string());
                chars.next();
            }
        }
        tokens
    }

    struct Reader {
        tokens: Vec<String>,
        at: usize,
    }

    impl Reader {
        fn peek(&self) -> Option<&str> {
            self.tokens.get(self.at).map(String::as_str)
        }

        fn next(&mut self) -> String {
            self.at += 1;
            self.tokens
                .get(self.at - 1)
                .cloned()
                .expect("unexpected end of input")
        }

        fn expect(&mut self, t: &str) {
            assert_eq!(self.next(), t);
        }

        fn sum(&mut self) -> Expr {
            let mut e = self.product();
            while let Some(op @ ("+" | "-")) = self.peek() {
                let plus = op == "+";
                self.next();
                let rhs = self.product();
                e = if plus { e + rhs } else { e - rhs };
            }
            e
        }

        fn product(&mut self) -> Expr {
            let mut e = self.unary();
            while let Some(op @ ("*" | "/")) = self.peek() {
                let times = op == "*";
                self.next();
                let rhs = self.unary();
                e = if times { e * rhs } else { e / rhs };
            }
            e
        }

        fn unary(&mut self) -> Expr {
            if self.peek() == Some("-") {
                self.next();
                return -self.unary();
            }
            self.power()
        }

        fn power(&mut self) -> Expr {
            let base = self.atom();
            if self.peek() != Some("^") {
                return base;
            }
            self.next();
            let parenthesized = self.peek() == Some("(");
            if parenthesized {
                self.next();
            }
            let negative = self.peek() == Some("-");
            if negative {
                self.next();
            }
            let n: i32 = self.next().parse().expect("integer exponent");
            if parenthesized {
                self.expect(")");
            }
            base.pow(if negative { -n } else { n })
        }

        fn atom(&mut self) -> Expr {
            let t = self.next();
            if t == "(" {
                let e = self.sum();
                self.expect(")");
                return e;
            }
            if let Some(r) = parse_decimal(&t) {
                return Expr::rational(r);
            }
            if t == "pi" {
                return Expr::pi();
            }
            if let Some(f) = Func::from_name(&t) {
                self.expect("(");
                let arg = self.sum();
                self.expect(")");
                return Expr::func(f, arg);
            }
            if let Some(f) = Func2::from_name(&t) {
                self.expect("(");
                let a = self.sum();
                self.expect(",");
                let b = self.sum();
                self.expect(")");
                return Expr::func2(f, a, b);
            }
            Expr::sym(t)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::reader::expr;
    use super::*;
    use std::time::Instant;

    /// `simplify_case!(name, "input" => "expected")`: the simplified input
    /// prints as the expected text.
    macro_rules! simplify_case {
        ($name:ident, $input:expr => $expected:expr) => {
            #[test]
            fn $name() {
                assert_eq!(simplify(&expr($input)).to_string(), $expected);
            }
        };
    }

    simplify_case!(pythagoras, "sin(a)^2 + cos(a)^2" => "1");
    simplify_case!(pythagoras_in_a_sum, "x + cos(a)^2 + y + sin(a)^2" => "x + y + 1");
    simplify_case!(cos_half_pi, "cos(pi/2)" => "0");
    simplify_case!(sin_pi, "sin(pi)" => "0");
    simplify_case!(cos_pi, "cos(pi)" => "-1");
    simplify_case!(sin_quarter_pi, "sin(pi/4)" => "sqrt(2)/2");
    simplify_case!(sin_third_pi, "sin(pi/3)" => "sqrt(3)/2");
    simplify_case!(cos_two_thirds_pi, "cos(2*pi/3)" => "-1/2");
    simplify_case!(tan_sixth_pi, "tan(pi/6)" => "sqrt(3)/3");
    simplify_case!(cos_minus_three_quarters_pi, "cos(-3*pi/4)" => "-sqrt(2)/2");
    simplify_case!(identities, "x*1 + 0" => "x");
    simplify_case!(self_difference, "x - x" => "0");
    simplify_case!(cancel_factor, "2*x/2" => "x");
    simplify_case!(angle_sum, "sin(a)*cos(b) + cos(a)*sin(b)" => "sin(a + b)");
    simplify_case!(angle_difference, "cos(a)*cos(b) + sin(a)*sin(b)" => "cos(a - b)");
    simplify_case!(quarter_turn, "sin(phi + pi/2)" => "cos(phi)");
    simplify_case!(half_turn, "cos(phi - pi)" => "-cos(phi)");
    simplify_case!(reflection, "sin(pi/2 - phi)" => "cos(phi)");
    simplify_case!(paper_eq_19_entry, "r*cos(phi)*(1/2) + 0*r" => "r*cos(phi)/2");
    simplify_case!(nested_quotient, "r/2/b" => "r/(2*b)");
    simplify_case!(square, "x*x" => "x^2");
    simplify_case!(double_negation, "--x" => "x");
    simplify_case!(common_denominator, "x/a + y/a" => "(x + y)/a");
    simplify_case!(sine_parity, "sin(-a) + sin(a)" => "0");
    simplify_case!(tangent, "sin(t)/cos(t)" => "tan(t)");

    #[test]
    fn paper_robot_entries_simplify_together() {
        // Raw entries of J1 R(phi) and of eq. (19) for two fixed wheels at
        // alpha = +-pi/2, beta = 0, before any cleaning.
        let raw = [
            "cos(phi)*(-sin(pi/2 + 0)) + sin(phi)*cos(pi/2 + 0)",
            "-sin(phi)*(-sin(-pi/2 + 0)) + cos(phi)*cos(-pi/2 + 0)",
            "b*cos(0)",
            "r*cos(phi)*(1/2) + 0*r",
            "1*(sin(phi)*r)/2",
            "r/2/b",
            "0 - r/(2*b)",
            "cos(phi)*cos(phi) + sin(phi)*sin(phi)",
            "0",
        ];
        let out: Vec<String> = simplify_all(&raw.map(expr))
            .iter()
            .map(Expr::to_string)
            .collect();
        assert_eq!(
            out,
            [
                "-cos(phi)",
                "-sin(phi)",
                "b",
                // Factors of equal cost keep the order of the e-class ids,
                // here that of `cos(phi)` met first in the batch.
                "cos(phi)*r/2",
                "sin(phi)*r/2",
                "r/(2*b)",
                "-r/(2*b)",
                "1",
                "0"
            ]
        );
    }

    #[test]
    fn division_by_zero_is_left_alone() {
        assert_eq!(simplify(&expr("x/0")).to_string(), "x/0");
        assert_eq!(simplify(&expr("0/0")).to_string(), "0/0");
    }

    #[test]
    fn shared_subterms_come_back_shared() {
        let entries = [
            expr("r*cos(phi)/2 + 0"),
            expr("1*(r*cos(phi)/2)"),
            expr("r*cos(phi)/2*x"),
        ];
        let out = simplify_all(&entries);
        assert_eq!(out[0].to_string(), "r*cos(phi)/2");
        assert_eq!(out[2].to_string(), "r*cos(phi)/2*x");
        assert!(out[0].ptr_eq(&out[1]), "equal entries share one node");
        let ExprKind::Mul(a, _) = out[2].kind() else {
            panic!("expected a product, got {}", out[2]);
        };
        assert!(
            a.ptr_eq(&out[0]),
            "a subterm of one entry shares the node of another"
        );
    }

    #[test]
    fn rec_expr_conversion_round_trips() {
        let e = expr("-x^2 + r/(2*b) - sin(pi/3)^(-1)");
        let rec = to_rec_expr(&e);
        assert_eq!(from_rec_expr(&rec).unwrap(), e);
        assert!(from_rec_expr(&RecExpr::default()).is_err());
        let bad: RecExpr<Math> = "(pow x y)".parse().unwrap();
        assert_eq!(
            from_rec_expr(&bad).unwrap_err().to_string(),
            "`pow` needs an integer exponent, found `y`"
        );
    }

    #[test]
    fn conversion_shares_repeated_subtrees() {
        // 2^40 leaves as a tree, 41 distinct nodes.
        let mut e = Expr::sym("x");
        for _ in 0..40 {
            e = &e + &e;
        }
        assert_eq!(to_rec_expr(&e).as_ref().len(), 41);
    }

    #[test]
    fn exact_values_of_special_angles() {
        let q = |p: i64, d: i64| BigRational::new(p.into(), d.into());
        let rational = |p: i64, d: i64| Some(Surd::rational(q(p, d)));
        assert_eq!(exact_trig(Func::Cos, &q(1, 2)), rational(0, 1));
        assert_eq!(exact_trig(Func::Sin, &q(-1, 2)), rational(-1, 1));
        assert_eq!(exact_trig(Func::Sin, &q(7, 6)), rational(-1, 2));
        assert_eq!(exact_trig(Func::Cos, &q(5, 3)), rational(1, 2));
        assert_eq!(exact_trig(Func::Tan, &q(3, 4)), rational(-1, 1));
        assert_eq!(
            exact_trig(Func::Tan, &q(1, 3)),
            Some(Surd {
                coeff: q(1, 1),
                radicand: 3
            })
        );
        assert_eq!(
            exact_trig(Func::Sin, &q(5, 4)),
            Some(Surd {
                coeff: q(-1, 2),
                radicand: 2
            })
        );
        assert_eq!(exact_trig(Func::Tan, &q(1, 2)), None);
        assert_eq!(exact_trig(Func::Sin, &q(1, 12)), None);
        assert_eq!(exact_trig(Func::Sin, &q(1, 5)), None);
    }

    #[test]
    fn pathological_sum_returns_within_the_time_limit() {
        let terms: Vec<String> = (0..30)
            .map(|i| format!("a{i}*(b{i} + c{}*a{i})", i % 7))
            .collect();
        let e = expr(&terms.join(" + "));
        let limits = Limits {
            iterations: 1_000,
            nodes: 1_000_000,
            time: Duration::from_millis(200),
        };
        let start = Instant::now();
        let out = simplify_with(&e, &limits);
        assert!(
            start.elapsed() < Duration::from_secs(2),
            "took {:?}",
            start.elapsed()
        );
        let env =
            |s: &str| Some(s.len() as f64 * 0.37 + s.bytes().map(f64::from).sum::<f64>() * 0.01);
        let (a, b) = (e.eval(&env).unwrap(), out.eval(&env).unwrap());
        assert!((a - b).abs() < 1e-9 * a.abs().max(1.0), "{a} != {b}");
    }

    #[test]
    fn default_limits_are_deterministic_on_a_large_input() {
        let terms: Vec<String> = (0..30)
            .map(|i| format!("a{i}*(b{i} + c{}*a{i})", i % 7))
            .collect();
        let e = expr(&terms.join(" + "));
        let first = simplify(&e).to_string();
        for _ in 0..3 {
            assert_eq!(simplify(&e).to_string(), first);
        }
    }

    #[test]
    fn rational_constants_read_and_print() {
        assert_eq!("-3/6".parse::<Rational>().unwrap().to_string(), "-1/2");
        assert_eq!("7".parse::<Rational>().unwrap().to_string(), "7");
        assert!("1/0"
            .parse::<Rational>()
            .unwrap_err()
            .contains("divides by zero"));
        assert!("x".parse::<Rational>().is_err());
        assert!("1/".parse::<Rational>().is_err());
    }
}
