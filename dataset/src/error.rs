//! The dataset's error: typed where a caller words it (a shard, the
//! threads, the output folder), otherwise a message already rendered.

use std::fmt;
use std::path::PathBuf;

/// Why a dataset could not be made. [`Error::Message`] is lower case,
/// quotes the input at fault and, where the spec file is to blame, its
/// `path:line:column`; several mistakes of one spec are one error of
/// several lines. The other variants name what a front end gave (the
/// command line words them with its flags).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// A rendered message.
    Message(String),
    /// A shard description (`I/N`, `auto`, `auto/N`) that cannot be read,
    /// and why.
    Shard { arg: String, problem: String },
    /// No worker thread asked for.
    NoThreads,
    /// The output folder holds parts of this run, and finishing it was not
    /// asked for.
    Started { out: PathBuf },
    /// The output folder holds something this run cannot write into: what,
    /// with the file at fault.
    Taken { what: String },
}

impl Error {
    pub fn new(message: impl Into<String>) -> Error {
        Error::Message(message.into())
    }

    pub(crate) fn shard(arg: &str, problem: impl Into<String>) -> Error {
        Error::Shard {
            arg: arg.to_string(),
            problem: problem.into(),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Message(m) => f.write_str(m),
            Error::Shard { arg, problem } => write!(f, "error: shard `{arg}`: {problem}"),
            Error::NoThreads => f.write_str("error: give at least one thread"),
            Error::Started { out } => write!(
                f,
                "error: `{}` already holds parts of this run; resume it to finish it, or choose another output folder",
                out.display()
            ),
            Error::Taken { what } => write!(f, "error: {what}; choose another output folder"),
        }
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
