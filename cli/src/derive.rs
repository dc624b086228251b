//! `chassis derive FILE [--at NAME=VALUE,...] [--json]` (cli.md).

use crate::at;
use crate::error::message;
use crate::output;
use chassis_runtime::report::{self, Numeric};
use serde_json::Value;
use std::path::Path;

/// What `chassis derive` prints besides the derivation.
#[derive(Clone, Copy, Debug, Default)]
pub struct Extras {
    /// `--json`: one JSON object instead of the report for a person.
    pub json: bool,
    /// `--jacobians`: the linearisations too.
    pub jacobians: bool,
}

/// The report for stdout, or the message for stderr.
pub fn run(path: &Path, at_args: &[String], extras: Extras) -> Result<String, String> {
    let src = std::fs::read_to_string(path)
        .map_err(|e| format!("error: cannot read `{}`: {e}", path.display()))?;
    report(&src, &path.display().to_string(), at_args, extras)
}

/// The report for the model text `src`; `origin` names it in error messages.
pub fn report(
    src: &str,
    origin: &str,
    at_args: &[String],
    extras: Extras,
) -> Result<String, String> {
    let model = model_dsl::parse_str(src).map_err(|e| e.render(origin))?;
    let overrides = at::parse_assignments(at_args, "--at")?;
    let derivation = report::derivation(&model, origin).map_err(|e| message(&e))?;
    let jacobians = extras
        .jacobians
        .then(|| crate::jacobians::Jacobians::new(&model, &derivation, origin))
        .transpose()?;
    let inputs: Vec<String> = jacobians.as_ref().map(|j| j.names()).unwrap_or_default();
    let point = report::point(&model, &derivation, &overrides, &inputs).map_err(|e| message(&e))?;
    let values = point.values;
    for warning in report::coordination_warnings(&derivation, &values) {
        eprintln!("warning: {warning}");
    }
    let numeric = Numeric::new(&derivation, &values).map_err(|e| message(&e))?;
    let given = |name: &str| point.given.iter().any(|g| g == name);
    let linearised = jacobians.map(|j| j.report(&values, &given)).transpose()?;
    if let Some((_, _, notes)) = &linearised {
        for note in notes {
            eprintln!("note: {note}");
        }
    }
    Ok(if extras.json {
        let mut object = report::json(&derivation, &values, &numeric);
        if let (Value::Object(map), Some((json, _, _))) = (&mut object, linearised) {
            map.insert("jacobians".into(), json);
        }
        let mut text = serde_json::to_string_pretty(&object).map_err(|e| format!("error: {e}"))?;
        text.push('\n');
        text
    } else {
        let mut text = output::derivation::text(&derivation, &values, &numeric);
        if let Some((_, jacobians, _)) = linearised {
            text.push_str(&jacobians);
        }
        text
    })
}
