//! The emitted dynamics and `step`: the model, as straight-line functions
//! lowered from the symbolic dynamics ([`model_dsl::dynamics::Dynamics`]),
//! and the stepping algorithm's view of it, an implementation of
//! `chassis_sim::Plant`. The algorithm itself (friction, stick/slip modes,
//! located events, the PI loop, RK4) is not emitted: `step` and
//! `initial_state` call `chassis_sim`, the crate `chassis simulate` runs
//! too.
//!
//! The functions: the mass matrix and its exact inverse, the force map, the
//! bias `Sigma^T (omega x m v)`, `Sigma eta`, the rim speeds, the
//! accelerations of eq. (21), (24) generalised, the wheel radii, the
//! friction coefficients and normal loads, the PI gains, the force limit
//! and the allocation `pinv(force_map)`.
//!
//! Only robots with dynamics get a step: no steered wheel (`delta_s = 0`), no
//! actuated castor, and a `body` block, the robots `Runtime::new` accepts.

use crate::emit::{lower, OpCounts};
use crate::target::Target;
use model_dsl::derive::Derivation;
use model_dsl::dynamics::{dynamics_of, net_force_symbol};
use model_dsl::model::{LoopKind, WheelKind};
use model_dsl::sym::normal::canonical;
use model_dsl::{Expr, Model, SymMatrix};
use proc_macro2::{Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// The name of the stepping crate as the emitted code calls it.
pub const CRATE: &str = "chassis_sim";

/// Why a model gets no `step`, for the module's doc; `None` when it gets one.
pub fn missing_dynamics(model: &Model) -> Option<String> {
    if let Some(w) = model
        .wheels
        .iter()
        .find(|w| matches!(w.kind, WheelKind::Steered))
    {
        return Some(format!(
            "wheel `{}` is steered: dynamics exist only for robots without steered wheels, \
             so this module has kinematics only",
            w.name
        ));
    }
    if let Some(w) = model
        .actuated_wheels()
        .find(|w| matches!(w.kind, WheelKind::Castor { .. }))
    {
        return Some(format!(
            "wheel `{}` is an actuated castor, which the dynamics do not cover, so this \
             module has kinematics only",
            w.name
        ));
    }
    if model.body.is_none() {
        return Some("the model has no `body` block, so this module has kinematics only".into());
    }
    None
}

/// The step's items for `model` and what its functions cost, or `None`
/// when the model has no dynamics ([`missing_dynamics`]). `params` maps
/// each parameter to its code (`p.m`).
pub fn generate(
    model: &Model,
    derivation: &Derivation,
    params: &[(String, TokenStream)],
    target: Target,
) -> syn::Result<Option<Step>> {
    if missing_dynamics(model).is_some() {
        return Ok(None);
    }
    let span = model.name_span;
    let actuated: Vec<String> = model.actuated_wheels().map(|w| w.name.clone()).collect();
    let dynamics = dynamics_of(model, derivation)?;
    let net: Vec<String> = actuated.iter().map(|w| net_force_symbol(w)).collect();
    for (name, what) in dynamics
        .eta
        .iter()
        .map(|n| (n, "a mobility velocity"))
        .chain(net.iter().map(|n| (n, "a wheel's net force")))
    {
        if params.iter().any(|(p, _)| p == name) {
            return Err(syn::Error::new(
                model.param(name).map_or(span, |p| p.span),
                format!("parameter `{name}` has the name of {what}; rename the parameter"),
            ));
        }
    }
    let mut parts = Parts {
        params,
        target,
        span,
        items: TokenStream::new(),
        counts: Vec::new(),
    };
    let k = dynamics.eta.len();
    let na = actuated.len();
    let f = target.float_type();
    let k_lit = Literal::usize_unsuffixed(k);
    let eta_names = &dynamics.eta;
    parts.items.extend(quote! {
        /// The number of mobility velocities `eta` (`delta_m`).
        pub const K: usize = #k_lit;
        /// The mobility velocities, in order (`Sigma`'s columns).
        pub const ETA_NAMES: [&str; K] = [#(#eta_names),*];
    });
    let eta = Vector {
        name: "eta",
        len: quote!(K),
        symbols: &dynamics.eta,
    };
    let forces = Vector {
        name: "net",
        len: quote!(NA),
        symbols: &net,
    };

    let kk = Shape::Matrix(k, quote!([[#f; K]; K]));
    parts.function(
        "mass_matrix",
        " `Sigma^T diag(m, m, J) Sigma`: the mass matrix of the dynamics in `eta` \
         (the paper's eq. 21, 24 generalised).",
        &[],
        dynamics.mass_matrix.entries(),
        kk.clone(),
    )?;
    let inverse = dynamics.mass_matrix.inverse().ok_or_else(|| {
        syn::Error::new(
            span,
            "the mass matrix `Sigma^T M Sigma` is singular; the columns of `Sigma` must be \
             independent",
        )
    })?;
    parts.function(
        "mass_matrix_inverse",
        " The inverse of `mass_matrix`, exact in the parameters.",
        &[],
        inverse.entries(),
        kk,
    )?;
    parts.function(
        "force_map",
        " `Sigma^T [d_1 .. d_na]`: the generalised force of a unit traction force on \
         each actuated wheel; its transpose maps `eta` to the rim speeds.",
        &[],
        dynamics.force_map.entries(),
        Shape::Matrix(na, quote!([[#f; NA]; K])),
    )?;
    parts.function(
        "bias",
        " The velocity terms `Sigma^T (omega x m v)` at `eta`: \
         `mass_matrix eta_dot + bias = force_map (F - F_fr)`.",
        &[&eta],
        &dynamics.bias,
        Shape::Vector(quote!([#f; K])),
    )?;
    let eta_col = SymMatrix::new(k, 1, dynamics.eta.iter().map(Expr::sym).collect());
    parts.function(
        "body_velocity",
        " The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.",
        &[&eta],
        dynamics.sigma.mul(&eta_col).entries(),
        Shape::Vector(quote!([#f; 3])),
    )?;
    let rims: Vec<Expr> = dynamics
        .force_map
        .transpose()
        .mul(&eta_col)
        .entries()
        .iter()
        .map(canonical)
        .collect();
    parts.function(
        "rim_speeds",
        " Each actuated wheel's rim speed `force_map^T eta` in m/s.",
        &[&eta],
        &rims,
        Shape::Vector(quote!([#f; NA])),
    )?;
    parts.function(
        "acceleration",
        " `eta_dot = mass_matrix^-1 (force_map net - bias)` for the net wheel forces \
         `net = F - F_fr` in N (the paper's eq. 21, 24 generalised), with no wheel stuck.",
        &[&eta, &forces],
        &dynamics.acceleration,
        Shape::Vector(quote!([#f; K])),
    )?;
    let radii: Vec<Expr> = model.actuated_wheels().map(|w| w.radius.clone()).collect();
    parts.function(
        "wheel_radii",
        " Each actuated wheel's radius: its rolling rate is its rim speed over it.",
        &[],
        &radii,
        Shape::Vector(quote!([#f; NA])),
    )?;
    if let Some(fr) = &model.friction {
        parts.function(
            "normal_loads",
            " Each actuated wheel's normal load `F_N` in N (the paper's eq. 25).",
            &[],
            &dynamics.normal_loads,
            Shape::Vector(quote!([#f; NA])),
        )?;
        parts.function(
            "friction_coefficients",
            " `[mu_k, mu_s, mu_v, c_s]` of eq. (25)-(28): kinetic and static \
             coefficients, viscous N/(m/s), Stribeck decay 1/(m/s).",
            &[],
            &[
                fr.mu_k.clone(),
                fr.mu_s.clone(),
                fr.mu_v.clone(),
                fr.c_s.clone(),
            ],
            Shape::Vector(quote!([#f; 4])),
        )?;
    }
    let mut notes = Vec::new();
    let controller = match &model.controller {
        None => None,
        Some(c) => {
            let body_loop = c.loop_kind == LoopKind::Body;
            let channels = if body_loop { k } else { na };
            let gains = |g: &[Expr]| match g.len() {
                1 => Some(vec![g[0].clone(); channels]),
                n if n == channels => Some(g.to_vec()),
                _ => None,
            };
            let alloc = if body_loop {
                dynamics.force_map.pinv()
            } else {
                Some(SymMatrix::identity(na))
            };
            match (gains(&c.kp), gains(&c.ki), alloc) {
                (Some(kp), Some(ki), Some(alloc)) => {
                    parts.controller(channels, kp, ki, &c.force_limit, &alloc)?;
                    Some(body_loop)
                }
                (kp, _, alloc) => {
                    // The simulator refuses the same closed loop at run time
                    // (`pi_loop::controller`); open loop still runs.
                    let why = if alloc.is_none() {
                        "`loop = body` needs a force map of full rank to allocate the body \
                         forces to the wheels"
                            .to_string()
                    } else {
                        let which = if kp.is_none() { "kp" } else { "ki" };
                        format!(
                            "the controller's `{which}` has neither one gain nor one per \
                             channel ({channels})"
                        )
                    };
                    notes.push(format!(
                        "No closed loop: {why}; `Input` has open-loop forces only."
                    ));
                    None
                }
            }
        }
    };
    let Parts {
        mut items, counts, ..
    } = parts;
    items.extend(stepping(target, model.friction.is_some(), controller));
    Ok(Some(Step {
        items,
        counts,
        notes,
    }))
}

/// The emitted step of one robot.
pub struct Step {
    pub items: TokenStream,
    /// `(function, operations per call)` of the model's functions.
    pub counts: Vec<(String, OpCounts)>,
    /// Sentences for the module's doc on what the step leaves out.
    pub notes: Vec<String>,
}

/// The plant's implementation of `chassis_sim::Plant`, the robot, `State`,
/// `Input`, `initial_state` and `step`. `controller` is `Some(true)` for a
/// loop on the body velocities `eta`, `Some(false)` on the rim speeds.
fn stepping(target: Target, friction: bool, controller: Option<bool>) -> TokenStream {
    let f = target.float_type();
    let sim = format_ident!("{CRATE}");
    let nc = if controller.is_some() {
        quote!(NC)
    } else {
        quote!(0)
    };
    let friction_laws = if friction {
        quote! {{
            let [mu_k, mu_s, mu_v, c_s] = friction_coefficients(p);
            Some(normal_loads(p).map(|normal| #sim::FrictionLaw { mu_k, mu_s, mu_v, c_s, normal }))
        }}
    } else {
        quote!(None)
    };
    let pi = match controller {
        None => quote!(None),
        Some(body) => {
            let measured = if body {
                quote!(#sim::Measured::Body)
            } else {
                quote!(#sim::Measured::Wheels)
            };
            quote! {{
                let [kp, ki] = pi_gains(p);
                Some(#sim::Controller {
                    measured: #measured,
                    channels: NC,
                    kp,
                    ki,
                    limit: force_limit(p),
                    alloc: allocation(p),
                })
            }}
        }
    };
    let setpoint_variant = controller.is_some().then(|| {
        quote! {
            /// Closed loop: the PI loop tracks this constant setpoint (the
            /// mobility velocities `eta` for `loop = body`, the rim speeds in
            /// m/s for `loop = wheels`).
            Setpoint([#f; NC]),
        }
    });
    let setpoint_arm = controller
        .is_some()
        .then(|| quote!(Input::Setpoint(w) => #sim::Drive::Setpoint(w),));
    let setpoint_step = controller
        .is_some()
        .then(|| quote!(Input::Setpoint(_) => #sim::step(robot(p), s, input.drive(dt), dt),));
    quote! {
        /// The dynamics at the parameters as the stepping algorithm
        /// (`chassis_sim`) reads them: the functions above.
        #[derive(Clone, Copy, Debug)]
        pub struct Dynamics<'a>(pub &'a Params);

        impl #sim::Plant<#f, K, NA> for Dynamics<'_> {
            fn mass_matrix(&self) -> [[#f; K]; K] {
                mass_matrix(self.0)
            }
            fn mass_matrix_inverse(&self) -> [[#f; K]; K] {
                mass_matrix_inverse(self.0)
            }
            fn force_map(&self) -> [[#f; NA]; K] {
                force_map(self.0)
            }
            fn wheel_radii(&self) -> [#f; NA] {
                wheel_radii(self.0)
            }
            fn bias(&self, eta: &[#f; K]) -> [#f; K] {
                bias(self.0, eta)
            }
            fn body_velocity(&self, eta: &[#f; K]) -> [#f; 3] {
                body_velocity(self.0, eta)
            }
            fn rim_speeds(&self, eta: &[#f; K]) -> [#f; NA] {
                rim_speeds(self.0, eta)
            }
            fn acceleration(&self, eta: &[#f; K], net: &[#f; NA]) -> [#f; K] {
                acceleration(self.0, eta, net)
            }
        }

        /// The robot `step` runs at the parameters `p`: its dynamics, its
        /// wheels' friction (eq. 25-29) and its internal PI loop (Fig. 1, 4).
        #[must_use]
        pub fn robot(p: &Params) -> #sim::Robot<Dynamics<'_>, #f, NA, #nc> {
            #sim::Robot {
                plant: Dynamics(p),
                friction: #friction_laws,
                controller: #pi,
            }
        }

        /// The robot between steps: pose `[x, y, phi]`, `eta` (`ETA_NAMES`),
        /// rolling angles (`ACTUATED_WHEELS`), the controller's integrals, and
        /// the hybrid mode (stuck wheels, sliding directions, the PI loop's
        /// saturation and holds). `initial_state` makes the first one.
        pub type State = #sim::State<#f, K, NA, #nc>;

        /// What drives the robot during one step.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub enum Input {
            /// Open loop: each actuated wheel's traction force in N at the
            /// step's start and at its end, linear in between (a
            /// piecewise-linear force whose knots fall on step boundaries is
            /// reproduced exactly). The integrators hold.
            Forces {
                /// Forces at the start of the step.
                start: [#f; NA],
                /// Forces at the end of the step.
                end: [#f; NA],
            },
            #setpoint_variant
        }

        impl Input {
            /// The stepping algorithm's drive over a step of `dt` seconds.
            #[must_use]
            pub fn drive(&self, dt: #f) -> #sim::Drive<#sim::Ramp<#f, NA>, #f, K, #nc> {
                match *self {
                    Input::Forces { start, end } => #sim::Drive::Forces(#sim::Ramp { start, end, duration: dt }),
                    #setpoint_arm
                }
            }
        }

        /// The state at `pose` moving with the mobility velocities `eta`, the
        /// wheels' angles and the integrators at 0, in the mode the simulator
        /// starts in under `input` (`chassis simulate` at `t = 0`): a wheel
        /// at rest sticks unless holding it needs more than static friction.
        #[must_use]
        pub fn initial_state(p: &Params, pose: [#f; 3], eta: [#f; K], input: &Input) -> State {
            #sim::initial_state(robot(p), input.drive(1.0), #sim::Initial { pose, eta })
        }

        /// Advances `s` by `dt` seconds under `input`: one classical RK4 step
        /// of the hybrid stick/slip dynamics, the mode switches inside it
        /// located in time (`chassis_sim::step`, the algorithm `chassis
        /// simulate`'s RK4 runs with step `dt`). On an error (a `dt` that is
        /// not positive and finite, modes that chatter, a state no longer
        /// finite) `s` is left as it was. Each kind of input calls the
        /// algorithm from its own site, so that each copy is specialised for
        /// its drive.
        pub fn step(p: &Params, s: &mut State, input: &Input, dt: #f) -> Result<(), #sim::Error<#f>> {
            // One call per kind of input, each specialised for its drive.
            match input {
                Input::Forces { .. } => #sim::step(robot(p), s, input.drive(dt), dt),
                #setpoint_step
            }
        }
    }
}

/// What an emitted function returns.
#[derive(Clone)]
enum Shape {
    Scalar(TokenStream),
    Vector(TokenStream),
    /// Row-major entries with this many columns, as nested arrays.
    Matrix(usize, TokenStream),
}

/// An array argument `name: &[F; len]` whose entry `i` is `symbols[i]`.
struct Vector<'a> {
    name: &'static str,
    len: TokenStream,
    symbols: &'a [String],
}

struct Parts<'a> {
    params: &'a [(String, TokenStream)],
    target: Target,
    span: Span,
    items: TokenStream,
    counts: Vec<(String, OpCounts)>,
}

impl Parts<'_> {
    /// `NC`, `pi_gains`, `force_limit` and `allocation`.
    fn controller(
        &mut self,
        channels: usize,
        kp: Vec<Expr>,
        ki: Vec<Expr>,
        force_limit: &Expr,
        alloc: &SymMatrix,
    ) -> syn::Result<()> {
        let f = self.target.float_type();
        let nc = Literal::usize_unsuffixed(channels);
        self.items.extend(quote! {
            /// The number of controller channels: `K` for `loop = body`,
            /// `NA` for `loop = wheels`.
            pub const NC: usize = #nc;
        });
        let mut both = kp;
        both.extend(ki);
        self.function(
            "pi_gains",
            " `[kp, ki]` per channel of the internal PI loop (Fig. 1, 4).",
            &[],
            &both,
            Shape::Matrix(channels, quote!([[#f; NC]; 2])),
        )?;
        self.function(
            "force_limit",
            " The saturation of every wheel's traction force, N.",
            &[],
            std::slice::from_ref(force_limit),
            Shape::Scalar(quote!(#f)),
        )?;
        self.function(
            "allocation",
            " A channel output's share of each wheel's force: `pinv(force_map)` for \
             `loop = body` (least-squares allocation of the generalised force), the \
             identity for `loop = wheels`.",
            &[],
            alloc.entries(),
            Shape::Matrix(channels, quote!([[#f; NC]; NA])),
        )
    }

    /// Emits `pub fn name(p: &Params, <vectors>) -> shape` computing
    /// `outputs` straight-line; an argument the body does not read gets a
    /// leading underscore.
    fn function(
        &mut self,
        name: &str,
        doc: &str,
        vectors: &[&Vector],
        outputs: &[Expr],
        shape: Shape,
    ) -> syn::Result<()> {
        let mut symbols: BTreeMap<String, TokenStream> = self.params.iter().cloned().collect();
        for v in vectors {
            let ident = format_ident!("{}", v.name);
            for (i, s) in v.symbols.iter().enumerate() {
                let i = Literal::usize_unsuffixed(i);
                symbols.insert(s.clone(), quote!(#ident[#i]));
            }
        }
        let lowered = lower(outputs, &symbols, self.target, "t")
            .map_err(|e| syn::Error::new(self.span, e.to_string()))?;
        let used = |names: &[&String], arg: &str| {
            if names.iter().any(|s| lowered.used.contains(*s)) {
                format_ident!("{arg}")
            } else {
                format_ident!("_{arg}")
            }
        };
        let params: Vec<&String> = self.params.iter().map(|(p, _)| p).collect();
        let p = used(&params, "p");
        let f = self.target.float_type();
        let args = vectors.iter().map(|v| {
            let ident = used(&v.symbols.iter().collect::<Vec<_>>(), v.name);
            let len = &v.len;
            quote!(, #ident: &[#f; #len])
        });
        let statements = &lowered.statements;
        let outs = &lowered.outputs;
        let (ret, value) = match &shape {
            Shape::Scalar(ty) => (ty.clone(), quote!(#(#outs)*)),
            Shape::Vector(ty) => (ty.clone(), quote!([#(#outs),*])),
            Shape::Matrix(cols, ty) => {
                let rows = outs.chunks(*cols).map(|row| quote!([#(#row),*]));
                (ty.clone(), quote!([#(#rows),*]))
            }
        };
        let ident = format_ident!("{name}");
        self.items.extend(quote! {
            #[doc = #doc]
            #[must_use]
            pub fn #ident(#p: &Params #(#args)*) -> #ret {
                #statements
                #value
            }
        });
        self.counts.push((name.to_string(), lowered.counts));
        Ok(())
    }
}
