//! Closed-form physics of the simulator on hand-written plants: coast-down
//! under friction, stiction holding and breaking away, a pivot about a
//! stuck wheel, free circles, and the paper's open- and closed-loop
//! experiments (section 3).

mod sim_support;

use model_dsl::model::LoopKind;
use model_dsl::sim::{
    simulate, Drive, EventKind, InitialState, InitialVelocity, Integrator, PiConfig, Scenario,
    SimConfig, Trajectory,
};
use sim_support::*;

fn tight(duration: f64, dt: f64) -> SimConfig {
    SimConfig {
        duration,
        dt,
        integrator: Integrator::DormandPrince {
            rtol: 1e-11,
            atol: 1e-13,
        },
        locate_events: true,
    }
}

fn run(drive: Drive, friction: bool, velocity: InitialVelocity, config: &SimConfig) -> Trajectory {
    let law = paper_friction();
    let scenario = Scenario {
        drive,
        friction: friction.then(|| vec![law, law]),
        initial: InitialState {
            pose: [0.0; 3],
            velocity,
        },
        angles: Default::default(),
    };
    simulate(&paper_robot(), &scenario, config).expect("simulation runs")
}

fn constant(right: f64, left: f64) -> Drive {
    Drive::OpenLoop(vec![vec![(0.0, right)], vec![(0.0, left)]])
}

/// The paper's open-loop excitation (section 3.1): a trapezoid rising from
/// 0 at t = 0 to 0.5 N at t = 0.2 s on the right wheel (0.45 N, 10 % less,
/// on the left), held until t = 1.3 s, back to 0 at t = 1.5 s.
fn trapezoid() -> Drive {
    let wheel = |peak: f64| vec![(0.0, 0.0), (0.2, peak), (1.3, peak), (1.5, 0.0)];
    Drive::OpenLoop(vec![wheel(0.5), wheel(0.45)])
}

/// Straight coast-down from `v0` with Coulomb + viscous friction
/// (`mu_s = mu_k`, so the Stribeck term vanishes). By symmetry `omega = 0`
/// and each wheel carries half the mass: `m/2 v_dot = -(F_k + mu_v v)`, so
/// `v(t) = (v0 + F_k/mu_v) exp(-2 mu_v t/m) - F_k/mu_v`, which stops at
/// `t* = m/(2 mu_v) ln(1 + mu_v v0/F_k)` after
/// `x* = int_0^t* v = m v0/(2 mu_v) - F_k t*/mu_v`.
#[test]
fn coast_down_stops_at_the_closed_form_time_and_distance() {
    let v0 = 0.5;
    let law = paper_friction();
    let (f_k, mu_v) = (law.f_k(), law.mu_v);
    let t_stop = M / (2.0 * mu_v) * (1.0 + mu_v * v0 / f_k).ln();
    let x_stop = M * v0 / (2.0 * mu_v) - f_k * t_stop / mu_v;
    let traj = run(
        constant(0.0, 0.0),
        true,
        InitialVelocity::Eta(vec![v0, 0.0]),
        &tight(2.0, 1e-2),
    );
    let sticks: Vec<_> = traj.events.iter().collect();
    assert_eq!(sticks.len(), 2, "{sticks:?}");
    for e in &sticks {
        assert_eq!(e.kind, EventKind::Stick);
        assert!((e.t - t_stop).abs() < 1e-9, "stick at {} vs {t_stop}", e.t);
    }
    let halfway = &traj.samples[20];
    let v_half = (v0 + f_k / mu_v) * (-2.0 * mu_v * halfway.t / M).exp() - f_k / mu_v;
    assert!((halfway.eta[0] - v_half).abs() < 1e-9);
    let stopped: Vec<_> = traj.samples.iter().filter(|s| s.t > t_stop).collect();
    assert!(stopped.len() > 100);
    for s in &stopped {
        assert_eq!(
            s.pose, stopped[0].pose,
            "the pose must not drift at t = {}",
            s.t
        );
        assert_eq!(s.stuck, vec![true, true]);
        assert_eq!(s.eta, vec![0.0, 0.0]);
        assert_eq!(s.rim_speed, vec![0.0, 0.0]);
        assert_eq!(s.friction, vec![0.0, 0.0]);
    }
    assert!((stopped[0].pose[0] - x_stop).abs() < 1e-9);
    assert_eq!(stopped[0].pose[1], 0.0);
    assert_eq!(stopped[0].pose[2], 0.0);
}

