//! Comparisons of a derivation with a hand-written reference, given as
//! plain functions of the configuration `q` (in the derivation's coordinate
//! order) so that any robot's reference can be checked, not only the ones
//! in [`crate::reference`].

use super::kinematics::{evaluate, show};
use super::{CheckResult, Worst, KINEMATIC_TOLERANCE};
use crate::points::{environment, Rng, Values};
use model_dsl::sim::EvaluatedPlant;
use model_dsl::Derivation;
use nalgebra::{DMatrix, DVector};

/// A reference matrix as a function of the configuration `q`.
pub type MatrixFn<'a> = &'a dyn Fn(&[f64]) -> DMatrix<f64>;
/// A reference map `(q, input) -> output`.
pub type MapFn<'a> = &'a dyn Fn(&[f64], &[f64]) -> Vec<f64>;

/// Derived `A(q)` equals `reference(q)` entry by entry at every point: the
/// same rows (each wheel's rolling row then its sliding row, declaration
/// order) and columns (the coordinates' rates). Relative to the reference's
/// largest entry.
pub fn matches_reference_constraints(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
    reference: MatrixFn,
) -> CheckResult {
    const CHECK: &str = "reference-constraints";
    let model = &derivation.robot;
    let labels = &derivation.constraint_matrix;
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    for q in points {
        let env = environment(derivation, values, q);
        let a = match evaluate("constraint matrix", labels, &env) {
            Ok(a) => a,
            Err(e) => return CheckResult::failed(CHECK, model, KINEMATIC_TOLERANCE, e),
        };
        let expected = reference(q);
        if a.shape() != expected.shape() {
            return shape_mismatch(CHECK, model, "A(q)", a.shape(), expected.shape());
        }
        worst.compare_matrices(&a, &expected, f64::MIN_POSITIVE, |i, j| {
            format!(
                "row `{}`, column `{}`, q = {}",
                labels.rows[i],
                labels.cols[j],
                show(q)
            )
        });
    }
    worst.result(
        CHECK,
        model,
        &format!(
            "A(q) equals the reference at {} configurations",
            points.len()
        ),
    )
}

/// Derived `S(q)` agrees with `reference(q)`, whose inputs are named
/// `reference_inputs`. With the same input names the matrices must be
/// equal entry by entry; otherwise the two input bases differ (a reference
/// in the front wheel's rim speed, a derivation in `eta_1`) and only the
/// column spaces must be equal: each column of either matrix lies in the
/// other's column space, measured as the relative residual of its
/// orthogonal projection.
pub fn kinematic_model_matches(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
    reference: MatrixFn,
    reference_inputs: &[String],
) -> CheckResult {
    const CHECK: &str = "reference-kinematic-model";
    let model = &derivation.robot;
    let labels = &derivation.kinematic_model;
    let same_basis = labels.cols == reference_inputs;
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    for q in points {
        let env = environment(derivation, values, q);
        let s = match evaluate("kinematic model", labels, &env) {
            Ok(s) => s,
            Err(e) => return CheckResult::failed(CHECK, model, KINEMATIC_TOLERANCE, e),
        };
        let expected = reference(q);
        if same_basis && s.shape() != expected.shape() || s.nrows() != expected.nrows() {
            return shape_mismatch(CHECK, model, "S(q)", s.shape(), expected.shape());
        }
        if same_basis {
            worst.compare_matrices(&s, &expected, f64::MIN_POSITIVE, |i, j| {
                format!(
                    "row `{}`, input `{}`, q = {}",
                    labels.rows[i],
                    labels.cols[j],
                    show(q)
                )
            });
        } else {
            for (ours, theirs, whose) in [(&s, &expected, "reference"), (&expected, &s, "derived")]
            {
                let residuals = projection_residuals(ours, theirs);
                for (j, r) in residuals.iter().enumerate() {
                    worst.compare(*r, 0.0, 1.0, || {
                        format!(
                            "{whose} input {} outside the other's span, q = {}",
                            j + 1,
                            show(q)
                        )
                    });
                }
            }
        }
    }
    let how = if same_basis {
        "entry by entry".to_string()
    } else {
        format!(
            "by column space (derived inputs {:?}, reference inputs {:?})",
            labels.cols, reference_inputs
        )
    };
    worst.result(
        CHECK,
        model,
        &format!(
            "S(q) equals the reference {how} at {} configurations",
            points.len()
        ),
    )
}

/// For each column `c` of `columns`, `|c - P c| / |c|` with `P` the
/// orthogonal projection on the column space of `basis` (rank from the
/// singular values, relative threshold `1e-10`).
fn projection_residuals(basis: &DMatrix<f64>, columns: &DMatrix<f64>) -> Vec<f64> {
    let svd = basis.clone().svd(true, false);
    let u = svd.u.expect("u was requested");
    let largest = svd.singular_values.max();
    let rank_cols: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > 1e-10 * largest)
        .collect();
    let q = u.select_columns(&rank_cols);
    (0..columns.ncols())
        .map(|j| {
            let c = columns.column(j);
            let norm = c.norm();
            if norm == 0.0 {
                return 0.0;
            }
            (c - &q * (q.transpose() * c)).norm() / norm
        })
        .collect()
}

