//! Hand-written plants and the paper's parameters for the simulator tests.
#![allow(dead_code)]

use model_dsl::model::LoopKind;
use model_dsl::sim::{Drive, FrictionLaw, InitialState, PiConfig, Plant, Scenario};
use nalgebra::DMatrix;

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

pub fn paper_robot() -> DiffDrive {
    DiffDrive {
        m: M,
        j: J,
        b: B,
        r: R,
    }
}

impl Plant for DiffDrive {
    fn mobility(&self) -> usize {
        2
    }
    fn wheels(&self) -> usize {
        2
    }
    fn mass_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[self.m, 0.0, 0.0, self.j])
    }
    fn force_map(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[1.0, 1.0, self.b, -self.b])
    }
    fn bias(&self, _eta: &[f64], out: &mut [f64]) {
        out.fill(0.0);
    }
    fn body_velocity(&self, eta: &[f64]) -> [f64; 3] {
        [eta[0], 0.0, eta[1]]
    }
    fn wheel_radius(&self, _i: usize) -> f64 {
        self.r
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

impl Plant for Omni {
    fn mobility(&self) -> usize {
        3
    }
    fn wheels(&self) -> usize {
        self.angles.len()
    }
    fn mass_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![self.m, self.m, self.j]))
    }
    fn force_map(&self) -> DMatrix<f64> {
        DMatrix::from_fn(3, self.angles.len(), |r, c| match r {
            0 => -self.angles[c].sin(),
            1 => self.angles[c].cos(),
            _ => self.l,
        })
    }
    fn bias(&self, eta: &[f64], out: &mut [f64]) {
        out[0] = -self.m * eta[2] * eta[1];
        out[1] = self.m * eta[2] * eta[0];
        out[2] = 0.0;
    }
    fn body_velocity(&self, eta: &[f64]) -> [f64; 3] {
        [eta[0], eta[1], eta[2]]
    }
    fn wheel_radius(&self, _i: usize) -> f64 {
        0.03
    }
}

pub fn omni(wheels: usize) -> Omni {
    let angles = (0..wheels)
        .map(|i| std::f64::consts::TAU * i as f64 / wheels as f64)
        .collect();
    Omni {
        m: 1.5,
        j: 0.02,
        l: 0.1,
        r: 0.03,
        angles,
    }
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
