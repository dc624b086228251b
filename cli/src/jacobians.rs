//! `chassis derive --jacobians` (cli.md): the kinematic `A`, `B`, and for a
//! robot with dynamics the slipping mode's and the closed loop's, symbolic
//! and at the `--at` point (which robots have which block:
//! `model_dsl::jacobians`). A block left out is named on stderr with why.

use model_dsl::dynamics::check_supported;
use model_dsl::jacobians::{kinematic, slipping_mode, Linearisation, SlippingMode};
use model_dsl::{Derivation, Model, SymMatrix};
use serde_json::{json, Value};
use std::collections::BTreeMap;

/// The linearisations of one model and the names `--at` may give them.
pub struct Jacobians {
    kinematic: Linearisation,
    mode: Option<SlippingMode>,
    /// Why the model has no dynamics blocks, or no closed loop.
    missing: Vec<String>,
}

/// One linearisation evaluated at the point.
struct Evaluated<'a> {
    what: &'static str,
    heading: &'static str,
    l: &'a Linearisation,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
}

impl Jacobians {
    /// The linearisations; errors are rendered with `origin`'s positions.
    pub fn new(model: &Model, derivation: &Derivation, origin: &str) -> Result<Jacobians, String> {
        let render = |e: model_dsl::Error| e.render(origin);
        let mode = slipping_mode(model, derivation).map_err(|e| render(e.into()))?;
        let mut missing = Vec::new();
        match &mode {
            None if model.body.is_none() => missing.push(format!(
                "the dynamics and closed-loop Jacobians are left out: model `{}` has no `body` \
                 block, so no dynamics",
                model.name
            )),
            None => {
                let why = check_supported(model)
                    .err()
                    .map_or_else(String::new, |e| format!(": {e}"));
                missing.push(format!(
                    "the dynamics and closed-loop Jacobians are left out: chassis has no \
                     dynamics for model `{}`{why}",
                    model.name
                ));
            }
            Some(m) if m.closed_loop.is_none() => missing.push(match &model.controller {
                None => format!(
                    "the closed-loop Jacobians are left out: model `{}` has no `controller` block",
                    model.name
                ),
                Some(_) => format!(
                    "the closed-loop Jacobians are left out: the controller's gains or allocation \
                     do not fit the channels of model `{}`'s loop",
                    model.name
                ),
            }),
            Some(_) => {}
        }
        Ok(Jacobians {
            kinematic: kinematic(model, derivation).map_err(|e| render(e.into()))?,
            mode,
            missing,
        })
    }

    /// The input and velocity names `--at` may set beyond the parameters,
    /// the pose and the steering angles: the kinematic inputs, the mobility
    /// velocities, the wheel forces and steering rates, the controller's
    /// integrals and setpoints, each once.
    pub fn names(&self) -> Vec<String> {
        let mut names = self.kinematic.inputs.clone();
        if let Some(mode) = &self.mode {
            let open = &mode.open_loop;
            names.extend(open.state[3..].iter().chain(&open.inputs).cloned());
            if let Some(c) = &mode.closed_loop {
                let l = &c.linearisation;
                names.extend(l.state[open.state.len()..].iter().chain(&l.inputs).cloned());
            }
            names.retain(|n| !mode.steering.contains(n));
        }
        let mut seen = std::collections::BTreeSet::new();
        names.retain(|n| seen.insert(n.clone()));
        names
    }

