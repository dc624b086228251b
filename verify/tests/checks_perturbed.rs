//! The checks fail, and name themselves and the place, when a derived model
//! or a reference is wrong: a sign flipped in one wheel's rolling row, a
//! wrong half axle in a reference, a wheel mounted the wrong way round.

mod failing;

use failing::assert_fails;
use model_dsl::{derive, parse_str, Derivation, Expr};
use nalgebra::DMatrix;
use std::collections::BTreeMap;
use verify::catalogue::reference_for;
use verify::check_source;
use verify::checks::{
    constraint_consistency, deterministic_derivation, dynamics_matches, forward_kinematics_matches,
    kinematic_model_matches, matches_reference_constraints,
};
use verify::points::{configurations, Rng, Values};

const PAPER: &str = include_str!("../../models/paper_diff_drive.chassis");
const MECANUM: &str = include_str!("../../models/mecanum4.chassis");

fn paper() -> (Derivation, Values, Vec<Vec<f64>>) {
    let model = parse_str(PAPER).unwrap();
    let derivation = derive(&model).unwrap();
    let values = model.values(&BTreeMap::new()).unwrap();
    let points = configurations(&derivation, &values, 50, &mut Rng::new(7));
    assert_eq!(points.len(), 50);
    (derivation, values, points)
}

/// Flips the sign of the entry at the named row and column of `A(q)`.
fn flip(derivation: &mut Derivation, row: &str, col: &str) {
    let a = &mut derivation.constraint_matrix;
    let i = a.rows.iter().position(|r| r == row).unwrap();
    let j = a.cols.iter().position(|c| c == col).unwrap();
    let flipped: Expr = -a.matrix.get(i, j).clone();
    a.matrix.set(i, j, flipped);
}

#[test]
fn a_sign_flipped_in_a_rolling_row_fails_consistency_and_the_reference() {
    let (mut derivation, values, points) = paper();
    assert!(constraint_consistency(&derivation, &values, &points).passed);
    // The left wheel's `-b` turning term of eq. (12) becomes `+b`.
    flip(&mut derivation, "left.rolling", "phi");
    let consistency = constraint_consistency(&derivation, &values, &points);
    assert_fails(&consistency, "constraint-consistency", "row `left.rolling`");
    // A S = [0, 2 b r/(2 b)] = r in the left rolling row against
    // max|A| max|S| = 1 * 1: a deviation of order r = 0.02.
    assert!(consistency.max_deviation > 0.01, "{consistency:?}");

    let reference = reference_for("PaperDiffDrive", &values).unwrap().unwrap();
    let against =
        matches_reference_constraints(&derivation, &values, &points, &reference.constraint_matrix);
    assert_fails(
        &against,
        "reference-constraints",
        "row `left.rolling`, column `phi`",
    );
    // 2 b against the largest entry max(|cos phi|, |sin phi|) in [1/sqrt(2), 1].
    let d = against.max_deviation;
    assert!(
        (0.1..=0.1 * 2f64.sqrt() + 1e-12).contains(&d),
        "{against:?}"
    );
}

#[test]
fn a_reference_with_the_wrong_half_axle_fails_the_kinematic_model() {
    let (derivation, values, points) = paper();
    let mut wrong = values.clone();
    wrong.insert("b".to_string(), 0.1);
    let reference = reference_for("PaperDiffDrive", &wrong).unwrap().unwrap();
    let s = kinematic_model_matches(
        &derivation,
        &values,
        &points,
        &reference.kinematic_model,
        &reference.kinematic_inputs,
    );
    // phi_dot per wheel speed: r/(2b) = 0.2 derived against 0.1 reference.
    assert_fails(&s, "reference-kinematic-model", "row `phi_dot`");
    let f = forward_kinematics_matches(
        &derivation,
        &values,
        &points,
        &mut Rng::new(3),
        &reference.forward_kinematics,
        &reference.wheel_speeds,
    )
    .unwrap();
    assert_fails(&f, "reference-forward-kinematics", "`phi_dot`");
}

#[test]
fn a_reference_in_another_input_basis_is_compared_by_column_space() {
    let (derivation, values, points) = paper();
    let reference = reference_for("PaperDiffDrive", &values).unwrap().unwrap();
    // [omega_R + omega_L, omega_R - omega_L] spans the same motions.
    let mixed = |q: &[f64]| {
        (reference.kinematic_model)(q) * DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, -1.0])
    };
    let names = ["sum".to_string(), "difference".to_string()];
    let same = kinematic_model_matches(&derivation, &values, &points, &mixed, &names);
    assert!(same.passed, "{same:?}");
    assert!(same.detail.contains("by column space"));
    // Dropping the turning column leaves a different column space.
    let straight = |q: &[f64]| {
        (reference.kinematic_model)(q) * DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 1.0, 1.0])
    };
    let other = kinematic_model_matches(&derivation, &values, &points, &straight, &names);
    assert_fails(
        &other,
        "reference-kinematic-model",
        "outside the other's span",
    );
}

#[test]
fn a_reference_with_the_wrong_mass_fails_the_dynamics() {
    let model = parse_str(PAPER).unwrap();
    let runtime = model_dsl::runtime::Runtime::new(&model, &BTreeMap::new()).unwrap();
    let mut heavy = runtime.values.clone();
    heavy.insert("m".to_string(), 1.0);
    let reference = reference_for("PaperDiffDrive", &heavy).unwrap().unwrap();
    let (_, dynamics) = reference.dynamics.as_ref().unwrap();
    let result = dynamics_matches(
        "PaperDiffDrive",
        &runtime.plant,
        dynamics,
        20,
        &mut Rng::new(1),
    );
    // v_dot = (F_R + F_L)/m is twice the reference's; omega_dot agrees.
    assert_fails(&result, "reference-dynamics", "eta_dot[0]");
}

#[test]
fn a_wheel_mounted_the_wrong_way_round_fails_against_the_reference() {
    // The front left mecanum wheel's rollers at +pi/4 instead of -pi/4.
    let perturbed = MECANUM.replacen("gamma = -pi/4", "gamma = pi/4", 1);
    assert_ne!(perturbed, MECANUM);
    let results = check_source("mecanum4 (perturbed)", &perturbed);
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.check.as_str())
        .collect();
    for check in [
        "reference-constraints",
        "reference-kinematic-model",
        "reference-inverse-kinematics",
    ] {
        assert!(failed.contains(&check), "{check} passed: {failed:?}");
    }
    // The derivation is still self-consistent: only the references see it.
    let consistency = results
        .iter()
        .find(|r| r.check == "constraint-consistency")
        .unwrap();
    assert!(consistency.passed, "{consistency:?}");
    let rows = results
        .iter()
        .find(|r| r.check == "reference-constraints")
        .unwrap();
    assert!(rows.detail.contains("row `front_left.rolling`"), "{rows:?}");
}

#[test]
fn a_model_that_does_not_parse_is_one_failed_result_with_its_position() {
    let results = check_source(
        "broken.chassis",
        "robot Broken { wheels { w: fixed { alpha = } } }",
    );
    assert_eq!(results.len(), 1);
    assert_eq!(results[0].check, "parse");
    assert!(!results[0].passed);
    assert!(
        results[0].detail.starts_with("broken.chassis:1:"),
        "{:?}",
        results[0]
    );
    let determinism = deterministic_derivation("robot Broken {");
    assert!(!determinism.passed);
}
