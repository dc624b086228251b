//! The runtime evaluator: a model file's derived equations run without
//! compiling Rust, lowered to a flat instruction tape with shared
//! subexpressions evaluated once.

mod tape;

pub use crate::expr::EvalError;
pub use tape::{OpCounts, Tape};
