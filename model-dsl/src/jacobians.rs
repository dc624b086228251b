//! Linearisation: the Jacobians an estimator or a controller needs
//! (`conventions.md`, "Linearisation"), derived for any model.
//!
//! - [`kinematic`]: the kinematic model `f(q, u) = S(q) u` (eq. 19
//!   generalised), `A = df/dq` and `B = df/du = S(q)`.
//! - [`DiscreteKinematics`]: one classical RK4 step `q_next = Phi_h(q, u)` of
//!   `q_dot = S(q) u` with `u` held, and the exact derivatives of that map,
//!   `F = dPhi/dq` and `G = dPhi/du` (an extended Kalman filter's prediction
//!   matrices), by the chain rule through the four stages: stage `s` is
//!   evaluated at `p_s = q + c_s h k_(s-1)`, so `dk_s/dq = A(p_s) dp_s/dq` and
//!   `dk_s/du = A(p_s) dp_s/du + B(p_s)`. The result is a DAG in which every
//!   stage is built once and shared.
//! - [`slipping_mode`]: the dynamics (eq. 21, 24 generalised, with the
//!   friction of eq. 28 with the sign) in the mode in which every actuated
//!   wheel slips in the direction of its rim speed: state `[x, y, phi, eta]`,
//!   inputs the traction forces `F_<wheel>`, and, with a controller, the
//!   closed loop with no wheel saturated: state `[x, y, phi, eta, int_<c>]`
//!   (the integrals of the channels' errors), inputs the setpoints `<c>_w`.
//!
//! The paper's robot turns its velocity with its heading, and nothing else
//! enters `A` (eq. 19 differentiated by `phi`):
//!
//! ```
//! use model_dsl::jacobians::{kinematic, DiscreteKinematics};
//! let model = model_dsl::parse_str(
//!     "robot PaperDiffDrive {
//!         params { r = 0.02, b = 0.05 }
//!         wheels {
//!             right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
//!             left:  fixed { alpha = pi/2,  beta = 0,  l = b, radius = r },
//!         }
//!     }",
//! )?;
//! let k = kinematic(&model, &model_dsl::derive(&model)?)?;
//! assert_eq!(
//!     k.a.get(0, 2).to_string(),
//!     "-r*sin(phi)*(theta_left_dot + theta_right_dot)/2"
//! );
//! // One RK4 step of length h: F is the identity where nothing turns.
//! let step = DiscreteKinematics::new(&k, &model_dsl::Expr::sym("h"));
//! assert_eq!(step.f.get(2, 2).to_string(), "1");
//! assert_eq!(step.q_next[2].to_string(), "phi + h*r*(theta_right_dot - theta_left_dot)/(2*b)");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The entries of `A` and `B` are derivatives from [`crate::sym::diff`],
//! simplified like every derived matrix (the normal form, then the e-graph).
//! The RK4 map is not simplified further: its stages are compositions of
//! those entries, and expanding them would only lose the sharing.

use crate::derive::{rotation, Derivation};
use crate::dynamics::{self, Dynamics};
use crate::expr::{Expr, ExprKind};
use crate::model::{LoopKind, Model};
use crate::sym::build::{add, mul};
use crate::sym::diff::{jacobian, sgn};
use crate::sym::normal::canonical;
use crate::sym::{polish_all, SymMatrix};
use std::collections::HashMap;

/// A right-hand side `x_dot = f(x, u)` with its Jacobians `A = df/dx`,
/// `B = df/du`, row-major: `A[i][j] = d x_dot_i / d x_j`.
#[derive(Clone, Debug)]
pub struct Linearisation {
    /// The state `x`, in order: `A`'s columns, and the rows of both.
    pub state: Vec<String>,
    /// The inputs `u`: `B`'s columns.
    pub inputs: Vec<String>,
    /// `f(x, u)`, one entry per state, in the state's and the inputs' symbols.
    pub rates: Vec<Expr>,
    /// `df/dx`, `state x state`.
    pub a: SymMatrix,
    /// `df/du`, `state x inputs`.
    pub b: SymMatrix,
}

