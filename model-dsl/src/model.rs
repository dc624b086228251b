//! A robot as the model language describes it, after parsing and checking.
//!
//! Every value is a symbolic [`Expr`]; parameters stay symbols (so eq. 19
//! reads `r/(2*b)`), and [`Model::values`] gives their numbers. Spans point
//! back into the model file or the `robot!` invocation for error messages.

use crate::expr::{EvalError, Expr};
use proc_macro2::Span;
use std::collections::BTreeMap;

/// A checked robot model.
#[derive(Clone, Debug)]
pub struct Model {
    pub name: String,
    pub name_span: Span,
    /// Parameters in declaration order; a definition may use earlier ones.
    pub params: Vec<Param>,
    /// Wheels in declaration order (this order fixes the coordinates).
    pub wheels: Vec<Wheel>,
    pub body: Option<Body>,
    pub friction: Option<Friction>,
    pub controller: Option<Controller>,
}

/// `NAME = EXPR` in the `params` block.
#[derive(Clone, Debug)]
pub struct Param {
    pub name: String,
    pub value: Expr,
    pub span: Span,
}

/// One wheel of the `wheels` block.
#[derive(Clone, Debug)]
pub struct Wheel {
    pub name: String,
    pub kind: WheelKind,
    /// Angle of the mount point from the robot's X axis.
    pub alpha: Expr,
    /// Distance of the mount point from the robot's reference point.
    pub l: Expr,
    /// The Cartesian placement, when the wheel was given by `x, y`; then
    /// `alpha = atan2(y, x)`, `l = hypot(x, y)` (and a fixed or Swedish
    /// wheel's `beta = yaw + pi/2 - alpha`) by definition.
    pub position: Option<Position>,
    pub radius: Expr,
    pub actuated: bool,
    pub span: Span,
}

/// A wheel's centre (a castor's steering axis) in the robot frame, as data
/// sheets give it.
#[derive(Clone, Debug)]
pub struct Position {
    pub x: Expr,
    pub y: Expr,
    /// A fixed or Swedish wheel's rolling direction, counter-clockwise from
    /// the robot's X axis (`alpha + beta - pi/2`); `None` for the kinds whose
    /// angle is a state, or that have none.
    pub yaw: Option<Expr>,
}

impl Position {
    /// The polar placement `(alpha, l) = (atan2(y, x), hypot(x, y))`.
    pub fn polar(&self) -> (Expr, Expr) {
        (self.y.atan2(&self.x), self.x.hypot(&self.y))
    }

    /// Campion's `beta` of a wheel at this position rolling along `yaw`.
    pub fn beta(&self, yaw: &Expr) -> Expr {
        yaw + &(Expr::pi() / Expr::int(2)) - self.y.atan2(&self.x)
    }
}

/// The wheel kinds of `conventions.md`, with the keys only that kind has.
#[derive(Clone, Debug)]
pub enum WheelKind {
    /// Fixed standard wheel at a constant `beta`.
    Fixed { beta: Expr },
    /// Steered standard wheel; its `beta` is the state `beta_<wheel>`.
    Steered,
    /// Castor with offset `d`; its `beta` is the state `beta_<wheel>`.
    Castor { d: Expr },
    /// Swedish wheel at a constant `beta`, rollers at angle `gamma`.
    Swedish { beta: Expr, gamma: Expr },
    /// Ball caster: no constraint on the chassis.
    Spherical,
}

impl WheelKind {
    /// The keyword in the model language.
    pub fn keyword(&self) -> &'static str {
        match self {
            WheelKind::Fixed { .. } => "fixed",
            WheelKind::Steered => "steered",
            WheelKind::Castor { .. } => "castor",
            WheelKind::Swedish { .. } => "swedish",
            WheelKind::Spherical => "spherical",
        }
    }

    /// Whether the wheel's `beta` is a state of the robot.
    pub fn has_beta_state(&self) -> bool {
        matches!(self, WheelKind::Steered | WheelKind::Castor { .. })
    }

    /// Whether the wheel adds a rolling angle `theta_<wheel>`.
    pub fn has_rolling_angle(&self) -> bool {
        !matches!(self, WheelKind::Spherical)
    }
}

impl Wheel {
    /// The rolling-angle coordinate, `theta_<wheel>`.
    pub fn theta(&self) -> String {
        format!("theta_{}", self.name)
    }

    /// The steering-angle coordinate, `beta_<wheel>`.
    pub fn beta_state(&self) -> String {
        format!("beta_{}", self.name)
    }

    /// A steered wheel's steering angle from straight ahead,
    /// `delta_<wheel>` (conventions.md, "steering from straight ahead").
    pub fn delta_state(&self) -> String {
        format!("delta_{}", self.name)
    }

    /// The `beta` at which a steered wheel points straight ahead (its plane
    /// along the robot's X axis), `pi/2 - alpha`, from which its
    /// `delta = beta - (pi/2 - alpha)` is counted; `None` for the other
    /// kinds, whose angle is a constant or follows the motion.
    pub fn straight_ahead(&self) -> Option<Expr> {
        matches!(self.kind, WheelKind::Steered)
            .then(|| Expr::pi() / Expr::int(2) - self.alpha.clone())
    }

