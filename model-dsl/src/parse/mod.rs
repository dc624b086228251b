//! The model-language parser: `syn` over Rust tokens, one grammar for model
//! files and the `robot!` macro (`model-language.md`).
//!
//! The pipeline is `ast` (syntax, with a span on every node) then `valid`
//! (meaning), sharing one error context so that every mistake in a model is
//! reported in one go, each at its line and column.

mod ast;
mod ctxt;
mod expr;
mod suggest;
mod valid;

pub(crate) use ast::{
    BlockAst, Entries, KeySpec, Kind, OverrideAst, Owner, ParamAst, RobotAst, Value, WheelAst,
    WheelsAst, BODY_KEYS, CONTROLLER_KEYS, FRICTION_KEYS, WHEEL_FRICTION_KEYS,
};
pub(crate) use ctxt::Ctxt;
pub(crate) use expr::ExprAst;
pub(crate) use valid::validate;

use crate::error::Error;
use crate::expr::Expr;
use crate::model::Model;
use proc_macro2::{LineColumn, Span, TokenStream};
use syn::parse::{ParseStream, Parser};

/// Reads a model file.
///
/// Every mistake is reported, in source order, with the 1-based line and
/// column of the offending token; lexing mistakes (an unclosed `{`, a stray
/// character) too.
///
/// ```
/// let model = model_dsl::parse_str(
///     "robot Cart { wheels { left: fixed { alpha = pi/2, beta = 0, l = 0.05, radius = 0.02 } } }",
/// )?;
/// assert_eq!(model.wheels[0].name, "left");
/// # Ok::<(), model_dsl::Error>(())
/// ```
pub fn parse_str(src: &str) -> Result<Model, Error> {
    let tokens = lex(src)?;
    Ok(parse_tokens(tokens)?)
}

/// Reads a model from tokens: what the `robot!` macro calls, reporting the
/// error as a compile error on the offending token.
pub fn parse_tokens(tokens: TokenStream) -> syn::Result<Model> {
    check_nesting(&tokens)?;
    let cx = Ctxt::new();
    let parsed = (|input: ParseStream| ast::parse_robot(input, &cx)).parse2(tokens);
    match parsed {
        Ok(robot) => {
            let model = validate(&robot, &cx);
            cx.finish()?;
            model.ok_or_else(|| syn::Error::new(robot.name_span, "the model is incomplete"))
        }
        Err(err) => Err(cx.fail(err)),
    }
}

/// Reads one expression of the model language, with free symbols allowed;
/// it reads back what [`Expr`]'s `Display` prints (`"r*cos(phi)/2"`).
pub fn parse_expr(src: &str) -> Result<Expr, Error> {
    parse_expr_ast(src).map(|e| e.expr)
}

/// [`parse_expr`], keeping the spans (for the builder's validation).
pub(crate) fn parse_expr_ast(src: &str) -> Result<ExprAst, Error> {
    let tokens = lex(src)?;
    check_nesting(&tokens)?;
    let parser = |input: ParseStream| {
        if input.is_empty() {
            return Err(input.error("expected an expression"));
        }
        let e = expr::parse_expr(input)?;
        if !input.is_empty() {
            return Err(input.error("expected an operator or the end of the expression"));
        }
        Ok(e)
    };
    Ok(parser.parse2(tokens)?)
}

/// How deeply brackets may nest in a model; far beyond any real model.
const MAX_NESTING: usize = 256;

/// Rejects brackets nested deeper than [`MAX_NESTING`], before `syn` sees
/// them: its token buffer is built recursively and would overflow the stack
/// on hostile input. The walk itself keeps its stack on the heap.
fn check_nesting(tokens: &TokenStream) -> syn::Result<()> {
    let mut stack = vec![tokens.clone().into_iter()];
    while let Some(level) = stack.last_mut() {
        match level.next() {
            Some(proc_macro2::TokenTree::Group(group)) => {
                if stack.len() > MAX_NESTING {
                    return Err(syn::Error::new(
                        group.span_open(),
                        format!("brackets nested more than {MAX_NESTING} levels deep; simplify the model"),
                    ));
                }
                stack.push(group.stream().into_iter());
            }
            Some(_) => {}
            None => {
                stack.pop();
            }
        }
    }
    Ok(())
}

/// Tokenizes `src`, turning a lexing failure into a positioned error that
/// says what is wrong at the place `proc_macro2` stopped.
fn lex(src: &str) -> Result<TokenStream, Error> {
    src.parse::<TokenStream>().map_err(|err| {
        let span = err.span();
        let message = lex_message(src, span.start());
        Error::from(syn::Error::new(span, message))
    })
}

/// Why lexing stopped at `at`: `proc_macro2` reports an unclosed delimiter
/// at its opening, an unmatched closing delimiter at itself, and any other
/// failure at the start of the token it could not read.
fn lex_message(src: &str, at: LineColumn) -> String {
    let rest = src
        .lines()
        .nth(at.line.saturating_sub(1))
        .map(|line| line.chars().skip(at.column).collect::<String>())
        .unwrap_or_default();
    let mut chars = rest.chars();
    match (chars.next(), chars.next()) {
        (Some(open @ ('{' | '(' | '[')), _) => {
            let close = match open {
                '{' => '}',
                '(' => ')',
                _ => ']',
            };
            format!("unclosed `{open}`; add a matching `{close}`")
        }
        (Some(close @ ('}' | ')' | ']')), _) => {
            format!("unexpected `{close}`: it closes nothing, or does not match the open delimiter")
        }
        (Some('/'), Some('*')) => "unterminated block comment; close it with `*/`".to_string(),
        (Some('"'), _) => {
            "unterminated string; strings are not part of the model language".to_string()
        }
        (Some(c), _) => format!("unexpected character `{c}`"),
        (None, _) => "unexpected end of input".to_string(),
    }
}

/// The span of a value that has no place in any source (builder input).
pub(crate) fn no_span() -> Span {
    Span::call_site()
}