/// The kinematic linearisation of `derivation`: state its coordinates `q`,
/// inputs the kinematic model's inputs (`derivation.kinematic_model.cols`),
/// `A = d(S(q) u)/dq` and `B = S(q)`. An input or a coordinate named like a
/// parameter is an error at the parameter, since the two would be one symbol.
pub fn kinematic(model: &Model, derivation: &Derivation) -> syn::Result<Linearisation> {
    let s = &derivation.kinematic_model;
    check_names(model, &derivation.coordinates, "coordinate")?;
    check_names(model, &s.cols, "kinematic input")?;
    let u = SymMatrix::new(s.cols.len(), 1, s.cols.iter().map(Expr::sym).collect());
    let rates = polish_all(
        &s.matrix
            .mul(&u)
            .entries()
            .iter()
            .map(canonical)
            .collect::<Vec<_>>(),
    );
    Ok(Linearisation {
        state: derivation.coordinates.clone(),
        inputs: s.cols.clone(),
        a: jacobian(&rates, &derivation.coordinates),
        b: s.matrix.clone(),
        rates,
    })
}

/// One classical RK4 step of a continuous model and its exact Jacobians.
#[derive(Clone, Debug)]
pub struct DiscreteKinematics {
    /// `Phi_h(q, u) = q + h/6 (k_1 + 2 k_2 + 2 k_3 + k_4)`.
    pub q_next: Vec<Expr>,
    /// `dPhi/dq`, `NQ x NQ`.
    pub f: SymMatrix,
    /// `dPhi/du`, `NQ x NU`.
    pub g: SymMatrix,
}

impl DiscreteKinematics {
    /// The RK4 step of `model` (any [`Linearisation`]; for the kinematic one
    /// this is `q_dot = S(q) u`) with the step `h`, an expression (a symbol
    /// of the caller's choosing, or a number).
    pub fn new(model: &Linearisation, h: &Expr) -> DiscreteKinematics {
        let n = model.state.len();
        let half_h = Expr::frac(1, 2) * h.clone();
        let q: Vec<Expr> = model.state.iter().map(Expr::sym).collect();
        let mut point = Stage {
            at: q.clone(),
            d_dq: SymMatrix::identity(n),
            d_du: SymMatrix::zeros(n, model.inputs.len()),
        };
        let mut slopes = Vec::with_capacity(4);
        for c in [&half_h, &half_h, h] {
            let k = point.slope(model);
            point = Stage {
                at: q
                    .iter()
                    .zip(&k.at)
                    .map(|(qi, ki)| add(qi, &mul(c, ki)))
                    .collect(),
                d_dq: sum(&SymMatrix::identity(n), &k.d_dq.map(|e| mul(c, e))),
                d_du: k.d_du.map(|e| mul(c, e)),
            };
            slopes.push(k);
        }
        slopes.push(point.slope(model));
        let sixth_h = Expr::frac(1, 6) * h.clone();
        let weighted = |pick: &dyn Fn(&Stage) -> Vec<Expr>| -> Vec<Expr> {
            let parts: Vec<Vec<Expr>> = slopes.iter().map(pick).collect();
            (0..parts[0].len())
                .map(|i| increment(parts.iter().map(|p| &p[i]), h, &sixth_h))
                .collect()
        };
        let increment = weighted(&|s| s.at.clone());
        let df = weighted(&|s| s.d_dq.entries().to_vec());
        let dg = weighted(&|s| s.d_du.entries().to_vec());
        DiscreteKinematics {
            q_next: q.iter().zip(&increment).map(|(a, b)| add(a, b)).collect(),
            f: sum(&SymMatrix::identity(n), &SymMatrix::new(n, n, df)),
            g: SymMatrix::new(n, model.inputs.len(), dg),
        }
    }
}

/// `h/6 (k_1 + 2 k_2 + 2 k_3 + k_4)` with equal slopes taken together: a
/// rate that does not depend on the state is the same in every stage, and
/// its increment is `h k`.
fn increment<'e>(slopes: impl Iterator<Item = &'e Expr>, h: &Expr, sixth_h: &Expr) -> Expr {
    let mut groups: Vec<(i64, &Expr)> = Vec::new();
    for (w, k) in [1, 2, 2, 1].into_iter().zip(slopes) {
        if k.is_zero_literal() {
            continue;
        }
        match groups.iter_mut().find(|(_, g)| *g == k) {
            Some((total, _)) => *total += w,
            None => groups.push((w, k)),
        }
    }
    match groups.as_slice() {
        [] => Expr::zero(),
        [(w, k)] => mul(&mul(&Expr::frac(*w, 6), h), k),
        _ => mul(
            sixth_h,
            &groups
                .iter()
                .map(|(w, k)| mul(&Expr::int(*w), k))
                .fold(Expr::zero(), |acc, t| add(&acc, &t)),
        ),
    }
}

/// A point of the RK4 step with its derivatives by `q` and `u`, or (as a
/// slope) a stage's `k_s` with its derivatives.
struct Stage {
    at: Vec<Expr>,
    d_dq: SymMatrix,
    d_du: SymMatrix,
}

