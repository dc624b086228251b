//! Lowering symbolic expressions to straight-line Rust: `let` bindings for
//! every shared subexpression, constants folded, nothing allocated.
//!
//! The outputs of one function are lowered together into one hash-consed
//! graph: structurally equal subtrees become one node whether or not the
//! e-graph's extraction already shares them by pointer, so `sin(phi)` is
//! computed once per call however many entries use it. A node used more
//! than once is bound to a `let`; a node used once is written inline where it
//! is used. Constant subtrees are folded at generation time, exactly where
//! they are rational (`1/2 * 2` is `1`), in `f64` otherwise (`sin(1)`).
//! Integer powers become products (`x^3` is `x2 * x` with `x2 = x * x`), so
//! the code needs no `powi` and runs unchanged on `core` with `libm`.

use crate::target::{Float, Math, Target};
use model_dsl::expr::rational_to_f64;
use model_dsl::{Expr, ExprKind, Func, Func2};
use num_rational::BigRational;
use num_traits::{One, Signed, Zero};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt;

/// The operations one function performs per call, each shared subexpression
/// counted once (the header of every emitted file lists these): the tape's
/// counts, one notion of cost for both back ends.
pub use model_dsl::eval::OpCounts;

/// A symbol the expressions mention that the caller gave no code for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownSymbol(pub String);

impl fmt::Display for UnknownSymbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "generated code cannot evaluate `{}`: it is neither a parameter nor an input of the function",
            self.0
        )
    }
}

impl std::error::Error for UnknownSymbol {}

/// Straight-line code computing a list of outputs.
#[derive(Clone, Debug)]
pub struct Lowered {
    /// The `let` statements, in dependency order.
    pub statements: TokenStream,
    /// One expression per output, in the order given, using the bindings.
    pub outputs: Vec<TokenStream>,
    /// What one evaluation costs.
    pub counts: OpCounts,
    /// The symbols the code reads (so a caller can tell an unused argument).
    pub used: BTreeSet<String>,
}

impl Lowered {
    /// The statements followed by the outputs as an array expression: the
    /// body of a function returning `[F; N]`.
    pub fn array_body(&self) -> TokenStream {
        let statements = &self.statements;
        let outputs = &self.outputs;
        quote! {
            #statements
            [#(#outputs),*]
        }
    }
}

/// The key under which [`lower`]'s `symbols` give the code of `f` of the
/// symbol `x` (`sin(beta)`), which the code then reads instead of calling
/// `f`: a steered robot's functions read the sines and cosines of its
/// angles, taken once per evaluation.
pub fn given(f: Func, x: &str) -> String {
    format!("{}({x})", f.name())
}

/// Lowers `outputs` to straight-line code over the symbols in `symbols`
/// (each symbol's code, e.g. `p.r` or `q[2]`, and of a function of a
/// symbol under [`given`]'s key). Temporaries are named
/// `<prefix>0`, `<prefix>1`, ...
pub fn lower(
    outputs: &[Expr],
    symbols: &BTreeMap<String, TokenStream>,
    target: Target,
    prefix: &str,
) -> Result<Lowered, UnknownSymbol> {
    let mut graph = Graph::default();
    let mut memo = HashMap::new();
    let roots = outputs
        .iter()
        .map(|e| graph.lower_expr(e, symbols, &mut memo))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(graph.emit(&roots, symbols, target, prefix))
}

/// A node of the hash-consed graph; children are indices of earlier nodes.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Node {
    Exact(BigRational),
    /// A folded float constant, by its bits (so that nodes hash).
    Float(u64),
    Sym(String),
    Neg(usize),
    Add(usize, usize),
    Sub(usize, usize),
    Mul(usize, usize),
    Div(usize, usize),
    Func(Func, usize),
    Func2(Func2, usize, usize),
}

/// Binding strength of emitted code, higher binds tighter.
const PREC_ADD: u8 = 1;
const PREC_MUL: u8 = 2;
const PREC_NEG: u8 = 3;
const PREC_ATOM: u8 = 4;

#[derive(Default)]
struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, usize>,
}

