//! Every test robot's Campion class, coordination, notes and errors, and
//! `A(q) S(q) = 0` at random states (coordinated angles solved numerically).

mod common;

use common::*;
use model_dsl::derive;
use model_dsl::sym::normal::is_zero;
use std::collections::BTreeMap;

#[test]
fn classes_match_campion() {
    for (m, class) in movable() {
        let d = derive(&m).unwrap_or_else(|e| panic!("{}: {e}", m.name));
        assert_eq!(d.mobility.class, class, "{}", m.name);
        assert_eq!(
            d.mobility.degree_of_maneuverability,
            class.0 + class.1,
            "{}",
            m.name
        );
        assert_eq!(d.mobility.campion, class != (1, 0), "{}", m.name);
    }
}

#[test]
fn a_times_s_vanishes_at_random_states() {
    for (m, _) in movable() {
        let d = derive(&m).unwrap();
        let mut checked = 0;
        for seed in 0..20 {
            if let Some(env) = point(&m, &d, seed) {
                assert_a_s_zero(&d, &env);
                checked += 1;
            }
        }
        assert!(
            checked >= 10,
            "{}: only {checked} admissible points",
            m.name
        );
    }
}

#[test]
fn castor_adds_its_angle_and_follows_the_motion() {
    let d = derive(&diff_drive_with_castor()).unwrap();
    assert_eq!(
        d.coordinates,
        [
            "x",
            "y",
            "phi",
            "theta_right",
            "theta_left",
            "theta_rear",
            "beta_rear"
        ]
    );
    assert_eq!(
        d.constraint_matrix.rows,
        [
            "right.rolling",
            "right.sliding",
            "left.rolling",
            "left.sliding",
            "rear.rolling",
            "rear.sliding"
        ]
    );
    assert_eq!(
        d.constraint_matrix
            .entry("rear.sliding", "beta_rear")
            .unwrap()
            .to_string(),
        "d"
    );
    assert_eq!(
        d.kinematic_model.cols,
        ["theta_right_dot", "theta_left_dot"]
    );
    assert_eq!(
        d.inverse_kinematics.rows,
        [
            "theta_right_dot",
            "theta_left_dot",
            "theta_rear_dot",
            "beta_rear_dot"
        ]
    );
    // The castor does not change the chassis: the same eq. (19) rows.
    let plain = derive(&diff_drive()).unwrap();
    for i in 0..3 {
        for j in 0..2 {
            assert!(is_zero(
                &(d.kinematic_model.matrix.get(i, j) - plain.kinematic_model.matrix.get(i, j))
            ));
        }
    }
}

#[test]
fn unicycle_is_driven_by_its_wheel_and_turned_by_eta() {
    let d = derive(&unicycle()).unwrap();
    assert_eq!(d.sigma.cols, ["v", "omega"]);
    // One actuated wheel for two degrees of mobility: S is in eta.
    assert_eq!(d.kinematic_model.cols, ["eta_1", "eta_2"]);
    assert!(d.forward_kinematics.is_none());
    assert!(
        d.notes.iter().any(|n| n.contains("no forward kinematics")),
        "{:?}",
        d.notes
    );
}

#[test]
fn tricycle_steers_with_its_front_wheel() {
    let d = derive(&tricycle()).unwrap();
    assert_eq!(d.independent_steering, ["beta_front"]);
    assert_eq!(d.kinematic_model.cols, ["eta_1", "beta_front_dot"]);
    assert!(d.steering_coordination.is_empty());
    assert!(d.forward_kinematics.is_none());
    let row = d.kinematic_model.row("beta_front_dot").unwrap();
    assert!(is_zero(row.get(0, 0)) && is_zero(&(row.get(0, 1) - &model_dsl::Expr::one())));
}

#[test]
fn two_steered_wheels_are_both_independent() {
    let d = derive(&two_steered()).unwrap();
    assert_eq!(d.independent_steering, ["beta_front", "beta_back"]);
    assert_eq!(
        d.kinematic_model.cols,
        ["eta_1", "beta_front_dot", "beta_back_dot"]
    );
}

/// The shipped two-steered robot's turning rate is the sine of its steering
/// angles' difference: the angle-difference rule finds it in the entry's own
/// e-graph, after the e-graph shared by all entries reached its node bound.
#[test]
fn two_steered_turning_rate_is_a_sine_of_the_angle_difference() {
    let source = include_str!("../../models/two_steered.chassis");
    let d = derive(&model_dsl::parse_str(source).unwrap()).unwrap();
    let phi_dot = d.kinematic_model.entry("phi_dot", "eta_1").unwrap();
    assert_eq!(phi_dot.to_string(), "sin(beta_front - beta_rear)");
}