impl Stage {
    /// `k = f(p, u)`, `dk/dq = A(p) dp/dq`, `dk/du = A(p) dp/du + B(p)`.
    fn slope(&self, model: &Linearisation) -> Stage {
        let map: HashMap<&str, Expr> = model
            .state
            .iter()
            .map(String::as_str)
            .zip(self.at.iter().cloned())
            .collect();
        let mut at = Substitution::new(&map);
        let a = at.matrix(&model.a);
        let b = at.matrix(&model.b);
        Stage {
            at: model.rates.iter().map(|e| at.apply(e)).collect(),
            d_dq: a.mul(&self.d_dq),
            d_du: sum(&a.mul(&self.d_du), &b),
        }
    }
}

/// The dynamics of a robot in the slipping mode, open and closed loop.
#[derive(Clone, Debug)]
pub struct SlippingMode {
    /// State `[x, y, phi, eta]`, inputs the traction forces `F_<wheel>`.
    pub open_loop: Linearisation,
    /// With the model's controller and no wheel saturated: state `[x, y,
    /// phi, eta, int_<c>]`, inputs the setpoints `<c>_w` (`c` a channel:
    /// a mobility velocity for `loop = body`, a rim speed `v_<wheel>` for
    /// `loop = wheels`). `None` without a controller, or where its gains or
    /// allocation do not fit the robot (the simulator refuses that loop too).
    pub closed_loop: Option<ClosedLoop>,
    /// The actuated wheels, in the order of the forces.
    pub wheels: Vec<String>,
    /// Each actuated wheel's rim speed `force_map^T eta`, in the eta symbols.
    pub rim_speeds: Vec<Expr>,
    /// Whether the model has friction. Without it the formulas hold at every
    /// point; with it the mode needs every rim speed non-zero.
    pub friction: bool,
}

/// The closed loop's linearisation and what its mode needs.
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    pub linearisation: Linearisation,
    /// Each wheel's command before saturation, in the closed loop's symbols;
    /// the mode needs `|command| < force_limit` for every wheel.
    pub commands: Vec<Expr>,
    pub force_limit: Expr,
}

impl SlippingMode {
    /// The first actuated wheel whose rim speed is 0 where `env` gives the
    /// symbols' values, which leaves the mode undefined (its slipping
    /// direction, `sgn(v)`, is); `None` when the mode holds, or the model has
    /// no friction. An error when a rim speed does not evaluate.
    pub fn stopped_wheel(
        &self,
        env: &dyn Fn(&str) -> Option<f64>,
    ) -> Result<Option<&str>, crate::expr::EvalError> {
        if !self.friction {
            return Ok(None);
        }
        for (wheel, v) in self.wheels.iter().zip(&self.rim_speeds) {
            if v.eval(env)? == 0.0 {
                return Ok(Some(wheel));
            }
        }
        Ok(None)
    }
}

/// The slipping-mode dynamics of `model` (`conventions.md`, linearisation),
/// or `None` when it has no dynamics (no `body` block, a steered wheel, an
/// actuated castor).
pub fn slipping_mode(model: &Model, derivation: &Derivation) -> syn::Result<Option<SlippingMode>> {
    let steered = model
        .wheels
        .iter()
        .any(|w| matches!(w.kind, crate::model::WheelKind::Steered));
    if model.body.is_none() || steered || dynamics::check_supported(model).is_err() {
        return Ok(None);
    }
    let wheels: Vec<String> = model.actuated_wheels().map(|w| w.name.clone()).collect();
    let d = dynamics::derive_dynamics(
        model,
        &derivation.sigma.matrix,
        &derivation.sigma.cols,
        &derivation.rolling_rows.matrix,
        &wheels,
    )?;
    let forces: Vec<String> = wheels
        .iter()
        .map(|w| dynamics::net_force_symbol(w))
        .collect();
    let mut state: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    state.extend(d.eta.iter().cloned());
    check_names(model, &state, "state")?;
    check_names(model, &forces, "force input")?;
    let eta: Vec<Expr> = d.eta.iter().map(Expr::sym).collect();
    let rim_speeds: Vec<Expr> = d
        .force_map
        .transpose()
        .mul(&column(eta.clone()))
        .entries()
        .iter()
        .map(canonical)
        .collect();
    let friction = friction_forces(model, &d, &rim_speeds);
    let pose_rates = pose_rates(&d, &eta);
    let traction: Vec<Expr> = forces.iter().map(Expr::sym).collect();
    let open_loop = linearise(
        state.clone(),
        forces.clone(),
        &pose_rates,
        &accelerations(&d, &forces, &traction, &friction),
        &[],
    );
    let closed_loop = closed_loop(model, &d, &state, &rim_speeds, &pose_rates, &friction)?;
    Ok(Some(SlippingMode {
        open_loop,
        closed_loop,
        wheels,
        rim_speeds,
        friction: model.friction.is_some(),
    }))
}

