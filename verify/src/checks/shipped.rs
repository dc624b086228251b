//! The checked-in generated `step` of every shipped model with dynamics,
//! raced against the evaluator along two runs that go where the paper's
//! experiments do not, 2 s from rest each, RK4 at [`DT`]:
//!
//! - `forces`: constant traction, alternately `1.5 F_s` and `-0.5 F_s` on
//!   the actuated wheels, so that some wheels slide from the start and
//!   others are held until the coupling breaks them away;
//! - `setpoint`: the model's own PI loop at setpoints of `1.5` (m/s or
//!   rad/s) of alternating sign, far enough to saturate, and for
//!   `loop = wheels` to slide along the force limit.
//!
//! A steered robot (the car, the tricycle) steers its independent wheel
//! through both runs, from straight ahead (`beta = pi/2 - alpha`,
//! conventions.md) into a left turn, held, across to the right and back
//! ([`STEER`]), the profile given to the evaluator as knots and to the
//! generated step as its `Steering` at each step's start and end; the
//! comparison then covers every angle state too, coordinated ones included
//! (conventions.md, "Dynamics of steered and castor robots").
//!
//! A check applies only to the model its module was emitted from: the
//! source must emit the checked-in file byte for byte, so a perturbed or
//! user-edited model is not compared with code generated from another.

use super::agreement::{compare_along, Names, Observed, DT, GENERATED_TOLERANCE};
use super::CheckResult;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{
    simulate, Angles, Drive, InitialState, Integrator, Scenario, SimConfig, Trajectory,
};
use std::collections::BTreeMap;

/// Simulated seconds of each run.
const DURATION: f64 = 2.0;

/// A steered robot's independent angle in both runs, as offsets `(t, beta -
/// straight)` [s, rad] from straight ahead, linear between the knots (all on
/// step ends): 0.4 rad (23 degrees) to the left, held, 0.3 rad to the right,
/// straight again.
pub const STEER: [(f64, f64); 5] = [(0.0, 0.0), (0.5, 0.4), (1.0, 0.4), (1.5, -0.3), (2.0, 0.0)];

/// The independent angle at `t` of [`STEER`] from `straight`.
fn steer(straight: f64, t: f64) -> f64 {
    let i = STEER
        .windows(2)
        .position(|k| t <= k[1].0)
        .unwrap_or(STEER.len() - 2);
    let ((t0, b0), (t1, b1)) = (STEER[i], STEER[i + 1]);
    straight + b0 + (b1 - b0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
}

/// The angle `pi/2 - alpha` that puts the wheel of the angle state `angle`
/// (`beta_<wheel>`) of the model in `source` straight ahead.
fn straight_ahead(source: &str, angle: &str) -> Result<f64, String> {
    let model = model_dsl::parse_str(source).map_err(|e| e.render("model"))?;
    let values = model
        .values(&BTreeMap::new())
        .map_err(|e| format!("the parameters do not evaluate: {e}"))?;
    let wheel = model
        .wheels
        .iter()
        .find(|w| format!("beta_{}", w.name) == angle)
        .ok_or_else(|| format!("the model has no wheel for `{angle}`"))?;
    let alpha = wheel
        .alpha
        .eval(&|name| values.get(name).copied())
        .map_err(|e| format!("`alpha` of `{}` does not evaluate: {e:?}", wheel.name))?;
    Ok(std::f64::consts::FRAC_PI_2 - alpha)
}

/// The two runs.
#[derive(Clone, Copy, Debug)]
enum Run {
    Forces,
    Setpoint,
}

impl Run {
    fn name(self) -> &'static str {
        match self {
            Run::Forces => "forces",
            Run::Setpoint => "setpoint",
        }
    }

    /// Wheel `i`'s constant force in the `forces` run.
    fn force(runtime: &Runtime, i: usize) -> f64 {
        let f_s = runtime.friction.as_ref().map_or(1.0, |laws| laws[i].f_s());
        if i.is_multiple_of(2) {
            1.5 * f_s
        } else {
            -0.5 * f_s
        }
    }

    /// Channel `c`'s setpoint in the `setpoint` run.
    fn setpoint(c: usize) -> f64 {
        if c.is_multiple_of(2) {
            1.5
        } else {
            -1.5
        }
    }

    /// The evaluator's run on `runtime` with the steering `angles`.
    fn trajectory(self, runtime: &Runtime, angles: Angles) -> Result<Trajectory, String> {
        let wheels = runtime.dynamics.wheels.len();
        let drive = match self {
            Run::Forces => Drive::OpenLoop(
                (0..wheels)
                    .map(|i| vec![(0.0, Run::force(runtime, i))])
                    .collect(),
            ),
            Run::Setpoint => {
                let controller = runtime
                    .controller
                    .clone()
                    .ok_or("the model has no `controller` block")?;
                let channels = match controller.loop_kind {
                    LoopKind::Body => runtime.dynamics.eta.len(),
                    LoopKind::Wheels => wheels,
                };
                Drive::ClosedLoop {
                    setpoint: (0..channels).map(Run::setpoint).collect(),
                    controller,
                }
            }
        };
        let scenario = Scenario {
            drive,
            friction: runtime.friction.clone(),
            initial: InitialState::default(),
            angles,
        };
        let config = SimConfig {
            duration: DURATION,
            dt: DT,
            integrator: Integrator::Rk4 { step: DT },
            locate_events: true,
        };
        simulate(&runtime.plant, &scenario, &config).map_err(|e| e.message)
    }
}

