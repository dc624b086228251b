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
//!   wheel slips in the direction of its rim speed: state `[x, y, phi, eta,
//!   beta_s]`, inputs the traction forces `F_<wheel>` and the steering rates
//!   `beta_s_dot`, and, with a controller, the closed loop with no wheel
//!   saturated: state `[x, y, phi, eta, beta_s, int_<c>]` (the integrals of
//!   the channels' errors), inputs the setpoints `<c>_w` and the steering
//!   rates. `beta_s` are the independent steering angles (conventions.md,
//!   "Dynamics of steered and castor robots"), none without steered wheels.
//!
//! Which robots have which block (what `chassis derive --jacobians` prints,
//! and `chassis codegen` emits):
//!
//! - the kinematic block (and its RK4 step): every robot that derives;
//! - `dynamics`: every robot with a `body` block, fixed, Swedish, spherical,
//!   castor (unactuated), steered and coordinated steered wheels alike (the
//!   shipped car and tricycle too), at a point where no actuated wheel's rim
//!   speed is 0 (with friction); none with an actuated castor, whose
//!   dynamics chassis does not derive;
//! - `closed_loop`: those of them with a `controller` whose gains fit its
//!   channels, at a point where no wheel's command reaches the force limit.
//!
//! A coordinated wheel's angle is no state: it follows `beta_s` as its
//! condition makes it, and the numbers take it on the condition
//! ([`SlippingMode::coordinate`]).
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

use crate::controller::Allocation;
use crate::derive::{rotation, Derivation};
use crate::dynamics::{self, Dynamics};
use crate::expr::{Expr, ExprKind};
use crate::model::{LoopKind, Model};
use crate::sym::build::{add, mul, sub};
use crate::sym::diff::{derivative, jacobian, sgn};
use crate::sym::normal::canonical;
use crate::sym::{polish_all, SymMatrix};
use std::collections::{BTreeMap, HashMap};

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
    /// State `[x, y, phi, eta, beta_s]` (`beta_s` the independent steering
    /// angles, none without steered wheels), inputs the traction forces
    /// `F_<wheel>` and then the steering rates `beta_s_dot`.
    pub open_loop: Linearisation,
    /// With the model's controller and no wheel saturated: state `[x, y,
    /// phi, eta, beta_s, int_<c>]`, inputs the setpoints `<c>_w` and then the
    /// steering rates (`c` a channel: a mobility velocity for `loop = body`,
    /// a rim speed `v_<wheel>` for `loop = wheels`). `None` without a
    /// controller, or where its gains or allocation do not fit the robot (the
    /// simulator refuses that loop too).
    pub closed_loop: Option<ClosedLoop>,
    /// The actuated wheels, in the order of the forces.
    pub wheels: Vec<String>,
    /// Each actuated wheel's rim speed `force_map^T eta`, in the eta symbols
    /// (and the steering angles).
    pub rim_speeds: Vec<Expr>,
    /// Whether the model has friction. Without it the formulas hold at every
    /// point; with it the mode needs every rim speed non-zero.
    pub friction: bool,
    /// The independent steering angles `beta_s`, the last entries of the
    /// open loop's state.
    pub steering: Vec<String>,
    /// The coordinated steered wheels, whose angles follow from `beta_s`.
    pub coordinated: Vec<Coordinated>,
    /// One mobility velocity: `s(beta)`, with `s eta_1` the forward speed of
    /// the reference point.
    pub forward_speed: Option<Expr>,
}

/// A coordinated steered wheel: its angle is the root of its condition
/// `g(beta_s, beta_k) = 0` nearest where its search starts, as in the
/// simulator, and it moves with `beta_s` by the implicit function theorem.
#[derive(Clone, Debug)]
pub struct Coordinated {
    /// Its angle `beta_k`, a symbol of the Jacobians' entries.
    pub angle: String,
    /// `g`, and `dg/dbeta_k`.
    pub condition: Expr,
    pub slope: Expr,
    /// Where the search for its root starts: its plane parallel to the first
    /// independent steered wheel's.
    pub start: Expr,
    /// `dbeta_k/dbeta_s = -(dg/dbeta_s) / (dg/dbeta_k)`, one per independent
    /// angle.
    pub by_steering: Vec<Expr>,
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

/// Newton iterations on a coordination condition, as many as the
/// simulator's.
const COORDINATION_ITERATIONS: usize = 32;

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

