//! The rewrite rules of the e-graph simplifier, one table per theme:
//! [`arith_rules`], [`trig_rules`], [`inverse_trig_rules`] and
//! [`exact_angle_rules`].
//!
//! Rules hold for the real values of their variables wherever both sides
//! are defined; a named guard keeps a rule off the values where it would
//! make an undefined term defined (`x/x = 1` needs `x` not known to be
//! zero, `sqrt(a)^2 = a` a constant `a >= 0`).
//! Commutativity and associativity are plain rules: the saturation that
//! runs them is bounded by [`super::egraph::Limits`], and egg's backoff
//! scheduler throttles the rules whose matches explode.

use super::egraph::{exact_trig, ConstantFold, Known, Math, MathEGraph, MathRewrite, Rational};
use crate::expr::Func;
use egg::{rewrite as rw, Applier, Id, Pattern, PatternAst, Rewrite, Subst, Symbol, Var};
use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

/// A pattern variable of the static tables (`?x`).
fn var(name: &str) -> Var {
    name.parse()
        .unwrap_or_else(|e| panic!("`{name}` is not a pattern variable: {e}"))
}

/// The value the analysis knows for the class bound to `v`.
fn known<'a>(egraph: &'a MathEGraph, subst: &Subst, v: Var) -> Option<&'a Known> {
    egraph[subst[v]].data.as_ref()
}

/// `?v` is not known to be zero (a symbol counts as non-zero, as in
/// egg's own math tests: `x/x = 1` is the usual algebraic convention).
fn is_not_zero(v: &str) -> impl Fn(&mut MathEGraph, Id, &Subst) -> bool {
    let v = var(v);
    move |egraph, _, subst| !matches!(known(egraph, subst, v), Some(Known::Rational(r)) if r.is_zero())
}

/// `?v` is a constant at least zero, so that `sqrt(v)^2 = v`.
fn is_nonnegative_constant(v: &str) -> impl Fn(&mut MathEGraph, Id, &Subst) -> bool {
    let v = var(v);
    move |egraph, _, subst| matches!(known(egraph, subst, v), Some(Known::Rational(r)) if !r.is_negative())
}

