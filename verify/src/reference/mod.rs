//! Hand-written reference models, one module per shipped model file, written
//! from the paper and textbooks and never from the derivation code.

pub mod car;
pub mod frame;
pub mod mecanum4;
pub mod omni3;
pub mod paper_diff_drive;
pub mod paper_step;
pub mod tricycle;
pub mod unicycle;
pub mod velocity_motion_model;
