//! The stepping algorithm tested directly, through `chassis_sim`'s public
//! API, over a robot written by hand: one wheel carrying a body along a
//! line ([`plant::Cart`]). Every expected value is a closed form worked out
//! in the test's comments from `m v_dot = F - F_fr` (eq. 21 with one
//! mobility velocity) and the friction law of eq. (25)-(29).
//!
//! - `friction`: coast-down, the stiction hold, breakaway at `mu_s N`;
//! - `pi_loop`: the PI loop's saturation, conditional integration and its
//!   slide along the force limit;
//! - `integrators`: RK4's fourth order across a located event, and
//!   Dormand-Prince's step-size control.

mod friction;
mod integrators;
mod pi_loop;
mod plant;
