//! The symbolic dynamics of a robot: Newton-Euler of the rigid body
//! projected on the admissible velocities (Kane's method), paper eq.
//! (20)-(24) generalised, for robots with steered and castor wheels too.
//!
//! With the robot-frame velocity `xi_dot_L = Sigma eta` and the body's
//! reference point at its centre of mass (a `com` elsewhere brings the
//! coupling terms of the full rigid body, [`rigid_body_mass_matrix`] and
//! [`velocity_terms`]), Newton-Euler in the robot frame
//! reads `M xi_ddot_L + c(xi_dot_L) = sum_i d_i F_i`, with
//! `M = diag(m, m, J)`, the Coriolis term `c = omega x (m v) =
//! [-m omega v_y, m omega v_x, 0]`, and `d_i` the transposed rolling row of
//! wheel `i` (its rolling direction and moment arm: the wheel's rim speed is
//! `v_i = d_i . xi_dot_L`, so by virtual work its force acts along `d_i`).
//! Multiplying by `Sigma^T` removes the unknown constraint forces, which do no
//! work on admissible motions:
//!
//! `Sigma^T M Sigma eta_dot + Sigma^T c = Sigma^T sum_i d_i F_i'`.
//!
//! For the paper's differential drive (`Sigma = [[1,0],[0,0],[0,1]]`,
//! `eta = [v, omega]`, `d_R = [1, 0, b]`, `d_L = [1, 0, -b]`) this is exactly
//! `v_dot = (F_R + F_L)/m` (eq. 21) and `omega_dot = b (F_R - F_L)/J` (eq. 24).
//!
//! A steered robot's `Sigma(beta_s)` turns with its independent steering
//! angles, so `xi_ddot_L = Sigma eta_dot + (dSigma/dbeta_s zeta) eta` with the
//! steering rates `zeta = beta_s_dot` (conventions.md, "Dynamics of steered
//! and castor robots"): the bias gains `Sigma^T M (dSigma/dbeta_s zeta) eta`,
//! and the wheels' rolling directions `d_i(beta)` turn with their angles.
//! Steering is a prescribed input; a coordinated wheel's angle follows from
//! its condition, `beta_k_dot = -(dg/dbeta_s zeta) / (dg/dbeta_k)`; a castor's
//! is a passive state driven by its sliding row,
//! `beta_c_dot = -(row_c . Sigma eta) / d`.

use crate::controller::ControllerPlan;
use crate::expr::Expr;
use crate::model::{Body, Model, WheelKind};
use crate::sym::build::{add, div, mul, neg, sub};
use crate::sym::diff::derivative;
use crate::sym::normal::{canonical, is_zero};
use crate::sym::SymMatrix;
pub use chassis_sim::AngleKind;

