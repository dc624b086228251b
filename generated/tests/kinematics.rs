//! The checked-in kinematics equal the derivation's matrices at random
//! points: for every model, `inverse_kinematics`, `constraint_residual`,
//! `kinematic_model` and (where it exists) `forward_kinematics` against the
//! symbolic matrices of `model_dsl::derive` evaluated at the model's values.

use model_dsl::derive::Derivation;
use model_dsl::SymMatrix;
use std::collections::BTreeMap;

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    /// Uniform in `[-1, 1)`.
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn vec(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| 3.0 * self.next()).collect()
    }
}

struct Case {
    derivation: Derivation,
    values: BTreeMap<String, f64>,
}

impl Case {
    fn new(stem: &str) -> Case {
        let path = format!("{}/../models/{stem}.chassis", env!("CARGO_MANIFEST_DIR"));
        let src = std::fs::read_to_string(&path).unwrap();
        let model = model_dsl::parse_str(&src).unwrap();
        let derivation = model_dsl::derive(&model).unwrap();
        let values = model.values(&BTreeMap::new()).unwrap();
        Case { derivation, values }
    }

    /// `m(q) v` with the model's values and the coordinates `q`.
    fn apply(&self, m: &SymMatrix, q: &[f64], v: &[f64]) -> Vec<f64> {
        let mut env = self.values.clone();
        for (name, value) in self.derivation.coordinates.iter().zip(q) {
            env.insert(name.clone(), *value);
        }
        let m = m.eval(&|s| env.get(s).copied()).unwrap();
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)] * v[j]).sum())
            .collect()
    }
}

fn assert_close(generated: &[f64], derived: &[f64], what: &str) {
    assert_eq!(generated.len(), derived.len(), "{what}");
    for (g, d) in generated.iter().zip(derived) {
        assert!(
            (g - d).abs() <= 1e-12 * (1.0 + d.abs()),
            "{what}: generated {generated:?}, derived {derived:?}"
        );
    }
}

macro_rules! same_kinematics {
    ($($model:ident: forward_kinematics = $fk:tt;)*) => {
        $(
            #[test]
            fn $model() {
                use generated::$model as g;
                let case = Case::new(stringify!($model));
                let d = &case.derivation;
                assert_eq!(g::COORDINATES.to_vec(), d.coordinates);
                assert_eq!(d.forward_kinematics.is_some(), $fk);
                let p = g::Params::default();
                let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ g::NQ as u64);
                for _ in 0..50 {
                    let q: [f64; g::NQ] = rng.vec(g::NQ).try_into().unwrap();
                    let xi: [f64; 3] = rng.vec(3).try_into().unwrap();
                    assert_close(
                        &g::inverse_kinematics(&p, &q, &xi),
                        &case.apply(&d.inverse_kinematics.matrix, &q, &xi),
                        "inverse_kinematics",
                    );
                    let q_dot: [f64; g::NQ] = rng.vec(g::NQ).try_into().unwrap();
                    assert_close(
                        &g::constraint_residual(&p, &q, &q_dot),
                        &case.apply(&d.constraint_matrix.matrix, &q, &q_dot),
                        "constraint_residual",
                    );
                    let u: [f64; g::NU] = rng.vec(g::NU).try_into().unwrap();
                    assert_close(
                        &g::kinematic_model(&p, &q, &u),
                        &case.apply(&d.kinematic_model.matrix, &q, &u),
                        "kinematic_model",
                    );
                    same_kinematics!(@fk $fk, g, case, d, p, q, rng);
                }
            }
        )*

        /// Adding a model file without a line here fails, so no model goes unchecked.
        #[test]
        fn every_model_is_checked() {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
            let files: Vec<String> = model_dsl::model_files(&root.join("models"))
                .unwrap()
                .iter()
                .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
                .collect();
            assert_eq!(files, [$(stringify!($model)),*]);
        }
    };
    (@fk true, $g:ident, $case:ident, $d:ident, $p:ident, $q:ident, $rng:ident) => {
        let speeds: [f64; $g::NA] = $rng.vec($g::NA).try_into().unwrap();
        let fk = $d.forward_kinematics.as_ref().unwrap();
        assert_close(
            &$g::forward_kinematics(&$p, &$q, &speeds),
            &$case.apply(&fk.matrix, &$q, &speeds),
            "forward_kinematics",
        );
    };
    (@fk false, $g:ident, $case:ident, $d:ident, $p:ident, $q:ident, $rng:ident) => {};
}

same_kinematics! {
    car: forward_kinematics = false;
    f1tenth: forward_kinematics = false;
    mecanum4: forward_kinematics = true;
    omni3: forward_kinematics = true;
    paper_diff_drive: forward_kinematics = true;
    paper_diff_drive_castor: forward_kinematics = true;
    skid_steer4: forward_kinematics = true;
    tricycle: forward_kinematics = false;
    two_steered: forward_kinematics = false;
    unicycle: forward_kinematics = false;
}