/// Derived forward kinematics (the actuated wheels' rates to
/// `[x_dot, y_dot, phi_dot]`) equals `reference(q, wheel_speeds)` for
/// random wheel speeds in `[-1, 1)` rad/s; the reference takes the speeds
/// named `wheel_speeds`, which must be the derivation's inputs. Relative to
/// `max|reference|`. `None` when the derivation has no forward kinematics.
pub fn forward_kinematics_matches(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
    rng: &mut Rng,
    reference: MapFn,
    wheel_speeds: &[String],
) -> Option<CheckResult> {
    const CHECK: &str = "reference-forward-kinematics";
    let forward = derivation.forward_kinematics.as_ref()?;
    let model = &derivation.robot;
    if forward.cols != wheel_speeds {
        return Some(CheckResult::failed(
            CHECK,
            model,
            KINEMATIC_TOLERANCE,
            format!(
                "derived inputs {:?}, reference inputs {wheel_speeds:?}",
                forward.cols
            ),
        ));
    }
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    for q in points {
        let env = environment(derivation, values, q);
        let f = match evaluate("forward kinematics", forward, &env) {
            Ok(f) => f,
            Err(e) => return Some(CheckResult::failed(CHECK, model, KINEMATIC_TOLERANCE, e)),
        };
        let u = rng.vector(f.ncols());
        let derived = &f * DVector::from_column_slice(&u);
        let expected = DVector::from_vec(reference(q, &u));
        worst.compare_vectors(&derived, &expected, f64::MIN_POSITIVE, |i| {
            format!(
                "`{}`, q = {}, wheel speeds {}",
                forward.rows[i],
                show(q),
                show(&u)
            )
        });
    }
    Some(worst.result(
        CHECK,
        model,
        &format!(
            "forward kinematics equal the reference at {} configurations",
            points.len()
        ),
    ))
}

/// Derived inverse kinematics equals `reference(q, xi_dot)` for random
/// global velocities in `[-1, 1)^3`, on the rows named `outputs` (the
/// reference's outputs, which the derivation must have). Relative to
/// `max|reference|`.
pub fn inverse_kinematics_matches(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
    rng: &mut Rng,
    reference: MapFn,
    outputs: &[String],
) -> CheckResult {
    const CHECK: &str = "reference-inverse-kinematics";
    let model = &derivation.robot;
    let inverse = &derivation.inverse_kinematics;
    let mut rows = Vec::with_capacity(outputs.len());
    for name in outputs {
        match inverse.rows.iter().position(|r| r == name) {
            Some(i) => rows.push(i),
            None => {
                return CheckResult::failed(
                    CHECK,
                    model,
                    KINEMATIC_TOLERANCE,
                    format!("the derived inverse kinematics has no row `{name}`"),
                )
            }
        }
    }
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    for q in points {
        let env = environment(derivation, values, q);
        let ik = match evaluate("inverse kinematics", inverse, &env) {
            Ok(m) => m.select_rows(&rows),
            Err(e) => return CheckResult::failed(CHECK, model, KINEMATIC_TOLERANCE, e),
        };
        let xi = rng.vector(3);
        let derived = &ik * DVector::from_column_slice(&xi);
        let expected = DVector::from_vec(reference(q, &xi));
        if expected.len() != derived.len() {
            return shape_mismatch(
                CHECK,
                model,
                "the inverse kinematics",
                derived.shape(),
                expected.shape(),
            );
        }
        worst.compare_vectors(&derived, &expected, f64::MIN_POSITIVE, |i| {
            format!("`{}`, q = {}, xi_dot = {}", outputs[i], show(q), show(&xi))
        });
    }
    worst.result(
        CHECK,
        model,
        &format!(
            "inverse kinematics equal the reference at {} configurations",
            points.len()
        ),
    )
}

/// The plant's accelerations `eta_dot = M^-1 (B F - bias(eta))` (the
/// generalised eq. 21, 24) equal `reference(eta, F)` for `count` random
/// velocities in `[-1, 1)^k` and net wheel forces in `[-1, 1)` N. Relative
/// to `max|reference|`.
pub fn dynamics_matches(
    model: &str,
    plant: &EvaluatedPlant,
    reference: MapFn,
    count: usize,
    rng: &mut Rng,
) -> CheckResult {
    const CHECK: &str = "reference-dynamics";
    let Some(inverse_mass) = plant.mass_matrix().try_inverse() else {
        return CheckResult::failed(
            CHECK,
            model,
            KINEMATIC_TOLERANCE,
            "the mass matrix is singular",
        );
    };
    let force_map = plant.force_map();
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    let mut bias = vec![0.0; plant.mobility()];
    for _ in 0..count {
        let eta = rng.vector(plant.mobility());
        let forces = rng.vector(plant.wheels());
        plant.bias(&eta, &mut bias);
        let derived = &inverse_mass
            * (&force_map * DVector::from_column_slice(&forces)
                - DVector::from_column_slice(&bias));
        let expected = DVector::from_vec(reference(&eta, &forces));
        if expected.len() != derived.len() {
            return shape_mismatch(CHECK, model, "eta_dot", derived.shape(), expected.shape());
        }
        worst.compare_vectors(&derived, &expected, f64::MIN_POSITIVE, |i| {
            format!(
                "eta_dot[{i}], eta = {}, forces = {}",
                show(&eta),
                show(&forces)
            )
        });
    }
    worst.result(
        CHECK,
        model,
        &format!("eta_dot equals the reference at {count} random states and forces"),
    )
}

fn shape_mismatch(
    check: &str,
    model: &str,
    what: &str,
    derived: (usize, usize),
    expected: (usize, usize),
) -> CheckResult {
    CheckResult::failed(
        check,
        model,
        KINEMATIC_TOLERANCE,
        format!(
            "{what} is {}x{} derived but {}x{} in the reference",
            derived.0, derived.1, expected.0, expected.1
        ),
    )
}
