//! The results of `verify`'s checks for a person (a table) or a program
//! (one JSON object).

use verify::CheckResult;

/// The table: model, check, result, max deviation, tolerance, then the
/// failed checks' details below it.
pub fn table(results: &[CheckResult]) -> String {
    let header = ["model", "check", "result", "max deviation", "tolerance"].map(String::from);
    let rows: Vec<[String; 5]> = results
        .iter()
        .map(|r| {
            [
                r.model.clone(),
                r.check.clone(),
                if r.passed { "pass" } else { "FAIL" }.to_string(),
                deviation(r.max_deviation),
                format!("{:.0e}", r.tolerance),
            ]
        })
        .collect();
    let mut widths = header.clone().map(|h| h.len());
    for row in &rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.len());
        }
    }
    let line = |cells: &[String; 5]| {
        let padded: Vec<String> = cells
            .iter()
            .zip(widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        format!("{}\n", padded.join("  ").trim_end())
    };
    let mut text = line(&header);
    for row in &rows {
        text.push_str(&line(row));
    }
    let passed = results.iter().filter(|r| r.passed).count();
    text.push_str(&format!("\n{passed} of {} checks passed\n", results.len()));
    for r in results.iter().filter(|r| !r.passed) {
        text.push_str(&format!("\nFAIL {} ({}): {}\n", r.check, r.model, r.detail));
    }
    text
}

/// One JSON object: `passed` (every check), `results` with one object per
/// check (`max_deviation` is `null` when the check could not compare).
pub fn to_json(results: &[CheckResult]) -> String {
    let list: Vec<serde_json::Value> = results
        .iter()
        .map(|r| {
            serde_json::json!({
                "model": r.model,
                "check": r.check,
                "passed": r.passed,
                "max_deviation": if r.max_deviation.is_finite() { Some(r.max_deviation) } else { None },
                "tolerance": r.tolerance,
                "detail": r.detail,
            })
        })
        .collect();
    let object = serde_json::json!({
        "passed": results.iter().all(|r| r.passed),
        "results": list,
    });
    format!("{object:#}\n")
}

/// A deviation for people: `-` when the check could not compare.
fn deviation(d: f64) -> String {
    if d.is_finite() {
        format!("{d:.2e}")
    } else {
        "-".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(check: &str, passed: bool, max_deviation: f64) -> CheckResult {
        CheckResult {
            check: check.to_string(),
            model: "Robot".to_string(),
            passed,
            max_deviation,
            tolerance: 1e-9,
            detail: "compared".to_string(),
        }
    }

    #[test]
    fn table_has_one_row_per_check_and_lists_failures() {
        let text = table(&[
            result("constraint-consistency", true, 1e-17),
            result("reference-constraints", false, 2.0),
        ]);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "model  check                   result  max deviation  tolerance"
        );
        assert_eq!(
            lines[1],
            "Robot  constraint-consistency  pass    1.00e-17       1e-9"
        );
        assert_eq!(
            lines[2],
            "Robot  reference-constraints   FAIL    2.00e0         1e-9"
        );
        assert!(text.contains("1 of 2 checks passed"));
        assert!(text.contains("FAIL reference-constraints (Robot): compared"));
    }

    #[test]
    fn json_gives_null_for_a_check_that_could_not_compare() {
        let text = to_json(&[result("parse", false, f64::INFINITY)]);
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(value["passed"], false);
        assert_eq!(value["results"][0]["check"], "parse");
        assert!(value["results"][0]["max_deviation"].is_null());
    }
}