/// A robot's dynamics in its mobility coordinates `eta`.
///
/// Every entry is in the exact normal form of [`crate::sym::normal::canonical`].
#[derive(Clone, Debug)]
pub struct Dynamics {
    /// The mobility velocity names, e.g. `["v", "omega"]`.
    pub eta: Vec<String>,
    /// The actuated wheels, in the order of the force symbols and of the
    /// columns of `force_map`.
    pub wheels: Vec<String>,
    /// `Sigma`, `3 x k`: `[x_dot_L, y_dot_L, phi_dot] = Sigma eta`.
    pub sigma: SymMatrix,
    /// `Sigma^T M Sigma`, `k x k`, with `M` the body's mass matrix about the
    /// reference point (`diag(m, m, J)` with the centre of mass there).
    pub mass_matrix: SymMatrix,
    /// `Sigma^T [d_1 .. d_na]`, `k x na`: the generalised force of a unit
    /// force on each actuated wheel (virtual work).
    pub force_map: SymMatrix,
    /// `Sigma^T` times the velocity terms (`[-m omega v_y, m omega v_x, 0]`
    /// with the centre of mass at the reference point, see
    /// [`velocity_terms`]) at `(v_x, v_y, omega) = Sigma eta`, in the eta
    /// symbols, plus a steered robot's term of its moving basis.
    pub bias: Vec<Expr>,
    /// `eta_dot = mass_matrix^-1 (force_map F' - bias)`, in the eta symbols
    /// and the net wheel forces [`net_force_symbol`]: eq. (21), (24) for the
    /// paper's robot.
    pub acceleration: Vec<Expr>,
    /// Each actuated wheel's normal load `F_N` (paper eq. 25): the friction
    /// block's `normal`, or `m g` shared equally by all the wheels when it has
    /// none. Empty when the model has no `friction` block (no friction, so no
    /// load is needed).
    pub normal_loads: Vec<Expr>,
    /// The angle states: `beta_<w>` of every steered and castor wheel, in
    /// declaration order (the derivation's coordinates' order).
    pub angles: Vec<String>,
    pub angle_kinds: Vec<AngleKind>,
    /// Per angle, a steered wheel's `beta` straight ahead, `pi/2 - alpha`
    /// ([`crate::model::Wheel::straight_ahead`]), from which its
    /// `delta_<wheel>` is counted; `None` for a castor.
    pub straight_ahead: Vec<Option<Expr>>,
    /// Per angle, the symbol of its rate `beta_<w>_dot`: the steering rates
    /// of the independent wheels are the inputs `bias` and `acceleration`
    /// read.
    pub angle_rate_names: Vec<String>,
    /// Per angle, its rate in `eta`, the angles and the steering rates: a
    /// steered wheel's own symbol, a coordinated wheel's from its
    /// condition, a castor's from its sliding row.
    pub angle_rates: Vec<Expr>,
    /// Per angle: a coordinated wheel's condition and the condition's
    /// derivative by its angle; `0, 1` for the others.
    pub coordination: Vec<(Expr, Expr)>,
    /// Per angle: where a coordinated wheel's search for the root of its
    /// condition starts, its plane parallel to the first independent steered
    /// wheel's; the angle itself for the others.
    pub coordination_start: Vec<Expr>,
    /// Whether `Sigma` or an actuated wheel's rolling direction depends on
    /// the angles: the matrices move with the steering.
    pub steered: bool,
    /// One mobility velocity: `s` with `x_dot_L = s eta_1`, the forward
    /// speed of the reference point, and its derivative by each angle.
    pub forward_speed: Option<(Expr, Vec<Expr>)>,
    /// The internal loop's plan, when the model has a `controller` block
    /// ([`dynamics_of`] resolves it; [`derive_dynamics`] alone leaves it
    /// out).
    pub controller: Option<ControllerPlan>,
}

/// Whether `model`'s dynamics are covered: every wheel set but an actuated
/// castor (the error names the wheel), and a centre of mass that its wheels
/// can carry when it gives their loads.
pub fn check_supported(model: &Model) -> syn::Result<()> {
    wheel_loads(model)?;
    if let Some(w) = model
        .actuated_wheels()
        .find(|w| matches!(w.kind, WheelKind::Castor { .. }))
    {
        return Err(syn::Error::new(
            w.span,
            format!(
                "dynamics with an actuated castor is not supported yet (wheel `{}`); \
                 mark it `actuated = false`",
                w.name
            ),
        ));
    }
    Ok(())
}

/// The symbol of the net force `F_i' = F_i - F_fr,i` on actuated wheel
/// `wheel` along its rolling direction, as [`Dynamics::acceleration`] uses
/// it: `F_<wheel>`, the paper's `F_R`, `F_L` of eq. (21), (24).
pub fn net_force_symbol(wheel: &str) -> String {
    format!("F_{wheel}")
}

