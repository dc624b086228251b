//! Internal consistency of each hand-written reference: the constraint
//! matrix annihilates the kinematic model, forward and inverse kinematics
//! invert each other on admissible motions, and entries match closed forms
//! stated by hand.

mod common;

use approx::assert_relative_eq;
use common::Points;
use nalgebra::{Vector1, Vector2, Vector3, Vector4, Vector5, Vector6};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, PI};
use verify::reference::{
    frame::rotation, mecanum4, omni3, paper_diff_drive as paper, tricycle, unicycle,
};

/// Random points per property.
const SAMPLES: usize = 200;
/// Tolerance of identities that hold exactly up to rounding.
const EXACT: f64 = 1e-12;

#[test]
fn paper_constraints_annihilate_eq19() {
    let p = paper::Params::default();
    let mut points = Points::new(1);
    for _ in 0..SAMPLES {
        let q: Vector5<f64> = points.vector(PI);
        let residual = paper::constraint_matrix(&p, &q) * paper::kinematic_model(&p, &q);
        assert!(residual.norm() < EXACT, "A S = {residual} at {q}");
        assert!((paper::eq13(&p, &q) * paper::kinematic_model(&p, &q)).norm() < EXACT);
    }
}

#[test]
fn paper_eq13_is_the_constraint_matrix_without_the_duplicate_sliding_row() {
    let p = paper::Params::default();
    let q = Vector5::new(0.3, -1.0, FRAC_PI_3, 2.0, -4.0);
    let a = paper::constraint_matrix(&p, &q);
    let eq13 = paper::eq13(&p, &q);
    assert_eq!(a.row(1), eq13.row(0));
    assert_eq!(a.row(3), eq13.row(0));
    assert_eq!(a.row(0), eq13.row(1));
    assert_eq!(a.row(2), eq13.row(2));
    // Eq. (13) at phi = 0, written out: rows (6), (12) right, (12) left.
    let at_zero = paper::eq13(&p, &Vector5::zeros());
    let expected = [
        [0.0, 1.0, 0.0, 0.0, 0.0],
        [1.0, 0.0, 0.05, -0.02, 0.0],
        [1.0, 0.0, -0.05, 0.0, -0.02],
    ];
    for (i, row) in expected.iter().enumerate() {
        for (j, &value) in row.iter().enumerate() {
            assert_eq!(at_zero[(i, j)], value, "entry ({i}, {j})");
        }
    }
}

#[test]
fn paper_eq19_entries_match_the_closed_forms() {
    let p = paper::Params::default();
    let q = Vector5::new(0.0, 0.0, FRAC_PI_3, 0.0, 0.0);
    let s = paper::kinematic_model(&p, &q);
    // r cos(pi/3) / 2 = 0.005, r sin(pi/3) / 2 = 0.005 sqrt(3), r / (2b) = 0.2.
    assert_relative_eq!(s[(0, 0)], 0.005, max_relative = EXACT);
    assert_relative_eq!(s[(0, 1)], 0.005, max_relative = EXACT);
    assert_relative_eq!(s[(1, 0)], 0.005 * 3f64.sqrt(), max_relative = EXACT);
    assert_relative_eq!(s[(1, 1)], 0.005 * 3f64.sqrt(), max_relative = EXACT);
    assert_relative_eq!(s[(2, 0)], 0.2, max_relative = EXACT);
    assert_relative_eq!(s[(2, 1)], -0.2, max_relative = EXACT);
    assert_eq!(
        (s[(3, 0)], s[(3, 1)], s[(4, 0)], s[(4, 1)]),
        (1.0, 0.0, 0.0, 1.0)
    );
}

#[test]
fn paper_forward_and_inverse_kinematics_invert_each_other() {
    let p = paper::Params::default();
    let mut points = Points::new(2);
    for _ in 0..SAMPLES {
        let q: Vector5<f64> = points.vector(PI);
        let wheels: Vector2<f64> = points.vector(50.0);
        let xi = paper::forward_kinematics(&p, &q, &wheels);
        assert_relative_eq!(
            paper::inverse_kinematics(&p, &q, &xi),
            wheels,
            epsilon = 1e-9
        );
        // Eq. (19)'s first three rows are the forward kinematics.
        let q_dot = paper::kinematic_model(&p, &q) * wheels;
        assert_relative_eq!(q_dot.fixed_rows::<3>(0).into_owned(), xi, epsilon = EXACT);
        // An admissible motion, R(phi) [v, 0, omega], comes back unchanged.
        let admissible = rotation(q[2])
            * Vector3::new(points.uniform(-1.0, 1.0), 0.0, points.uniform(-5.0, 5.0));
        let back =
            paper::forward_kinematics(&p, &q, &paper::inverse_kinematics(&p, &q, &admissible));
        assert_relative_eq!(back, admissible, epsilon = EXACT);
    }
}

