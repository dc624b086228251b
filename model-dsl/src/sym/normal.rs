//! The exact algebraic normal form: an expression as a quotient of two
//! expanded polynomials over atoms ([`super::poly`]), with trigonometric
//! functions of sums and multiples expanded, exact values of `sin`/`cos` at
//! multiples of `pi/12`, and square roots of integers reduced to surds.
//!
//! Equal values give identical trees for polynomial and rational expressions
//! over independent atoms, which is what the derivations produce; zero tests
//! ([`is_zero`]) are exact whenever the atoms are algebraically independent
//! (opaque atoms such as `exp(x)*exp(-x)` are not related to each other).

use super::exact::{self, Exact};
use super::poly::{rational_content, Atom, AtomKind, Mono, Poly, RatFunc};
use crate::expr::{Expr, ExprKind, Func, Func2};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::collections::HashMap;
use std::rc::Rc;

/// Above this many term products a single multiplication is not expanded:
/// the sub-expression stays an opaque atom rather than exhausting memory.
const MAX_PRODUCT_TERMS: usize = 50_000;
/// Powers above this are kept opaque (the derivations never need them).
const MAX_POWER: u32 = 1024;
/// Exponents of atoms stay below this; a larger one keeps the product opaque.
const MAX_EXPONENT: u32 = 1 << 16;
/// `sin(n*u)` is expanded in `sin(u)`, `cos(u)` for `|n|` up to this.
const MAX_MULTIPLE: u32 = 12;
/// Trial division bound when square roots of integers are reduced.
const TRIAL_DIVISION_LIMIT: u32 = 10_000;

/// The normal form of `e` as a readable expression: a polynomial printed term
/// by term (`r*cos(phi)/2`) or a quotient `N/D` of coprime polynomials with
/// the numeric content pulled out (`r/(2*b)`), terms in a deterministic order.
pub fn canonical(e: &Expr) -> Expr {
    to_expr(&rational(e))
}

/// Whether `e` is exactly zero.
pub fn is_zero(e: &Expr) -> bool {
    rational(e).is_zero()
}

/// Whether `a` and `b` have the same value (`a - b` is exactly zero).
pub fn equivalent(a: &Expr, b: &Expr) -> bool {
    is_zero(&(a - b))
}

/// The normal form of `e` as a rational function over atoms.
pub fn rational(e: &Expr) -> RatFunc {
    Normalizer::default().run(e)
}

/// Converts one expression, sharing the work for sub-trees shared by pointer
/// (derivatives of products share a lot).
#[derive(Default)]
struct Normalizer {
    memo: HashMap<*const ExprKind, RatFunc>,
}

fn atom(kind: AtomKind) -> RatFunc {
    RatFunc::atom(Rc::new(kind))
}

fn opaque(e: &Expr) -> RatFunc {
    atom(AtomKind::Opaque(e.clone()))
}

fn integer(n: impl Into<BigInt>) -> BigRational {
    BigRational::from_integer(n.into())
}

/// Whether the product `a * b` is too large to expand.
fn too_big(a: &RatFunc, b: &RatFunc) -> bool {
    let terms = a.numer().len() * b.numer().len() + a.denom().len() * b.denom().len();
    let exponent = |r: &RatFunc| r.numer().max_exponent().max(r.denom().max_exponent());
    terms > MAX_PRODUCT_TERMS || exponent(a) + exponent(b) > MAX_EXPONENT
}

impl Normalizer {
    fn run(&mut self, e: &Expr) -> RatFunc {
        let key = e.kind() as *const ExprKind;
        if let Some(r) = self.memo.get(&key) {
            return r.clone();
        }
        let r = self.convert(e);
        self.memo.insert(key, r.clone());
        r
    }