/// The dynamics of `model` from its `derivation`: over its `Sigma` and the
/// rolling rows of its actuated wheels, in declaration order, with its angle
/// states (steered and castor wheels) and, for a steered robot, the rate
/// term of its moving basis.
pub fn dynamics_of(model: &Model, derivation: &crate::Derivation) -> syn::Result<Dynamics> {
    check_supported(model)?;
    let actuated: Vec<String> = model.actuated_wheels().map(|w| w.name.clone()).collect();
    let sigma = &derivation.sigma.matrix;
    let eta = &derivation.sigma.cols;
    let angles: Vec<String> = model
        .wheels
        .iter()
        .filter(|w| w.kind.has_beta_state())
        .map(|w| w.beta_state())
        .collect();
    let rate_name = |beta: &str| format!("{beta}_dot");
    let kind_of = |beta: &String| {
        if derivation.coordinated_steering.contains(beta) {
            AngleKind::Coordinated
        } else if derivation.independent_steering.contains(beta) {
            AngleKind::Steered
        } else {
            AngleKind::Castor
        }
    };
    let angle_kinds: Vec<AngleKind> = angles.iter().map(kind_of).collect();
    let steering: Vec<(String, Expr)> = derivation
        .independent_steering
        .iter()
        .map(|b| (b.clone(), Expr::sym(rate_name(b))))
        .collect();
    // A coordinated wheel's rate from its condition `g(beta_s, beta_k) = 0`.
    let mut coordination = Vec::new();
    let mut rates: Vec<(String, Expr)> = steering.clone();
    for (beta, g) in derivation
        .coordinated_steering
        .iter()
        .zip(&derivation.steering_coordination)
    {
        let slope = canonical(&derivative(g, beta));
        let push = steering.iter().fold(Expr::zero(), |acc, (b, zeta)| {
            add(&acc, &mul(&derivative(g, b), zeta))
        });
        rates.push((beta.clone(), canonical(&div(&neg(&push), &slope))));
        coordination.push((beta.clone(), canonical(g), slope));
    }
    let mut dynamics = derive_moving(
        model,
        sigma,
        eta,
        &derivation.rolling_rows.matrix,
        &actuated,
        &rates,
    )?;
    let eta_col = SymMatrix::new(eta.len(), 1, eta.iter().map(Expr::sym).collect());
    let velocity = sigma.mul(&eta_col);
    let first_steered = derivation
        .independent_steering
        .first()
        .and_then(|b| model.wheels.iter().find(|w| &w.beta_state() == b));
    for (beta, kind) in angles.iter().zip(&angle_kinds) {
        let wheel = model
            .wheels
            .iter()
            .find(|w| &w.beta_state() == beta)
            .expect("an angle state is a wheel's");
        let (rate, condition, start) = match kind {
            AngleKind::Steered => (Expr::sym(rate_name(beta)), None, Expr::sym(beta)),
            AngleKind::Coordinated => {
                let rate = rates
                    .iter()
                    .find(|(b, _)| b == beta)
                    .map(|(_, r)| r.clone());
                let (_, g, slope) = coordination
                    .iter()
                    .find(|(b, _, _)| b == beta)
                    .expect("a coordinated angle has a condition");
                let start = match first_steered {
                    Some(s) => canonical(&sub(
                        &add(&model.inline_params(&s.alpha), &s.beta()),
                        &model.inline_params(&wheel.alpha),
                    )),
                    None => Expr::sym(beta),
                };
                (
                    rate.expect("a coordinated angle has a rate"),
                    Some((g.clone(), slope.clone())),
                    start,
                )
            }
            AngleKind::Castor => {
                let c = crate::wheel::constraints(model, wheel);
                let sliding = c.sliding.expect("a castor has a sliding row");
                let d = sliding
                    .steering_rate
                    .expect("a castor's sliding row has its offset");
                let along = (0..3).fold(Expr::zero(), |acc, i| {
                    add(&acc, &mul(&sliding.row[i], velocity.get(i, 0)))
                });
                (canonical(&div(&neg(&along), &d)), None, Expr::sym(beta))
            }
        };
        dynamics.angle_rates.push(rate);
        dynamics
            .coordination
            .push(condition.unwrap_or((Expr::zero(), Expr::one())));
        dynamics.coordination_start.push(start);
    }
    let moves = |e: &Expr| angles.iter().any(|b| e.mentions(b));
    dynamics.steered =
        sigma.entries().iter().any(moves) || dynamics.force_map.entries().iter().any(moves);
    dynamics.angle_rate_names = angles.iter().map(|b| rate_name(b)).collect();
    dynamics.angle_kinds = angle_kinds;
    dynamics.straight_ahead = angles
        .iter()
        .map(|b| {
            let wheel = model.wheels.iter().find(|w| &w.beta_state() == b);
            wheel.and_then(|w| w.straight_ahead())
        })
        .collect();
    if eta.len() == 1 {
        let s = canonical(sigma.get(0, 0));
        let ds = angles
            .iter()
            .map(|b| canonical(&derivative(&s, b)))
            .collect();
        dynamics.forward_speed = Some((s, ds));
    }
    dynamics.angles = angles;
    dynamics.controller = model
        .controller
        .as_ref()
        .map(|c| ControllerPlan::resolve(c, eta, &actuated, &dynamics.force_map, dynamics.steered))
        .transpose()?;
    Ok(dynamics)
}

