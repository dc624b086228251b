//! The derivation report (`chassis derive`, `Model.derive` in Python): the
//! point the derived matrices are evaluated at, the matrices there, and the
//! one JSON object `chassis derive --json` prints. Built here so that every
//! front end reports the same derivation in the same words.

use crate::names;
use crate::{Error, Field};
use model_dsl::derive::{Derivation, Labeled};
use model_dsl::Model;
use serde_json::{json, Map, Value};
use std::collections::BTreeMap;

/// A model's derivation at a point: what `chassis derive` reports.
#[derive(Clone, Debug)]
pub struct Report {
    pub derivation: Derivation,
    pub point: Point,
    pub numeric: Numeric,
    /// The point's violations of steering coordination conditions
    /// ([`coordination_warnings`]).
    pub warnings: Vec<String>,
}

impl Report {
    /// `model` derived and evaluated at `given` ([`point`], no inputs);
    /// errors in the model name `origin`.
    pub fn new(
        model: &Model,
        origin: &str,
        given: &BTreeMap<String, f64>,
    ) -> Result<Report, Error> {
        let derivation = derivation(model, origin)?;
        let point = point(model, &derivation, given, &[])?;
        let warnings = coordination_warnings(&derivation, &point.values);
        let numeric = Numeric::new(&derivation, &point.values)?;
        Ok(Report {
            derivation,
            point,
            numeric,
            warnings,
        })
    }

    /// The report as `chassis derive --json` prints it ([`json`]).
    pub fn json(&self) -> Value {
        json(&self.derivation, &self.point.values, &self.numeric)
    }
}

/// The point the derived matrices are evaluated at.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Every value a matrix needs: the parameters, the pose, the steering
    /// angles, the caller's `inputs`, and a given forward speed `v` with
    /// the mobility velocity it makes.
    pub values: BTreeMap<String, f64>,
    /// The names the caller gave that are neither an input nor the forward
    /// speed: the parameters, pose coordinates and angles it set.
    pub given: Vec<String>,
}

/// The point at `given` (parameters, pose coordinates, steering angles,
/// and for a robot with one mobility velocity its forward speed `v`, as
/// cli.md's `--at`), every other value the model's or 0. `inputs` are names
/// the caller evaluates as well (the linearisations' inputs), 0 unless given.
pub fn point(
    model: &Model,
    derivation: &Derivation,
    given: &BTreeMap<String, f64>,
    inputs: &[String],
) -> Result<Point, Error> {
    let mut overrides = betas_of_deltas(model, given)?;
    let named_inputs: BTreeMap<String, f64> = inputs
        .iter()
        .filter_map(|n| overrides.remove_entry(n))
        .collect();
    let speed = forward_speed(model, derivation, &mut overrides)?;
    let mut values = evaluation_point(model, &overrides, inputs)?;
    for name in inputs {
        values.insert(name.clone(), named_inputs.get(name).copied().unwrap_or(0.0));
    }
    if let Some(v) = speed {
        let eta = names::eta_of_speed(derivation, &values, v)?;
        values.insert(derivation.sigma.cols[0].clone(), eta);
        values.insert(names::SPEED.into(), v);
    }
    Ok(Point {
        values,
        given: overrides.into_keys().collect(),
    })
}

/// `given` with each steered wheel's `delta_<wheel>` replaced by its
/// `beta_<wheel>` ([`names::betas_of_deltas`]), each wheel straight ahead
/// at the parameters `given` sets.
fn betas_of_deltas(
    model: &Model,
    given: &BTreeMap<String, f64>,
) -> Result<BTreeMap<String, f64>, Error> {
    let params = model.values(given).map_err(|e| Error::Evaluate {
        what: "the parameters",
        reason: e.to_string(),
    })?;
    let mut ahead = Vec::new();
    for w in &model.wheels {
        if let Some(straight) = w.straight_ahead() {
            let value = straight.eval_map(&params).map_err(|e| Error::Evaluate {
                what: "a wheel's angle straight ahead",
                reason: format!("wheel `{}`: {e}", w.name),
            })?;
            ahead.push((w.name.clone(), value));
        }
    }
    names::betas_of_deltas(given, &ahead, Field::Values, &model.name)
}

