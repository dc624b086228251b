//! The Rust side of the rollout benchmark (BENCHMARKS.md): the runs
//! `python/benches/rollout.py` makes through `Model.rollout`, driven from
//! Rust through the runtime alone, on a rayon pool of the same size, each
//! thread deriving the model once and keeping every sample of every column.
//!
//! `cargo run --release -p chassis-python --example rollout_rust -- [N] [THREADS]`

use chassis_runtime::model_dsl::sim::Integrator;
use chassis_runtime::{Input, Prepared, Run};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(Ok(1000), |a| a.parse())?;
    let threads: usize = args.next().map_or(Ok(2), |a| a.parse())?;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/paper_diff_drive.chassis"
    );
    let source = chassis_runtime::read(path.as_ref())?;
    // The paper's closed-loop experiment: the unit circle at 0.5 m/s.
    let run = Run {
        duration: 10.0,
        dt: 0.01,
        integrator: Integrator::DormandPrince {
            rtol: 1e-9,
            atol: 1e-12,
        },
        input: Input::Setpoint(BTreeMap::from([("v".into(), 0.5), ("omega".into(), 0.5)])),
        initial: BTreeMap::new(),
        friction: true,
        steer: Vec::new(),
        delta: Vec::new(),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let next = AtomicUsize::new(0);
    let start = Instant::now();
    let per_thread = pool.broadcast(|_| {
        let model = chassis_runtime::parse(&source, path).expect("the model parses");
        let prepared = Prepared::new(&model).expect("the model derives");
        let runtime = chassis_runtime::at(&prepared, path, &BTreeMap::new()).expect("its values");
        let columns = run.columns(&runtime);
        let mut done = Vec::new();
        while next.fetch_add(1, Ordering::Relaxed) < n {
            let mut rows = Vec::with_capacity(columns.len() * 1002);
            run.stream(&runtime, &mut |sample, body| {
                rows.extend(columns.iter().map(|c| c.quantity.number(sample, body)))
            })
            .expect("the run finishes");
            done.push(rows);
        }
        done
    });
    let elapsed = start.elapsed().as_secs_f64();
    let runs: usize = per_thread.iter().map(Vec::len).sum();
    println!("{runs} runs on {threads} threads in {elapsed:.3} s");
    Ok(())
}
