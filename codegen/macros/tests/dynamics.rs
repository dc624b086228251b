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

codegen_macros::robot! {
    // A car whose right front wheel sits `c` from the rear axle's midpoint:
    // `c` moves it along its ray, which changes the Ackermann condition (a
    // uniform scale of the car, `w`, would not).
    robot Stretched {
        params { r = 0.05, w = 0.1, c = 2*w, m = 1, J = 0.02 }
        wheels {
            rear_right: fixed { alpha = -pi/2, beta = pi, l = w, radius = r },
            rear_left: fixed { alpha = pi/2, beta = 0, l = w, radius = r },
            front_right: steered { alpha = -pi/6, l = c, radius = r, actuated = false },
            front_left: steered { alpha = pi/6, l = 2*w, radius = r, actuated = false },
        }
        body { mass = m, inertia = J }
    }
}

/// A held step leaves its angles in `State::settled` with their sines and
/// cosines, which the next step takes instead of again. They do not let it
/// skip the coordination: carried to parameters with another Ackermann
/// condition, the next step moves the coordinated wheel onto that one.
#[test]
fn settled_angles_carried_to_other_parameters_are_coordinated_again() {
    use stretched::{coordination, Angles, Input, Params, Steering};
    let p = Params::default();
    // 0.2 rad to the left of straight ahead (`pi/2 - alpha`).
    let beta = std::f64::consts::FRAC_PI_2 + std::f64::consts::FRAC_PI_6 - 0.2;
    let input = Input::Forces {
        start: [0.1; 2],
        end: [0.1; 2],
        steering: Steering {
            start: [beta],
            end: [beta],
        },
    };
    let mut s = stretched::initial_state(&p, [0.0; 3], [0.0], &input);
    for _ in 0..10 {
        stretched::step(&p, &mut s, &input, 1e-3).expect("the step succeeds");
    }
    let settled = s.settled.expect("a held step settles its angles");
    assert_eq!(settled.value, s.angles);
    let residual = |p: &Params, angles: [f64; 2]| {
        let [g, _] = coordination(p, &Angles::new(angles));
        g.iter().fold(0.0f64, |m, g| m.max(g.abs()))
    };
    assert!(residual(&p, s.angles) < 1e-12);
    let q = Params { c: 0.25, ..p };
    assert!(
        residual(&q, s.angles) > 1e-3,
        "the condition moves with `c`"
    );
    stretched::step(&q, &mut s, &input, 1e-3).expect("the step succeeds");
    assert!(
        residual(&q, s.angles) < 1e-12,
        "coordinated again: {:e}",
        residual(&q, s.angles)
    );
}

/// Issue 29: `robot!` of a steered robot emits its slipping-mode Jacobians
/// with the angle states and the steering rate in the arguments. With no
/// friction the accelerations are linear in the forces, so `B`'s force
/// columns are the emitted `acceleration`'s differences, and the steering
/// angle's row is the steering rate's unit row.
#[test]
fn the_stretched_cars_dynamics_jacobians_are_its_accelerations_slopes() {
    use stretched::{acceleration, coordination_start, dynamics_jacobians, Angles, Params};
    let p = Params::default();
    let mut angles = coordination_start(&p, &[2.3, 0.0]);
    // Newton's method onto the Ackermann condition, as the step starts it.
    for _ in 0..20 {
        let [g, slope] = stretched::coordination(&p, &Angles::new(angles));
        angles[1] -= g[1] / slope[1];
    }
    let (pose, eta, steering) = ([0.1, -0.2, 0.4], [-1.3], [0.7]);
    let (a, b) = dynamics_jacobians(&p, &pose, &eta, &angles, &[0.2, -0.1], &steering)
        .expect("without friction the mode holds everywhere");
    assert_eq!(b[4], [0.0, 0.0, 1.0]);
    assert_eq!(a[4], [0.0; 5]);
    let at = Angles::new(angles);
    let slots = [steering[0], 0.0];
    let base = acceleration(&p, &eta, &[0.0, 0.0], &at, &slots)[0];
    for (i, unit) in [[1.0, 0.0], [0.0, 1.0]].iter().enumerate() {
        let slope = acceleration(&p, &eta, unit, &at, &slots)[0] - base;
        assert!(
            (b[3][i] - slope).abs() < 1e-12,
            "{} against {slope}",
            b[3][i]
        );
    }
}
