//! The Jacobians of `model_dsl::jacobians` and of the emitted code against
//! central finite differences, at seeded random points.
//!
//! Every derivative is compared with `(f(x + d e_j) - f(x - d e_j)) / (2 d)`,
//! `d = DIFFERENCE_STEP * max(1, |x_j|)`: its truncation error is
//! `d^2/6 |f'''|` (about `1e-13` here) and its rounding error about
//! `1e-16 |f| / d` (`1e-10`), so [`DIFFERENCE_TOLERANCE`], relative to the
//! largest entry of the matrix (at least 1), leaves three orders of margin
//! while any wrong term (a sign, a missing factor) is off by its own size.
//!
//! The functions differentiated are independent of the Jacobians where that
//! can be had: the symbolic right-hand sides on a tape for the derivation's
//! matrices, the generated functions themselves for the generated ones, and
//! for the dynamics the simulator's numeric plant and friction law
//! ([`slipping_rates`], [`closed_loop_rates`]), which share no code with the
//! symbolic differentiation.

use super::kinematics::show;
use super::{CheckResult, Worst};
use crate::points::{Rng, Values};
use model_dsl::eval::Tape;
use model_dsl::jacobians::{DiscreteKinematics, Linearisation, SlippingMode};
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::AngleKind;
use model_dsl::{Expr, SymMatrix};
use nalgebra::{DMatrix, DVector};

/// The relative step of the central differences.
pub const DIFFERENCE_STEP: f64 = 1e-6;
/// The tolerance of a Jacobian against central differences, relative to the
/// largest entry of the expected matrix (at least 1); see the module docs.
pub const DIFFERENCE_TOLERANCE: f64 = 1e-6;
/// The RK4 step of the discrete checks [s]: long enough that `F` and `G`
/// differ from `I + h A` and `h B` well beyond the tolerance.
pub const STEP: f64 = 0.05;
/// Random points per Jacobian check.
pub const JACOBIAN_POINTS: usize = 50;

/// The symbol the checks give the RK4 step (no model can declare it).
const STEP_SYMBOL: &str = "h[step]";

/// The Jacobian of `f` at `x` by central differences, `f(x).len() x x.len()`.
pub fn central_differences(f: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64]) -> DMatrix<f64> {
    let columns: Vec<Vec<f64>> = (0..x.len())
        .map(|j| {
            let d = DIFFERENCE_STEP * x[j].abs().max(1.0);
            let at = |s: f64| {
                let mut y = x.to_vec();
                y[j] += s;
                f(&y)
            };
            let (plus, minus) = (at(d), at(-d));
            plus.iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * d))
                .collect()
        })
        .collect();
    let rows = columns.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows, x.len(), |i, j| columns[j][i])
}

/// `A` and `B` of `l` against central differences of its rates (a tape over
/// state and inputs, parameters folded), at the points `state ++ inputs`
/// that `draw` gives (`None` skips one).
pub fn linearisation_matches(
    check: &str,
    model: &str,
    l: &Linearisation,
    values: &Values,
    draw: &mut dyn FnMut() -> Option<Vec<f64>>,
) -> CheckResult {
    let names: Vec<String> = l.state.iter().chain(&l.inputs).cloned().collect();
    let compiled = Tape::compile_with_constants(&l.rates, &names, values);
    let (Some(exact), Ok(rates)) = (evaluator(l, values), compiled) else {
        return CheckResult::failed(
            check,
            model,
            DIFFERENCE_TOLERANCE,
            "the rates or the Jacobians do not evaluate",
        );
    };
    let mut worst = Worst::new(DIFFERENCE_TOLERANCE);
    let mut compared = 0;
    for _ in 0..JACOBIAN_POINTS {
        let Some(point) = draw() else { continue };
        let fd = central_differences(&|x| rates.eval_vec(x), &point);
        worst.compare_matrices(&exact(&point), &fd, 1.0, |i, j| {
            format!("d {}_dot / d {} at {}", l.state[i], names[j], show(&point))
        });
        compared += 1;
    }
    if compared == 0 {
        return CheckResult::failed(check, model, DIFFERENCE_TOLERANCE, "no point to check");
    }
    worst.result(
        check,
        model,
        &format!("[A B] against central differences of the rates at {compared} points"),
    )
}

