//! # codegen
//!
//! Lowers a model derived by `model-dsl` to Rust source: straight-line
//! kinematics and dynamics built with `quote` and formatted by
//! `prettyplease`, one file per model whose only dependencies are the ones
//! its header names: `chassis-sim` (the stepping algorithm) for a robot
//! with dynamics, and `libm` for `#![no_std]`.
//!
//! The pipeline: [`emit::lower`] turns a function's output expressions into
//! `let` bindings (shared subexpressions once, constants folded, powers as
//! products); [`generate::generate`] assembles a model's constants, `Params`
//! and functions; [`render::render`] formats them under an `@generated`
//! header with each function's operation counts; [`golden`] keeps the
//! checked-in copies in `generated/` fresh. [`jacobians`] adds the
//! kinematic and dynamic Jacobians and the RK4 step with its exact
//! derivatives, for estimation and control. For robots with dynamics,
//! [`step`] adds the dynamics as straight-line functions, their
//! implementation of `chassis_sim::Plant`, and a `step` that calls the
//! `chassis_sim` crate's hybrid stick/slip RK4: the model is emitted, the
//! algorithm is not. The `robot!` macro in `codegen/macros` is [`expand`]
//! and nothing more.

pub mod emit;
pub mod function;
pub mod generate;
pub mod golden;
pub mod jacobians;
pub mod render;
pub mod step;
pub mod target;

pub use emit::{lower, Lowered, OpCounts};
pub use generate::{generate, module_name, Generated, Options};
pub use render::{dependencies, render, write_if_changed, REGENERATE, SIM_PATH};
pub use target::{Float, Math, Target};

use proc_macro2::TokenStream;
use quote::format_ident;

/// The whole emitted file for a model file's text: parse, derive, render.
/// Errors carry the model file's line and column.
pub fn generate_source(src: &str, options: &Options) -> Result<String, model_dsl::Error> {
    let model = model_dsl::parse_str(src)?;
    let derivation = model_dsl::derive(&model)?;
    Ok(render(&model, &derivation, options)?)
}

/// The expansion of `robot! { robot Name { ... } }`: `pub mod name { ... }`
/// (the robot's name in snake case) holding what `chassis codegen` emits for
/// the same model, with `std` floats of type `f64`. Errors point at the
/// offending token of the invocation.
pub fn expand(input: TokenStream) -> syn::Result<TokenStream> {
    let model = model_dsl::parse_tokens(input)?;
    let derivation = model_dsl::derive(&model)?;
    let generated = generate(&model, &derivation, &Options::default())?;
    let name = format_ident!("{}", module_name(&model.name), span = model.name_span);
    let items = generated.items;
    // Every emitted token carries the invocation's span, which misleads
    // clippy's layout-based `possible_missing_comma` (it reads the array
    // `[a - b, -c]` as written on one line with a comma missing).
    Ok(quote::quote! {
        #[allow(clippy::possible_missing_comma)]
        pub mod #name {
            #items
        }
    })
}
