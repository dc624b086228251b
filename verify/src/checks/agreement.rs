//! The paper robot's three implementations of its hybrid dynamics agree
//! along the paper's experiments (section 3.1, 3.2): the evaluator
//! (`model_dsl::sim::simulate` on the plant of `Runtime::new`), the
//! checked-in generated `step` (`generated::paper_diff_drive`) and the
//! hand-written [`paper_step`], all classical RK4 at `dt = 1e-3` with the
//! stick/slip events located inside each step.
//!
//! Every sample compares pose, `v`, `omega`, the wheels' rolling angles and
//! the stuck flags, each relative to `max(1, |evaluator's value|)` (the
//! pose, speeds and rates are of order one; the rolling angles grow to a
//! few hundred radians). A stuck flag that differs counts as a deviation of
//! 1, so one mode that differs fails the check and is named in its detail.

use super::{CheckResult, Worst};
use crate::paper::{
    open_loop_forces, trapezoid_knots, CLOSED_LOOP_DURATION, LEFT_SHARE, OPEN_LOOP_DURATION,
    SETPOINT,
};
use crate::reference::{paper_diff_drive, paper_step};
use generated::paper_diff_drive as robot;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{simulate, Drive, InitialState, Integrator, Scenario, SimConfig, Trajectory};

/// The step of all three implementations [s].
pub const DT: f64 = 1e-3;

/// Generated code against the evaluator: the same algorithm on the same
/// expressions, so only the order of floating-point operations differs (the
/// e-graph's simplified entries against the evaluated ones).
pub const GENERATED_TOLERANCE: f64 = 1e-9;

/// The hand-written reference against the evaluator. The reference
/// integrates rim speeds `[v_R, v_L]` where the evaluator integrates
/// `[v, omega]`, and it locates events by its own Illinois iteration (to
/// `1e-12 dt`); RK4 commutes with that linear change of variables, so the
/// two agree to rounding plus the event-location tolerances: `2e-14`
/// measured along the open loop.
pub const REFERENCE_TOLERANCE: f64 = 1e-9;

/// The hand-written reference against the evaluator in closed loop, where
/// they differ by more than rounding: the reference clamps the wheel forces
/// and switches its integrators' hold inside the RK4 stages, while the
/// evaluator (and the generated code) locate the saturation and hold
/// switches as events. Across the first desaturation (`t = 0.098 s`) the
/// reference's step loses RK4's order and deviates by `1e-5` in `omega`;
/// `3e-5` is the largest over the lap.
pub const CLOSED_LOOP_REFERENCE_TOLERANCE: f64 = 1e-4;

/// The paper's two experiments as the agreement check runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaperExperiment {
    /// Section 3.1: the trapezoid on the right wheel, 0.9 of it on the
    /// left, with friction, 5 s.
    OpenLoop,
    /// Section 3.2: the PI loop at `v = omega = 0.5` with friction, one lap
    /// of the unit circle (`4 pi` s).
    ClosedLoop,
}

impl PaperExperiment {
    /// Both experiments, in the paper's order.
    pub const ALL: [PaperExperiment; 2] = [PaperExperiment::OpenLoop, PaperExperiment::ClosedLoop];

