//! # chassis-tests
//!
//! Cross-crate integration tests live in `tests/tests/`: one file per
//! capability (derivation of the shipped models, simulation physics, ...).
