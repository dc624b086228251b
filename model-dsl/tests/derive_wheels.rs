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

/// The paper's robot with a castor `front` ahead of the axle at `(c, 0)`,
/// offset `d` (a parameter, so the same text serves either sign).
fn paper_with_front_castor(d: f64) -> model_dsl::Model {
    model_dsl::parse_str(&format!(
        "robot CastorAhead {{
            params {{ r = 0.02, b = 0.05, c = 0.1, d = {d:?}, rc = 0.01 }}
            wheels {{
                right: fixed {{ alpha = -pi/2, beta = pi, l = b, radius = r }},
                left:  fixed {{ alpha = pi/2,  beta = 0,  l = b, radius = r }},
                front: castor {{ alpha = 0, l = c, d = d, radius = rc }},
            }}
        }}"
    ))
    .unwrap()
}

/// `beta_front_dot` from the derived inverse kinematics at `env`, for the
/// global velocity `xi`.
fn castor_rate(
    d: &model_dsl::Derivation,
    env: &std::collections::BTreeMap<String, f64>,
    xi: [f64; 3],
) -> f64 {
    let ik = &d.inverse_kinematics;
    let row = ik.rows.iter().position(|r| r == "beta_front_dot").unwrap();
    let m = numeric(ik, env);
    (0..3).map(|j| m[(row, j)] * xi[j]).sum()
}

#[test]
fn castor_ahead_of_its_steering_axis_has_the_same_row() {
    // conventions.md's castor row with alpha = 0, l = c, solved by hand for
    // the steering rate, on xi_dot_L = [u, w, omega] = R(phi)^-1 xi_dot_G:
    // beta_dot = -(u cos(beta) + w sin(beta) + (d + c sin(beta)) omega) / d,
    // the same for d < 0 (the wheel ahead of its steering axis) as for d > 0.
    let (c, d) = (0.1, -0.02);
    let model = paper_with_front_castor(d);
    let derivation = model_dsl::derive(&model).unwrap();
    for seed in 0..20 {
        let env = point(&model, &derivation, seed).unwrap();
        assert_a_s_zero(&derivation, &env);
        let (phi, beta) = (env["phi"], env["beta_front"]);
        let xi = [
            0.3 - 0.05 * seed as f64,
            0.1 * (seed % 3) as f64,
            0.7 - 0.1 * seed as f64,
        ];
        let (s, co) = phi.sin_cos();
        let (u, w, omega) = (co * xi[0] + s * xi[1], -s * xi[0] + co * xi[1], xi[2]);
        let by_hand = -(u * beta.cos() + w * beta.sin() + (d + c * beta.sin()) * omega) / d;
        let derived = castor_rate(&derivation, &env, xi);
        assert!(
            (derived - by_hand).abs() < 1e-12 * (1.0 + by_hand.abs()),
            "beta_front_dot {derived}, by hand {by_hand} at {env:?}"
        );
    }
}

#[test]
fn castor_with_negative_offset_is_the_castor_turned_around() {
    // Turning the wheel by pi about its steering axis moves its contact point
    // to the other side of the axis: the row at (-d, beta + pi) is minus the
    // row at (d, beta), so both castors steer at the same rate.
    let (ahead, behind) = (
        paper_with_front_castor(-0.02),
        paper_with_front_castor(0.02),
    );
    let (da, db) = (
        model_dsl::derive(&ahead).unwrap(),
        model_dsl::derive(&behind).unwrap(),
    );
    for seed in 0..20 {
        let env = point(&ahead, &da, seed).unwrap();
        let mut turned = point(&behind, &db, seed).unwrap();
        turned.insert(
            "beta_front".into(),
            env["beta_front"] + std::f64::consts::PI,
        );
        turned.insert("phi".into(), env["phi"]);
        let xi = [0.4, -0.2 + 0.02 * seed as f64, 1.0 - 0.1 * seed as f64];
        let (a, b) = (castor_rate(&da, &env, xi), castor_rate(&db, &turned, xi));
        assert!(
            (a - b).abs() < 1e-12 * (1.0 + a.abs()),
            "{a} against {b} at {env:?}"
        );
    }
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
