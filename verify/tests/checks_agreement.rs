//! The paper robot's evaluator, generated step and hand-written step agree
//! along the paper's experiments, code generation is deterministic, and the
//! checks fail naming themselves when one implementation is perturbed.

use model_dsl::runtime::Runtime;
use std::collections::BTreeMap;
use verify::checks::{
    deterministic_codegen, paper_implementations_agree, paper_params, GENERATED_TOLERANCE,
    REFERENCE_TOLERANCE,
};
use verify::{check_source, CheckResult};

const PAPER: &str = include_str!("../../models/paper_diff_drive.chassis");

fn runtime(source: &str) -> Runtime {
    let model = model_dsl::parse_str(source).unwrap();
    Runtime::new(&model, &BTreeMap::new()).unwrap()
}

fn names(results: &[CheckResult]) -> Vec<&str> {
    results.iter().map(|r| r.check.as_str()).collect()
}

#[test]
fn the_three_implementations_agree_on_the_shipped_model() {
    let rt = runtime(PAPER);
    let (generated, reference) = paper_params(&rt).unwrap();
    let results = paper_implementations_agree(&rt, &generated, &reference);
    for r in &results {
        eprintln!(
            "{} {} {:e} {}",
            r.check, r.passed, r.max_deviation, r.detail
        );
    }
    assert_eq!(
        names(&results),
        [
            "agreement/open-loop/generated-vs-evaluator",
            "agreement/open-loop/reference-vs-evaluator",
            "agreement/closed-loop/generated-vs-evaluator",
            "agreement/closed-loop/reference-vs-evaluator",
        ]
    );
    for r in &results {
        assert!(r.passed, "{r:?}");
    }
}

#[test]
fn generated_code_agrees_to_rounding_and_the_reference_to_rounding_in_open_loop() {
    let rt = runtime(PAPER);
    let (generated, reference) = paper_params(&rt).unwrap();
    let results = paper_implementations_agree(&rt, &generated, &reference);
    for r in &results[..3] {
        assert!(r.max_deviation < 1e-12, "{r:?}");
    }
    assert_eq!(results[0].tolerance, GENERATED_TOLERANCE);
    assert_eq!(results[1].tolerance, REFERENCE_TOLERANCE);
    assert!(
        results[0].detail.contains("5000 samples"),
        "{}",
        results[0].detail
    );
}

#[test]
fn a_reference_with_another_half_axle_fails_naming_the_check() {
    let rt = runtime(PAPER);
    let (generated, mut reference) = paper_params(&rt).unwrap();
    reference.robot.b = 0.051;
    let results = paper_implementations_agree(&rt, &generated, &reference);
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.check.as_str())
        .collect();
    assert_eq!(
        failed,
        [
            "agreement/open-loop/reference-vs-evaluator",
            "agreement/closed-loop/reference-vs-evaluator",
        ]
    );
    for r in results.iter().filter(|r| !r.passed) {
        assert!(r.max_deviation > r.tolerance, "{r:?}");
        assert!(r.detail.contains("largest at"), "{}", r.detail);
    }
}

#[test]
fn generated_code_with_another_mass_fails_naming_the_check() {
    let rt = runtime(PAPER);
    let (mut generated, reference) = paper_params(&rt).unwrap();
    generated.m = 0.55;
    let results = paper_implementations_agree(&rt, &generated, &reference);
    let failed: Vec<&str> = results
        .iter()
        .filter(|r| !r.passed)
        .map(|r| r.check.as_str())
        .collect();
    assert_eq!(
        failed,
        [
            "agreement/open-loop/generated-vs-evaluator",
            "agreement/closed-loop/generated-vs-evaluator",
        ]
    );
}

#[test]
fn a_model_with_other_friction_than_the_generated_code_says_to_regenerate() {
    let source = PAPER.replace("mu_v = 0.1", "mu_v = 0.2");
    let results = check_source("modified.chassis", &source);
    let failed: Vec<&CheckResult> = results.iter().filter(|r| !r.passed).collect();
    let names: Vec<&str> = failed.iter().map(|r| r.check.as_str()).collect();
    assert_eq!(
        names,
        [
            "agreement/open-loop/generated-vs-evaluator",
            "agreement/closed-loop/generated-vs-evaluator",
        ]
    );
    assert!(
        failed[0].detail.contains("regenerate with `cargo regen`"),
        "{}",
        failed[0].detail
    );
}

#[test]
fn a_model_of_another_shape_is_refused_with_a_reason() {
    let source = PAPER.replace("right:", "front:");
    let Err(e) = paper_params(&runtime(&source)) else {
        panic!("a robot without a `right` wheel has no paper parameters");
    };
    assert_eq!(
        e,
        "the paper's implementations drive the wheels [\"right\", \"left\"], the model has [\"front\", \"left\"]"
    );
    let results = check_source("renamed.chassis", &source);
    let agreement = results.iter().find(|r| r.check == "agreement").unwrap();
    assert!(!agreement.passed);
    assert_eq!(agreement.detail, e);
}

#[test]
fn code_generation_is_deterministic_for_every_target() {
    let result = deterministic_codegen(PAPER);
    assert_eq!(result.check, "deterministic-codegen");
    assert_eq!(result.model, "PaperDiffDrive");
    assert!(result.passed, "{result:?}");
    assert_eq!((result.max_deviation, result.tolerance), (0.0, 0.0));
    assert!(result
        .detail
        .starts_with("two emissions for each of f64/f32 with std/libm"));
}

#[test]
fn code_generation_of_a_broken_model_fails_with_its_error() {
    let result = deterministic_codegen("robot Broken { wheels { w: fixed { } } }");
    assert_eq!(result.check, "deterministic-codegen");
    assert!(!result.passed);
    assert!(result.max_deviation.is_infinite());
    assert!(!result.detail.is_empty());
}

#[test]
fn check_source_runs_the_agreement_and_codegen_checks_on_the_paper_robot() {
    let results = check_source("paper_diff_drive.chassis", PAPER);
    let checks = names(&results);
    for check in [
        "agreement/open-loop/generated-vs-evaluator",
        "agreement/open-loop/reference-vs-evaluator",
        "agreement/closed-loop/generated-vs-evaluator",
        "agreement/closed-loop/reference-vs-evaluator",
        "deterministic-codegen",
    ] {
        assert!(checks.contains(&check), "{check} missing: {checks:?}");
    }
    let failed: Vec<&CheckResult> = results.iter().filter(|r| !r.passed).collect();
    assert!(failed.is_empty(), "{failed:#?}");
}