    /// Puts every coordinated wheel's angle into `values` (which give the
    /// parameters and `beta_s`): the root of its condition nearest
    /// `values`' own angle for the wheels in `given`, nearest its
    /// [`Coordinated::start`] for the others, by Newton's method as the
    /// simulator finds it. An error naming the wheel where the condition has
    /// no root there (or its slope `dg/dbeta_k` vanishes, so that the wheel
    /// does not follow `beta_s`).
    pub fn coordinate(
        &self,
        values: &mut BTreeMap<String, f64>,
        given: &dyn Fn(&str) -> bool,
    ) -> Result<(), String> {
        for c in &self.coordinated {
            let cannot = |e: crate::expr::EvalError| {
                format!("cannot evaluate the coordination of `{}`: {e}", c.angle)
            };
            let start = match values.get(&c.angle) {
                Some(&v) if given(&c.angle) => v,
                _ => c.start.eval_map(values).map_err(cannot)?,
            };
            let mut beta = start;
            let mut converged = false;
            for _ in 0..COORDINATION_ITERATIONS {
                values.insert(c.angle.clone(), beta);
                let g = c.condition.eval_map(values).map_err(cannot)?;
                let step = g / c.slope.eval_map(values).map_err(cannot)?;
                if !step.is_finite() {
                    break;
                }
                beta -= step;
                if step.abs() <= 4.0 * f64::EPSILON * (1.0 + beta.abs()) {
                    converged = true;
                    break;
                }
            }
            if !converged {
                let wheel = c.angle.strip_prefix("beta_").unwrap_or(&c.angle);
                let steering = self
                    .steering
                    .iter()
                    .map(|b| format!("{b} = {}", values.get(b).copied().unwrap_or(f64::NAN)))
                    .collect::<Vec<_>>()
                    .join(", ");
                return Err(format!(
                    "coordinated wheel `{wheel}` has no root of its coordination condition \
                     `{} = 0` near {} = {start} rad at {steering}: Newton's method does not \
                     converge, so the wheel's angle does not follow the steering there",
                    c.condition, c.angle
                ));
            }
            values.insert(c.angle.clone(), beta);
        }
        Ok(())
    }

    /// The point of a steady turn at the forward speed `speed` (m/s) of the
    /// reference point, for a robot with one mobility velocity: `values`
    /// (parameters, pose, `beta_s`) with the coordinated angles
    /// ([`SlippingMode::coordinate`], from their starts), `eta_1 = speed /
    /// s(beta)` and every steering rate 0. An error where the forward speed
    /// does not determine the motion (`s(beta) = 0`: Sigma's `x_dot_L` row
    /// vanishes, as for a car whose front wheel's axle passes through the
    /// rear axle's midpoint), naming the wheel and its angle.
    pub fn turn_point(
        &self,
        values: &BTreeMap<String, f64>,
        speed: f64,
    ) -> Result<BTreeMap<String, f64>, String> {
        let (Some(s), [eta]) = (&self.forward_speed, &self.open_loop.state[3..4]) else {
            return Err(format!(
                "a forward speed needs a robot with one mobility velocity; this one has {}",
                self.open_loop.state.len() - 3 - self.steering.len()
            ));
        };
        let mut point = values.clone();
        self.coordinate(&mut point, &|_| false)?;
        let s_value = s
            .eval_map(&point)
            .map_err(|e| format!("cannot evaluate the forward speed: {e}"))?;
        // `s` is a sum of products of lengths and unit trigonometry: below
        // rounding of the robot's size it is 0.
        let size = self
            .rim_speeds
            .iter()
            .chain([s])
            .filter_map(|e| derivative(e, eta).eval_map(&point).ok())
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if s_value.abs() <= 1e-12 * size.max(f64::MIN_POSITIVE) {
            let at = self
                .steering
                .iter()
                .map(|b| {
                    let wheel = b.strip_prefix("beta_").unwrap_or(b);
                    format!("steered wheel `{wheel}` at beta = {} rad", point[b])
                })
                .collect::<Vec<_>>()
                .join(", ");
            return Err(format!(
                "{at}: the forward speed does not determine the motion there (Sigma's x_dot_L \
                 row is 0, the robot turns about its reference point); give the mobility \
                 velocity `{eta}` instead"
            ));
        }
        point.insert(eta.clone(), speed / s_value);
        for b in &self.steering {
            point.insert(format!("{b}_dot"), 0.0);
        }
        Ok(point)
    }
}

