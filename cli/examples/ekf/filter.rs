//! An extended Kalman filter for the paper's robot built on the generated
//! code alone: the prediction is `generated::paper_diff_drive::
//! discrete_kinematics_jacobians` (one RK4 step of eq. 19 and its exact
//! Jacobians `F`, `G`), driven by the wheel speeds the encoders measure; the
//! update is a pose sensor (`[x, y, phi]`, say a camera or a GNSS with a
//! compass). Thrun et al., *Probabilistic Robotics*, Table 7.2, with the
//! velocity motion model replaced by the derived one.

use generated::paper_diff_drive as robot;
use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector3};

/// `q = [x, y, phi, theta_right, theta_left]`.
pub type State = SVector<f64, { robot::NQ }>;
/// The covariance of the state.
pub type Covariance = SMatrix<f64, { robot::NQ }, { robot::NQ }>;

/// The filter: the estimate, its covariance, and the noise it assumes.
#[derive(Clone, Debug)]
pub struct Ekf {
    pub q: State,
    pub p: Covariance,
    params: robot::Params,
    /// Variance of each measured wheel speed [(rad/s)^2].
    pub encoder_variance: f64,
    /// Covariance of the pose sensor.
    pub pose_covariance: Matrix3<f64>,
}

impl Ekf {
    pub fn new(
        q: State,
        p: Covariance,
        encoder_variance: f64,
        pose_covariance: Matrix3<f64>,
    ) -> Ekf {
        Ekf {
            q,
            p,
            params: robot::Params::default(),
            encoder_variance,
            pose_covariance,
        }
    }

    /// The prediction over `h` seconds at the measured wheel speeds:
    /// `q <- Phi_h(q, u)`, `P <- F P F^T + G M G^T`, `M` the encoders' noise.
    pub fn predict(&mut self, wheel_speeds: [f64; robot::NU], h: f64) {
        let q: [f64; robot::NQ] = self.q.into();
        let (q_next, f, g) =
            robot::discrete_kinematics_jacobians(&self.params, &q, &wheel_speeds, h);
        let f = Covariance::from_fn(|i, j| f[i][j]);
        let g = SMatrix::<f64, { robot::NQ }, { robot::NU }>::from_fn(|i, j| g[i][j]);
        let m = Matrix2::identity() * self.encoder_variance;
        self.p = f * self.p * f.transpose() + g * m * g.transpose();
        self.q = State::from(q_next);
    }

    /// The update with a pose measurement `z = [x, y, phi] + noise`.
    pub fn update(&mut self, z: Vector3<f64>) {
        let h = SMatrix::<f64, 3, { robot::NQ }>::from_fn(|i, j| if i == j { 1.0 } else { 0.0 });
        let mut innovation = z - h * self.q;
        innovation[2] = wrap(innovation[2]);
        let s = h * self.p * h.transpose() + self.pose_covariance;
        let Some(s_inv) = s.try_inverse() else { return };
        let k = self.p * h.transpose() * s_inv;
        self.q += k * innovation;
        // Joseph's form keeps P symmetric and positive definite.
        let i_kh = Covariance::identity() - k * h;
        self.p = i_kh * self.p * i_kh.transpose() + k * self.pose_covariance * k.transpose();
    }

    /// The normalised estimation error squared of the pose,
    /// `e^T P_pose^-1 e` with `e` the error against the true pose: chi-square
    /// with 3 degrees of freedom for a consistent filter.
    pub fn pose_nees(&self, truth: &Vector3<f64>) -> f64 {
        let mut e = truth - Vector3::new(self.q[0], self.q[1], self.q[2]);
        e[2] = wrap(e[2]);
        let p = self.p.fixed_view::<3, 3>(0, 0).into_owned();
        p.try_inverse()
            .map_or(f64::INFINITY, |inv| (e.transpose() * inv * e)[0])
    }
}

/// An angle in `(-pi, pi]`.
pub fn wrap(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    a - t * ((a + std::f64::consts::PI) / t).ceil() + t
}
