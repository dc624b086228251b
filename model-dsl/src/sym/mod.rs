//! The symbolic core: an exact algebraic normal form for cancellation and
//! zero tests, an `egg` e-graph simplifier for compact forms, matrices on top,
//! and printers (plain text in the model language's syntax, and LaTeX).
//!
//! The pipeline for one expression is [`simplify`]: the normal form first
//! (exact: `sin(a)^2 + cos(a)^2` and `cos(pi/2)` vanish there), then the
//! e-graph, whose extraction picks the cheapest equivalent form.

pub mod egraph;
pub mod latex;
pub mod matrix;
pub mod normal;
pub mod poly;
pub mod rules;

pub use matrix::{NullSpace, SymMatrix};