    fn convert(&mut self, e: &Expr) -> RatFunc {
        match e.kind() {
            ExprKind::Num(r) => RatFunc::constant(r.clone()),
            ExprKind::Pi => atom(AtomKind::Pi),
            ExprKind::Sym(s) => atom(AtomKind::Sym(s.clone())),
            ExprKind::Neg(a) => self.run(a).neg(),
            ExprKind::Add(a, b) => {
                let (x, y) = (self.run(a), self.run(b));
                x.add(&y)
            }
            ExprKind::Sub(a, b) => {
                let (x, y) = (self.run(a), self.run(b));
                x.sub(&y)
            }
            ExprKind::Mul(a, b) => {
                let (x, y) = (self.run(a), self.run(b));
                if too_big(&x, &y) {
                    opaque(e)
                } else {
                    x.mul(&y)
                }
            }
            ExprKind::Div(a, b) => {
                let (x, y) = (self.run(a), self.run(b));
                if too_big(&x, &y) {
                    return opaque(e);
                }
                x.div(&y).unwrap_or_else(|| opaque(e))
            }
            ExprKind::Pow(a, n) => {
                let x = self.run(a);
                power(&x, *n).unwrap_or_else(|| opaque(e))
            }
            ExprKind::Func(f, a) => {
                let x = self.run(a);
                function(*f, &x, e)
            }
            ExprKind::Func2(f, a, b) => {
                let (first, second) = (self.run(a), self.run(b));
                match f {
                    Func2::Atan2 => arc_tangent(&first, &second),
                    Func2::Hypot => sqrt(&first.mul(&first).add(&second.mul(&second))),
                }
            }
        }
    }
}

/// `x^n` by repeated squaring, `None` when it would be too large or `x = 0`, `n < 0`.
fn power(x: &RatFunc, n: i32) -> Option<RatFunc> {
    let mut k = n.unsigned_abs();
    if k > MAX_POWER {
        return None;
    }
    let mut out = RatFunc::one();
    let mut base = x.clone();
    while k > 0 {
        if k & 1 == 1 {
            if too_big(&out, &base) {
                return None;
            }
            out = out.mul(&base);
        }
        k >>= 1;
        if k > 0 {
            if too_big(&base, &base) {
                return None;
            }
            base = base.mul(&base);
        }
    }
    if n < 0 {
        out.recip()
    } else {
        Some(out)
    }
}

fn function(f: Func, arg: &RatFunc, e: &Expr) -> RatFunc {
    match f {
        Func::Sin => trig(arg).1,
        Func::Cos => trig(arg).0,
        Func::Tan => {
            let (c, s) = trig(arg);
            s.div(&c).unwrap_or_else(|| opaque(e))
        }
        Func::Atan => arc_tangent(arg, &RatFunc::one()),
        Func::Asin => arc_sine(arg, exact::asin_twelfths, AtomKind::Asin),
        Func::Acos => arc_sine(arg, exact::acos_twelfths, AtomKind::Acos),
        Func::Sqrt => sqrt(arg),
        Func::Exp if arg.is_zero() => RatFunc::one(),
        Func::Exp => atom(AtomKind::Exp(to_expr(arg))),
        Func::Abs => match arg.as_constant() {
            Some(c) => RatFunc::constant(c.abs()),
            None => {
                let square = arg.denom().as_constant().map(|d| {
                    let u = arg.numer().scale(&d.recip());
                    u.mul(&u)
                });
                atom(AtomKind::Abs {
                    arg: to_expr(arg),
                    square,
                })
            }
        },
    }
}

/// `q * pi`.
fn pi_times(q: BigRational) -> RatFunc {
    RatFunc::from_poly(Poly::atom(Rc::new(AtomKind::Pi)).scale(&q))
}

/// The value of a number of `Q(sqrt 2, sqrt 3)` (the exact sines and
/// cosines), if `r` is one.
fn as_exact(r: &RatFunc) -> Option<Exact> {
    let d = r.denom().as_constant()?;
    let mut out = Exact::zero();
    for (m, c) in r.numer().display_terms() {
        let mut radicand = 1;
        for (a, e) in m {
            match (&**a, e) {
                (AtomKind::Surd(n), 1) => radicand *= n.to_u32()?,
                _ => return None,
            }
        }
        let i = exact::RADICANDS.iter().position(|&k| k == radicand)?;
        out.0[i] += c / &d;
    }
    Some(out)
}

