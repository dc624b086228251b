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
        Field::Delta => "--delta",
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
        Error::NotSteered {
            field: field @ (Field::Initial | Field::Values),
            wheel,
            ..
        } => format!("error: `{} delta_{wheel}=..`: {e}", flag(*field)),
        Error::NotSteered { field, wheel, .. } | Error::Coordinated { field, wheel, .. } => {
            format!("error: `{} {wheel}=..`: {e}", flag(*field))
        }
        Error::Castor { field, wheel } => format!(
            "error: `{} {wheel}=..`: wheel `{wheel}` is a castor, whose angle follows the motion; only steered wheels take `{}`",
            flag(*field),
            flag(*field)
        ),
        Error::BothForms {
            field: Field::Delta,
            wheel,
        } => format!(
            "error: `--steer {wheel}=..` and `--delta {wheel}=..` both steer wheel `{wheel}`; give one of the two"
        ),
        Error::BothForms { field, wheel } => format!(
            "error: `{} beta_{wheel}=..,delta_{wheel}=..`: {e}",
            flag(*field)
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

/// An error of `chassis identify` in the command line's words: a value at
/// fault names `--fit`, `--weights` or `--outputs`.
pub fn identify_message(e: &chassis_identify::Error) -> String {
    use chassis_identify::Error as E;
    match e {
        E::Runtime(e) => message(e),
        E::UnknownName { name, .. } | E::FittedTwice { name } => {
            format!("error: `--fit {name}`: {e}")
        }
        E::Bounds { name, lower, upper } => format!(
            "error: `--fit {name}={lower}..{upper}`: the lower bound is above the upper bound"
        ),
        E::GuessOutside {
            name,
            guess,
            lower,
            upper,
        } => format!(
            "error: `--fit {name}={lower}..{upper}@{guess}`: the start is outside the bounds"
        ),
        E::Weight { column, .. } => format!("error: `--weights {column}=..`: {e}"),
        E::MissingOutput { column, .. } => format!("error: `--outputs {column}`: {e}"),
        _ => format!("error: {e}"),
    }
}

/// The importer's error in the command line's words: the flag that gave
/// the name at fault, where a flag did.
pub fn import_message(e: &chassis_import::Error) -> String {
    use chassis_import::ErrorKind;
    match &*e.kind {
        ErrorKind::UnknownSwedish { wheel, .. } => format!("error: `--swedish {wheel}=..`: {e}"),
        ErrorKind::NoBase {
            asked: Some(base), ..
        } => format!("error: `--base {base}`: {e}"),
        ErrorKind::NoBase { asked: None, .. } => format!("error: {e}; give it with `--base LINK`"),
        _ => format!("error: {e}"),
    }
}
