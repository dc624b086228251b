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
//! A check applies only to the model its module was emitted from: the
//! source must emit the checked-in file byte for byte, so a perturbed or
//! user-edited model is not compared with code generated from another.

use super::agreement::{compare_along, Names, Observed, DT, GENERATED_TOLERANCE};
use super::CheckResult;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::{simulate, Drive, InitialState, Integrator, Scenario, SimConfig, Trajectory};

/// Simulated seconds of each run.
const DURATION: f64 = 2.0;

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

    /// The evaluator's run on `runtime`.
    fn trajectory(self, runtime: &Runtime) -> Result<Trajectory, String> {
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
            angles: Default::default(),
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
    ($($stem:literal => $module:ident),* $(,)?) => {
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
                    };
                    let what = concat!("generated::", stringify!($module), "::step");
                    return [Run::Forces, Run::Setpoint]
                        .into_iter()
                        .map(|run| {
                            let check = format!("agreement/shipped-{}/generated-vs-evaluator", run.name());
                            let trajectory = match run.trajectory(runtime) {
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
                                Ok(Observed {
                                    pose: s.pose,
                                    eta: s.eta.to_vec(),
                                    wheel_angle: s.wheel_angle.to_vec(),
                                    stuck: s.stuck.to_vec(),
                                })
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
    "paper_diff_drive" => paper_diff_drive,
    "paper_diff_drive_castor" => paper_diff_drive_castor,
    "omni3" => omni3,
    "mecanum4" => mecanum4,
}
