//! Simulation of a robot's dynamics with friction and its internal loop.

pub mod dopri;
pub mod error;
pub mod friction;
pub mod hybrid;
pub mod input;
pub mod pi_loop;
pub mod plant;
pub mod rk4;
pub mod simulate;
mod stepping;

pub use error::SimError;
pub use friction::FrictionLaw;
pub use input::PiecewiseLinear;
pub use pi_loop::PiConfig;
pub use plant::Plant;
pub use simulate::{
    simulate, Drive, Event, EventKind, InitialState, InitialVelocity, Integrator, Sample, Scenario,
    SimConfig, Trajectory,
};
