//! # chassis-sim
//!
//! The hybrid stick/slip simulation of a wheeled robot, written once: the
//! friction law of the seed paper (Coulomb, viscous, stiction, Stribeck;
//! eq. 25-29, [`friction`]), the stuck and slipping modes of every wheel
//! solved jointly through the body's dynamics (Fig. 6, generalised;
//! `hybrid/`), the internal PI loop with force saturation, conditional
//! integration and the Filippov slide along the limit (Fig. 1, 4,
//! [`pi_loop`]), and the classical RK4 and Dormand-Prince integrators with
//! every mode switch located in time ([`Stepper`]). `chassis simulate` runs
//! it over the tape-evaluated dynamics of any model file, and every step
//! `chassis codegen` emits runs it over the model's straight-line
//! functions: one algorithm, two plants.
//!
//! It is `#![no_std]`, allocates nothing, dispatches nothing dynamically
//! and indexes nothing by data, and it is generic over the float type
//! ([`Real`]: `f64`, `f32`) and over the robot ([`Plant`]), whose sizes are
//! const generics: `K` mobility velocities, `NA` actuated wheels, `NC`
//! controller channels, `NB` angle states (steered wheels' prescribed or
//! coordinated angles, castors' passive ones). With the default `std` feature its float functions
//! are `std`'s; without it, `libm`'s.
//!
//! The paper's differential drive (eq. 21, 24: `m v_dot = F_R + F_L`,
//! `J omega_dot = b (F_R - F_L)`), written by hand, pushed by 0.3 N per
//! wheel: 0.245 N of Coulomb friction per wheel leaves it 0.11 N of net
//! force and `v_dot = 0.22 m/s^2` once it breaks away, and without the
//! push it sticks at once.
//!
//! ```
//! use chassis_sim::{AngleKind, Angles, Config, Control, Drive, FrictionLaw, Initial, Integrator,
//!                   Plant, Ramp, Robot, Stepper};
//!
//! struct DiffDrive { m: f64, j: f64, b: f64, r: f64 }
//!
//! // No steered wheel and no castor: no angle states (`NB = 0`).
//! impl Plant<f64, 2, 2, 0> for DiffDrive {
//!     fn angle_kinds(&self) -> [AngleKind; 0] { [] }
//!     fn mass_matrix(&self, _: &Angles<f64, 0>) -> [[f64; 2]; 2] { [[self.m, 0.0], [0.0, self.j]] }
//!     fn mass_matrix_inverse(&self, _: &Angles<f64, 0>) -> [[f64; 2]; 2] {
//!         [[1.0 / self.m, 0.0], [0.0, 1.0 / self.j]]
//!     }
//!     fn force_map(&self, _: &Angles<f64, 0>) -> [[f64; 2]; 2] { [[1.0, 1.0], [self.b, -self.b]] }
//!     fn wheel_radii(&self) -> [f64; 2] { [self.r; 2] }
//!     fn bias(&self, _: &[f64; 2], _: &Angles<f64, 0>, _: &[f64; 0]) -> [f64; 2] { [0.0; 2] }
//!     fn body_velocity(&self, eta: &[f64; 2], _: &Angles<f64, 0>) -> [f64; 3] { [eta[0], 0.0, eta[1]] }
//!     fn rim_speeds(&self, eta: &[f64; 2], _: &Angles<f64, 0>) -> [f64; 2] {
//!         [eta[0] + self.b * eta[1], eta[0] - self.b * eta[1]]
//!     }
//!     fn acceleration(&self, _: &[f64; 2], net: &[f64; 2], _: &Angles<f64, 0>, _: &[f64; 0]) -> [f64; 2] {
//!         [(net[0] + net[1]) / self.m, self.b * (net[0] - net[1]) / self.j]
//!     }
//! }
//!
//! let law = FrictionLaw { mu_k: 0.05, mu_s: 0.05, mu_v: 0.1, c_s: 20.0, normal: 0.5 * 9.81 };
//! let robot = |push: f64| {
//!     let plant = DiffDrive { m: 0.5, j: 5e-4, b: 0.05, r: 0.02 };
//!     let robot = Robot::<_, f64, 2, 0> { plant, friction: Some([law; 2]), controller: None };
//!     let forces = Ramp { start: [push; 2], end: [push; 2], duration: 1.0 };
//!     (robot, Drive { inputs: forces, control: Control::Open })
//! };
//! let config = Config { integrator: Integrator::Rk4 { step: 1e-3 }, first_step: 1e-3, locate_events: true };
//! let at_rest = Initial { pose: [0.0; 3], eta: [0.0; 2], angles: [] };
//!
//! let (pushed, drive) = robot(0.3);
//! let mut run = Stepper::new(pushed, drive, at_rest, config);
//! assert!(!run.observe().stuck[0], "0.3 N is more than F_s = 0.245 N: it breaks away at once");
//! let mut events = Vec::new();
//! run.advance_to(1.0, &mut |e| events.push(e))?;
//! // eq. (21) with eq. (28): m v_dot = 2 (0.3 - F_k - mu_v v), so
//! // v(t) = v_inf (1 - exp(-2 mu_v t / m)) with v_inf = (0.3 - F_k) / mu_v.
//! let v_inf = (0.3 - law.f_k()) / law.mu_v;
//! let v = run.observe().eta[0];
//! assert!((v - v_inf * (1.0 - (-2.0 * law.mu_v / 0.5_f64).exp())).abs() < 1e-9);
//! assert!(events.is_empty(), "it never stops");
//!
//! let (held, drive) = robot(0.0);
//! let stopped = Stepper::new(held, drive, at_rest, config);
//! assert!(stopped.observe().stuck.iter().all(|&s| s), "no force: static friction holds both wheels");
//! # Ok::<(), chassis_sim::Error>(())
//! ```

#![no_std]
// Small matrices over several arrays at once read best indexed.
#![allow(clippy::needless_range_loop)]

#[cfg(feature = "std")]
extern crate std;

mod dopri;
pub mod drive;
pub mod error;
pub mod event;
pub mod friction;
mod heading;
mod hybrid;
mod linalg;
pub mod pi_loop;
pub mod plant;
pub mod real;
mod rk4;
pub mod robot;
pub mod state;
pub mod stepper;

pub use drive::{Control, Drive, Inputs, Ramp, SteeredRamp, SteeredStepInput, Steering, StepInput};
pub use error::Error;
pub use event::{Event, EventKind};
pub use friction::{FrictionError, FrictionLaw};
pub use pi_loop::{Controller, Measured, PiMode};
pub use plant::{AngleKind, Angles, Plant};
pub use real::Real;
pub use robot::Robot;
pub use state::State;
pub use stepper::{
    initial_state, step, Config, Initial, Integrator, Observation, Stepper, MAX_SWITCHES,
    MAX_SWITCHES_AT_ONCE,
};