#[test]
fn paper_dynamics_and_friction_follow_eq21_to_eq29() {
    let p = paper::Params::default();
    // Eq. (21), (24): v_dot = (F_R + F_L)/m, omega_dot = b (F_R - F_L)/J.
    let [v_dot, omega_dot] = paper::dynamics(&p, [0.3, 0.1]);
    assert_relative_eq!(v_dot, 0.8, max_relative = EXACT);
    assert_relative_eq!(omega_dot, 20.0, max_relative = EXACT);
    // F_k = F_s = 0.05 * 0.5 * 9.81; the Stribeck term vanishes when mu_s = mu_k.
    let f_k = 0.05 * 0.5 * 9.81;
    assert_relative_eq!(paper::kinetic_force(&p), f_k, max_relative = EXACT);
    assert_relative_eq!(
        paper::sliding_friction(&p, 0.5),
        f_k + 0.05,
        max_relative = EXACT
    );
    assert_relative_eq!(
        paper::sliding_friction(&p, -0.5),
        -f_k - 0.05,
        max_relative = EXACT
    );
    // With mu_s > mu_k, eq. (28) with the sign: F_k + (F_s - F_k) e^{-c_s |v|} + mu_v v.
    let stribeck = paper::Params {
        mu_s: 0.08,
        ..p.clone()
    };
    let f_s = 0.08 * 0.5 * 9.81;
    let expected = -(f_k + (f_s - f_k) * (-20.0f64 * 0.1).exp()) - 0.01;
    assert_relative_eq!(
        paper::sliding_friction(&stribeck, -0.1),
        expected,
        max_relative = EXACT
    );
    // Eq. (27), (29): at rest friction balances the excitation up to F_s.
    assert_eq!(paper::friction(&p, 0.0, 0.1), 0.1);
    assert_eq!(paper::friction(&p, 0.0, -1.0), -f_k);
    assert_eq!(
        paper::friction(&p, 0.2, -1.0),
        paper::sliding_friction(&p, 0.2)
    );
}

#[test]
fn unicycle_model_satisfies_its_constraints() {
    let p = unicycle::Params::default();
    let mut points = Points::new(3);
    for _ in 0..SAMPLES {
        let q: Vector4<f64> = points.vector(PI);
        let residual = unicycle::constraint_matrix(&p, &q) * unicycle::kinematic_model(&p, &q);
        assert!(residual.norm() < EXACT, "A S = {residual} at {q}");
    }
}

#[test]
fn unicycle_forward_kinematics_recovers_the_rolling_part() {
    let p = unicycle::Params::default();
    let mut points = Points::new(4);
    for _ in 0..SAMPLES {
        let q: Vector4<f64> = points.vector(PI);
        let (v, omega) = (points.uniform(-2.0, 2.0), points.uniform(-2.0, 2.0));
        let motion = rotation(q[2]) * Vector3::new(v, 0.0, omega);
        let wheel = unicycle::inverse_kinematics(&p, &q, &motion);
        assert_relative_eq!(wheel[0], v / 0.3, max_relative = 1e-9);
        // The wheel speed carries no turning rate: forward gives phi_dot = 0.
        let straight = rotation(q[2]) * Vector3::new(v, 0.0, 0.0);
        assert_relative_eq!(
            unicycle::forward_kinematics(&p, &q, &wheel),
            straight,
            epsilon = EXACT
        );
        assert_relative_eq!(
            unicycle::forward_kinematics(&p, &q, &Vector1::new(1.0)).norm(),
            0.3,
            max_relative = EXACT
        );
    }
}