/// Identities of `+ - * /`, negation and integer powers.
#[rustfmt::skip]
pub fn arith_rules() -> Vec<MathRewrite> {
    vec![
        rw!("comm-add";  "(+ ?a ?b)"        => "(+ ?b ?a)"),
        rw!("comm-mul";  "(* ?a ?b)"        => "(* ?b ?a)"),
        rw!("assoc-add"; "(+ ?a (+ ?b ?c))" => "(+ (+ ?a ?b) ?c)"),
        rw!("assoc-mul"; "(* ?a (* ?b ?c))" => "(* (* ?a ?b) ?c)"),

        rw!("add-zero";  "(+ ?a 0)" => "?a"),
        rw!("sub-zero";  "(- ?a 0)" => "?a"),
        rw!("zero-sub";  "(- 0 ?a)" => "(neg ?a)"),
        rw!("mul-zero";  "(* ?a 0)" => "0"),
        rw!("mul-one";   "(* ?a 1)" => "?a"),
        rw!("div-one";   "(/ ?a 1)" => "?a"),
        rw!("zero-div";  "(/ 0 ?a)" => "0" if is_not_zero("?a")),
        rw!("sub-self";  "(- ?a ?a)" => "0"),
        rw!("div-self";  "(/ ?a ?a)" => "1" if is_not_zero("?a")),

        rw!("neg-neg";       "(neg (neg ?a))"  => "?a"),
        rw!("add-neg";       "(+ ?a (neg ?b))" => "(- ?a ?b)"),
        rw!("sub-as-add";    "(- ?a ?b)"       => "(+ ?a (neg ?b))"),
        rw!("neg-sub";       "(neg (- ?a ?b))" => "(- ?b ?a)"),
        rw!("mul-minus-one"; "(* -1 ?a)"       => "(neg ?a)"),
        rw!("neg-mul";       "(* (neg ?a) ?b)" => "(neg (* ?a ?b))"),
        rw!("mul-neg";       "(neg (* ?a ?b))" => "(* (neg ?a) ?b)"),
        rw!("neg-div";       "(/ (neg ?a) ?b)" => "(neg (/ ?a ?b))"),
        rw!("div-neg";       "(neg (/ ?a ?b))" => "(/ (neg ?a) ?b)"),

        rw!("distribute";  "(* ?a (+ ?b ?c))"        => "(+ (* ?a ?b) (* ?a ?c))"),
        rw!("factor";      "(+ (* ?a ?b) (* ?a ?c))" => "(* ?a (+ ?b ?c))"),
        rw!("factor-sub";  "(- (* ?a ?b) (* ?a ?c))" => "(* ?a (- ?b ?c))"),
        rw!("factor-one";  "(+ ?a (* ?a ?b))"        => "(* ?a (+ 1 ?b))"),
        rw!("add-self";    "(+ ?a ?a)"               => "(* 2 ?a)"),

        rw!("combine-fractions"; "(+ (/ ?x ?a) (/ ?y ?a))" => "(/ (+ ?x ?y) ?a)"),
        rw!("combine-fractions-sub"; "(- (/ ?x ?a) (/ ?y ?a))" => "(/ (- ?x ?y) ?a)"),
        rw!("div-div";      "(/ (/ ?x ?a) ?b)" => "(/ ?x (* ?a ?b))"),
        rw!("mul-div";      "(* ?x (/ ?y ?z))" => "(/ (* ?x ?y) ?z)"),
        rw!("div-mul";      "(/ (* ?x ?y) ?z)" => "(* ?x (/ ?y ?z))"),
        rw!("div-fraction"; "(/ ?x (/ ?y ?z))" => "(/ (* ?x ?z) ?y)" if is_not_zero("?z")),
        rw!("cancel-factor"; "(/ (* ?a ?b) ?a)" => "?b" if is_not_zero("?a")),
        rw!("mul-fraction"; "(* ?x ?c)" => { FractionAsQuotient { x: var("?x"), c: var("?c") } }),

        rw!("mul-self";    "(* ?x ?x)"                   => "(pow ?x 2)"),
        rw!("mul-pow";     "(* ?x (pow ?x ?n))"          => "(pow ?x (+ ?n 1))"),
        rw!("mul-pow-pow"; "(* (pow ?x ?m) (pow ?x ?n))" => "(pow ?x (+ ?m ?n))"),
        rw!("pow-one";     "(pow ?x 1)"                  => "?x"),
        rw!("pow-zero";    "(pow ?x 0)"                  => "1"),
        rw!("pow-minus-one"; "(pow ?x -1)"               => "(/ 1 ?x)"),
        rw!("sqrt-square"; "(sqrt (pow ?x 2))"           => "(abs ?x)"),
        rw!("square-sqrt"; "(pow (sqrt ?a) 2)"           => "?a" if is_nonnegative_constant("?a")),
        rw!("abs-neg";     "(abs (neg ?x))"              => "(abs ?x)"),
    ]
}

/// `sin^2 + cos^2 = 1`, the angle sums and differences both ways, parity,
/// `tan = sin/cos`, and shifts of the argument by multiples of `pi/2`.
#[rustfmt::skip]
pub fn trig_rules() -> Vec<MathRewrite> {
    let mut rules = vec![
        rw!("pythagoras";       "(+ (pow (sin ?a) 2) (pow (cos ?a) 2))" => "1"),
        rw!("one-minus-sin-sq"; "(- 1 (pow (sin ?a) 2))" => "(pow (cos ?a) 2)"),
        rw!("one-minus-cos-sq"; "(- 1 (pow (cos ?a) 2))" => "(pow (sin ?a) 2)"),

        rw!("sin-neg"; "(sin (neg ?a))" => "(neg (sin ?a))"),
        rw!("cos-neg"; "(cos (neg ?a))" => "(cos ?a)"),
        rw!("tan-as-quotient"; "(tan ?a)" => "(/ (sin ?a) (cos ?a))"),
        rw!("quotient-as-tan"; "(/ (sin ?a) (cos ?a))" => "(tan ?a)"),
    ];
    rules.extend(both_ways(
        "sin-sum",
        "(sin (+ ?a ?b))",
        "(+ (* (sin ?a) (cos ?b)) (* (cos ?a) (sin ?b)))",
    ));
    rules.extend(both_ways(
        "sin-diff",
        "(sin (- ?a ?b))",
        "(- (* (sin ?a) (cos ?b)) (* (cos ?a) (sin ?b)))",
    ));
    rules.extend(both_ways(
        "cos-sum",
        "(cos (+ ?a ?b))",
        "(- (* (cos ?a) (cos ?b)) (* (sin ?a) (sin ?b)))",
    ));
    rules.extend(both_ways(
        "cos-diff",
        "(cos (- ?a ?b))",
        "(+ (* (cos ?a) (cos ?b)) (* (sin ?a) (sin ?b)))",
    ));
    for func in [Func::Sin, Func::Cos] {
        let f = func.name();
        let shift = |negate_angle, negate_turn| QuarterTurnShift {
            func,
            angle: var("?a"),
            negate_angle,
            turn: var("?k"),
            negate_turn,
        };
        let (plus, minus, reflect) = (
            format!("({f} (+ ?a ?k))"),
            format!("({f} (- ?a ?k))"),
            format!("({f} (- ?k ?a))"),
        );
        rules.push(custom(format!("{f}-shift"), &plus, shift(false, false)));
        rules.push(custom(format!("{f}-shift-back"), &minus, shift(false, true)));
        rules.push(custom(format!("{f}-reflect"), &reflect, shift(true, false)));
    }
    rules
}

