//! A model file made runnable: its derivation, its dynamics evaluated on a
//! tape, its friction laws and its controller, all at one set of parameter
//! values. This is the reference path `chassis simulate` takes for any model
//! file, with no Rust compiled.
//!
//! [`Prepared`] is the part that does not depend on the values: the
//! derivation and the symbolic dynamics, done once. [`Prepared::runtime`]
//! evaluates it at values, which is cheap, so `chassis dataset` derives a
//! model once and makes a [`Runtime`] per trajectory; [`Runtime::new`] is
//! the two steps in one.

use crate::controller::ControllerPlan;
use crate::derive::Derivation;
use crate::dynamics::{dynamics_of, Dynamics};
use crate::model::{Model, FRICTION_KEYS};
use crate::sim::evaluated::EvaluatedPlant;
use crate::sim::{FrictionLaw, PiConfig, SimError};
use crate::{Error, Expr};
use std::collections::BTreeMap;

/// Everything a simulation of one model needs.
#[derive(Debug)]
pub struct Runtime {
    pub derivation: Derivation,
    pub dynamics: Dynamics,
    /// The values used: the parameters (the model's, with overrides), and
    /// every numeric value of the `body`, `friction` and `controller` blocks
    /// under its [`Prepared::value_names`] name (`friction.mu_k`).
    pub values: BTreeMap<String, f64>,
    pub plant: EvaluatedPlant,
    /// The friction law of each actuated wheel, `None` without a `friction` block.
    pub friction: Option<Vec<FrictionLaw>>,
    /// The internal loop, `None` without a `controller` block.
    pub controller: Option<PiConfig>,
    /// Per angle state ([`Dynamics::angles`]), a steered wheel's `beta`
    /// straight ahead at these values ([`Dynamics::straight_ahead`]); `None`
    /// for a castor.
    pub straight_ahead: Vec<Option<f64>>,
}

impl Runtime {
    /// Derives `model` and evaluates its dynamics with the model's parameter
    /// values, `overrides` replacing some of them (any of
    /// [`Prepared::value_names`]).
    ///
    /// Dynamics exist for every wheel set but an actuated castor, and need a
    /// `body` block.
    pub fn new(model: &Model, overrides: &BTreeMap<String, f64>) -> Result<Runtime, Error> {
        Prepared::new(model)?.runtime(overrides)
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

/// A model derived once, to be evaluated at many values.
///
/// Every numeric value of the `body`, `friction` and `controller` blocks is
/// a symbol of its own in the derived dynamics (`body.mass`,
/// `friction.mu_k`, a wheel's own `friction.rear_left.mu_k`,
/// `controller.kp.omega`), whose value is the block's
/// expression unless a run overrides it. So a block value can be changed
/// like a parameter, without deriving again, and a parameter such as `m`
/// still reaches every block value written in it.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The model with its block values replaced by their symbols.
    model: Model,
    /// Each block value's symbol and the model's expression for it.
    block_values: Vec<(String, Expr)>,
    /// Each controller gain's symbol under the name that sets every channel
    /// (`controller.kp`), when the model has a controller.
    gain_groups: Vec<(String, Vec<String>)>,
    derivation: Derivation,
    dynamics: Dynamics,
}

impl Prepared {
    /// Derives `model` and its dynamics with symbolic block values.
    pub fn new(model: &Model) -> Result<Prepared, Error> {
        crate::dynamics::check_supported(model)?;
        let derivation = crate::derive(model)?;
        let mut symbolic = model.clone();
        let mut block_values = Vec::new();
        let mut symbol = |name: String, expr: &mut Expr| {
            block_values.push((name.clone(), expr.clone()));
            *expr = Expr::sym(name);
        };
        if let Some(body) = &mut symbolic.body {
            symbol("body.mass".into(), &mut body.mass);
            symbol("body.inertia".into(), &mut body.inertia);
            if let Some([x, y]) = &mut body.com {
                symbol("body.com.x".into(), x);
                symbol("body.com.y".into(), y);
            }
        }
        if let Some(f) = &mut symbolic.friction {
            symbol("friction.mu_k".into(), &mut f.mu_k);
            symbol("friction.mu_s".into(), &mut f.mu_s);
            symbol("friction.mu_v".into(), &mut f.mu_v);
            symbol("friction.c_s".into(), &mut f.c_s);
            if let Some(normal) = &mut f.normal {
                symbol("friction.normal".into(), normal);
            }
            for o in &mut f.overrides {
                for (key, value) in FRICTION_KEYS.iter().zip(&mut o.values) {
                    if let Some(value) = value {
                        symbol(format!("friction.{}.{key}", o.wheel), value);
                    }
                }
            }
        }
        let mut dynamics = dynamics_of(&symbolic, &derivation)?;
        let mut gain_groups = Vec::new();
        if let Some(plan) = &mut dynamics.controller {
            let ControllerPlan {
                channels,
                kp,
                ki,
                force_limit,
                ..
            } = plan;
            for (key, gains) in [("kp", kp), ("ki", ki)] {
                let names: Vec<String> = channels
                    .iter()
                    .map(|ch| format!("controller.{key}.{ch}"))
                    .collect();
                for (name, gain) in names.iter().zip(gains.iter_mut()) {
                    symbol(name.clone(), gain);
                }
                gain_groups.push((format!("controller.{key}"), names));
            }
            symbol("controller.force_limit".into(), force_limit);
        }
        Ok(Prepared {
            model: symbolic,
            block_values,
            gain_groups,
            derivation,
            dynamics,
        })
    }

