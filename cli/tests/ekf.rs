//! The extended Kalman filter of `examples/ekf` on a trajectory from
//! `chassis simulate`: it is consistent, its pose error staying within the
//! bound its own covariance gives, and the check can tell a filter that is
//! not.
//!
//! The test is Bar-Shalom, Li & Kirubarajan's (*Estimation with Applications
//! to Tracking and Navigation*, 2001, section 5.4.2): over `M` Monte Carlo
//! runs (the same truth, independent sensor noise), the average of the pose's
//! normalised estimation error squared at each sample is chi-square with `3M`
//! degrees of freedom over `M` for a consistent filter, so at each sample it
//! lies in the two-sided 95 % interval `[chi2(0.025, 3M), chi2(0.975, 3M)] /
//! M` with probability 0.95. The check asks that of at least 90 % of the
//! samples (the samples of one run are correlated in time, so the fraction
//! scatters around 95 %).

#[path = "../examples/ekf/filter.rs"]
mod filter;
#[path = "../examples/ekf/sensors.rs"]
mod sensors;
#[path = "../examples/ekf/track.rs"]
mod track;

use filter::Ekf;
use nalgebra::{Matrix2, SMatrix};
use std::path::Path;
use std::process::Command;
use track::{track, Config, Step};

/// Monte Carlo runs.
const RUNS: usize = 50;
/// The fraction of samples whose average NEES must be in the interval.
const WITHIN: f64 = 0.9;

/// 4 s of the paper's closed loop on its unit circle, sampled at 10 ms.
fn truth() -> Vec<sensors::Truth> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let csv = std::env::temp_dir().join(format!("chassis-ekf-{}.csv", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_chassis"))
        .args([
            "simulate",
            "models/paper_diff_drive.chassis",
            "--setpoint",
            "v=0.5,omega=0.5",
        ])
        .args(["--duration", "4", "--dt", "0.01", "--out"])
        .arg(&csv)
        .current_dir(root)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::remove_file(&csv).unwrap();
    sensors::read_trajectory(&text).unwrap()
}

/// The chi-square quantile for `k` degrees of freedom at the standard
/// normal quantile `z` (Wilson & Hilferty 1931; within 0.1 % for `k = 150`).
fn chi_square(k: f64, z: f64) -> f64 {
    let c = 2.0 / (9.0 * k);
    k * (1.0 - c + z * c.sqrt()).powi(3)
}

/// The fraction of samples whose NEES averaged over the runs is inside the
/// 95 % interval, and the mean NEES over all samples and runs.
fn consistency(runs: &[Vec<Step>]) -> (f64, f64) {
    let m = runs.len() as f64;
    let (lo, hi) = (
        chi_square(3.0 * m, -1.959_964) / m,
        chi_square(3.0 * m, 1.959_964) / m,
    );
    let samples = runs[0].len();
    let averages: Vec<f64> = (0..samples)
        .map(|k| runs.iter().map(|r| r[k].nees).sum::<f64>() / m)
        .collect();
    let inside = averages.iter().filter(|&&a| (lo..=hi).contains(&a)).count();
    (
        inside as f64 / samples as f64,
        averages.iter().sum::<f64>() / samples as f64,
    )
}

fn monte_carlo(truth: &[sensors::Truth], predict: &dyn Fn(&mut Ekf, [f64; 2], f64)) -> (f64, f64) {
    let runs: Vec<Vec<Step>> = (0..RUNS as u64)
        .map(|seed| track(truth, &Config::default(), 0x00e4_f000 + seed, predict))
        .collect();
    consistency(&runs)
}

#[test]
fn the_filter_is_consistent_and_the_check_tells_one_that_is_not() {
    let truth = truth();
    assert_eq!(truth.len(), 401);
    let one = track(&truth, &Config::default(), 1, &Ekf::predict);
    assert_eq!(one.iter().filter(|s| s.measurement.is_some()).count(), 4);
    for (s, t) in one.iter().zip(&truth[1..]) {
        assert_eq!(s.t, t.t);
        assert!((s.estimate.xy() - t.pose.xy()).norm() < 0.1, "at {} s", s.t);
    }
    let (within, mean) = monte_carlo(&truth, &Ekf::predict);
    eprintln!(
        "EKF with F, G: {:.1} % of samples inside, mean NEES {mean:.2}",
        100.0 * within
    );
    assert!(within >= WITHIN, "{within}, mean NEES {mean}");
    assert!((2.0..4.0).contains(&mean), "mean NEES {mean} (3 expected)");

    // The same filter propagating its covariance without F (P <- P + G M
    // G^T): it ignores how the heading's uncertainty moves the position, the
    // classic slip of a hand-made EKF, and is overconfident.
    let without_f = |ekf: &mut Ekf, u: [f64; 2], h: f64| {
        let q: [f64; 5] = ekf.q.into();
        let (q_next, _, g) = generated::paper_diff_drive::discrete_kinematics_jacobians(
            &generated::paper_diff_drive::Params::default(),
            &q,
            &u,
            h,
        );
        let g = SMatrix::<f64, 5, 2>::from_fn(|i, j| g[i][j]);
        ekf.p += g * (Matrix2::identity() * ekf.encoder_variance) * g.transpose();
        ekf.q = q_next.into();
    };
    let (within, mean) = monte_carlo(&truth, &without_f);
    eprintln!(
        "EKF without F: {:.1} % of samples inside, mean NEES {mean:.2}",
        100.0 * within
    );
    assert!(within < 0.5, "{within}");
}
