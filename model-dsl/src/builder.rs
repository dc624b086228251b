//! A plain-Rust way to make a [`Model`] without model-file text.
//!
//! The builder fills the same syntax tree the parser makes and runs the same
//! validation, so a built model obeys every rule a parsed one does (missing
//! keys, undefined parameters, cycles, `mass > 0`, `mu_s >= mu_k`, ...). A
//! value is a number (made an exact decimal: `0.02` is `1/50`), an [`Expr`],
//! or expression text in the model language (`"2*b"`).
//!
//! ```
//! use model_dsl::builder::{Robot, Wheel};
//!
//! let model = Robot::new("PaperDiffDrive")
//!     .param("r", 0.02)
//!     .param("b", 0.05)
//!     .param_expr("l", "2*b")?
//!     .wheel("right", Wheel::fixed().alpha_expr("-pi/2")?.beta_expr("pi")?.l_expr("b")?.radius_expr("r")?)
//!     .wheel("left", Wheel::fixed().alpha_expr("pi/2")?.beta(0.0).l_expr("b")?.radius_expr("r")?)
//!     .build()?;
//! assert_eq!(model.wheels.len(), 2);
//! assert_eq!(model.params[2].value.to_string(), "2*b");
//! # Ok::<(), model_dsl::Error>(())
//! ```

use crate::error::Error;
use crate::expr::Expr;
use crate::model::{LoopKind, Model};
use crate::parse::{
    no_span, parse_expr_ast, validate, BlockAst, Ctxt, Entries, ExprAst, KeySpec, Kind,
    OverrideAst, Owner, ParamAst, RobotAst, Value, WheelAst, WheelsAst, BODY_KEYS, CONTROLLER_KEYS,
    FRICTION_KEYS, WHEEL_FRICTION_KEYS,
};
use num_rational::BigRational;

/// Something the builder accepts as a value: `f64`, `i64`, [`Expr`], or
/// expression text (`&str`, an error if it does not parse).
pub trait Quantity: sealed::IntoExprAst {}

mod sealed {
    use super::{Error, ExprAst};

    /// The conversion behind [`super::Quantity`], kept out of the public API.
    pub trait IntoExprAst {
        fn into_expr(self) -> Result<ExprAst, Error>;
    }
}

use sealed::IntoExprAst;

impl Quantity for f64 {}

impl IntoExprAst for f64 {
    fn into_expr(self) -> Result<ExprAst, Error> {
        Ok(from_expr(number(self)))
    }
}

/// The shortest decimal that reads back as `v`, exactly (`0.02` is `1/50`);
/// a non-finite float becomes `1/0`, `-1/0` or `0/0`, which validation then
/// reports as not finite.
fn number(v: f64) -> Expr {
    if v.is_nan() {
        return Expr::zero() / Expr::zero();
    }
    if v.is_infinite() {
        return Expr::int(if v > 0.0 { 1 } else { -1 }) / Expr::zero();
    }
    let magnitude = crate::expr::parse_decimal(&v.abs().to_string())
        .or_else(|| BigRational::from_float(v.abs()))
        .map_or_else(Expr::zero, Expr::rational);
    if v < 0.0 {
        -magnitude
    } else {
        magnitude
    }
}

impl Quantity for i64 {}

impl IntoExprAst for i64 {
    fn into_expr(self) -> Result<ExprAst, Error> {
        Ok(from_expr(Expr::int(self)))
    }
}

impl Quantity for &str {}

impl IntoExprAst for &str {
    fn into_expr(self) -> Result<ExprAst, Error> {
        parse_expr_ast(self)
    }
}

impl Quantity for Expr {}

impl IntoExprAst for Expr {
    fn into_expr(self) -> Result<ExprAst, Error> {
        Ok(from_expr(self))
    }
}

impl Quantity for &Expr {}

impl IntoExprAst for &Expr {
    fn into_expr(self) -> Result<ExprAst, Error> {
        Ok(from_expr(self.clone()))
    }
}

/// An expression from Rust code: its symbols have no place in any source.
fn from_expr(expr: Expr) -> ExprAst {
    ExprAst::unspanned(expr, no_span())
}

