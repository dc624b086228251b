//! Grammar tests: what the model language accepts and what it means.
//! Mistakes and their messages are in `parse_errors.rs`.

use model_dsl::model::{LoopKind, WheelKind};
use model_dsl::{parse_expr, parse_str, Expr};
use num_rational::BigRational;
use std::collections::BTreeMap;

/// The model of `model-language.md`, verbatim.
const SPEC_EXAMPLE: &str = r#"
// The differential-drive robot of the seed paper.
robot PaperDiffDrive {
    params {
        r = 0.02,          // wheel radius [m]
        b = 0.05,          // half the axle length [m]
        m = 0.5,           // mass [kg]
        J = 5e-4,          // moment of inertia [kg m^2]
        g = 9.81,
    }
    wheels {
        right: fixed  { alpha = -pi/2, beta = pi, l = b, radius = r },
        left:  fixed  { alpha = pi/2,  beta = 0,  l = b, radius = r },
    }
    body { mass = m, inertia = J }
    friction { mu_k = 0.05, mu_s = 0.05, mu_v = 0.1, c_s = 20, normal = m * g }
    controller { loop = body, kp = [10, 0.01], ki = [50, 0.05], force_limit = 1.0 }
}
"#;

fn no_overrides() -> BTreeMap<String, f64> {
    BTreeMap::new()
}

fn eval(e: &Expr, values: &BTreeMap<String, f64>) -> f64 {
    e.eval_map(values).expect("every symbol has a value")
}

fn ratio(p: i64, q: i64) -> BigRational {
    BigRational::new(p.into(), q.into())
}

/// A one-wheel model around `wheels` entries, for tests of one wheel kind.
fn with_wheels(wheels: &str) -> String {
    format!("robot T {{ params {{ r = 0.02, b = 0.05 }} wheels {{ {wheels} }} }}")
}

#[test]
fn spec_example_parses() {
    let model = parse_str(SPEC_EXAMPLE).unwrap();
    assert_eq!(model.name, "PaperDiffDrive");
    let names: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["r", "b", "m", "J", "g"]);
    assert_eq!(model.wheels.len(), 2);
    let right = model.wheel("right").unwrap();
    assert_eq!(right.alpha.to_string(), "-pi/2");
    assert_eq!(right.l.to_string(), "b");
    assert_eq!(right.radius.to_string(), "r");
    assert!(right.actuated);
    assert!(matches!(&right.kind, WheelKind::Fixed { beta } if beta.to_string() == "pi"));
    let values = model.values(&no_overrides()).unwrap();
    assert_eq!(values["J"], 5e-4);
    let body = model.body.as_ref().unwrap();
    assert_eq!(eval(&body.mass, &values), 0.5);
    let friction = model.friction.as_ref().unwrap();
    assert_eq!(friction.mu_s.as_rational(), Some(&ratio(1, 20)));
    assert_eq!(friction.c_s.as_rational(), Some(&ratio(20, 1)));
    let normal = friction.normal.as_ref().unwrap();
    assert!((eval(normal, &values) - 0.5 * 9.81).abs() < 1e-12);
    let controller = model.controller.as_ref().unwrap();
    assert_eq!(controller.loop_kind, LoopKind::Body);
    assert_eq!(controller.kp.len(), 2);
    assert_eq!(controller.ki[1].as_rational(), Some(&ratio(1, 20)));
    assert_eq!(controller.force_limit.as_rational(), Some(&ratio(1, 1)));
}

#[test]
fn decimals_are_exact_rationals() {
    let model = parse_str(&with_wheels(
        "w: fixed { alpha = 0.1, beta = 5e-4, l = 1_000, radius = 2.5E2 }",
    ))
    .unwrap();
    let w = &model.wheels[0];
    assert_eq!(w.alpha.as_rational(), Some(&ratio(1, 10)));
    assert_eq!(w.beta().as_rational(), Some(&ratio(1, 2000)));
    assert_eq!(w.l.as_rational(), Some(&ratio(1000, 1)));
    assert_eq!(w.radius.as_rational(), Some(&ratio(250, 1)));
}

#[test]
fn every_wheel_kind_and_its_keys() {
    let model = parse_str(&with_wheels(
        "f: fixed { alpha = 0, beta = 0, l = b, radius = r },
         s: steered { alpha = pi, l = b, radius = r },
         c: castor { alpha = pi, l = 0.04, d = 0.01, radius = 0.01 },
         w: swedish { alpha = pi/3, beta = 0, l = b, gamma = pi/4, radius = r },
         b: spherical { alpha = pi, l = b, radius = r, actuated = false },",
    ))
    .unwrap();
    let kinds: Vec<&str> = model.wheels.iter().map(|w| w.kind.keyword()).collect();
    assert_eq!(
        kinds,
        ["fixed", "steered", "castor", "swedish", "spherical"]
    );
    let actuated: Vec<bool> = model.wheels.iter().map(|w| w.actuated).collect();
    assert_eq!(actuated, [true, true, false, true, false]);
    assert!(
        matches!(&model.wheels[2].kind, WheelKind::Castor { d } if d.as_rational() == Some(&ratio(1, 100)))
    );
    assert!(
        matches!(&model.wheels[3].kind, WheelKind::Swedish { gamma, .. } if gamma.to_string() == "pi/4")
    );
    assert_eq!(model.wheels[1].beta().to_string(), "beta_s");
}

#[test]
fn castor_offset_may_be_negative() {
    // conventions.md's castor row holds for either sign: `d < 0` is the
    // wheel ahead of its steering axis.
    let model = parse_str(&with_wheels(
        "c: castor { alpha = pi, l = 0.04, d = -0.01, radius = 0.01 },",
    ))
    .unwrap();
    assert!(
        matches!(&model.wheels[0].kind, WheelKind::Castor { d } if d.eval(&|_| None) == Ok(-0.01))
    );
}

