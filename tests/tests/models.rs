//! Every shipped model file parses, and keeps the names the contracts use.

use std::path::{Path, PathBuf};

/// The model files in `models/`, sorted.
fn model_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models");
    model_dsl::model_files(&dir).expect("models/ is readable")
}

#[test]
fn every_shipped_model_parses() {
    let files = model_files();
    assert!(files.len() >= 8, "models/ ships the issue's eight robots");
    for path in files {
        let src = std::fs::read_to_string(&path).unwrap();
        if let Err(e) = model_dsl::parse_str(&src) {
            panic!("{}", e.render(&path.display().to_string()));
        }
    }
}

fn derive_file(stem: &str) -> model_dsl::Derivation {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../models/{stem}.chassis"));
    let model = model_dsl::parse_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    model_dsl::derive(&model).unwrap()
}

/// Campion et al.'s classification, `(delta_m, delta_s)`, of every shipped
/// robot, from its wheels alone: omnidirectional robots have no sliding
/// constraint (3,0); a common axle leaves forward motion and turning (2,0);
/// a steered wheel ahead of an axle moves the centre of rotation (1,1); two
/// steered wheels and no fixed one (1,2); a car's two front wheels count as
/// one coordinated steering angle (1,1); two parallel axles allow only
/// straight motion, (1,0), outside the five classes.
#[test]
fn every_shipped_model_has_its_campion_class() {
    let expected = [
        ("paper_diff_drive", (2, 0), true),
        ("paper_diff_drive_castor", (2, 0), true),
        ("unicycle", (2, 0), true),
        ("tricycle", (1, 1), true),
        ("two_steered", (1, 2), true),
        ("omni3", (3, 0), true),
        ("mecanum4", (3, 0), true),
        ("car", (1, 1), true),
        ("f1tenth", (1, 1), true),
        ("skid_steer4", (1, 0), false),
    ];
    let stems: Vec<String> = model_files()
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    for stem in &stems {
        assert!(
            expected.iter().any(|(s, _, _)| s == stem),
            "add the class of models/{stem}.chassis to this test"
        );
    }
    for (stem, class, campion) in expected {
        let d = derive_file(stem);
        let m = &d.mobility;
        assert_eq!(m.class, class, "{stem}");
        assert_eq!(m.campion, campion, "{stem}");
        assert_eq!(m.degree_of_maneuverability, class.0 + class.1, "{stem}");
    }
    assert_eq!(derive_file("car").steering_coordination.len(), 1);
    assert!(derive_file("tricycle").steering_coordination.is_empty());
}

/// `A(q) S(q) = 0` at random points for every shipped model whose steering
/// needs no coordination (the car's is checked by `verify`'s
/// `constraint-consistency`, which solves the coordination first).
#[test]
fn every_shipped_kinematic_model_satisfies_its_constraints() {
    for path in model_files() {
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        let d = derive_file(&stem);
        if !d.steering_coordination.is_empty() {
            continue;
        }
        let model = model_dsl::parse_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let mut values = model.values(&Default::default()).unwrap();
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
        };
        for _ in 0..20 {
            for c in &d.coordinates {
                values.insert(c.clone(), next());
            }
            let env = |s: &str| values.get(s).copied();
            let a = d.constraint_matrix.matrix.eval(&env).unwrap();
            let s = d.kinematic_model.matrix.eval(&env).unwrap();
            let product = &a * &s;
            assert!(
                product.amax() < 1e-12 * (1.0 + a.amax() * s.amax()),
                "{stem}: {product}"
            );
        }
    }
}
