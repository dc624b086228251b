//! `robot!` expands to a module with the same kinematics as the model file:
//! the paper's eq. (19) at a point, checked against its closed form.

codegen_macros::robot! {
    robot PaperDiffDrive {
        params { r = 0.02, b = 0.05 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
            left: fixed { alpha = pi/2, beta = 0, l = b, radius = r },
        }
    }
}

use paper_diff_drive::{
    constraint_residual, forward_kinematics, inverse_kinematics, kinematic_model, Params, NQ,
};

#[test]
fn eq_19_at_a_point() {
    let p = Params::default();
    assert_eq!((p.r, p.b), (0.02, 0.05));
    let phi: f64 = 0.3;
    let q = [1.0, 2.0, phi, 0.0, 0.0];
    let (wr, wl) = (40.0, 10.0);
    // eq. (19): x_dot = r/2 cos(phi) (wr + wl), y_dot = r/2 sin(phi) (wr + wl),
    // phi_dot = r/(2b) (wr - wl).
    let xi = forward_kinematics(&p, &q, &[wr, wl]);
    let expected = [0.01 * phi.cos() * 50.0, 0.01 * phi.sin() * 50.0, 0.2 * 30.0];
    for (a, b) in xi.iter().zip(expected) {
        assert!((a - b).abs() < 1e-12, "{xi:?} != {expected:?}");
    }
    let rates = inverse_kinematics(&p, &q, &xi);
    assert!((rates[0] - wr).abs() < 1e-9 && (rates[1] - wl).abs() < 1e-9);
    let q_dot: [f64; NQ] = kinematic_model(&p, &q, &[wr, wl]);
    assert!(constraint_residual(&p, &q, &q_dot)
        .iter()
        .all(|r| r.abs() < 1e-12));
}
