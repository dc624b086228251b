//! No input makes the parser panic: random text and random soups of the
//! language's own tokens must come back as `Ok` or `Err`, never a crash.

use model_dsl::{parse_expr, parse_str};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

/// 512 cases per property, from a fixed seed so a failure reproduces.
fn config() -> Config {
    Config {
        cases: 512,
        rng_seed: RngSeed::Fixed(20_240_601),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Tokens of the model language and near misses, glued at random.
const SOUP: &[&str] = &[
    "robot",
    "R",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    "params",
    "wheels",
    "body",
    "friction",
    "controller",
    "left",
    ":",
    "fixed",
    "steered",
    "castor",
    "swedish",
    "spherical",
    "fixd",
    "alpha",
    "beta",
    "l",
    "d",
    "gamma",
    "radius",
    "actuated",
    "true",
    "false",
    "mass",
    "inertia",
    "mu_k",
    "mu_s",
    "mu_v",
    "c_s",
    "normal",
    "loop",
    "kp",
    "ki",
    "force_limit",
    "=",
    ",",
    "+",
    "-",
    "*",
    "/",
    "^",
    "pi",
    "sin",
    "sqrt",
    "0",
    "1",
    "2.5",
    "5e-4",
    "0.0",
    "99999999999999999999999",
    "-1",
    "a",
    "b",
    "x",
    "1/0",
    "\"s\"",
    "'c'",
    "//",
    "/*",
    "#",
    "::",
    "==",
    ";",
    "\n",
    " ",
];

fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(SOUP), 0..60).prop_map(|t| t.join(" "))
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn random_text_never_panics(src in any::<String>()) {
        let _ = parse_str(&src);
        let _ = parse_expr(&src);
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let src = String::from_utf8_lossy(&bytes);
        let _ = parse_str(&src);
    }

    #[test]
    fn token_soup_never_panics(src in soup()) {
        let _ = parse_str(&src);
        let _ = parse_expr(&src);
        let wrapped = format!("robot R {{ {src} }}");
        let _ = parse_str(&wrapped);
        let in_wheel = format!("robot R {{ wheels {{ w: fixed {{ {src} }} }} }}");
        let _ = parse_str(&in_wheel);
    }
}
