//! # codegen-macros
//!
//! The `robot!` proc macro: the model language inline in Rust, parsed by the
//! same parser as model files and expanded by `codegen`.
