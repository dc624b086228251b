//! Every check on a model file: what `chassis verify` runs.
//!
//! A model gets the consistency checks, the determinism check, the
//! comparisons with its hand-written reference where one exists (matched
//! by robot name, [`crate::catalogue`]), and, where it has dynamics, the
//! checks along the paper's experiments (section 3) and a friction coast.

use crate::catalogue::{reference_for, Reference};
use crate::checks::{
    car_params, car_reference_checks, constraint_consistency, coordinated_rate_matches,
    deterministic_codegen, deterministic_derivation, discrete_matches, dynamics_match,
    dynamics_matches, forward_inverse_roundtrip, forward_kinematics_matches, friction_dissipates,
    generated_dynamics_jacobians, generated_kinematic_jacobians, generated_turn_agrees,
    inverse_kinematics_matches, kinematic_model_matches, linearisation_matches,
    matches_reference_constraints, paper_implementations_agree, paper_params,
    residual_along_trajectory, shipped_step_agreement, velocity_motion_model_matches, CheckResult,
    CAR_ROBOT, DIFFERENCE_TOLERANCE, KINEMATIC_TOLERANCE,
};
use crate::points::{configurations, Rng, Values};
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{simulate, Drive, InitialState, InitialVelocity, Scenario, SimConfig};
use model_dsl::{dynamics, jacobians};
use model_dsl::{Derivation, Model};
use nalgebra::DVector;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The seed of every random point, so that runs are reproducible.
pub const SEED: u64 = 0x00c4_a551_5eed;
/// Random configurations per kinematic check.
pub const POINTS: usize = 200;

/// The open-loop force of the paper's Fig. 7 goes on the first actuated
/// wheel; the experiments' data live in [`crate::paper`].
pub use crate::paper::{CLOSED_LOOP_DURATION, OPEN_LOOP_DURATION, TRAPEZOID};
/// Each further wheel gets this fraction of the previous one's force (the
/// paper's left wheel gets 0.9 of the right one's), so the robot turns.
pub const SHARE: f64 = crate::paper::LEFT_SHARE;
/// The closed-loop setpoint of the paper's section 3.2, `0.5` in every
/// mobility velocity (`v = 0.5 m/s`, `omega = 0.5 rad/s`).
pub const SETPOINT: f64 = 0.5;
/// Simulated time of the friction coast [s].
pub const COAST_DURATION: f64 = 3.0;

/// Every check on every file in `paths`, in order. A file that cannot be
/// read, parsed or derived gives one failed result naming the file.
pub fn run_all(paths: &[PathBuf]) -> Vec<CheckResult> {
    paths
        .iter()
        .flat_map(|path| match std::fs::read_to_string(path) {
            Ok(source) => check_source(&path.display().to_string(), &source),
            Err(e) => vec![CheckResult::failed(
                "read",
                &path.display().to_string(),
                0.0,
                format!("cannot read `{}`: {e}", path.display()),
            )],
        })
        .collect()
}

/// Every check on one model's text; `origin` names it in errors.
pub fn check_source(origin: &str, source: &str) -> Vec<CheckResult> {
    let model = match model_dsl::parse_str(source) {
        Ok(m) => m,
        Err(e) => return vec![CheckResult::failed("parse", origin, 0.0, e.render(origin))],
    };
    let derivation = match model_dsl::derive(&model) {
        Ok(d) => d,
        Err(e) => {
            let rendered = model_dsl::Error::from(e).render(origin);
            return vec![CheckResult::failed("derive", &model.name, 0.0, rendered)];
        }
    };
    let mut results = check_model(&model, &derivation);
    let mut rng = Rng::new(SEED);
    if let Ok(values) = model.values(&BTreeMap::new()) {
        results.extend(generated_kinematic_jacobians(
            source,
            &derivation,
            &values,
            &mut rng,
        ));
    }
    if has_dynamics(&model) {
        if let Ok(runtime) = Runtime::new(&model, &BTreeMap::new()) {
            results.extend(shipped_step_agreement(source, &runtime));
            results.extend(generated_dynamics_jacobians(source, &runtime, &mut rng));
            if derivation.robot == CAR_ROBOT {
                if let Ok(reference) = car_params(&runtime) {
                    results.extend(generated_turn_agrees(source, &runtime, &reference));
                }
            }
        }
    }
    results.push(deterministic_derivation(source));
    results.push(deterministic_codegen(source));
    results
}

/// Whether `model` has dynamics that chassis simulates: a `body` and a wheel
/// set [`dynamics::check_supported`] accepts (every wheel set but an
/// actuated castor, steered robots included: conventions.md, "Dynamics of
/// steered and castor robots").
fn has_dynamics(model: &Model) -> bool {
    model.body.is_some() && dynamics::check_supported(model).is_ok()
}

