//! The names a run takes, resolved in one place for every front end: the
//! setpoint's components, the initial state's, the steered wheels'. A robot
//! with one mobility velocity (a car, a tricycle) also takes `v`, its
//! forward speed, wherever its mobility velocity is named (cli.md); a
//! steered wheel's angle is named `beta_<wheel>` or, from straight ahead,
//! `delta_<wheel>` (conventions.md, "steering from straight ahead").

use model_dsl::dynamics::AngleKind;
use model_dsl::model::LoopKind;
use model_dsl::runtime::Runtime;
use model_dsl::sim::PiConfig;
use model_dsl::Derivation;
use std::collections::BTreeMap;

use crate::run::Named;
use crate::{Error, Field};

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
/// `v_<wheel>`, the steered and castor wheels' angles `beta_<wheel>`, then
/// the steered wheels' `delta_<wheel>`.
pub fn initial_names(runtime: &Runtime) -> Vec<String> {
    let mut known: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    known.extend(runtime.eta().iter().cloned());
    if takes_speed(runtime) {
        known.push(SPEED.into());
    }
    known.extend(rim_names(runtime));
    known.extend(runtime.dynamics.angles.iter().cloned());
    known.extend(straight_ahead(runtime).iter().map(|(w, _)| delta_name(w)));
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

/// The name of a steered wheel's angle from straight ahead, `delta_<wheel>`.
pub fn delta_name(wheel: &str) -> String {
    format!("delta_{wheel}")
}

/// A steered wheel's angle from straight ahead, positive to the left:
/// `delta = beta - straight` wrapped to `(-pi, pi]`, `straight = pi/2 -
/// alpha` its `beta` straight ahead (conventions.md).
pub fn delta_of(beta: f64, straight: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let delta = beta - straight;
    match delta > -PI && delta <= PI {
        // Most angles are already in range: no rounding added to them.
        true => delta,
        false => {
            let wrapped = delta.rem_euclid(TAU);
            if wrapped > PI {
                wrapped - TAU
            } else {
                wrapped
            }
        }
    }
}

/// The steered wheels of `runtime`, independent and coordinated, each with
/// its `beta` straight ahead, in the angle states' order.
pub fn straight_ahead(runtime: &Runtime) -> Vec<(String, f64)> {
    runtime
        .dynamics
        .angles
        .iter()
        .zip(&runtime.straight_ahead)
        .filter_map(|(b, s)| s.map(|s| (wheel_of(b).to_string(), s)))
        .collect()
}

/// `given` with every `delta_<wheel>` of a wheel in `ahead` (its name and
/// its `beta` straight ahead, [`straight_ahead`]) replaced by its
/// `beta_<wheel> = straight + delta`; `field` is the input `given` is. A
/// `delta_` of another wheel of `robot` (a fixed wheel, a castor) is an
/// error, and so is a wheel given both ways.
pub fn betas_of_deltas(
    given: &Named,
    ahead: &[(String, f64)],
    field: Field,
    robot: &str,
) -> Result<Named, Error> {
    let mut betas = Named::new();
    for (name, &value) in given {
        let Some(wheel) = name.strip_prefix("delta_") else {
            betas.insert(name.clone(), value);
            continue;
        };
        let Some((_, straight)) = ahead.iter().find(|(w, _)| w == wheel) else {
            return Err(Error::NotSteered {
                field,
                wheel: wheel.to_string(),
                robot: robot.to_string(),
                steered: ahead.iter().map(|(w, _)| w.clone()).collect(),
            });
        };
        let beta = format!("beta_{wheel}");
        if given.contains_key(&beta) {
            return Err(Error::BothForms {
                field,
                wheel: wheel.to_string(),
            });
        }
        betas.insert(beta, straight + value);
    }
    Ok(betas)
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

#[cfg(test)]
mod tests {
    use super::delta_of;
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

    /// `delta` is counted from straight ahead and wrapped to `(-pi, pi]`:
    /// whole turns of `beta` give the same `delta`, `pi` stays `pi`.
    #[test]
    fn delta_is_the_angle_from_straight_ahead_wrapped_to_one_turn() {
        let straight = 2.0 * PI / 3.0;
        for delta in [-3.0, -0.3, 0.0, 0.3, 3.0] {
            assert_eq!(
                delta_of(straight + delta, straight),
                straight + delta - straight
            );
            for turns in [-2.0, -1.0, 1.0, 3.0] {
                let wrapped = delta_of(straight + delta + turns * TAU, straight);
                assert!(
                    (wrapped - delta).abs() < 1e-12,
                    "{delta} + {turns} turns: {wrapped}"
                );
            }
        }
        assert_eq!(delta_of(FRAC_PI_2 + PI, FRAC_PI_2), PI);
        assert!((delta_of(FRAC_PI_2 - PI, FRAC_PI_2) - PI).abs() < 1e-15);
        assert!((delta_of(FRAC_PI_2 - PI - 1e-9, FRAC_PI_2) - (PI - 1e-9)).abs() < 1e-12);
    }
}
