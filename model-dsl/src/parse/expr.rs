//! Expressions of the model language, by precedence climbing over `syn`
//! tokens.
//!
//! `syn::Expr` is not used because it gives `^` the precedence of XOR (below
//! `+`); here `+ -` < `* /` (left-associative) < unary minus < `^`
//! (right-associative, so `-x^2` is `-(x^2)`) < calls and atoms.

use super::suggest;
use crate::expr::{parse_decimal, Expr, Func, Func2};
use proc_macro2::Span;
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::{Ident, Lit, Token};

/// A parsed expression with the places it came from. (`pub` only so that
/// the builder's sealed conversion trait may name it; the module is private.)
#[derive(Clone, Debug)]
pub struct ExprAst {
    pub expr: Expr,
    /// The first token, where messages about the whole value point.
    pub span: Span,
    /// Every symbol the expression names, at its token, in source order.
    pub refs: Vec<(String, Span)>,
    /// The depth of the tree, kept bounded (see [`MAX_HEIGHT`]).
    height: usize,
}

/// How deep an expression tree may grow. `Expr` is evaluated, printed and
/// dropped recursively, so a hostile `x + x + ...` of a million terms would
/// overflow the stack later; it is an error here instead.
const MAX_HEIGHT: usize = 1000;

impl ExprAst {
    /// An expression made in Rust (by the builder), whose symbols have no
    /// place in any source.
    pub(crate) fn unspanned(expr: Expr, span: Span) -> ExprAst {
        let refs = expr.symbols().into_iter().map(|s| (s, span)).collect();
        ExprAst {
            expr,
            span,
            refs,
            height: 1,
        }
    }

    fn leaf(expr: Expr, span: Span, refs: Vec<(String, Span)>) -> ExprAst {
        ExprAst {
            expr,
            span,
            refs,
            height: 1,
        }
    }

    fn unary(self, f: impl FnOnce(Expr) -> Expr, span: Span) -> ExprAst {
        ExprAst {
            expr: f(self.expr),
            span,
            refs: self.refs,
            height: self.height + 1,
        }
    }

    /// `f(self, rhs)`, or an error at `op` if the tree grows too deep.
    fn binary(
        self,
        rhs: ExprAst,
        op: Span,
        f: impl FnOnce(Expr, Expr) -> Expr,
    ) -> syn::Result<ExprAst> {
        let height = self.height.max(rhs.height) + 1;
        if height > MAX_HEIGHT {
            return Err(syn::Error::new(
                op,
                format!(
                    "expression more than {MAX_HEIGHT} operations deep; split it into parameters"
                ),
            ));
        }
        let mut refs = self.refs;
        refs.extend(rhs.refs);
        Ok(ExprAst {
            expr: f(self.expr, rhs.expr),
            span: self.span,
            refs,
            height,
        })
    }
}

/// What may start an expression, for "expected ..." messages.
const EXPECTED: &str =
    "expected an expression: a number, a parameter, `pi`, `(` or a function call";

/// How deeply expressions may nest (parentheses, calls, unary minus), so
/// that hostile input gets an error instead of overflowing the stack.
const MAX_DEPTH: usize = 128;

/// `sum := term (('+' | '-') term)*`
pub(crate) fn parse_expr(input: ParseStream) -> syn::Result<ExprAst> {
    parse_sum(input, 0)
}

/// `depth + 1`, or an error past [`MAX_DEPTH`].
fn deeper(input: ParseStream, depth: usize) -> syn::Result<usize> {
    if depth >= MAX_DEPTH {
        return Err(input.error(format!(
            "expression nested more than {MAX_DEPTH} levels deep; simplify it"
        )));
    }
    Ok(depth + 1)
}

fn parse_sum(input: ParseStream, depth: usize) -> syn::Result<ExprAst> {
    let mut lhs = parse_term(input, depth)?;
    loop {
        if input.peek(Token![+]) {
            let op = input.span();
            input.parse::<Token![+]>()?;
            let rhs = parse_term(input, depth)?;
            lhs = lhs.binary(rhs, op, |a, b| a + b)?;
        } else if input.peek(Token![-]) {
            let op = input.span();
            input.parse::<Token![-]>()?;
            let rhs = parse_term(input, depth)?;
            lhs = lhs.binary(rhs, op, |a, b| a - b)?;
        } else {
            return Ok(lhs);
        }
    }
}

