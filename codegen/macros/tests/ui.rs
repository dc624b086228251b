//! Compile-fail tests: every error class of `model-language.md` inside
//! `robot!` is a compile error on the offending token (`tests/ui/<topic>/<mistake>.rs`
//! with the expected `.stderr` beside it; refresh with `TRYBUILD=overwrite`).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*/*.rs");
}