/// The forward speed `v` that `overrides` gives a robot with one mobility
/// velocity, taken out of them; `v` given with the mobility velocity itself
/// is an error.
fn forward_speed(
    model: &Model,
    derivation: &Derivation,
    overrides: &mut BTreeMap<String, f64>,
) -> Result<Option<f64>, Error> {
    let eta = &derivation.sigma.cols;
    let parameter = model.params.iter().any(|p| p.name == names::SPEED);
    if parameter || !names::speed_of(eta) {
        return Ok(None);
    }
    let Some(v) = overrides.remove(names::SPEED) else {
        return Ok(None);
    };
    if overrides.contains_key(&eta[0]) {
        return Err(Error::SpeedOrEta {
            eta: eta[0].clone(),
        });
    }
    Ok(Some(v))
}

/// The parameters (with `overrides`), the pose and the steering angles (0
/// unless overridden). Unknown names are errors; `also_known` are names
/// the caller takes itself, listed in that error.
fn evaluation_point(
    model: &Model,
    overrides: &BTreeMap<String, f64>,
    also_known: &[String],
) -> Result<BTreeMap<String, f64>, Error> {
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
    if let Some(name) = overrides.keys().find(|n| !known.contains(n)) {
        return Err(Error::UnknownPoint {
            name: name.clone(),
            robot: model.name.clone(),
            known,
            inputs: !also_known.is_empty(),
        });
    }
    let mut values = model.values(overrides).map_err(|e| Error::Evaluate {
        what: "the parameters",
        reason: e.to_string(),
    })?;
    for s in states {
        values.entry(s).or_insert(0.0);
    }
    Ok(values)
}

/// Every derived matrix at a point, row by row.
#[derive(Clone, Debug, PartialEq)]
pub struct Numeric {
    /// `A(q)` of eq. (13).
    pub constraint_matrix: Vec<Vec<f64>>,
    /// `S(q)` of eq. (19).
    pub kinematic_model: Vec<Vec<f64>>,
    pub forward_kinematics: Option<Vec<Vec<f64>>>,
    pub inverse_kinematics: Vec<Vec<f64>>,
}

impl Numeric {
    /// The matrices of `d` at `values`.
    pub fn new(d: &Derivation, values: &BTreeMap<String, f64>) -> Result<Numeric, Error> {
        let eval = |l: &Labeled| -> Result<Vec<Vec<f64>>, Error> {
            let m = l
                .matrix
                .eval(&|s| values.get(s).copied())
                .map_err(|e| Error::Evaluate {
                    what: "the derived matrices",
                    reason: e.to_string(),
                })?;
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
pub fn coordination_warnings(d: &Derivation, values: &BTreeMap<String, f64>) -> Vec<String> {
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

/// A matrix's entries as text, row by row.
pub fn symbolic(l: &Labeled) -> Vec<Vec<String>> {
    (0..l.matrix.nrows())
        .map(|i| {
            (0..l.matrix.ncols())
                .map(|j| l.matrix.get(i, j).to_string())
                .collect()
        })
        .collect()
}

/// The report of `d` at `values` (matrices `n`) as `chassis derive --json`
/// prints it (cli.md): robot, coordinates, the point, the mobility class,
/// and each matrix with its row and column names, symbolic and numeric.
pub fn json(d: &Derivation, values: &BTreeMap<String, f64>, n: &Numeric) -> Value {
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

/// The derivation of `model` (eq. 13 to 19 and the mobility class); errors
/// in the model name `origin`.
pub fn derivation(model: &Model, origin: &str) -> Result<Derivation, Error> {
    model_dsl::derive(model).map_err(|e| Error::model(origin, e.into()))
}
