//! Determinism: the same model text derives to the same printed result.

use super::CheckResult;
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