    /// `open-loop` or `closed-loop`, as the check names carry it.
    pub fn name(self) -> &'static str {
        match self {
            PaperExperiment::OpenLoop => "open-loop",
            PaperExperiment::ClosedLoop => "closed-loop",
        }
    }

    /// Simulated seconds.
    pub fn duration(self) -> f64 {
        match self {
            PaperExperiment::OpenLoop => OPEN_LOOP_DURATION,
            PaperExperiment::ClosedLoop => CLOSED_LOOP_DURATION,
        }
    }

    /// The evaluator's scenario on `runtime` (wheels `right, left`, see
    /// [`paper_params`]), from rest at the origin with the model's friction.
    pub fn scenario(self, runtime: &Runtime) -> Result<Scenario, String> {
        let drive = match self {
            PaperExperiment::OpenLoop => {
                Drive::OpenLoop(vec![trapezoid_knots(1.0), trapezoid_knots(LEFT_SHARE)])
            }
            PaperExperiment::ClosedLoop => Drive::ClosedLoop {
                setpoint: SETPOINT.to_vec(),
                controller: runtime
                    .controller
                    .clone()
                    .ok_or("the model has no `controller` block")?,
            },
        };
        Ok(Scenario {
            drive,
            friction: runtime.friction.clone(),
            initial: InitialState::default(),
            angles: Default::default(),
        })
    }

    /// The generated step's input over the step `[t0, t1]`.
    pub fn generated_input(self, t0: f64, t1: f64) -> robot::Input {
        match self {
            PaperExperiment::OpenLoop => robot::Input::Forces {
                start: open_loop_forces(t0),
                end: open_loop_forces(t1),
            },
            PaperExperiment::ClosedLoop => robot::Input::Setpoint(SETPOINT),
        }
    }

    /// The tolerance of `agreement/<experiment>/reference-vs-evaluator`.
    pub fn reference_tolerance(self) -> f64 {
        match self {
            PaperExperiment::OpenLoop => REFERENCE_TOLERANCE,
            PaperExperiment::ClosedLoop => CLOSED_LOOP_REFERENCE_TOLERANCE,
        }
    }

    /// The hand-written step's input over the step `[t0, t1]`.
    pub fn reference_input(self, t0: f64, t1: f64) -> paper_step::Input {
        match self {
            PaperExperiment::OpenLoop => paper_step::Input::Ramp {
                start: open_loop_forces(t0),
                end: open_loop_forces(t1),
            },
            PaperExperiment::ClosedLoop => paper_step::Input::Setpoint {
                v: SETPOINT[0],
                omega: SETPOINT[1],
            },
        }
    }
}

/// The evaluator's trajectory of `experiment`: RK4 at [`DT`], sampled every
/// step, events located.
pub fn evaluator_trajectory(
    runtime: &Runtime,
    experiment: PaperExperiment,
) -> Result<Trajectory, String> {
    let config = SimConfig {
        duration: experiment.duration(),
        dt: DT,
        integrator: Integrator::Rk4 { step: DT },
        locate_events: true,
    };
    let scenario = experiment.scenario(runtime)?;
    simulate(&runtime.plant, &scenario, &config).map_err(|e| e.message)
}

/// What one implementation shows at a sample time.
pub(crate) struct Observed {
    pub pose: [f64; 3],
    pub eta: Vec<f64>,
    pub wheel_angle: Vec<f64>,
    pub stuck: Vec<bool>,
    /// The steered and castor wheels' angles (`Names::angles`); empty for a
    /// robot without.
    pub angles: Vec<f64>,
}

impl Observed {
    /// What a generated step's state shows.
    pub(crate) fn of<const K: usize, const NA: usize, const NC: usize, const NB: usize>(
        s: &chassis_sim::State<f64, K, NA, NC, NB>,
    ) -> Observed {
        Observed {
            pose: s.pose,
            eta: s.eta.to_vec(),
            wheel_angle: s.wheel_angle.to_vec(),
            stuck: s.stuck.to_vec(),
            angles: s.angles.to_vec(),
        }
    }
}

/// The paper robot's mobility velocities and actuated wheels, in order.
const PAPER_NAMES: Names = Names {
    eta: &["v", "omega"],
    wheels: &["right", "left"],
    angles: &[],
};

/// The names a comparison reports entries by: the mobility velocities and
/// the actuated wheels, in the implementations' order.
pub(crate) struct Names<'a> {
    pub eta: &'a [&'a str],
    pub wheels: &'a [&'a str],
    /// The angle states (`beta_<wheel>`), compared with the evaluator's
    /// `Sample::angles`.
    pub angles: &'a [&'a str],
}