/// The polynomial (in the surds) of an exact value.
fn exact_poly(v: &Exact) -> Poly {
    let s2 = Poly::atom(Rc::new(AtomKind::Surd(2.into())));
    let s3 = Poly::atom(Rc::new(AtomKind::Surd(3.into())));
    let basis = [Poly::one(), s2.clone(), s3.clone(), s2.mul(&s3)];
    basis
        .iter()
        .zip(&v.0)
        .fold(Poly::zero(), |acc, (b, c)| acc.add(&b.scale(c)))
}

/// `atan2(y, x)`: exact at the multiples of `pi/12` (`atan2(1, sqrt(3)) =
/// pi/6`), otherwise an atom whose cosine and sine are `x / hypot(x, y)`
/// and `y / hypot(x, y)` ([`unit`]).
fn arc_tangent(y: &RatFunc, x: &RatFunc) -> RatFunc {
    if let (Some(ey), Some(ex)) = (as_exact(y), as_exact(x)) {
        if let Some(j) = exact::angle_twelfths(&ey, &ex) {
            return pi_times(BigRational::new(j.into(), 12.into()));
        }
    }
    // atan2(c y, c x) = atan2(y, x) for c > 0: the numeric content goes.
    let c = rational_content([y.numer().numeric_content(), x.numer().numeric_content()].iter());
    atom(AtomKind::Atan2 {
        y: to_expr(&y.scale(&c.recip())),
        x: to_expr(&x.scale(&c.recip())),
    })
}

/// `asin(v)` or `acos(v)`: exact at the sines (cosines) of the multiples of
/// `pi/12` the table has, otherwise the atom `kind(v)`.
fn arc_sine(
    v: &RatFunc,
    exact_angle: fn(&Exact) -> Option<i64>,
    kind: fn(Expr) -> AtomKind,
) -> RatFunc {
    match as_exact(v).as_ref().and_then(exact_angle) {
        Some(j) => pi_times(BigRational::new(j.into(), 12.into())),
        None => atom(kind(to_expr(v))),
    }
}

/// `sqrt(c)` of a non-negative rational: `sqrt(p/q) = sqrt(p*q)/q`, the
/// square part of `p*q` taken out, the square-free rest a product of surds.
fn surd(c: &BigRational) -> RatFunc {
    let mut rest = c.numer() * c.denom();
    if rest.is_zero() {
        return RatFunc::zero();
    }
    let mut outside = BigInt::one();
    let mut surds: Mono = Vec::new();
    let mut d = 2u32;
    while d <= TRIAL_DIVISION_LIMIT && BigInt::from(d) * d <= rest {
        let mut k = 0;
        while (&rest % d).is_zero() {
            rest /= d;
            k += 1;
        }
        outside *= num_traits::pow(BigInt::from(d), k / 2);
        if k % 2 == 1 {
            surds.push((Rc::new(AtomKind::Surd(d.into())), 1));
        }
        d += 1;
    }
    if rest > BigInt::one() {
        let root = rest.sqrt();
        if &root * &root == rest {
            outside *= root;
        } else {
            surds.push((Rc::new(AtomKind::Surd(rest)), 1));
        }
    }
    surds.sort();
    RatFunc::from_poly(Poly::monomial(
        surds,
        BigRational::new(outside, c.denom().clone()),
    ))
}

/// `sqrt(u)`: exact for numbers, otherwise `sqrt(c) * sqrt(u/c)` with the
/// positive numeric content `c` of `u` taken out of an opaque root.
fn sqrt(arg: &RatFunc) -> RatFunc {
    if let Some(c) = arg.as_constant() {
        if !c.is_negative() {
            return surd(&c);
        }
    }
    let c = arg.numer().numeric_content();
    let u = arg.scale(&c.recip());
    let square =
        (u.denom().as_constant().is_some() && u.as_constant().is_none()).then(|| u.numer().clone());
    let root = atom(AtomKind::Root {
        arg: to_expr(&u),
        square,
    });
    surd(&c).mul(&root)
}

/// A pair `(cos(angle), sin(angle))`.
type Trig = (RatFunc, RatFunc);

fn add_angles(a: &Trig, b: &Trig) -> Trig {
    (
        a.0.mul(&b.0).sub(&a.1.mul(&b.1)),
        a.1.mul(&b.0).add(&a.0.mul(&b.1)),
    )
}