/// The entries of a wheel or block, in the order they were set.
type Setting = (&'static str, Value);

/// A robot under construction; [`Robot::build`] checks it.
#[derive(Clone, Debug)]
pub struct Robot {
    name: String,
    params: Vec<(String, ExprAst)>,
    wheels: Vec<(String, Wheel)>,
    body: Option<Vec<Setting>>,
    friction: Option<Friction>,
    controller: Option<Vec<Setting>>,
}

impl Robot {
    pub fn new(name: impl Into<String>) -> Robot {
        Robot {
            name: name.into(),
            params: Vec::new(),
            wheels: Vec::new(),
            body: None,
            friction: None,
            controller: None,
        }
    }

    /// `params { name = value }` with a number.
    pub fn param(self, name: &str, value: f64) -> Robot {
        let mut robot = self;
        robot
            .params
            .push((name.to_string(), from_expr(number(value))));
        robot
    }

    /// `params { name = value }` with an expression (any order of definition).
    pub fn param_expr(mut self, name: &str, value: impl Quantity) -> Result<Robot, Error> {
        self.params.push((name.to_string(), value.into_expr()?));
        Ok(self)
    }

    /// A wheel of the `wheels` block; declaration order fixes the coordinates.
    pub fn wheel(mut self, name: &str, wheel: Wheel) -> Robot {
        self.wheels.push((name.to_string(), wheel));
        self
    }

    /// `body { mass, inertia }`.
    pub fn body(mut self, mass: impl Quantity, inertia: impl Quantity) -> Result<Robot, Error> {
        self.body = Some(vec![
            ("mass", Value::Expr(mass.into_expr()?)),
            ("inertia", Value::Expr(inertia.into_expr()?)),
        ]);
        Ok(self)
    }

    /// `friction { .. }`.
    pub fn friction(mut self, friction: Friction) -> Robot {
        self.friction = Some(friction);
        self
    }

    /// `controller { .. }`.
    pub fn controller(mut self, controller: Controller) -> Robot {
        self.controller = Some(controller.settings);
        self
    }

    /// The checked model, or every mistake (as the parser would report it).
    pub fn build(self) -> Result<Model, Error> {
        let cx = Ctxt::new();
        let block = |name: &'static str, keys, settings: Option<Vec<Setting>>| {
            settings.map(|settings| BlockAst {
                span: no_span(),
                entries: entries(&cx, keys, Owner::Block(name), settings),
                overrides: Vec::new(),
            })
        };
        let ast = RobotAst {
            name: self.name,
            name_span: no_span(),
            params: self
                .params
                .into_iter()
                .map(|(name, value)| ParamAst {
                    name,
                    span: no_span(),
                    value: Some(value),
                })
                .collect(),
            wheels: Some(WheelsAst {
                span: no_span(),
                wheels: self
                    .wheels
                    .into_iter()
                    .map(|(name, w)| WheelAst {
                        entries: entries(
                            &cx,
                            w.kind.keys(),
                            Owner::Wheel {
                                name: &name,
                                kind: w.kind,
                            },
                            w.settings,
                        ),
                        name,
                        span: no_span(),
                        kind: Some(w.kind),
                    })
                    .collect(),
            }),
            body: block("body", BODY_KEYS, self.body),
            friction: self.friction.map(|f| {
                let mut block = block("friction", FRICTION_KEYS, Some(f.settings))
                    .expect("a friction block was given");
                block.overrides = f
                    .overrides
                    .into_iter()
                    .map(|(wheel, settings)| OverrideAst {
                        entries: entries(
                            &cx,
                            WHEEL_FRICTION_KEYS,
                            Owner::WheelFriction { wheel: &wheel },
                            settings,
                        ),
                        wheel,
                        span: no_span(),
                    })
                    .collect();
                block
            }),
            controller: block("controller", CONTROLLER_KEYS, self.controller),
        };
        let model = validate(&ast, &cx);
        cx.finish()?;
        model.ok_or_else(|| Error::msg("the model is incomplete"))
    }
}

/// Entries checked as the parser checks them (unknown and repeated keys).
fn entries(cx: &Ctxt, keys: &'static [KeySpec], owner: Owner, settings: Vec<Setting>) -> Entries {
    let mut entries = Entries::new(keys);
    for (key, value) in settings {
        entries.insert(cx, owner, key, no_span(), value);
    }
    entries
}

/// Generates `key(f64)` and `key_expr(impl Quantity)` setters.
macro_rules! setters {
    ($($key:ident, $key_expr:ident, $doc:literal;)*) => {
        $(
            #[doc = concat!("`", stringify!($key), " = value`: ", $doc)]
            pub fn $key(self, value: f64) -> Wheel {
                self.set(stringify!($key), value)
            }

            #[doc = concat!("`", stringify!($key), " = expr`: ", $doc)]
            pub fn $key_expr(self, value: impl Quantity) -> Result<Wheel, Error> {
                let e = value.into_expr()?;
                Ok(self.with(stringify!($key), Value::Expr(e)))
            }
        )*
    };
}

/// One wheel: its kind, then its keys.
#[derive(Clone, Debug)]
pub struct Wheel {
    kind: Kind,
    settings: Vec<Setting>,
}

impl Wheel {
    fn of(kind: Kind) -> Wheel {
        Wheel {
            kind,
            settings: Vec::new(),
        }
    }

    /// `fixed { alpha, beta, l, radius }`.
    pub fn fixed() -> Wheel {
        Wheel::of(Kind::Fixed)
    }

    /// `steered { alpha, l, radius }`.
    pub fn steered() -> Wheel {
        Wheel::of(Kind::Steered)
    }

    /// `castor { alpha, l, d, radius }`.
    pub fn castor() -> Wheel {
        Wheel::of(Kind::Castor)
    }

