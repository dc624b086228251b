//! Wheels placed by `x, y` (and `yaw`) derive what Campion's polar form
//! derives: every shipped model, restated by hand as a data sheet would give
//! it, has the same matrices (equal normal forms), and its rows read in the
//! position's symbols with no trigonometry of a constant angle.

use model_dsl::sym::normal;
use model_dsl::{derive, parse_str, Derivation, Expr, ExprKind, Func, Model};

/// Each shipped model's `wheels` block in the Cartesian form.
const RESTATED: [(&str, &str); 9] = [
    (
        "paper_diff_drive",
        "right: fixed { x = 0, y = -b, radius = r },
         left:  fixed { x = 0, y = b, radius = r },",
    ),
    (
        "paper_diff_drive_castor",
        "right: fixed  { x = 0, y = -b, radius = r },
         left:  fixed  { x = 0, y = b, yaw = 0, radius = r },
         rear:  castor { x = -0.04, y = 0, d = 0.01, radius = 0.01 },",
    ),
    (
        "skid_steer4",
        "front_left:  fixed { x = w,  y = w,  radius = r },
         front_right: fixed { x = w,  y = -w, radius = r },
         rear_left:   fixed { x = -w, y = w,  radius = r },
         rear_right:  fixed { x = -w, y = -w, radius = r },",
    ),
    (
        "mecanum4",
        "front_left:  swedish { x = a,  y = a,  gamma = -pi/4, radius = r },
         front_right: swedish { x = a,  y = -a, gamma = pi/4,  radius = r },
         rear_left:   swedish { x = -a, y = a,  gamma = pi/4,  radius = r },
         rear_right:  swedish { x = -a, y = -a, gamma = -pi/4, radius = r },",
    ),
    (
        "omni3",
        "one:   swedish { x = L,    y = 0,             yaw = -pi/2,  gamma = 0, radius = r },
         two:   swedish { x = -L/2, y = sqrt(3)*L/2,   yaw = pi/6,   gamma = 0, radius = r },
         three: swedish { x = -L/2, y = -sqrt(3)*L/2,  yaw = 5*pi/6, gamma = 0, radius = r },",
    ),
    ("unicycle", "wheel: fixed { x = 0, y = 0, radius = r },"),
    (
        "tricycle",
        "front: steered { x = L, y = 0, radius = r },
         right: fixed   { x = 0, y = -b, radius = r, actuated = false },
         left:  fixed   { x = 0, y = b,  radius = r, actuated = false },",
    ),
    (
        "two_steered",
        "front: steered { x = a,  y = 0, radius = r },
         rear:  steered { x = -a, y = 0, radius = r },",
    ),
    (
        "car",
        "rear_right:  fixed   { x = 0, y = -w, radius = r },
         rear_left:   fixed   { x = 0, y = w,  radius = r },
         front_right: steered { x = sqrt(3)*w, y = -w, radius = r, actuated = false },
         front_left:  steered { x = sqrt(3)*w, y = w,  radius = r, actuated = false },",
    ),
];