/// Every check on a parsed model and its derivation (the determinism checks
/// need the text, see [`check_source`]).
pub fn check_model(model: &Model, derivation: &Derivation) -> Vec<CheckResult> {
    let name = &derivation.robot;
    let values = match model.values(&BTreeMap::new()) {
        Ok(v) => v,
        Err(e) => {
            let detail = format!("the parameters do not evaluate: {e}");
            return vec![CheckResult::failed("parameters", name, 0.0, detail)];
        }
    };
    let mut rng = Rng::new(SEED);
    let points = configurations(derivation, &values, POINTS, &mut rng);
    let mut results = vec![constraint_consistency(derivation, &values, &points)];
    results.extend(forward_inverse_roundtrip(
        derivation, &values, &points, &mut rng,
    ));
    let reference = match reference_for(name, &values) {
        None => None,
        Some(Ok(r)) => Some(r),
        Some(Err(e)) => {
            results.push(CheckResult::failed(
                "reference",
                name,
                KINEMATIC_TOLERANCE,
                e,
            ));
            None
        }
    };
    if let Some(reference) = &reference {
        results.extend(against_reference(
            derivation, &values, &points, &mut rng, reference,
        ));
    }
    results.extend(jacobian_checks(model, derivation, &values, &points));
    if has_dynamics(model) {
        match Runtime::new(model, &BTreeMap::new()) {
            Ok(runtime) => {
                results.extend(dynamic_checks(&runtime, reference.as_ref(), &mut rng));
                if name == PAPER_ROBOT {
                    results.extend(paper_agreement(&runtime));
                }
                if name == CAR_ROBOT {
                    results.extend(car_checks(&runtime, &mut rng));
                }
            }
            Err(e) => results.push(CheckResult::failed(
                "dynamics",
                name,
                0.0,
                format!("the model has a body but no runtime: {}", e.message()),
            )),
        }
    }
    results
}

/// The derivation's Jacobians (`model_dsl::jacobians`) against central
/// differences: the kinematic `A`, `B` of the rates `S(q) u`, the RK4 step's
/// `F`, `G`, for the paper's robot against Thrun et al.'s velocity motion
/// model, and where the model has dynamics the slipping mode's and the
/// closed loop's against the simulator's plant. Inputs are random in
/// `[-5, 5)` at the configurations `points`.
pub fn jacobian_checks(
    model: &Model,
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
) -> Vec<CheckResult> {
    let name = &derivation.robot;
    let mut rng = Rng::new(SEED);
    let kinematic = match jacobians::kinematic(model, derivation) {
        Ok(k) => k,
        Err(e) => {
            return vec![CheckResult::failed(
                "jacobian/kinematic",
                name,
                DIFFERENCE_TOLERANCE,
                e.to_string(),
            )]
        }
    };
    let mut configurations = points.iter();
    let m = kinematic.inputs.len();
    let mut draw = || {
        let q = configurations.next()?;
        let u = rng.vector(m).into_iter().map(|x| 5.0 * x);
        Some(q.iter().copied().chain(u).collect())
    };
    let mut results = vec![linearisation_matches(
        "jacobian/kinematic",
        name,
        &kinematic,
        values,
        &mut draw,
    )];
    results.push(discrete_matches(name, &kinematic, values, points, &mut rng));
    if name == PAPER_ROBOT {
        results.push(velocity_motion_model_matches(
            name, &kinematic, values, &mut rng,
        ));
    }
    if let Ok(runtime) = Runtime::new(model, &BTreeMap::new()) {
        results.extend(coordinated_rate_matches(&runtime, &kinematic, &mut rng));
        match jacobians::slipping_mode(model, derivation) {
            Ok(Some(mode)) => results.extend(dynamics_match(&runtime, &mode, &mut rng)),
            Ok(None) => {}
            Err(e) => results.push(CheckResult::failed(
                "jacobian/slipping-mode",
                name,
                DIFFERENCE_TOLERANCE,
                e.to_string(),
            )),
        }
    }
    results
}

/// The robot `generated::paper_diff_drive` and `reference::paper_step` are
/// written for (`robot PaperDiffDrive { .. }`).
pub const PAPER_ROBOT: &str = "PaperDiffDrive";

/// The evaluator, the generated step and the hand-written step along the
/// paper's experiments, with the parameters of the model under test.
fn paper_agreement(runtime: &Runtime) -> Vec<CheckResult> {
    match paper_params(runtime) {
        Ok((generated, reference)) => paper_implementations_agree(runtime, &generated, &reference),
        Err(e) => vec![CheckResult::failed(
            "agreement",
            &runtime.derivation.robot,
            0.0,
            e,
        )],
    }
}

