//! Simulation of a robot's dynamics with friction and its internal loop.
//!
//! [`simulate`] steps a [`Plant`] (the numeric dynamics, paper eq. 21, 24
//! generalised) under a [`Drive`]: open-loop forces, the internal PI loop of
//! Fig. 1 and 4 ([`pi_loop`]), or the ideal kinematic model. Friction
//! ([`friction`], eq. 25-29) makes the model hybrid: [`hybrid`] explains
//! the stick/slip modes, and the RK4 ([`rk4`]) and Dormand-Prince
//! ([`dopri`]) steps locate the switches between them in time. A
//! [`Stepper`] is one run held between steps, for callers that take the
//! steps themselves (`simulate` drives one).

pub mod dopri;
pub mod error;
pub mod evaluated;
pub mod friction;
pub mod hybrid;
pub mod input;
pub mod pi_loop;
pub mod plant;
pub mod rk4;
pub mod simulate;
mod stepping;

pub use error::SimError;
pub use evaluated::EvaluatedPlant;
pub use friction::FrictionLaw;
pub use input::PiecewiseLinear;
pub use pi_loop::PiConfig;
pub use plant::Plant;
pub use simulate::{
    simulate, simulate_each, Drive, Event, EventKind, InitialState, InitialVelocity, Integrator,
    Sample, Scenario, SimConfig, Trajectory,
};
pub use stepping::Stepper;
