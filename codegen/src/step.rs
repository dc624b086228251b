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
//! A steered robot's functions take its angles as `chassis_sim::Angles`,
//! whose sines and cosines they read (and the bias and the accelerations its
//! steering rates): its `Sigma`, mass matrix and force map turn with them. Every robot with a `body` block and no actuated
//! castor gets a step, the robots `Runtime::new` accepts.

use crate::emit::{given, lower, OpCounts};
use crate::target::Target;
use model_dsl::controller::Allocation;
use model_dsl::derive::Derivation;
use model_dsl::dynamics::AngleKind;
use model_dsl::dynamics::{dynamics_of, net_force_symbol};
use model_dsl::model::LoopKind;
use model_dsl::sym::normal::canonical;
use model_dsl::{Expr, Func, Model, SymMatrix};
use proc_macro2::{Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// The name of the stepping crate as the emitted code calls it.
pub const CRATE: &str = "chassis_sim";

/// Why a model gets no `step`, for the module's doc; `None` when it gets one.
pub fn missing_dynamics(model: &Model) -> Option<String> {
    if let Err(e) = model_dsl::dynamics::check_supported(model) {
        return Some(format!("{e}, so this module has kinematics only"));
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
    let nb = dynamics.angles.len();
    let steered = dynamics.steered;
    let f = target.float_type();
    let sim = format_ident!("{CRATE}");
    let k_lit = Literal::usize_unsuffixed(k);
    let nb_lit = Literal::usize_unsuffixed(nb);
    let eta_names = &dynamics.eta;
    let angle_names = &dynamics.angles;
    parts.items.extend(quote! {
        /// The number of mobility velocities `eta` (`delta_m`).
        pub const K: usize = #k_lit;
        /// The mobility velocities, in order (`Sigma`'s columns).
        pub const ETA_NAMES: [&str; K] = [#(#eta_names),*];
        /// The number of angle states: steered and castor wheels.
        pub const NB: usize = #nb_lit;
        /// The angle states, in order (`State::angles`).
        pub const ANGLE_NAMES: [&str; NB] = [#(#angle_names),*];
        /// The angle states with their sines and cosines: what the dynamics read.
        pub type Angles = #sim::Angles<#f, NB>;
    });
    let eta = Vector {
        name: "eta",
        len: quote!(K),
        symbols: &dynamics.eta,
        trig: false,
    };
    let forces = Vector {
        name: "net",
        len: quote!(NA),
        symbols: &net,
        trig: false,
    };
    // The functions read the angles' sines and cosines from
    // `chassis_sim::Angles`, which takes them once per evaluation.
    let angles = Vector {
        name: "angles",
        len: quote!(NB),
        symbols: &dynamics.angles,
        trig: true,
    };
    let angle_values = Vector {
        trig: false,
        ..angles.clone()
    };
    let steering = Vector {
        name: "steering",
        len: quote!(NB),
        symbols: &dynamics.angle_rate_names,
        trig: false,
    };
    // A steered robot's functions take the angles, and the bias and the
    // accelerations its steering rates too.
    let at: Vec<&Vector> = if steered { vec![&angles] } else { vec![] };
    fn with<'v, 'a>(
        first: &[&'v Vector<'a>],
        rest: (&'v Vector<'a>, &'v Vector<'a>),
        (steered, moving): (bool, bool),
    ) -> Vec<&'v Vector<'a>> {
        let mut v: Vec<&Vector> = first.to_vec();
        if steered {
            v.push(rest.0);
            if moving {
                v.push(rest.1);
            }
        }
        v
    }

    let kk = Shape::Matrix(k, quote!([[#f; K]; K]));
    parts.function(
        "mass_matrix",
        " `Sigma^T diag(m, m, J) Sigma`: the mass matrix of the dynamics in `eta` \
         (the paper's eq. 21, 24 generalised).",
        &at,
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
        &at,
        inverse.entries(),
        kk,
    )?;
    parts.function(
        "force_map",
        " `Sigma^T [d_1 .. d_na]`: the generalised force of a unit traction force on \
         each actuated wheel; its transpose maps `eta` to the rim speeds.",
        &at,
        dynamics.force_map.entries(),
        Shape::Matrix(na, quote!([[#f; NA]; K])),
    )?;
    parts.function(
        "bias",
        " The velocity terms `Sigma^T (omega x m v)` at `eta` (and for a steered robot \
         `Sigma^T M (dSigma/dbeta_s zeta) eta`): \
         `mass_matrix eta_dot + bias = force_map (F - F_fr)`.",
        &with(&[&eta], (&angles, &steering), (steered, true)),
        &dynamics.bias,
        Shape::Vector(quote!([#f; K])),
    )?;
    if steered {
        // A step whose steering holds still reads the bias without the
        // steering-rate terms (`chassis_sim::Plant::still_bias`).
        let rates = &dynamics.angle_rate_names;
        let still: Vec<Expr> = dynamics
            .bias
            .iter()
            .map(|b| canonical(&b.substitute(&|s| rates.iter().any(|r| r == s).then(Expr::zero))))
            .collect();
        parts.function(
            "still_bias",
            " `bias` with the steering holding still (every steering rate 0).",
            &[&eta, &angles],
            &still,
            Shape::Vector(quote!([#f; K])),
        )?;
    }
    let eta_col = SymMatrix::new(k, 1, dynamics.eta.iter().map(Expr::sym).collect());
    parts.function(
        "body_velocity",
        " The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.",
        &with(&[&eta], (&angles, &steering), (steered, false)),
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
        &with(&[&eta], (&angles, &steering), (steered, false)),
        &rims,
        Shape::Vector(quote!([#f; NA])),
    )?;
    parts.function(
        "acceleration",
        " `eta_dot = mass_matrix^-1 (force_map net - bias)` for the net wheel forces \
         `net = F - F_fr` in N (the paper's eq. 21, 24 generalised), with no wheel stuck.",
        &with(&[&eta, &forces], (&angles, &steering), (steered, true)),
        &dynamics.acceleration,
        Shape::Vector(quote!([#f; K])),
    )?;
    if nb > 0 {
        parts.function(
            "angle_rates",
            " The angles' rates: a steered wheel's its steering rate, a coordinated one's \
             from its condition, a castor's from its sliding row at `eta`.",
            &[&eta, &angles, &steering],
            &dynamics.angle_rates,
            Shape::Vector(quote!([#f; NB])),
        )?;
    }
    let coordinated = dynamics.angle_kinds.contains(&AngleKind::Coordinated);
    if coordinated {
        let mut entries: Vec<Expr> = dynamics
            .coordination
            .iter()
            .map(|(g, _)| g.clone())
            .collect();
        entries.extend(dynamics.coordination.iter().map(|(_, slope)| slope.clone()));
        parts.function(
            "coordination",
            " Per angle, a coordinated wheel's coordination condition (0 on it) and the \
             condition's derivative by its angle; `0` and `1` for the other angles.",
            &[&angles],
            &entries,
            Shape::Matrix(nb, quote!([[#f; NB]; 2])),
        )?;
        parts.function(
            "coordination_start",
            " Where a coordinated wheel's search for the root of its condition starts: \
             its plane parallel to the first independent steered wheel's.",
            &[&angle_values],
            &dynamics.coordination_start,
            Shape::Vector(quote!([#f; NB])),
        )?;
    }
    let speed = match (&dynamics.forward_speed, steered) {
        (Some((s, ds)), true) => {
            let mut entries = vec![s.clone()];
            entries.extend(ds.iter().cloned());
            parts.function(
                "forward_speed",
                " `[s, ds/dbeta..]` with `x_dot_L = s eta_1`: the forward speed of the \
                 reference point per unit `eta_1`, and its derivatives by the angles.",
                &[&angles],
                &entries,
                Shape::Vector(quote!([#f; 1 + NB])),
            )?;
            true
        }
        _ => false,
    };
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
        let coefficients: Vec<Expr> = dynamics
            .wheels
            .iter()
            .flat_map(|w| {
                let own = fr.of(w);
                [own.mu_k, own.mu_s, own.mu_v, own.c_s]
            })
            .collect();
        parts.function(
            "friction_coefficients",
            " Each actuated wheel's `[mu_k, mu_s, mu_v, c_s]` of eq. (25)-(28): \
             kinetic and static coefficients, viscous N/(m/s), Stribeck decay 1/(m/s).",
            &[],
            &coefficients,
            Shape::Matrix(4, quote!([[#f; 4]; NA])),
        )?;
    }
    let controller = match &dynamics.controller {
        None => None,
        Some(c) => {
            let alloc = match &c.allocation {
                Allocation::Constant(alloc) => Some(alloc),
                Allocation::AtAngles => None,
            };
            parts.controller(
                c.channels.len(),
                c.kp.clone(),
                c.ki.clone(),
                &c.force_limit,
                alloc,
            )?;
            Some(c.loop_kind == LoopKind::Body)
        }
    };
    let Parts {
        mut items, counts, ..
    } = parts;
    let independent: Vec<usize> = dynamics
        .angle_kinds
        .iter()
        .enumerate()
        .filter(|(_, kind)| **kind == AngleKind::Steered)
        .map(|(i, _)| i)
        .collect();
    let features = Features {
        friction: model.friction.is_some(),
        controller,
        steered,
        angles: nb,
        coordinated,
        speed,
        independent: &independent,
        names: &dynamics.angles,
    };
    items.extend(stepping(target, &features));
    Ok(Some(Step { items, counts }))
}

/// The emitted step of one robot.
pub struct Step {
    pub items: TokenStream,
    /// `(function, operations per call)` of the model's functions.
    pub counts: Vec<(String, OpCounts)>,
}

/// What the emitted step must handle for one robot.
struct Features<'a> {
    friction: bool,
    /// `Some(true)` for a loop on the body velocities `eta`, `Some(false)`
    /// on the rim speeds.
    controller: Option<bool>,
    /// The matrices move with the angles.
    steered: bool,
    /// The number of angle states.
    angles: usize,
    coordinated: bool,
    /// The plant has `forward_speed`.
    speed: bool,
    /// The slots of the independent steered wheels among the angles.
    independent: &'a [usize],
    /// The angle states' names.
    names: &'a [String],
}

/// The plant's implementation of `chassis_sim::Plant`, the robot, `State`,
/// `Input`, `initial_state` and `step`.
fn stepping(target: Target, features: &Features) -> TokenStream {
    let f = target.float_type();
    let sim = format_ident!("{CRATE}");
    let controller = features.controller;
    let nc = if controller.is_some() {
        quote!(NC)
    } else {
        quote!(0)
    };
    let friction_laws = if features.friction {
        quote!(Some(friction))
    } else {
        quote!(None)
    };
    let friction_binding = features.friction.then(|| {
        quote!(let friction = #sim::FrictionLaw::per_wheel(friction_coefficients(p), normal_loads(p));)
    });
    let pi = match controller {
        None => quote!(None),
        Some(body) => {
            let measured = if body {
                quote!(#sim::Measured::Body)
            } else {
                quote!(#sim::Measured::Wheels)
            };
            let alloc = if body && features.steered {
                quote!([[0.0; NC]; NA])
            } else {
                quote!(allocation(p))
            };
            quote!(Some(#sim::Controller::new(#measured, NC, pi_gains(p), force_limit(p), #alloc)))
        }
    };
    let kinds = features.names.iter().enumerate().map(|(i, _)| {
        if features.independent.contains(&i) {
            quote!(#sim::AngleKind::Steered)
        } else if features.coordinated && !features.independent.contains(&i) && features.steered {
            quote!(#sim::AngleKind::Coordinated)
        } else {
            quote!(#sim::AngleKind::Castor)
        }
    });
    let (a, s) = if features.steered {
        (quote!(, angles), quote!(, angles, steering))
    } else {
        (quote!(), quote!())
    };
    let (angles_arg, steering_arg) = if features.steered {
        (quote!(angles), quote!(steering))
    } else {
        (quote!(_), quote!(_))
    };
    // Without angle states the trait's default (no angle moves) stands.
    let angle_rates = (features.angles > 0).then(|| {
        quote! {
            fn angle_rates(&self, eta: &[#f; K], angles: &Angles, steering: &[#f; NB]) -> [#f; NB] {
                angle_rates(self.0, eta, angles, steering)
            }
        }
    });
    let steered_const = features.steered.then(|| {
        quote!(
            const STEERED: bool = true;
        )
    });
    let still_bias = features.steered.then(|| {
        quote! {
            fn still_bias(&self, eta: &[#f; K], angles: &Angles) -> [#f; K] {
                still_bias(self.0, eta, angles)
            }
        }
    });
    let coordination = features.coordinated.then(|| {
        quote! {
            fn coordination(&self, angles: &Angles) -> ([#f; NB], [#f; NB]) {
                let [g, slope] = coordination(self.0, angles);
                (g, slope)
            }
        }
    });
    let speed = features.speed.then(|| {
        quote! {
            fn forward_speed(&self, angles: &Angles) -> Option<(#f, [#f; NB])> {
                let s = forward_speed(self.0, angles);
                Some((s[0], core::array::from_fn(|i| s[1 + i])))
            }
        }
    });
    let ns = features.independent.len();
    let ns_lit = Literal::usize_unsuffixed(ns);
    let steering_names: Vec<&String> = features
        .independent
        .iter()
        .map(|&i| &features.names[i])
        .collect();
    let slots: Vec<Literal> = features
        .independent
        .iter()
        .map(|&i| Literal::usize_unsuffixed(i))
        .collect();
    // A robot without steering takes the stepping algorithm's own input; a
    // steered one's also carries its independent steering angles, which sit
    // in their slots of the angle states.
    let input_items = if features.steered {
        quote! {
            /// The number of independent steered wheels.
            pub const NS: usize = #ns_lit;
            /// The independent steering angles, in `Steering` order.
            pub const STEERING: [&str; NS] = [#(#steering_names),*];
            /// Each independent steering angle's slot in the angle states
            /// (`ANGLE_NAMES`).
            pub const STEERING_SLOTS: [usize; NS] = [#(#slots),*];

            /// The independent steering angles (rad, `STEERING` order) at a
            /// step's start and end, linear in between.
            pub type Steering = #sim::Steering<#f, NS>;

            /// What drives the robot during one step: forces or the PI loop's
            /// setpoint, with the steering over the step
            /// (`chassis_sim::SteeredStepInput`).
            pub type Input = #sim::SteeredStepInput<#f, NA, #nc, NS>;
        }
    } else {
        quote! {
            /// What drives the robot during one step: forces at its start and
            /// end, or the PI loop's setpoint (`chassis_sim::StepInput`).
            pub type Input = #sim::StepInput<#f, NA, #nc>;
        }
    };
    let (forces_pattern, setpoint_pattern) = if features.steered {
        (quote!(Input::Forces { .. }), quote!(Input::Setpoint { .. }))
    } else {
        (quote!(Input::Forces { .. }), quote!(Input::Setpoint(_)))
    };
    // A steered robot's drive starts its independent angles where the
    // input says.
    let (drive, initial_drive) = if features.steered {
        (
            quote!(input.drive(dt, &STEERING_SLOTS)),
            quote!(input.drive(1.0, &STEERING_SLOTS)),
        )
    } else {
        (quote!(input.drive(dt)), quote!(input.drive(1.0)))
    };
    // Each input kind calls the algorithm from its own site, which
    // specialises it for that drive; without a controller the algorithm
    // refuses a setpoint.
    let stepped = quote! {
        match input {
            #forces_pattern => #sim::step(robot(p), s, #drive, dt),
            #setpoint_pattern => #sim::step(robot(p), s, #drive, dt),
        }
    };
    // The independent angles start where the input says, and a coordinated
    // wheel's search for its root where its plane parallels the first one.
    let initial_angles = if features.steered {
        let coordinate = features
            .coordinated
            .then(|| quote!(let angles = coordination_start(p, &angles);));
        quote! {
            let drive = #initial_drive;
            let angles = #sim::Inputs::start_angles(&drive.inputs, [0.0; NB]);
            #coordinate
        }
    } else {
        quote!(let angles = [0.0; NB];)
    };
    // A steered robot's drive is bound above, where its start angles are read.
    let initial_drive_arg = if features.steered {
        quote!(drive)
    } else {
        initial_drive
    };
    quote! {
        /// The dynamics at the parameters as the stepping algorithm
        /// (`chassis_sim`) reads them: the functions above.
        #[derive(Clone, Copy, Debug)]
        pub struct Dynamics<'a>(pub &'a Params);

        impl #sim::Plant<#f, K, NA, NB> for Dynamics<'_> {
            #steered_const
            fn angle_kinds(&self) -> [#sim::AngleKind; NB] {
                [#(#kinds),*]
            }
            fn mass_matrix(&self, #angles_arg: &Angles) -> [[#f; K]; K] {
                mass_matrix(self.0 #a)
            }
            fn mass_matrix_inverse(&self, #angles_arg: &Angles) -> [[#f; K]; K] {
                mass_matrix_inverse(self.0 #a)
            }
            fn force_map(&self, #angles_arg: &Angles) -> [[#f; NA]; K] {
                force_map(self.0 #a)
            }
            fn wheel_radii(&self) -> [#f; NA] {
                wheel_radii(self.0)
            }
            fn bias(&self, eta: &[#f; K], #angles_arg: &Angles, #steering_arg: &[#f; NB]) -> [#f; K] {
                bias(self.0, eta #s)
            }
            fn body_velocity(&self, eta: &[#f; K], #angles_arg: &Angles) -> [#f; 3] {
                body_velocity(self.0, eta #a)
            }
            fn rim_speeds(&self, eta: &[#f; K], #angles_arg: &Angles) -> [#f; NA] {
                rim_speeds(self.0, eta #a)
            }
            fn acceleration(&self, eta: &[#f; K], net: &[#f; NA], #angles_arg: &Angles, #steering_arg: &[#f; NB]) -> [#f; K] {
                acceleration(self.0, eta, net #s)
            }
            #angle_rates
            #still_bias
            #coordination
            #speed
        }

        /// The robot `step` runs at the parameters `p`: its dynamics, its
        /// wheels' friction (eq. 25-29) and its internal PI loop (Fig. 1, 4).
        #[must_use]
        pub fn robot(p: &Params) -> #sim::Robot<Dynamics<'_>, #f, NA, #nc> {
            #friction_binding
            #sim::Robot {
                plant: Dynamics(p),
                friction: #friction_laws,
                controller: #pi,
            }
        }

        /// The robot between steps: pose `[x, y, phi]`, `eta` (`ETA_NAMES`),
        /// rolling angles (`ACTUATED_WHEELS`), the controller's integrals, the
        /// angles (`ANGLE_NAMES`), and the hybrid mode (stuck wheels, sliding
        /// directions, the PI loop's state). `initial_state` makes the first.
        pub type State = #sim::State<#f, K, NA, #nc, NB>;


        #input_items

        /// The state at `pose` moving with the mobility velocities `eta`, the
        /// wheels' angles and the integrators at 0, in the mode the simulator
        /// starts in under `input` (`chassis simulate` at `t = 0`): a wheel
        /// at rest sticks unless holding it needs more than static friction.
        #[must_use]
        pub fn initial_state(p: &Params, pose: [#f; 3], eta: [#f; K], input: &Input) -> State {
            #initial_angles
            #sim::initial_state(robot(p), #initial_drive_arg, #sim::Initial { pose, eta, angles })
        }

        /// Advances `s` by `dt` seconds under `input`: one RK4 step of the hybrid
        /// stick/slip dynamics with its mode switches located in time
        /// (`chassis_sim::step`, what `chassis simulate`'s RK4 runs). On an error
        /// (`dt` not positive and finite, chattering modes, a state no longer
        /// finite) `s` is left as it was. Each input kind has its own, specialised call.
        pub fn step(p: &Params, s: &mut State, input: &Input, dt: #f) -> Result<(), #sim::Error<#f>> {
            #stepped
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

/// An array argument `name: &[F; len]` whose entry `i` is `symbols[i]`,
/// or with `trig` angles `name: &Angles` (the emitted `chassis_sim::Angles` at `NB`), whose
/// sines and cosines the code reads too.
#[derive(Clone)]
struct Vector<'a> {
    name: &'static str,
    len: TokenStream,
    symbols: &'a [String],
    trig: bool,
}

impl Vector<'_> {
    /// `(symbol, code)` for every value the argument gives.
    fn reads(&self) -> Vec<(String, TokenStream)> {
        let ident = format_ident!("{}", self.name);
        let mut reads = Vec::new();
        for (i, s) in self.symbols.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            if self.trig {
                reads.push((s.clone(), quote!(#ident.value[#i])));
                reads.push((given(Func::Sin, s), quote!(#ident.sin[#i])));
                reads.push((given(Func::Cos, s), quote!(#ident.cos[#i])));
            } else {
                reads.push((s.clone(), quote!(#ident[#i])));
            }
        }
        reads
    }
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
        alloc: Option<&SymMatrix>,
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
        match alloc {
            Some(alloc) => self.function(
                "allocation",
                " A channel output's share of each wheel's force: `pinv(force_map)` for \
                 `loop = body` (least-squares allocation of the generalised force), the \
                 identity for `loop = wheels`.",
                &[],
                alloc.entries(),
                Shape::Matrix(channels, quote!([[#f; NC]; NA])),
            ),
            // A steered robot's allocation moves with its angles.
            None => Ok(()),
        }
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
            symbols.extend(v.reads());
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
            let reads = v.reads();
            let ident = used(&reads.iter().map(|(s, _)| s).collect::<Vec<_>>(), v.name);
            let len = &v.len;
            if v.trig {
                quote!(, #ident: &Angles)
            } else {
                quote!(, #ident: &[#f; #len])
            }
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