impl Graph {
    fn intern(&mut self, node: Node) -> usize {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = self.nodes.len();
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    fn exact(&mut self, r: BigRational) -> usize {
        self.intern(Node::Exact(r))
    }

    /// A float constant; `None` when it is not finite (the operation is
    /// then kept, so the generated code computes it at run time).
    fn float(&mut self, v: f64) -> Option<usize> {
        v.is_finite().then(|| self.intern(Node::Float(v.to_bits())))
    }

    fn constant(&self, id: usize) -> Option<f64> {
        match &self.nodes[id] {
            Node::Exact(r) => Some(rational_to_f64(r)),
            Node::Float(bits) => Some(f64::from_bits(*bits)),
            _ => None,
        }
    }

    fn rational(&self, id: usize) -> Option<&BigRational> {
        match &self.nodes[id] {
            Node::Exact(r) => Some(r),
            _ => None,
        }
    }

    fn is_value(&self, id: usize, v: f64) -> bool {
        self.constant(id) == Some(v)
    }

    fn lower_expr(
        &mut self,
        e: &Expr,
        symbols: &BTreeMap<String, TokenStream>,
        memo: &mut HashMap<*const ExprKind, usize>,
    ) -> Result<usize, UnknownSymbol> {
        let key = e.kind() as *const ExprKind;
        if let Some(&id) = memo.get(&key) {
            return Ok(id);
        }
        let mut sub = |x: &Expr, g: &mut Graph| g.lower_expr(x, symbols, memo);
        let id = match e.kind() {
            ExprKind::Num(r) => self.exact(r.clone()),
            ExprKind::Pi => self.intern(Node::Float(std::f64::consts::PI.to_bits())),
            ExprKind::Sym(s) => {
                if !symbols.contains_key(s) {
                    return Err(UnknownSymbol(s.clone()));
                }
                self.intern(Node::Sym(s.clone()))
            }
            ExprKind::Neg(a) => {
                let a = sub(a, self)?;
                self.neg(a)
            }
            ExprKind::Add(a, b) => {
                let (a, b) = (sub(a, self)?, sub(b, self)?);
                self.add(a, b)
            }
            ExprKind::Sub(a, b) => {
                let (a, b) = (sub(a, self)?, sub(b, self)?);
                self.sub(a, b)
            }
            ExprKind::Mul(a, b) => {
                let (a, b) = (sub(a, self)?, sub(b, self)?);
                self.mul(a, b)
            }
            ExprKind::Div(a, b) => {
                let (a, b) = (sub(a, self)?, sub(b, self)?);
                self.div(a, b)
            }
            ExprKind::Pow(a, n) => {
                let a = sub(a, self)?;
                self.pow(a, *n)
            }
            ExprKind::Func(f, a) => match a.kind() {
                ExprKind::Sym(x) if symbols.contains_key(&given(*f, x)) => {
                    self.intern(Node::Sym(given(*f, x)))
                }
                _ => {
                    let a = sub(a, self)?;
                    self.func(*f, a)
                }
            },
            ExprKind::Func2(f, a, b) => {
                let (a, b) = (sub(a, self)?, sub(b, self)?);
                self.func2(*f, a, b)
            }
        };
        memo.insert(key, id);
        Ok(id)
    }

    fn neg(&mut self, a: usize) -> usize {
        if let Some(r) = self.rational(a) {
            return self.exact(-r.clone());
        }
        if let Some(id) = self.constant(a).and_then(|v| self.float(-v)) {
            return id;
        }
        match self.nodes[a] {
            Node::Neg(inner) => inner,
            Node::Sub(x, y) => self.intern(Node::Sub(y, x)),
            _ => self.intern(Node::Neg(a)),
        }
    }

    fn add(&mut self, a: usize, b: usize) -> usize {
        if let (Some(x), Some(y)) = (self.rational(a), self.rational(b)) {
            return self.exact(x + y);
        }
        if let (Some(x), Some(y)) = (self.constant(a), self.constant(b)) {
            if let Some(id) = self.float(x + y) {
                return id;
            }
        }
        if self.is_value(a, 0.0) {
            return b;
        }
        if self.is_value(b, 0.0) {
            return a;
        }
        match (&self.nodes[a], &self.nodes[b]) {
            (_, Node::Neg(y)) => {
                let y = *y;
                self.intern(Node::Sub(a, y))
            }
            (Node::Neg(x), _) => {
                let x = *x;
                self.intern(Node::Sub(b, x))
            }
            _ => self.intern(Node::Add(a, b)),
        }
    }

    fn sub(&mut self, a: usize, b: usize) -> usize {
        if let (Some(x), Some(y)) = (self.rational(a), self.rational(b)) {
            return self.exact(x - y);
        }
        if let (Some(x), Some(y)) = (self.constant(a), self.constant(b)) {
            if let Some(id) = self.float(x - y) {
                return id;
            }
        }
        if self.is_value(b, 0.0) {
            return a;
        }
        if self.is_value(a, 0.0) {
            return self.neg(b);
        }
        match self.nodes[b] {
            Node::Neg(y) => self.intern(Node::Add(a, y)),
            _ => self.intern(Node::Sub(a, b)),
        }
    }

    /// `x * 0` folds to `0`: exact for the finite values the generated code
    /// is documented for.
    fn mul(&mut self, a: usize, b: usize) -> usize {
        if let (Some(x), Some(y)) = (self.rational(a), self.rational(b)) {
            return self.exact(x * y);
        }
        if let (Some(x), Some(y)) = (self.constant(a), self.constant(b)) {
            if let Some(id) = self.float(x * y) {
                return id;
            }
        }
        for (c, other) in [(a, b), (b, a)] {
            if self.is_value(c, 0.0) {
                return c;
            }
            if self.is_value(c, 1.0) {
                return other;
            }
            if self.is_value(c, -1.0) {
                return self.neg(other);
            }
        }
        match (&self.nodes[a], &self.nodes[b]) {
            (Node::Neg(x), Node::Neg(y)) => {
                let (x, y) = (*x, *y);
                self.mul(x, y)
            }
            (Node::Neg(x), _) => {
                let x = *x;
                let m = self.mul(x, b);
                self.neg(m)
            }
            (_, Node::Neg(y)) => {
                let y = *y;
                let m = self.mul(a, y);
                self.neg(m)
            }
            _ => self.intern(Node::Mul(a, b)),
        }
    }

    /// Division by a constant becomes a multiplication by its reciprocal
    /// (folded here, once, instead of a division on every call).
    fn div(&mut self, a: usize, b: usize) -> usize {
        if let (Some(x), Some(y)) = (self.rational(a), self.rational(b)) {
            if !y.is_zero() {
                return self.exact(x / y);
            }
        }
        if let Some(y) = self.rational(b) {
            if !y.is_zero() {
                let inv = self.exact(y.recip());
                return self.mul(a, inv);
            }
        }
        if let Some(y) = self.constant(b) {
            if let Some(inv) = (y != 0.0).then(|| self.float(1.0 / y)).flatten() {
                return self.mul(a, inv);
            }
        }
        if self.is_value(a, 0.0) && self.constant(b).is_none() {
            return a;
        }
        if let Node::Neg(x) = self.nodes[a] {
            let d = self.div(x, b);
            return self.neg(d);
        }
        self.intern(Node::Div(a, b))
    }

    /// `a^n` by repeated squaring; a negative `n` is `1 / a^-n`.
    fn pow(&mut self, a: usize, n: i32) -> usize {
        if let Some(r) = self.rational(a) {
            if n >= 0 || !r.is_zero() {
                return self.exact(r.pow(n));
            }
        }
        let positive = self.pow_unsigned(a, n.unsigned_abs());
        if n < 0 {
            let one = self.exact(BigRational::one());
            self.div(one, positive)
        } else {
            positive
        }
    }

    fn pow_unsigned(&mut self, a: usize, n: u32) -> usize {
        match n {
            0 => self.exact(BigRational::one()),
            1 => a,
            _ => {
                let half = self.pow_unsigned(a, n / 2);
                let square = self.mul(half, half);
                if n % 2 == 1 {
                    self.mul(square, a)
                } else {
                    square
                }
            }
        }
    }

    fn func(&mut self, f: Func, a: usize) -> usize {
        if let (Func::Abs, Some(r)) = (f, self.rational(a)) {
            return self.exact(r.abs());
        }
        if let Some(id) = self.constant(a).and_then(|v| self.float(f.apply(v))) {
            return id;
        }
        self.intern(Node::Func(f, a))
    }

    fn func2(&mut self, f: Func2, a: usize, b: usize) -> usize {
        if let (Some(x), Some(y)) = (self.constant(a), self.constant(b)) {
            if let Some(id) = self.float(f.apply(x, y)) {
                return id;
            }
        }
        self.intern(Node::Func2(f, a, b))
    }

    fn children(&self, id: usize) -> Vec<usize> {
        match self.nodes[id] {
            Node::Exact(_) | Node::Float(_) | Node::Sym(_) => vec![],
            Node::Neg(a) | Node::Func(_, a) => vec![a],
            Node::Add(a, b)
            | Node::Sub(a, b)
            | Node::Mul(a, b)
            | Node::Div(a, b)
            | Node::Func2(_, a, b) => vec![a, b],
        }
    }

    fn is_leaf(&self, id: usize) -> bool {
        matches!(
            self.nodes[id],
            Node::Exact(_) | Node::Float(_) | Node::Sym(_)
        )
    }

    fn emit(
        &self,
        roots: &[usize],
        symbols: &BTreeMap<String, TokenStream>,
        target: Target,
        prefix: &str,
    ) -> Lowered {
        let mut uses = vec![0usize; self.nodes.len()];
        let mut reached = vec![false; self.nodes.len()];
        let mut stack: Vec<usize> = roots.to_vec();
        for &r in roots {
            uses[r] += 1;
        }
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut reached[id], true) {
                continue;
            }
            for c in self.children(id) {
                uses[c] += 1;
                stack.push(c);
            }
        }
        let mut counts = OpCounts::default();
        let mut used = BTreeSet::new();
        for (id, node) in self.nodes.iter().enumerate() {
            if !reached[id] {
                continue;
            }
            match node {
                Node::Exact(_) | Node::Float(_) => {}
                Node::Sym(s) => {
                    used.insert(s.clone());
                }
                Node::Neg(_) => counts.neg += 1,
                Node::Add(..) | Node::Sub(..) => counts.add += 1,
                Node::Mul(..) => counts.mul += 1,
                Node::Div(..) => counts.div += 1,
                Node::Func(f, _) => counts.count_func(*f),
                Node::Func2(f, ..) => counts.count_func2(*f),
            }
        }
        let mut emitter = Emitter {
            graph: self,
            symbols,
            target,
            prefix,
            uses,
            bound: HashMap::new(),
            visited: vec![false; self.nodes.len()],
            statements: TokenStream::new(),
        };
        for &r in roots {
            emitter.visit(r);
        }
        let outputs = roots.iter().map(|&r| emitter.render(r).0).collect();
        Lowered {
            statements: emitter.statements,
            outputs,
            counts,
            used,
        }
    }
}