/// A random tricycle configuration, its steering angle over the full turn
/// (the front-rim-speed input is regular at every angle).
fn tricycle_point(points: &mut Points) -> tricycle::Coordinates {
    let mut q = points.vector::<7>(PI);
    q[6] = points.uniform(0.0, 2.0 * PI);
    q
}

#[test]
fn tricycle_model_satisfies_its_constraints() {
    let p = tricycle::Params::default();
    let mut points = Points::new(5);
    for _ in 0..SAMPLES {
        let q = tricycle_point(&mut points);
        let residual = tricycle::constraint_matrix(&p, &q) * tricycle::kinematic_model(&p, &q);
        assert!(residual.norm() < EXACT, "A S = {residual} at {q}");
    }
}

#[test]
fn tricycle_rows_are_campions_steered_wheel_rows() {
    // The geometric rows equal conventions' `[sin(a+b), -cos(a+b), -l cos b]`
    // and `[cos(a+b), sin(a+b), l sin b]` for the front wheel (a = 0, l = L).
    let p = tricycle::Params::default();
    let mut points = Points::new(6);
    for _ in 0..SAMPLES {
        let mut q = tricycle_point(&mut points);
        q[2] = 0.0;
        let a = tricycle::constraint_matrix(&p, &q);
        let beta = q[6];
        let rolling = [beta.sin(), -beta.cos(), -0.3 * beta.cos()];
        let sliding = [beta.cos(), beta.sin(), 0.3 * beta.sin()];
        for j in 0..3 {
            assert_relative_eq!(a[(0, j)], rolling[j], epsilon = EXACT);
            assert_relative_eq!(a[(1, j)], sliding[j], epsilon = EXACT);
        }
    }
}

#[test]
fn tricycle_turns_about_the_rear_axle_line() {
    let p = tricycle::Params::default();
    // Straight ahead (beta = pi/2): all three wheels at v/r drive along X.
    let mut q = tricycle::Coordinates::zeros();
    q[6] = FRAC_PI_2;
    let xi = tricycle::forward_kinematics(&p, &q, &Vector3::repeat(0.4 / 0.05));
    assert_relative_eq!(xi, Vector3::new(0.4, 0.0, 0.0), epsilon = EXACT);
    // Front wheel across the robot (delta = pi/2): the robot spins about the
    // rear axle's centre at v_f / L, rear wheels at +-b v_f / (L r).
    q[6] = PI;
    let wheels = tricycle::inverse_kinematics(&p, &q, &Vector3::new(0.0, 0.0, 1.0 / 0.3));
    assert_relative_eq!(
        wheels,
        Vector3::new(1.0, 0.1 / 0.3, -0.1 / 0.3) / 0.05,
        epsilon = 1e-9
    );
    // Any other angle: the turning radius of the axle centre is L / tan(delta).
    for delta in [0.1, 0.5, -0.7, 1.2] {
        q[6] = delta + FRAC_PI_2;
        let xi = tricycle::forward_kinematics(&p, &q, &Vector3::new(1.0, 1.0, 1.0));
        assert_relative_eq!(xi[0] / xi[2], 0.3 / f64::tan(delta), max_relative = 1e-9);
        assert_relative_eq!(xi[1], 0.0, epsilon = EXACT);
    }
}

#[test]
fn tricycle_forward_and_inverse_kinematics_invert_each_other() {
    let p = tricycle::Params::default();
    let mut points = Points::new(7);
    for _ in 0..SAMPLES {
        let q = tricycle_point(&mut points);
        let u = Vector2::new(points.uniform(-1.0, 1.0), points.uniform(-1.0, 1.0));
        let q_dot = tricycle::kinematic_model(&p, &q) * u;
        let admissible = q_dot.fixed_rows::<3>(0).into_owned();
        let wheels = tricycle::inverse_kinematics(&p, &q, &admissible);
        assert_relative_eq!(
            wheels,
            q_dot.fixed_rows::<3>(3).into_owned(),
            epsilon = 1e-9
        );
        assert_relative_eq!(
            tricycle::forward_kinematics(&p, &q, &wheels),
            admissible,
            epsilon = 1e-9
        );
    }
}

#[test]
fn omni3_model_satisfies_its_constraints() {
    let p = omni3::Params::default();
    let mut points = Points::new(8);
    for _ in 0..SAMPLES {
        let q: Vector6<f64> = points.vector(PI);
        let residual = omni3::constraint_matrix(&p, &q) * omni3::kinematic_model(&p, &q);
        assert!(residual.norm() < 1e-11, "A S = {residual} at {q}");
    }
}