/// Both wheels pushed by `F` from rest. Below breakaway (`F < F_s`) static
/// friction takes `F_fr = F` (eq. 27) and nothing moves, exactly. Just
/// above, each wheel slides at once: `m/2 v_dot = F - F_k - mu_v v`, so
/// `v(t) = (F - F_k)/mu_v (1 - exp(-2 mu_v t/m))`.
#[test]
fn stiction_holds_below_breakaway_and_releases_above() {
    let law = paper_friction();
    let f_s = law.f_s();
    let config = tight(1.0, 1e-2);
    let held = run(
        constant(0.98 * f_s, 0.98 * f_s),
        true,
        InitialVelocity::Rest,
        &config,
    );
    assert!(held.events.is_empty(), "{:?}", held.events);
    for s in &held.samples {
        assert_eq!(s.pose, [0.0; 3]);
        assert_eq!(s.eta, vec![0.0, 0.0]);
        assert_eq!(s.stuck, vec![true, true]);
        assert_eq!(s.friction, vec![0.98 * f_s, 0.98 * f_s]);
    }
    let f = 1.02 * f_s;
    let moving = run(constant(f, f), true, InitialVelocity::Rest, &config);
    assert_eq!(moving.samples[0].stuck, vec![false, false]);
    for s in &moving.samples[1..] {
        let v = (f - law.f_k()) / law.mu_v * (1.0 - (-2.0 * law.mu_v * s.t / M).exp());
        assert!(s.pose[0] > 0.0);
        assert!(
            (s.eta[0] - v).abs() < 1e-10,
            "v({}) = {} vs {v}",
            s.t,
            s.eta[0]
        );
        assert_eq!(s.stuck, vec![false, false]);
    }
}

/// A robot rolling backwards against a forward force at or just below
/// breakaway: force and friction both decelerate it, each wheel sticks when
/// its rim speed reaches 0, and the stuck wheel needs exactly the applied
/// force, `<= F_s`, so it stays stuck. Exactly one stick event per wheel and
/// nothing after it: the stick and breakaway conditions must not re-trigger
/// each other at the boundary (the failure of OpenModelica PR #16022, two
/// zero crossings firing 1e-12 s apart so a stuck element never settles).
#[test]
fn a_wheel_stopped_at_the_breakaway_force_sticks_once_and_stays() {
    let f_s = paper_friction().f_s();
    for f in [0.98 * f_s, f_s] {
        let traj = run(
            constant(f, f),
            true,
            InitialVelocity::Eta(vec![-0.2, 0.0]),
            &tight(2.0, 1e-2),
        );
        let kinds: Vec<EventKind> = traj.events.iter().map(|e| e.kind).collect();
        assert_eq!(kinds, [EventKind::Stick, EventKind::Stick], "F = {f}");
        let t_stick = traj.events[1].t;
        let last = traj.samples.last().unwrap();
        for s in traj.samples.iter().filter(|s| s.t > t_stick) {
            assert_eq!(s.pose, last.pose, "moved at t = {}", s.t);
            assert_eq!(s.eta, vec![0.0, 0.0]);
            assert_eq!(s.friction, vec![f, f]);
        }
    }
}

