//! The emitted `step`: one fixed RK4 step of a robot's dynamics with
//! friction (paper eq. 21, 24, 25-29, generalised) and its internal PI loop
//! (Fig. 1, 4), the same algorithm as `model_dsl::sim`'s RK4.
//!
//! It has two halves. The model-specific one is straight-line code lowered
//! from the symbolic dynamics ([`model_dsl::dynamics::Dynamics`]): the mass
//! matrix and its inverse, the force map, the bias `Sigma^T (omega x m v)`,
//! `Sigma eta`, the wheel radii, the friction coefficients and normal loads,
//! the PI gains and the allocation `pinv(force_map)`. The model-independent
//! one ([`algorithm`]) is written once and reads them.
//!
//! Only robots with dynamics get a step: no steered wheel (`delta_s = 0`), no
//! actuated castor, and a `body` block, the robots `Runtime::new` accepts.

pub mod algorithm;

use crate::emit::{lower, OpCounts};
use crate::target::Target;
use model_dsl::derive::Derivation;
use model_dsl::dynamics::derive_dynamics;
use model_dsl::model::{LoopKind, WheelKind};
use model_dsl::{Expr, Model, SymMatrix};
use proc_macro2::{Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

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

/// The step's items for `model` and what its model-specific functions
/// cost, or `None` when the model has no dynamics ([`missing_dynamics`]).
/// `params` maps each parameter to its code (`p.m`).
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
    let dynamics = derive_dynamics(
        model,
        &derivation.sigma.matrix,
        &derivation.sigma.cols,
        &derivation.rolling_rows.matrix,
        &actuated,
    )?;
    for name in &dynamics.eta {
        if params.iter().any(|(p, _)| p == name) {
            return Err(syn::Error::new(
                model.param(name).map_or(span, |p| p.span),
                format!(
                    "parameter `{name}` has the name of a mobility velocity; rename the parameter"
                ),
            ));
        }
    }
    let mut parts = Parts {
        params,
        eta: &dynamics.eta,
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

    let kk = Shape::Matrix(k, quote!([[#f; K]; K]));
    parts.function(
        "mass_matrix",
        " `Sigma^T diag(m, m, J) Sigma`: the mass matrix of the dynamics in `eta` \
         (the paper's eq. 21, 24 generalised).",
        false,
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
        false,
        inverse.entries(),
        kk,
    )?;
    parts.function(
        "force_map",
        " `Sigma^T [d_1 .. d_na]`: the generalised force of a unit traction force on \
         each actuated wheel; its transpose maps `eta` to the rim speeds.",
        false,
        dynamics.force_map.entries(),
        Shape::Matrix(na, quote!([[#f; NA]; K])),
    )?;
    parts.function(
        "bias",
        " The velocity terms `Sigma^T (omega x m v)` at `eta`: \
         `mass_matrix eta_dot + bias = force_map (F - F_fr)`.",
        true,
        &dynamics.bias,
        Shape::Vector(quote!([#f; K])),
    )?;
    let eta_col = SymMatrix::new(k, 1, dynamics.eta.iter().map(Expr::sym).collect());
    parts.function(
        "body_velocity",
        " The robot-frame velocity `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.",
        true,
        dynamics.sigma.mul(&eta_col).entries(),
        Shape::Vector(quote!([#f; 3])),
    )?;
    let radii: Vec<Expr> = model.actuated_wheels().map(|w| w.radius.clone()).collect();
    parts.function(
        "wheel_radii",
        " Each actuated wheel's radius: its rolling rate is its rim speed over it.",
        false,
        &radii,
        Shape::Vector(quote!([#f; NA])),
    )?;
    if let Some(fr) = &model.friction {
        parts.function(
            "normal_loads",
            " Each actuated wheel's normal load `F_N` in N (the paper's eq. 25).",
            false,
            &dynamics.normal_loads,
            Shape::Vector(quote!([#f; NA])),
        )?;
        parts.function(
            "friction_coefficients",
            " `[mu_k, mu_s, mu_v, c_s]` of eq. (25)-(28): kinetic and static \
             coefficients, viscous N/(m/s), Stribeck decay 1/(m/s).",
            false,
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
                    // (`PiLoop::new`); open loop still runs.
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
    let features = algorithm::Features {
        friction: model.friction.is_some(),
        controller,
    };
    let Parts {
        mut items, counts, ..
    } = parts;
    items.extend(algorithm::tokens(target, features));
    Ok(Some(Step {
        items,
        counts,
        notes,
    }))
}

/// The emitted step of one robot.
pub struct Step {
    pub items: TokenStream,
    /// `(function, operations per call)` of the model-specific functions.
    pub counts: Vec<(String, OpCounts)>,
    /// Sentences for the module's doc on what the step leaves out.
    pub notes: Vec<String>,
}

/// What an emitted function returns.
#[derive(Clone)]
enum Shape {
    Scalar(TokenStream),
    Vector(TokenStream),
    /// Row-major entries with this many columns, as nested arrays.
    Matrix(usize, TokenStream),
}

struct Parts<'a> {
    params: &'a [(String, TokenStream)],
    /// The mobility velocities' names, `eta[i]` in the functions that take `eta`.
    eta: &'a [String],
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
            false,
            &both,
            Shape::Matrix(channels, quote!([[#f; NC]; 2])),
        )?;
        self.function(
            "force_limit",
            " The saturation of every wheel's traction force, N.",
            false,
            std::slice::from_ref(force_limit),
            Shape::Scalar(quote!(#f)),
        )?;
        self.function(
            "allocation",
            " A channel output's share of each wheel's force: `pinv(force_map)` for \
             `loop = body` (least-squares allocation of the generalised force), the \
             identity for `loop = wheels`.",
            false,
            alloc.entries(),
            Shape::Matrix(channels, quote!([[#f; NC]; NA])),
        )
    }

    /// Emits `pub fn name(p: &Params[, eta: &[F; K]]) -> shape` computing
    /// `outputs` straight-line; an argument the body does not read gets a
    /// leading underscore.
    fn function(
        &mut self,
        name: &str,
        doc: &str,
        takes_eta: bool,
        outputs: &[Expr],
        shape: Shape,
    ) -> syn::Result<()> {
        let mut symbols: BTreeMap<String, TokenStream> = self.params.iter().cloned().collect();
        if takes_eta {
            for (i, name) in self.eta.iter().enumerate() {
                let i = Literal::usize_unsuffixed(i);
                symbols.insert(name.clone(), quote!(eta[#i]));
            }
        }
        let lowered = lower(outputs, &symbols, self.target, "t")
            .map_err(|e| syn::Error::new(self.span, e.to_string()))?;
        let reads_params = self.params.iter().any(|(p, _)| lowered.used.contains(p));
        let p = if reads_params {
            format_ident!("p")
        } else {
            format_ident!("_p")
        };
        let f = self.target.float_type();
        let eta_arg = takes_eta.then(|| {
            let reads = self.eta.iter().any(|s| lowered.used.contains(s));
            let eta = if reads {
                format_ident!("eta")
            } else {
                format_ident!("_eta")
            };
            quote!(, #eta: &[#f; K])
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
            pub fn #ident(#p: &Params #eta_arg) -> #ret {
                #statements
                #value
            }
        });
        self.counts.push((name.to_string(), lowered.counts));
        Ok(())
    }
}
