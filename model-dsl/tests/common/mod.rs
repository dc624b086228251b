//! Test robots built directly as `Model` values (the parser lands later; the
//! lead switches these to the model files then). Every robot states its
//! parameters' numbers, so numeric checks can evaluate the derivations.

#![allow(dead_code)]

use model_dsl::model::{Model, Param, Wheel, WheelKind};
use model_dsl::Expr;
use proc_macro2::Span;

/// `p/q * pi`.
pub fn pi_frac(p: i64, q: i64) -> Expr {
    Expr::frac(p, q) * Expr::pi()
}

pub fn sym(name: &str) -> Expr {
    Expr::sym(name)
}

/// A wheel at polar position `(l, alpha)`.
pub fn wheel(
    name: &str,
    kind: WheelKind,
    alpha: Expr,
    l: Expr,
    radius: &str,
    actuated: bool,
) -> Wheel {
    Wheel {
        name: name.to_string(),
        kind,
        alpha,
        l,
        position: None,
        radius: sym(radius),
        actuated,
        span: Span::call_site(),
    }
}

pub fn fixed(beta: Expr) -> WheelKind {
    WheelKind::Fixed { beta }
}

pub fn swedish(beta: Expr, gamma: Expr) -> WheelKind {
    WheelKind::Swedish { beta, gamma }
}

/// A model with parameters given as `(name, value)`.
pub fn model(name: &str, params: &[(&str, Expr)], wheels: Vec<Wheel>) -> Model {
    Model {
        name: name.to_string(),
        name_span: Span::call_site(),
        params: params
            .iter()
            .map(|(n, v)| Param {
                name: n.to_string(),
                value: v.clone(),
                span: Span::call_site(),
            })
            .collect(),
        wheels,
        body: None,
        friction: None,
        controller: None,
    }
}

fn paper_params() -> Vec<(&'static str, Expr)> {
    vec![("r", Expr::frac(1, 50)), ("b", Expr::frac(1, 20))]
}

/// The paper's two wheels in the conventions' reading.
fn paper_wheels() -> Vec<Wheel> {
    vec![
        wheel(
            "right",
            fixed(Expr::pi()),
            pi_frac(-1, 2),
            sym("b"),
            "r",
            true,
        ),
        wheel(
            "left",
            fixed(Expr::zero()),
            pi_frac(1, 2),
            sym("b"),
            "r",
            true,
        ),
    ]
}

/// The paper's differential drive (section 2, Fig. 2).
pub fn diff_drive() -> Model {
    model("DiffDrive", &paper_params(), paper_wheels())
}

/// The paper's robot with the left wheel at the text's `alpha = pi`.
pub fn diff_drive_as_printed() -> Model {
    let mut m = diff_drive();
    m.wheels[1].alpha = Expr::pi();
    m
}

/// The paper's robot with a castor `rear` behind the axle.
pub fn diff_drive_with_castor() -> Model {
    let mut params = paper_params();
    params.extend([
        ("c", Expr::frac(1, 10)),
        ("d", Expr::frac(1, 50)),
        ("rc", Expr::frac(1, 100)),
    ]);
    let mut wheels = paper_wheels();
    wheels.push(wheel(
        "rear",
        WheelKind::Castor { d: sym("d") },
        Expr::pi(),
        sym("c"),
        "rc",
        false,
    ));
    model("DiffDriveWithCastor", &params, wheels)
}

/// One fixed wheel at the reference point, rolling along X.
pub fn unicycle() -> Model {
    model(
        "Unicycle",
        &[("r", Expr::frac(1, 10))],
        vec![wheel(
            "wheel",
            fixed(pi_frac(1, 2)),
            Expr::zero(),
            Expr::zero(),
            "r",
            true,
        )],
    )
}

/// A steered front wheel at distance `L` ahead of a driven rear axle.
pub fn tricycle() -> Model {
    let mut params = paper_params();
    params.push(("L", Expr::frac(1, 5)));
    let mut wheels = paper_wheels();
    wheels.push(wheel(
        "front",
        WheelKind::Steered,
        Expr::zero(),
        sym("L"),
        "r",
        false,
    ));
    model("Tricycle", &params, wheels)
}

/// Two driven steered wheels, front and back, and no fixed wheel.
pub fn two_steered() -> Model {
    model(
        "TwoSteered",
        &[("r", Expr::frac(1, 20)), ("L", Expr::frac(1, 5))],
        vec![
            wheel(
                "front",
                WheelKind::Steered,
                Expr::zero(),
                sym("L"),
                "r",
                true,
            ),
            wheel("back", WheelKind::Steered, Expr::pi(), sym("L"), "r", true),
        ],
    )
}

/// Three driven Swedish wheels at 120 degrees, rolling tangentially.
pub fn omni() -> Model {
    let w = |name: &str, alpha: Expr| {
        wheel(
            name,
            swedish(Expr::zero(), Expr::zero()),
            alpha,
            sym("L"),
            "r",
            true,
        )
    };
    model(
        "Omni",
        &[("r", Expr::frac(1, 25)), ("L", Expr::frac(3, 20))],
        vec![
            w("a", Expr::zero()),
            w("b", pi_frac(2, 3)),
            w("c", pi_frac(4, 3)),
        ],
    )
}