/// The right wheel driven by `F_R`, the left one unpowered and held by
/// stiction: the robot pivots about the left wheel's contact point, at
/// distance `b` from the centre, so `v = b omega`. Kinetic energy
/// `m v^2/2 + J omega^2/2 = (J + m b^2) omega^2/2`; the right wheel's net
/// force `F_R' = F_R - F_k - mu_v v_R` acts at `2 b` from the pivot
/// (`v_R = 2 b omega`), a generalised force `2 b F_R'`. Hence
/// `(J + m b^2) omega_dot = 2 b (F_R - F_k - 4 b^2 mu_v omega / (2 b))`, i.e.
/// `omega(t) = omega_inf (1 - exp(-t/T))` with
/// `omega_inf = (F_R - F_k)/(2 b mu_v)` and `T = (J + m b^2)/(4 b^2 mu_v)`,
/// starting with `omega_dot(0) = 2 b (F_R - F_s)/(J + m b^2)`. The left
/// wheel needs `F_fr,L = F_R' (J - m b^2)/(J + m b^2)`, within `F_s` here.
#[test]
fn a_wheel_held_by_stiction_is_a_pivot() {
    let law = paper_friction();
    let f_r = 0.3;
    let omega_inf = (f_r - law.f_k()) / (2.0 * B * law.mu_v);
    let tau = (J + M * B * B) / (4.0 * B * B * law.mu_v);
    let traj = run(
        constant(f_r, 0.0),
        true,
        InitialVelocity::Rest,
        &tight(2.0, 1e-2),
    );
    assert!(traj.events.is_empty(), "{:?}", traj.events);
    assert_eq!(traj.samples[0].stuck, vec![false, true]);
    for s in &traj.samples {
        let omega = omega_inf * (1.0 - (-s.t / tau).exp());
        assert!(
            (s.eta[1] - omega).abs() < 1e-9,
            "omega({}) = {} vs {omega}",
            s.t,
            s.eta[1]
        );
        assert!((s.eta[0] - B * s.eta[1]).abs() < 1e-15);
        assert_eq!(s.rim_speed[1], 0.0);
        assert_eq!(s.wheel_angle[1], 0.0);
        assert_eq!(s.stuck, vec![false, true]);
        let [x, y, phi] = s.pose;
        let pivot = (x - B * phi.sin(), y + B * phi.cos());
        assert!(
            (pivot.0).abs() < 1e-12 && (pivot.1 - B).abs() < 1e-12,
            "{pivot:?}"
        );
        let net = f_r - law.sliding(s.rim_speed[0].max(f64::MIN_POSITIVE));
        let hold = net * (J - M * B * B) / (J + M * B * B);
        assert!((s.friction[1] - hold).abs() < 1e-9);
    }
    let s1 = &traj.samples[1];
    let accel0 = 2.0 * B * (f_r - law.f_s()) / (J + M * B * B);
    assert!((s1.eta[1] / s1.t - accel0).abs() < 0.01 * accel0);
}

/// No friction, no force: `v` and `omega` stay constant and the robot
/// runs the circle of radius `R = v/omega` through the origin,
/// `x = R sin(omega t)`, `y = R (1 - cos(omega t))`.
#[test]
fn free_motion_is_a_circle() {
    let (v, omega) = (0.5, 0.5);
    let radius = v / omega;
    for config in [
        tight(4.0, 0.05),
        SimConfig {
            integrator: Integrator::Rk4 { step: 1e-3 },
            ..tight(4.0, 0.05)
        },
    ] {
        let traj = run(
            constant(0.0, 0.0),
            false,
            InitialVelocity::Eta(vec![v, omega]),
            &config,
        );
        assert_eq!(traj.samples.len(), 81);
        for s in &traj.samples {
            let [x, y, phi] = s.pose;
            assert_eq!(s.eta, vec![v, omega]);
            assert!((x - radius * (omega * s.t).sin()).abs() < 1e-10);
            assert!((y - radius * (1.0 - (omega * s.t).cos())).abs() < 1e-10);
            assert!((phi - omega * s.t).abs() < 1e-12);
            let rim_r = v + B * omega;
            assert!((s.wheel_angle[0] - rim_r / R * s.t).abs() < 1e-9);
        }
    }
}

/// The omni robot's bias `omega x m v` makes the robot-frame velocity turn
/// while the world-frame one stays fixed: with no force a spinning robot
/// translates along a straight line, `x = vx0 t`, `y = 0`, `phi = omega t`,
/// and its kinetic energy is conserved.
#[test]
fn omni_bias_keeps_the_world_velocity() {
    let plant = omni(3);
    let (vx, omega) = (0.4, 2.0);
    let scenario = Scenario {
        drive: Drive::OpenLoop(vec![Vec::new(); 3]),
        friction: None,
        initial: InitialState {
            pose: [0.0; 3],
            velocity: InitialVelocity::Eta(vec![vx, 0.0, omega]),
        },
        angles: Default::default(),
    };
    let traj = simulate(&plant, &scenario, &tight(3.0, 0.1)).unwrap();
    for s in &traj.samples {
        let [x, y, phi] = s.pose;
        assert!((x - vx * s.t).abs() < 1e-9, "x({}) = {x}", s.t);
        assert!(y.abs() < 1e-9);
        assert!((phi - omega * s.t).abs() < 1e-12);
        let speed = s.eta[0].hypot(s.eta[1]);
        assert!((speed - vx).abs() < 1e-10);
        let (c, sn) = (phi.cos(), phi.sin());
        assert!((c * s.eta[0] - sn * s.eta[1] - vx).abs() < 1e-9);
    }
}

