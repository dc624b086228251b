//! The emitted Jacobians for estimation and control: the linearisations of
//! `model_dsl::jacobians` as straight-line functions on fixed-size arrays,
//! every shared subexpression computed once across all of a function's
//! outputs, matrices row-major (`A[i][j] = d x_dot_i / d x_j`).
//!
//! - `kinematic_jacobians(p, q, u)`: `A = d(S(q) u)/dq`, `B = S(q)`;
//! - `discrete_kinematics(p, q, u, h)`: one classical RK4 step of
//!   `q_dot = S(q) u` with `u` held, and `discrete_kinematics_jacobians`,
//!   the same step with its exact derivatives `F = dPhi/dq`, `G = dPhi/du`;
//! - for a robot with dynamics, `dynamics_jacobians(p, pose, eta, forces)`,
//!   the slipping mode's `A = dx_dot/dx`, `B = dx_dot/dF` for the state
//!   `[x, y, phi, eta]`, and with a controller `closed_loop_jacobians`; both
//!   `None` where the mode does not hold. A steered robot's take its angle
//!   states and steering rates too, `dynamics_jacobians(p, pose, eta,
//!   angles, forces, steering)`, for the state `[x, y, phi, eta, beta_s]`
//!   and the inputs `[F, beta_s_dot]`.