/// Four driven mecanum wheels at the corners of a square, rollers at 45
/// degrees alternating, every wheel rolling along X.
pub fn mecanum() -> Model {
    let w = |name: &str, alpha: Expr, gamma: Expr| {
        let beta = pi_frac(1, 2) - alpha.clone();
        wheel(name, swedish(beta, gamma), alpha, sym("L"), "r", true)
    };
    model(
        "Mecanum",
        &[("r", Expr::frac(1, 20)), ("L", Expr::frac(1, 5))],
        vec![
            w("front_left", pi_frac(1, 4), pi_frac(-1, 4)),
            w("back_left", pi_frac(3, 4), pi_frac(1, 4)),
            w("back_right", pi_frac(-3, 4), pi_frac(-1, 4)),
            w("front_right", pi_frac(-1, 4), pi_frac(1, 4)),
        ],
    )
}

/// A driven rear axle (the paper's) and two steered front wheels at
/// `(lf/sqrt(2), +-lf/sqrt(2))`.
pub fn car() -> Model {
    let mut params = paper_params();
    params.push(("lf", Expr::frac(1, 5)));
    let mut wheels = paper_wheels();
    wheels.push(wheel(
        "front_left",
        WheelKind::Steered,
        pi_frac(1, 4),
        sym("lf"),
        "r",
        false,
    ));
    wheels.push(wheel(
        "front_right",
        WheelKind::Steered,
        pi_frac(-1, 4),
        sym("lf"),
        "r",
        false,
    ));
    model("Car", &params, wheels)
}

/// Four driven fixed wheels at the corners of a square, all rolling along X.
pub fn skid_steer() -> Model {
    let w = |name: &str, alpha: Expr| {
        let beta = pi_frac(1, 2) - alpha.clone();
        wheel(name, fixed(beta), alpha, sym("L"), "r", true)
    };
    model(
        "SkidSteer",
        &[("r", Expr::frac(1, 20)), ("L", Expr::frac(1, 5))],
        vec![
            w("front_left", pi_frac(1, 4)),
            w("back_left", pi_frac(3, 4)),
            w("back_right", pi_frac(-3, 4)),
            w("front_right", pi_frac(-1, 4)),
        ],
    )
}

/// Three fixed wheels at 120 degrees rolling radially: their axles are
/// tangents of a circle, which meet in no common point.
pub fn locked() -> Model {
    let w = |name: &str, alpha: Expr| wheel(name, fixed(pi_frac(1, 2)), alpha, sym("L"), "r", true);
    model(
        "Locked",
        &[("r", Expr::frac(1, 20)), ("L", Expr::frac(1, 5))],
        vec![
            w("a", Expr::zero()),
            w("b", pi_frac(2, 3)),
            w("c", pi_frac(4, 3)),
        ],
    )
}

/// Every test robot that derives, with its Campion class `(delta_m, delta_s)`.
pub fn movable() -> Vec<(Model, (usize, usize))> {
    vec![
        (diff_drive(), (2, 0)),
        (diff_drive_with_castor(), (2, 0)),
        (unicycle(), (2, 0)),
        (tricycle(), (1, 1)),
        (two_steered(), (1, 2)),
        (omni(), (3, 0)),
        (mecanum(), (3, 0)),
        (car(), (1, 1)),
        (skid_steer(), (1, 0)),
    ]
}

use model_dsl::derive::{Derivation, Labeled};
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// A root of `f` in `[-pi/2, pi/2)` by a sign-change scan and bisection.
pub fn root(f: impl Fn(f64) -> f64) -> Option<f64> {
    let n = 720;
    let h = std::f64::consts::PI / n as f64;
    let mut a = -std::f64::consts::FRAC_PI_2;
    for _ in 0..n {
        let b = a + h;
        let (fa, fb) = (f(a), f(b));
        if fa == 0.0 {
            return Some(a);
        }
        if fa * fb < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        a = b;
    }
    None
}

/// A state of `model`: its parameters' numbers, the pose and steering
/// angles from `seed`, and every coordinated angle solved from its
/// condition (`None` when a condition has no root).
pub fn point(model: &Model, d: &Derivation, seed: u64) -> Option<BTreeMap<String, f64>> {
    let mut env = model.values(&BTreeMap::new()).unwrap();
    let mut state = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for c in &d.coordinates {
        let scale = if c.starts_with("beta_") { 1.2 } else { 3.0 };
        env.insert(c.clone(), scale * next());
    }
    for cond in &d.steering_coordination {
        let unknown = model
            .wheels
            .iter()
            .map(|w| w.beta_state())
            .find(|b| cond.mentions(b) && !d.independent_steering.contains(b))?;
        let solved = root(|v| {
            let mut e = env.clone();
            e.insert(unknown.clone(), v);
            cond.eval_map(&e).unwrap()
        })?;
        env.insert(unknown, solved);
    }
    Some(env)
}

/// The matrix evaluated at `env`.
pub fn numeric(l: &Labeled, env: &BTreeMap<String, f64>) -> DMatrix<f64> {
    l.matrix.eval(&|s| env.get(s).copied()).unwrap()
}

/// `A(q) S(q) = 0` at `env`, to rounding.
pub fn assert_a_s_zero(d: &Derivation, env: &BTreeMap<String, f64>) {
    let a = numeric(&d.constraint_matrix, env);
    let s = numeric(&d.kinematic_model, env);
    let p = &a * &s;
    assert!(
        p.amax() < 1e-9 * (1.0 + a.amax() * s.amax()),
        "{}: A S = {p} at {env:?}",
        d.robot
    );
}