/// `F` and `G` of the RK4 step of `kinematic` against central differences of
/// its `q_next`, and `q_next` against a numeric RK4 step of the rates, at the
/// configurations `points` with random inputs in `[-5, 5)`, step [`STEP`].
pub fn discrete_matches(
    model: &str,
    kinematic: &Linearisation,
    values: &Values,
    points: &[Vec<f64>],
    rng: &mut Rng,
) -> CheckResult {
    const CHECK: &str = "jacobian/discrete-rk4";
    let rk4 = DiscreteKinematics::new(kinematic, &Expr::sym(STEP_SYMBOL));
    let names: Vec<String> = kinematic
        .state
        .iter()
        .chain(&kinematic.inputs)
        .cloned()
        .collect();
    let mut with_step = names.clone();
    with_step.push(STEP_SYMBOL.to_string());
    let fg = SymMatrix::hstack(&rk4.f, &rk4.g);
    let compile =
        |outputs: &[Expr], inputs: &[String]| Tape::compile_with_constants(outputs, inputs, values);
    let (Ok(step), Ok(jacobian), Ok(rates)) = (
        compile(&rk4.q_next, &with_step),
        compile(fg.entries(), &with_step),
        compile(&kinematic.rates, &names),
    ) else {
        return CheckResult::failed(
            CHECK,
            model,
            DIFFERENCE_TOLERANCE,
            "the RK4 step does not evaluate",
        );
    };
    let n = kinematic.state.len();
    let mut worst = Worst::new(DIFFERENCE_TOLERANCE);
    for q in points.iter().take(JACOBIAN_POINTS) {
        let u: Vec<f64> = rng
            .vector(kinematic.inputs.len())
            .iter()
            .map(|x| 5.0 * x)
            .collect();
        let point: Vec<f64> = q.iter().chain(&u).copied().collect();
        let stepped = |x: &[f64]| step.eval_vec(&[x, &[STEP]].concat());
        let by_hand = rk4_step(&|x| rates.eval_vec(&[x, &u].concat()), q, STEP);
        worst.compare_vectors(
            &DVector::from_vec(stepped(&point)),
            &DVector::from_vec(by_hand),
            1.0,
            |i| {
                format!(
                    "q_next `{}` against a numeric RK4 step at {}",
                    kinematic.state[i],
                    show(q)
                )
            },
        );
        let exact = DMatrix::from_row_slice(
            n,
            fg.ncols(),
            &jacobian.eval_vec(&[&point[..], &[STEP]].concat()),
        );
        worst.compare_matrices(
            &exact,
            &central_differences(&stepped, &point),
            1.0,
            |i, j| {
                format!(
                    "d q_next_{} / d {} at {}",
                    kinematic.state[i],
                    names[j],
                    show(&point)
                )
            },
        );
    }
    worst.result(
        CHECK,
        model,
        &format!(
            "q_next is a classical RK4 step (h = {STEP} s) and [F G] its central differences, at {} points",
            points.len().min(JACOBIAN_POINTS)
        ),
    )
}