/// `(cos, sin)` of `n` times the angle whose pair is `unit` (`n` non-zero
/// and at most [`MAX_MULTIPLE`] in size, callers ensure it).
fn multiple_of(n: i64, unit: Trig) -> Trig {
    let mut out = unit.clone();
    for _ in 1..n.unsigned_abs() {
        out = add_angles(&out, &unit);
    }
    if n < 0 {
        out.1 = out.1.neg();
    }
    out
}

/// `(cos, sin)` of `n * base`, expanded in the atoms `cos(base)`, `sin(base)`.
fn multiple(n: i64, base: &Expr) -> Trig {
    multiple_of(
        n,
        (
            atom(AtomKind::Cos(base.clone())),
            atom(AtomKind::Sin(base.clone())),
        ),
    )
}

/// `(cos, sin)` of an inverse trigonometric atom, algebraic in its
/// arguments: `cos(atan2(y, x)) = x / hypot(x, y)`, `cos(asin(v)) =
/// sqrt(1 - v^2)`; `None` for other atoms.
fn unit(a: &Atom) -> Option<Trig> {
    let complement = |v: &RatFunc| sqrt(&RatFunc::one().sub(&v.mul(v)));
    Some(match &**a {
        AtomKind::Atan2 { y, x } => {
            let (y, x) = (rational(y), rational(x));
            let h = sqrt(&x.mul(&x).add(&y.mul(&y)));
            (x.div(&h)?, y.div(&h)?)
        }
        AtomKind::Asin(v) => {
            let v = rational(v);
            (complement(&v), v)
        }
        AtomKind::Acos(v) => {
            let v = rational(v);
            (v.clone(), complement(&v))
        }
        _ => return None,
    })
}

/// `cos(j*pi/12)`: exact in `sqrt(2)`, `sqrt(3)`.
fn cos_twelfth(j: i64) -> RatFunc {
    RatFunc::from_poly(exact_poly(&exact::cos_twelfths(j)))
}

/// `(cos, sin)` of `k*pi`: exact for multiples of `pi/12`, otherwise expanded
/// in `cos(pi/q)`, `sin(pi/q)` (or atoms of the angle itself).
fn pi_multiple(k: &BigRational) -> Trig {
    let two = integer(2);
    let k = k - (k / &two).floor() * &two;
    let twelfths = &k * integer(12);
    if twelfths.is_integer() {
        let j = twelfths.to_integer().to_i64().unwrap_or(0);
        return (cos_twelfth(j), cos_twelfth(6 - j));
    }
    let base_of = |c: BigRational| {
        to_expr(&RatFunc::from_poly(
            Poly::atom(Rc::new(AtomKind::Pi)).scale(&c),
        ))
    };
    match k.numer().to_i64() {
        Some(p) if p.unsigned_abs() <= u64::from(MAX_MULTIPLE) => {
            multiple(p, &base_of(BigRational::new(1.into(), k.denom().clone())))
        }
        _ => multiple(1, &base_of(k.clone())),
    }
}

/// `(cos(u), sin(u))` with `u = k*pi + sum n_i * base_i + rest`, expanded by
/// the angle-sum and multiple-angle formulas.
fn trig(arg: &RatFunc) -> Trig {
    if arg.denom().as_constant().is_none() {
        let (sign, u) = if arg.numer().leading_coefficient().is_negative() {
            (-1, arg.neg())
        } else {
            (1, arg.clone())
        };
        return multiple(sign, &to_expr(&u));
    }
    let mut k = BigRational::zero();
    let mut out: Option<Trig> = None;
    let mut add = |part: Trig| {
        out = Some(match out.take() {
            None => part,
            Some(acc) => add_angles(&acc, &part),
        });
    };
    for (m, c) in arg.numer().display_terms() {
        let sign = if c.is_negative() { -1 } else { 1 };
        if m.is_empty() {
            add(multiple(sign, &Expr::rational(c.abs())));
            continue;
        }
        if m.len() == 1 && *m[0].0 == AtomKind::Pi && m[0].1 == 1 {
            k += c;
            continue;
        }
        let term =
            |scale: BigRational| to_expr(&RatFunc::from_poly(Poly::monomial(m.clone(), scale)));
        let small = c
            .to_integer()
            .to_i64()
            .filter(|p| c.is_integer() && p.unsigned_abs() <= u64::from(MAX_MULTIPLE));
        let inverse = match m.as_slice() {
            [(a, 1)] => small.and_then(|p| Some((p, unit(a)?))),
            _ => None,
        };
        if let Some((p, unit)) = inverse {
            add(multiple_of(p, unit));
            continue;
        }
        let part = match c.numer().to_i64() {
            Some(p) if p.unsigned_abs() <= u64::from(MAX_MULTIPLE) => {
                multiple(p, &term(BigRational::new(1.into(), c.denom().clone())))
            }
            _ => multiple(sign, &term(c.abs())),
        };
        add(part);
    }
    match out {
        None => pi_multiple(&k),
        Some(sum) if k.is_zero() => sum,
        Some(sum) => add_angles(&pi_multiple(&k), &sum),
    }
}