/// Omni robots with friction coast to a stop and stay exactly there, with
/// three wheels (stuck rows independent) and four or six (the stuck rows
/// are redundant for three mobility coordinates: the holding forces come
/// from least squares and nothing moves). Six wheels take the simulator's
/// largest capacity.
#[test]
fn omni_coast_down_stops_for_good() {
    for wheels in [3, 4, 6] {
        let plant = omni(wheels);
        let law = model_dsl::sim::FrictionLaw {
            normal: OMNI_MASS * G / wheels as f64,
            ..paper_friction()
        };
        let scenario = Scenario {
            drive: Drive::OpenLoop(vec![Vec::new(); wheels]),
            friction: Some(vec![law; wheels]),
            initial: InitialState {
                pose: [0.0; 3],
                velocity: InitialVelocity::Eta(vec![0.3, -0.2, 1.0]),
            },
            angles: Default::default(),
        };
        let traj = simulate(&plant, &scenario, &tight(3.0, 0.01)).unwrap();
        let last = traj.samples.last().unwrap();
        assert_eq!(last.stuck, vec![true; wheels]);
        let stopped = traj
            .samples
            .iter()
            .position(|s| s.stuck.iter().all(|&b| b))
            .unwrap();
        for s in &traj.samples[stopped..] {
            assert_eq!(s.pose, last.pose);
            assert_eq!(s.eta, vec![0.0; 3]);
        }
        let sticks = traj.events.iter().filter(|e| e.kind == EventKind::Stick);
        assert!(sticks.count() >= wheels);
    }
}

/// Paper Fig. 7: without friction the robot keeps circling after the force
/// falls to zero at t = 1.5 s (constant `v`, `omega`); with friction it
/// stops and stays stopped.
#[test]
fn open_loop_experiment_circles_without_friction_and_stops_with_it() {
    let config = tight(5.0, 0.01);
    let free = run(trapezoid(), false, InitialVelocity::Rest, &config);
    let after: Vec<_> = free.samples.iter().filter(|s| s.t >= 1.5).collect();
    let (v, omega) = (after[0].eta[0], after[0].eta[1]);
    assert!(v > 0.1 && omega > 0.1);
    // During the ramps the impulses are 0.95 N * 1.3 s over m and
    // b * 0.05 N * 1.3 s over J (trapezoid area 1.3 s): v = 2.47, omega = 6.5.
    assert!((v - 0.95 * 1.3 / M).abs() < 1e-9);
    assert!((omega - B * 0.05 * 1.3 / J).abs() < 1e-9);
    for s in &after {
        assert_eq!(s.eta, vec![v, omega]);
        let (cx, cy) = (
            after[0].pose[0] - v / omega * after[0].pose[2].sin(),
            after[0].pose[1] + v / omega * after[0].pose[2].cos(),
        );
        let dist = (s.pose[0] - cx).hypot(s.pose[1] - cy);
        assert!((dist - v / omega).abs() < 1e-9);
    }
    let braked = run(trapezoid(), true, InitialVelocity::Rest, &config);
    let last = braked.samples.last().unwrap();
    assert_eq!(last.stuck, vec![true, true]);
    assert_eq!(last.eta, vec![0.0, 0.0]);
    let stop = braked
        .samples
        .iter()
        .position(|s| s.t > 1.5 && s.stuck == [true, true])
        .unwrap();
    assert!(braked.samples[stop..].iter().all(|s| s.pose == last.pose));
    let kinds: Vec<_> = braked.events.iter().map(|e| (e.kind, e.index)).collect();
    assert_eq!(
        kinds,
        vec![
            (EventKind::Breakaway, 0),
            (EventKind::Breakaway, 1),
            (EventKind::Stick, 1),
            (EventKind::Stick, 0)
        ]
    );
    // The right wheel breaks away when its ramp `0.5 N t / 0.2 s` reaches
    // `F_s` (both wheels stuck, each holds its own force).
    assert!((braked.events[0].t - 0.2 * paper_friction().f_s() / 0.5).abs() < 1e-12);
}

fn closed_loop(limit: f64) -> Drive {
    Drive::ClosedLoop {
        setpoint: vec![0.5, 0.5],
        controller: PiConfig {
            loop_kind: LoopKind::Body,
            kp: vec![10.0, 0.01],
            ki: vec![50.0, 0.05],
            force_limit: limit,
        },
    }
}