/// `[x_dot, y_dot, phi_dot] = R(phi) Sigma eta`.
fn pose_rates(d: &Dynamics, eta: &[Expr]) -> Vec<Expr> {
    rotation()
        .mul(&d.sigma.mul(&column(eta.to_vec())))
        .entries()
        .iter()
        .map(canonical)
        .collect()
}

/// Each actuated wheel's friction while it slips, eq. (28) with the sign:
/// `sgn(v) (F_k + (F_s - F_k) exp(-c_s |v|)) + mu_v v`, with `F_k = mu_k
/// F_N`, `F_s = mu_s F_N`; zero without a `friction` block.
fn friction_forces(model: &Model, d: &Dynamics, rim_speeds: &[Expr]) -> Vec<Expr> {
    let Some(fr) = &model.friction else {
        return vec![Expr::zero(); rim_speeds.len()];
    };
    rim_speeds
        .iter()
        .zip(&d.normal_loads)
        .map(|(v, load)| {
            let f_k = fr.mu_k.clone() * load.clone();
            let f_s = fr.mu_s.clone() * load.clone();
            let stribeck = (-(fr.c_s.clone() * v.abs())).exp();
            sgn(v) * (f_k.clone() + (f_s - f_k) * stribeck) + fr.mu_v.clone() * v.clone()
        })
        .collect()
}

/// `eta_dot` with each wheel's net force `traction - friction` in place of
/// the net force symbol `forces[i]` of [`Dynamics::acceleration`].
fn accelerations(
    d: &Dynamics,
    forces: &[String],
    traction: &[Expr],
    friction: &[Expr],
) -> Vec<Expr> {
    let net: HashMap<&str, Expr> = forces
        .iter()
        .map(String::as_str)
        .zip(traction.iter().zip(friction).map(|(t, f)| t - f))
        .collect();
    let mut at = Substitution::new(&net);
    d.acceleration.iter().map(|e| at.apply(e)).collect()
}

/// The [`Linearisation`] of the rates `pose ++ velocity ++ extra`.
fn linearise(
    state: Vec<String>,
    inputs: Vec<String>,
    pose: &[Expr],
    velocity: &[Expr],
    extra: &[Expr],
) -> Linearisation {
    let rates: Vec<Expr> = pose.iter().chain(velocity).chain(extra).cloned().collect();
    Linearisation {
        a: jacobian(&rates, &state),
        b: jacobian(&rates, &inputs),
        state,
        inputs,
        rates,
    }
}

/// The closed loop of the internal PI controller with no wheel saturated
/// (`conventions.md`, internal control loop): per channel `c`, the error
/// `e_c = <c>_w - y_c` (`y` the mobility velocities or the rim speeds),
/// `int_<c>_dot = e_c`, and the wheel commands `alloc (kp e + ki int)`.
fn closed_loop(
    model: &Model,
    d: &Dynamics,
    open_state: &[String],
    rim_speeds: &[Expr],
    pose_rates: &[Expr],
    friction: &[Expr],
) -> syn::Result<Option<ClosedLoop>> {
    let Some(c) = &model.controller else {
        return Ok(None);
    };
    let (channels, measured, alloc): (Vec<String>, Vec<Expr>, Option<SymMatrix>) = match c.loop_kind
    {
        LoopKind::Body => (
            d.eta.clone(),
            d.eta.iter().map(Expr::sym).collect(),
            d.force_map.pinv(),
        ),
        LoopKind::Wheels => (
            d.wheels.iter().map(|w| format!("v_{w}")).collect(),
            rim_speeds.to_vec(),
            Some(SymMatrix::identity(d.wheels.len())),
        ),
    };
    let gains = |g: &[Expr]| match g.len() {
        1 => Some(vec![g[0].clone(); channels.len()]),
        n if n == channels.len() => Some(g.to_vec()),
        _ => None,
    };
    let (Some(kp), Some(ki), Some(alloc)) = (gains(&c.kp), gains(&c.ki), alloc) else {
        return Ok(None);
    };
    let integrals: Vec<String> = channels.iter().map(|ch| format!("int_{ch}")).collect();
    let setpoints: Vec<String> = channels.iter().map(|ch| format!("{ch}_w")).collect();
    check_names(model, &integrals, "controller integral")?;
    check_names(model, &setpoints, "setpoint")?;
    let errors: Vec<Expr> = setpoints
        .iter()
        .zip(&measured)
        .map(|(w, y)| Expr::sym(w) - y.clone())
        .collect();
    let outputs: Vec<Expr> = (0..channels.len())
        .map(|i| kp[i].clone() * errors[i].clone() + ki[i].clone() * Expr::sym(&integrals[i]))
        .collect();
    let commands: Vec<Expr> = alloc
        .mul(&column(outputs))
        .entries()
        .iter()
        .map(canonical)
        .collect();
    let forces: Vec<String> = d
        .wheels
        .iter()
        .map(|w| dynamics::net_force_symbol(w))
        .collect();
    let mut state = open_state.to_vec();
    state.extend(integrals);
    let linearisation = linearise(
        state,
        setpoints,
        pose_rates,
        &accelerations(d, &forces, &commands, friction),
        &errors,
    );
    Ok(Some(ClosedLoop {
        linearisation,
        commands,
        force_limit: c.force_limit.clone(),
    }))
}

