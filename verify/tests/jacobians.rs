//! The Jacobian checks: every shipped model gets the ones that apply to it,
//! they fail on a wrong Jacobian, and the paper robot's generated step
//! matches Thrun et al.'s velocity motion model.

use model_dsl::jacobians::kinematic;
use model_dsl::model_files;
use nalgebra::{Matrix5, Vector2, Vector5};
use std::path::Path;
use verify::checks::{linearisation_matches, DIFFERENCE_TOLERANCE, MOTION_MODEL_TOLERANCE};
use verify::reference::{paper_diff_drive, velocity_motion_model as thrun};
use verify::run_all;

#[test]
fn every_shipped_model_gets_its_jacobian_checks_and_passes_them() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let results = run_all(&model_files(&dir).unwrap());
    let checks_of = |model: &str| -> Vec<&str> {
        results
            .iter()
            .filter(|r| r.model == model && r.check.contains("jacobian"))
            .map(|r| r.check.as_str())
            .collect()
    };
    let every = [
        "jacobian/kinematic",
        "jacobian/discrete-rk4",
        "jacobian/generated-kinematic",
        "jacobian/generated-discrete",
    ];
    let dynamics = [
        "jacobian/slipping-mode",
        "jacobian/closed-loop",
        "jacobian/generated-dynamics",
        "jacobian/generated-closed-loop",
    ];
    for model in [
        "Car",
        "Mecanum4",
        "Omni3",
        "PaperDiffDrive",
        "DiffDriveWithCastor",
        "SkidSteer4",
        "Tricycle",
        "TwoSteered",
        "Unicycle",
    ] {
        let checks = checks_of(model);
        for c in every {
            assert!(checks.contains(&c), "{model} lacks {c}: {checks:?}");
        }
        let with_dynamics = [
            "Car",
            "Mecanum4",
            "Omni3",
            "PaperDiffDrive",
            "DiffDriveWithCastor",
            "Tricycle",
        ];
        for c in dynamics {
            assert_eq!(
                checks.contains(&c),
                with_dynamics.contains(&model),
                "{model}, {c}"
            );
        }
    }
    assert!(checks_of("PaperDiffDrive").contains(&"reference-jacobian/velocity-motion-model"));
    // Only the car has a coordinated wheel.
    for model in ["Car", "Tricycle", "TwoSteered"] {
        assert_eq!(
            checks_of(model).contains(&"jacobian/coordinated-rate"),
            model == "Car",
            "{model}"
        );
    }
    let failed: Vec<_> = results
        .iter()
        .filter(|r| r.check.contains("jacobian") && !r.passed)
        .collect();
    assert!(failed.is_empty(), "{failed:#?}");
}

/// A Jacobian with one wrong sign (`d y_dot / d phi` negated) fails the
/// finite-difference check, which names the entry.
#[test]
fn a_wrong_sign_fails_the_check() {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/paper_diff_drive.chassis"),
    )
    .unwrap();
    let model = model_dsl::parse_str(&src).unwrap();
    let derivation = model_dsl::derive(&model).unwrap();
    let values = model.values(&Default::default()).unwrap();
    let mut wrong = kinematic(&model, &derivation).unwrap();
    let entry = -wrong.a.get(1, 2).clone();
    wrong.a.set(1, 2, entry);
    let mut k = 0.0;
    let mut draw = || {
        k += 0.1;
        Some(vec![0.1, 0.2, k, 0.0, 0.0, 3.0, 2.0])
    };
    let result = linearisation_matches(
        "jacobian/kinematic",
        "PaperDiffDrive",
        &wrong,
        &values,
        &mut draw,
    );
    assert!(!result.passed, "{result:?}");
    assert!(result.max_deviation > 1e3 * DIFFERENCE_TOLERANCE);
    assert!(
        result.detail.contains("d y_dot / d phi"),
        "{}",
        result.detail
    );
}