/// The expression of an atom.
fn atom_expr(a: &Atom) -> Expr {
    match &**a {
        AtomKind::Surd(n) => Expr::rational(BigRational::from_integer(n.clone())).sqrt(),
        AtomKind::Pi => Expr::pi(),
        AtomKind::Sym(s) => Expr::sym(s.clone()),
        AtomKind::Sin(u) => u.sin(),
        AtomKind::Cos(u) => u.cos(),
        AtomKind::Exp(u) => u.exp(),
        AtomKind::Atan2 { y, x } if x.is_one_literal() => y.atan(),
        AtomKind::Atan2 { y, x } => y.atan2(x),
        AtomKind::Asin(v) => v.asin(),
        AtomKind::Acos(v) => v.acos(),
        AtomKind::Abs { arg, .. } => arg.abs(),
        AtomKind::Root { arg, .. } => arg.sqrt(),
        AtomKind::Opaque(e) => e.clone(),
    }
}

/// One term `c * m`, printed `p*<factors>/q`; a coefficient `-1` is printed
/// on the first factor (`-r*sin(phi)/2`).
fn term_expr(m: &[(Atom, u32)], c: &BigRational) -> Expr {
    let mut factors = m.iter().map(|(a, e)| {
        let x = atom_expr(a);
        if *e == 1 {
            x
        } else {
            x.pow(i32::try_from(*e).unwrap_or(i32::MAX))
        }
    });
    let Some(first) = factors.next() else {
        return Expr::rational(c.clone());
    };
    let p = c.numer();
    let head = if p.abs().is_one() {
        if p.is_negative() {
            -first
        } else {
            first
        }
    } else {
        Expr::rational(BigRational::from_integer(p.clone())) * first
    };
    let product = factors.fold(head, |acc, f| acc * f);
    if c.denom().is_one() {
        product
    } else {
        product / Expr::rational(BigRational::from_integer(c.denom().clone()))
    }
}

/// A polynomial as a sum of terms in print order, negative terms subtracted.
fn poly_expr(p: &Poly) -> Expr {
    let mut acc: Option<Expr> = None;
    for (m, c) in p.display_terms() {
        acc = Some(match acc {
            None => term_expr(m, c),
            Some(a) if c.is_negative() => a - term_expr(m, &-c),
            Some(a) => a + term_expr(m, c),
        });
    }
    acc.unwrap_or_else(Expr::zero)
}