/// Derives the dynamics of `model` over the admissible motions `sigma`
/// (`3 x k`, constant), whose columns the velocities `eta` (`k` names)
/// weight. Row `i` of `rolling_rows` (`na x 3`) gives actuated wheel
/// `actuated[i]`'s rim speed `v_i = row_i . xi_dot_L`.
///
/// The mass matrix is inverted by Gaussian elimination without pivoting,
/// which is exact for a symmetric positive definite matrix (every pivot is
/// positive); `Sigma^T diag(m, m, J) Sigma` is one whenever the mass and the
/// inertia are positive and `Sigma` has full column rank.
pub fn derive_dynamics(
    model: &Model,
    sigma: &SymMatrix,
    eta: &[String],
    rolling_rows: &SymMatrix,
    actuated: &[String],
) -> syn::Result<Dynamics> {
    derive_moving(model, sigma, eta, rolling_rows, actuated, &[])
}

/// [`derive_dynamics`] with `Sigma` moving: each `(angle, rate)` of `rates`
/// is an angle `Sigma` may depend on and its rate, which the bias's term
/// `Sigma^T M (dSigma/dt) eta` reads.
fn derive_moving(
    model: &Model,
    sigma: &SymMatrix,
    eta: &[String],
    rolling_rows: &SymMatrix,
    actuated: &[String],
    rates: &[(String, Expr)],
) -> syn::Result<Dynamics> {
    let err = |message: String| syn::Error::new(model.name_span, message);
    let body = model.body.as_ref().ok_or_else(|| {
        err(format!(
            "model `{}` has no `body` block; dynamics need `body {{ mass = .., inertia = .. }}`",
            model.name
        ))
    })?;
    if sigma.nrows() != 3 || sigma.ncols() != eta.len() {
        return Err(err(format!(
            "`Sigma` is {}x{}, expected 3x{} (one column per mobility velocity)",
            sigma.nrows(),
            sigma.ncols(),
            eta.len()
        )));
    }
    if rolling_rows.ncols() != 3 || rolling_rows.nrows() != actuated.len() {
        return Err(err(format!(
            "the rolling rows are {}x{}, expected {}x3 (one row per actuated wheel)",
            rolling_rows.nrows(),
            rolling_rows.ncols(),
            actuated.len()
        )));
    }
    if let Some(unknown) = actuated.iter().find(|w| model.wheel(w).is_none()) {
        return Err(err(format!(
            "model `{}` has no wheel named `{unknown}`",
            model.name
        )));
    }

    let m = body.mass.clone();
    let inertia = rigid_body_mass_matrix(body);
    let sigma_t = sigma.transpose();
    let mass_matrix = sigma_t.mul(&inertia).mul(sigma).map(canonical);
    let force_map = sigma_t.mul(&rolling_rows.transpose()).map(canonical);

    let eta_col = SymMatrix::new(eta.len(), 1, eta.iter().map(Expr::sym).collect());
    let velocity = sigma.mul(&eta_col);
    let coriolis = velocity_terms(body, &velocity);
    let sigma_rate = sigma.map(|e| {
        rates.iter().fold(Expr::zero(), |acc, (beta, rate)| {
            add(&acc, &mul(&derivative(e, beta), rate))
        })
    });
    let turning = inertia.mul(&sigma_rate.mul(&eta_col));
    let bias: Vec<Expr> = sigma_t
        .mul(&coriolis.add(&turning))
        .entries()
        .iter()
        .map(canonical)
        .collect();

    let forces = SymMatrix::new(
        actuated.len(),
        1,
        actuated
            .iter()
            .map(|w| Expr::sym(net_force_symbol(w)))
            .collect(),
    );
    let rhs: Vec<Expr> = force_map
        .mul(&forces)
        .entries()
        .iter()
        .zip(&bias)
        .map(|(f, c)| sub(f, c))
        .collect();
    let acceleration = solve_spd(&mass_matrix, rhs).map_err(err)?;

    let normal_loads = normal_loads(model, &m, actuated)?;
    Ok(Dynamics {
        eta: eta.to_vec(),
        wheels: actuated.to_vec(),
        sigma: sigma.clone(),
        mass_matrix,
        force_map,
        bias,
        acceleration,
        normal_loads,
        angles: Vec::new(),
        angle_kinds: Vec::new(),
        straight_ahead: Vec::new(),
        angle_rate_names: Vec::new(),
        angle_rates: Vec::new(),
        coordination: Vec::new(),
        coordination_start: Vec::new(),
        steered: false,
        forward_speed: None,
        controller: None,
    })
}