/// The body loop allocates `[F, tau] = [kp_v e_v, kp_w e_w]` to the wheels
/// by least squares: `F_R = F/2 + tau/(2b)`, `F_L = F/2 - tau/(2b)`; at
/// t = 0 from rest `e = [0.5, 0.5]`, `F = 5`, `tau = 0.005`.
#[test]
fn body_loop_allocates_force_and_torque_to_the_wheels() {
    let traj = run(
        closed_loop(f64::INFINITY),
        false,
        InitialVelocity::Rest,
        &tight(0.0, 0.1),
    );
    let s = &traj.samples[0];
    let (f, tau) = (10.0 * 0.5, 0.01 * 0.5);
    assert!((s.force[0] - (f / 2.0 + tau / (2.0 * B))).abs() < 1e-12);
    assert!((s.force[1] - (f / 2.0 - tau / (2.0 * B))).abs() < 1e-12);
    let saturated = run(
        closed_loop(1.0),
        false,
        InitialVelocity::Rest,
        &tight(0.0, 0.1),
    );
    assert_eq!(saturated.samples[0].force, vec![1.0, 1.0]);
}

/// Paper Fig. 9, 10: the PI loop drives `v`, `omega` to the setpoint
/// (0.5 m/s, 0.5 rad/s); with friction the steady traction force of each
/// wheel equals its friction at the wheel's speed, `v_R,L = v +- b omega`,
/// `F_fr = F_k + (F_s - F_k) exp(-c_s v) + mu_v v` (eq. 28).
#[test]
fn closed_loop_reaches_the_setpoint_and_balances_friction() {
    for friction in [false, true] {
        let traj = run(
            closed_loop(1.0),
            friction,
            InitialVelocity::Rest,
            &tight(6.0, 0.01),
        );
        let last = traj.samples.last().unwrap();
        assert!((last.eta[0] - 0.5).abs() < 1e-6, "{:?}", last.eta);
        assert!((last.eta[1] - 0.5).abs() < 1e-6, "{:?}", last.eta);
        // Conditional integration: from rest both wheels saturate at 1 N and
        // both integrators hold (each channel would push a saturated wheel
        // further); they resume when the last wheel leaves saturation.
        assert_eq!(traj.samples[0].force, vec![1.0, 1.0]);
        let desaturated = traj
            .events
            .iter()
            .filter(|e| e.kind == EventKind::Desaturate)
            .map(|e| e.t)
            .fold(f64::NAN, f64::max);
        assert!(desaturated > 0.05 && desaturated < 0.2, "{:?}", traj.events);
        for channel in 0..2 {
            let release = traj
                .events
                .iter()
                .find(|e| e.kind == EventKind::Release && e.index == channel)
                .expect("the integrator resumes");
            assert_eq!(release.t, desaturated);
        }
        let law = paper_friction();
        for (i, v) in [(0, 0.5 + B * 0.5), (1, 0.5 - B * 0.5)] {
            assert!((last.rim_speed[i] - v).abs() < 1e-6);
            if friction {
                assert!((last.force[i] - law.sliding(v)).abs() < 1e-6);
                assert!((last.friction[i] - law.sliding(v)).abs() < 1e-6);
            } else {
                assert!(last.force[i].abs() < 1e-6);
            }
        }
    }
}

/// `Drive::Kinematic` is the ideal model: `eta` is the setpoint from t = 0,
/// so the unit circle is followed exactly and the forces are zero.
#[test]
fn kinematic_drive_follows_the_setpoint() {
    let traj = run(
        Drive::Kinematic {
            setpoint: vec![0.5, 0.5],
        },
        true,
        InitialVelocity::Rest,
        &tight(2.0, 0.1),
    );
    for s in &traj.samples {
        assert!((s.pose[0] - (0.5 * s.t).sin()).abs() < 1e-10);
        assert!((s.pose[1] - (1.0 - (0.5 * s.t).cos())).abs() < 1e-10);
        assert_eq!(s.force, vec![0.0, 0.0]);
        assert_eq!(s.friction, vec![0.0, 0.0]);
        assert_eq!(s.stuck, vec![false, false]);
    }
}

