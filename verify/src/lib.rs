//! # verify
//!
//! Hand-written reference models, written from the literature and never from
//! the derivation code, and numeric checks that derived models agree with
//! them. Usable from other projects' tests.
//!
//! [`reference`] holds one module per shipped model file (`paper_diff_drive`,
//! `unicycle`, `tricycle`, `omni3`, `mecanum4`), each with a `Params` struct
//! whose `Default` is the model file's values and the functions
//! `constraint_matrix`, `kinematic_model`, `forward_kinematics` and
//! `inverse_kinematics`, named like the derived ones so that each comparison
//! reads one to one. [`reference::paper_step`] is the hand-written hybrid
//! step of the paper's robot with friction and its PI loop;
//! [`reference::car`] is the bicycle-type model of a rear-wheel-drive car
//! with its longitudinal dynamics, friction and stiction, in plain `f64`
//! arguments, for the checks of the derived steered dynamics
//! ([`checks::car_reference_checks`], [`checks::generated_turn_agrees`]:
//! `reference-body-velocity`, `reference-dynamics[/friction]`,
//! `agreement/turn/{evaluator,generated}-vs-reference` in `chassis verify`).
//!
//! ```
//! use nalgebra::{Vector2, Vector5};
//! use verify::reference::{paper_diff_drive as paper, paper_step};
//!
//! // Paper eq. (19): both wheels at 10 rad/s drive straight ahead at r * 10.
//! let p = paper::Params::default();
//! let q = Vector5::zeros();
//! let xi = paper::forward_kinematics(&p, &q, &Vector2::new(10.0, 10.0));
//! assert!((xi[0] - 0.2).abs() < 1e-12 && xi[2].abs() < 1e-12);
//! assert!((paper::constraint_matrix(&p, &q) * paper::kinematic_model(&p, &q)).norm() < 1e-12);
//!
//! // A force below breakaway (F_s = mu_s m g = 0.245 N) moves nothing.
//! let params = paper_step::Params::default();
//! let mut state = paper_step::State::default();
//! let push = paper_step::Input::Forces { right: 0.2, left: 0.1 };
//! for _ in 0..100 {
//!     paper_step::step(&params, &mut state, &push, 1e-2);
//! }
//! assert_eq!((state.x, state.y, state.phi), (0.0, 0.0, 0.0));
//! ```

pub mod catalogue;
pub mod checks;
pub mod paper;
pub mod points;
pub mod reference;
pub mod run;

pub use checks::CheckResult;
pub use run::{check_source, run_all};
