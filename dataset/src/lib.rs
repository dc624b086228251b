//! What `chassis simulate` and `chassis dataset` share: one simulation
//! described by names ([`run`]).

pub mod run;