/// One classical RK4 step of `x_dot = f(x)`, written out.
pub fn rk4_step(f: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64], h: f64) -> Vec<f64> {
    let shifted =
        |k: &[f64], c: f64| -> Vec<f64> { x.iter().zip(k).map(|(a, b)| a + c * b).collect() };
    let k1 = f(x);
    let k2 = f(&shifted(&k1, h / 2.0));
    let k3 = f(&shifted(&k2, h / 2.0));
    let k4 = f(&shifted(&k3, h));
    (0..x.len())
        .map(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
        .collect()
}

/// The number of independent steering angles `beta_s` of `runtime`'s robot:
/// the last entries of its dynamics' state, their rates the last inputs.
pub fn steering_count(runtime: &Runtime) -> usize {
    runtime
        .plant
        .angle_kinds()
        .iter()
        .filter(|k| **k == AngleKind::Steered)
        .count()
}

/// Newton iterations on a coordination condition before it counts as
/// having no root.
const NEWTON_ITERATIONS: usize = 50;

/// Every angle state of `runtime`'s robot at the independent steering
/// angles `beta_s`: those in their slots, each coordinated wheel's the root
/// of its condition by Newton's method from where the simulator's search
/// starts (written out here, apart from the simulator's), castors' 0 (no
/// castor's angle enters the dynamics). `None` where a condition has no
/// root there.
pub fn angle_states(runtime: &Runtime, beta_s: &[f64]) -> Option<Vec<f64>> {
    let plant = &runtime.plant;
    let kinds = plant.angle_kinds();
    let mut angles = vec![0.0; kinds.len()];
    let mut given = beta_s.iter();
    for (a, kind) in angles.iter_mut().zip(&kinds) {
        if *kind == AngleKind::Steered {
            *a = *given.next()?;
        }
    }
    let mut start = vec![0.0; kinds.len()];
    plant.coordination_start(&angles, &mut start);
    let coordinated: Vec<usize> = (0..kinds.len())
        .filter(|&i| kinds[i] == AngleKind::Coordinated)
        .collect();
    for &i in &coordinated {
        angles[i] = start[i];
    }
    let (mut residual, mut slope) = (vec![0.0; kinds.len()], vec![0.0; kinds.len()]);
    for _ in 0..NEWTON_ITERATIONS {
        plant.coordination(&angles, &mut residual, &mut slope);
        let mut done = true;
        for &i in &coordinated {
            let step = residual[i] / slope[i];
            if !step.is_finite() {
                return None;
            }
            angles[i] -= step;
            done &= step.abs() <= 1e-15 * (1.0 + angles[i].abs());
        }
        if done {
            return Some(angles);
        }
    }
    None
}

/// The simulator's plant at one state: `M^-1`, the force map, `Sigma eta`
/// and the bias, at the angles the independent steering angles `beta_s`
/// give ([`angle_states`]) and the steering rates `zeta`; a robot without
/// steering has them constant.
struct PlantAt {
    inverse: DMatrix<f64>,
    map: DMatrix<f64>,
    body: [f64; 3],
    bias: Vec<f64>,
}

fn plant_at(runtime: &Runtime, eta: &[f64], beta_s: &[f64], zeta: &[f64]) -> Option<PlantAt> {
    let plant = &runtime.plant;
    let k = eta.len();
    let mut bias = vec![0.0; k];
    if !plant.steered() {
        plant.bias(eta, &mut bias);
        return Some(PlantAt {
            inverse: plant.mass_matrix().try_inverse()?,
            map: plant.force_map(),
            body: plant.body_velocity(eta),
            bias,
        });
    }
    let angles = angle_states(runtime, beta_s)?;
    let kinds = plant.angle_kinds();
    let mut rates = zeta.iter();
    let steering: Vec<f64> = kinds
        .iter()
        .map(|kind| match kind {
            AngleKind::Steered => rates.next().copied().unwrap_or(f64::NAN),
            _ => 0.0,
        })
        .collect();
    let n = plant.wheels();
    let (mut mass, mut inverse, mut map) = (vec![0.0; k * k], vec![0.0; k * k], vec![0.0; k * n]);
    plant.matrices_at(&angles, &mut mass, &mut inverse, &mut map);
    plant.bias_at(eta, &angles, &steering, &mut bias);
    Some(PlantAt {
        inverse: DMatrix::from_row_slice(k, k, &inverse),
        map: DMatrix::from_row_slice(k, n, &map),
        body: plant.body_velocity_at(eta, &angles),
        bias,
    })
}

/// `[x_dot, y_dot, phi_dot, eta_dot, beta_s_dot]` of the simulator's plant
/// with every wheel slipping, at `state = [x, y, phi, eta, beta_s]` and
/// `inputs = [F, zeta]` (traction forces, then steering rates): `R(phi)
/// Sigma eta`, `M^-1 (force_map (F - F_fr(v)) - bias(eta, zeta))` with `v =
/// force_map^T eta` and `F_fr` the simulator's friction law, and `zeta`,
/// every matrix where the steering puts it.
pub fn slipping_rates(runtime: &Runtime, state: &[f64], inputs: &[f64]) -> Vec<f64> {
    let k = runtime.eta().len();
    let (eta, beta_s) = state[3..].split_at(k);
    let (forces, zeta) = inputs.split_at(runtime.wheels().len());
    let nan = || vec![f64::NAN; state.len()];
    let Some(at) = plant_at(runtime, eta, beta_s, zeta) else {
        return nan();
    };
    let body = at.body;
    let (s, c) = state[2].sin_cos();
    let mut out = vec![
        c * body[0] - s * body[1],
        s * body[0] + c * body[1],
        body[2],
    ];
    let rim = at.map.transpose() * DVector::from_column_slice(eta);
    let net = DVector::from_iterator(
        forces.len(),
        forces.iter().enumerate().map(|(i, f)| {
            f - runtime
                .friction
                .as_ref()
                .map_or(0.0, |laws| laws[i].sliding(rim[i]))
        }),
    );
    let rhs = &at.map * net - DVector::from_vec(at.bias);
    out.extend((&at.inverse * rhs).iter());
    out.extend(zeta);
    out
}

/// The closed loop's rates at `state = [x, y, phi, eta, beta_s, integrals]`
/// and `inputs = [setpoint, zeta]`, no wheel saturated: the errors `w - y`
/// (`y` the mobility velocities or the rim speeds), the commands `alloc (kp
/// e + ki integral)` with `alloc = pinv(force_map)` or the identity, where
/// the steering puts them, into [`slipping_rates`], and the integrals'
/// rates `e`. `None` without a controller.
pub fn closed_loop_rates(runtime: &Runtime, state: &[f64], inputs: &[f64]) -> Option<Vec<f64>> {
    let c = runtime.controller.as_ref()?;
    let (k, ns) = (runtime.eta().len(), steering_count(runtime));
    let open = 3 + k + ns;
    let eta = DVector::from_column_slice(&state[3..3 + k]);
    let (setpoint, zeta) = inputs.split_at(inputs.len() - ns);
    let b = plant_at(runtime, eta.as_slice(), &state[3 + k..open], zeta)?.map;
    let (measured, alloc) = match c.loop_kind {
        LoopKind::Body => (eta.clone(), b.clone().pseudo_inverse(1e-12).ok()?),
        LoopKind::Wheels => (
            b.transpose() * &eta,
            DMatrix::identity(b.ncols(), b.ncols()),
        ),
    };
    let gain = |g: &[f64], i: usize| if g.len() == 1 { g[0] } else { g[i] };
    let errors: Vec<f64> = setpoint
        .iter()
        .zip(measured.iter())
        .map(|(w, y)| w - y)
        .collect();
    let outputs = DVector::from_iterator(
        errors.len(),
        errors
            .iter()
            .enumerate()
            .map(|(i, e)| gain(&c.kp, i) * e + gain(&c.ki, i) * state[open + i]),
    );
    let mut forces: Vec<f64> = (alloc * outputs).iter().copied().collect();
    forces.extend(zeta);
    let mut out = slipping_rates(runtime, &state[..open], &forces);
    out.extend(errors);
    Some(out)
}

/// The slipping mode's `A`, `B` against central differences of
/// [`slipping_rates`] (`jacobian/slipping-mode`), and the closed loop's
/// against [`closed_loop_rates`] (`jacobian/closed-loop`) where its commands
/// are inside the force limit, at random states ([`against_plant`]).
pub fn dynamics_match(runtime: &Runtime, mode: &SlippingMode, rng: &mut Rng) -> Vec<CheckResult> {
    let name = &runtime.derivation.robot;
    let values = &runtime.values;
    let (k, ns) = (runtime.eta().len(), steering_count(runtime));
    let open_len = 3 + k + ns;
    let unevaluated = |check: &str| {
        CheckResult::failed(
            check,
            name,
            DIFFERENCE_TOLERANCE,
            "the Jacobians do not evaluate",
        )
    };
    let open = &mode.open_loop;
    let names =
        |l: &Linearisation| -> Vec<String> { l.state.iter().chain(&l.inputs).cloned().collect() };
    let mut results = vec![match point_evaluator(open, runtime) {
        None => unevaluated("jacobian/slipping-mode"),
        Some(exact) => against_plant(
            (
                "jacobian/slipping-mode",
                "[A B] against central differences of the simulator's plant and friction law",
            ),
            runtime,
            rng,
            (0, open.inputs.len()),
            &names(open),
            false,
            &|x| exact(x).map(|(ab, _)| ab),
            &|x| slipping_rates(runtime, &x[..open_len], &x[open_len..]),
        ),
    }];
    if let Some(closed) = &mode.closed_loop {
        let l = &closed.linearisation;
        let nc = l.state.len() - open_len;
        let limit = runtime
            .controller
            .as_ref()
            .map_or(f64::INFINITY, |c| c.force_limit);
        let commands =
            Tape::compile_with_constants(&closed.commands, &point_names(l, runtime), values);
        results.push(match (point_evaluator(l, runtime), commands) {
            (Some(exact), Ok(commands)) => against_plant(
                ("jacobian/closed-loop", "[A B] of the PI loop against central differences of the simulator's closed loop"),
                runtime,
                rng,
                (nc, l.inputs.len()),
                &names(l),
                true,
                &|x| {
                    let (ab, point) = exact(x)?;
                    commands.eval_vec(&point).iter().all(|u| u.abs() < limit).then_some(ab)
                },
                &|x| closed_loop_rates(runtime, &x[..open_len + nc], &x[open_len + nc..]).unwrap_or_default(),
            ),
            _ => unevaluated("jacobian/closed-loop"),
        });
    }
    results
}

/// `[A B]` (`jacobian(x)` at the point `x = state ++ inputs`, `None` where
/// its mode does not hold) against central differences of `rates`, at up to
/// [`JACOBIAN_POINTS`] random slipping states `[pose, eta, beta_s, extra]`:
/// pose and `eta` as [`random_state`] draws them, the independent steering
/// angles in `[-pi, pi)` (every one a turn but at two angles), rim speeds at
/// least `0.05` from 0, `extra` (closed-loop integrals) in `[-0.01, 0.01)`,
/// inputs in `[-1, 1)` (forces or setpoints, then steering rates in rad/s).
/// A `None` at a slipping state fails unless `optional` (a closed loop's
/// command may saturate there). `names` label the columns (indices if
/// empty).
#[allow(clippy::too_many_arguments)]
pub(crate) fn against_plant(
    (check, what): (&str, &str),
    runtime: &Runtime,
    rng: &mut Rng,
    (extra, inputs): (usize, usize),
    names: &[String],
    optional: bool,
    jacobian: &dyn Fn(&[f64]) -> Option<DMatrix<f64>>,
    rates: &dyn Fn(&[f64]) -> Vec<f64>,
) -> CheckResult {
    let robot = &runtime.derivation.robot;
    let (k, ns) = (runtime.eta().len(), steering_count(runtime));
    let label = |i: usize| names.get(i).cloned().unwrap_or_else(|| format!("x[{i}]"));
    let mut worst = Worst::new(DIFFERENCE_TOLERANCE);
    let mut compared = 0;
    for _ in 0..10 * JACOBIAN_POINTS {
        if compared == JACOBIAN_POINTS {
            break;
        }
        let mut x = random_state(rng, k);
        x.extend((0..ns).map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)));
        if !slipping(runtime, &x[3..3 + k], &x[3 + k..]) {
            continue;
        }
        x.extend(rng.vector(extra).iter().map(|v| 0.01 * v));
        x.extend(rng.vector(inputs));
        match jacobian(&x) {
            Some(exact) => {
                worst.compare_matrices(&exact, &central_differences(rates, &x), 1.0, |i, j| {
                    format!("d {}_dot / d {} at {}", label(i), label(j), show(&x))
                });
                compared += 1;
            }
            None if optional => {}
            None => {
                let detail = format!("no Jacobian at the slipping state {}", show(&x));
                return CheckResult::failed(check, robot, DIFFERENCE_TOLERANCE, detail);
            }
        }
    }
    worst.result(
        check,
        robot,
        &format!("{what} at {compared} slipping states"),
    )
}