/// An error at the first parameter named like one of `names` (a `what`).
fn check_names(model: &Model, names: &[String], what: &str) -> syn::Result<()> {
    match names.iter().find_map(|n| model.param(n)) {
        None => Ok(()),
        Some(p) => Err(syn::Error::new(
            p.span,
            format!(
                "parameter `{}` has the name of a {what} of the linearisation; rename the parameter",
                p.name
            ),
        )),
    }
}

fn column(entries: Vec<Expr>) -> SymMatrix {
    SymMatrix::new(entries.len(), 1, entries)
}

/// Replaces symbols by expressions, keeping every sub-tree that does not
/// change (so stages that do not depend on the state stay one node) and
/// sharing the result for sub-trees shared by pointer.
struct Substitution<'a> {
    map: &'a HashMap<&'a str, Expr>,
    memo: HashMap<*const ExprKind, Expr>,
}

impl<'a> Substitution<'a> {
    fn new(map: &'a HashMap<&'a str, Expr>) -> Substitution<'a> {
        Substitution {
            map,
            memo: HashMap::new(),
        }
    }

    fn matrix(&mut self, m: &SymMatrix) -> SymMatrix {
        let data = m.entries().iter().map(|e| self.apply(e)).collect();
        SymMatrix::new(m.nrows(), m.ncols(), data)
    }

    fn apply(&mut self, e: &Expr) -> Expr {
        if let Some(done) = self.memo.get(&e.as_ptr()) {
            return done.clone();
        }
        let same = |new: &Expr, old: &Expr| new.ptr_eq(old);
        let out = match e.kind() {
            ExprKind::Num(_) | ExprKind::Pi => e.clone(),
            ExprKind::Sym(s) => match self.map.get(s.as_str()) {
                Some(x) if !matches!(x.kind(), ExprKind::Sym(same) if same == s) => x.clone(),
                _ => e.clone(),
            },
            ExprKind::Neg(a) => {
                let x = self.apply(a);
                if same(&x, a) {
                    e.clone()
                } else {
                    -x
                }
            }
            ExprKind::Pow(a, n) => {
                let x = self.apply(a);
                if same(&x, a) {
                    e.clone()
                } else {
                    x.pow(*n)
                }
            }
            ExprKind::Func(f, a) => {
                let x = self.apply(a);
                if same(&x, a) {
                    e.clone()
                } else {
                    Expr::func(*f, x)
                }
            }
            ExprKind::Func2(f, a, b) => {
                let (x, y) = (self.apply(a), self.apply(b));
                if same(&x, a) && same(&y, b) {
                    e.clone()
                } else {
                    Expr::func2(*f, x, y)
                }
            }
            ExprKind::Add(a, b)
            | ExprKind::Sub(a, b)
            | ExprKind::Mul(a, b)
            | ExprKind::Div(a, b) => {
                let (x, y) = (self.apply(a), self.apply(b));
                if same(&x, a) && same(&y, b) {
                    e.clone()
                } else {
                    match e.kind() {
                        ExprKind::Add(..) => x + y,
                        ExprKind::Sub(..) => x - y,
                        ExprKind::Mul(..) => x * y,
                        _ => x / y,
                    }
                }
            }
        };
        self.memo.insert(e.as_ptr(), out.clone());
        out
    }
}

/// Entry-wise `a + b`, skipping literal zeros.
fn sum(a: &SymMatrix, b: &SymMatrix) -> SymMatrix {
    let data = a
        .entries()
        .iter()
        .zip(b.entries())
        .map(|(x, y)| add(x, y))
        .collect();
    SymMatrix::new(a.nrows(), a.ncols(), data)
}