/// The slipping-mode dynamics of `model` (`conventions.md`, linearisation),
/// or `None` when it has no dynamics (no `body` block, an actuated castor).
///
/// A steered robot's state ends with its independent steering angles
/// `beta_s`, whose rates are inputs (steering is kinematic, conventions.md
/// "Dynamics of steered and castor robots"); a coordinated wheel's angle
/// stays a symbol of the entries, and every derivative by `beta_s` takes
/// its motion in, `d/dbeta_s + dbeta_k/dbeta_s d/dbeta_k` with
/// `dbeta_k/dbeta_s` from its condition (implicit function theorem). A
/// castor's angle enters neither `Sigma` nor an actuated wheel's rolling
/// direction, so it is no state of the dynamics.
pub fn slipping_mode(model: &Model, derivation: &Derivation) -> syn::Result<Option<SlippingMode>> {
    if model.body.is_none() || dynamics::check_supported(model).is_err() {
        return Ok(None);
    }
    let d = dynamics::dynamics_of(model, derivation)?;
    let wheels = d.wheels.clone();
    let forces: Vec<String> = wheels
        .iter()
        .map(|w| dynamics::net_force_symbol(w))
        .collect();
    let steering = Steering::of(&d);
    let mut state: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    state.extend(d.eta.iter().cloned());
    state.extend(steering.angles.iter().cloned());
    check_names(model, &state, "state")?;
    check_names(model, &forces, "force input")?;
    check_names(model, &steering.rates, "steering rate")?;
    let eta: Vec<Expr> = d.eta.iter().map(Expr::sym).collect();
    let rim_speeds: Vec<Expr> = d
        .force_map
        .transpose()
        .mul(&column(eta.clone()))
        .entries()
        .iter()
        .map(canonical)
        .collect();
    let friction = Friction::of(model, &d);
    let pose_rates = pose_rates(&d, &eta);
    let traction: Vec<Expr> = forces.iter().map(Expr::sym).collect();
    let mut inputs = forces.clone();
    inputs.extend(steering.rates.iter().cloned());
    let open_loop = linearise(
        (state.clone(), inputs),
        &pose_rates,
        &Velocity {
            d: &d,
            traction: &traction,
            friction: &friction,
            rim_speeds: &rim_speeds,
        },
        &steering.rate_symbols(),
        &steering,
    );
    let closed_loop = closed_loop(
        model,
        &d,
        &state,
        &rim_speeds,
        &pose_rates,
        &friction,
        &steering,
    )?;
    Ok(Some(SlippingMode {
        open_loop,
        closed_loop,
        wheels,
        rim_speeds,
        friction: model.friction.is_some(),
        steering: steering.angles.clone(),
        coordinated: steering.coordinated,
        forward_speed: d.forward_speed.map(|(s, _)| s),
    }))
}

/// The steering of a robot's dynamics: the independent angles, their rates
/// (inputs) and the coordinated wheels that follow them.
struct Steering {
    angles: Vec<String>,
    rates: Vec<String>,
    coordinated: Vec<Coordinated>,
}

impl Steering {
    fn of(d: &Dynamics) -> Steering {
        let mut steering = Steering {
            angles: Vec::new(),
            rates: Vec::new(),
            coordinated: Vec::new(),
        };
        for (i, kind) in d.angle_kinds.iter().enumerate() {
            if *kind == dynamics::AngleKind::Steered {
                steering.angles.push(d.angles[i].clone());
                steering.rates.push(d.angle_rate_names[i].clone());
            }
        }
        for (i, kind) in d.angle_kinds.iter().enumerate() {
            if *kind == dynamics::AngleKind::Coordinated {
                // The coordinated rate is linear in the steering rates, its
                // coefficients the implicit function theorem's.
                let by_steering = steering
                    .rates
                    .iter()
                    .map(|zeta| canonical(&derivative(&d.angle_rates[i], zeta)))
                    .collect();
                let (condition, slope) = d.coordination[i].clone();
                steering.coordinated.push(Coordinated {
                    angle: d.angles[i].clone(),
                    condition,
                    slope,
                    start: d.coordination_start[i].clone(),
                    by_steering,
                });
            }
        }
        steering
    }

    /// `beta_s_dot`: the steering angles' rates are their inputs.
    fn rate_symbols(&self) -> Vec<Expr> {
        self.rates.iter().map(Expr::sym).collect()
    }