    /// The robot's name.
    pub fn robot(&self) -> &str {
        &self.derivation.robot
    }

    /// Every name a run may override: the parameters in declaration order,
    /// then the block values (`body.mass`, `friction.mu_k`, ...,
    /// `controller.kp` for every channel's gain and `controller.kp.<channel>`
    /// for one).
    pub fn value_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.model.params.iter().map(|p| p.name.clone()).collect();
        for (name, _) in &self.block_values {
            if let Some((group, _)) = self
                .gain_groups
                .iter()
                .find(|(_, members)| members.first() == Some(name))
            {
                names.push(group.clone());
            }
            names.push(name.clone());
        }
        names
    }

    /// The model made runnable with `overrides` replacing some of its
    /// values (names from [`Prepared::value_names`]).
    pub fn runtime(&self, overrides: &BTreeMap<String, f64>) -> Result<Runtime, Error> {
        let known = self.value_names();
        if let Some(bad) = overrides.keys().find(|k| !known.contains(k)) {
            return Err(Error::msg(format!(
                "`{bad}` is not a value of model `{}`; its values are {}",
                self.model.name,
                known
                    .iter()
                    .map(|n| format!("`{n}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        let params: BTreeMap<String, f64> = overrides
            .iter()
            .filter(|(k, _)| self.model.param(k).is_some())
            .map(|(k, v)| (k.clone(), *v))
            .collect();
        let mut values = self
            .model
            .values(&params)
            .map_err(|e| Error::msg(format!("cannot evaluate the parameters: {e}")))?;
        let mut given = overrides.clone();
        for (group, members) in &self.gain_groups {
            if let Some(&v) = overrides.get(group) {
                if let Some(member) = members.iter().find(|m| overrides.contains_key(*m)) {
                    return Err(Error::msg(format!(
                        "`{group}` sets every channel's gain and `{member}` one of them; give one of the two"
                    )));
                }
                for m in members {
                    given.insert(m.clone(), v);
                }
            }
        }
        for (name, expr) in &self.block_values {
            let v = match given.get(name) {
                Some(v) => *v,
                None => expr
                    .eval_map(&values)
                    .map_err(|e| Error::msg(format!("cannot evaluate `{name} = {expr}`: {e}")))?,
            };
            values.insert(name.clone(), v);
        }
        let model = &self.model;
        let dynamics = &self.dynamics;
        let radii: Vec<_> = model.actuated_wheels().map(|w| w.radius.clone()).collect();
        let plant = EvaluatedPlant::new(dynamics, &values, &radii)?;
        let eval = |e: &Expr| {
            e.eval_map(&values)
                .map_err(|err| Error::msg(format!("cannot evaluate `{e}`: {err}")))
        };
        let friction = match &model.friction {
            None => None,
            Some(f) => {
                let laws = dynamics
                    .wheels
                    .iter()
                    .zip(plant.normal_loads())
                    .map(|(wheel, normal)| {
                        let own = f.of(wheel);
                        Ok(FrictionLaw {
                            mu_k: eval(&own.mu_k)?,
                            mu_s: eval(&own.mu_s)?,
                            mu_v: eval(&own.mu_v)?,
                            c_s: eval(&own.c_s)?,
                            normal,
                        })
                    })
                    .collect::<Result<Vec<FrictionLaw>, Error>>()?;
                for law in &laws {
                    law.validate().map_err(|e| {
                        Error::from(syn::Error::new(f.span, SimError::from(e).message))
                    })?;
                }
                Some(laws)
            }
        };
        let controller = match &dynamics.controller {
            None => None,
            Some(c) => Some(PiConfig {
                loop_kind: c.loop_kind,
                kp: c.kp.iter().map(eval).collect::<Result<_, _>>()?,
                ki: c.ki.iter().map(eval).collect::<Result<_, _>>()?,
                force_limit: eval(&c.force_limit)?,
            }),
        };
        let straight_ahead = dynamics
            .straight_ahead
            .iter()
            .map(|e| e.as_ref().map(eval).transpose())
            .collect::<Result<_, _>>()?;
        Ok(Runtime {
            straight_ahead,
            derivation: self.derivation.clone(),
            dynamics: dynamics.clone(),
            values,
            plant,
            friction,
            controller,
        })
    }
}
