//! Internal consistency of a derivation, needing no reference: the
//! kinematic model satisfies the constraints, and forward kinematics undoes
//! inverse kinematics on admissible motions.

use super::{CheckResult, Worst, KINEMATIC_TOLERANCE};
use crate::points::{environment, Rng, Values};
use crate::reference::frame::rotation;
use model_dsl::derive::Labeled;
use model_dsl::Derivation;
use nalgebra::{DMatrix, DVector, Vector3};

/// Evaluates a labelled matrix in `env`, naming it in the error.
pub(crate) fn evaluate(what: &str, m: &Labeled, env: &Values) -> Result<DMatrix<f64>, String> {
    m.matrix
        .eval(&|s| env.get(s).copied())
        .map_err(|e| format!("the {what} does not evaluate: {e}"))
}

/// `[v_1, ..]` for a report.
pub(crate) fn show(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("[{}]", parts.join(", "))
}

/// The heading `phi` of configuration `q`.
pub(crate) fn heading(derivation: &Derivation, q: &[f64]) -> f64 {
    derivation
        .coordinates
        .iter()
        .position(|c| c == "phi")
        .map_or(0.0, |i| q[i])
}

/// `A(q) S(q) = 0` at every configuration in `points`: each column of the
/// kinematic model (eq. 19) is an admissible velocity, so every constraint
/// row (eq. 13) annihilates it. Relative to `max|A| max|S|`.
pub fn constraint_consistency(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
) -> CheckResult {
    const CHECK: &str = "constraint-consistency";
    let model = &derivation.robot;
    if points.is_empty() {
        return CheckResult::failed(
            CHECK,
            model,
            KINEMATIC_TOLERANCE,
            "no configuration to check",
        );
    }
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    for q in points {
        let env = environment(derivation, values, q);
        let evaluated = evaluate("constraint matrix", &derivation.constraint_matrix, &env)
            .and_then(|a| {
                Ok((
                    a,
                    evaluate("kinematic model", &derivation.kinematic_model, &env)?,
                ))
            });
        let (a, s) = match evaluated {
            Ok(pair) => pair,
            Err(e) => return CheckResult::failed(CHECK, model, KINEMATIC_TOLERANCE, e),
        };
        if a.ncols() != s.nrows() {
            return CheckResult::failed(
                CHECK,
                model,
                KINEMATIC_TOLERANCE,
                format!(
                    "A(q) has {} columns but S(q) has {} rows",
                    a.ncols(),
                    s.nrows()
                ),
            );
        }
        let residual = &a * &s;
        let scale = (a.amax() * s.amax()).max(f64::MIN_POSITIVE);
        for i in 0..residual.nrows() {
            for j in 0..residual.ncols() {
                worst.compare(residual[(i, j)], 0.0, scale, || {
                    format!(
                        "row `{}`, input `{}`, q = {}",
                        derivation.constraint_matrix.rows[i],
                        derivation.kinematic_model.cols[j],
                        show(q)
                    )
                });
            }
        }
    }
    worst.result(
        CHECK,
        model,
        &format!("A(q) S(q) = 0 at {} configurations", points.len()),
    )
}

/// `forward(inverse(xi)) = xi` for admissible global velocities
/// `xi = R(phi) Sigma eta` with random `eta` in `[-1, 1)^k`: the actuated
/// wheels' rates from the inverse kinematics, fed to the forward
/// kinematics, give the motion back. Relative to `max|xi|`.
///
/// `None` when the derivation has no forward kinematics (`delta_s > 0`, or
/// `J1a Sigma` rank deficient).
pub fn forward_inverse_roundtrip(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
    rng: &mut Rng,
) -> Option<CheckResult> {
    const CHECK: &str = "forward-inverse-roundtrip";
    let forward = derivation.forward_kinematics.as_ref()?;
    let model = &derivation.robot;
    let fail = |e: String| Some(CheckResult::failed(CHECK, model, KINEMATIC_TOLERANCE, e));
    let inverse = &derivation.inverse_kinematics;
    let mut picked = Vec::with_capacity(forward.cols.len());
    for name in &forward.cols {
        match inverse.rows.iter().position(|r| r == name) {
            Some(i) => picked.push(i),
            None => return fail(format!("the inverse kinematics has no row `{name}`")),
        }
    }
    if points.is_empty() {
        return fail("no configuration to check".to_string());
    }
    let mut worst = Worst::new(KINEMATIC_TOLERANCE);
    for q in points {
        let env = environment(derivation, values, q);
        let matrices = (|| {
            Ok::<_, String>((
                evaluate("Sigma", &derivation.sigma, &env)?,
                evaluate("inverse kinematics", inverse, &env)?,
                evaluate("forward kinematics", forward, &env)?,
            ))
        })();
        let (sigma, ik, fk) = match matrices {
            Ok(m) => m,
            Err(e) => return fail(e),
        };
        let eta = DVector::from_vec(rng.vector(sigma.ncols()));
        let body = &sigma * &eta;
        let xi = rotation(heading(derivation, q)) * Vector3::new(body[0], body[1], body[2]);
        let rates = &ik * DVector::from_column_slice(xi.as_slice());
        let wheels = DVector::from_iterator(picked.len(), picked.iter().map(|&i| rates[i]));
        let back = &fk * wheels;
        let scale = xi.amax().max(f64::MIN_POSITIVE);
        for (i, name) in forward.rows.iter().enumerate() {
            worst.compare(back[i], xi[i], scale, || {
                format!("`{name}`, q = {}, eta = {}", show(q), show(eta.as_slice()))
            });
        }
    }
    Some(worst.result(
        CHECK,
        model,
        &format!(
            "forward(inverse(R Sigma eta)) = R Sigma eta at {} configurations",
            points.len()
        ),
    ))
}
