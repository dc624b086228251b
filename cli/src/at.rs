//! `--at NAME=VALUE,...`: the point at which derived matrices are evaluated.

use model_dsl::Expr;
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