/// Steps an implementation between the samples of `trajectory` (`advance`
/// takes the step's start and end times) and compares every sample: pose,
/// mobility velocities, wheel angles and stuck flags, named by `names`.
pub(crate) fn compare_along(
    (check, model): (&str, &str),
    tolerance: f64,
    trajectory: &Trajectory,
    (what, names): (&str, &Names),
    mut advance: impl FnMut(f64, f64) -> Result<Observed, String>,
) -> CheckResult {
    const POSE: [&str; 3] = ["x", "y", "phi"];
    let mut worst = Worst::new(tolerance);
    let samples = &trajectory.samples;
    for pair in samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let got = match advance(a.t, b.t) {
            Ok(got) => got,
            Err(e) => {
                let detail = format!("{what} failed from t = {} s: {e}", a.t);
                return CheckResult::failed(check, model, tolerance, detail);
            }
        };
        let mut entry = |actual: f64, expected: f64, name: &str| {
            let scale = expected.abs().max(1.0);
            worst.compare(actual, expected, scale, || format!("{name} at t = {}", b.t));
        };
        for (i, name) in POSE.iter().enumerate() {
            entry(got.pose[i], b.pose[i], name);
        }
        for (i, name) in names.eta.iter().enumerate() {
            entry(got.eta[i], b.eta.get(i).copied().unwrap_or(f64::NAN), name);
        }
        for (i, wheel) in names.wheels.iter().enumerate() {
            let expected = b.wheel_angle.get(i).copied().unwrap_or(f64::NAN);
            entry(got.wheel_angle[i], expected, &format!("theta_{wheel}"));
            let expected = b.stuck.get(i).map_or(f64::NAN, |&s| f64::from(u8::from(s)));
            entry(
                f64::from(u8::from(got.stuck[i])),
                expected,
                &format!("stuck[{wheel}]"),
            );
        }
        for (i, name) in names.angles.iter().enumerate() {
            let expected = b.angles.get(i).copied().unwrap_or(f64::NAN);
            entry(got.angles[i], expected, name);
        }
    }
    let angles = if names.angles.is_empty() {
        String::new()
    } else {
        format!(", {}", names.angles.join(", "))
    };
    let detail = format!(
        "{what} against the evaluator, RK4 at dt = {DT:e}: pose, {}, wheel angles{angles} and \
         stuck flags at {} samples, relative to max(1, |evaluator|)",
        names.eta.join(", "),
        samples.len().saturating_sub(1)
    );
    worst.result(check, model, &detail)
}

/// The generated `step` along `trajectory`, the evaluator's run of
/// `experiment`, from rest at the origin: check
/// `agreement/<experiment>/generated-vs-evaluator`.
pub fn generated_agrees(
    model: &str,
    params: &robot::Params,
    trajectory: &Trajectory,
    experiment: PaperExperiment,
) -> CheckResult {
    let check = format!("agreement/{}/generated-vs-evaluator", experiment.name());
    let Some(second) = trajectory.samples.get(1) else {
        return CheckResult::failed(&check, model, GENERATED_TOLERANCE, "no step to compare");
    };
    let first = experiment.generated_input(0.0, second.t);
    let mut s = robot::initial_state(params, [0.0; 3], [0.0; 2], &first);
    compare_along(
        (&check, model),
        GENERATED_TOLERANCE,
        trajectory,
        ("generated::paper_diff_drive::step", &PAPER_NAMES),
        |t0, t1| {
            robot::step(params, &mut s, &experiment.generated_input(t0, t1), t1 - t0)
                .map_err(|e| e.to_string())?;
            Ok(Observed::of(&s))
        },
    )
}

/// The hand-written [`paper_step::step`] along `trajectory`, the evaluator's
/// run of `experiment`, from rest at the origin: check
/// `agreement/<experiment>/reference-vs-evaluator`.
pub fn reference_agrees(
    model: &str,
    params: &paper_step::Params,
    trajectory: &Trajectory,
    experiment: PaperExperiment,
) -> CheckResult {
    let check = format!("agreement/{}/reference-vs-evaluator", experiment.name());
    let mut s = paper_step::State::default();
    compare_along(
        (&check, model),
        experiment.reference_tolerance(),
        trajectory,
        ("verify::reference::paper_step::step", &PAPER_NAMES),
        |t0, t1| {
            paper_step::step(params, &mut s, &experiment.reference_input(t0, t1), t1 - t0);
            Ok(Observed {
                pose: [s.x, s.y, s.phi],
                eta: vec![s.v, s.omega],
                wheel_angle: vec![s.theta_right, s.theta_left],
                stuck: vec![s.stuck_right, s.stuck_left],
                angles: Vec::new(),
            })
        },
    )
}

