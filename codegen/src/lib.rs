//! # codegen
//!
//! Lowers a model derived by `model-dsl` to Rust source: straight-line
//! kinematics and step functions built with `quote` and formatted by
//! `prettyplease`. The `robot!` macro in `codegen/macros` is a thin wrapper
//! over this crate.

pub mod emit;
pub mod target;

pub use emit::{lower, Lowered, OpCounts};
pub use target::{Float, Math, Target};
