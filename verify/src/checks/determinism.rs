//! Determinism: the same model text derives to the same printed result and
//! emits the same code.

use super::CheckResult;
use codegen::{Float, Math, Options, Target};
use model_dsl::derive::Labeled;
use model_dsl::Derivation;

/// Parses and derives `source` twice and compares every printed matrix,
/// name, class and note of the two derivations; the deviation is the number
/// of differing printed lines (so the tolerance is 0).
pub fn deterministic_derivation(source: &str) -> CheckResult {
    const CHECK: &str = "deterministic-derivation";
    let print = || -> Result<(String, Vec<String>), String> {
        let model = model_dsl::parse_str(source).map_err(|e| e.to_string())?;
        let derivation = model_dsl::derive(&model).map_err(|e| e.to_string())?;
        Ok((derivation.robot.clone(), printed(&derivation)))
    };
    let (first, second) = match (print(), print()) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return CheckResult::failed(CHECK, "?", 0.0, e),
    };
    let (robot, lines) = first;
    let differing: Vec<usize> = (0..lines.len().max(second.1.len()))
        .filter(|&i| lines.get(i) != second.1.get(i))
        .collect();
    let detail = match differing.first() {
        None => format!("two derivations print the same {} lines", lines.len()),
        Some(&i) => format!(
            "{} printed lines differ, first `{}` against `{}`",
            differing.len(),
            lines.get(i).map_or("", String::as_str),
            second.1.get(i).map_or("", String::as_str)
        ),
    };
    CheckResult::measured(CHECK, &robot, differing.len() as f64, 0.0, detail)
}

/// Every part of a derivation as text, one line per matrix entry.
fn printed(d: &Derivation) -> Vec<String> {
    let mut lines = vec![
        format!("robot {}", d.robot),
        format!("coordinates {:?}", d.coordinates),
        format!("mobility {:?}", d.mobility),
    ];
    let mut matrix = |name: &str, m: &Labeled| {
        lines.push(format!("{name} rows {:?} cols {:?}", m.rows, m.cols));
        for i in 0..m.matrix.nrows() {
            for j in 0..m.matrix.ncols() {
                lines.push(format!("{name}[{i},{j}] = {}", m.matrix.get(i, j)));
            }
        }
    };
    matrix("constraint_matrix", &d.constraint_matrix);
    matrix("c1_star", &d.c1_star);
    matrix("sigma", &d.sigma);
    matrix("kinematic_model", &d.kinematic_model);
    if let Some(f) = &d.forward_kinematics {
        matrix("forward_kinematics", f);
    }
    matrix("inverse_kinematics", &d.inverse_kinematics);
    matrix("rolling_rows", &d.rolling_rows);
    lines.extend(
        d.steering_coordination
            .iter()
            .map(|c| format!("coordination {c} = 0")),
    );
    lines.push(format!("independent steering {:?}", d.independent_steering));
    lines.extend(d.notes.iter().map(|n| format!("note {n}")));
    lines
}

/// Every target `codegen` emits for: `f64` and `f32`, `std` and `libm`.
const TARGETS: [Target; 4] = [
    Target {
        float: Float::F64,
        math: Math::Std,
    },
    Target {
        float: Float::F32,
        math: Math::Std,
    },
    Target {
        float: Float::F64,
        math: Math::Libm,
    },
    Target {
        float: Float::F32,
        math: Math::Libm,
    },
];

/// Emits `source` twice for each target (`f64`/`f32`, `std`/`libm`) with
/// `codegen::generate_source` and compares the two texts byte for byte: the
/// checked-in code and the golden files may only change when the model or
/// the generator does. The deviation is the number of differing lines over
/// all targets (so the tolerance is 0).
pub fn deterministic_codegen(source: &str) -> CheckResult {
    const CHECK: &str = "deterministic-codegen";
    let robot = match model_dsl::parse_str(source) {
        Ok(model) => model.name,
        Err(e) => return CheckResult::failed(CHECK, "?", 0.0, e.to_string()),
    };
    let mut differing = 0;
    let mut first_difference = None;
    let mut bytes = 0;
    for target in TARGETS {
        let options = Options {
            target,
            command: String::new(),
        };
        let emit = || codegen::generate_source(source, &options);
        let (one, two) = match (emit(), emit()) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(e), _) | (_, Err(e)) => {
                let detail = format!("{} {:?}: {e}", target.float_name(), target.math);
                return CheckResult::failed(CHECK, &robot, 0.0, detail);
            }
        };
        bytes += one.len();
        if one == two {
            continue;
        }
        let (a, b): (Vec<&str>, Vec<&str>) = (one.lines().collect(), two.lines().collect());
        for i in 0..a.len().max(b.len()) {
            if a.get(i) != b.get(i) {
                differing += 1;
                first_difference.get_or_insert_with(|| {
                    format!(
                        "{} {:?} line {}: `{}` against `{}`",
                        target.float_name(),
                        target.math,
                        i + 1,
                        a.get(i).unwrap_or(&""),
                        b.get(i).unwrap_or(&"")
                    )
                });
            }
        }
        if differing == 0 {
            differing = 1;
            first_difference = Some(format!(
                "{} {:?}: the texts differ in line endings",
                target.float_name(),
                target.math
            ));
        }
    }
    let detail = match first_difference {
        None => format!(
            "two emissions for each of f64/f32 with std/libm give the same text ({bytes} bytes)"
        ),
        Some(first) => format!("{differing} emitted lines differ, first {first}"),
    };
    CheckResult::measured(CHECK, &robot, f64::from(differing), 0.0, detail)
}