    /// The JSON object `"jacobians"` and the text for a person, at `values`
    /// (parameters, pose, steering angles and every name of
    /// [`Jacobians::names`]); notes for stderr say what was left out and why.
    /// The dynamics blocks take each coordinated wheel's angle on its
    /// condition (the root nearest the angle the point gives it, where
    /// `given` says it does, as the simulator starts it otherwise): an error
    /// where the condition has no root.
    pub fn report(
        &self,
        values: &BTreeMap<String, f64>,
        given: &dyn Fn(&str) -> bool,
    ) -> Result<(Value, String, Vec<String>), String> {
        let eval =
            |m: &SymMatrix, values: &BTreeMap<String, f64>| -> Result<Vec<Vec<f64>>, String> {
                let n = m
                    .eval(&|s| values.get(s).copied())
                    .map_err(|e| format!("error: cannot evaluate the Jacobians: {e}"))?;
                Ok((0..n.nrows())
                    .map(|i| (0..n.ncols()).map(|j| n[(i, j)]).collect())
                    .collect())
            };
        let mut parts = vec![Evaluated {
            what: "kinematic",
            heading: "kinematic model, A = d(S(q) u)/dq, B = S(q)",
            l: &self.kinematic,
            a: eval(&self.kinematic.a, values)?,
            b: eval(&self.kinematic.b, values)?,
        }];
        let mut notes = self.missing.clone();
        if let Some(mode) = &self.mode {
            let mut point = values.clone();
            mode.coordinate(&mut point, given)
                .map_err(|e| format!("error: the dynamics Jacobians: {e}"))?;
            for c in &mode.coordinated {
                let (asked, on) = (
                    values.get(&c.angle).copied().unwrap_or(0.0),
                    point[&c.angle],
                );
                if (asked - on).abs() > 1e-9 * (1.0 + on.abs()) {
                    notes.push(format!(
                        "the dynamics Jacobians take `{}` = {on} rad, on its coordination \
                         condition, not {asked}",
                        c.angle
                    ));
                }
            }
            let env = |s: &str| point.get(s).copied();
            let stopped = mode
                .stopped_wheel(&env)
                .map_err(|e| format!("error: cannot evaluate the rim speeds: {e}"))?;
            if let Some(wheel) = stopped {
                let eta = mode.open_loop.state[3..mode.open_loop.state.len() - mode.steering.len()]
                    .join(", ");
                notes.push(format!(
                    "the slipping-mode dynamics are left out: wheel `{wheel}` has rim speed 0 at this \
                     point, so its slipping direction is undefined; give the mobility velocities \
                     ({eta}) with `--at`, e.g. `--at {}=0.3`",
                    mode.open_loop.state[3]
                ));
                if mode.closed_loop.is_some() {
                    notes.push(format!(
                        "the closed-loop Jacobians are left out: wheel `{wheel}` has rim speed 0 \
                         at this point"
                    ));
                }
            } else {
                parts.push(Evaluated {
                    what: "dynamics",
                    heading: if mode.steering.is_empty() {
                        "dynamics in the slipping mode, A = dx_dot/dx, B = dx_dot/dF"
                    } else {
                        "dynamics in the slipping mode, A = dx_dot/dx, B = dx_dot/du, u = [F, beta_s_dot]"
                    },
                    l: &mode.open_loop,
                    a: eval(&mode.open_loop.a, &point)?,
                    b: eval(&mode.open_loop.b, &point)?,
                });
                if let Some(c) = &mode.closed_loop {
                    let limit = c
                        .force_limit
                        .eval(&env)
                        .map_err(|e| format!("error: cannot evaluate the force limit: {e}"))?;
                    let saturated = mode.wheels.iter().zip(&c.commands).find_map(|(w, u)| {
                        u.eval(&env)
                            .ok()
                            .filter(|u| u.abs() >= limit)
                            .map(|u| (w, u))
                    });
                    match saturated {
                        Some((wheel, u)) => notes.push(format!(
                            "the closed-loop Jacobians are left out: wheel `{wheel}`'s command \
                             {u:.4} N is at the force limit {limit} N at this point"
                        )),
                        None => parts.push(Evaluated {
                            what: "closed_loop",
                            heading: if mode.steering.is_empty() {
                                "closed loop (PI, no wheel saturated), A = dx_dot/dx, B = dx_dot/dw"
                            } else {
                                "closed loop (PI, no wheel saturated), A = dx_dot/dx, B = dx_dot/du, u = [w, beta_s_dot]"
                            },
                            l: &c.linearisation,
                            a: eval(&c.linearisation.a, &point)?,
                            b: eval(&c.linearisation.b, &point)?,
                        }),
                    }
                }
            }
        }
        let mut object = serde_json::Map::new();
        let mut text = String::from("\nJacobians (conventions.md, linearisation), row-major\n");
        for p in &parts {
            object.insert(p.what.into(), to_json(p));
            text.push_str(&human(p));
        }
        Ok((Value::Object(object), text, notes))
    }
}

fn symbolic(m: &SymMatrix) -> Vec<Vec<String>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m.get(i, j).to_string()).collect())
        .collect()
}

fn to_json(p: &Evaluated) -> Value {
    json!({
        "state": p.l.state,
        "inputs": p.l.inputs,
        "A": {"symbolic": symbolic(&p.l.a), "numeric": p.a},
        "B": {"symbolic": symbolic(&p.l.b), "numeric": p.b},
    })
}

fn human(p: &Evaluated) -> String {
    let rows: Vec<String> = p.l.state.iter().map(|s| format!("{s}_dot")).collect();
    let fmt = |m: &[Vec<f64>]| -> Vec<Vec<String>> {
        m.iter()
            .map(|r| {
                r.iter()
                    .map(|&v| crate::output::table::fixed(v, 6))
                    .collect()
            })
            .collect()
    };
    let mut out = format!("\n{}\nA\n", p.heading);
    out.push_str(&crate::output::table::render(
        &p.l.state,
        &rows,
        &symbolic(&p.l.a),
    ));
    out.push_str("B\n");
    out.push_str(&crate::output::table::render(
        &p.l.inputs,
        &rows,
        &symbolic(&p.l.b),
    ));
    out.push_str("A at the point\n");
    out.push_str(&crate::output::table::render(&p.l.state, &rows, &fmt(&p.a)));
    out.push_str("B at the point\n");
    out.push_str(&crate::output::table::render(
        &p.l.inputs,
        &rows,
        &fmt(&p.b),
    ));
    out
}