/// The body's mass matrix about the reference point in robot-frame
/// velocities `(v_x, v_y, omega)` (conventions.md, "centre of mass"):
/// `[[m, 0, -m c_y], [0, m, m c_x], [-m c_y, m c_x, J_c + m (c_x^2 + c_y^2)]]`
/// with `J_c` about the centre of mass `c`; `diag(m, m, J)` without `com`.
fn rigid_body_mass_matrix(body: &Body) -> SymMatrix {
    let (m, j) = (&body.mass, &body.inertia);
    let zero = Expr::zero;
    let Some([cx, cy]) = &body.com else {
        return SymMatrix::new(
            3,
            3,
            vec![
                m.clone(),
                zero(),
                zero(),
                zero(),
                m.clone(),
                zero(),
                zero(),
                zero(),
                j.clone(),
            ],
        );
    };
    let (mcx, mcy) = (mul(m, cx), mul(m, cy));
    let about_reference = add(j, &mul(m, &add(&cx.pow(2), &cy.pow(2))));
    SymMatrix::new(
        3,
        3,
        vec![
            m.clone(),
            zero(),
            neg(&mcy),
            zero(),
            m.clone(),
            mcx.clone(),
            neg(&mcy),
            mcx,
            about_reference,
        ],
    )
}

/// The velocity terms of Newton-Euler in the robot frame at the robot-frame
/// velocity `(v_x, v_y, omega)` of the reference point: the centre of mass
/// moves at `v + omega e_z x c`, so its acceleration is `v_dot + omega e_z x
/// v + omega_dot e_z x c - omega^2 c`, and the terms without a rate are
/// `[-m omega v_y - m omega^2 c_x, m omega v_x - m omega^2 c_y,
/// m omega (c_x v_x + c_y v_y)]` (the moment of `m` times the transport
/// term about the reference point). They do no work: `v . terms = 0`.
/// Without `com`, `omega x m v = [-m omega v_y, m omega v_x, 0]`.
fn velocity_terms(body: &Body, velocity: &SymMatrix) -> SymMatrix {
    let m = &body.mass;
    let (vx, vy, omega) = (velocity.get(0, 0), velocity.get(1, 0), velocity.get(2, 0));
    let m_omega = mul(m, omega);
    let transport = [neg(&mul(&m_omega, vy)), mul(&m_omega, vx)];
    let Some([cx, cy]) = &body.com else {
        let [fx, fy] = transport;
        return SymMatrix::new(3, 1, vec![fx, fy, Expr::zero()]);
    };
    let centripetal = mul(&m_omega, omega);
    SymMatrix::new(
        3,
        1,
        vec![
            sub(&transport[0], &mul(&centripetal, cx)),
            sub(&transport[1], &mul(&centripetal, cy)),
            mul(&m_omega, &add(&mul(cx, vx), &mul(cy, vy))),
        ],
    )
}

/// The normal load of each of the actuated wheels (paper eq. 25): the
/// wheel's own `normal` in `friction` or the block's; with a centre of mass
/// and neither, the static load ([`static_loads`]); otherwise `m g` shared
/// equally.
fn normal_loads(model: &Model, mass: &Expr, actuated: &[String]) -> syn::Result<Vec<Expr>> {
    let Some(friction) = &model.friction else {
        return Ok(Vec::new());
    };
    let own: Vec<Option<Expr>> = actuated.iter().map(|w| friction.of(w).normal).collect();
    if own.iter().all(Option::is_some) {
        return Ok(own.iter().flatten().map(canonical).collect());
    }
    let shared = shared_loads(model, friction, mass, actuated)?;
    Ok(own
        .into_iter()
        .zip(shared)
        .map(|(own, shared)| own.map_or(shared, |n| canonical(&n)))
        .collect())
}