struct Emitter<'a> {
    graph: &'a Graph,
    symbols: &'a BTreeMap<String, TokenStream>,
    target: Target,
    prefix: &'a str,
    uses: Vec<usize>,
    bound: HashMap<usize, Ident>,
    visited: Vec<bool>,
    statements: TokenStream,
}

impl Emitter<'_> {
    /// Binds, children first, every node used more than once.
    fn visit(&mut self, id: usize) {
        if self.graph.is_leaf(id) || std::mem::replace(&mut self.visited[id], true) {
            return;
        }
        for c in self.graph.children(id) {
            self.visit(c);
        }
        if self.uses[id] > 1 {
            let (code, _) = self.render(id);
            let name = format_ident!("{}{}", self.prefix, self.bound.len());
            self.statements.extend(quote!(let #name = #code;));
            self.bound.insert(id, name);
        }
    }

    /// The code of a node and how tightly it binds.
    fn render(&self, id: usize) -> (TokenStream, u8) {
        if let Some(name) = self.bound.get(&id) {
            return (quote!(#name), PREC_ATOM);
        }
        let g = self.graph;
        match &g.nodes[id] {
            Node::Exact(r) => self.literal(rational_to_f64(r)),
            Node::Float(bits) => self.literal(f64::from_bits(*bits)),
            Node::Sym(s) => (self.symbols[s].clone(), PREC_ATOM),
            Node::Neg(a) => {
                let a = self.operand(*a, PREC_NEG);
                (quote!(-#a), PREC_NEG)
            }
            Node::Add(a, b) => self.binary(*a, quote!(+), *b, PREC_ADD),
            Node::Sub(a, b) => self.binary(*a, quote!(-), *b, PREC_ADD),
            Node::Mul(a, b) => self.binary(*a, quote!(*), *b, PREC_MUL),
            Node::Div(a, b) => self.binary(*a, quote!(/), *b, PREC_MUL),
            Node::Func(f, a) => (self.call(*f, *a), PREC_ATOM),
            Node::Func2(f, a, b) => (self.call2(*f, *a, *b), PREC_ATOM),
        }
    }

    /// Left-associative: the right operand of `a - (b - c)` keeps its parentheses.
    fn binary(&self, a: usize, op: TokenStream, b: usize, prec: u8) -> (TokenStream, u8) {
        let a = self.operand(a, prec);
        let b = self.operand(b, prec + 1);
        (quote!(#a #op #b), prec)
    }

    fn operand(&self, id: usize, min: u8) -> TokenStream {
        let (code, prec) = self.render(id);
        if prec < min {
            quote!((#code))
        } else {
            code
        }
    }

    fn call(&self, f: Func, a: usize) -> TokenStream {
        match self.target.math {
            Math::Std => {
                let recv = self.operand(a, PREC_ATOM);
                let method = Ident::new(f.name(), Span::call_site());
                quote!(#recv.#method())
            }
            Math::Libm => {
                let (arg, _) = self.render(a);
                let base = match f {
                    Func::Abs => "fabs",
                    other => other.name(),
                };
                let name = match self.target.float {
                    Float::F64 => Ident::new(base, Span::call_site()),
                    Float::F32 => format_ident!("{base}f"),
                };
                quote!(libm::#name(#arg))
            }
        }
    }

    /// `a.atan2(b)` with `std`, `libm::atan2(a, b)` (`atan2f` for `f32`) without.
    fn call2(&self, f: Func2, a: usize, b: usize) -> TokenStream {
        let (second, _) = self.render(b);
        match self.target.math {
            Math::Std => {
                let recv = self.operand(a, PREC_ATOM);
                let method = Ident::new(f.name(), Span::call_site());
                quote!(#recv.#method(#second))
            }
            Math::Libm => {
                let (first, _) = self.render(a);
                let name = match self.target.float {
                    Float::F64 => Ident::new(f.name(), Span::call_site()),
                    Float::F32 => format_ident!("{}f", f.name()),
                };
                quote!(libm::#name(#first, #second))
            }
        }
    }

    /// A float literal of the target type; the constants `core` names are
    /// written by name (clippy rejects their digits as approximations).
    fn literal(&self, v: f64) -> (TokenStream, u8) {
        let magnitude = v.abs();
        let code = match named_constant(magnitude, self.target.float) {
            Some(name) => {
                let ty = self.target.float_type();
                let name = Ident::new(name, Span::call_site());
                quote!(core::#ty::consts::#name)
            }
            None => {
                let lit = match self.target.float {
                    Float::F64 => Literal::f64_unsuffixed(magnitude),
                    Float::F32 => Literal::f32_unsuffixed(magnitude as f32),
                };
                quote!(#lit)
            }
        };
        if v.is_sign_negative() && v != 0.0 {
            (quote!(-#code), PREC_NEG)
        } else {
            (code, PREC_ATOM)
        }
    }
}

/// The name in `core::{f64,f32}::consts` of a value, if it is one of them.
fn named_constant(v: f64, float: Float) -> Option<&'static str> {
    use std::f64::consts as c;
    let table = [
        (c::PI, "PI"),
        (c::TAU, "TAU"),
        (c::FRAC_PI_2, "FRAC_PI_2"),
        (c::FRAC_PI_3, "FRAC_PI_3"),
        (c::FRAC_PI_4, "FRAC_PI_4"),
        (c::FRAC_PI_6, "FRAC_PI_6"),
        (c::FRAC_PI_8, "FRAC_PI_8"),
        (c::FRAC_1_PI, "FRAC_1_PI"),
        (c::FRAC_2_PI, "FRAC_2_PI"),
        (c::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
        (c::SQRT_2, "SQRT_2"),
        (c::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
        (c::E, "E"),
        (c::LOG2_E, "LOG2_E"),
        (c::LOG10_E, "LOG10_E"),
        (c::LN_2, "LN_2"),
        (c::LN_10, "LN_10"),
    ];
    table
        .into_iter()
        .find(|(value, _)| match float {
            Float::F64 => *value == v,
            Float::F32 => *value as f32 == v as f32,
        })
        .map(|(_, name)| name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn symbols(names: &[(&str, &str)]) -> BTreeMap<String, TokenStream> {
        names
            .iter()
            .map(|(n, code)| (n.to_string(), code.parse().unwrap()))
            .collect()
    }

    fn code(l: &Lowered) -> String {
        l.array_body().to_string()
    }

    #[test]
    fn shared_subexpressions_are_bound_once() {
        let phi = Expr::sym("phi");
        let r = Expr::sym("r");
        // Built twice, structurally equal: still one `sin` and one `cos`.
        let outputs = [
            r.clone() * phi.cos(),
            r.clone() * phi.sin(),
            phi.sin() * phi.cos(),
        ];
        let l = lower(
            &outputs,
            &symbols(&[("phi", "q[2]"), ("r", "p.r")]),
            Target::default(),
            "t",
        )
        .unwrap();
        assert_eq!(l.counts.sin, 1);
        assert_eq!(l.counts.cos, 1);
        assert_eq!(l.counts.mul, 3);
        assert_eq!(
            code(&l),
            "let t0 = q [2] . cos () ; let t1 = q [2] . sin () ; [p . r * t0 , p . r * t1 , t1 * t0]"
        );
    }

    #[test]
    fn constants_fold_exactly_and_divisions_by_constants_become_products() {
        let x = Expr::sym("x");
        let half = Expr::frac(1, 2);
        let e = (half.clone() * Expr::int(2)) * x.clone() / Expr::int(4) + Expr::zero();
        let l = lower(&[e], &symbols(&[("x", "x")]), Target::default(), "t").unwrap();
        assert_eq!(code(&l), "[x * 0.25]");
        assert_eq!(l.counts.div, 0);
        assert_eq!(l.counts.mul, 1);
    }

    #[test]
    fn powers_are_products_and_precedence_is_kept() {
        let (a, b, c) = (Expr::sym("a"), Expr::sym("b"), Expr::sym("c"));
        let outputs = [
            (a.clone() + b.clone()).pow(3),
            a.clone() - (b.clone() - c.clone()),
            -(a.clone() * b.clone()),
            a.clone() / (b.clone() * c.clone()),
            b.pow(-2),
        ];
        let l = lower(
            &outputs,
            &symbols(&[("a", "a"), ("b", "b"), ("c", "c")]),
            Target::default(),
            "t",
        )
        .unwrap();
        assert_eq!(
            code(&l),
            "let t0 = a + b ; \
             [t0 * t0 * t0 , a - (b - c) , - (a * b) , a / (b * c) , 1.0 / (b * b)]"
        );
    }

    #[test]
    fn pi_and_libm_for_f32() {
        let phi = Expr::sym("phi");
        let e = (phi.clone() + Expr::pi() / Expr::int(2)).sin() + phi.abs();
        let target = Target {
            float: Float::F32,
            math: Math::Libm,
        };
        let l = lower(&[e], &symbols(&[("phi", "phi")]), target, "t").unwrap();
        assert_eq!(
            code(&l),
            "[libm :: sinf (phi + core :: f32 :: consts :: FRAC_PI_2) + libm :: fabsf (phi)]"
        );
    }

    /// The inverse functions and `hypot` as `std` methods, and as `libm`
    /// calls in both precisions; constant arguments fold.
    #[test]
    fn inverse_trigonometry_for_every_target() {
        let (x, y) = (Expr::sym("x"), Expr::sym("y"));
        let e = y.atan2(&x) + x.hypot(&y) * x.asin() - y.acos() / x.atan()
            + Expr::one().atan2(&Expr::one());
        let syms = symbols(&[("x", "x"), ("y", "y")]);
        let text = |float, math| {
            let l = lower(std::slice::from_ref(&e), &syms, Target { float, math }, "t").unwrap();
            code(&l)
        };
        assert_eq!(
            text(Float::F64, Math::Std),
            "[y . atan2 (x) + x . hypot (y) * x . asin () - y . acos () / x . atan () \
             + core :: f64 :: consts :: FRAC_PI_4]"
        );
        assert_eq!(
            text(Float::F64, Math::Libm),
            "[libm :: atan2 (y , x) + libm :: hypot (x , y) * libm :: asin (x) \
             - libm :: acos (y) / libm :: atan (x) + core :: f64 :: consts :: FRAC_PI_4]"
        );
        assert_eq!(
            text(Float::F32, Math::Libm),
            "[libm :: atan2f (y , x) + libm :: hypotf (x , y) * libm :: asinf (x) \
             - libm :: acosf (y) / libm :: atanf (x) + core :: f32 :: consts :: FRAC_PI_4]"
        );
    }

    #[test]
    fn a_constant_that_is_not_finite_is_computed_at_run_time() {
        let x = Expr::sym("x");
        let e = Expr::one() / Expr::zero() + x;
        let l = lower(&[e], &symbols(&[("x", "x")]), Target::default(), "t").unwrap();
        assert_eq!(code(&l), "[1.0 / 0.0 + x]");
    }

    #[test]
    fn an_unknown_symbol_is_an_error() {
        let e = Expr::sym("zeta") * Expr::sym("x");
        let err = lower(&[e], &symbols(&[("x", "x")]), Target::default(), "t").unwrap_err();
        assert_eq!(err, UnknownSymbol("zeta".into()));
    }
}