#[test]
fn actuated_overrides_the_default() {
    let model = parse_str(&with_wheels(
        "a: fixed { alpha = 0, beta = 0, l = b, radius = r, actuated = false },
         c: castor { alpha = pi, l = 0.04, d = 0.01, radius = 0.01, actuated = true }",
    ))
    .unwrap();
    assert!(!model.wheels[0].actuated);
    assert!(model.wheels[1].actuated);
}

#[test]
fn blocks_in_any_order_without_trailing_commas() {
    let model = parse_str(
        "robot T {
            body { mass = m, inertia = 1 }
            wheels { w: fixed { alpha = 0, beta = 0, l = 0, radius = 1 } }
            params { m = 2 }
        }",
    )
    .unwrap();
    assert_eq!(model.params[0].name, "m");
    assert!(model.friction.is_none() && model.controller.is_none());
}

#[test]
fn params_come_out_in_dependency_order() {
    let model = parse_str(
        "robot T {
            params { l = 2*b, k = 7, b = r + 1, r = 0.5, z = 1 }
            wheels { w: fixed { alpha = 0, beta = 0, l = l, radius = r } }
        }",
    )
    .unwrap();
    let names: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["k", "r", "b", "l", "z"]);
    let values = model.values(&no_overrides()).unwrap();
    assert_eq!(values["l"], 3.0);
}

#[test]
fn a_single_gain_is_a_one_element_list() {
    let model = parse_str(
        "robot T {
            wheels { a: fixed { alpha = 0, beta = 0, l = 1, radius = 1 },
                     b: fixed { alpha = pi, beta = 0, l = 1, radius = 1 } }
            controller { loop = wheels, kp = 3, ki = [1, 2], force_limit = 2 }
        }",
    )
    .unwrap();
    let c = model.controller.unwrap();
    assert_eq!(c.loop_kind, LoopKind::Wheels);
    assert_eq!(c.kp.len(), 1);
    assert_eq!(c.ki.len(), 2);
}

/// Parses `src` with `x = 2`, `y = 3` and evaluates it.
fn value_of(src: &str) -> f64 {
    let e = parse_expr(src).unwrap();
    e.eval(&|s| match s {
        "x" => Some(2.0),
        "y" => Some(3.0),
        _ => None,
    })
    .unwrap()
}

#[test]
fn power_binds_tighter_than_unary_minus_and_is_right_associative() {
    assert_eq!(value_of("-x^2"), -4.0);
    assert_eq!(value_of("(-x)^2"), 4.0);
    assert_eq!(value_of("x^-1"), 0.5);
    assert_eq!(value_of("x^(-1)"), 0.5);
    assert_eq!(value_of("x^2^3"), 256.0);
    assert_eq!(value_of("1 + x^2 * y"), 13.0);
    assert_eq!(value_of("2*x^3"), 16.0);
    assert_eq!(parse_expr("-x^2").unwrap().to_string(), "-x^2");
}

#[test]
fn arithmetic_is_left_associative() {
    assert_eq!(value_of("x - y - 1"), -2.0);
    assert_eq!(value_of("12 / x / y"), 2.0);
    assert_eq!(value_of("x * -y"), -6.0);
    assert_eq!(value_of("--x"), 2.0);
    assert_eq!(value_of("(x + y) * 2"), 10.0);
}

#[test]
fn functions_and_pi() {
    assert!((value_of("sin(pi/6)") - 0.5).abs() < 1e-15);
    assert!((value_of("cos(pi)") + 1.0).abs() < 1e-15);
    assert_eq!(value_of("sqrt(x*8)"), 4.0);
    assert_eq!(value_of("abs(x - y)"), 1.0);
    assert!((value_of("exp(0) + tan(0)") - 1.0).abs() < 1e-15);
    assert_eq!(parse_expr("pi").unwrap(), Expr::pi());
}

#[test]
fn printed_expressions_read_back_to_the_same_value() {
    let r = Expr::sym("r");
    let phi = Expr::sym("phi");
    let b = Expr::sym("b");
    let printed = [
        r.clone() * phi.cos() / Expr::int(2),
        r.clone() / (Expr::int(2) * b.clone()),
        -(r.clone() + phi.clone()),
        (r.clone() - phi.clone()) - (r.clone() - phi.clone()),
        (r.clone() + Expr::int(1)).pow(2),
        Expr::frac(1, 2) * r.clone(),
        r.pow(-2) * -phi.sin(),
        Expr::frac(-3, 7) + b.clone() * Expr::int(-2),
        (b.clone() / r.clone()).pow(3).sqrt().abs(),
        Expr::frac(-1, 3).pow(2) - phi.tan().exp(),
    ];
    let env = |s: &str| match s {
        "r" => Some(0.02),
        "phi" => Some(0.3),
        "b" => Some(0.05),
        _ => None,
    };
    for e in printed {
        let text = e.to_string();
        let back = parse_expr(&text).unwrap_or_else(|err| panic!("{text}: {err}"));
        let (a, z) = (e.eval(&env).unwrap(), back.eval(&env).unwrap());
        assert!(
            (a - z).abs() <= 1e-12 * a.abs().max(1.0),
            "{text}: {a} vs {z}"
        );
    }
}

#[test]
fn parse_expr_allows_free_symbols_and_keywords_as_names() {
    let e = parse_expr("theta_left + beta_rear*loop").unwrap();
    let symbols: Vec<String> = e.symbols().into_iter().collect();
    assert_eq!(symbols, ["beta_rear", "loop", "theta_left"]);
}
