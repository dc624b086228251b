//! A centre of mass away from the reference point (`body { com = [X, Y] }`,
//! conventions.md): closed forms of the rigid body written by hand, not
//! from the derivation.

use model_dsl::dynamics::{dynamics_of, net_force_symbol, Dynamics};
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Angles, Drive, InitialState, InitialVelocity, Integrator, Scenario, SimConfig,
};
use model_dsl::{derive, parse_str, Model};
use std::collections::BTreeMap;

fn model(source: &str) -> Model {
    parse_str(source).unwrap_or_else(|e| panic!("{e}\n{source}"))
}

fn dynamics(m: &Model) -> Dynamics {
    dynamics_of(m, &derive(m).unwrap()).unwrap()
}

/// The paper's differential drive with its centre of mass `a` ahead of the
/// axle and `J_c` about it.
const AHEAD: &str = "robot Ahead {
    params { r = 0.02, b = 0.05, m = 0.5, Jc = 5e-4, a = 0.03 }
    wheels {
        right: fixed { x = 0, y = -b, radius = r },
        left:  fixed { x = 0, y = b,  radius = r },
    }
    body { mass = m, inertia = Jc, com = [a, 0] }
}";

/// The accelerations `[v_dot, omega_dot]` of `d` at `eta` with the wheel
/// forces `forces` (in `d.wheels`' order) and the model's values.
fn accelerations(d: &Dynamics, m: &Model, eta: &[f64], forces: &[f64]) -> Vec<f64> {
    let mut env = m.values(&BTreeMap::new()).unwrap();
    env.extend(d.eta.iter().cloned().zip(eta.iter().copied()));
    env.extend(
        d.wheels
            .iter()
            .map(|w| net_force_symbol(w))
            .zip(forces.iter().copied()),
    );
    d.acceleration
        .iter()
        .map(|e| e.eval_map(&env).unwrap())
        .collect()
}

/// A differential drive whose centre of mass is `a` ahead of the axle
/// (Dhaouadi and Hatab, "Dynamic modelling of differential-drive mobile
/// robots using Lagrange and Newton-Euler methodologies", 2013, eq. 23-24):
/// `m (v_dot - a omega^2) = F_R + F_L`,
/// `(J_c + m a^2) omega_dot + m a omega v = b (F_R - F_L)`.
#[test]
fn a_diff_drive_with_its_centre_of_mass_ahead_follows_the_textbook_model() {
    let (m_, jc, a, b) = (0.5, 5e-4, 0.03, 0.05);
    let model = model(AHEAD);
    let d = dynamics(&model);
    let mut seed = 7u64;
    let mut next = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..100 {
        let (v, omega, f_r, f_l) = (next(), 5.0 * next(), next(), next());
        let got = accelerations(&d, &model, &[v, omega], &[f_r, f_l]);
        let v_dot = (f_r + f_l) / m_ + a * omega * omega;
        let omega_dot = (b * (f_r - f_l) - m_ * a * omega * v) / (jc + m_ * a * a);
        assert!((got[0] - v_dot).abs() < 1e-12, "{got:?} vs {v_dot}");
        assert!((got[1] - omega_dot).abs() < 1e-9, "{got:?} vs {omega_dot}");
    }
}

/// Spinning in place about its axle at `omega`, the centre of mass runs on
/// a circle of radius `a`: the wheels must pull it towards the axle with
/// `m a omega^2`, `F_R = F_L = -m a omega^2 / 2`; with those forces the
/// axle stays where it is and `omega` stays constant.
#[test]
fn spinning_in_place_the_wheels_pull_the_centre_of_mass_onto_its_circle() {
    let (m_, a, omega) = (0.5, 0.03, 4.0);
    let model = model(AHEAD);
    let runtime = Runtime::new(&model, &BTreeMap::new()).unwrap();
    let pull = -m_ * a * omega * omega / 2.0;
    let scenario = Scenario {
        drive: Drive::OpenLoop(vec![vec![(0.0, pull)]; 2]),
        friction: None,
        initial: InitialState {
            pose: [0.0; 3],
            velocity: InitialVelocity::Eta(vec![0.0, omega]),
        },
        angles: Angles::default(),
    };
    let config = SimConfig {
        duration: 2.0,
        dt: 0.01,
        integrator: Integrator::DormandPrince {
            rtol: 1e-11,
            atol: 1e-14,
        },
        locate_events: true,
    };
    let traj = simulate(&runtime.plant, &scenario, &config).unwrap();
    for s in &traj.samples {
        let [x, y, phi] = s.pose;
        assert!(
            x.abs() < 1e-12 && y.abs() < 1e-12,
            "the axle moved: {:?}",
            s.pose
        );
        assert!((phi - omega * s.t).abs() < 1e-10, "phi({}) = {phi}", s.t);
        let com = [x + a * phi.cos(), y + a * phi.sin()];
        assert!((com[0].hypot(com[1]) - a).abs() < 1e-12);
    }
}

