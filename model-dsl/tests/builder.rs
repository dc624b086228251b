//! The builder makes the same models as the parser and checks them by the
//! same rules.

use model_dsl::builder::{Controller, Friction, Robot, Wheel};
use model_dsl::model::{LoopKind, WheelKind};
use model_dsl::{parse_str, Error, Expr, Model};

fn paper_robot() -> Result<Model, Error> {
    Robot::new("PaperDiffDrive")
        .param("r", 0.02)
        .param("b", 0.05)
        .param("m", 0.5)
        .param("J", 5e-4)
        .param("g", 9.81)
        .wheel(
            "right",
            Wheel::fixed()
                .alpha_expr("-pi/2")?
                .beta_expr("pi")?
                .l_expr("b")?
                .radius_expr("r")?,
        )
        .wheel(
            "left",
            Wheel::fixed()
                .alpha_expr("pi/2")?
                .beta(0.0)
                .l_expr("b")?
                .radius_expr("r")?,
        )
        .body("m", "J")?
        .friction(Friction::new(0.05, 0.05, 0.1, 20.0)?.normal("m * g")?)
        .controller(Controller::new(
            LoopKind::Body,
            [10.0, 0.01],
            [50.0, 0.05],
            1.0,
        )?)
        .build()
}

const PAPER_FILE: &str = "robot PaperDiffDrive {
    params { r = 0.02, b = 0.05, m = 0.5, J = 5e-4, g = 9.81 }
    wheels {
        right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
        left: fixed { alpha = pi/2, beta = 0, l = b, radius = r },
    }
    body { mass = m, inertia = J }
    friction { mu_k = 0.05, mu_s = 0.05, mu_v = 0.1, c_s = 20, normal = m * g }
    controller { loop = body, kp = [10, 0.01], ki = [50, 0.05], force_limit = 1.0 }
}";

/// Everything but spans, as text, to compare two models.
fn summary(m: &Model) -> String {
    let mut out = format!("{}\n", m.name);
    for p in &m.params {
        out += &format!("{} = {}\n", p.name, p.value);
    }
    for w in &m.wheels {
        out += &format!(
            "{}: {} alpha={} beta={} l={} radius={} actuated={}\n",
            w.name,
            w.kind.keyword(),
            w.alpha,
            w.beta(),
            w.l,
            w.radius,
            w.actuated
        );
    }
    let b = m.body.as_ref().unwrap();
    out += &format!("body {} {}\n", b.mass, b.inertia);
    let f = m.friction.as_ref().unwrap();
    out += &format!(
        "friction {} {} {} {} {:?}\n",
        f.mu_k, f.mu_s, f.mu_v, f.c_s, f.normal
    );
    let c = m.controller.as_ref().unwrap();
    out += &format!(
        "controller {:?} {:?} {:?} {}\n",
        c.loop_kind, c.kp, c.ki, c.force_limit
    );
    out
}

#[test]
fn builds_the_same_model_as_the_file() {
    let built = paper_robot().unwrap();
    let parsed = parse_str(PAPER_FILE).unwrap();
    assert_eq!(summary(&built), summary(&parsed));
}

#[test]
fn numbers_become_exact_decimals() {
    let model = paper_robot().unwrap();
    assert_eq!(model.param("r").unwrap().value, Expr::frac(1, 50));
    assert_eq!(model.param("J").unwrap().value, Expr::frac(1, 2000));
}

#[test]
fn every_kind_and_expr_values() {
    let model = Robot::new("Omni")
        .param_expr("l", Expr::sym("r") * Expr::int(2))
        .unwrap()
        .param("r", 0.1)
        .wheel(
            "s",
            Wheel::swedish()
                .alpha(0.0)
                .beta(0.0)
                .l_expr("l")
                .unwrap()
                .gamma_expr("pi/4")
                .unwrap()
                .radius(0.05),
        )
        .wheel("c", Wheel::castor().alpha(3.0).l(0.2).d(0.01).radius(0.02))
        .wheel(
            "t",
            Wheel::steered()
                .alpha(1.0)
                .l(0.2)
                .radius(0.02)
                .actuated(false),
        )
        .wheel("ball", Wheel::spherical().alpha(2.0).l(0.2).radius(0.01))
        .build()
        .unwrap();
    let names: Vec<&str> = model.params.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["r", "l"]);
    assert!(matches!(model.wheels[0].kind, WheelKind::Swedish { .. }));
    let actuated: Vec<bool> = model.wheels.iter().map(|w| w.actuated).collect();
    assert_eq!(actuated, [true, false, false, false]);
}

