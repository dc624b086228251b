//! `derive/<model>`: parse + derive + simplify, one case per file in `models/`,
//! and `derive/car_cartesian`: `models/car.chassis` with its wheels placed by
//! `x, y` instead of `(alpha, l)` (issue 24: positions must not cost time).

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
    let car = std::fs::read_to_string(dir.join("car.chassis")).expect("the car's model");
    let cartesian = car_cartesian(&car);
    group.bench_function("car_cartesian", |b| {
        b.iter(|| {
            let model = model_dsl::parse_str(&cartesian).expect("the restated car parses");
            model_dsl::derive(&model).expect("the restated car derives")
        })
    });
    group.finish();
}

/// The shipped car with each `(alpha, l)` placement replaced by the same
/// point's `x, y` (its front wheels at `(sqrt(3) w, -+w)`, 2 w from the
/// reference point at -+30 degrees) and each fixed wheel's `beta` by `yaw = 0`.
fn car_cartesian(polar: &str) -> String {
    let placements = [
        ("alpha = -pi/2, beta = pi, l = w,", "x = 0, y = -w,"),
        ("alpha = pi/2,  beta = 0,  l = w,", "x = 0, y = w,"),
        ("alpha = -pi/6, l = 2*w,", "x = sqrt(3)*w, y = -w,"),
        ("alpha = pi/6,  l = 2*w,", "x = sqrt(3)*w, y = w,"),
    ];
    placements
        .iter()
        .fold(polar.to_string(), |text, (from, to)| {
            assert!(text.contains(from), "the car's wheel `{from}` moved");
            text.replace(from, to)
        })
}

criterion_group!(benches, derive);
criterion_main!(benches);