use crate::emit::{lower, OpCounts};
use crate::function::Arg;
use crate::target::Target;
use model_dsl::derive::Derivation;
use model_dsl::jacobians::{kinematic, slipping_mode, DiscreteKinematics, Linearisation};
use model_dsl::{Expr, Model, SymMatrix};
use proc_macro2::{Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// The symbol of the step `h` in the RK4 map: brackets keep it apart from
/// every name a model can declare.
const STEP: &str = "h[step]";

/// The emitted functions and what each costs per call.
pub struct Jacobians {
    pub items: TokenStream,
    pub counts: Vec<(String, OpCounts)>,
}

/// The Jacobian functions of `model`; `params` maps each parameter to its
/// code (`p.r`).
pub fn generate(
    model: &Model,
    derivation: &Derivation,
    params: &[(String, TokenStream)],
    target: Target,
) -> syn::Result<Jacobians> {
    let span = model.name_span;
    let mut out = Emitter {
        params,
        target,
        span,
        items: TokenStream::new(),
        counts: Vec::new(),
    };
    let f = target.float_type();
    let kin = kinematic(model, derivation)?;
    let q = || Arg::array("q", quote!(NQ), &kin.state, target);
    let u = || Arg::array("u", quote!(NU), &kin.inputs, target);
    let h = || Arg {
        name: "h",
        ty: f.clone(),
        symbols: vec![(STEP.to_string(), quote!(h))],
    };
    let nq_nq = quote!([[#f; NQ]; NQ]);
    let nq_nu = quote!([[#f; NU]; NQ]);
    out.function(Function {
        name: "kinematic_jacobians",
        doc: " `(A, B)` of the kinematic model `q_dot = f(q, u) = S(q) u` (the paper's eq. 19 \
              generalised): `A = df/dq`, `B = df/du = S(q)`, row-major (`A[i][j] = d q_dot_i / \
              d q_j`, `B[i][j] = d q_dot_i / d u_j`).",
        args: vec![q(), u()],
        outputs: vec![
            Output::matrix(&kin.a, nq_nq.clone()),
            Output::matrix(&kin.b, nq_nu.clone()),
        ],
        guard: Guard::None,
        alias: None,
    })?;
    let rk4 = DiscreteKinematics::new(&kin, &Expr::sym(STEP));
    let q_next = Output::vector(&rk4.q_next, quote!([#f; NQ]));
    out.function(Function {
        name: "discrete_kinematics",
        doc: " `q_next = Phi_h(q, u)`: one classical RK4 step of length `h` (s) of \
              `q_dot = S(q) u` with the inputs `u` held over the step.",
        args: vec![q(), u(), h()],
        outputs: vec![q_next.clone()],
        guard: Guard::None,
        alias: None,
    })?;
    out.function(Function {
        name: "discrete_kinematics_jacobians",
        doc: " `(q_next, F, G)`: the RK4 step of `discrete_kinematics` and its exact \
              derivatives `F = dPhi/dq`, `G = dPhi/du` (of the RK4 map itself, by the chain rule \
              through its four stages), row-major: the prediction matrices of an extended \
              Kalman filter or a linearised MPC.",
        args: vec![q(), u(), h()],
        outputs: vec![
            q_next,
            Output::matrix(&rk4.f, nq_nq),
            Output::matrix(&rk4.g, nq_nu),
        ],
        guard: Guard::None,
        alias: None,
    })?;
    if let Some(mode) = slipping_mode(model, derivation)? {
        let rims = if mode.friction {
            mode.rim_speeds.clone()
        } else {
            Vec::new()
        };
        let open = &mode.open_loop;
        let ns = mode.steering.len();
        let k = open.state.len() - 3 - ns;
        let na = mode.wheels.len();
        let pose = || Arg::array("pose", quote!(3), &open.state[..3], target);
        let k_lit = lit(k);
        let eta = || Arg::array("eta", quote!(#k_lit), &open.state[3..3 + k], target);
        // A steered robot's functions read every angle state, as its step's
        // state holds them, and the steering rates.
        let angle_names: Vec<String> = model
            .wheels
            .iter()
            .filter(|w| w.kind.has_beta_state())
            .map(|w| w.beta_state())
            .collect();
        let nb_lit = lit(angle_names.len());
        let ns_lit = lit(ns);
        let angles = || Arg::array("angles", quote!(#nb_lit), &angle_names, target);
        let steering = |l: &Linearisation| {
            Arg::array(
                "steering",
                quote!(#ns_lit),
                &l.inputs[l.inputs.len() - ns..],
                target,
            )
        };
        let square = |l: &Linearisation| {
            let (n, m) = (lit(l.state.len()), lit(l.inputs.len()));
            (
                Output::matrix(&l.a, quote!([[#f; #n]; #n])),
                Output::matrix(&l.b, quote!([[#f; #m]; #n])),
            )
        };
        let (a, b) = square(open);
        let forces = Arg::array("forces", quote!(NA), &open.inputs[..na], target);
        let (doc, args, alias_doc) = if ns == 0 {
            (
                " `Some((A, B))` of the dynamics in the slipping mode (every actuated wheel \
                  slips in the direction of its rim speed): state `x = [x, y, phi, eta]`, input \
                  the traction forces `F` (N), `A = dx_dot/dx`, `B = dx_dot/dF`, row-major, with \
                  the smooth branch of the friction law (eq. 28 with the sign). `None` where an \
                  actuated wheel's rim speed is exactly 0 (with friction): its slipping \
                  direction, and so the mode, is undefined there.",
                vec![pose(), eta(), forces],
                " `(A, B)` of `dynamics_jacobians`: `A` is `(3 + K) x (3 + K)`, `B` is \
                 `(3 + K) x NA`, row-major.",
            )
        } else {
            (
                " `Some((A, B))` of the dynamics in the slipping mode (every actuated wheel \
                  slips in the direction of its rim speed) of the steered robot: state `x = [x, \
                  y, phi, eta, beta_s]` (`beta_s` the independent steering angles, rad), input \
                  `[F, beta_s_dot]` (the traction forces in N, then the steering rates in rad/s), \
                  `A = dx_dot/dx`, `B = dx_dot/du`, row-major, with the smooth branch of the \
                  friction law (eq. 28 with the sign); a coordinated wheel's angle moves with \
                  `beta_s` as its condition makes it (implicit function theorem). `angles` are \
                  every angle state, as the step's state holds them: the coordinated ones on \
                  their conditions. `None` where an actuated wheel's rim speed is exactly 0 \
                  (with friction): its slipping direction, and so the mode, is undefined there.",
                vec![pose(), eta(), angles(), forces, steering(open)],
                " `(A, B)` of `dynamics_jacobians`: `A` is `(3 + K + NS) x (3 + K + NS)`, `B` \
                 is `(3 + K + NS) x (NA + NS)`, row-major.",
            )
        };
        out.function(Function {
            name: "dynamics_jacobians",
            doc,
            args,
            outputs: vec![a, b],
            guard: Guard::Stopped(rims.clone()),
            alias: Some(("DynamicsJacobians", alias_doc)),
        })?;
        if let Some(closed) = &mode.closed_loop {
            let l = &closed.linearisation;
            let nc = l.inputs.len() - ns;
            let nc_lit = lit(nc);
            let (a, b) = square(l);
            let abs: Vec<Expr> = closed.commands.iter().map(Expr::abs).collect();
            let integrals =
                Arg::array("integrals", quote!(#nc_lit), &l.state[3 + k + ns..], target);
            let setpoint = Arg::array("setpoint", quote!(#nc_lit), &l.inputs[..nc], target);
            let (doc, args, alias_doc) = if ns == 0 {
                (
                    " `Some((A, B))` of the closed loop with the internal PI controller, no \
                      wheel saturated and every actuated wheel slipping: state `[x, y, phi, eta, \
                      integrals]` (the integrals of the channels' errors), input the setpoint, \
                      `A = dx_dot/dx`, `B = dx_dot/dw`, row-major. `None` where a wheel's command \
                      reaches the force limit or (with friction) a rim speed is exactly 0.",
                    vec![pose(), eta(), integrals, setpoint],
                    " `(A, B)` of `closed_loop_jacobians`: `A` is `(3 + K + NC) x (3 + K + NC)`, \
                     `B` is `(3 + K + NC) x NC`, row-major.",
                )
            } else {
                (
                    " `Some((A, B))` of the closed loop with the internal PI controller, no \
                      wheel saturated and every actuated wheel slipping, of the steered robot: \
                      state `[x, y, phi, eta, beta_s, integrals]` (the independent steering \
                      angles, then the integrals of the channels' errors), input `[w, \
                      beta_s_dot]` (the setpoint, then the steering rates in rad/s), `A = \
                      dx_dot/dx`, `B = dx_dot/du`, row-major; `angles` as for \
                      `dynamics_jacobians`. `None` where a wheel's command reaches the force \
                      limit or (with friction) a rim speed is exactly 0.",
                    vec![pose(), eta(), angles(), integrals, setpoint, steering(l)],
                    " `(A, B)` of `closed_loop_jacobians`: `A` is `(3 + K + NS + NC) x (3 + K + \
                     NS + NC)`, `B` is `(3 + K + NS + NC) x (NC + NS)`, row-major.",
                )
            };
            out.function(Function {
                name: "closed_loop_jacobians",
                doc,
                args,
                outputs: vec![a, b],
                guard: Guard::StoppedOrSaturated(rims, abs, closed.force_limit.clone()),
                alias: Some(("ClosedLoopJacobians", alias_doc)),
            })?;
        }
    }
    Ok(Jacobians {
        items: out.items,
        counts: out.counts,
    })
}

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// One returned array: its entries (row-major) and its type.
#[derive(Clone)]
struct Output {
    entries: Vec<Expr>,
    /// `(rows, columns)` of a matrix, `None` for a vector.
    shape: Option<(usize, usize)>,
    ty: TokenStream,
}

impl Output {
    fn vector(entries: &[Expr], ty: TokenStream) -> Output {
        Output {
            entries: entries.to_vec(),
            shape: None,
            ty,
        }
    }

    fn matrix(m: &SymMatrix, ty: TokenStream) -> Output {
        Output {
            entries: m.entries().to_vec(),
            shape: Some((m.nrows(), m.ncols())),
            ty,
        }
    }

    /// The array expression of the rendered entries.
    fn render(&self, code: &[TokenStream]) -> TokenStream {
        match self.shape {
            None => quote!([#(#code),*]),
            Some((rows, 0)) => {
                let empty = (0..rows).map(|_| quote!([]));
                quote!([#(#empty),*])
            }
            Some((_, cols)) => {
                let rows = code.chunks(cols).map(|r| quote!([#(#r),*]));
                quote!([#(#rows),*])
            }
        }
    }
}

/// When a function returns `None` instead of its outputs.
enum Guard {
    /// Never: it returns its outputs.
    None,
    /// When one of these rim speeds is exactly 0.
    Stopped(Vec<Expr>),
    /// When a rim speed is 0, or one of these command magnitudes reaches the
    /// force limit.
    StoppedOrSaturated(Vec<Expr>, Vec<Expr>, Expr),
}

struct Function {
    name: &'static str,
    doc: &'static str,
    args: Vec<Arg>,
    outputs: Vec<Output>,
    guard: Guard,
    /// A type alias (name, doc) for the tuple of outputs, where spelling it
    /// out in the signature would be hard to read.
    alias: Option<(&'static str, &'static str)>,
}

struct Emitter<'a> {
    params: &'a [(String, TokenStream)],
    target: Target,
    span: Span,
    items: TokenStream,
    counts: Vec<(String, OpCounts)>,
}

impl Emitter<'_> {
    /// `pub fn name(p: &Params, args..) -> outputs` (a tuple when there are
    /// several, in an `Option` with a guard), lowered in one graph so that the
    /// outputs share their subexpressions. An argument the body does not read
    /// is named with a leading underscore.
    fn function(&mut self, f: Function) -> syn::Result<()> {
        let mut symbols: BTreeMap<String, TokenStream> = self.params.iter().cloned().collect();
        for a in &f.args {
            symbols.extend(a.symbols.iter().cloned());
        }
        let (stopped, saturated, limit): (&[Expr], &[Expr], Option<&Expr>) = match &f.guard {
            Guard::None => (&[], &[], None),
            Guard::Stopped(r) => (r, &[], None),
            Guard::StoppedOrSaturated(r, s, l) => (r, s, Some(l)),
        };
        let mut all: Vec<Expr> = stopped.iter().chain(saturated).cloned().collect();
        all.extend(limit.cloned());
        let guards = all.len();
        all.extend(f.outputs.iter().flat_map(|o| o.entries.iter().cloned()));
        let lowered = lower(&all, &symbols, self.target, "t")
            .map_err(|e| syn::Error::new(self.span, e.to_string()))?;
        let reads =
            |names: &[(String, TokenStream)]| names.iter().any(|(s, _)| lowered.used.contains(s));
        let p = if reads(self.params) {
            format_ident!("p")
        } else {
            format_ident!("_p")
        };
        let args = f.args.iter().map(|a| {
            let name = if reads(&a.symbols) {
                format_ident!("{}", a.name)
            } else {
                format_ident!("_{}", a.name)
            };
            let ty = &a.ty;
            quote!(#name: #ty)
        });
        let (guard_code, values) = lowered.outputs.split_at(guards);
        let mut rest = values;
        let mut rendered = Vec::new();
        let mut types = Vec::new();
        for o in &f.outputs {
            let (these, tail) = rest.split_at(o.entries.len());
            rest = tail;
            rendered.push(o.render(these));
            types.push(o.ty.clone());
        }
        let (value, mut ret) = if rendered.len() == 1 {
            (rendered[0].clone(), types[0].clone())
        } else {
            (quote!((#(#rendered),*)), quote!((#(#types),*)))
        };
        if let Some((alias, doc)) = f.alias {
            let alias = format_ident!("{alias}");
            self.items.extend(quote! {
                #[doc = #doc]
                pub type #alias = #ret;
            });
            ret = quote!(#alias);
        }
        let (stopped_code, rest) = guard_code.split_at(stopped.len());
        let (saturated_code, limit_code) = rest.split_at(saturated.len());
        let mut conditions: Vec<TokenStream> =
            stopped_code.iter().map(|v| quote!(#v == 0.0)).collect();
        if let Some(limit) = limit_code.first() {
            conditions.extend(saturated_code.iter().map(|c| quote!(#c >= #limit)));
        }
        let optional = !matches!(f.guard, Guard::None);
        let (ret, body_end) = if optional {
            let check = (!conditions.is_empty()).then(|| {
                quote! {
                    if #(#conditions)||* {
                        return None;
                    }
                }
            });
            (quote!(Option<#ret>), quote!(#check Some(#value)))
        } else {
            (ret, value)
        };
        let statements = &lowered.statements;
        let name = format_ident!("{}", f.name);
        let doc = f.doc;
        self.items.extend(quote! {
            #[doc = #doc]
            #[must_use]
            pub fn #name(#p: &Params, #(#args),*) -> #ret {
                #statements
                #body_end
            }
        });
        self.counts.push((f.name.to_string(), lowered.counts));
        Ok(())
    }
}