    /// The wheel's `beta`: its constant, or the symbol of its state.
    pub fn beta(&self) -> Expr {
        match &self.kind {
            WheelKind::Fixed { beta } | WheelKind::Swedish { beta, .. } => beta.clone(),
            WheelKind::Steered | WheelKind::Castor { .. } => Expr::sym(self.beta_state()),
            WheelKind::Spherical => Expr::zero(),
        }
    }
}

/// `body { mass, inertia, com }`.
#[derive(Clone, Debug)]
pub struct Body {
    pub mass: Expr,
    /// The moment of inertia about the centre of mass (the vertical axis).
    pub inertia: Expr,
    /// The centre of mass `[X, Y]` in the robot frame; `None` is the
    /// reference point (conventions.md, "centre of mass").
    pub com: Option<[Expr; 2]>,
    pub span: Span,
}

/// `friction { mu_k, mu_s, mu_v, c_s, normal }` (paper eq. 25-29).
#[derive(Clone, Debug)]
pub struct Friction {
    pub mu_k: Expr,
    pub mu_s: Expr,
    pub mu_v: Expr,
    pub c_s: Expr,
    /// Each wheel's normal force; `None` shares `m g` equally by the wheels
    /// (or, with the body's `com`, gives each its static load).
    pub normal: Option<Expr>,
    /// The per-wheel entries `WHEEL { .. }` of actuated wheels, in the
    /// order given, each overriding some of the values above.
    pub overrides: Vec<FrictionOverride>,
    pub span: Span,
}

/// `WHEEL { KEY = EXPR, .. }` inside `friction`: one actuated wheel's own
/// values of some of the block's keys.
#[derive(Clone, Debug)]
pub struct FrictionOverride {
    pub wheel: String,
    /// `mu_k, mu_s, mu_v, c_s, normal` ([`FRICTION_KEYS`]), `None` where
    /// the block's value holds.
    pub values: [Option<Expr>; 5],
    pub span: Span,
}

/// The keys of a friction law, in [`FrictionOverride::values`]' order.
pub const FRICTION_KEYS: [&str; 5] = ["mu_k", "mu_s", "mu_v", "c_s", "normal"];

/// One wheel's friction values: the block's, with its overrides.
#[derive(Clone, Debug, PartialEq)]
pub struct WheelFriction {
    pub mu_k: Expr,
    pub mu_s: Expr,
    pub mu_v: Expr,
    pub c_s: Expr,
    /// The wheel's normal force, where the block or its entry gives one.
    pub normal: Option<Expr>,
}

impl Friction {
    /// The values of wheel `wheel`: its entry's where it has one, the
    /// block's otherwise.
    pub fn of(&self, wheel: &str) -> WheelFriction {
        let own = self.overrides.iter().find(|o| o.wheel == wheel);
        let value = |i: usize, shared: &Expr| {
            own.and_then(|o| o.values[i].clone())
                .unwrap_or_else(|| shared.clone())
        };
        WheelFriction {
            mu_k: value(0, &self.mu_k),
            mu_s: value(1, &self.mu_s),
            mu_v: value(2, &self.mu_v),
            c_s: value(3, &self.c_s),
            normal: own
                .and_then(|o| o.values[4].clone())
                .or_else(|| self.normal.clone()),
        }
    }
}

/// Which velocities the internal PI loop closes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopKind {
    /// One channel per body velocity (`v`, then `omega`).
    Body,
    /// One channel per actuated wheel's rim speed.
    Wheels,
}

/// `controller { loop, kp, ki, force_limit }` (paper Fig. 1, 4).
#[derive(Clone, Debug)]
pub struct Controller {
    pub loop_kind: LoopKind,
    /// One gain for every channel, or one per channel.
    pub kp: Vec<Expr>,
    pub ki: Vec<Expr>,
    pub force_limit: Expr,
    pub span: Span,
}

impl Model {
    /// The parameters' numbers, in declaration order, with `overrides`
    /// replacing definitions (parameters defined from them follow).
    pub fn values(
        &self,
        overrides: &BTreeMap<String, f64>,
    ) -> Result<BTreeMap<String, f64>, EvalError> {
        let mut values = BTreeMap::new();
        for p in &self.params {
            let v = match overrides.get(&p.name) {
                Some(v) => *v,
                None => p.value.eval_checked(&|s| values.get(s).copied())?,
            };
            values.insert(p.name.clone(), v);
        }
        for (k, v) in overrides {
            values.entry(k.clone()).or_insert(*v);
        }
        Ok(values)
    }

    /// The parameter named `name`.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params.iter().find(|p| p.name == name)
    }

    /// The wheel named `name`.
    pub fn wheel(&self, name: &str) -> Option<&Wheel> {
        self.wheels.iter().find(|w| w.name == name)
    }

    /// `expr` with every parameter replaced by its definition, recursively,
    /// so that constant angles such as `alpha = a` with `a = pi/2` simplify
    /// exactly.
    pub fn inline_params(&self, expr: &Expr) -> Expr {
        let mut defs: BTreeMap<&str, Expr> = BTreeMap::new();
        for p in &self.params {
            let inlined = p.value.substitute(&|s| defs.get(s).cloned());
            defs.insert(&p.name, inlined);
        }
        expr.substitute(&|s| defs.get(s).cloned())
    }

    /// The actuated wheels, in declaration order.
    pub fn actuated_wheels(&self) -> impl Iterator<Item = &Wheel> {
        self.wheels.iter().filter(|w| w.actuated)
    }
}