/// An omnidirectional robot pushed by a force through its (offset) centre
/// of mass accelerates at `F/m` without turning: the wheel forces that give
/// `(F_x, F_y)` with the moment `c x F` about the reference point.
#[test]
fn an_omni_robot_pushed_through_its_centre_of_mass_does_not_turn() {
    let (m_, c) = (2.0, [0.04, -0.025]);
    let model = model(
        "robot Omni {
            params { r = 0.03, L = 0.15, m = 2.0, J = 0.03 }
            wheels {
                one:   swedish { x = L,    y = 0,            yaw = -pi/2,  gamma = 0, radius = r },
                two:   swedish { x = -L/2, y = sqrt(3)*L/2,  yaw = pi/6,   gamma = 0, radius = r },
                three: swedish { x = -L/2, y = -sqrt(3)*L/2, yaw = 5*pi/6, gamma = 0, radius = r },
            }
            body { mass = m, inertia = J, com = [0.04, -0.025] }
        }",
    );
    let d = dynamics(&model);
    let values = model.values(&BTreeMap::new()).unwrap();
    let num = |e: &model_dsl::Expr| e.eval_map(&values).unwrap();
    let at = |mat: &model_dsl::SymMatrix, i: usize, j: usize| num(mat.get(i, j));
    for (fx, fy, v) in [
        (1.0, 0.0, [0.0, 0.0]),
        (0.3, -0.8, [0.5, 0.2]),
        (-2.0, 1.5, [-0.1, 0.3]),
    ] {
        // Generalised force Sigma^T (F_x, F_y, c x F), solved for the wheel forces.
        let body = [fx, fy, c[0] * fy - c[1] * fx];
        let target: Vec<f64> = (0..3)
            .map(|k| (0..3).map(|i| at(&d.sigma, i, k) * body[i]).sum())
            .collect();
        let map: Vec<[f64; 3]> = (0..3)
            .map(|k| {
                [
                    at(&d.force_map, k, 0),
                    at(&d.force_map, k, 1),
                    at(&d.force_map, k, 2),
                ]
            })
            .collect();
        let forces = solve3(&map, &target);
        // At rest turning, moving at `v`: no rotation, so no velocity term.
        let eta: Vec<f64> = solve3(
            &(0..3)
                .map(|i| [at(&d.sigma, i, 0), at(&d.sigma, i, 1), at(&d.sigma, i, 2)])
                .collect::<Vec<_>>(),
            &[v[0], v[1], 0.0],
        );
        let eta_dot = accelerations(&d, &model, &eta, &forces);
        let body_dot: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|k| at(&d.sigma, i, k) * eta_dot[k]).sum())
            .collect();
        assert!((body_dot[0] - fx / m_).abs() < 1e-12, "{body_dot:?}");
        assert!((body_dot[1] - fy / m_).abs() < 1e-12, "{body_dot:?}");
        assert!(body_dot[2].abs() < 1e-12, "it turns: {body_dot:?}");
    }
}

/// `a x = b` for a 3x3 `a` by Cramer's rule.
fn solve3(a: &[[f64; 3]], b: &[f64]) -> Vec<f64> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let whole = det([a[0], a[1], a[2]]);
    (0..3)
        .map(|j| {
            let mut m = [a[0], a[1], a[2]];
            for (row, value) in m.iter_mut().zip(b) {
                row[j] = *value;
            }
            det(m) / whole
        })
        .collect()
}

/// A small deterministic generator of wheel sets.
struct Draw(u64);