    /// `swedish { alpha, beta, l, gamma, radius }`.
    pub fn swedish() -> Wheel {
        Wheel::of(Kind::Swedish)
    }

    /// `spherical { alpha, l, radius }`.
    pub fn spherical() -> Wheel {
        Wheel::of(Kind::Spherical)
    }

    fn with(mut self, key: &'static str, value: Value) -> Wheel {
        self.settings.push((key, value));
        self
    }

    fn set(self, key: &'static str, value: f64) -> Wheel {
        self.with(key, Value::Expr(from_expr(number(value))))
    }

    setters! {
        alpha, alpha_expr, "the mount point's angle from the robot's X axis";
        beta, beta_expr, "the wheel plane's angle (fixed and Swedish wheels)";
        l, l_expr, "the mount point's distance from the reference point";
        x, x_expr, "the wheel's position ahead of the reference point (instead of `alpha, l`)";
        y, y_expr, "the wheel's position left of the reference point (instead of `alpha, l`)";
        yaw, yaw_expr, "the rolling direction from the robot's X axis (with `x, y`; fixed and Swedish wheels)";
        d, d_expr, "the castor offset";
        gamma, gamma_expr, "the rollers' angle (Swedish wheels)";
        radius, radius_expr, "the wheel radius";
    }

    /// `actuated = driven` (default: driven for fixed, steered and Swedish
    /// wheels, passive for castor and spherical ones).
    pub fn actuated(self, driven: bool) -> Wheel {
        self.with("actuated", Value::Bool(driven))
    }
}

/// `friction { mu_k, mu_s, mu_v, c_s, normal }` (paper eq. 25-29).
#[derive(Clone, Debug)]
pub struct Friction {
    settings: Vec<Setting>,
    /// Per-wheel entries `WHEEL { .. }`, in the order given.
    overrides: Vec<(String, Vec<Setting>)>,
}

impl Friction {
    /// Kinetic, static and viscous coefficients and the Stribeck shape
    /// `c_s`; the normal force defaults to `m g` shared by the wheels.
    pub fn new(
        mu_k: impl Quantity,
        mu_s: impl Quantity,
        mu_v: impl Quantity,
        c_s: impl Quantity,
    ) -> Result<Friction, Error> {
        Ok(Friction {
            settings: vec![
                ("mu_k", Value::Expr(mu_k.into_expr()?)),
                ("mu_s", Value::Expr(mu_s.into_expr()?)),
                ("mu_v", Value::Expr(mu_v.into_expr()?)),
                ("c_s", Value::Expr(c_s.into_expr()?)),
            ],
            overrides: Vec::new(),
        })
    }

    /// Each wheel's normal force.
    pub fn normal(mut self, normal: impl Quantity) -> Result<Friction, Error> {
        self.settings
            .push(("normal", Value::Expr(normal.into_expr()?)));
        Ok(self)
    }

    /// `WHEEL { key = value }`: actuated wheel `wheel`'s own value of one of
    /// `mu_k, mu_s, mu_v, c_s, normal`, checked as the parser checks it.
    pub fn wheel(
        mut self,
        wheel: &str,
        key: &'static str,
        value: impl Quantity,
    ) -> Result<Friction, Error> {
        let value = Value::Expr(value.into_expr()?);
        match self.overrides.iter_mut().find(|(w, _)| w == wheel) {
            Some((_, settings)) => settings.push((key, value)),
            None => self.overrides.push((wheel.to_string(), vec![(key, value)])),
        }
        Ok(self)
    }
}

/// `controller { loop, kp, ki, force_limit }` (paper Fig. 1, 4).
#[derive(Clone, Debug)]
pub struct Controller {
    settings: Vec<Setting>,
}

impl Controller {
    /// A PI loop on `loop_kind`'s channels. `kp` and `ki` hold one gain for
    /// every channel or one per channel (`v`, `omega` for the body loop;
    /// actuated wheels in declaration order for the wheel loop).
    pub fn new<Q: Quantity>(
        loop_kind: LoopKind,
        kp: impl IntoIterator<Item = Q>,
        ki: impl IntoIterator<Item = Q>,
        force_limit: impl Quantity,
    ) -> Result<Controller, Error> {
        let kp = kp
            .into_iter()
            .map(Q::into_expr)
            .collect::<Result<Vec<_>, _>>()?;
        let ki = ki
            .into_iter()
            .map(Q::into_expr)
            .collect::<Result<Vec<_>, _>>()?;
        if kp.is_empty() || ki.is_empty() {
            return Err(Error::msg(
                "a controller needs at least one gain in `kp` and in `ki`",
            ));
        }
        Ok(Controller {
            settings: vec![
                ("loop", Value::Loop(loop_kind)),
                ("kp", Value::Gains(kp)),
                ("ki", Value::Gains(ki)),
                ("force_limit", Value::Expr(force_limit.into_expr()?)),
            ],
        })
    }
}
