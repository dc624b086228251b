//! Hand-written plants and the paper's parameters for the simulator tests.
#![allow(dead_code)]

use model_dsl::dynamics::Dynamics;
use model_dsl::model::LoopKind;
use model_dsl::sim::{Drive, EvaluatedPlant, FrictionLaw, InitialState, PiConfig, Scenario};
use model_dsl::sym::SymMatrix;
use model_dsl::Expr;
use std::collections::BTreeMap;

/// Paper section 3: `m = 0.5 kg`, `J = 5e-4 kg m^2`; the project's `b` and `r`.
pub const M: f64 = 0.5;
pub const J: f64 = 5e-4;
pub const B: f64 = 0.05;
pub const R: f64 = 0.02;
pub const G: f64 = 9.81;

/// The paper's differential drive, wheels `[right, left]`: `eta = [v, omega]`,
/// eq. (21), (24): `m v_dot = F_R + F_L`, `J omega_dot = b (F_R - F_L)`.
pub struct DiffDrive {
    pub m: f64,
    pub j: f64,
    pub b: f64,
    pub r: f64,
}

pub fn paper_robot() -> EvaluatedPlant {
    DiffDrive {
        m: M,
        j: J,
        b: B,
        r: R,
    }
    .plant()
}

fn sym(name: &str) -> Expr {
    Expr::sym(name)
}

/// The dynamics written out by hand, `k` mobility velocities `eta` and the
/// wheels' names, evaluated at `values` with every wheel's radius `r`.
fn hand_written(
    (eta, wheels): (&[&str], usize),
    (sigma, mass_matrix, force_map): (SymMatrix, SymMatrix, SymMatrix),
    bias: Vec<Expr>,
    values: BTreeMap<String, f64>,
) -> EvaluatedPlant {
    let dynamics = Dynamics {
        eta: eta.iter().map(|e| e.to_string()).collect(),
        wheels: (0..wheels).map(|i| format!("w{i}")).collect(),
        sigma,
        mass_matrix,
        force_map,
        bias,
        acceleration: Vec::new(),
        normal_loads: Vec::new(),
        angles: Vec::new(),
        angle_kinds: Vec::new(),
        angle_rate_names: Vec::new(),
        angle_rates: Vec::new(),
        coordination: Vec::new(),
        coordination_start: Vec::new(),
        steered: false,
        forward_speed: None,
        straight_ahead: Vec::new(),
        controller: None,
    };
    EvaluatedPlant::new(&dynamics, &values, &vec![sym("r"); wheels])
        .expect("the hand-written dynamics evaluate")
}

fn values(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
    pairs.iter().map(|&(k, v)| (k.to_string(), v)).collect()
}

impl DiffDrive {
    /// Its plant: `M = diag(m, J)`, `B = [[1, 1], [b, -b]]`, no bias.
    pub fn plant(&self) -> EvaluatedPlant {
        let (zero, one) = (Expr::zero, Expr::one);
        hand_written(
            (&["v", "omega"], 2),
            (
                SymMatrix::from_rows(
                    vec![
                        vec![one(), zero()],
                        vec![zero(), zero()],
                        vec![zero(), one()],
                    ],
                    2,
                ),
                SymMatrix::from_rows(vec![vec![sym("m"), zero()], vec![zero(), sym("J")]], 2),
                SymMatrix::from_rows(vec![vec![one(), one()], vec![sym("b"), -sym("b")]], 2),
            ),
            vec![zero(), zero()],
            values(&[("m", self.m), ("J", self.j), ("b", self.b), ("r", self.r)]),
        )
    }
}

/// An omnidirectional robot with Swedish 90-degree wheels at angles `a_i`
/// on a circle of radius `l` about its centre of mass, `eta` the robot-frame
/// velocity `[vx, vy, omega]`. Newton-Euler in the rotating robot frame:
/// `m (v_dot + omega x v) = F`, so `bias = [-m omega vy, m omega vx, 0]`;
/// wheel `i` pushes along `(-sin a_i, cos a_i)` with moment arm `l`.
pub struct Omni {
    pub m: f64,
    pub j: f64,
    pub l: f64,
    pub r: f64,
    pub angles: Vec<f64>,
}

