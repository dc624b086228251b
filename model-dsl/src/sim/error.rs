//! The simulator's error: a bad configuration, input or plant, reported
//! before or while stepping instead of a panic.

use chassis_sim::FrictionError;
use std::fmt;

/// Why a simulation could not run, in the style of the model errors:
/// lower case, no trailing period, naming the offending value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SimError {
    pub message: String,
}

impl SimError {
    pub fn new(message: impl Into<String>) -> SimError {
        SimError {
            message: message.into(),
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for SimError {}

impl From<chassis_sim::Error> for SimError {
    fn from(e: chassis_sim::Error) -> SimError {
        SimError::new(e.to_string())
    }
}

impl From<FrictionError> for SimError {
    fn from(e: FrictionError) -> SimError {
        SimError::new(match e {
            FrictionError::Coefficient { name, value } => {
                format!("friction `{name}` is {value}; it must be a finite number >= 0")
            }
            FrictionError::StaticBelowKinetic { mu_s, mu_k } => format!(
                "friction `mu_s = {mu_s}` is below `mu_k = {mu_k}`; static friction must be at least kinetic friction"
            ),
        })
    }
}
