//! `chassis derive FILE [--at NAME=VALUE,...] [--json]` (cli.md).

use crate::at;
use crate::error::message;
use chassis_runtime::names;
use model_dsl::derive::{Derivation, Labeled};
use model_dsl::Model;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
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
/// The forward speed `--at v=..` names for a robot with one mobility
/// velocity (cli.md, as `chassis simulate` takes it), taken out of
/// `overrides`; `v` given with the mobility velocity itself is an error.
fn forward_speed(
    model: &Model,
    derivation: &Derivation,
    overrides: &mut BTreeMap<String, f64>,
) -> Result<Option<f64>, String> {
    let eta = &derivation.sigma.cols;
    let parameter = model.params.iter().any(|p| p.name == names::SPEED);
    if parameter || !names::speed_of(eta) {
        return Ok(None);
    }
    let Some(v) = overrides.remove(names::SPEED) else {
        return Ok(None);
    };
    if overrides.contains_key(&eta[0]) {
        return Err(format!(
            "error: `--at`: give the robot's velocity as its forward speed `v` or as `{}`, one of them",
            eta[0]
        ));
    }
    Ok(Some(v))
}

pub fn report(
    src: &str,
    origin: &str,
    at_args: &[String],
    extras: Extras,
) -> Result<String, String> {
    let model = model_dsl::parse_str(src).map_err(|e| e.render(origin))?;
    let mut overrides = at::betas_of_deltas(&model, &at::parse_assignments(at_args, "--at")?)?;
    let derivation =
        model_dsl::derive(&model).map_err(|e| model_dsl::Error::from(e).render(origin))?;
    let jacobians = extras
        .jacobians
        .then(|| crate::jacobians::Jacobians::new(&model, &derivation, origin))
        .transpose()?;
    let inputs: Vec<String> = jacobians.as_ref().map(|j| j.names()).unwrap_or_default();
    let named_inputs: BTreeMap<String, f64> = inputs
        .iter()
        .filter_map(|n| overrides.remove_entry(n))
        .collect();
    let speed = forward_speed(&model, &derivation, &mut overrides)?;
    let mut values = at::evaluation_point(&model, &overrides, &inputs)?;
    for name in &inputs {
        values.insert(name.clone(), named_inputs.get(name).copied().unwrap_or(0.0));
    }
    if let Some(v) = speed {
        let eta = names::eta_of_speed(&derivation, &values, v).map_err(|e| message(&e))?;
        values.insert(derivation.sigma.cols[0].clone(), eta);
        values.insert(names::SPEED.into(), v);
    }
    for warning in coordination_warnings(&derivation, &values) {
        eprintln!("warning: {warning}");
    }
    let numeric = Numeric::new(&derivation, &values)?;
    let given = |name: &str| overrides.contains_key(name);
    let linearised = jacobians.map(|j| j.report(&values, &given)).transpose()?;
    if let Some((_, _, notes)) = &linearised {
        for note in notes {
            eprintln!("note: {note}");
        }
    }
    Ok(if extras.json {
        let mut object = to_json(&derivation, &values, &numeric);
        if let (Value::Object(map), Some((json, _, _))) = (&mut object, linearised) {
            map.insert("jacobians".into(), json);
        }
        let mut text = serde_json::to_string_pretty(&object).map_err(|e| format!("error: {e}"))?;
        text.push('\n');
        text
    } else {
        let mut text = human(&derivation, &values, &numeric);
        if let Some((_, jacobians, _)) = linearised {
            text.push_str(&jacobians);
        }
        text
    })
}

/// Every derived matrix evaluated at the point asked for.
struct Numeric {
    constraint_matrix: Vec<Vec<f64>>,
    kinematic_model: Vec<Vec<f64>>,
    forward_kinematics: Option<Vec<Vec<f64>>>,
    inverse_kinematics: Vec<Vec<f64>>,
}

impl Numeric {
    fn new(d: &Derivation, values: &BTreeMap<String, f64>) -> Result<Numeric, String> {
        let eval = |l: &Labeled| -> Result<Vec<Vec<f64>>, String> {
            let m = l
                .matrix
                .eval(&|s| values.get(s).copied())
                .map_err(|e| format!("error: cannot evaluate the derived matrices: {e}"))?;
            Ok((0..m.nrows())
                .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
                .collect())
        };
        Ok(Numeric {
            constraint_matrix: eval(&d.constraint_matrix)?,
            kinematic_model: eval(&d.kinematic_model)?,
            forward_kinematics: d.forward_kinematics.as_ref().map(eval).transpose()?,
            inverse_kinematics: eval(&d.inverse_kinematics)?,
        })
    }
}

/// Warnings for a point that violates a steering coordination condition.
fn coordination_warnings(d: &Derivation, values: &BTreeMap<String, f64>) -> Vec<String> {
    d.steering_coordination
        .iter()
        .filter_map(|c| {
            let v = c.eval(&|s| values.get(s).copied()).ok()?;
            (v.abs() > 1e-9).then(|| {
                format!(
                    "the steering angles violate the coordination `{c} = 0` (it is {v:.6} here); the numeric matrices are not admissible motions"
                )
            })
        })
        .collect()
}

fn symbolic(l: &Labeled) -> Vec<Vec<String>> {
    (0..l.matrix.nrows())
        .map(|i| {
            (0..l.matrix.ncols())
                .map(|j| l.matrix.get(i, j).to_string())
                .collect()
        })
        .collect()
}

