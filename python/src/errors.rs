//! The runtime's typed errors as the package's exceptions (python.md):
//! `ModelError` with the model text's position, `InputError` naming the
//! keyword argument at fault, `SimulationError` for a run that cannot
//! finish.

use chassis_runtime::{Error, Field};
use pyo3::exceptions::{PyException, PyOSError};
use pyo3::prelude::*;

pyo3::create_exception!(
    _native,
    ModelError,
    PyException,
    "The model's text is wrong: `.line`, `.column`, `.message`, `.origin`."
);
pyo3::create_exception!(
    _native,
    InputError,
    PyException,
    "A bad keyword argument: `.argument` names it, `.message` says why."
);
pyo3::create_exception!(
    _native,
    SimulationError,
    PyException,
    "A run that cannot finish."
);

/// The keyword argument of `simulate` and `rollout` that a [`Field`] is.
pub fn keyword(field: Field) -> &'static str {
    match field {
        Field::Duration => "duration",
        Field::Dt => "dt",
        Field::Step => "step",
        Field::Values => "values",
        Field::Setpoint => "setpoint",
        Field::Initial => "initial",
        Field::Force => "forces",
        Field::Steer => "steer",
        Field::Delta => "delta",
    }
}

/// The keyword argument an input error is about; `None` for the errors of
/// the model text, of files and of the simulation itself.
pub fn argument(error: &Error) -> Option<&'static str> {
    Some(match error {
        Error::Setting { field, .. }
        | Error::Unknown { field, .. }
        | Error::Twice { field, .. }
        | Error::KnotOrder { field, .. } => keyword(*field),
        Error::UnknownValue { .. } => keyword(Field::Values),
        Error::NotSteered { field, .. }
        | Error::Coordinated { field, .. }
        | Error::Castor { field, .. }
        | Error::BothForms { field, .. } => keyword(*field),
        Error::NoController { .. }
        | Error::SpeedWithOthers { .. }
        | Error::SpeedNeedsBodyLoop { .. }
        | Error::SpeedUndetermined { .. }
        | Error::Unreachable { .. } => keyword(Field::Setpoint),
        Error::InitialForms { .. } => keyword(Field::Initial),
        Error::UnknownPoint { .. } | Error::SpeedOrEta { .. } | Error::Evaluate { .. } => "at",
        Error::Model { .. } | Error::Io { .. } | Error::Simulation(_) => return None,
    })
}

/// `InputError` for `argument`, its text `argument: message`.
pub fn input_error(py: Python<'_>, argument: &str, message: &str) -> PyErr {
    let err = InputError::new_err(format!("{argument}: {message}"));
    let value = err.value(py);
    // Setting an attribute on a fresh exception instance cannot fail.
    let _ = value.setattr("argument", argument);
    let _ = value.setattr("message", message);
    err
}

/// `ModelError` at the first mistake of `error` in the text called
/// `origin`; its text renders every mistake as `origin:line:column: error: ...`.
pub fn model_error(py: Python<'_>, origin: &str, error: &model_dsl::Error) -> PyErr {
    let first = error.first();
    let err = ModelError::new_err(error.render(origin));
    let value = err.value(py);
    let _ = value.setattr("line", first.line);
    let _ = value.setattr("column", first.column);
    let _ = value.setattr("message", first.message.as_str());
    let _ = value.setattr("origin", origin);
    err
}

/// The exception of a runtime error.
pub fn to_py(py: Python<'_>, error: &Error) -> PyErr {
    if let Some(argument) = argument(error) {
        return input_error(py, argument, &error.to_string());
    }
    match error {
        Error::Model { origin, error } => model_error(py, origin, error),
        Error::Io { .. } => PyOSError::new_err(error.to_string()),
        _ => SimulationError::new_err(error.to_string()),
    }
}