/// The parameters of the generated module and of the hand-written step for
/// the model behind `runtime`, which must have the paper robot's shape:
/// actuated wheels `right, left`, mobility velocities `v, omega`, the same
/// friction law on both wheels, a `loop = body` controller, and the
/// parameters `r, b, m, J, g`.
pub fn paper_params(runtime: &Runtime) -> Result<(robot::Params, paper_step::Params), String> {
    if runtime.wheels() != robot::ACTUATED_WHEELS {
        return Err(format!(
            "the paper's implementations drive the wheels {:?}, the model has {:?}",
            robot::ACTUATED_WHEELS,
            runtime.wheels()
        ));
    }
    if runtime.eta() != robot::ETA_NAMES {
        return Err(format!(
            "the paper's implementations integrate {:?}, the model's mobility velocities are {:?}",
            robot::ETA_NAMES,
            runtime.eta()
        ));
    }
    let get = |name: &str| {
        runtime
            .values
            .get(name)
            .copied()
            .ok_or_else(|| format!("the paper's implementations need the parameter `{name}`"))
    };
    let generated = robot::Params {
        r: get("r")?,
        b: get("b")?,
        m: get("m")?,
        J: get("J")?,
        g: get("g")?,
    };
    let laws = runtime
        .friction
        .as_deref()
        .ok_or("the paper's implementations need a `friction` block")?;
    let law = match laws {
        [right, left] if right == left => right,
        _ => return Err("the paper's reference needs the same friction on both wheels".into()),
    };
    let controller = runtime
        .controller
        .as_ref()
        .ok_or("the paper's implementations need a `controller` block")?;
    let (kp, ki) = match (controller.loop_kind, &controller.kp[..], &controller.ki[..]) {
        (LoopKind::Body, &[kp_v, kp_w], &[ki_v, ki_w]) => ([kp_v, kp_w], [ki_v, ki_w]),
        _ => {
            return Err(
                "the paper's reference needs a `loop = body` controller with gains for v and \
                 omega"
                    .into(),
            )
        }
    };
    let reference = paper_step::Params {
        robot: paper_diff_drive::Params {
            r: generated.r,
            b: generated.b,
            m: generated.m,
            inertia: generated.J,
            normal: law.normal,
            mu_k: law.mu_k,
            mu_s: law.mu_s,
            mu_v: law.mu_v,
            c_s: law.c_s,
        },
        kp,
        ki,
        force_limit: controller.force_limit,
    };
    Ok((generated, reference))
}

/// Where the checked-in generated module was emitted from a model whose
/// friction or controller (constants in the emitted code, not `Params`)
/// differ from `reference`'s, which follow the model under test.
fn stale_generated_code(
    generated: &robot::Params,
    reference: &paper_step::Params,
) -> Option<String> {
    let p = &reference.robot;
    let emitted = (
        robot::friction_coefficients(generated),
        robot::normal_loads(generated),
        robot::pi_gains(generated),
        robot::force_limit(generated),
    );
    let model = (
        [[p.mu_k, p.mu_s, p.mu_v, p.c_s]; 2],
        [p.normal; 2],
        [reference.kp, reference.ki],
        reference.force_limit,
    );
    (emitted != model).then(|| {
        format!(
            "`generated::paper_diff_drive` was emitted with friction, loads, gains and limit \
             {emitted:?}, the model has {model:?}; regenerate with `cargo regen`"
        )
    })
}

/// Along both of the paper's experiments, the generated `step` (with
/// `generated`) and the hand-written step (with `reference`) reproduce the
/// evaluator's trajectory on `runtime` sample by sample: four checks
/// `agreement/{open-loop,closed-loop}/{generated,reference}-vs-evaluator`.
/// Take both parameter sets from [`paper_params`] to check a model; change
/// one to see the checks fail.
pub fn paper_implementations_agree(
    runtime: &Runtime,
    generated: &robot::Params,
    reference: &paper_step::Params,
) -> Vec<CheckResult> {
    let model = runtime.derivation.robot.as_str();
    let stale = stale_generated_code(generated, reference);
    let mut results = Vec::new();
    for experiment in PaperExperiment::ALL {
        let trajectory = match evaluator_trajectory(runtime, experiment) {
            Ok(t) => t,
            Err(e) => {
                for (who, tolerance) in [
                    ("generated", GENERATED_TOLERANCE),
                    ("reference", experiment.reference_tolerance()),
                ] {
                    results.push(CheckResult::failed(
                        &format!("agreement/{}/{who}-vs-evaluator", experiment.name()),
                        model,
                        tolerance,
                        format!("the evaluator failed: {e}"),
                    ));
                }
                continue;
            }
        };
        results.push(match &stale {
            Some(stale) => CheckResult::failed(
                &format!("agreement/{}/generated-vs-evaluator", experiment.name()),
                model,
                GENERATED_TOLERANCE,
                stale.clone(),
            ),
            None => generated_agrees(model, generated, &trajectory, experiment),
        });
        results.push(reference_agrees(model, reference, &trajectory, experiment));
    }
    results
}