    /// `d outputs_i / d vars_j`, total: a derivative by an independent
    /// steering angle adds the coordinated angles' motion with it. Each
    /// entry is in the normal form, without the e-graph pass of
    /// [`jacobian`]: on entries as large as a steered robot's the pass stops
    /// at its time limit, and its result would depend on how busy the
    /// machine is.
    fn jacobian(&self, outputs: &[Expr], vars: &[String]) -> SymMatrix {
        let entries: Vec<Expr> = outputs
            .iter()
            .flat_map(|e| {
                vars.iter().map(move |v| {
                    let own = derivative(e, v);
                    let total = match self.angles.iter().position(|b| b == v) {
                        None => own,
                        Some(s) => self.coordinated.iter().fold(own, |acc, c| {
                            add(&acc, &mul(&derivative(e, &c.angle), &c.by_steering[s]))
                        }),
                    };
                    canonical(&total)
                })
            })
            .collect();
        SymMatrix::new(outputs.len(), vars.len(), entries)
    }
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

/// Each actuated wheel's friction while it slips, eq. (28) with the sign,
/// as a law of a symbol of its own rim speed `v[<wheel>]` (brackets keep it
/// apart from every name a model can declare): `sgn(v) (F_k + (F_s - F_k)
/// exp(-c_s |v|)) + mu_v v`, with `F_k = mu_k F_N`, `F_s = mu_s F_N`; zero
/// without a `friction` block.
struct Friction {
    speeds: Vec<String>,
    laws: Vec<Expr>,
}

impl Friction {
    fn of(model: &Model, d: &Dynamics) -> Friction {
        let speeds: Vec<String> = d.wheels.iter().map(|w| format!("v[{w}]")).collect();
        let laws = match &model.friction {
            None => vec![Expr::zero(); speeds.len()],
            Some(fr) => speeds
                .iter()
                .zip(&d.wheels)
                .zip(&d.normal_loads)
                .map(|((v, wheel), load)| {
                    let v = Expr::sym(v);
                    let own = fr.of(wheel);
                    let f_k = own.mu_k * load.clone();
                    let f_s = own.mu_s * load.clone();
                    let stribeck = (-(own.c_s * v.abs())).exp();
                    sgn(&v) * (f_k.clone() + (f_s - f_k) * stribeck) + own.mu_v * v
                })
                .collect(),
        };
        Friction { speeds, laws }
    }

    /// `exprs` with each rim speed symbol replaced by the wheel's rim speed.
    fn at(&self, exprs: &[Expr], rim_speeds: &[Expr]) -> Vec<Expr> {
        let map: HashMap<&str, Expr> = self
            .speeds
            .iter()
            .map(String::as_str)
            .zip(rim_speeds.iter().cloned())
            .collect();
        let mut at = Substitution::new(&map);
        exprs.iter().map(|e| at.apply(e)).collect()
    }

    /// Each law's slope `dF_fr/dv` on its smooth branch.
    fn slopes(&self) -> Vec<Expr> {
        self.laws
            .iter()
            .zip(&self.speeds)
            .map(|(f, v)| canonical(&derivative(f, v)))
            .collect()
    }
}

/// `eta_dot` with each wheel's net force `traction - friction` in place of
/// the net force symbol of [`Dynamics::acceleration`], friction at the rim
/// speeds: what the linearisation's velocity rows differentiate.
struct Velocity<'a> {
    d: &'a Dynamics,
    traction: &'a [Expr],
    friction: &'a Friction,
    rim_speeds: &'a [Expr],
}

