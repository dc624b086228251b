//! The bare simulation of a spec's trajectories, for BENCHMARKS.md: the
//! same draws, runtimes and runs as `chassis dataset`, on one thread, with
//! only the `simulate_each` calls timed and the samples dropped.
//!
//! `cargo run --release -p dataset --example bare -- datasets/paper_friction.toml [TRAJECTORIES]`
//!
//! `chassis dataset SPEC --jobs 1` divided by the simulation time printed
//! here is what the pipeline (drawing, checking, Parquet, files) costs on
//! top of the simulation.

use dataset::{with_prepared, Dataset};
use model_dsl::sim::{simulate_each, Sample};
use std::time::{Duration, Instant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let spec = args.next().ok_or("usage: bare SPEC.toml [TRAJECTORIES]")?;
    let dataset = Dataset::open(spec.as_ref())?;
    let count = match args.next() {
        Some(n) => n.parse()?,
        None => dataset.spec.trajectories,
    };
    let started = Instant::now();
    let (mut simulating, mut preparing, mut samples) = (Duration::ZERO, Duration::ZERO, 0u64);
    with_prepared(
        &dataset,
        |prepared| -> Result<(), Box<dyn std::error::Error>> {
            for k in 0..count {
                let before = Instant::now();
                let (draw, runtime) = dataset.draw(prepared, k)?;
                let Ok((scenario, config)) = dataset.run(&draw).plan(&runtime) else {
                    continue;
                };
                let start = Instant::now();
                preparing += start - before;
                let _ = simulate_each(&runtime.plant, &scenario, &config, &mut |s: &Sample| {
                    samples += u64::from(s.t >= 0.0);
                });
                simulating += start.elapsed();
            }
            Ok(())
        },
    )??;
    println!(
        "{count} trajectories, {samples} samples: simulation {:.3} s ({:.1} trajectories/s), draws and runtimes {:.3} s, all {:.3} s",
        simulating.as_secs_f64(),
        count as f64 / simulating.as_secs_f64(),
        preparing.as_secs_f64(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
