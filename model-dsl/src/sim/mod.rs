//! Simulation of a robot's dynamics with friction and its internal loop.
//!
//! [`simulate`] steps an [`EvaluatedPlant`] (the numeric dynamics, paper eq. 21, 24
//! generalised) under a [`Drive`]: open-loop forces, the internal PI loop of
//! Fig. 1 and 4, or the ideal kinematic model. The stepping algorithm
//! itself, the hybrid stick/slip modes of the friction law (eq. 25-29), the
//! PI loop's saturation and anti-windup, RK4 and Dormand-Prince with every
//! mode switch located in time, is the `chassis_sim` crate, the one every
//! generated step runs too; this module gives it the tape-evaluated plant
//! of a model file ([`EvaluatedPlant`]) and the run around it: checked
//! inputs, the output schedule, samples and events. A [`Stepper`] is one
//! run held between steps, for callers that take the steps themselves
//! (`simulate` drives one).

pub mod error;
pub mod evaluated;
pub mod input;
pub mod pi_loop;
pub mod simulate;
mod stepping;

pub use chassis_sim::{AngleKind, Event, EventKind, Integrator};
pub use evaluated::MAX_WHEELS;

/// The friction law of one actuated wheel (paper eq. 25-29) in `f64`.
pub type FrictionLaw = chassis_sim::FrictionLaw<f64>;
pub use error::SimError;
pub use evaluated::EvaluatedPlant;
pub use input::PiecewiseLinear;
pub use pi_loop::PiConfig;
pub use simulate::{
    simulate, simulate_each, Angles, Drive, InitialState, InitialVelocity, Sample, Scenario,
    SimConfig, Trajectory,
};
pub use stepping::Stepper;
