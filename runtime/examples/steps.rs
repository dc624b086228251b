//! The simulation alone: a model file's closed-loop run streamed to a sink
//! that keeps nothing, timed. `chassis simulate` with the same values costs
//! this plus its output; BENCHMARKS.md compares the two (issue 28).
//!
//! ```text
//! cargo run --release -p chassis-runtime --example steps -- \
//!     models/paper_diff_drive.chassis 1000 v=0.5,omega=0.5
//! ```

use chassis_runtime::model_dsl::sim::Integrator;
use chassis_runtime::{Input, Run};
use std::collections::BTreeMap;
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, duration, setpoint] = args.as_slice() else {
        return Err("usage: steps MODEL DURATION NAME=VALUE,...".into());
    };
    let number = |s: &str| s.parse::<f64>().map_err(|e| format!("`{s}`: {e}"));
    let mut named = BTreeMap::new();
    for pair in setpoint.split(',') {
        let (name, value) = pair.split_once('=').ok_or("expected NAME=VALUE")?;
        named.insert(name.to_string(), number(value)?);
    }
    let model = chassis_runtime::load(file.as_ref()).map_err(|e| e.to_string())?;
    let runtime =
        chassis_runtime::prepare(&model, file, &BTreeMap::new()).map_err(|e| e.to_string())?;
    // `chassis simulate`'s defaults: Dormand-Prince at rtol 1e-9, atol 1e-12, 1 ms samples.
    let run = Run {
        duration: number(duration)?,
        dt: 1e-3,
        integrator: Integrator::DormandPrince {
            rtol: 1e-9,
            atol: 1e-12,
        },
        input: Input::Setpoint(named),
        initial: BTreeMap::new(),
        friction: true,
        steer: Vec::new(),
        delta: Vec::new(),
    };
    let start = Instant::now();
    let mut checksum = 0.0;
    let summary = run
        .stream(&runtime, &mut |s, _| checksum += s.pose[0])
        .map_err(|e| e.to_string())?;
    println!(
        "{} samples, {} events in {:.3} s (checksum {checksum})",
        summary.samples,
        summary.events.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