#[test]
fn omni3_forward_and_inverse_kinematics_invert_each_other() {
    let p = omni3::Params::default();
    let mut points = Points::new(9);
    for _ in 0..SAMPLES {
        let q: Vector6<f64> = points.vector(PI);
        let xi: Vector3<f64> = points.vector(1.0);
        let wheels = omni3::inverse_kinematics(&p, &q, &xi);
        assert_relative_eq!(
            omni3::forward_kinematics(&p, &q, &wheels),
            xi,
            epsilon = 1e-12
        );
        let u: Vector3<f64> = points.vector(30.0);
        let back = omni3::inverse_kinematics(&p, &q, &omni3::forward_kinematics(&p, &q, &u));
        assert_relative_eq!(back, u, epsilon = 1e-9);
    }
}

#[test]
fn omni3_wheel_speeds_match_hand_stated_motions() {
    let p = omni3::Params::default();
    let q = Vector6::zeros();
    // Spinning at 1 rad/s: every wheel runs at -L / r = -5 rad/s.
    let spin = omni3::inverse_kinematics(&p, &q, &Vector3::new(0.0, 0.0, 1.0));
    assert_relative_eq!(spin, Vector3::repeat(-5.0), epsilon = 1e-12);
    // Along X at 0.3 m/s: wheel one (on the X axis) idles, the others run
    // at +-sqrt(3)/2 * 0.3 / r = +-5 sqrt(3).
    let ahead = omni3::inverse_kinematics(&p, &q, &Vector3::new(0.3, 0.0, 0.0));
    assert_relative_eq!(
        ahead,
        Vector3::new(0.0, 5.0 * 3f64.sqrt(), -5.0 * 3f64.sqrt()),
        epsilon = 1e-12
    );
}

#[test]
fn mecanum4_model_satisfies_its_constraints() {
    let p = mecanum4::Params::default();
    let mut points = Points::new(10);
    for _ in 0..SAMPLES {
        let q = points.vector::<7>(PI);
        let residual = mecanum4::constraint_matrix(&p, &q) * mecanum4::kinematic_model(&p, &q);
        assert!(residual.norm() < 1e-11, "A S = {residual} at {q}");
    }
}

#[test]
fn mecanum4_forward_kinematics_is_the_pseudo_inverse() {
    let p = mecanum4::Params::default();
    let mut points = Points::new(11);
    let h = mecanum4::wheel_map(&p);
    for _ in 0..SAMPLES {
        let q = points.vector::<7>(PI);
        let xi: Vector3<f64> = points.vector(1.0);
        let wheels = mecanum4::inverse_kinematics(&p, &q, &xi);
        assert_relative_eq!(
            mecanum4::forward_kinematics(&p, &q, &wheels),
            xi,
            epsilon = 1e-12
        );
        // For inconsistent wheel speeds the answer solves the normal
        // equations H^T (H xi_L - u) = 0 of the least-squares fit.
        let u: Vector4<f64> = points.vector(20.0);
        let local = rotation(q[2]).transpose() * mecanum4::forward_kinematics(&p, &q, &u);
        assert!((h.transpose() * (h * local - u)).norm() < 1e-9);
    }
}

#[test]
fn mecanum4_wheel_speeds_match_the_textbook_patterns() {
    let p = mecanum4::Params::default();
    let q = mecanum4::Coordinates::zeros();
    // Strafing left at 0.1 m/s: front left and rear right back, the others
    // forward, all at 0.1 / r = 2 rad/s.
    let left = mecanum4::inverse_kinematics(&p, &q, &Vector3::new(0.0, 0.1, 0.0));
    assert_relative_eq!(left, Vector4::new(-2.0, 2.0, 2.0, -2.0), epsilon = 1e-12);
    // Spinning at 1 rad/s: left wheels back, right wheels forward at (l + w) / r = 8.
    let spin = mecanum4::inverse_kinematics(&p, &q, &Vector3::new(0.0, 0.0, 1.0));
    assert_relative_eq!(spin, Vector4::new(-8.0, 8.0, -8.0, 8.0), epsilon = 1e-12);
}
