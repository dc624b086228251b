//! The true trajectory from `chassis simulate` and the noisy sensors the
//! filter sees: wheel encoders (the rolling angles' increments over a sample,
//! as speeds, plus white noise) and a pose sensor.

use nalgebra::Vector3;

/// One sample of the true trajectory.
#[derive(Clone, Copy, Debug)]
pub struct Truth {
    pub t: f64,
    pub pose: Vector3<f64>,
    /// `[theta_right, theta_left]` [rad].
    pub wheels: [f64; 2],
}

/// The samples of a `chassis simulate` CSV of the paper's robot (columns
/// `t, x, y, phi, theta_right, theta_left`, cli.md).
pub fn read_trajectory(csv: &str) -> Result<Vec<Truth>, String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().ok_or("the CSV is empty")?.split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("the CSV has no column `{name}`"))
    };
    let idx = [
        column("t")?,
        column("x")?,
        column("y")?,
        column("phi")?,
        column("theta_right")?,
        column("theta_left")?,
    ];
    lines
        .enumerate()
        .map(|(n, line)| {
            let cells: Vec<&str> = line.split(',').collect();
            let v = |i: usize| -> Result<f64, String> {
                cells
                    .get(idx[i])
                    .and_then(|c| c.parse().ok())
                    .ok_or_else(|| {
                        format!("line {}: column {} is not a number", n + 2, header[idx[i]])
                    })
            };
            Ok(Truth {
                t: v(0)?,
                pose: Vector3::new(v(1)?, v(2)?, v(3)?),
                wheels: [v(4)?, v(5)?],
            })
        })
        .collect()
}

/// Gaussian noise from a seeded generator (SplitMix64 and Box-Muller), so
/// that every run of the example and the test is the same.
#[derive(Clone, Debug)]
pub struct Noise(u64);

impl Noise {
    pub fn new(seed: u64) -> Noise {
        Noise(seed)
    }

    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A normal deviate with standard deviation `sigma`.
    pub fn normal(&mut self, sigma: f64) -> f64 {
        let u = self.uniform().max(f64::MIN_POSITIVE);
        let v = self.uniform();
        sigma * (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// The encoders' wheel speeds over the sample from `a` to `b`: the true
/// increments of the rolling angles over the interval, plus noise.
pub fn encoder_speeds(a: &Truth, b: &Truth, sigma: f64, noise: &mut Noise) -> [f64; 2] {
    let h = b.t - a.t;
    [0, 1].map(|i| (b.wheels[i] - a.wheels[i]) / h + noise.normal(sigma))
}

/// A pose measurement of `truth`.
pub fn pose_measurement(
    truth: &Truth,
    sigma_xy: f64,
    sigma_phi: f64,
    noise: &mut Noise,
) -> Vector3<f64> {
    truth.pose
        + Vector3::new(
            noise.normal(sigma_xy),
            noise.normal(sigma_xy),
            noise.normal(sigma_phi),
        )
}
