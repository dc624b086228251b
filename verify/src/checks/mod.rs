//! The checks: each compares one derived quantity with what it must equal
//! (an identity, a hand-written reference, or a second run) and returns a
//! [`CheckResult`] with the largest deviation it saw, so that other
//! projects' tests can call them on their own robots.
//!
//! Every deviation is normwise relative, `max |derived - expected| / scale`
//! with the scale stated by each check, and a check passes when every
//! compared entry is within `tolerance * scale` (`approx::abs_diff_eq`).

mod agreement;
mod car;
mod determinism;
mod generated_jacobians;
mod jacobians;
mod kinematics;
mod reference;
mod shipped;
mod simulation;

pub use agreement::{
    evaluator_trajectory, generated_agrees, paper_implementations_agree, paper_params,
    reference_agrees, PaperExperiment, CLOSED_LOOP_REFERENCE_TOLERANCE, DT, GENERATED_TOLERANCE,
    REFERENCE_TOLERANCE,
};
pub use car::{
    body_velocity_matches, car_params, car_reference_checks, evaluator_turn_agrees,
    evaluator_turn_agrees_at, generated_turn_agrees, generated_turn_agrees_with, rates_match,
    turn_angle, CAR_POINTS, CAR_ROBOT, CAR_TOLERANCE, MAX_DELTA, MIN_ROLLING_SPEED, TURN,
    TURN_DURATION, TURN_FORCES, TURN_TOLERANCE,
};
pub use determinism::{deterministic_codegen, deterministic_derivation};
pub use generated_jacobians::{generated_dynamics_jacobians, generated_kinematic_jacobians};
pub use jacobians::{
    angle_states, central_differences, closed_loop_rates, coordinated_rate_matches,
    discrete_matches, dynamics_match, linearisation_matches, rk4_step, slipping_rates,
    steering_count, velocity_motion_model_matches, DIFFERENCE_STEP, DIFFERENCE_TOLERANCE,
    JACOBIAN_POINTS, MOTION_MODEL_STEP, MOTION_MODEL_TOLERANCE, STEP,
};
pub use kinematics::{constraint_consistency, forward_inverse_roundtrip};
pub use reference::{
    dynamics_matches, forward_kinematics_matches, inverse_kinematics_matches,
    kinematic_model_matches, matches_reference_constraints,
};
pub use shipped::shipped_step_agreement;
pub use simulation::{friction_dissipates, kinetic_energy, residual_along_trajectory};

use nalgebra::{DMatrix, DVector};

/// Tolerance of identities that hold exactly and are evaluated in floating
/// point from symbolic entries: a few hundred roundings of entries of order
/// one, with a wide margin (a wrong sign or term deviates by order one).
pub const KINEMATIC_TOLERANCE: f64 = 1e-9;

/// The outcome of one check on one model.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckResult {
    /// The check's name, e.g. `constraint-consistency`.
    pub check: String,
    /// The robot's name (`robot X { .. }`).
    pub model: String,
    pub passed: bool,
    /// The largest relative deviation seen; infinite when the check could
    /// not compare at all (then `detail` says why).
    pub max_deviation: f64,
    pub tolerance: f64,
    /// What was compared, and where it failed.
    pub detail: String,
}

impl CheckResult {
    /// A comparison that measured `max_deviation`; it passes when the
    /// deviation is finite and within `tolerance`.
    pub fn measured(
        check: &str,
        model: &str,
        max_deviation: f64,
        tolerance: f64,
        detail: impl Into<String>,
    ) -> CheckResult {
        CheckResult {
            check: check.to_string(),
            model: model.to_string(),
            passed: max_deviation.is_finite() && max_deviation <= tolerance,
            max_deviation,
            tolerance,
            detail: detail.into(),
        }
    }

    /// A check that could not compare (a matrix did not evaluate, shapes or
    /// names differ): failed, with an infinite deviation.
    pub fn failed(
        check: &str,
        model: &str,
        tolerance: f64,
        detail: impl Into<String>,
    ) -> CheckResult {
        CheckResult {
            check: check.to_string(),
            model: model.to_string(),
            passed: false,
            max_deviation: f64::INFINITY,
            tolerance,
            detail: detail.into(),
        }
    }
}

/// The running maximum of relative deviations over many compared entries,
/// with the place of the worst one for the report.
#[derive(Clone, Debug)]
pub(crate) struct Worst {
    tolerance: f64,
    deviation: f64,
    within: bool,
    place: String,
}

impl Worst {
    pub(crate) fn new(tolerance: f64) -> Worst {
        Worst {
            tolerance,
            deviation: 0.0,
            within: true,
            place: String::new(),
        }
    }

    /// Records `|actual - expected| / scale`, `place` naming the entry.
    pub(crate) fn compare(
        &mut self,
        actual: f64,
        expected: f64,
        scale: f64,
        place: impl FnOnce() -> String,
    ) {
        let deviation = (actual - expected).abs() / scale;
        let within = approx::abs_diff_eq!(actual, expected, epsilon = self.tolerance * scale);
        self.within &= within;
        if deviation.is_nan() || deviation > self.deviation {
            self.deviation = deviation;
            self.place = place();
        }
    }

    /// Compares two matrices entry by entry, relative to the largest entry
    /// of `expected` (at least `floor`); `label` names the matrix and the
    /// point for the report.
    pub(crate) fn compare_matrices(
        &mut self,
        actual: &DMatrix<f64>,
        expected: &DMatrix<f64>,
        floor: f64,
        label: impl Fn(usize, usize) -> String,
    ) {
        let scale = expected.amax().max(floor);
        for i in 0..expected.nrows() {
            for j in 0..expected.ncols() {
                self.compare(actual[(i, j)], expected[(i, j)], scale, || label(i, j));
            }
        }
    }

    /// [`Worst::compare_matrices`] for vectors.
    pub(crate) fn compare_vectors(
        &mut self,
        actual: &DVector<f64>,
        expected: &DVector<f64>,
        floor: f64,
        label: impl Fn(usize) -> String,
    ) {
        let scale = expected.amax().max(floor);
        for i in 0..expected.len() {
            self.compare(actual[i], expected[i], scale, || label(i));
        }
    }

    /// The result: `detail` says what was compared, followed by the worst place.
    pub(crate) fn result(self, check: &str, model: &str, detail: &str) -> CheckResult {
        let deviation = if self.within || !self.deviation.is_finite() {
            self.deviation
        } else {
            self.deviation.max(self.tolerance * (1.0 + f64::EPSILON))
        };
        let detail = if self.place.is_empty() {
            detail.to_string()
        } else {
            format!("{detail}; largest at {}", self.place)
        };
        CheckResult::measured(check, model, deviation, self.tolerance, detail)
    }
}
