//! The assertion the tests of checks that must fail share.

use verify::CheckResult;

/// `result` is the failed check `check`, beyond its tolerance, and its
/// detail names `place`.
pub fn assert_fails(result: &CheckResult, check: &str, place: &str) {
    assert_eq!(result.check, check);
    assert!(!result.passed, "{result:?}");
    assert!(result.max_deviation > result.tolerance, "{result:?}");
    assert!(
        result.detail.contains(place),
        "{place} not in {}",
        result.detail
    );
}
