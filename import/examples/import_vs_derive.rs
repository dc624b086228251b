//! The cost of `chassis import` beside the derivation it feeds: the median
//! time to import a URDF and its YAML, and to derive the model it writes
//! (BENCHMARKS.md, "chassis import").
//!
//! `cargo run --release -p chassis-import --example import_vs_derive -- URDF YAML [IMPORTS] [DERIVATIONS]`

use chassis_import::{import, Options, Source};
use std::time::{Duration, Instant};

fn median(mut times: Vec<Duration>) -> Duration {
    times.sort();
    times[times.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, urdf_path, yaml_path, rest @ ..] = args.as_slice() else {
        eprintln!("usage: import_vs_derive URDF YAML [IMPORTS] [DERIVATIONS]");
        std::process::exit(2);
    };
    let count =
        |i: usize, default: usize| rest.get(i).and_then(|n| n.parse().ok()).unwrap_or(default);
    let (imports, derivations) = (count(0, 1000), count(1, 5));
    let urdf = std::fs::read_to_string(urdf_path).expect("the URDF reads");
    let yaml = std::fs::read_to_string(yaml_path).expect("the YAML reads");
    let options = Options {
        controllers: Some(Source {
            text: &yaml,
            file: yaml_path,
        }),
        ..Options::default()
    };
    let once = || {
        import(
            Source {
                text: &urdf,
                file: urdf_path,
            },
            &options,
        )
        .expect("the URDF imports")
    };
    let model = once().model;
    let import_times: Vec<Duration> = (0..imports)
        .map(|_| {
            let t = Instant::now();
            std::hint::black_box(once());
            t.elapsed()
        })
        .collect();
    let derive_times: Vec<Duration> = (0..derivations)
        .map(|_| {
            let t = Instant::now();
            let parsed = model_dsl::parse_str(&model).expect("the model parses");
            std::hint::black_box(model_dsl::derive(&parsed).expect("the model derives"));
            t.elapsed()
        })
        .collect();
    let (i, d) = (median(import_times), median(derive_times));
    println!(
        "import  median {:>10.1} us over {imports}",
        i.as_secs_f64() * 1e6
    );
    println!(
        "derive  median {:>10.1} us over {derivations}",
        d.as_secs_f64() * 1e6
    );
    println!(
        "import / derive = {:.2e}",
        i.as_secs_f64() / d.as_secs_f64()
    );
}