/// `term := unary (('*' | '/') unary)*`
fn parse_term(input: ParseStream, depth: usize) -> syn::Result<ExprAst> {
    let mut lhs = parse_unary(input, depth)?;
    loop {
        if input.peek(Token![*]) {
            let op = input.span();
            input.parse::<Token![*]>()?;
            let rhs = parse_unary(input, depth)?;
            lhs = lhs.binary(rhs, op, |a, b| a * b)?;
        } else if input.peek(Token![/]) {
            let op = input.span();
            input.parse::<Token![/]>()?;
            let rhs = parse_unary(input, depth)?;
            lhs = lhs.binary(rhs, op, |a, b| a / b)?;
        } else {
            return Ok(lhs);
        }
    }
}

/// `unary := '-' unary | power`
fn parse_unary(input: ParseStream, depth: usize) -> syn::Result<ExprAst> {
    if input.peek(Token![-]) {
        let minus: Token![-] = input.parse()?;
        let operand = parse_unary(input, deeper(input, depth)?)?;
        Ok(operand.unary(|e| -e, minus.span))
    } else {
        parse_power(input, depth)
    }
}

/// `power := atom ('^' exponent)?`; the exponent is an integer, so chaining
/// (`x^2^3 = x^(2^3)`) is folded into one exact integer exponent.
fn parse_power(input: ParseStream, depth: usize) -> syn::Result<ExprAst> {
    let base = parse_atom(input, depth)?;
    if input.peek(Token![^]) {
        input.parse::<Token![^]>()?;
        let exponent_span = input.span();
        let n = parse_exponent(input, depth)?;
        let n = i32::try_from(n)
            .map_err(|_| syn::Error::new(exponent_span, "exponent of `^` is too large"))?;
        let span = base.span;
        Ok(base.unary(|e| e.pow(n), span))
    } else {
        Ok(base)
    }
}

/// `exponent := signed ('^' exponent)?`, evaluated exactly.
fn parse_exponent(input: ParseStream, depth: usize) -> syn::Result<i64> {
    let depth = deeper(input, depth)?;
    let span = input.span();
    let base = parse_signed_integer(input, depth)?;
    if !input.peek(Token![^]) {
        return Ok(base);
    }
    input.parse::<Token![^]>()?;
    let power = parse_exponent(input, depth)?;
    let power = u32::try_from(power)
        .map_err(|_| syn::Error::new(span, "exponent of `^` must be an integer"))?;
    base.checked_pow(power)
        .ok_or_else(|| syn::Error::new(span, "exponent of `^` is too large"))
}

/// `signed := '-' signed | '(' exponent ')' | INTEGER`
fn parse_signed_integer(input: ParseStream, depth: usize) -> syn::Result<i64> {
    let span = input.span();
    if input.peek(Token![-]) {
        input.parse::<Token![-]>()?;
        return Ok(-parse_signed_integer(input, deeper(input, depth)?)?);
    }
    if input.peek(syn::token::Paren) {
        let content;
        syn::parenthesized!(content in input);
        return within(&content, |content| {
            let n = parse_exponent(content, depth)?;
            if !content.is_empty() {
                return Err(content.error("exponent of `^` must be an integer"));
            }
            Ok(n)
        });
    }
    if input.peek(Lit) {
        if let Lit::Int(lit) = input.parse::<Lit>()? {
            if !lit.suffix().is_empty() {
                return Err(syn::Error::new(lit.span(), suffix_message(lit.suffix())));
            }
            return lit
                .base10_parse::<i64>()
                .map_err(|_| syn::Error::new(lit.span(), "exponent of `^` is too large"));
        }
        return Err(syn::Error::new(span, "exponent of `^` must be an integer"));
    }
    Err(input.error("exponent of `^` must be an integer"))
}