/// Whether `source` is the model `models/<stem>.chassis` that emitted
/// `checked_in` (the robot's name first, then the whole emission).
pub(crate) fn emitted_from(source: &str, robot: &str, stem: &str, checked_in: &str) -> bool {
    if !checked_in.contains(&format!("from the model `{robot}`;")) {
        return false;
    }
    let options = codegen::Options {
        command: codegen::golden::command_for(stem),
        ..codegen::Options::default()
    };
    codegen::generate_source(source, &options).is_ok_and(|text| text == checked_in)
}

macro_rules! shipped {
    (
        unsteered { $($stem:literal => $module:ident),* $(,)? }
        steered { $($steered_stem:literal => $steered:ident),* $(,)? }
    ) => {
        /// `agreement/shipped-<run>/generated-vs-evaluator` for the runs of
        /// the module docs, when `source` (the model behind `runtime`) is a
        /// shipped model whose generated module is checked in; none for any
        /// other model.
        pub fn shipped_step_agreement(source: &str, runtime: &Runtime) -> Vec<CheckResult> {
            let robot = runtime.derivation.robot.as_str();
            $(
                let checked_in = include_str!(concat!("../../../generated/src/", $stem, ".rs"));
                if emitted_from(source, robot, $stem, checked_in) {
                    use generated::$module as module;
                    let names = Names {
                        eta: &module::ETA_NAMES,
                        wheels: &module::ACTUATED_WHEELS,
                        angles: &module::ANGLE_NAMES,
                    };
                    let what = concat!("generated::", stringify!($module), "::step");
                    return [Run::Forces, Run::Setpoint]
                        .into_iter()
                        .map(|run| {
                            let check = format!("agreement/shipped-{}/generated-vs-evaluator", run.name());
                            let trajectory = match run.trajectory(runtime, Angles::default()) {
                                Ok(t) => t,
                                Err(e) => return CheckResult::failed(&check, robot, GENERATED_TOLERANCE, e),
                            };
                            let input = match run {
                                Run::Forces => {
                                    let f = std::array::from_fn(|i| Run::force(runtime, i));
                                    module::Input::Forces { start: f, end: f }
                                }
                                Run::Setpoint => module::Input::Setpoint(std::array::from_fn(Run::setpoint)),
                            };
                            let p = module::Params::default();
                            let mut s = module::initial_state(&p, [0.0; 3], [0.0; module::K], &input);
                            compare_along((&check, robot), GENERATED_TOLERANCE, &trajectory, (what, &names), |t0, t1| {
                                module::step(&p, &mut s, &input, t1 - t0).map_err(|e| e.to_string())?;
                                Ok(Observed::of(&s))
                            })
                        })
                        .collect();
                }
            )*
            $(
                let checked_in = include_str!(concat!("../../../generated/src/", $steered_stem, ".rs"));
                if emitted_from(source, robot, $steered_stem, checked_in) {
                    use generated::$steered as module;
                    let names = Names {
                        eta: &module::ETA_NAMES,
                        wheels: &module::ACTUATED_WHEELS,
                        angles: &module::ANGLE_NAMES,
                    };
                    let what = concat!("generated::", stringify!($steered), "::step");
                    let straight: Result<[f64; module::NS], String> = module::STEERING
                        .iter()
                        .map(|angle| straight_ahead(source, angle))
                        .collect::<Result<Vec<f64>, String>>()
                        .map(|v| std::array::from_fn(|i| v[i]));
                    let angles = straight.clone().map(|straight| Angles {
                        initial: Vec::new(),
                        steering: module::ANGLE_NAMES
                            .iter()
                            .map(|name| match module::STEERING.iter().position(|s| s == name) {
                                Some(j) => STEER.iter().map(|&(t, _)| (t, steer(straight[j], t))).collect(),
                                None => Vec::new(),
                            })
                            .collect(),
                    });
                    return [Run::Forces, Run::Setpoint]
                        .into_iter()
                        .map(|run| {
                            let check = format!("agreement/shipped-{}/generated-vs-evaluator", run.name());
                            let (straight, angles) = match (&straight, &angles) {
                                (Ok(s), Ok(a)) => (*s, a.clone()),
                                (Err(e), _) | (_, Err(e)) => {
                                    return CheckResult::failed(&check, robot, GENERATED_TOLERANCE, e.clone())
                                }
                            };
                            let trajectory = match run.trajectory(runtime, angles) {
                                Ok(t) => t,
                                Err(e) => return CheckResult::failed(&check, robot, GENERATED_TOLERANCE, e),
                            };
                            let steering = |t0: f64, t1: f64| module::Steering {
                                start: std::array::from_fn(|j| steer(straight[j], t0)),
                                end: std::array::from_fn(|j| steer(straight[j], t1)),
                            };
                            let input = |t0: f64, t1: f64| match run {
                                Run::Forces => {
                                    let f = std::array::from_fn(|i| Run::force(runtime, i));
                                    module::Input::Forces { start: f, end: f, steering: steering(t0, t1) }
                                }
                                Run::Setpoint => module::Input::Setpoint {
                                    setpoint: std::array::from_fn(Run::setpoint),
                                    steering: steering(t0, t1),
                                },
                            };
                            let p = module::Params::default();
                            let mut s = module::initial_state(&p, [0.0; 3], [0.0; module::K], &input(0.0, DT));
                            compare_along((&check, robot), GENERATED_TOLERANCE, &trajectory, (what, &names), |t0, t1| {
                                module::step(&p, &mut s, &input(t0, t1), t1 - t0).map_err(|e| e.to_string())?;
                                Ok(Observed::of(&s))
                            })
                        })
                        .collect();
                }
            )*
            Vec::new()
        }
    };
}

shipped! {
    unsteered {
        "paper_diff_drive" => paper_diff_drive,
        "paper_diff_drive_castor" => paper_diff_drive_castor,
        "omni3" => omni3,
        "mecanum4" => mecanum4,
    }
    steered {
        "car" => car,
        "tricycle" => tricycle,
    }
}