impl Omni {
    /// Its plant, the wheels' directions evaluated from their angles.
    pub fn plant(&self) -> EvaluatedPlant {
        let zero = Expr::zero;
        let n = self.angles.len();
        let a = |i: usize| sym(&format!("a{i}"));
        let mut pairs = vec![("m", self.m), ("J", self.j), ("l", self.l), ("r", self.r)];
        let names: Vec<String> = (0..n).map(|i| format!("a{i}")).collect();
        for (name, &angle) in names.iter().zip(&self.angles) {
            pairs.push((name, angle));
        }
        let (vx, vy, omega) = (sym("vx"), sym("vy"), sym("omega"));
        hand_written(
            (&["vx", "vy", "omega"], n),
            (
                SymMatrix::identity(3),
                SymMatrix::from_rows(
                    vec![
                        vec![sym("m"), zero(), zero()],
                        vec![zero(), sym("m"), zero()],
                        vec![zero(), zero(), sym("J")],
                    ],
                    3,
                ),
                SymMatrix::from_rows(
                    vec![
                        (0..n).map(|i| -a(i).sin()).collect(),
                        (0..n).map(|i| a(i).cos()).collect(),
                        vec![sym("l"); n],
                    ],
                    n,
                ),
            ),
            vec![
                -(sym("m") * omega.clone() * vy),
                sym("m") * omega * vx,
                zero(),
            ],
            values(&pairs),
        )
    }
}

/// The omni robot's mass in kg.
pub const OMNI_MASS: f64 = 1.5;

pub fn omni(wheels: usize) -> EvaluatedPlant {
    let angles = (0..wheels)
        .map(|i| std::f64::consts::TAU * i as f64 / wheels as f64)
        .collect();
    Omni {
        m: OMNI_MASS,
        j: 0.02,
        l: 0.1,
        r: 0.03,
        angles,
    }
    .plant()
}

/// The paper's friction: `mu_k = mu_s = 0.05`, `mu_v = 0.1`, `c_s = 20`,
/// `F_N = m g` per wheel (eq. 25).
pub fn paper_friction() -> FrictionLaw {
    FrictionLaw {
        mu_k: 0.05,
        mu_s: 0.05,
        mu_v: 0.1,
        c_s: 20.0,
        normal: M * G,
    }
}

/// Paper section 3.2 from rest: the unit circle `v_w = 0.5 m/s`,
/// `omega_w = 0.5 rad/s` with the body loop; gains placing both channels'
/// double poles at -10 1/s (`m s^2 + kp s + ki`, `J s^2 + kp s + ki`), force
/// limit 1 N.
pub fn paper_closed_loop(friction: bool) -> Scenario {
    let law = paper_friction();
    Scenario {
        drive: Drive::ClosedLoop {
            setpoint: vec![0.5, 0.5],
            controller: PiConfig {
                loop_kind: LoopKind::Body,
                kp: vec![10.0, 0.01],
                ki: vec![50.0, 0.05],
                force_limit: 1.0,
            },
        },
        friction: friction.then(|| vec![law, law]),
        initial: InitialState::default(),
        angles: Default::default(),
    }
}

/// The shipped model `source` (the text of a `models/` file) from rest for
/// `duration` seconds under `drive`, with its own friction, output every
/// millisecond.
pub fn simulate_shipped(
    source: &str,
    drive: Drive,
    duration: f64,
    integrator: model_dsl::sim::Integrator,
) -> Result<model_dsl::sim::Trajectory, model_dsl::sim::SimError> {
    let model = model_dsl::parse_str(source).expect("a shipped model parses");
    let rt = model_dsl::runtime::Runtime::new(&model, &std::collections::BTreeMap::new())
        .expect("a shipped model has dynamics");
    let scenario = Scenario {
        drive,
        friction: rt.friction.clone(),
        initial: InitialState::default(),
        angles: Default::default(),
    };
    let config = model_dsl::sim::SimConfig {
        duration,
        dt: 1e-3,
        integrator,
        locate_events: true,
    };
    model_dsl::sim::simulate(&rt.plant, &scenario, &config)
}