/// Both wheels rolling backwards at `v0 < 0` and pushed forwards by
/// `F > F_s`: sliding backwards the friction is `-F_k + mu_v v`, so
/// `m/2 v_dot = F + F_k - mu_v v`, `v(t) = v_inf + (v0 - v_inf) exp(-2 mu_v t/m)`
/// with `v_inf = (F + F_k)/mu_v`, reaching 0 at
/// `t1 = m/(2 mu_v) ln((v_inf - v0)/v_inf)`. There the wheels need `F > F_s`
/// to be held, so they reverse instead of sticking and accelerate forwards.
#[test]
fn a_wheel_pushed_beyond_breakaway_reverses_at_zero_speed() {
    let law = paper_friction();
    let (f, v0) = (0.4, -0.2);
    let v_inf = (f + law.f_k()) / law.mu_v;
    let t1 = M / (2.0 * law.mu_v) * ((v_inf - v0) / v_inf).ln();
    let traj = run(
        constant(f, f),
        true,
        InitialVelocity::Eta(vec![v0, 0.0]),
        &tight(0.5, 0.01),
    );
    assert_eq!(traj.events.len(), 2, "{:?}", traj.events);
    for e in &traj.events {
        assert_eq!(e.kind, EventKind::Reverse);
        assert!((e.t - t1).abs() < 1e-9, "{} vs {t1}", e.t);
    }
    for s in traj.samples.iter().filter(|s| s.t > t1) {
        let v_fwd = (f - law.f_k()) / law.mu_v;
        let v = v_fwd * (1.0 - (-2.0 * law.mu_v * (s.t - t1) / M).exp());
        assert!((s.eta[0] - v).abs() < 1e-9);
        assert_eq!(s.stuck, vec![false, false]);
    }
}

/// `loop = wheels`: one PI channel per rim speed drives each wheel to its
/// setpoint; the rim speeds `0.525`, `0.475` m/s are `v +- b omega` of the
/// unit circle at 0.5 m/s. Each wheel carries `m/2` while `omega` is
/// still, and its channel is `m/2 s^2 + kp s + ki` (poles at -10 for
/// `kp = 5`, `ki = 25`, plus the coupling through `J`).
#[test]
fn wheel_loop_reaches_the_rim_speed_setpoint() {
    let drive = Drive::ClosedLoop {
        setpoint: vec![0.525, 0.475],
        controller: PiConfig {
            loop_kind: LoopKind::Wheels,
            kp: vec![5.0],
            ki: vec![25.0],
            force_limit: 1.0,
        },
    };
    let traj = run(drive, true, InitialVelocity::Rest, &tight(6.0, 0.01));
    let last = traj.samples.last().unwrap();
    assert!((last.rim_speed[0] - 0.525).abs() < 1e-6);
    assert!((last.rim_speed[1] - 0.475).abs() < 1e-6);
    assert!((last.eta[0] - 0.5).abs() < 1e-6 && (last.eta[1] - 0.5).abs() < 1e-6);
    let law = paper_friction();
    assert!((last.force[0] - law.sliding(0.525)).abs() < 1e-6);
    assert!((last.force[1] - law.sliding(0.475)).abs() < 1e-6);
}

/// With `mu_s > mu_k` the Stribeck curve makes stiction hysteretic: a
/// force between `F_k` and `F_s` cannot start a robot at rest (it stays
/// stuck, eq. 27), but keeps a moving one going, at the speed where it
/// balances eq. (28): `F = F_k + (F_s - F_k) exp(-c_s v) + mu_v v` (reached
/// with the time constant `(m/2)/mu_v = 2.5 s` of the viscous term).
#[test]
fn stribeck_friction_holds_at_rest_but_not_in_motion() {
    let law = model_dsl::sim::FrictionLaw {
        mu_s: 0.08,
        ..paper_friction()
    };
    let f = 0.3;
    assert!(law.f_k() < f && f < law.f_s());
    let scenario = |velocity| Scenario {
        drive: constant(f, f),
        friction: Some(vec![law, law]),
        initial: InitialState {
            pose: [0.0; 3],
            velocity,
        },
        angles: Default::default(),
    };
    let config = tight(40.0, 0.5);
    let rest = simulate(&paper_robot(), &scenario(InitialVelocity::Rest), &config).unwrap();
    assert!(rest
        .samples
        .iter()
        .all(|s| s.pose == [0.0; 3] && s.stuck == [true, true]));
    let moving = simulate(
        &paper_robot(),
        &scenario(InitialVelocity::Eta(vec![0.5, 0.0])),
        &config,
    )
    .unwrap();
    assert!(moving.events.is_empty());
    let (mut lo, mut hi) = (0.1, 10.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if law.sliding(mid) < f {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let last = moving.samples.last().unwrap();
    assert!((last.eta[0] - lo).abs() < 1e-6, "{} vs {lo}", last.eta[0]);
}