/// Each actuated wheel's load where neither the block nor the wheel's entry
/// gives its `normal`: the static load from the body's `com`, or `m g`
/// shared equally by all the wheels.
fn shared_loads(
    model: &Model,
    friction: &crate::model::Friction,
    mass: &Expr,
    actuated: &[String],
) -> syn::Result<Vec<Expr>> {
    if model.param("g").is_none() {
        return Err(syn::Error::new(
            friction.span,
            format!(
                "`friction` has no `normal` and model `{}` has no parameter `g` to share \
                 `m g` by the wheels; add `g = 9.81` to `params` or `normal = <expr>` \
                 to `friction`",
                model.name
            ),
        ));
    }
    if let Some(loads) = wheel_loads(model)? {
        return Ok(model
            .wheels
            .iter()
            .zip(loads)
            .filter(|(w, _)| actuated.contains(&w.name))
            .map(|(_, n)| n)
            .collect());
    }
    let weight = mul(mass, &Expr::sym("g"));
    let wheels = i64::try_from(model.wheels.len()).unwrap_or(i64::MAX);
    Ok(vec![
        canonical(&div(&weight, &Expr::int(wheels)));
        actuated.len()
    ])
}

/// Every wheel's static normal load, in declaration order, when the model
/// gives its centre of mass and `g` (and its `friction` no `normal`):
/// [`static_loads`] under the weight `body.mass * g`; `None` otherwise.
pub fn wheel_loads(model: &Model) -> syn::Result<Option<Vec<Expr>>> {
    let Some(body) = &model.body else {
        return Ok(None);
    };
    let given = model.friction.as_ref().is_some_and(|f| f.normal.is_some());
    match &body.com {
        Some(com) if !given && model.param("g").is_some() => {
            let weight = mul(&body.mass, &Expr::sym("g"));
            static_loads(model, &weight, com, body.span).map(Some)
        }
        _ => Ok(None),
    }
}

