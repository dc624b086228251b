//! Simulation of a robot's dynamics with friction and its internal loop.

pub mod plant;

pub use plant::Plant;