#[test]
fn omni_and_mecanum_are_driven_by_their_wheels() {
    for m in [omni(), mecanum()] {
        let d = derive(&m).unwrap();
        assert_eq!(d.sigma.cols, ["v", "v_y", "omega"], "{}", m.name);
        assert!(d.c1_star.rows.is_empty());
        let f = d.forward_kinematics.as_ref().unwrap();
        assert_eq!(f.cols.len(), m.wheels.len());
        let inputs: Vec<String> = m
            .wheels
            .iter()
            .map(|w| format!("theta_{}_dot", w.name))
            .collect();
        if m.wheels.len() == 3 {
            assert_eq!(d.kinematic_model.cols, inputs);
        } else {
            assert_eq!(d.kinematic_model.cols, ["eta_1", "eta_2", "eta_3"]);
        }
    }
}

#[test]
fn car_front_wheels_must_satisfy_ackermann() {
    let m = car();
    let d = derive(&m).unwrap();
    assert_eq!(d.independent_steering, ["beta_front_left"]);
    assert_eq!(d.steering_coordination.len(), 1);
    let cond = &d.steering_coordination[0];
    assert!(cond.mentions("beta_front_left") && cond.mentions("beta_front_right"));
    // The front wheels sit at (w, +-w), w = lf/sqrt(2); the rear axle is the
    // line x = 0. A wheel's axle runs through it along its sliding row's
    // direction alpha + beta, so it meets x = 0 at y = y_w - w tan(alpha + beta).
    // Ackermann: both front axles meet the rear axle in the same point.
    let values = m.values(&BTreeMap::new()).unwrap();
    let left = 0.3_f64;
    let solved = root(|br| {
        let mut e = values.clone();
        e.insert("beta_front_left".into(), left);
        e.insert("beta_front_right".into(), br);
        cond.eval_map(&e).unwrap()
    })
    .unwrap();
    let q = std::f64::consts::FRAC_PI_4;
    let w = values["lf"] / 2f64.sqrt();
    let yl = w - w * (q + left).tan();
    let yr = -w - w * (-q + solved).tan();
    assert!((yl - yr).abs() < 1e-9, "{yl} {yr}");
    assert!(d.notes.iter().any(|n| n.contains("must be coordinated")));
}

#[test]
fn skid_steer_derives_as_class_1_0_with_a_note() {
    let d = derive(&skid_steer()).unwrap();
    assert_eq!(d.mobility.class, (1, 0));
    assert!(!d.mobility.campion);
    let note = d.mobility.note.as_deref().unwrap();
    assert_eq!(
        note,
        "class (1,0) is outside Campion's five classes: the sliding constraints of wheels \
         `front_left`, `back_left`, `back_right` and `front_right` leave 1 degree of mobility"
    );
    assert!(d.notes.iter().any(|n| n == note));
    assert_eq!(d.kinematic_model.cols, ["eta_1"]);
    assert_eq!(d.sigma.cols, ["v"]);
}

#[test]
fn locked_robot_is_an_error_naming_its_wheels() {
    let err = derive(&locked()).unwrap_err();
    assert_eq!(
        err.to_string(),
        "robot `Locked` has no admissible motion: the sliding constraints of wheels `a`, `b` \
         and `c` lock the chassis"
    );
}

#[test]
fn bad_wheels_are_reported_together() {
    let mut m = diff_drive_with_castor();
    m.wheels[0].radius = model_dsl::Expr::zero();
    if let model_dsl::model::WheelKind::Castor { d } = &mut m.wheels[2].kind {
        *d = model_dsl::Expr::zero();
    }
    let err = derive(&m).unwrap_err();
    let messages: Vec<String> = err.into_iter().map(|e| e.to_string()).collect();
    assert_eq!(
        messages,
        [
            "wheel `right` has radius 0; give it a positive `radius`",
            "castor `rear` has offset `d = 0`, which leaves its steering rate undetermined; give \
             it a non-zero `d` or make it `steered`"
        ]
    );
}

/// Gives each wheel the span of its name in `source`, as the parser would.
fn with_spans(mut m: model_dsl::Model, source: &str) -> model_dsl::Model {
    let tokens: proc_macro2::TokenStream = source.parse().unwrap();
    for t in tokens {
        if let proc_macro2::TokenTree::Ident(id) = t {
            if let Some(w) = m.wheels.iter_mut().find(|w| id == w.name) {
                w.span = id.span();
            }
        }
    }
    m
}

#[test]
fn errors_point_at_the_wheels_at_fault() {
    let m = with_spans(locked(), "wheels\n  a fixed\n  b fixed\n  c fixed\n");
    let err: model_dsl::Error = derive(&m).unwrap_err().into();
    assert_eq!((err.first().line, err.first().column), (2, 3));
    let mut m = with_spans(diff_drive(), "wheels\n  right fixed\n    left fixed\n");
    m.wheels[1].radius = model_dsl::Expr::zero();
    let err: model_dsl::Error = derive(&m).unwrap_err().into();
    assert_eq!((err.first().line, err.first().column), (3, 5));
    assert_eq!(
        err.message(),
        "wheel `left` has radius 0; give it a positive `radius`"
    );
}