/// Each wheel's static normal load under the weight `m g` of a body with
/// its centre of mass at `com`, on level ground (conventions.md, "Static
/// loads"): `sum N_i = m g`, `sum N_i p_i = m g c`. With the wheels at
/// `p_i` the columns of `A = [1; x; y]` (`3 x n`), that is the unique
/// solution for three wheels not on one line and the minimum-norm one
/// `N = A^T (A A^T)^-1 m g [1, c_x, c_y]`, the body on equal springs, for
/// more; two wheels carry the weight by the lever rule along their axle,
/// on which the centre of mass must lie. A negative load at the model's
/// values means the centre of mass is outside the support: an error at
/// `span`.
fn static_loads(
    model: &Model,
    weight: &Expr,
    com: &[Expr; 2],
    span: proc_macro2::Span,
) -> syn::Result<Vec<Expr>> {
    let positions: Vec<[Expr; 2]> = model
        .wheels
        .iter()
        .map(|w| match &w.position {
            Some(p) => [p.x.clone(), p.y.clone()],
            None => {
                let alpha = model.inline_params(&w.alpha);
                [
                    canonical(&(&w.l * &alpha.cos())),
                    canonical(&(&w.l * &alpha.sin())),
                ]
            }
        })
        .collect();
    let err = |message: String| syn::Error::new(span, message);
    let n = positions.len();
    let loads: Vec<Expr> = if n >= 3 {
        let a = SymMatrix::from_rows(
            vec![
                vec![Expr::one(); n],
                positions.iter().map(|p| p[0].clone()).collect(),
                positions.iter().map(|p| p[1].clone()).collect(),
            ],
            n,
        );
        let gram = a.mul(&a.transpose()).map(canonical);
        let inverse = gram.inverse().ok_or_else(|| {
            err(format!(
                "the wheels of model `{}` stand on one line, so the centre of mass does not \
                 fix their loads; give `normal` in `friction`",
                model.name
            ))
        })?;
        let b = SymMatrix::new(
            3,
            1,
            vec![weight.clone(), mul(weight, &com[0]), mul(weight, &com[1])],
        );
        a.transpose()
            .mul(&inverse.mul(&b))
            .entries()
            .iter()
            .map(canonical)
            .collect()
    } else if n == 2 {
        // c = p_1 + t (p_2 - p_1): N_1 = m g (1 - t), N_2 = m g t.
        let d = [
            sub(&positions[1][0], &positions[0][0]),
            sub(&positions[1][1], &positions[0][1]),
        ];
        let e = [
            sub(&com[0], &positions[0][0]),
            sub(&com[1], &positions[0][1]),
        ];
        let t = div(
            &add(&mul(&e[0], &d[0]), &mul(&e[1], &d[1])),
            &add(&mul(&d[0], &d[0]), &mul(&d[1], &d[1])),
        );
        let off = sub(&mul(&e[0], &d[1]), &mul(&e[1], &d[0]));
        let values = model
            .values(&Default::default())
            .map_err(|e| err(e.to_string()))?;
        if off.eval_map(&values).is_ok_and(|v| v.abs() > 1e-12) {
            return Err(err(format!(
                "the centre of mass of model `{}` is off the axle of its two wheels, so they \
                 cannot carry it; move `com` onto the axle or give `normal` in `friction`",
                model.name
            )));
        }
        vec![
            canonical(&mul(weight, &sub(&Expr::one(), &t))),
            canonical(&mul(weight, &t)),
        ]
    } else {
        vec![canonical(weight)]
    };
    let values = model
        .values(&Default::default())
        .map_err(|e| err(e.to_string()))?;
    for (w, load) in model.wheels.iter().zip(&loads) {
        // A runtime's model has symbols for its block values: the check ran
        // on the model itself (`check_supported`).
        let Ok(v) = load.eval_map(&values) else {
            continue;
        };
        if v < 0.0 {
            return Err(err(format!(
                "the centre of mass [{}, {}] of model `{}` is outside the support of its wheels: \
                 wheel `{}` would carry {v:.4} N; move `com` between the wheels or give \
                 `normal` in `friction`",
                com[0], com[1], model.name, w.name
            )));
        }
    }
    Ok(loads)
}

/// Solves `a x = rhs` for a symmetric positive definite `a` by Gaussian
/// elimination without pivoting, every entry brought to the exact normal form
/// as it is made; a pivot that is exactly zero means the columns of `Sigma`
/// are dependent.
fn solve_spd(a: &SymMatrix, mut rhs: Vec<Expr>) -> Result<Vec<Expr>, String> {
    let k = rhs.len();
    let mut u: Vec<Vec<Expr>> = (0..k)
        .map(|i| (0..k).map(|j| a.get(i, j).clone()).collect())
        .collect();
    for p in 0..k {
        if is_zero(&u[p][p]) {
            return Err(format!(
                "the mass matrix `Sigma^T M Sigma` is singular at pivot {}; the columns of \
                 `Sigma` must be independent",
                p + 1
            ));
        }
        for i in p + 1..k {
            if u[i][p].is_zero_literal() {
                continue;
            }
            let factor = canonical(&div(&u[i][p], &u[p][p]));
            let (above, below) = u.split_at_mut(i);
            let (pivot_row, row) = (&above[p], &mut below[0]);
            for (entry, pivot_entry) in row[p + 1..].iter_mut().zip(&pivot_row[p + 1..]) {
                *entry = canonical(&sub(entry, &mul(&factor, pivot_entry)));
            }
            row[p] = Expr::zero();
            rhs[i] = canonical(&sub(&rhs[i], &mul(&factor, &rhs[p])));
        }
    }
    let mut x = vec![Expr::zero(); k];
    for i in (0..k).rev() {
        let mut s = rhs[i].clone();
        for j in i + 1..k {
            s = sub(&s, &mul(&u[i][j], &x[j]));
        }
        x[i] = canonical(&div(&s, &u[i][i]));
    }
    Ok(x)
}