/// A random `[x, y, phi, eta]`: positions and velocities in `[-1, 1)`,
/// the heading in `[-pi, pi)`.
fn random_state(rng: &mut Rng, k: usize) -> Vec<f64> {
    let mut state = vec![
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
    ];
    state.extend(rng.vector(k));
    state
}

/// Whether every rim speed at `eta` and the steering angles `beta_s` is at
/// least `0.05` m/s from 0, so that the central differences stay on one
/// smooth branch of the friction law; false where a coordination has no
/// root.
fn slipping(runtime: &Runtime, eta: &[f64], beta_s: &[f64]) -> bool {
    let zeta = vec![0.0; beta_s.len()];
    plant_at(runtime, eta, beta_s, &zeta).is_some_and(|at| {
        let rim = at.map.transpose() * DVector::from_column_slice(eta);
        rim.iter().all(|v| v.abs() >= 0.05)
    })
}

/// The slots of the coordinated wheels among the angle states.
fn coordinated_slots(runtime: &Runtime) -> Vec<usize> {
    let kinds = runtime.plant.angle_kinds();
    (0..kinds.len())
        .filter(|&i| kinds[i] == AngleKind::Coordinated)
        .collect()
}

/// The symbols of `l`'s entries at a point: its state, its inputs, and the
/// coordinated angles.
fn point_names(l: &Linearisation, runtime: &Runtime) -> Vec<String> {
    let mut names: Vec<String> = l.state.iter().chain(&l.inputs).cloned().collect();
    names.extend(
        coordinated_slots(runtime)
            .iter()
            .map(|&i| runtime.dynamics.angles[i].clone()),
    );
    names
}