/// The generated `discrete_kinematics_jacobians` of the paper's robot, the
/// function an EKF calls, against Thrun et al.'s `G_t`, `V_t` at a turning
/// point: `F - I` and `G` within [`MOTION_MODEL_TOLERANCE`] of the largest
/// entry, and `q_next` on the arc.
#[test]
fn the_generated_step_follows_the_velocity_motion_model() {
    use generated::paper_diff_drive as robot;
    let p = robot::Params::default();
    let reference = paper_diff_drive::Params::default();
    let (q, u, h) = ([0.3, -0.2, 0.7, 1.0, 2.0], [8.0, 3.0], 0.01);
    let (q_next, f, g) = robot::discrete_kinematics_jacobians(&p, &q, &u, h);
    let (arc, f_t, g_t) = thrun::discrete_kinematics_jacobians(
        &reference,
        &Vector5::from_row_slice(&q),
        &Vector2::from_row_slice(&u),
        h,
    );
    let f = Matrix5::from_fn(|i, j| f[i][j]) - Matrix5::identity();
    let f_t = f_t - Matrix5::identity();
    let scale = f_t.amax().max(g_t.amax());
    assert!(
        (f - f_t).amax() <= MOTION_MODEL_TOLERANCE * scale,
        "{f} vs {f_t}"
    );
    for i in 0..5 {
        for j in 0..2 {
            assert!((g[i][j] - g_t[(i, j)]).abs() <= MOTION_MODEL_TOLERANCE * scale);
        }
        assert!((q_next[i] - arc[i]).abs() <= 1e-12, "{q_next:?} vs {arc}");
    }
    // The heading terms are what an EKF gets wrong by hand: d x / d phi is
    // -(y_next - y) on the arc, d y / d phi is x_next - x.
    assert!((f[(0, 2)] + (arc[1] - q[1])).abs() < 1e-12);
    assert!((f[(1, 2)] - (arc[0] - q[0])).abs() < 1e-12);
}

/// The slipping mode's Jacobian without the Stribeck slope (what a
/// derivation that dropped `d sgn(v) / d v` or `|v|'` would give) fails the
/// check against the simulator's plant on a robot with a Stribeck drop.
#[test]
fn a_friction_slope_left_out_fails_the_plant_check() {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/omni3.chassis"),
    )
    .unwrap();
    let model = model_dsl::parse_str(&src).unwrap();
    let derivation = model_dsl::derive(&model).unwrap();
    let runtime = model_dsl::runtime::Runtime::new(&model, &Default::default()).unwrap();
    let mut mode = model_dsl::jacobians::slipping_mode(&model, &derivation)
        .unwrap()
        .unwrap();
    let mut rng = verify::points::Rng::new(7);
    let right = verify::checks::dynamics_match(&runtime, &mode, &mut rng);
    assert!(right.iter().all(|r| r.passed), "{right:#?}");
    // d v_dot / d v with friction's slope replaced by the viscous one alone.
    let viscous = model_dsl::parse_expr("-3*(1/10)/(2*m)").unwrap();
    mode.open_loop.a.set(3, 3, viscous);
    let wrong = verify::checks::dynamics_match(&runtime, &mode, &mut rng);
    assert!(!wrong[0].passed, "{:?}", wrong[0]);
    assert!(
        wrong[0].detail.contains("d v_dot / d v"),
        "{}",
        wrong[0].detail
    );
}

/// Issue 29: a car driven by its front wheels, whose coordinated left
/// wheel's angle enters the force map: its slipping-mode and closed-loop
/// Jacobians, with the implicit function theorem's `d beta_front_left / d
/// beta_front_right` in every derivative by the steering angle, match the
/// simulator's plant with the coordinated angle solved at each point.
#[test]
fn a_front_wheel_drive_cars_jacobians_follow_its_coordinated_wheel() {
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/car.chassis"),
    )
    .unwrap()
    .replace(
        "l = w, radius = r }",
        "l = w, radius = r, actuated = false }",
    )
    .replace(
        "radius = r, actuated = false },\n        front",
        "radius = r },\n        front",
    )
    .replace(
        "l = 2*w, radius = r, actuated = false }",
        "l = 2*w, radius = r }",
    );
    let model = model_dsl::parse_str(&src).unwrap();
    let names: Vec<&str> = model.actuated_wheels().map(|w| w.name.as_str()).collect();
    assert_eq!(names, ["front_right", "front_left"]);
    let derivation = model_dsl::derive(&model).unwrap();
    let runtime = model_dsl::runtime::Runtime::new(&model, &Default::default()).unwrap();
    assert!(runtime
        .dynamics
        .force_map
        .entries()
        .iter()
        .any(|e| e.mentions("beta_front_left")));
    let mode = model_dsl::jacobians::slipping_mode(&model, &derivation)
        .unwrap()
        .unwrap();
    let mut rng = verify::points::Rng::new(29);
    let results = verify::checks::dynamics_match(&runtime, &mode, &mut rng);
    assert_eq!(results.len(), 2);
    for r in &results {
        assert!(r.passed, "{r:#?}");
        assert!(r.detail.contains(" at 50 slipping states"), "{}", r.detail);
    }
}
