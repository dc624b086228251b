//! The simulator's error: a bad configuration, input or plant, reported
//! before or while stepping instead of a panic.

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