/// `[A B]` of `l` at `x = state ++ inputs`, parameters folded, with the
/// point its symbols take there ([`point_names`]): `x` and, for a steered robot, every
/// coordinated angle where [`angle_states`] puts it. `None` where it does
/// not evaluate, or a coordination has no root.
#[allow(clippy::type_complexity)]
fn point_evaluator<'r>(
    l: &Linearisation,
    runtime: &'r Runtime,
) -> Option<impl Fn(&[f64]) -> Option<(DMatrix<f64>, Vec<f64>)> + 'r> {
    let (k, ns) = (runtime.eta().len(), steering_count(runtime));
    let coordinated = coordinated_slots(runtime);
    let names = point_names(l, runtime);
    let ab = SymMatrix::hstack(&l.a, &l.b);
    let tape = Tape::compile_with_constants(ab.entries(), &names, &runtime.values).ok()?;
    let (rows, cols) = (ab.nrows(), ab.ncols());
    Some(move |x: &[f64]| {
        let mut point = x.to_vec();
        if !coordinated.is_empty() {
            let angles = angle_states(runtime, &x[3 + k..3 + k + ns])?;
            point.extend(coordinated.iter().map(|&i| angles[i]));
        }
        let ab = DMatrix::from_row_slice(rows, cols, &tape.eval_vec(&point));
        Some((ab, point))
    })
}

