//! `derive/<model>`: parse + derive + simplify, one case per file in `models/`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn derive(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("models/ exists")
        .map(|e| e.expect("readable entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "chassis"))
        .collect();
    files.sort();
    let mut group = c.benchmark_group("derive");
    for path in files {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        let src = std::fs::read_to_string(&path).expect("readable model");
        group.bench_function(name, |b| {
            b.iter(|| {
                let model = model_dsl::parse_str(&src).expect("shipped models parse");
                model_dsl::derive(&model).expect("shipped models derive")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, derive);
criterion_main!(benches);