/// `atom := NUMBER | 'pi' | NAME | FUNC '(' sum ')' | '(' sum ')'`
fn parse_atom(input: ParseStream, depth: usize) -> syn::Result<ExprAst> {
    let span = input.span();
    if input.peek(syn::token::Paren) {
        let depth = deeper(input, depth)?;
        let content;
        syn::parenthesized!(content in input);
        let inner = within(&content, |content| parse_whole(content, depth))?;
        return Ok(ExprAst { span, ..inner });
    }
    if input.peek(Ident::peek_any) {
        let ident = Ident::parse_any(input)?;
        let name = ident.to_string();
        if input.peek(syn::token::Paren) {
            return parse_call(input, depth, &name, span);
        }
        if name == "pi" {
            return Ok(ExprAst::leaf(Expr::pi(), span, Vec::new()));
        }
        return Ok(ExprAst::leaf(Expr::sym(&name), span, vec![(name, span)]));
    }
    if input.peek(Lit) {
        return match input.parse::<Lit>()? {
            Lit::Int(lit) => number(lit.base10_digits(), lit.suffix(), span),
            Lit::Float(lit) => number(lit.base10_digits(), lit.suffix(), span),
            _ => Err(syn::Error::new(span, EXPECTED)),
        };
    }
    Err(input.error(EXPECTED))
}

/// `FUNC '(' sum ')' | FUNC2 '(' sum ',' sum ')'`, the name already read.
fn parse_call(input: ParseStream, depth: usize, name: &str, span: Span) -> syn::Result<ExprAst> {
    let func = match (Func::from_name(name), Func2::from_name(name)) {
        (Some(f), _) => Ok(f),
        (None, Some(f)) => Err(f),
        (None, None) => {
            let names = Func::ALL
                .map(Func::name)
                .into_iter()
                .chain(Func2::ALL.map(Func2::name));
            return Err(syn::Error::new(
                span,
                format!(
                    "unknown function `{name}`; expected one of {}{}",
                    suggest::quoted_list(names.clone()),
                    suggest::hint(name, names),
                ),
            ));
        }
    };
    let depth = deeper(input, depth)?;
    let content;
    let parens = syn::parenthesized!(content in input);
    let close = parens.span.close();
    within(&content, |content| {
        let first = parse_sum(content, depth)?;
        let f = match func {
            Ok(f) if content.is_empty() => return Ok(first.unary(|e| Expr::func(f, e), span)),
            Ok(_) => {
                return Err(content.error(format!("`{name}` takes one argument; expected `)`")))
            }
            Err(f) => f,
        };
        if !content.peek(Token![,]) {
            let at = if content.is_empty() {
                close
            } else {
                content.span()
            };
            return Err(syn::Error::new(
                at,
                format!("`{name}` takes two arguments; expected `,` and a second argument"),
            ));
        }
        content.parse::<Token![,]>()?;
        let second = parse_sum(content, depth)?;
        if !content.is_empty() {
            return Err(content.error(format!("`{name}` takes two arguments; expected `)`")));
        }
        let call = first.binary(second, span, |a, b| Expr::func2(f, a, b))?;
        Ok(ExprAst { span, ..call })
    })
}

/// A whole token stream (a group's content) as one expression.
fn parse_whole(input: ParseStream, depth: usize) -> syn::Result<ExprAst> {
    let e = parse_sum(input, depth)?;
    if !input.is_empty() {
        return Err(input.error("expected an operator or `)`"));
    }
    Ok(e)
}

/// Runs `f` on a group's content; on failure, consumes the rest of the
/// content first, because `syn` turns a group dropped with unread tokens into
/// a spurious "unexpected token" error for the whole input, which would undo
/// the recovery that lets one parse report several mistakes.
pub(crate) fn within<T>(
    content: ParseStream,
    f: impl FnOnce(ParseStream) -> syn::Result<T>,
) -> syn::Result<T> {
    let result = f(content);
    if result.is_err() {
        skip_rest(content);
    }
    result
}

/// Consumes every remaining token of `input` (whole groups at a time).
pub(crate) fn skip_rest(input: ParseStream) {
    while input.parse::<proc_macro2::TokenTree>().is_ok() {}
}

/// An exact rational from a literal's decimal digits (`0.05` is `1/20`).
fn number(digits: &str, suffix: &str, span: Span) -> syn::Result<ExprAst> {
    if !suffix.is_empty() {
        return Err(syn::Error::new(span, suffix_message(suffix)));
    }
    let (negative, digits) = match digits.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, digits),
    };
    let value = parse_decimal(digits)
        .ok_or_else(|| syn::Error::new(span, format!("cannot read the number `{digits}`")))?;
    let e = Expr::rational(value);
    Ok(ExprAst::leaf(
        if negative { -e } else { e },
        span,
        Vec::new(),
    ))
}

fn suffix_message(suffix: &str) -> String {
    format!("unexpected suffix `{suffix}` on a number; write the plain number")
}
