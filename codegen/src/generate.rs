//! The emitted module for one model: its constants, `Params`, the
//! kinematics functions (paper eq. 13 as a residual, eq. 19, and the forward
//! and inverse kinematics of `conventions.md`) and their Jacobians
//! ([`crate::jacobians`]).

use crate::emit::OpCounts;
use crate::function::{times_vector, Arg, Function};
use crate::target::{Math, Target};
use model_dsl::derive::{Derivation, Labeled};
use model_dsl::Model;
use proc_macro2::{Literal, Span, TokenStream};
use quote::quote;
use std::collections::BTreeMap;

/// How to emit a model.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Options {
    pub target: Target,
    /// The command that produced the file, named in its header (`chassis
    /// codegen models/x.chassis`); empty for the `robot!` macro.
    pub command: String,
}

/// The emitted items of one model and what each function costs.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The module's items (no surrounding `mod`): constants, `Params`,
    /// functions, preceded by the module's inner doc attributes.
    pub items: TokenStream,
    /// `(function, operations per call)` in the order the functions appear.
    pub counts: Vec<(String, OpCounts)>,
}

/// Emits the kinematics of `model` as Rust items.
///
/// Every function takes the parameters, the coordinates and one input
/// array by reference and returns an array: no allocation, no checks, no
/// dispatch. `forward_kinematics` exists only when the derivation has one
/// (`delta_s = 0` and `J1a Sigma` of full column rank).
pub fn generate(
    model: &Model,
    derivation: &Derivation,
    options: &Options,
) -> syn::Result<Generated> {
    let span = model.name_span;
    let target = options.target;
    let coords = &derivation.coordinates;

    let params = ParamFields::new(model)?;
    for c in coords {
        if params.fields.contains_key(c) {
            return Err(syn::Error::new(
                model.param(c).map_or(span, |p| p.span),
                format!("parameter `{c}` has the name of a coordinate; rename the parameter"),
            ));
        }
    }
    let param_arg = Arg {
        name: "p",
        ty: quote!(&Params),
        symbols: params.symbols(),
    };
    let q_arg = || Arg::array("q", quote!(NQ), coords, target);

    let mut items = TokenStream::new();
    let mut counts = Vec::new();
    let mut push = |f: Function, items: &mut TokenStream| -> syn::Result<()> {
        let (tokens, c) = f.emit(target, span)?;
        items.extend(tokens);
        counts.push((f.name.to_string(), c));
        Ok(())
    };

    let actuated: Vec<String> = model.actuated_wheels().map(|w| w.name.clone()).collect();
    let cm = &derivation.constraint_matrix;
    let ik = &derivation.inverse_kinematics;
    let km = &derivation.kinematic_model;
    items.extend(constants(derivation, &actuated));
    items.extend(params.tokens(model, target)?);

    if let Some(fk) = &derivation.forward_kinematics {
        check_shape(fk, 3, actuated.len(), "forward kinematics", span)?;
        let speeds = internal_names("wheel_speeds", fk.cols.len());
        let outputs = times_vector(&fk.matrix, &speeds);
        push(
            Function {
                name: "forward_kinematics",
                docs: doc_lines(&format!(
                    " The global velocity `[x_dot, y_dot, phi_dot]` the actuated wheels' rolling \
                     rates `[{}]` (rad/s) give: `R(phi) Sigma pinv(J1a Sigma) J2a theta_dot_a` \
                     (conventions.md; the paper's eq. 19 for its robot). Exact for consistent \
                     wheel speeds, least squares in rim-speed units otherwise.",
                    fk.cols.join(", ")
                )),
                args: vec![
                    param_arg.clone_symbols(),
                    q_arg(),
                    Arg::array("wheel_speeds", quote!(NA), &speeds, target),
                ],
                outputs: &outputs,
                len: quote!(3),
            },
            &mut items,
        )?;
    }

    check_shape(ik, ik.rows.len(), 3, "inverse kinematics", span)?;
    let xi_dot = internal_names("xi_dot", 3);
    let ik_out = times_vector(&ik.matrix, &xi_dot);
    push(
        Function {
            name: "inverse_kinematics",
            docs: doc_lines(&format!(
                " Every wheel's rate `[{}]` for the global velocity `xi_dot = [x_dot, y_dot, \
                 phi_dot]`: `theta_dot_i = J1_i R(phi)^-1 xi_dot / (r_i cos gamma_i)` and a \
                 castor's `beta_dot` from its sliding row (conventions.md). Defined for every \
                 `xi_dot`, meaningful for admissible ones.",
                ik.rows.join(", ")
            )),
            args: vec![
                param_arg.clone_symbols(),
                q_arg(),
                Arg::array("xi_dot", quote!(3), &xi_dot, target),
            ],
            outputs: &ik_out,
            len: quote!(NW),
        },
        &mut items,
    )?;

    check_shape(cm, cm.rows.len(), coords.len(), "constraint matrix", span)?;
    let q_dot = internal_names("q_dot", coords.len());
    let residual = times_vector(&cm.matrix, &q_dot);
    push(
        Function {
            name: "constraint_residual",
            docs: doc_lines(&format!(
                " `A(q) q_dot`, one entry per constraint row `[{}]` (the paper's eq. 13 \
                 generalised): zero for every admissible motion, so its size measures how far \
                 `q_dot` is from one.",
                cm.rows.join(", ")
            )),
            args: vec![
                param_arg.clone_symbols(),
                q_arg(),
                Arg::array("q_dot", quote!(NQ), &q_dot, target),
            ],
            outputs: &residual,
            len: quote!(NR),
        },
        &mut items,
    )?;

    check_shape(km, coords.len(), km.cols.len(), "kinematic model", span)?;
    let u = internal_names("u", km.cols.len());
    let km_out = times_vector(&km.matrix, &u);
    push(
        Function {
            name: "kinematic_model",
            docs: doc_lines(&format!(
                " `q_dot = S(q) u` for the inputs `u = [{}]` (the paper's eq. 19 generalised); \
                 every result satisfies `constraint_residual(p, q, &q_dot) = 0`.",
                km.cols.join(", ")
            )),
            args: vec![param_arg, q_arg(), Arg::array("u", quote!(NU), &u, target)],
            outputs: &km_out,
            len: quote!(NQ),
        },
        &mut items,
    )?;

    let jacobians = crate::jacobians::generate(model, derivation, &params.symbols(), target)?;
    items.extend(jacobians.items);
    counts.extend(jacobians.counts);

    let step = crate::step::generate(model, derivation, &params.symbols(), target)?;
    if let Some(step) = &step {
        items.extend(step.items.clone());
        counts.extend(step.counts.iter().cloned());
    }
    let doc = module_doc(model, derivation, options, &counts);
    let math_note = match target.math {
        Math::Std => quote!(),
        Math::Libm => {
            quote!(#![doc = " Float functions come from `libm`: the module needs no `std` (`#![no_std]`-ready)."])
        }
    };
    Ok(Generated {
        items: quote! {
            #(#![doc = #doc])*
            #math_note
            #items
        },
        counts,
    })
}

impl Arg {
    /// Another `p: &Params` argument over the same symbols.
    fn clone_symbols(&self) -> Arg {
        Arg {
            name: self.name,
            ty: self.ty.clone(),
            symbols: self.symbols.clone(),
        }
    }
}

/// Symbol names for an array argument's entries; the brackets keep them
/// apart from every name a model can declare.
fn internal_names(array: &str, len: usize) -> Vec<String> {
    (0..len).map(|i| format!("{array}[{i}]")).collect()
}

fn check_shape(m: &Labeled, rows: usize, cols: usize, what: &str, span: Span) -> syn::Result<()> {
    let shape = (m.matrix.nrows(), m.matrix.ncols());
    if shape != (rows, cols) || m.rows.len() != rows || m.cols.len() != cols {
        return Err(syn::Error::new(
            span,
            format!(
                "the derived {what} is {}x{} with {} row and {} column names, expected {rows}x{cols}",
                shape.0,
                shape.1,
                m.rows.len(),
                m.cols.len()
            ),
        ));
    }
    Ok(())
}

fn doc_lines(text: &str) -> Vec<String> {
    text.lines().map(str::to_string).collect()
}

fn str_array(names: &[String]) -> TokenStream {
    quote!([#(#names),*])
}

fn usize_lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// `NQ`, `NA`, `NW`, `NR`, `NU` and the names that go with them.
fn constants(derivation: &Derivation, actuated: &[String]) -> TokenStream {
    let nq = usize_lit(derivation.coordinates.len());
    let na = usize_lit(actuated.len());
    let nw = usize_lit(derivation.inverse_kinematics.rows.len());
    let nr = usize_lit(derivation.constraint_matrix.rows.len());
    let nu = usize_lit(derivation.kinematic_model.cols.len());
    let coordinates = str_array(&derivation.coordinates);
    let actuated = str_array(actuated);
    let wheel_rates = str_array(&derivation.inverse_kinematics.rows);
    let constraints = str_array(&derivation.constraint_matrix.rows);
    let inputs = str_array(&derivation.kinematic_model.cols);
    quote! {
        /// The number of coordinates `q`.
        pub const NQ: usize = #nq;
        /// The number of actuated wheels.
        pub const NA: usize = #na;
        /// The number of wheel rates `inverse_kinematics` returns.
        pub const NW: usize = #nw;
        /// The number of constraint rows `constraint_residual` returns.
        pub const NR: usize = #nr;
        /// The number of inputs `u` of `kinematic_model`.
        pub const NU: usize = #nu;
        /// The coordinates `q`, in order: pose, rolling angles, steering angles.
        pub const COORDINATES: [&str; NQ] = #coordinates;
        /// The actuated wheels, in declaration order (the entries of `wheel_speeds`).
        pub const ACTUATED_WHEELS: [&str; NA] = #actuated;
        /// The entries `inverse_kinematics` returns.
        pub const WHEEL_RATES: [&str; NW] = #wheel_rates;
        /// The rows of `constraint_residual`.
        pub const CONSTRAINTS: [&str; NR] = #constraints;
        /// The inputs `u` of `kinematic_model`.
        pub const INPUTS: [&str; NU] = #inputs;
    }
}

/// The `Params` struct: one field per model parameter.
struct ParamFields {
    /// Parameter name to field identifier.
    fields: BTreeMap<String, proc_macro2::Ident>,
}

impl ParamFields {
    fn new(model: &Model) -> syn::Result<ParamFields> {
        let mut fields = BTreeMap::new();
        for p in &model.params {
            let ident: proc_macro2::Ident = syn::parse_str(&p.name).map_err(|_| {
                syn::Error::new(
                    p.span,
                    format!("parameter `{}` is not a Rust identifier; rename it", p.name),
                )
            })?;
            fields.insert(p.name.clone(), ident);
        }
        Ok(ParamFields { fields })
    }

    fn symbols(&self) -> Vec<(String, TokenStream)> {
        self.fields
            .iter()
            .map(|(name, ident)| (name.clone(), quote!(p.#ident)))
            .collect()
    }

    /// The struct and its `Default`, which computes each parameter from its
    /// definition in declaration order, so those defined from others follow
    /// them (changing a field afterwards changes only that field).
    fn tokens(&self, model: &Model, target: Target) -> syn::Result<TokenStream> {
        let float = target.float_type();
        let mut decls = TokenStream::new();
        let mut lets = TokenStream::new();
        let mut locals: BTreeMap<String, TokenStream> = BTreeMap::new();
        for p in &model.params {
            let ident = &self.fields[&p.name];
            let doc = format!(" `{} = {}` in the model.", p.name, p.value);
            decls.extend(quote!(#[doc = #doc] pub #ident: #float,));
            let lowered = crate::emit::lower(
                std::slice::from_ref(&p.value),
                &locals,
                target,
                &format!("{}_", p.name),
            )
            .map_err(|e| syn::Error::new(p.span, e.to_string()))?;
            let statements = &lowered.statements;
            let value = &lowered.outputs[0];
            lets.extend(if statements.is_empty() {
                quote!(let #ident: #float = #value;)
            } else {
                quote!(let #ident: #float = { #statements #value };)
            });
            locals.insert(p.name.clone(), quote!(#ident));
        }
        let field_names: Vec<_> = model.params.iter().map(|p| &self.fields[&p.name]).collect();
        let allow = self
            .fields
            .keys()
            .any(|n| n.chars().any(|c| c.is_ascii_uppercase()))
            .then(|| quote!(#[allow(non_snake_case)]));
        let robot = format!(" The parameters of `{}`, in model units.", model.name);
        Ok(quote! {
            #[doc = #robot]
            #[derive(Clone, Copy, Debug, PartialEq)]
            #allow
            pub struct Params {
                #decls
            }

            /// The model file's values.
            impl Default for Params {
                #allow
                fn default() -> Params {
                    #lets
                    Params { #(#field_names),* }
                }
            }
        })
    }
}

/// The module's doc: the model, the command, the operation counts.
fn module_doc(
    model: &Model,
    derivation: &Derivation,
    options: &Options,
    counts: &[(String, OpCounts)],
) -> Vec<String> {
    let what = if crate::step::missing_dynamics(model).is_none() {
        "Kinematics and dynamics"
    } else {
        "Kinematics"
    };
    let mut doc = vec![format!(" {what} of the robot `{}`", model.name)];
    let m = &derivation.mobility;
    doc.push(format!(
        " (mobility class ({},{}), coordinates `{}`).",
        m.class.0,
        m.class.1,
        derivation.coordinates.join(", ")
    ));
    if !options.command.is_empty() {
        doc.push(String::new());
        doc.push(format!(" Generated by `{}`.", options.command));
    }
    doc.push(String::new());
    doc.push(" Operations per call, each shared subexpression counted once:".to_string());
    doc.push(String::new());
    for (name, c) in counts {
        doc.push(format!(" - `{name}`: {c}"));
    }
    doc.push(String::new());
    match crate::step::missing_dynamics(model) {
        None => doc.extend(
            [
                " `step` advances a `State` by one classical RK4 step of the dynamics with",
                " friction (stick/slip events located inside the step) and the internal PI",
                " loop: `chassis_sim`'s algorithm, the one `chassis simulate` runs, over",
                " this robot's functions (`Dynamics`), with no allocation. `initial_state`",
                " makes the first `State`; `Input` carries the wheel forces (open loop) or",
                " the setpoint.",
            ]
            .map(String::from),
        ),
        Some(why) => doc.push(format!(" No `step`: {why}.")),
    }
    if derivation.forward_kinematics.is_none() {
        doc.push(String::new());
        doc.push(
            " No `forward_kinematics`: the robot is steered or its actuated wheels do not \
             determine its motion."
                .to_string(),
        );
    }
    doc
}

/// `PaperDiffDrive` -> `paper_diff_drive`: the module `robot!` expands to.
pub fn module_name(robot: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = robot.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        if c.is_uppercase() {
            let prev_lower =
                i > 0 && (chars[i - 1].is_lowercase() || chars[i - 1].is_ascii_digit());
            let next_lower = chars.get(i + 1).is_some_and(|n| n.is_lowercase());
            let prev_upper = i > 0 && chars[i - 1].is_uppercase();
            if i > 0 && (prev_lower || (prev_upper && next_lower)) && !out.ends_with('_') {
                out.push('_');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}