/// The derived steered dynamics against the hand-written bicycle model
/// ([`crate::checks::car_reference_checks`]), with the parameters of the
/// model under test.
fn car_checks(runtime: &Runtime, rng: &mut Rng) -> Vec<CheckResult> {
    match car_params(runtime) {
        Ok(reference) => car_reference_checks(runtime, &reference, rng),
        Err(e) => vec![CheckResult::failed(
            "reference-dynamics",
            &runtime.derivation.robot,
            0.0,
            e,
        )],
    }
}

/// The comparisons with a hand-written reference.
pub fn against_reference(
    derivation: &Derivation,
    values: &Values,
    points: &[Vec<f64>],
    rng: &mut Rng,
    reference: &Reference,
) -> Vec<CheckResult> {
    let name = &derivation.robot;
    if derivation.coordinates != reference.coordinates {
        return vec![CheckResult::failed(
            "reference-coordinates",
            name,
            0.0,
            format!(
                "derived coordinates {:?}, reference coordinates {:?}",
                derivation.coordinates, reference.coordinates
            ),
        )];
    }
    let mut results = vec![
        matches_reference_constraints(derivation, values, points, &reference.constraint_matrix),
        kinematic_model_matches(
            derivation,
            values,
            points,
            &reference.kinematic_model,
            &reference.kinematic_inputs,
        ),
    ];
    results.extend(forward_kinematics_matches(
        derivation,
        values,
        points,
        rng,
        &reference.forward_kinematics,
        &reference.wheel_speeds,
    ));
    results.push(inverse_kinematics_matches(
        derivation,
        values,
        points,
        rng,
        &reference.inverse_kinematics,
        &reference.wheel_speeds,
    ));
    results
}

/// The output sampling of the experiments: 10 ms, the default integrator.
fn experiment_config(duration: f64) -> SimConfig {
    SimConfig {
        duration,
        dt: 1e-2,
        ..SimConfig::default()
    }
}

/// Reference dynamics, the constraint residual along the paper's open- and
/// closed-loop experiments, and the friction coast.
fn dynamic_checks(
    runtime: &Runtime,
    reference: Option<&Reference>,
    rng: &mut Rng,
) -> Vec<CheckResult> {
    let name = &runtime.derivation.robot;
    let mut results = Vec::new();
    if let Some((eta, dynamics)) = reference.and_then(|r| r.dynamics.as_ref()) {
        if runtime.eta() == eta.as_slice() {
            results.push(dynamics_matches(
                name,
                &runtime.plant,
                dynamics,
                POINTS,
                rng,
            ));
        } else {
            results.push(CheckResult::failed(
                "reference-dynamics",
                name,
                KINEMATIC_TOLERANCE,
                format!("derived eta {:?}, reference eta {eta:?}", runtime.eta()),
            ));
        }
    }
    for (label, scenario, duration) in experiments(runtime) {
        let result = match simulate(&runtime.plant, &scenario, &experiment_config(duration)) {
            Ok(trajectory) => residual_along_trajectory(runtime, &trajectory, label),
            Err(e) => CheckResult::failed(
                &format!("trajectory-residual/{label}"),
                name,
                0.0,
                format!("the simulation failed: {}", e.message),
            ),
        };
        results.push(result);
    }
    if runtime.friction.is_some() {
        let eta = vec![SETPOINT; runtime.plant.mobility()];
        results.push(friction_dissipates(runtime, &eta, COAST_DURATION));
    }
    results
}

/// The paper's experiments generalised to any robot with dynamics: the
/// open-loop trapezoid of Fig. 7 (with the model's friction, if any), and
/// the closed loop of Fig. 9 where the model has a controller.
fn experiments(runtime: &Runtime) -> Vec<(&'static str, Scenario, f64)> {
    let wheels = runtime.wheels().len();
    let knots = (0..wheels)
        .map(|i| {
            let share = SHARE.powi(i as i32);
            TRAPEZOID.iter().map(|&(t, f)| (t, share * f)).collect()
        })
        .collect();
    let mut list = vec![(
        "open-loop",
        Scenario {
            drive: Drive::OpenLoop(knots),
            friction: runtime.friction.clone(),
            initial: InitialState::default(),
            angles: Default::default(),
        },
        OPEN_LOOP_DURATION,
    )];
    if let Some(controller) = &runtime.controller {
        let eta = DVector::from_element(runtime.plant.mobility(), SETPOINT);
        let setpoint: Vec<f64> = match controller.loop_kind {
            LoopKind::Body => eta.iter().copied().collect(),
            LoopKind::Wheels => (runtime.plant.force_map().transpose() * eta)
                .iter()
                .copied()
                .collect(),
        };
        list.push((
            "closed-loop",
            Scenario {
                drive: Drive::ClosedLoop {
                    setpoint,
                    controller: controller.clone(),
                },
                friction: runtime.friction.clone(),
                initial: InitialState {
                    pose: [0.0; 3],
                    velocity: InitialVelocity::Rest,
                },
                angles: Default::default(),
            },
            CLOSED_LOOP_DURATION,
        ));
    }
    list
}
