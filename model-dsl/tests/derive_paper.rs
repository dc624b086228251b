//! The paper's differential drive: the constraint matrix is eq. (13) and the
//! kinematic model eq. (19), both stated by hand here and compared
//! symbolically; the text's `alpha = pi` for the left wheel does not give
//! (13).

mod common;

use common::*;
use model_dsl::derive::Labeled;
use model_dsl::sym::normal::is_zero;
use model_dsl::{derive, Expr};

fn phi() -> Expr {
    sym("phi")
}

/// A row of eq. (13) over `[x, y, phi, theta_R, theta_L]`.
fn row(entries: [Expr; 5]) -> Vec<Expr> {
    entries.to_vec()
}

/// Eq. (13): the sliding constraint (6), then (12) for the right and the
/// left wheel.
fn eq_13() -> [(&'static str, Vec<Expr>); 3] {
    let (c, s) = (phi().cos(), phi().sin());
    let (b, r) = (sym("b"), sym("r"));
    let z = Expr::zero;
    [
        ("sliding", row([-s.clone(), c.clone(), z(), z(), z()])),
        (
            "right.rolling",
            row([c.clone(), s.clone(), b.clone(), -r.clone(), z()]),
        ),
        ("left.rolling", row([c, s, -b, z(), -r])),
    ]
}

fn same_row(a: &Labeled, name: &str, want: &[Expr]) -> bool {
    let got = a.row(name).unwrap_or_else(|| panic!("no row {name}"));
    want.iter()
        .enumerate()
        .all(|(j, w)| is_zero(&(got.get(0, j) - w)))
}

#[test]
fn constraint_matrix_is_eq_13() {
    let d = derive(&diff_drive()).unwrap();
    assert_eq!(
        d.coordinates,
        ["x", "y", "phi", "theta_right", "theta_left"]
    );
    let a = &d.constraint_matrix;
    assert_eq!(
        a.rows,
        [
            "right.rolling",
            "right.sliding",
            "left.rolling",
            "left.sliding"
        ]
    );
    assert_eq!(a.cols, d.coordinates);
    let [(_, sliding), right, left] = eq_13();
    assert!(same_row(a, right.0, &right.1), "{:?}", a.matrix);
    assert!(same_row(a, left.0, &left.1), "{:?}", a.matrix);
    // Eq. (6) once in (13), and in A once per wheel.
    assert!(same_row(a, "right.sliding", &sliding));
    assert!(same_row(a, "left.sliding", &sliding));
}

#[test]
fn kinematic_model_is_eq_19() {
    let d = derive(&diff_drive()).unwrap();
    let s = &d.kinematic_model;
    assert_eq!(s.cols, ["theta_right_dot", "theta_left_dot"]);
    assert_eq!(
        s.rows,
        [
            "x_dot",
            "y_dot",
            "phi_dot",
            "theta_right_dot",
            "theta_left_dot"
        ]
    );
    let (r, b) = (sym("r"), sym("b"));
    let two = Expr::int(2);
    let half_r_cos = &(&r * &phi().cos()) / &two;
    let half_r_sin = &(&r * &phi().sin()) / &two;
    let turn = &r / &(&two * &b);
    let eq_19 = [
        [half_r_cos.clone(), half_r_cos],
        [half_r_sin.clone(), half_r_sin],
        [turn.clone(), -turn],
        [Expr::one(), Expr::zero()],
        [Expr::zero(), Expr::one()],
    ];
    for (i, want) in eq_19.iter().enumerate() {
        for (j, w) in want.iter().enumerate() {
            assert!(
                is_zero(&(s.matrix.get(i, j) - w)),
                "S[{i}][{j}] = {}, eq. (19) has {w}",
                s.matrix.get(i, j)
            );
        }
    }
}

#[test]
fn kinematic_model_prints_as_the_paper() {
    let d = derive(&diff_drive()).unwrap();
    let s = &d.kinematic_model;
    let at = |row: &str, col: &str| s.entry(row, col).unwrap().to_string();
    assert_eq!(at("x_dot", "theta_right_dot"), "r*cos(phi)/2");
    assert_eq!(at("y_dot", "theta_left_dot"), "r*sin(phi)/2");
    assert_eq!(at("phi_dot", "theta_right_dot"), "r/(2*b)");
    assert_eq!(at("phi_dot", "theta_left_dot"), "-r/(2*b)");
    assert_eq!(at("theta_right_dot", "theta_right_dot"), "1");
    assert_eq!(at("theta_right_dot", "theta_left_dot"), "0");
}

#[test]
fn mobility_sigma_and_forward_kinematics() {
    let d = derive(&diff_drive()).unwrap();
    assert_eq!(d.mobility.class, (2, 0));
    assert!(d.mobility.campion && d.mobility.note.is_none());
    assert_eq!(d.mobility.degree_of_maneuverability, 2);
    // Eq. (14): Sigma = [[1, 0], [0, 0], [0, 1]] on eta = [v, omega].
    assert_eq!(d.sigma.cols, ["v", "omega"]);
    let want = [[1, 0], [0, 0], [0, 1]];
    for (i, w) in want.iter().enumerate() {
        for (j, &v) in w.iter().enumerate() {
            assert!(is_zero(&(d.sigma.matrix.get(i, j) - &Expr::int(v))));
        }
    }
    // Forward kinematics is the first three rows of eq. (19).
    let f = d.forward_kinematics.as_ref().unwrap();
    assert_eq!(f.rows, ["x_dot", "y_dot", "phi_dot"]);
    for i in 0..3 {
        for j in 0..2 {
            assert!(is_zero(
                &(f.matrix.get(i, j) - d.kinematic_model.matrix.get(i, j))
            ));
        }
    }
    assert!(d.steering_coordination.is_empty() && d.independent_steering.is_empty());
    assert!(
        d.notes
            .iter()
            .any(|n| n == "`J1a*Sigma` is singular when b = 0"),
        "{:?}",
        d.notes
    );
}

#[test]
fn inverse_kinematics_is_eq_18_inverted() {
    let d = derive(&diff_drive()).unwrap();
    let inv = &d.inverse_kinematics;
    assert_eq!(inv.rows, ["theta_right_dot", "theta_left_dot"]);
    assert_eq!(inv.cols, ["x_dot", "y_dot", "phi_dot"]);
    // theta_R_dot = (cos(phi) x_dot + sin(phi) y_dot + b phi_dot) / r.
    let (r, b) = (sym("r"), sym("b"));
    let want = [&phi().cos() / &r, &phi().sin() / &r, &b / &r];
    for (j, w) in want.iter().enumerate() {
        assert!(is_zero(&(inv.matrix.get(0, j) - w)));
    }
    let rr = &d.rolling_rows;
    assert_eq!(rr.rows, ["v_right", "v_left"]);
    assert!(is_zero(&(rr.matrix.get(1, 2) + &b)));
}

#[test]
fn the_printed_alpha_pi_does_not_reproduce_eq_13() {
    let d = derive(&diff_drive_as_printed()).unwrap();
    let a = &d.constraint_matrix;
    let [(_, sliding), _, left] = eq_13();
    assert!(!same_row(a, "left.sliding", &sliding), "{:?}", a.matrix);
    assert!(!same_row(a, left.0, &left.1));
    // Its sliding row is [-1, 0, 0] R(phi)^-1 = [-cos(phi), -sin(phi), 0].
    let want = [
        -phi().cos(),
        -phi().sin(),
        Expr::zero(),
        Expr::zero(),
        Expr::zero(),
    ];
    assert!(same_row(a, "left.sliding", &want));
    // And the robot it describes cannot drive straight: one degree of mobility.
    assert_eq!(d.mobility.class, (1, 0));
}
