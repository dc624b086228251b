//! The runtime's errors in the command line's words: each names the flag
//! that gave the value at fault (cli.md).

use chassis_runtime::{quoted, Error, Field};

/// The flag that gives `field`.
fn flag(field: Field) -> &'static str {
    match field {
        Field::Duration => "--duration",
        Field::Dt => "--dt",
        Field::Step => "--step",
        Field::Values => "--at",
        Field::Setpoint => "--setpoint",
        Field::Initial => "--initial",
        Field::Force => "--force",
        Field::Steer => "--steer",
    }
}

/// The message for stderr.
pub fn message(e: &Error) -> String {
    match e {
        Error::Model { .. } => e.to_string(),
        Error::Setting { field, value } => format!(
            "error: `{} {value}`: {} must be {}",
            flag(*field),
            field.describe(),
            field.range()
        ),
        Error::Unknown {
            field: Field::Force,
            name,
            known,
            ..
        } => format!(
            "error: `--force {name}=..`: the robot has no actuated wheel `{name}`; actuated wheels: {}",
            quoted(known)
        ),
        Error::Unknown { field, name, .. } | Error::KnotOrder { field, name, .. } => {
            format!("error: `{} {name}=..`: {e}", flag(*field))
        }
        Error::UnknownValue { name, .. } => format!("error: `--at {name}=..`: {e}"),
        Error::Twice { field, wheel } => {
            format!("error: `{}` names wheel `{wheel}` twice", flag(*field))
        }
        Error::NotSteered { wheel, .. } | Error::Coordinated { wheel, .. } => {
            format!("error: `--steer {wheel}=..`: {e}")
        }
        Error::Castor { wheel } => format!(
            "error: `--steer {wheel}=..`: wheel `{wheel}` is a castor, whose angle follows the motion; only steered wheels take `--steer`"
        ),
        Error::NoController { robot } => format!(
            "error: `--setpoint` needs the model's internal loop, but `{robot}` has no `controller` block"
        ),
        Error::SpeedWithOthers { name, .. } => format!("error: `--setpoint {name}=..`: {e}"),
        Error::SpeedNeedsBodyLoop { robot } => format!(
            "error: `--setpoint v=..`: the forward speed is a setpoint of a body loop; `{robot}` has `loop = wheels`"
        ),
        Error::SpeedUndetermined { .. } => format!("error: `--at v=..`: {e}"),
        Error::InitialForms { speed: true } => "error: `--initial`: give the velocity as the forward speed `v`, a mobility velocity or rim speeds, one of them".into(),
        Error::InitialForms { speed: false } => "error: `--initial`: give the velocities either as mobility velocities or as rim speeds, not both".into(),
        Error::UnknownPoint { name, .. } => format!("error: `--at {name}=..`: {e}"),
        Error::SpeedOrEta { .. } => format!("error: `--at`: {e}"),
        Error::Io { .. }
        | Error::Unreachable { .. }
        | Error::Simulation(_)
        | Error::Evaluate { .. } => {
            format!("error: {e}")
        }
    }
}
