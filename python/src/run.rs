//! A [`Run`] from keyword arguments, as `chassis simulate` makes one from
//! its flags (`cli/src/simulate.rs`, `plan`): the same inputs, the same
//! defaults, the same exclusions, worded with the keywords.

use crate::errors::input_error;
use chassis_runtime::model_dsl::sim::Integrator;
use chassis_runtime::{Input, Knots, Named, Run};
use pyo3::prelude::*;

/// A keyword argument at fault and why, for `InputError` ([`Bad::to_py`]).
#[derive(Debug)]
pub struct Bad {
    pub argument: &'static str,
    pub message: String,
}

impl Bad {
    fn new(argument: &'static str, message: &str) -> Bad {
        Bad {
            argument,
            message: message.to_string(),
        }
    }

    pub fn to_py(&self, py: Python<'_>) -> PyErr {
        input_error(py, self.argument, &self.message)
    }
}

/// What drives a run, as given: at most one of them, or none for an open
/// loop at 0 N.
pub struct Drive {
    pub forces: Option<Vec<(String, Knots)>>,
    pub setpoint: Option<Named>,
    pub schedule: Option<Vec<(f64, Named)>>,
}

/// The settings every run of a call shares.
#[derive(Clone, Copy)]
pub struct Args {
    duration: f64,
    dt: f64,
    integrator: Integrator,
}

impl Args {
    /// `integrator` is `"dopri"` (tolerances `rtol`, `atol`) or `"rk4"`
    /// (step `step`, default `dt`), as `--integrator`.
    pub fn new(
        py: Python<'_>,
        duration: f64,
        dt: f64,
        integrator: &str,
        step: Option<f64>,
        rtol: f64,
        atol: f64,
    ) -> PyResult<Args> {
        let integrator = match integrator {
            "rk4" => Integrator::Rk4 {
                step: step.unwrap_or(dt),
            },
            "dopri" => Integrator::DormandPrince { rtol, atol },
            other => {
                return Err(input_error(
                    py,
                    "integrator",
                    &format!("`{other}` is not an integrator; expected `dopri` or `rk4`"),
                ))
            }
        };
        Ok(Args {
            duration,
            dt,
            integrator,
        })
    }

    /// The run these settings make with `drive`; `kinematic` runs the ideal
    /// kinematic model at a constant setpoint, without friction.
    pub fn run(
        &self,
        drive: Drive,
        initial: Named,
        friction: bool,
        kinematic: bool,
        steering: Steering,
    ) -> Result<Run, Bad> {
        let closed = drive.setpoint.is_some() || drive.schedule.is_some();
        if drive.forces.is_some() && closed {
            return Err(Bad::new(
                "forces",
                "`forces` and `setpoint` exclude each other: open loop or closed loop",
            ));
        }
        if kinematic && drive.forces.is_some() {
            return Err(Bad::new(
                "kinematic",
                "`kinematic=True` is driven by `setpoint`, not by `forces`",
            ));
        }
        let input = match (kinematic, drive) {
            (
                true,
                Drive {
                    setpoint: Some(s), ..
                },
            ) => Input::Kinematic(s),
            (
                true,
                Drive {
                    schedule: Some(_), ..
                },
            ) => {
                return Err(Bad::new(
                    "setpoint",
                    "`kinematic=True` takes one constant setpoint, not knots",
                ))
            }
            (true, _) => {
                return Err(Bad::new(
                    "setpoint",
                    "`kinematic=True` needs a setpoint such as `{\"v\": .., \"omega\": ..}`",
                ))
            }
            (
                false,
                Drive {
                    setpoint: Some(s), ..
                },
            ) => Input::Setpoint(s),
            (
                false,
                Drive {
                    schedule: Some(k), ..
                },
            ) => Input::Schedule(k),
            (false, Drive { forces, .. }) => Input::Forces(forces.unwrap_or_default()),
        };
        Ok(Run {
            duration: self.duration,
            dt: self.dt,
            integrator: self.integrator,
            input,
            initial,
            friction: friction && !kinematic,
            steer: steering.steer,
            delta: steering.delta,
        })
    }
}

/// Steered wheels' knots: `steer` in Campion's `beta`, `delta` from
/// straight ahead (cli.md's `--steer` and `--delta`).
pub struct Steering {
    pub steer: Vec<(String, Knots)>,
    pub delta: Vec<(String, Knots)>,
}