/// The readable expression of a normal form (see [`canonical`]).
pub fn to_expr(r: &RatFunc) -> Expr {
    if r.denom().as_constant().is_some() {
        return poly_expr(r.numer());
    }
    let num = r.numer();
    let mut c = num.numeric_content();
    if num.leading_coefficient().is_negative() {
        c = -c;
    }
    let primitive = num.scale(&c.recip());
    let p = BigRational::from_integer(c.numer().clone());
    let numer = if primitive.len() == 1 {
        poly_expr(&primitive.scale(&p))
    } else if p.is_one() {
        poly_expr(&primitive)
    } else if (-&p).is_one() {
        -poly_expr(&primitive)
    } else {
        Expr::rational(p) * poly_expr(&primitive)
    };
    let den = poly_expr(r.denom());
    let denom = if c.denom().is_one() {
        den
    } else {
        Expr::rational(BigRational::from_integer(c.denom().clone())) * den
    };
    numer / denom
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::{Config, RngSeed};

    fn s(name: &str) -> Expr {
        Expr::sym(name)
    }

    fn n(k: i64) -> Expr {
        Expr::int(k)
    }

    /// `canonical(input)` prints as `expected`.
    macro_rules! canonical_case {
        ($name:ident, $input:expr => $expected:expr) => {
            #[test]
            fn $name() {
                let input: Expr = $input;
                assert_eq!(canonical(&input).to_string(), $expected, "input {input}");
            }
        };
    }

    canonical_case!(cos_of_half_pi, (Expr::pi() / n(2)).cos() => "0");
    canonical_case!(pythagoras, s("a").sin().pow(2) + s("a").cos().pow(2) => "1");
    canonical_case!(
        sums_of_zero_terms_vanish,
        -s("phi").sin() * Expr::pi().cos() - s("phi").sin() + n(0) * s("l") => "0"
    );
    canonical_case!(
        unit_factors_and_zero_terms_drop,
        s("r") * s("phi").cos() * n(1) / n(2) + n(0) * s("b") => "r*cos(phi)/2"
    );
    canonical_case!(
        negative_coefficient_prints_on_the_first_factor,
        -(s("r") * s("phi").sin()) / n(2) => "-r*sin(phi)/2"
    );
    canonical_case!(
        common_factors_cancel,
        (-(s("b") * s("r"))) / (-(n(2) * s("b"))) => "r/2"
    );
    canonical_case!(quotient_stays, s("r") / (n(2) * s("b")) => "r/(2*b)");
    canonical_case!(
        minus_one_moves_out_of_the_denominator,
        s("r") / (-(n(2) * s("b"))) => "-r/(2*b)"
    );
    canonical_case!(cos_of_quarter_pi, (Expr::pi() / n(4)).cos() => "sqrt(2)/2");
    canonical_case!(sin_of_two_thirds_pi, (n(2) * Expr::pi() / n(3)).sin() => "sqrt(3)/2");
    canonical_case!(
        sin_of_a_twelfth,
        (Expr::pi() / n(12)).sin() => "sqrt(2)*sqrt(3)/4 - sqrt(2)/4"
    );
    canonical_case!(shifted_sine, (s("phi") + Expr::pi() / n(2)).sin() => "cos(phi)");
    canonical_case!(
        angle_sum,
        (s("a") + s("b")).sin() - s("a").sin() * s("b").cos() - s("a").cos() * s("b").sin() => "0"
    );
    canonical_case!(
        double_angle,
        (n(2) * s("x")).sin() - n(2) * s("x").sin() * s("x").cos() => "0"
    );
    canonical_case!(odd_sine_even_cosine, (-s("x")).sin() + s("x").sin() + (-s("x")).cos() => "cos(x)");
    canonical_case!(tangent_times_cosine, s("x").tan() * s("x").cos() => "sin(x)");
    canonical_case!(surd_squared, n(2).sqrt() * n(2).sqrt() => "2");
    canonical_case!(surd_reduced, n(8).sqrt() => "2*sqrt(2)");
    canonical_case!(surd_of_twelve, n(12).sqrt() => "2*sqrt(3)");
    canonical_case!(surd_of_a_fraction, Expr::frac(1, 2).sqrt() => "sqrt(2)/2");
    canonical_case!(surd_denominator_rationalised, n(1) / (n(1) + n(2).sqrt()) => "sqrt(2) - 1");
    // Rationalising by the conjugate `2 sin(x) - sqrt(3)` would make this 0/0
    // at `x = pi/3`, where it is `1/(2 sqrt(3))`: a car's coordinated front
    // wheel got its rate as 0/0 straight ahead that way.
    canonical_case!(
        symbolic_surd_denominator_kept,
        n(1) / (n(2) * s("x").sin() + n(3).sqrt()) => "1/(2*sin(x) + sqrt(3))"
    );
    canonical_case!(exact_decimals, Expr::frac(1, 2) * s("x") - s("x") / n(2) => "0");
    canonical_case!(
        polynomial_cancellation,
        (s("x").pow(2) - n(1)) / (s("x") - n(1)) => "x + 1"
    );
    canonical_case!(
        multivariate_cancellation,
        (s("x").pow(2) - s("y").pow(2)) / (n(3) * s("x") + n(3) * s("y")) => "x/3 - y/3"
    );
    canonical_case!(negative_powers, s("x").pow(-2) * s("x").pow(3) => "x");
    canonical_case!(
        expanded_square,
        (s("x") + n(1)).pow(2) => "x^2 + 2*x + 1"
    );
    canonical_case!(root_squared, s("l").sqrt() * s("l").sqrt() => "l");
    canonical_case!(root_content, (n(4) * s("l")).sqrt() => "2*sqrt(l)");
    canonical_case!(exp_of_zero, (s("x") - s("x")).exp() => "1");
    canonical_case!(abs_of_a_number, n(-3).abs() => "3");
    canonical_case!(abs_squared, (s("x") + s("y")).abs().pow(2) => "x^2 + 2*x*y + y^2");
    canonical_case!(
        sign_squared,
        (s("x") / s("x").abs()) * (s("x") / s("x").abs()) => "1"
    );
    canonical_case!(division_by_zero_stays, s("x") / (s("y") - s("y")) => "x/(y - y)");

    #[test]
    fn deterministic_for_equal_values() {
        let a = (s("x") + s("y")) * (s("x") - s("y"));
        let b = s("x").pow(2) - s("y").pow(2);
        assert_eq!(canonical(&a), canonical(&b));
        assert!(equivalent(&a, &b));
        assert!(!equivalent(&a, &s("x")));
    }

    #[test]
    fn zero_test() {
        assert!(is_zero(&((Expr::pi() / n(2)).cos())));
        assert!(!is_zero(&((Expr::pi() / n(5)).cos())));
        assert!(is_zero(
            &(s("beta").cos().pow(2) * s("l") + s("beta").sin().pow(2) * s("l") - s("l"))
        ));
    }

    fn leaf() -> impl Strategy<Value = Expr> {
        prop_oneof![
            Just(s("x")),
            Just(s("y")),
            Just(s("z")),
            Just(Expr::pi()),
            (-3i64..=3).prop_map(Expr::int),
            (1i64..=4).prop_map(|q| Expr::frac(1, q + 1)),
        ]
    }

    fn expression() -> impl Strategy<Value = Expr> {
        leaf().prop_recursive(4, 24, 2, |inner| {
            prop_oneof![
                inner.clone().prop_map(|a| -a),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a + b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a - b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a * b),
                (inner.clone(), inner.clone()).prop_map(|(a, b)| a / b),
                (inner.clone(), -2i32..=3).prop_map(|(a, k)| a.pow(k)),
                inner.clone().prop_map(|a| a.sin()),
                inner.clone().prop_map(|a| a.cos()),
                inner.clone().prop_map(|a| a.tan()),
                inner.clone().prop_map(|a| a.sqrt()),
                inner.prop_map(|a| a.abs()),
            ]
        })
    }

    proptest! {
        #![proptest_config(Config {
            cases: 512,
            rng_seed: RngSeed::Fixed(0x5eed),
            ..Config::default()
        })]

        /// 512 random expressions: the normal form has the value of the input,
        /// and is its own normal form.
        #[test]
        fn canonical_keeps_the_value(
            e in expression(),
            x in 0.3f64..1.7,
            y in -1.7f64..-0.3,
            z in 0.3f64..1.7,
        ) {
            let env = |name: &str| match name {
                "x" => Some(x),
                "y" => Some(y),
                "z" => Some(z),
                _ => None,
            };
            let before = e.eval(&env).unwrap();
            prop_assume!(before.is_finite() && before.abs() < 1e6);
            let normal = canonical(&e);
            let after = normal.eval(&env).unwrap();
            prop_assert!(
                (after - before).abs() <= 1e-6 * (1.0 + before.abs()),
                "{e} = {before}, canonical {normal} = {after}"
            );
            prop_assert_eq!(canonical(&normal), normal, "not idempotent for {}", e);
        }
    }
}
