//! # verify
//!
//! Hand-written reference models, written from the literature and never from
//! the derivation code, and numeric checks that derived models agree with
//! them. Usable from other projects' tests.