/// `[A B]` of `l` at a point `state ++ inputs`, parameters folded.
fn evaluator(l: &Linearisation, values: &Values) -> Option<impl Fn(&[f64]) -> DMatrix<f64>> {
    let names: Vec<String> = l.state.iter().chain(&l.inputs).cloned().collect();
    let ab = SymMatrix::hstack(&l.a, &l.b);
    let tape = Tape::compile_with_constants(ab.entries(), &names, values).ok()?;
    let (rows, cols) = (ab.nrows(), ab.ncols());
    Some(move |x: &[f64]| DMatrix::from_row_slice(rows, cols, &tape.eval_vec(x)))
}

/// The step of the velocity-motion-model comparison [s].
pub const MOTION_MODEL_STEP: f64 = 0.01;
/// The tolerance against Thrun et al.'s exact arc: one RK4 step of the
/// unicycle at constant `(v, omega)` is Simpson's rule on the arc (its
/// heading is exact at every stage), off by `(omega h)^4 / 2880` relative,
/// below `1e-9` for `|omega| <= 4 rad/s` and `h = 0.01 s`; relative to the
/// largest entry of `[F - I, G]`.
pub const MOTION_MODEL_TOLERANCE: f64 = 1e-7;

/// The derived RK4 step's `F`, `G` of the paper's robot against the velocity
/// motion model's `G_t`, `V_t` of Thrun et al. ([`velocity_motion_model`]),
/// at random poses and wheel speeds in `[-10, 10)` rad/s with `|omega| >=
/// 0.1` rad/s (the model divides by `omega`), `h =` [`MOTION_MODEL_STEP`].
///
/// [`velocity_motion_model`]: crate::reference::velocity_motion_model
pub fn velocity_motion_model_matches(
    model: &str,
    kinematic: &Linearisation,
    values: &Values,
    rng: &mut Rng,
) -> CheckResult {
    use crate::reference::{paper_diff_drive, velocity_motion_model as thrun};
    use nalgebra::{Vector2, Vector5};
    const CHECK: &str = "reference-jacobian/velocity-motion-model";
    let (Some(&r), Some(&b)) = (values.get("r"), values.get("b")) else {
        return CheckResult::failed(
            CHECK,
            model,
            MOTION_MODEL_TOLERANCE,
            "the model has no `r` or `b`",
        );
    };
    let p = paper_diff_drive::Params {
        r,
        b,
        ..paper_diff_drive::Params::default()
    };
    let rk4 = DiscreteKinematics::new(kinematic, &Expr::sym(STEP_SYMBOL));
    let mut names: Vec<String> = kinematic
        .state
        .iter()
        .chain(&kinematic.inputs)
        .cloned()
        .collect();
    names.push(STEP_SYMBOL.to_string());
    let fg = SymMatrix::hstack(&rk4.f, &rk4.g);
    let (Ok(tape), 5, 2) = (
        Tape::compile_with_constants(fg.entries(), &names, values),
        kinematic.state.len(),
        kinematic.inputs.len(),
    ) else {
        return CheckResult::failed(
            CHECK,
            model,
            MOTION_MODEL_TOLERANCE,
            "the derived step is not the paper's 5 coordinates and 2 wheel speeds",
        );
    };
    let mut worst = Worst::new(MOTION_MODEL_TOLERANCE);
    let mut compared = 0;
    while compared < JACOBIAN_POINTS {
        let q = Vector5::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-3.0, 3.0),
            0.0,
            0.0,
        );
        let u = Vector2::new(rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0));
        if (thrun::controls_by_wheel_speeds(&p) * u)[1].abs() < 0.1 {
            continue;
        }
        let point: Vec<f64> = q
            .iter()
            .chain(u.iter())
            .copied()
            .chain([MOTION_MODEL_STEP])
            .collect();
        let derived = DMatrix::from_row_slice(5, 7, &tape.eval_vec(&point));
        let (_, f, g) = thrun::discrete_kinematics_jacobians(&p, &q, &u, MOTION_MODEL_STEP);
        let mut expected = DMatrix::zeros(5, 7);
        expected
            .view_mut((0, 0), (5, 5))
            .copy_from(&(f - nalgebra::Matrix5::identity()));
        expected.view_mut((0, 5), (5, 2)).copy_from(&g);
        let mut actual = derived;
        for i in 0..5 {
            actual[(i, i)] -= 1.0;
        }
        worst.compare_matrices(&actual, &expected, f64::MIN_POSITIVE, |i, j| {
            format!(
                "[F - I, G] entry ({i}, {j}) at q = {}, u = {}",
                show(q.as_slice()),
                show(u.as_slice())
            )
        });
        compared += 1;
    }
    worst.result(
        CHECK,
        model,
        &format!("[F - I, G] of the derived RK4 step against Thrun et al.'s G_t, V_t (h = {MOTION_MODEL_STEP} s) at {compared} points"),
    )
}

