//! The dataset's error: a message for the user, already rendered.

use std::fmt;

/// Why a dataset could not be made: lower case, quoting the input at fault
/// and, where the spec file is to blame, its `path:line:column`. Several
/// mistakes of one spec are one error of several lines.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Error {
    message: String,
}

impl Error {
    pub fn new(message: impl Into<String>) -> Error {
        Error {
            message: message.into(),
        }
    }

    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

impl From<String> for Error {
    fn from(message: String) -> Error {
        Error::new(message)
    }
}

impl From<chassis_runtime::Error> for Error {
    fn from(e: chassis_runtime::Error) -> Error {
        Error::new(format!("error: {e}"))
    }
}
