//! The names a run takes, resolved in one place for every front end: the
//! setpoint's components, the initial state's, the steered wheels'. A robot
//! with one mobility velocity (a car, a tricycle) also takes `v`, its
//! forward speed, wherever its mobility velocity is named (cli.md).

use model_dsl::dynamics::AngleKind;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::PiConfig;
use model_dsl::Derivation;
use std::collections::BTreeMap;

use crate::Error;

/// The name of a robot's forward speed.
pub const SPEED: &str = "v";

/// Whether `v` names the forward speed of `runtime`'s reference point: a
/// robot with one mobility velocity not itself called `v` (a car's is
/// `eta_1`, in the basis that stays finite at every steering angle).
pub fn takes_speed(runtime: &Runtime) -> bool {
    speed_of(runtime.eta())
}

/// [`takes_speed`] of a robot whose mobility velocities are `eta`.
pub fn speed_of(eta: &[String]) -> bool {
    eta.len() == 1 && eta[0] != SPEED
}

/// The mobility velocity `eta_1` of a robot with one ([`speed_of`]) that
/// moves its reference point forward at `speed`, at the point `values`
/// (its parameters and steering angles): `speed / s(beta)`, `s` the
/// forward row of `Sigma(beta)` (conventions.md). An error where `s` is 0
/// and the speed does not determine the motion.
pub fn eta_of_speed(
    derivation: &Derivation,
    values: &BTreeMap<String, f64>,
    speed: f64,
) -> Result<f64, Error> {
    let s = derivation
        .sigma
        .matrix
        .get(0, 0)
        .eval(&|name| values.get(name).copied())
        .map_err(|e| Error::SpeedUndetermined {
            speed,
            reason: e.to_string(),
        })?;
    let eta = speed / s;
    match s != 0.0 && eta.is_finite() {
        true => Ok(eta),
        false => Err(Error::SpeedUndetermined {
            speed,
            reason: format!("the forward row of Sigma is {s} at these steering angles"),
        }),
    }
}

/// The names a setpoint of `runtime` takes: the mobility velocities (and
/// `v` where [`takes_speed`]) for `loop = body`, the actuated wheels for
/// `loop = wheels`; an error for a model without a `controller` block.
pub fn setpoint_names(runtime: &Runtime) -> Result<Vec<String>, Error> {
    let controller = controller(runtime)?;
    Ok(match controller.loop_kind {
        LoopKind::Body => {
            let mut names = runtime.eta().to_vec();
            if takes_speed(runtime) {
                names.push(SPEED.into());
            }
            names
        }
        LoopKind::Wheels => runtime.wheels().to_vec(),
    })
}

/// The names an initial state of `runtime` takes: `x, y, phi`, the
/// mobility velocities (and `v` where [`takes_speed`]), the rim speeds
/// `v_<wheel>`, then the steered and castor wheels' angles `beta_<wheel>`.
pub fn initial_names(runtime: &Runtime) -> Vec<String> {
    let mut known: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    known.extend(runtime.eta().iter().cloned());
    if takes_speed(runtime) {
        known.push(SPEED.into());
    }
    known.extend(rim_names(runtime));
    known.extend(runtime.dynamics.angles.iter().cloned());
    known
}

/// The rim speeds' names `v_<wheel>`, in the actuated wheels' order.
pub fn rim_names(runtime: &Runtime) -> Vec<String> {
    runtime.wheels().iter().map(|w| format!("v_{w}")).collect()
}

/// The independent steered wheels of `runtime`, which steering names.
pub fn steered_wheels(runtime: &Runtime) -> Vec<String> {
    let d = &runtime.dynamics;
    d.angles
        .iter()
        .zip(&d.angle_kinds)
        .filter(|(_, k)| **k == AngleKind::Steered)
        .map(|(b, _)| wheel_of(b).to_string())
        .collect()
}

/// The wheel whose angle `beta_<wheel>` is.
pub fn wheel_of(beta: &str) -> &str {
    beta.strip_prefix("beta_").unwrap_or(beta)
}

/// The model's internal loop, or the error of a model without one.
pub fn controller(runtime: &Runtime) -> Result<PiConfig, Error> {
    runtime
        .controller
        .clone()
        .ok_or_else(|| Error::NoController {
            robot: runtime.derivation.robot.clone(),
        })
}
