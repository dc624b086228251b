//! # generated
//!
//! The code `chassis codegen` emits for every model in `models/`, checked in
//! and kept fresh by a test that regenerates it.