/// The inverse functions under `sin`, `cos` and `tan` (`cos(atan2(y, x)) =
/// x / hypot(x, y)`), and `hypot` as the root of a sum of two squares.
#[rustfmt::skip]
pub fn inverse_trig_rules() -> Vec<MathRewrite> {
    vec![
        rw!("cos-atan2"; "(cos (atan2 ?y ?x))" => "(/ ?x (hypot ?x ?y))"),
        rw!("sin-atan2"; "(sin (atan2 ?y ?x))" => "(/ ?y (hypot ?x ?y))"),
        rw!("tan-atan2"; "(tan (atan2 ?y ?x))" => "(/ ?y ?x)"),
        rw!("atan2-of-one"; "(atan2 ?v 1)"     => "(atan ?v)"),
        rw!("tan-atan";  "(tan (atan ?v))"     => "?v"),
        rw!("sin-asin";  "(sin (asin ?v))"     => "?v"),
        rw!("cos-acos";  "(cos (acos ?v))"     => "?v"),
        rw!("cos-asin";  "(cos (asin ?v))"     => "(sqrt (- 1 (pow ?v 2)))"),
        rw!("sin-acos";  "(sin (acos ?v))"     => "(sqrt (- 1 (pow ?v 2)))"),

        rw!("hypot-as-root"; "(sqrt (+ (pow ?a 2) (pow ?b 2)))" => "(hypot ?a ?b)"),
        rw!("hypot-comm";    "(hypot ?a ?b)"                    => "(hypot ?b ?a)"),
        rw!("hypot-neg";     "(hypot (neg ?a) ?b)"              => "(hypot ?a ?b)"),
    ]
}

/// `sin`, `cos` and `tan` of rational multiples of `pi` whose value is a
/// surd, such as `sin(pi/4) = sqrt(2)/2` and `tan(pi/3) = sqrt(3)`. (The
/// rational values, such as `cos(pi/2) = 0`, are folded by
/// [`ConstantFold`] as soon as the node appears.)
pub fn exact_angle_rules() -> Vec<MathRewrite> {
    [Func::Sin, Func::Cos, Func::Tan]
        .into_iter()
        .map(|func| {
            let pattern = format!("({} ?x)", func.name());
            let exact = ExactAngle {
                func,
                arg: var("?x"),
            };
            custom(format!("exact-{}", func.name()), &pattern, exact)
        })
        .collect()
}

/// A pattern of the static rule tables (the tests build every table, so a
/// typo fails them rather than a user's run).
fn pattern(text: &str) -> Pattern<Math> {
    text.parse()
        .unwrap_or_else(|e| panic!("rule pattern `{text}` does not parse: {e}"))
}

/// A rule with a hand-written applier.
fn custom(
    name: String,
    lhs: &str,
    applier: impl Applier<Math, ConstantFold> + Send + Sync + 'static,
) -> MathRewrite {
    Rewrite::new(name.clone(), pattern(lhs), applier)
        .unwrap_or_else(|e| panic!("rule `{name}` is malformed: {e}"))
}

/// A rule and its reverse, the reverse named `<name>-rev`.
fn both_ways(name: &str, lhs: &str, rhs: &str) -> Vec<MathRewrite> {
    let (l, r) = (pattern(lhs), pattern(rhs));
    [
        (name.to_string(), l.clone(), r.clone()),
        (format!("{name}-rev"), r, l),
    ]
    .into_iter()
    .map(|(name, from, to)| {
        Rewrite::new(name.clone(), from, to)
            .unwrap_or_else(|e| panic!("rule `{name}` is malformed: {e}"))
    })
    .collect()
}

/// `x * p/q = p*x/q` for a literal fraction `p/q`, so that `x*(1/2)` can
/// be extracted as `x/2`.
struct FractionAsQuotient {
    x: Var,
    c: Var,
}