impl Draw {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Random robots of three kinds (three Swedish wheels; an axle with a
/// castor; a car-like robot with a steered front wheel held at an angle),
/// each with a random centre of mass off the reference point.
fn random_robot(draw: &mut Draw, kind: usize) -> (String, usize) {
    let mut within = |lo: f64, hi: f64| format!("{:.4}", draw.next(lo, hi));
    let (wheels, mobility) = match kind {
        0 => (
            (0..3)
                .map(|i| {
                    format!(
                        "w{i}: swedish {{ x = {}, y = {}, yaw = {}, gamma = {}, radius = 0.03 }},",
                        within(-0.3, 0.3),
                        within(-0.3, 0.3),
                        within(-0.3, 0.3),
                        within(-0.3, 0.3)
                    )
                })
                .collect::<String>(),
            3,
        ),
        1 => {
            let x0 = within(-0.3, 0.3);
            (
                format!(
                    "right: fixed {{ x = {x0}, y = -0.1, radius = 0.03 }},
                     left: fixed {{ x = {x0}, y = 0.1, radius = 0.03 }},
                     back: castor {{ x = {}, y = {}, d = 0.02, radius = 0.01 }},",
                    within(-0.3, 0.3),
                    within(-0.3, 0.3)
                ),
                2,
            )
        }
        _ => (
            format!(
                "right: fixed {{ x = 0, y = -0.1, radius = 0.03 }},
                 left: fixed {{ x = 0, y = 0.1, radius = 0.03 }},
                 front: steered {{ x = {}, y = 0, radius = 0.03, actuated = false }},",
                within(0.2, 0.4)
            ),
            1,
        ),
    };
    let com = format!("[{}, {}]", within(-0.3, 0.3), within(-0.3, 0.3));
    let source = format!(
        "robot R {{
            wheels {{ {wheels} }}
            body {{ mass = 1.5, inertia = 0.02, com = {com} }}
        }}"
    );
    (source, mobility)
}

/// Coasting without friction or force, the kinetic energy of the rigid
/// body, `m |v + omega e_z x c|^2 / 2 + J_c omega^2 / 2` (written here from
/// the centre of mass's velocity), stays at its initial value: the
/// constraints and the velocity terms do no work.
#[test]
fn coasting_with_an_offset_centre_of_mass_keeps_the_kinetic_energy() {
    let mut draw = Draw(0x5eed);
    for run in 0..9 {
        let (source, mobility) = random_robot(&mut draw, run % 3);
        let model = model(&source);
        let com = model.body.as_ref().unwrap().com.clone().unwrap();
        let values = model.values(&BTreeMap::new()).unwrap();
        let c = com.map(|e| e.eval_map(&values).unwrap());
        let runtime = Runtime::new(&model, &BTreeMap::new()).unwrap();
        let eta: Vec<f64> = (0..mobility).map(|_| draw.next(-1.0, 1.0)).collect();
        let n_angles = runtime.dynamics.angles.len();
        let initial = (0..n_angles).map(|_| draw.next(-0.4, 0.4)).collect();
        let scenario = Scenario {
            drive: Drive::OpenLoop(vec![Vec::new(); runtime.wheels().len()]),
            friction: None,
            initial: InitialState {
                pose: [0.0; 3],
                velocity: InitialVelocity::Eta(eta),
            },
            angles: Angles {
                initial,
                steering: vec![Vec::new(); n_angles],
            },
        };
        let config = SimConfig {
            duration: 2.0,
            dt: 0.05,
            integrator: Integrator::DormandPrince {
                rtol: 1e-11,
                atol: 1e-14,
            },
            locate_events: true,
        };
        let traj = simulate(&runtime.plant, &scenario, &config)
            .unwrap_or_else(|e| panic!("{}\n{source}", e.message));
        let energy = |eta: &[f64], angles: &[f64]| {
            let [vx, vy, omega] = runtime.plant.body_velocity_at(eta, angles);
            let (ux, uy) = (vx - omega * c[1], vy + omega * c[0]);
            0.5 * 1.5 * (ux * ux + uy * uy) + 0.5 * 0.02 * omega * omega
        };
        let first = &traj.samples[0];
        let e0 = energy(&first.eta, &first.angles);
        assert!(e0 > 1e-4, "{source}");
        for s in &traj.samples {
            let e = energy(&s.eta, &s.angles);
            assert!(
                (e - e0).abs() <= 1e-8 * e0,
                "t = {}: {e} vs {e0}\n{source}",
                s.t
            );
        }
    }
}
