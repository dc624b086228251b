//! `robot!` of a robot with dynamics expands to its step too, which runs
//! the `chassis_sim` algorithm: pushed from rest by more than the breakaway
//! force, the paper's robot follows eq. (21) with eq. (28).

codegen_macros::robot! {
    robot Pushed {
        params { r = 0.02, b = 0.05, m = 0.5, J = 5e-4, g = 9.81 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
            left: fixed { alpha = pi/2, beta = 0, l = b, radius = r },
        }
        body { mass = m, inertia = J }
        friction { mu_k = 0.05, mu_s = 0.05, mu_v = 0.1, c_s = 20, normal = m * g }
    }
}

use pushed::{initial_state, step, Input, Params};

#[test]
fn a_push_above_breakaway_follows_eq_21() {
    let p = Params::default();
    let f = 0.3;
    let input = Input::Forces {
        start: [f; 2],
        end: [f; 2],
    };
    let mut s = initial_state(&p, [0.0; 3], [0.0; 2], &input);
    assert_eq!(s.stuck, [false, false], "0.3 N is above F_s = 0.245 N");
    for _ in 0..1000 {
        step(&p, &mut s, &input, 1e-3).expect("the step succeeds");
    }
    // m v_dot = 2 (F - F_k - mu_v v): v(t) = (F - F_k)/mu_v (1 - exp(-2 mu_v t/m)).
    let (f_k, mu_v) = (0.05 * p.m * p.g, 0.1);
    let v = (f - f_k) / mu_v * (1.0 - (-2.0 * mu_v * 1.0 / p.m).exp());
    assert!((s.eta[0] - v).abs() < 1e-9, "{} against {v}", s.eta[0]);
    assert_eq!(s.eta[1], 0.0, "equal pushes do not turn it");
}
