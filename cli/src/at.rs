//! `--at NAME=VALUE,...`: the point at which derived matrices are evaluated.

use crate::error::message;
use chassis_runtime::{names, Field};
use model_dsl::{Expr, Model};
use std::collections::BTreeMap;

/// Parses every `--at` argument into one map; values may be expressions of
/// numbers and `pi` (`phi=pi/4`).
pub fn parse_assignments(args: &[String], flag: &str) -> Result<BTreeMap<String, f64>, String> {
    let mut values = BTreeMap::new();
    for arg in args {
        for item in arg.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item
                .split_once('=')
                .ok_or_else(|| format!("error: `{flag} {item}`: expected `NAME=VALUE`"))?;
            let name = name.trim();
            if name.is_empty() {
                return Err(format!("error: `{flag} {item}`: the name is empty"));
            }
            let value =
                parse_number(value.trim()).map_err(|e| format!("error: `{flag} {item}`: {e}"))?;
            if values.insert(name.to_string(), value).is_some() {
                return Err(format!("error: `{flag}` names `{name}` twice"));
            }
        }
    }
    Ok(values)
}

/// A number or a constant expression (`0.3`, `-pi/2`). A plain decimal
/// literal is read as Rust reads it, the nearest float, so a value printed
/// in Rust's shortest round-trip form (as the CSV and Parquet files hold
/// them) comes back to the last bit.
pub fn parse_number(text: &str) -> Result<f64, String> {
    let plain = text
        .strip_prefix('-')
        .unwrap_or(text)
        .chars()
        .all(|c| c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+'));
    if plain {
        if let Ok(v) = text.parse::<f64>() {
            if v.is_finite() {
                return Ok(v);
            }
        }
    }
    let expr: Expr = model_dsl::parse_expr(text).map_err(|e| e.message().to_string())?;
    let v = expr
        .eval(&|_| None)
        .map_err(|e| format!("`{text}` is not a number ({e})"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("`{text}` is not finite"))
    }
}

/// `overrides` with each steered wheel's `delta_<wheel>` replaced by its
/// `beta_<wheel>` ([`names::betas_of_deltas`]), each wheel straight ahead
/// at the parameters `overrides` gives.
pub fn betas_of_deltas(
    model: &Model,
    overrides: &BTreeMap<String, f64>,
) -> Result<BTreeMap<String, f64>, String> {
    let params = model
        .values(overrides)
        .map_err(|e| format!("error: cannot evaluate the parameters: {e}"))?;
    let mut ahead = Vec::new();
    for w in &model.wheels {
        if let Some(straight) = w.straight_ahead() {
            let value = straight.eval_map(&params).map_err(|e| {
                format!(
                    "error: cannot evaluate wheel `{}`'s angle straight ahead: {e}",
                    w.name
                )
            })?;
            ahead.push((w.name.clone(), value));
        }
    }
    names::betas_of_deltas(overrides, &ahead, Field::Values, &model.name).map_err(|e| message(&e))
}

/// Every value a derived matrix needs: the parameters (with overrides), the
/// pose and the steering angles `beta_<wheel>` (0 unless overridden: `derive
/// --at` reads an unnamed angle as Campion's `beta = 0`, not straight ahead). Unknown names are
/// errors; `also_known` are names the caller takes itself (the inputs of
/// `--jacobians`), listed in that error.
pub fn evaluation_point(
    model: &Model,
    overrides: &BTreeMap<String, f64>,
    also_known: &[String],
) -> Result<BTreeMap<String, f64>, String> {
    let mut known: Vec<String> = model.params.iter().map(|p| p.name.clone()).collect();
    let states: Vec<String> = ["x", "y", "phi"]
        .iter()
        .map(|s| s.to_string())
        .chain(
            model
                .wheels
                .iter()
                .filter(|w| w.kind.has_beta_state())
                .map(|w| w.beta_state()),
        )
        .collect();
    known.extend(states.iter().cloned());
    known.extend(
        model
            .wheels
            .iter()
            .filter(|w| w.straight_ahead().is_some())
            .map(|w| w.delta_state()),
    );
    known.extend(also_known.iter().cloned());
    for name in overrides.keys() {
        if !known.contains(name) {
            let inputs = if also_known.is_empty() { "" } else { ", input" };
            return Err(format!(
                "error: `--at {name}=..`: `{name}` is not a parameter, pose coordinate{inputs} or steering angle of `{}`; known names: {}",
                model.name,
                known.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ")
            ));
        }
    }
    let mut values = model
        .values(overrides)
        .map_err(|e| format!("error: cannot evaluate the parameters: {e}"))?;
    for s in states {
        values.entry(s).or_insert(0.0);
    }
    Ok(values)
}
