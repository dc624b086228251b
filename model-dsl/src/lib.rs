//! # model-dsl
//!
//! The chassis model language and everything derived from it: a `syn`-based
//! parser for model files ([`parse_str`]), a symbolic core simplified with
//! `egg` ([`sym`]), the wheel catalogue of Campion et al. ([`wheel`]), the
//! derivations of a robot's constraint matrix, mobility class and kinematic
//! model ([`derive()`], paper eq. 5-19), its dynamics ([`dynamics`], eq.
//! 20-24), and a simulator with the paper's friction and internal loop
//! ([`sim`], eq. 25-29, Fig. 1, 4, 6) running the derived equations on a
//! flat instruction tape ([`eval`], [`runtime`]), and the Jacobians of the
//! kinematic model, its RK4 step and the dynamics for estimation and control
//! ([`jacobians`]).
//!
//! Derive the paper's kinematic model, eq. (19), from its two wheels:
//!
//! ```
//! let model = model_dsl::parse_str(
//!     "robot PaperDiffDrive {
//!         params { r = 0.02, b = 0.05 }
//!         wheels {
//!             right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
//!             left:  fixed { alpha = pi/2,  beta = 0,  l = b, radius = r },
//!         }
//!     }",
//! )?;
//! let d = model_dsl::derive(&model)?;
//! assert_eq!(d.mobility.class, (2, 0));
//! let s = &d.kinematic_model;
//! assert_eq!(s.cols, ["theta_right_dot", "theta_left_dot"]);
//! assert_eq!(s.entry("x_dot", "theta_right_dot").unwrap().to_string(), "r*cos(phi)/2");
//! assert_eq!(s.entry("phi_dot", "theta_left_dot").unwrap().to_string(), "-r/(2*b)");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod builder;
pub mod controller;
pub mod derive;
pub mod dynamics;
pub mod error;
pub mod eval;
pub mod expr;
mod files;
pub mod jacobians;
pub mod model;
pub mod parse;
pub mod runtime;
pub mod sim;
pub mod sym;
pub mod wheel;

pub use derive::{derive, Derivation};
pub use error::{Diagnostic, Error};
pub use expr::{Expr, ExprKind, Func, Func2};
pub use files::model_files;
pub use model::Model;
pub use parse::{parse_expr, parse_str, parse_tokens};
pub use sym::SymMatrix;
