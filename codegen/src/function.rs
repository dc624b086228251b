//! One emitted function: named array arguments, straight-line body, array
//! result, its operation counts.

use crate::emit::{lower, OpCounts};
use crate::target::Target;
use model_dsl::Expr;
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// An argument of an emitted function and the symbols it provides.
pub struct Arg {
    /// The argument's name as the API documents it (`q`, `xi_dot`, ...).
    pub name: &'static str,
    /// Its type, e.g. `&Params` or `&[f64; NQ]`.
    pub ty: TokenStream,
    /// `(symbol, code)`: how the body reads each symbol from it.
    pub symbols: Vec<(String, TokenStream)>,
}

impl Arg {
    /// An array argument `name: &[F; len]` whose entry `i` is the symbol `symbols[i]`.
    pub fn array(name: &'static str, len: TokenStream, symbols: &[String], target: Target) -> Arg {
        let ident = format_ident!("{name}");
        let float = target.float_type();
        Arg {
            name,
            ty: quote!(&[#float; #len]),
            symbols: symbols
                .iter()
                .enumerate()
                .map(|(i, s)| {
                    let i = proc_macro2::Literal::usize_unsuffixed(i);
                    (s.clone(), quote!(#ident[#i]))
                })
                .collect(),
        }
    }
}

/// A function computing `outputs` and returning them as `[F; len]`.
pub struct Function<'a> {
    pub name: &'static str,
    /// Doc comment lines.
    pub docs: Vec<String>,
    pub args: Vec<Arg>,
    pub outputs: &'a [Expr],
    /// The length of the returned array (a constant's name or a number).
    pub len: TokenStream,
}

impl Function<'_> {
    /// The function's tokens and what one call costs. An argument none of
    /// whose symbols the body reads is named with a leading underscore, so
    /// the file compiles under `-D warnings` for every robot.
    pub fn emit(&self, target: Target, span: Span) -> syn::Result<(TokenStream, OpCounts)> {
        let symbols: BTreeMap<String, TokenStream> = self
            .args
            .iter()
            .flat_map(|a| a.symbols.iter().cloned())
            .collect();
        let lowered = lower(self.outputs, &symbols, target, "t")
            .map_err(|e| syn::Error::new(span, e.to_string()))?;
        let params = self.args.iter().map(|a| {
            let read = a.symbols.iter().any(|(s, _)| lowered.used.contains(s));
            let name = if read {
                format_ident!("{}", a.name)
            } else {
                format_ident!("_{}", a.name)
            };
            let ty = &a.ty;
            quote!(#name: #ty)
        });
        let name = format_ident!("{}", self.name);
        let docs = &self.docs;
        let float = target.float_type();
        let len = &self.len;
        let body = lowered.array_body();
        let tokens = quote! {
            #(#[doc = #docs])*
            #[must_use]
            pub fn #name(#(#params),*) -> [#float; #len] {
                #body
            }
        };
        Ok((tokens, lowered.counts))
    }
}

/// `rows * vector`: each row of the matrix dotted with the symbols `vector`
/// (the symbolic form of a matrix-vector product the emitted code computes).
pub fn times_vector(matrix: &model_dsl::SymMatrix, vector: &[String]) -> Vec<Expr> {
    let column = model_dsl::SymMatrix::new(
        vector.len(),
        1,
        vector.iter().map(|s| Expr::sym(s.clone())).collect(),
    );
    matrix.mul(&column).entries().to_vec()
}
