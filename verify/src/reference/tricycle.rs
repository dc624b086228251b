//! A tricycle: a steered front wheel at `(L, 0)` ahead of a fixed rear axle
//! with wheels at `(0, -b)` (right) and `(0, b)` (left), all of radius `r`
//! (model file `models/tricycle.chassis`, wheels `front`, `right`, `left`).
//! Coordinates `q = [x, y, phi, theta_front, theta_right, theta_left, beta_front]`.
//!
//! Written from the geometry of the textbook front-wheel-drive tricycle
//! (De Luca, Oriolo & Samson, "Feedback control of a nonholonomic car-like
//! robot", in Laumond (ed.), "Robot Motion Planning and Control", 1998,
//! section 3; Lynch & Park, "Modern Robotics", 2017, section 13.3.1): the
//! front wheel's heading in the robot frame is `delta = beta_front - pi/2`
//! (`delta = 0` straight ahead, positive to the left), and with the front
//! wheel's rim speed `v_f` the chassis moves with
//! `x_dot_L = v_f cos(delta)`, `y_dot_L = 0`, `phi_dot = v_f sin(delta) / L`.

use nalgebra::{SMatrix, SVector, Vector3};

use super::frame::{rotation, to_robot_frame};

/// The tricycle's coordinates, `[x, y, phi, theta_front, theta_right,
/// theta_left, beta_front]`.
pub type Coordinates = SVector<f64, 7>;

/// Geometry of the tricycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Radius `r` of every wheel [m].
    pub r: f64,
    /// Half the rear axle length `b` [m].
    pub b: f64,
    /// Wheelbase `L`, rear axle to front wheel [m].
    pub wheelbase: f64,
}

impl Default for Params {
    /// The model file's `r = 0.05`, `b = 0.1`, `L = 0.3`.
    fn default() -> Self {
        Params {
            r: 0.05,
            b: 0.1,
            wheelbase: 0.3,
        }
    }
}

/// The front wheel's heading `delta = beta_front - pi/2` in the robot frame.
pub fn heading(q: &Coordinates) -> f64 {
    q[6] - std::f64::consts::FRAC_PI_2
}

/// The rows that give each wheel's rim speed and lateral slip from the
/// robot-frame velocity `[x_dot_L, y_dot_L, phi_dot]`: a wheel at `(px, py)`
/// heading along `(cos h, sin h)` has contact velocity
/// `(x_dot_L - phi_dot py, y_dot_L + phi_dot px)`, whose component along the
/// heading is the rim speed and across it the slip. Rows: front rolling,
/// front sliding, right rolling, right sliding, left rolling, left sliding.
fn body_rows(p: &Params, delta: f64) -> SMatrix<f64, 6, 3> {
    let (s, c) = delta.sin_cos();
    let l = p.wheelbase;
    SMatrix::<f64, 6, 3>::from_row_slice(&[
        c,
        s,
        l * s, // front at (L, 0), heading delta
        -s,
        c,
        l * c, //
        1.0,
        0.0,
        p.b, // right at (0, -b), heading 0
        0.0,
        1.0,
        0.0, //
        1.0,
        0.0,
        -p.b, // left at (0, b), heading 0
        0.0,
        1.0,
        0.0,
    ])
}

/// `A(q)` with `A(q) q_dot = 0`: each wheel's rolling row (rim speed equals
/// `r theta_dot`) and sliding row (no lateral slip), in the order front,
/// right, left, acting on the global velocity through `R(phi)^-1`.
pub fn constraint_matrix(p: &Params, q: &Coordinates) -> SMatrix<f64, 6, 7> {
    let global = body_rows(p, heading(q)) * rotation(q[2]).transpose();
    let mut a = SMatrix::<f64, 6, 7>::zeros();
    a.fixed_view_mut::<6, 3>(0, 0).copy_from(&global);
    for wheel in 0..3 {
        a[(2 * wheel, 3 + wheel)] = -p.r;
    }
    a
}

/// Robot-frame velocity per unit front rim speed:
/// `[cos(delta), 0, sin(delta) / L]`.
fn unit_motion(p: &Params, delta: f64) -> Vector3<f64> {
    let (s, c) = delta.sin_cos();
    Vector3::new(c, 0.0, s / p.wheelbase)
}

/// Rim speeds `[front, right, left]` per unit front rim speed: `1` and
/// `cos(delta) +- b sin(delta) / L` (the rear wheels at `v -+ ... +- b phi_dot`).
fn unit_rim_speeds(p: &Params, delta: f64) -> Vector3<f64> {
    let (s, c) = delta.sin_cos();
    let turn = p.b * s / p.wheelbase;
    Vector3::new(1.0, c + turn, c - turn)
}

/// `S(q)` with `q_dot = S(q) [v_f, beta_front_dot]`: the input is the front
/// wheel's rim speed `v_f` (the mobility coordinate, regular at every
/// steering angle, unlike the rear axle speed) and the steering rate.
pub fn kinematic_model(p: &Params, q: &Coordinates) -> SMatrix<f64, 7, 2> {
    let delta = heading(q);
    let motion = rotation(q[2]) * unit_motion(p, delta);
    let wheels = unit_rim_speeds(p, delta) / p.r;
    let mut s = SMatrix::<f64, 7, 2>::zeros();
    s.fixed_view_mut::<3, 1>(0, 0).copy_from(&motion);
    s.fixed_view_mut::<3, 1>(3, 0).copy_from(&wheels);
    s[(6, 1)] = 1.0;
    s
}

/// Global velocity from the wheel speeds `[front, right, left]`: the front
/// rim speed `v_f` that best explains the three rim speeds in the least
/// squares sense (exact when they are consistent), then the motion above.
pub fn forward_kinematics(
    p: &Params,
    q: &Coordinates,
    wheel_speeds: &Vector3<f64>,
) -> Vector3<f64> {
    let delta = heading(q);
    let unit = unit_rim_speeds(p, delta);
    let v_f = unit.dot(&(wheel_speeds * p.r)) / unit.norm_squared();
    rotation(q[2]) * unit_motion(p, delta) * v_f
}

/// Wheel speeds `[front, right, left]` from a global velocity: each wheel's
/// rolling row over its radius.
pub fn inverse_kinematics(p: &Params, q: &Coordinates, xi_dot: &Vector3<f64>) -> Vector3<f64> {
    let local = to_robot_frame(q[2], xi_dot);
    let rows = body_rows(p, heading(q));
    Vector3::new(
        rows.row(0).dot(&local.transpose()),
        rows.row(2).dot(&local.transpose()),
        rows.row(4).dot(&local.transpose()),
    ) / p.r
}
