//! Simulation of a robot's dynamics with friction and its internal loop.

pub mod evaluated;
pub mod plant;

pub use evaluated::EvaluatedPlant;
pub use plant::Plant;
