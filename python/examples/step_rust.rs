//! The Rust side of the single-step benchmark (BENCHMARKS.md): the step
//! `chassis.gym.DriveEnv.step` wraps, timed in Rust: the paper's robot on
//! `track_circle`, its setpoint held for 10 ms of RK4 at 1 ms, then the
//! observation and the reward.
//!
//! `cargo run --release -p chassis-python --example step_rust -- [STEPS]`

use _native::gym::{observe, Task, TARGET};
use chassis_runtime::driven::{Control, Driven};
use std::collections::BTreeMap;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let steps: usize = std::env::args().nth(1).map_or(Ok(200_000), |a| a.parse())?;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/paper_diff_drive.chassis"
    );
    let model = chassis_runtime::load(path.as_ref())?;
    let runtime = chassis_runtime::prepare(&model, path, &BTreeMap::new())?;
    let mut run = Driven::new(&runtime, Control::Setpoint, 1e-3, &BTreeMap::new(), true)?;
    let target: [f64; TARGET] = [0.0, 0.0, 0.0, 0.5, 0.5];
    let mut obs = vec![0.0; 8];
    let mut total = 0.0;
    let mut times = Vec::with_capacity(steps / 1000);
    for _ in 0..steps / 1000 {
        let start = Instant::now();
        for _ in 0..1000 {
            let s = run.step(&[0.5, 0.5], 0.01)?;
            observe(&s.pose, &s.eta, &s.rim_speed, &target, s.t, &mut obs);
            total += Task::TrackCircle.reward(&obs).0;
        }
        times.push(start.elapsed().as_secs_f64() / 1000.0);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "Rust step (Driven::step, observation, reward): median {:.2} us over {} blocks of 1000 (return {total:.3})",
        times[times.len() / 2] * 1e6,
        times.len()
    );
    Ok(())
}
