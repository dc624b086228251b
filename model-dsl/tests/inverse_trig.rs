//! `atan2`, `atan`, `asin`, `acos` and `hypot` through every stage that
//! handles an expression (the tree walk, the tape, the normal form, the
//! e-graph) against libm at 1,000 random points, and their exact values at
//! the multiples of `pi/12`.

use model_dsl::eval::Tape;
use model_dsl::sym::{egraph, normal, simplify};
use model_dsl::{parse_expr, Expr};

/// A xorshift generator: the same 1,000 points on every run.
struct Points(u64);

impl Points {
    /// Uniform in `[lo, hi)`.
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// An expression in `a`, `b` (anywhere) and `u` (in `[-1, 1]`), with the
/// value libm gives for it.
type Case = (&'static str, fn(f64, f64, f64) -> f64);

const CASES: [Case; 12] = [
    ("atan2(a, b)", |a, b, _| a.atan2(b)),
    ("atan(a)", |a, _, _| a.atan()),
    ("asin(u)", |_, _, u| u.asin()),
    ("acos(u)", |_, _, u| u.acos()),
    ("hypot(a, b)", |a, b, _| a.hypot(b)),
    ("cos(atan2(a, b))", |a, b, _| a.atan2(b).cos()),
    ("sin(2*atan2(a, b)) - tan(atan2(b, a))", |a, b, _| {
        (2.0 * a.atan2(b)).sin() - b.atan2(a).tan()
    }),
    ("cos(asin(u)) + sin(acos(u))", |_, _, u| {
        u.asin().cos() + u.acos().sin()
    }),
    ("sin(3*asin(u))*tan(atan(a))", |a, _, u| {
        (3.0 * u.asin()).sin() * a.atan().tan()
    }),
    ("hypot(a*b, a - b)/hypot(b, 1)", |a, b, _| {
        (a * b).hypot(a - b) / b.hypot(1.0)
    }),
    ("atan2(a, b) - atan(a/b) + acos(u)*asin(u/2)", |a, b, u| {
        a.atan2(b) - (a / b).atan() + u.acos() * (u / 2.0).asin()
    }),
    ("cos(atan2(a, b) + atan2(b, a))*hypot(a, b)^2", |a, b, _| {
        (a.atan2(b) + b.atan2(a)).cos() * a.hypot(b).powi(2)
    }),
];

fn close(x: f64, reference: f64) -> bool {
    (x - reference).abs() <= 1e-12 * (1.0 + reference.abs())
}

#[test]
fn every_stage_agrees_with_libm_at_1000_random_points() {
    let inputs = ["a".to_string(), "b".to_string(), "u".to_string()];
    for (text, libm) in CASES {
        let e = parse_expr(text).unwrap();
        let stages: [(&str, Expr); 3] = [
            ("tree", e.clone()),
            ("normal form", normal::canonical(&e)),
            ("simplified", simplify(&e)),
        ];
        let tape = Tape::compile(std::slice::from_ref(&e), &inputs).unwrap();
        let mut points = Points(0x9e37_79b9_7f4a_7c15);
        for _ in 0..1000 {
            let (a, b, u) = (
                points.next(-3.0, 3.0),
                points.next(-3.0, 3.0),
                points.next(-1.0, 1.0),
            );
            let reference = libm(a, b, u);
            let env = |s: &str| match s {
                "a" => Some(a),
                "b" => Some(b),
                "u" => Some(u),
                _ => None,
            };
            for (stage, form) in &stages {
                let v = form.eval(&env).unwrap();
                assert!(
                    close(v, reference),
                    "{text} ({stage}: {form}) at a = {a}, b = {b}, u = {u}: {v} vs libm {reference}"
                );
            }
            let v = tape.eval_vec(&[a, b, u])[0];
            assert!(
                close(v, reference),
                "{text} (tape) at {a}, {b}, {u}: {v} vs {reference}"
            );
        }
    }
}

/// `j*pi/12` as the normal form prints it.
fn twelfths(j: i64) -> String {
    normal::canonical(&(Expr::int(j) * Expr::pi() / Expr::int(12))).to_string()
}

#[test]
fn atan2_of_exact_points_is_exact_at_every_twelfth_of_pi() {
    for j in -11..=12 {
        let angle = Expr::int(j) * Expr::pi() / Expr::int(12);
        // A point at distance 3/2 on the ray, its coordinates exact surds.
        let r = Expr::frac(3, 2);
        let e = (&r * &angle.sin()).atan2(&(&r * &angle.cos()));
        assert_eq!(normal::canonical(&e).to_string(), twelfths(j), "{e}");
        assert_eq!(
            simplify(&e).to_string(),
            simplify(&angle).to_string(),
            "{e}"
        );
    }
}

#[test]
fn asin_and_acos_of_exact_values_are_exact() {
    for j in -6..=6 {
        let angle = Expr::int(j) * Expr::pi() / Expr::int(12);
        let e = angle.sin().asin();
        assert_eq!(normal::canonical(&e).to_string(), twelfths(j), "{e}");
    }
    for j in 0..=12 {
        let angle = Expr::int(j) * Expr::pi() / Expr::int(12);
        let e = angle.cos().acos();
        assert_eq!(normal::canonical(&e).to_string(), twelfths(j), "{e}");
    }
    // Outside the principal branch the inverse gives the principal angle.
    let e = (Expr::int(5) * Expr::pi() / Expr::int(6)).sin().asin();
    assert_eq!(normal::canonical(&e).to_string(), "pi/6");
}

/// The e-graph folds the rational points alone (no normal form first).
#[test]
fn the_e_graph_folds_rational_points() {
    let cases = [
        ("atan2(1, 1)", "pi/4"),
        ("atan2(-2, 0)", "-pi/2"),
        ("atan2(0, -3)", "pi"),
        ("atan(-1)", "-pi/4"),
        ("asin(1/2)", "pi/6"),
        ("acos(-1/2)", "2*pi/3"),
        ("hypot(3, -4)", "5"),
    ];
    for (text, expected) in cases {
        let e = parse_expr(text).unwrap();
        assert_eq!(egraph::simplify(&e).to_string(), expected, "{text}");
    }
}

#[test]
fn trigonometry_of_inverse_functions_is_algebraic() {
    let cases = [
        ("cos(atan2(y, x))", "x/hypot(x, y)"),
        ("sin(atan2(y, x))", "y/hypot(y, x)"),
        ("tan(atan2(y, x))", "y/x"),
        ("hypot(x, y)^2", "x^2 + y^2"),
        ("sqrt(x^2 + y^2)", "hypot(x, y)"),
        ("hypot(L, 2*w)*cos(atan2(2*w, L))", "L"),
        ("sin(asin(v)) - cos(acos(v))", "0"),
        ("atan2(4*y, 4*x) - atan2(y, x)", "0"),
    ];
    for (text, expected) in cases {
        let e = parse_expr(text).unwrap();
        assert_eq!(simplify(&e).to_string(), expected, "{text}");
    }
}
