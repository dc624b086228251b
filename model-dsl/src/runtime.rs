//! A model file made runnable: its derivation, its dynamics evaluated on a
//! tape, its friction laws and its controller, all at one set of parameter
//! values. This is the reference path `chassis simulate` takes for any model
//! file, with no Rust compiled.

use crate::derive::Derivation;
use crate::dynamics::{dynamics_of, Dynamics};
use crate::model::{LoopKind, Model};
use crate::sim::evaluated::EvaluatedPlant;
use crate::sim::{FrictionLaw, PiConfig, SimError};
use crate::Error;
use std::collections::BTreeMap;

/// Everything a simulation of one model needs.
#[derive(Debug)]
pub struct Runtime {
    pub derivation: Derivation,
    pub dynamics: Dynamics,
    /// The parameter values used (the model's, with overrides).
    pub values: BTreeMap<String, f64>,
    pub plant: EvaluatedPlant,
    /// The friction law of each actuated wheel, `None` without a `friction` block.
    pub friction: Option<Vec<FrictionLaw>>,
    /// The internal loop, `None` without a `controller` block.
    pub controller: Option<PiConfig>,
}

impl Runtime {
    /// Derives `model` and evaluates its dynamics with the model's parameter
    /// values, `overrides` replacing some of them.
    ///
    /// Dynamics exist for robots with `delta_s = 0` (differential drive,
    /// omnidirectional, with any passive castor or spherical wheels); a
    /// steered robot is an error, as is a model without `body`.
    pub fn new(model: &Model, overrides: &BTreeMap<String, f64>) -> Result<Runtime, Error> {
        crate::dynamics::check_supported(model)?;
        let derivation = crate::derive(model)?;
        let dynamics = dynamics_of(model, &derivation)?;
        let values = model
            .values(overrides)
            .map_err(|e| Error::msg(format!("cannot evaluate the parameters: {e}")))?;
        let radii: Vec<_> = model.actuated_wheels().map(|w| w.radius.clone()).collect();
        let plant = EvaluatedPlant::new(&dynamics, &values, &radii)?;
        let eval = |e: &crate::Expr| {
            e.eval_map(&values)
                .map_err(|err| Error::msg(format!("cannot evaluate `{e}`: {err}")))
        };
        let friction = match &model.friction {
            None => None,
            Some(f) => {
                let (mu_k, mu_s, mu_v, c_s) = (
                    eval(&f.mu_k)?,
                    eval(&f.mu_s)?,
                    eval(&f.mu_v)?,
                    eval(&f.c_s)?,
                );
                let laws: Vec<FrictionLaw> = plant
                    .normal_loads()
                    .into_iter()
                    .map(|normal| FrictionLaw {
                        mu_k,
                        mu_s,
                        mu_v,
                        c_s,
                        normal,
                    })
                    .collect();
                for law in &laws {
                    law.validate().map_err(|e| {
                        Error::from(syn::Error::new(f.span, SimError::from(e).message))
                    })?;
                }
                Some(laws)
            }
        };
        let controller = match &model.controller {
            None => None,
            Some(c) => Some({
                let channels = match c.loop_kind {
                    LoopKind::Body => dynamics.eta.clone(),
                    LoopKind::Wheels => dynamics.wheels.clone(),
                };
                for (key, gains) in [("kp", &c.kp), ("ki", &c.ki)] {
                    if gains.len() != 1 && gains.len() != channels.len() {
                        return Err(syn::Error::new(
                            c.span,
                            format!(
                                "`{key}` has {} gains but this robot's loop has {} channels ({}); give one gain, or one per channel",
                                gains.len(),
                                channels.len(),
                                channels.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
                            ),
                        )
                        .into());
                    }
                }
                PiConfig {
                    loop_kind: c.loop_kind,
                    kp: c.kp.iter().map(eval).collect::<Result<_, _>>()?,
                    ki: c.ki.iter().map(eval).collect::<Result<_, _>>()?,
                    force_limit: eval(&c.force_limit)?,
                }
            }),
        };
        Ok(Runtime {
            derivation,
            dynamics,
            values,
            plant,
            friction,
            controller,
        })
    }

    /// The actuated wheels' names, in the order of every per-wheel vector.
    pub fn wheels(&self) -> &[String] {
        &self.dynamics.wheels
    }

    /// The mobility velocities' names (`v`, `v_y`, `omega`), in `eta` order.
    pub fn eta(&self) -> &[String] {
        &self.dynamics.eta
    }
}