#[test]
fn the_builder_reports_what_the_parser_reports() {
    let err = Robot::new("T")
        .param("m", 1.0)
        .wheel("w", Wheel::fixed().alpha(0.0).beta(0.0).l(1.0))
        .wheel(
            "v",
            Wheel::fixed()
                .alpha(0.0)
                .beta(0.0)
                .l(1.0)
                .d(2.0)
                .radius(-1.0),
        )
        .body("m", "q")
        .unwrap()
        .build()
        .unwrap_err();
    let messages: Vec<&str> = err.diagnostics.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(
        messages,
        [
            "unknown key `d` for a `fixed` wheel; expected one of `alpha`, `beta`, `l`, \
             `x`, `y`, `yaw`, `radius`, `actuated`",
            "wheel `w` has no `radius`; add `radius = <expr>`",
            "`radius` of wheel `v` must be > 0, got -1",
            "undefined parameter `q`; define it in `params { q = <expr> }`",
        ]
    );
}

#[test]
fn a_non_finite_number_is_reported() {
    let err = Robot::new("T")
        .param("r", f64::NAN)
        .wheel("w", Wheel::fixed().alpha(0.0).beta(0.0).l(1.0).radius(1.0))
        .build()
        .unwrap_err();
    assert_eq!(
        err.message(),
        "parameter `r` is not a finite number (it evaluates to NaN); check for a division by zero"
    );
}

#[test]
fn expression_text_errors_come_at_once_with_their_column() {
    let err = Wheel::fixed().alpha_expr("pi/").unwrap_err();
    assert_eq!(err.first().column, 1);
    assert!(
        err.message().starts_with("unexpected end of input"),
        "{err}"
    );
    let err = Robot::new("T").param_expr("a", "2 ^ b").unwrap_err();
    assert_eq!((err.first().line, err.first().column), (1, 5));
}

#[test]
fn a_robot_without_wheels_is_an_error() {
    let err = Robot::new("T").build().unwrap_err();
    assert_eq!(
        err.message(),
        "the `wheels` block is empty; add a wheel such as \
         `left: fixed { alpha = pi/2, beta = 0, l = 0.05, radius = 0.02 }`"
    );
}

/// A per-wheel friction entry is the file's `WHEEL { .. }` inside
/// `friction`, and an entry for a wheel the robot lacks is the parser's
/// error.
#[test]
fn a_friction_entry_per_wheel_is_the_files() {
    let with_entry = |wheel: &str| -> Result<Model, Error> {
        let friction = Friction::new(0.05, 0.05, 0.1, 20.0)?
            .normal("m * g")?
            .wheel(wheel, "mu_k", 0.04)?
            .wheel(wheel, "mu_s", 0.06)?;
        Robot::new("PaperDiffDrive")
            .param("b", 0.05)
            .param("m", 0.5)
            .param("g", 9.81)
            .wheel("right", Wheel::fixed().x(0.0).y_expr("-b")?.radius(0.02))
            .wheel("left", Wheel::fixed().x(0.0).y_expr("b")?.radius(0.02))
            .friction(friction)
            .build()
    };
    let file = parse_str(
        "robot PaperDiffDrive {
    params { b = 0.05, m = 0.5, g = 9.81 }
    wheels {
        right: fixed { x = 0, y = -b, radius = 0.02 },
        left: fixed { x = 0, y = b, radius = 0.02 },
    }
    friction { mu_k = 0.05, mu_s = 0.05, mu_v = 0.1, c_s = 20, normal = m * g,
               left { mu_k = 0.04, mu_s = 0.06 } }
}",
    )
    .unwrap();
    let built = with_entry("left").unwrap();
    let (a, b) = (file.friction.unwrap(), built.friction.unwrap());
    for wheel in ["right", "left"] {
        assert_eq!(a.of(wheel), b.of(wheel), "{wheel}");
    }
    assert_ne!(
        b.of("left"),
        b.of("right"),
        "the entry is the left wheel's own"
    );
    assert_eq!(b.of("right").mu_k, b.mu_k);
    let err = with_entry("middle").unwrap_err();
    assert!(
        err.message()
            .contains("`friction` has an entry for `middle`, which is no wheel of this robot"),
        "{}",
        err.message()
    );
}