impl Applier<Math, ConstantFold> for FractionAsQuotient {
    fn apply_one(
        &self,
        egraph: &mut MathEGraph,
        eclass: Id,
        subst: &Subst,
        _searcher_ast: Option<&PatternAst<Math>>,
        _rule_name: Symbol,
    ) -> Vec<Id> {
        let c = match known(egraph, subst, self.c) {
            Some(Known::Rational(c)) if !c.is_integer() => c.clone(),
            _ => return vec![],
        };
        let integer = |egraph: &mut MathEGraph, n: &BigInt| {
            egraph.add(Math::Num(Rational(BigRational::from_integer(n.clone()))))
        };
        let x = subst[self.x];
        let p = c.numer().abs();
        let numerator = if p.is_one() {
            x
        } else {
            let p = integer(egraph, &p);
            egraph.add(Math::Mul([p, x]))
        };
        let q = integer(egraph, c.denom());
        let mut quotient = egraph.add(Math::Div([numerator, q]));
        if c.is_negative() {
            quotient = egraph.add(Math::Neg(quotient));
        }
        union_into(egraph, eclass, quotient)
    }
}

/// `f(a + k*pi/2)` as `+-sin(a)` or `+-cos(a)`, for `f` sine or cosine and
/// an integer `k`. The pattern binds the angle `?a` and the turn `?k`
/// (a multiple of `pi` the analysis knows); `negate_*` say which of them
/// the pattern subtracts.
struct QuarterTurnShift {
    func: Func,
    angle: Var,
    negate_angle: bool,
    turn: Var,
    negate_turn: bool,
}

impl Applier<Math, ConstantFold> for QuarterTurnShift {
    fn apply_one(
        &self,
        egraph: &mut MathEGraph,
        eclass: Id,
        subst: &Subst,
        _searcher_ast: Option<&PatternAst<Math>>,
        _rule_name: Symbol,
    ) -> Vec<Id> {
        let Some(Known::PiMultiple(q)) = known(egraph, subst, self.turn) else {
            return vec![];
        };
        let half_turns = q * BigRational::from_integer(2.into());
        if !half_turns.is_integer() {
            return vec![];
        }
        let Some(k) = half_turns.numer().mod_floor(&BigInt::from(4)).to_u8() else {
            return vec![];
        };
        let k = if self.negate_turn { (4 - k) % 4 } else { k };
        let mut a = subst[self.angle];
        if self.negate_angle {
            a = egraph.add(Math::Neg(a));
        }
        // sin(a + k pi/2) = sin a, cos a, -sin a, -cos a; cos is sin shifted by one.
        let k = if self.func == Func::Cos {
            (k + 1) % 4
        } else {
            k
        };
        let base = if k % 2 == 0 {
            egraph.add(Math::Sin(a))
        } else {
            egraph.add(Math::Cos(a))
        };
        let value = if k >= 2 {
            egraph.add(Math::Neg(base))
        } else {
            base
        };
        union_into(egraph, eclass, value)
    }
}

/// `f(q*pi)` as its exact surd value, for `f` sine, cosine or tangent.
struct ExactAngle {
    func: Func,
    arg: Var,
}

impl Applier<Math, ConstantFold> for ExactAngle {
    fn apply_one(
        &self,
        egraph: &mut MathEGraph,
        eclass: Id,
        subst: &Subst,
        _searcher_ast: Option<&PatternAst<Math>>,
        _rule_name: Symbol,
    ) -> Vec<Id> {
        let Some(Known::PiMultiple(q)) = known(egraph, subst, self.arg) else {
            return vec![];
        };
        let Some(value) = exact_trig(self.func, &q.clone()) else {
            return vec![];
        };
        let value = egraph.add_expr(&value.to_rec_expr());
        union_into(egraph, eclass, value)
    }
}

/// Merges `value` into `eclass`, reporting the class if that changed it.
fn union_into(egraph: &mut MathEGraph, eclass: Id, value: Id) -> Vec<Id> {
    if egraph.union(eclass, value) {
        vec![eclass]
    } else {
        vec![]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    #[test]
    fn rule_names_are_unique_and_kebab_case() {
        let all: Vec<MathRewrite> = [
            arith_rules(),
            trig_rules(),
            inverse_trig_rules(),
            exact_angle_rules(),
        ]
        .into_iter()
        .flatten()
        .collect();
        let names: BTreeSet<String> = all.iter().map(|r| r.name.to_string()).collect();
        assert_eq!(names.len(), all.len(), "duplicate rule names");
        for name in &names {
            assert!(
                name.bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-'),
                "`{name}` is not kebab-case"
            );
        }
        assert!(names.contains("pythagoras") && names.contains("sin-sum-rev"));
    }
}