/// `jacobian/coordinated-rate`: the kinematic model's `B` (`S(q)`) in each
/// coordinated wheel's row and each independent steering rate's column
/// against central differences of the coordinated angle that Newton's
/// method finds ([`angle_states`]) as the steering angle moves, at
/// [`JACOBIAN_POINTS`] random steering angles in `[-pi, pi)`. The
/// derivation's rate comes from the implicit function theorem; this one
/// from the roots alone. `None` for a robot without coordinated wheels.
pub fn coordinated_rate_matches(
    runtime: &Runtime,
    kinematic: &Linearisation,
    rng: &mut Rng,
) -> Option<CheckResult> {
    const CHECK: &str = "jacobian/coordinated-rate";
    let robot = &runtime.derivation.robot;
    let coordinated = coordinated_slots(runtime);
    if coordinated.is_empty() {
        return None;
    }
    let d = &runtime.dynamics;
    let steered: Vec<usize> = (0..d.angles.len())
        .filter(|&i| d.angle_kinds[i] == AngleKind::Steered)
        .collect();
    let position = |names: &[String], name: &str| names.iter().position(|n| n == name);
    let names: Vec<String> = kinematic
        .state
        .iter()
        .chain(&kinematic.inputs)
        .cloned()
        .collect();
    let tape = Tape::compile_with_constants(kinematic.b.entries(), &names, &runtime.values);
    let (Ok(tape), Some(rows), Some(cols)) = (
        tape,
        coordinated
            .iter()
            .map(|&i| position(&kinematic.state, &d.angles[i]))
            .collect::<Option<Vec<_>>>(),
        steered
            .iter()
            .map(|&i| position(&kinematic.inputs, &d.angle_rate_names[i]))
            .collect::<Option<Vec<_>>>(),
    ) else {
        return Some(CheckResult::failed(
            CHECK,
            robot,
            DIFFERENCE_TOLERANCE,
            "the kinematic model has no coordinated rate's row or no steering rate's column",
        ));
    };
    let mut worst = Worst::new(DIFFERENCE_TOLERANCE);
    let mut compared = 0;
    for _ in 0..10 * JACOBIAN_POINTS {
        if compared == JACOBIAN_POINTS {
            break;
        }
        let beta_s: Vec<f64> = (0..steered.len())
            .map(|_| rng.uniform(-std::f64::consts::PI, std::f64::consts::PI))
            .collect();
        let Some(angles) = angle_states(runtime, &beta_s) else {
            continue;
        };
        let mut point = vec![0.0; names.len()];
        for (i, beta) in d.angles.iter().enumerate() {
            if let Some(at) = position(&kinematic.state, beta) {
                point[at] = angles[i];
            }
        }
        let b = DMatrix::from_row_slice(
            kinematic.b.nrows(),
            kinematic.b.ncols(),
            &tape.eval_vec(&point),
        );
        let roots = |s: &[f64]| -> Vec<f64> {
            angle_states(runtime, s).map_or_else(
                || vec![f64::NAN; coordinated.len()],
                |a| coordinated.iter().map(|&i| a[i]).collect(),
            )
        };
        let fd = central_differences(&roots, &beta_s);
        let exact = DMatrix::from_fn(rows.len(), cols.len(), |r, c| b[(rows[r], cols[c])]);
        worst.compare_matrices(&exact, &fd, 1.0, |r, c| {
            format!(
                "d {} / d {} at {}",
                d.angles[coordinated[r]],
                d.angles[steered[c]],
                show(&beta_s)
            )
        });
        compared += 1;
    }
    Some(worst.result(
        CHECK,
        robot,
        &format!(
            "the kinematic B's coordinated rates against central differences of the coordinated roots at {compared} steering angles"
        ),
    ))
}
