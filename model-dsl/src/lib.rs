//! # model-dsl
//!
//! The chassis model language and everything derived from it: a `syn`-based
//! parser for model files, a symbolic core simplified with `egg`, the wheel
//! catalogue of Campion et al., and the derivations of a robot's constraint
//! matrix, mobility class and kinematic model (paper eq. 5-19).

pub mod builder;
pub mod derive;
pub mod dynamics;
pub mod error;
pub mod eval;
pub mod expr;
pub mod model;
pub mod parse;
pub mod runtime;
pub mod sim;
pub mod sym;
pub mod wheel;

pub use derive::{derive, Derivation};
pub use error::{Diagnostic, Error};
pub use expr::{Expr, ExprKind, Func};
pub use model::Model;
pub use parse::{parse_expr, parse_str, parse_tokens};
pub use sym::SymMatrix;