impl Velocity<'_> {
    /// Each net force symbol `F_<wheel>` of [`Dynamics::acceleration`] and
    /// its value, `traction - friction(rim speed)`.
    fn net(&self) -> Vec<(String, Expr)> {
        let friction = self.friction.at(&self.friction.laws, self.rim_speeds);
        self.d
            .wheels
            .iter()
            .zip(self.traction.iter().zip(&friction))
            .map(|(w, (t, f))| (dynamics::net_force_symbol(w), t - f))
            .collect()
    }

    /// `exprs` with each net force symbol replaced by `value(symbol, its
    /// value)`.
    fn at_net(&self, exprs: &[Expr], value: impl Fn(&str, Expr) -> Expr) -> Vec<Expr> {
        let net = self.net();
        let map: HashMap<&str, Expr> = net
            .iter()
            .map(|(name, v)| (name.as_str(), value(name, v.clone())))
            .collect();
        let mut at = Substitution::new(&map);
        exprs.iter().map(|e| at.apply(e)).collect()
    }

    fn rates(&self) -> Vec<Expr> {
        self.at_net(&self.d.acceleration, |_, v| v)
    }

    /// `d eta_dot / d vars` by the chain rule through the net forces `F_i'`,
    /// each factor simplified on its own: `d acc/dz + sum_i d acc/dF_i'
    /// (dT_i/dz - F_fr,i'(v_i) dv_i/dz)`, the derivatives by the steering
    /// angles total. A steered robot's entries, simplified whole, would
    /// expand into polynomials of high degree in the angles' sines and
    /// cosines.
    fn jacobian(&self, vars: &[String], steering: &Steering) -> Vec<Vec<Expr>> {
        // The net forces under names of their own: an open loop's inputs
        // `F_<wheel>` are the traction forces.
        let held = |name: &str| format!("{name}[net]");
        let acc = self.at_net(&self.d.acceleration, |name, _| Expr::sym(held(name)));
        let names: Vec<String> = self.net().iter().map(|(n, _)| held(n)).collect();
        let values: HashMap<String, Expr> =
            self.net().into_iter().map(|(n, v)| (held(&n), v)).collect();
        let map: HashMap<&str, Expr> = values
            .iter()
            .map(|(n, v)| (n.as_str(), v.clone()))
            .collect();
        let mut at = Substitution::new(&map);
        let own = at.matrix(&steering.jacobian(&acc, vars));
        let by_net = steering.jacobian(&acc, &names);
        let traction = steering.jacobian(self.traction, vars);
        let rims = steering.jacobian(self.rim_speeds, vars);
        let slopes = self.friction.at(&self.friction.slopes(), self.rim_speeds);
        (0..acc.len())
            .map(|r| {
                (0..vars.len())
                    .map(|j| {
                        (0..slopes.len()).fold(own.get(r, j).clone(), |sum, i| {
                            let moved = sub(traction.get(i, j), &mul(&slopes[i], rims.get(i, j)));
                            add(&sum, &mul(by_net.get(r, i), &moved))
                        })
                    })
                    .collect()
            })
            .collect()
    }
}

/// The [`Linearisation`] of the rates `pose ++ velocity ++ extra` in
/// `(state, inputs)`, derivatives by the steering angles total. A robot
/// without steering has its entries simplified whole; a steered one's
/// velocity rows are composed by [`Velocity::jacobian`].
fn linearise(
    (state, inputs): (Vec<String>, Vec<String>),
    pose: &[Expr],
    velocity: &Velocity,
    extra: &[Expr],
    steering: &Steering,
) -> Linearisation {
    let accelerations = velocity.rates();
    let rates: Vec<Expr> = pose
        .iter()
        .chain(&accelerations)
        .chain(extra)
        .cloned()
        .collect();
    let derivatives = |vars: &[String]| {
        if steering.angles.is_empty() {
            return jacobian(&rates, vars);
        }
        let rows = velocity.jacobian(vars, steering);
        let pose = steering.jacobian(pose, vars);
        let extra = steering.jacobian(extra, vars);
        let entries = pose
            .entries()
            .iter()
            .cloned()
            .chain(rows.into_iter().flatten())
            .chain(extra.entries().iter().cloned())
            .collect();
        SymMatrix::new(rates.len(), vars.len(), entries)
    };
    Linearisation {
        a: derivatives(&state),
        b: derivatives(&inputs),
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
    friction: &Friction,
    steering: &Steering,
) -> syn::Result<Option<ClosedLoop>> {
    let Some(c) = &d.controller else {
        return Ok(None);
    };
    let channels = c.signals();
    let measured: Vec<Expr> = match c.loop_kind {
        LoopKind::Body => d.eta.iter().map(Expr::sym).collect(),
        LoopKind::Wheels => rim_speeds.to_vec(),
    };
    // A steered body loop's least squares at the angles, in the angles.
    let alloc = match &c.allocation {
        Allocation::Constant(alloc) => alloc.clone(),
        Allocation::AtAngles => match d.force_map.pinv() {
            Some(alloc) => alloc,
            None => return Ok(None),
        },
    };
    let (kp, ki) = (&c.kp, &c.ki);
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
    let mut state = open_state.to_vec();
    state.extend(integrals);
    let mut inputs = setpoints;
    inputs.extend(steering.rates.iter().cloned());
    let mut extra = steering.rate_symbols();
    extra.extend(errors);
    let linearisation = linearise(
        (state, inputs),
        pose_rates,
        &Velocity {
            d,
            traction: &commands,
            friction,
            rim_speeds,
        },
        &extra,
        steering,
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
