//! The wheel catalogue: each kind's rows, evaluated, against the table of
//! `conventions.md` and the paper's eq. (7), (8), (10), (11).

mod common;

use common::*;
use model_dsl::model::WheelKind;
use model_dsl::wheel::{self, Constraints};
use model_dsl::Expr;

fn eval3(row: &[model_dsl::Expr; 3], env: &dyn Fn(&str) -> Option<f64>) -> [f64; 3] {
    row.clone().map(|e| e.eval(env).unwrap())
}

fn assert_row(got: [f64; 3], want: [f64; 3]) {
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "row {got:?}, expected {want:?}");
    }
}

fn paper_env(s: &str) -> Option<f64> {
    match s {
        "r" => Some(0.02),
        "b" => Some(0.05),
        _ => None,
    }
}

fn of(m: &model_dsl::Model, name: &str) -> Constraints {
    wheel::constraints(m, m.wheel(name).unwrap())
}

#[test]
fn paper_left_wheel_gives_eq_8_and_11() {
    let c = of(&diff_drive(), "left");
    let rolling = c.rolling.as_ref().unwrap();
    // eq. (11): [1, 0, -b]; eq. (8): [0, 1, 0].
    assert_row(eval3(&rolling.row, &paper_env), [1.0, 0.0, -0.05]);
    assert_eq!(rolling.rate.to_string(), "r");
    assert_row(
        eval3(c.chassis_sliding_row().unwrap(), &paper_env),
        [0.0, 1.0, 0.0],
    );
}

#[test]
fn paper_right_wheel_rolls_with_plus_b() {
    let c = of(&diff_drive(), "right");
    assert_row(
        eval3(&c.rolling.as_ref().unwrap().row, &paper_env),
        [1.0, 0.0, 0.05],
    );
    assert_row(
        eval3(c.chassis_sliding_row().unwrap(), &paper_env),
        [0.0, 1.0, 0.0],
    );
}

#[test]
fn the_printed_alpha_pi_gives_a_different_sliding_row() {
    let c = of(&diff_drive_as_printed(), "left");
    assert_row(
        eval3(c.chassis_sliding_row().unwrap(), &paper_env),
        [-1.0, 0.0, 0.0],
    );
}

#[test]
fn castor_sliding_row_has_its_offset_and_is_not_in_c1_star() {
    let m = diff_drive_with_castor();
    let c = of(&m, "rear");
    assert!(c.chassis_sliding_row().is_none());
    let s = c.sliding.as_ref().unwrap();
    assert_eq!(s.steering_rate.as_ref().unwrap().to_string(), "d");
    let (c_len, d, beta) = (0.1, 0.02, 0.7);
    let env = |n: &str| match n {
        "c" => Some(c_len),
        "d" => Some(d),
        "beta_rear" => Some(beta),
        _ => paper_env(n),
    };
    let a: f64 = std::f64::consts::PI + beta;
    assert_row(
        eval3(&s.row, &env),
        [a.cos(), a.sin(), d + c_len * beta.sin()],
    );
    assert_eq!(
        wheel::states(m.wheel("rear").unwrap()),
        ["theta_rear", "beta_rear"]
    );
}

#[test]
fn swedish_rolling_row_turns_by_gamma() {
    let m = mecanum();
    let c = of(&m, "front_left");
    assert!(c.sliding.is_none());
    let r = c.rolling.as_ref().unwrap();
    let env = |n: &str| match n {
        "L" => Some(0.2),
        "r" => Some(0.05),
        _ => None,
    };
    let q = std::f64::consts::FRAC_PI_4;
    // alpha = pi/4, beta = pi/4, gamma = -pi/4: a + b + g = pi/4, b + g = 0.
    assert_row(eval3(&r.row, &env), [q.sin(), -q.cos(), -0.2]);
    assert!((r.rate.eval(&env).unwrap() - 0.05 * q.cos()).abs() < 1e-15);
    assert!((r.roller_cos.eval(&env).unwrap() - q.cos()).abs() < 1e-15);
}

#[test]
fn spherical_wheel_constrains_nothing() {
    let mut m = diff_drive();
    m.wheels.push(wheel(
        "ball",
        WheelKind::Spherical,
        Expr::pi(),
        sym("b"),
        "r",
        false,
    ));
    let c = of(&m, "ball");
    assert!(c.rolling.is_none() && c.sliding.is_none());
    assert!(wheel::states(m.wheel("ball").unwrap()).is_empty());
}

#[test]
fn steered_wheel_rows_follow_its_angle() {
    let m = tricycle();
    let c = of(&m, "front");
    let beta = -0.4;
    let env = |n: &str| match n {
        "L" => Some(0.2),
        "beta_front" => Some(beta),
        _ => paper_env(n),
    };
    let row = eval3(c.chassis_sliding_row().unwrap(), &env);
    assert_row(row, [beta.cos(), beta.sin(), 0.2 * beta.sin()]);
    assert_eq!(
        wheel::states(m.wheel("front").unwrap()),
        ["theta_front", "beta_front"]
    );
}
