//! Every shipped model passes every check that applies to it; the models
//! with a hand-written reference are compared with it, and the models with
//! dynamics are simulated along the paper's experiments.

use model_dsl::model_files;
use std::path::Path;
use verify::{run_all, CheckResult};

fn shipped() -> Vec<CheckResult> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let files = model_files(&dir).expect("the models directory is readable");
    assert_eq!(files.len(), 10, "found {files:?}");
    run_all(&files)
}

#[test]
fn every_shipped_model_passes_every_check() {
    let results = shipped();
    let failed: Vec<&CheckResult> = results.iter().filter(|r| !r.passed).collect();
    assert!(failed.is_empty(), "failed: {failed:#?}");
}

#[test]
fn each_model_gets_the_checks_that_apply_to_it() {
    let results = shipped();
    let checks_of = |model: &str| -> Vec<&str> {
        results
            .iter()
            .filter(|r| r.model == model)
            .map(|r| r.check.as_str())
            .collect()
    };
    let reference = [
        "reference-constraints",
        "reference-kinematic-model",
        "reference-inverse-kinematics",
    ];
    for model in [
        "PaperDiffDrive",
        "Unicycle",
        "Tricycle",
        "Omni3",
        "Mecanum4",
    ] {
        let checks = checks_of(model);
        for check in reference {
            assert!(checks.contains(&check), "{model} lacks {check}: {checks:?}");
        }
    }
    // delta_s = 0 robots have forward kinematics; the tricycle has none.
    assert!(checks_of("Omni3").contains(&"reference-forward-kinematics"));
    assert!(!checks_of("Tricycle").contains(&"forward-inverse-roundtrip"));
    // The paper's robot and the car have reference dynamics.
    assert!(checks_of("PaperDiffDrive").contains(&"reference-dynamics"));
    // The car has no kinematic reference in the catalogue: it gets the
    // consistency, the Jacobian (its dynamics' and its coordinated wheel's
    // too, issue 29), the simulation and both determinism checks,
    // and the bicycle model's (verify::checks::car_reference_checks) with
    // the generated step's turn.
    assert_eq!(
        checks_of("Car"),
        [
            "constraint-consistency",
            "jacobian/kinematic",
            "jacobian/discrete-rk4",
            "jacobian/coordinated-rate",
            "jacobian/slipping-mode",
            "jacobian/closed-loop",
            "trajectory-residual/open-loop",
            "trajectory-residual/closed-loop",
            "friction-dissipates",
            "reference-body-velocity",
            "reference-dynamics",
            "reference-dynamics/friction",
            "agreement/turn/evaluator-vs-reference",
            "jacobian/generated-kinematic",
            "jacobian/generated-discrete",
            "agreement/shipped-forces/generated-vs-evaluator",
            "agreement/shipped-setpoint/generated-vs-evaluator",
            "jacobian/generated-dynamics",
            "jacobian/generated-closed-loop",
            "agreement/turn/generated-vs-reference",
            "deterministic-derivation",
            "deterministic-codegen"
        ]
    );
    // The tricycle's checked-in step is raced against the evaluator, steered.
    let tricycle = checks_of("Tricycle");
    for run in ["forces", "setpoint"] {
        let check = format!("agreement/shipped-{run}/generated-vs-evaluator");
        assert!(tricycle.contains(&check.as_str()), "{tricycle:?}");
    }
    // Models with a body, friction and a controller are simulated.
    let paper = checks_of("DiffDriveWithCastor");
    for check in [
        "trajectory-residual/open-loop",
        "trajectory-residual/closed-loop",
        "friction-dissipates",
    ] {
        assert!(
            paper.contains(&check),
            "castor robot lacks {check}: {paper:?}"
        );
    }
}

#[test]
fn every_result_states_its_tolerance_and_deviation() {
    for r in shipped().iter().filter(|r| r.passed) {
        assert!(
            r.max_deviation.is_finite() && r.max_deviation <= r.tolerance,
            "{r:?}"
        );
        assert!(!r.detail.is_empty(), "{r:?}");
    }
}