fn to_json(d: &Derivation, values: &BTreeMap<String, f64>, n: &Numeric) -> Value {
    let mut at = Map::new();
    for (k, v) in values {
        at.insert(k.clone(), json!(v));
    }
    let mut out = Map::new();
    out.insert("robot".into(), json!(d.robot));
    out.insert("coordinates".into(), json!(d.coordinates));
    out.insert("at".into(), Value::Object(at));
    out.insert(
        "mobility".into(),
        json!({
            "degree_of_mobility": d.mobility.degree_of_mobility,
            "degree_of_steerability": d.mobility.degree_of_steerability,
            "degree_of_maneuverability": d.mobility.degree_of_maneuverability,
            "class": format!("({},{})", d.mobility.class.0, d.mobility.class.1),
            "campion": d.mobility.campion,
            "note": d.mobility.note,
        }),
    );
    out.insert(
        "constraint_matrix".into(),
        json!({
            "rows": d.constraint_matrix.rows,
            "columns": d.constraint_matrix.cols,
            "symbolic": symbolic(&d.constraint_matrix),
            "numeric": n.constraint_matrix,
        }),
    );
    out.insert(
        "kinematic_model".into(),
        json!({
            "inputs": d.kinematic_model.cols,
            "outputs": d.kinematic_model.rows,
            "symbolic": symbolic(&d.kinematic_model),
            "numeric": n.kinematic_model,
        }),
    );
    if let (Some(fk), Some(num)) = (&d.forward_kinematics, &n.forward_kinematics) {
        out.insert(
            "forward_kinematics".into(),
            json!({
                "inputs": fk.cols,
                "outputs": fk.rows,
                "symbolic": symbolic(fk),
                "numeric": num,
            }),
        );
    }
    out.insert(
        "inverse_kinematics".into(),
        json!({
            "inputs": d.inverse_kinematics.cols,
            "outputs": d.inverse_kinematics.rows,
            "symbolic": symbolic(&d.inverse_kinematics),
            "numeric": n.inverse_kinematics,
        }),
    );
    if !d.steering_coordination.is_empty() {
        out.insert(
            "steering_coordination".into(),
            json!(d
                .steering_coordination
                .iter()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()),
        );
    }
    out.insert("notes".into(), json!(d.notes));
    Value::Object(out)
}

fn human(d: &Derivation, values: &BTreeMap<String, f64>, n: &Numeric) -> String {
    let m = &d.mobility;
    let mut out = format!(
        "robot {}\n\nmobility class ({},{}): degree of mobility {}, steerability {}, maneuverability {}{}\n",
        d.robot,
        m.class.0,
        m.class.1,
        m.degree_of_mobility,
        m.degree_of_steerability,
        m.degree_of_maneuverability,
        if m.campion { "" } else { " (outside Campion's five classes)" },
    );
    if let Some(note) = &m.note {
        out.push_str(&format!("note: {note}\n"));
    }
    for c in &d.steering_coordination {
        out.push_str(&format!("steering coordination: {c} = 0\n"));
    }
    out.push_str("\nconstraint matrix, A(q) q_dot = 0 (paper eq. 13 form)\n");
    let cols: Vec<String> = d
        .constraint_matrix
        .cols
        .iter()
        .map(|c| format!("{c}_dot"))
        .collect();
    out.push_str(&crate::output::table::render(
        &cols,
        &d.constraint_matrix.rows,
        &symbolic(&d.constraint_matrix),
    ));
    out.push_str(&format!(
        "\nkinematic model, q_dot = S(q) u (paper eq. 19 form), u = [{}]\n",
        d.kinematic_model.cols.join(", ")
    ));
    out.push_str(&crate::output::table::render(
        &d.kinematic_model.cols,
        &d.kinematic_model.rows,
        &symbolic(&d.kinematic_model),
    ));
    if let Some(fk) = &d.forward_kinematics {
        out.push_str("\nforward kinematics, actuated wheel speeds to global velocity\n");
        out.push_str(&crate::output::table::render(
            &fk.cols,
            &fk.rows,
            &symbolic(fk),
        ));
    }
    let ik = &d.inverse_kinematics;
    out.push_str("\ninverse kinematics, global velocity to wheel speeds\n");
    out.push_str(&crate::output::table::render(
        &ik.cols,
        &ik.rows,
        &symbolic(ik),
    ));
    let point: Vec<String> = values.iter().map(|(k, v)| format!("{k} = {v}")).collect();
    out.push_str(&format!("\nat {}:\n", point.join(", ")));
    let fmt = |rows: &[Vec<f64>]| -> Vec<Vec<String>> {
        rows.iter()
            .map(|r| {
                r.iter()
                    .map(|&v| crate::output::table::fixed(v, 6))
                    .collect()
            })
            .collect()
    };
    out.push_str(&crate::output::table::render(
        &cols,
        &d.constraint_matrix.rows,
        &fmt(&n.constraint_matrix),
    ));
    out.push('\n');
    out.push_str(&crate::output::table::render(
        &d.kinematic_model.cols,
        &d.kinematic_model.rows,
        &fmt(&n.kinematic_model),
    ));
    for note in &d.notes {
        out.push_str(&format!("\nnote: {note}"));
    }
    if !d.notes.is_empty() {
        out.push('\n');
    }
    out
}
