//! The filter along a true trajectory: predict at every sample with the
//! encoders' speeds, update with the pose sensor every `update_every`
//! samples.

use super::filter::{Covariance, Ekf, State};
use super::sensors::{encoder_speeds, pose_measurement, Noise, Truth};
use nalgebra::{Matrix3, Vector3};

/// The sensors' noise and rate, and the filter's start.
#[derive(Clone, Copy, Debug)]
pub struct Config {
    /// Standard deviation of a measured wheel speed [rad/s].
    pub sigma_encoder: f64,
    /// Standard deviation of the measured position [m] and heading [rad].
    pub sigma_xy: f64,
    pub sigma_phi: f64,
    /// A pose measurement every this many samples.
    pub update_every: usize,
    /// Standard deviation of the initial pose estimate [m, rad].
    pub sigma_start: f64,
}

impl Default for Config {
    /// Encoders at 2 rad/s (about 8 % of the wheel speed on the paper's
    /// circle), a pose fix of 1 cm and 0.02 rad once a second.
    fn default() -> Config {
        Config {
            sigma_encoder: 2.0,
            sigma_xy: 0.01,
            sigma_phi: 0.02,
            update_every: 100,
            sigma_start: 0.01,
        }
    }
}

/// What the filter knew at one sample.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    pub t: f64,
    pub estimate: Vector3<f64>,
    /// The pose's normalised estimation error squared against the truth.
    pub nees: f64,
    /// The pose measurement taken at this sample, if one was.
    pub measurement: Option<Vector3<f64>>,
}

/// One run of the filter along `truth` with the noise of `seed`; `predict`
/// is the prediction step (`Ekf::predict`, or another to compare with).
pub fn track(
    truth: &[Truth],
    config: &Config,
    seed: u64,
    predict: &dyn Fn(&mut Ekf, [f64; 2], f64),
) -> Vec<Step> {
    let mut noise = Noise::new(seed);
    let start = &truth[0];
    let s = config.sigma_start;
    let q0 = State::from([
        start.pose[0] + noise.normal(s),
        start.pose[1] + noise.normal(s),
        start.pose[2] + noise.normal(s),
        start.wheels[0],
        start.wheels[1],
    ]);
    let p0 = Covariance::from_diagonal(&[s * s, s * s, s * s, 1e-12, 1e-12].into());
    let pose_covariance = Matrix3::from_diagonal(&Vector3::new(
        config.sigma_xy.powi(2),
        config.sigma_xy.powi(2),
        config.sigma_phi.powi(2),
    ));
    let mut ekf = Ekf::new(q0, p0, config.sigma_encoder.powi(2), pose_covariance);
    let mut steps = Vec::with_capacity(truth.len());
    for (k, pair) in truth.windows(2).enumerate() {
        let speeds = encoder_speeds(&pair[0], &pair[1], config.sigma_encoder, &mut noise);
        predict(&mut ekf, speeds, pair[1].t - pair[0].t);
        let measurement = ((k + 1) % config.update_every == 0).then(|| {
            let z = pose_measurement(&pair[1], config.sigma_xy, config.sigma_phi, &mut noise);
            ekf.update(z);
            z
        });
        steps.push(Step {
            t: pair[1].t,
            estimate: Vector3::new(ekf.q[0], ekf.q[1], ekf.q[2]),
            nees: ekf.pose_nees(&pair[1].pose),
            measurement,
        });
    }
    steps
}