fn shipped(name: &str) -> String {
    let path = format!("{}/../models/{name}.chassis", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `source` with the entries of its `wheels { .. }` block replaced.
fn with_wheels(source: &str, wheels: &str) -> String {
    let start = source.find("wheels {").expect("a wheels block") + "wheels {".len();
    let end = start + source[start..].find("\n    }").expect("the block's end");
    format!("{}\n{wheels}{}", &source[..start], &source[end..])
}

fn parsed(source: &str) -> Model {
    parse_str(source).unwrap_or_else(|e| panic!("{e}\n{source}"))
}

/// The matrices a derivation gives, by name.
fn matrices(d: &Derivation) -> Vec<(&'static str, &model_dsl::SymMatrix)> {
    let mut out = vec![
        ("constraint matrix", &d.constraint_matrix.matrix),
        ("C1*", &d.c1_star.matrix),
        ("Sigma", &d.sigma.matrix),
        ("kinematic model", &d.kinematic_model.matrix),
        ("inverse kinematics", &d.inverse_kinematics.matrix),
        ("rolling rows", &d.rolling_rows.matrix),
    ];
    if let Some(f) = &d.forward_kinematics {
        out.push(("forward kinematics", &f.matrix));
    }
    out
}

#[test]
fn every_shipped_model_restated_with_x_and_y_derives_the_same_matrices() {
    for (name, wheels) in RESTATED {
        let source = shipped(name);
        let polar = derive(&parsed(&source)).unwrap();
        let restated = parsed(&with_wheels(&source, wheels));
        assert!(
            restated.wheels.iter().all(|w| w.position.is_some()),
            "{name}"
        );
        let cartesian = derive(&restated).unwrap();
        assert_eq!(polar.coordinates, cartesian.coordinates, "{name}");
        assert_eq!(polar.mobility, cartesian.mobility, "{name}");
        for ((what, a), (_, b)) in matrices(&polar).into_iter().zip(matrices(&cartesian)) {
            assert_eq!(
                (a.nrows(), a.ncols()),
                (b.nrows(), b.ncols()),
                "{name}: {what}"
            );
            for (x, y) in a.entries().iter().zip(b.entries()) {
                assert_eq!(
                    normal::canonical(x),
                    normal::canonical(y),
                    "{name}: {what}: polar {x}, Cartesian {y}"
                );
            }
        }
        assert_eq!(
            polar.steering_coordination.len(),
            cartesian.steering_coordination.len(),
            "{name}"
        );
        for (x, y) in polar
            .steering_coordination
            .iter()
            .zip(&cartesian.steering_coordination)
        {
            assert!(normal::equivalent(x, y), "{name}: coordination {x} vs {y}");
        }
    }
}

/// Whether `e` takes a trigonometric or inverse trigonometric function of
/// an expression without a symbol (a constant angle).
fn has_constant_angle(e: &Expr) -> bool {
    match e.kind() {
        ExprKind::Num(_) | ExprKind::Pi | ExprKind::Sym(_) => false,
        ExprKind::Func(Func::Sin | Func::Cos | Func::Tan, a) if a.symbols().is_empty() => {
            !a.is_zero_literal()
        }
        ExprKind::Func2(..) if e.symbols().is_empty() => true,
        ExprKind::Neg(a) | ExprKind::Pow(a, _) | ExprKind::Func(_, a) => has_constant_angle(a),
        ExprKind::Add(a, b)
        | ExprKind::Sub(a, b)
        | ExprKind::Mul(a, b)
        | ExprKind::Div(a, b)
        | ExprKind::Func2(_, a, b) => has_constant_angle(a) || has_constant_angle(b),
    }
}

/// A car placed by its wheelbase `L` and half track `w`, steered wheels at
/// a position whose angle is no multiple of `pi/12`: every constraint row
/// reads in `L` and `w` (no `atan2(w, L)`, no decimal of it), so the
/// Ackermann condition does too.
#[test]
fn a_cartesian_car_reads_in_its_wheelbase_and_track() {
    let source = "robot Car {
        params { r = 0.05, w = 0.12, L = 0.3302 }
        wheels {
            rear_right:  fixed   { x = 0, y = -w, radius = r },
            rear_left:   fixed   { x = 0, y = w,  radius = r },
            front_right: steered { x = L, y = -w, radius = r, actuated = false },
            front_left:  steered { x = L, y = w,  radius = r, actuated = false },
        }
    }";
    let d = derive(&parsed(source)).unwrap();
    for e in d.constraint_matrix.matrix.entries() {
        assert!(!has_constant_angle(e), "{e}");
        assert!(
            e.symbols()
                .iter()
                .all(|s| ["L", "w", "r", "phi"].contains(&s.as_str()) || s.starts_with("beta_")),
            "{e}"
        );
    }
    let text: Vec<String> = d
        .steering_coordination
        .iter()
        .map(|e| e.to_string())
        .collect();
    assert_eq!(text.len(), 1);
    assert!(
        text[0].contains('L') && text[0].contains('w'),
        "{}",
        text[0]
    );
    assert!(
        !has_constant_angle(&d.steering_coordination[0]),
        "{}",
        text[0]
    );
}
