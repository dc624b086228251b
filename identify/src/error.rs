//! What can go wrong before or during a fit: typed values naming the file,
//! the row and the column, or the value at fault, worded for any caller (the
//! command line adds its flags).

use chassis_runtime::quoted;
use std::fmt;
use std::path::PathBuf;

/// Why a fit could not be made.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The model, or a run of it, as the runtime words it.
    Runtime(chassis_runtime::Error),
    /// A data file that cannot be read or decoded.
    Read { path: PathBuf, message: String },
    /// A data file without the time column `t`.
    NoTime { path: PathBuf },
    /// A data file with fewer than two samples.
    TooShort { path: PathBuf, rows: usize },
    /// A header naming one column twice.
    Duplicate { path: PathBuf, column: String },
    /// A CSV row with another number of fields than the header.
    RowLength {
        path: PathBuf,
        row: usize,
        expected: usize,
        found: usize,
    },
    /// A cell that is not a number.
    NotNumber {
        path: PathBuf,
        row: usize,
        column: String,
        text: String,
    },
    /// A NaN, infinite or missing value.
    NotFinite {
        path: PathBuf,
        row: usize,
        column: String,
        value: f64,
    },
    /// Sample times that do not increase.
    TimeOrder {
        path: PathBuf,
        row: usize,
        before: f64,
        after: f64,
    },
    /// A column that is neither an input nor an output of the model.
    UnknownColumn {
        path: PathBuf,
        column: String,
        inputs: Vec<String>,
        outputs: Vec<String>,
    },
    /// An output the fit should match that a data file lacks, or that is
    /// one of its inputs.
    MissingOutput {
        path: PathBuf,
        column: String,
        input: bool,
    },
    /// A data file with no output to match.
    NoOutputs { path: PathBuf },
    /// No data file at all.
    NoData,
    /// Nothing to fit, or more values than measured samples.
    Unfittable { parameters: usize, residuals: usize },
    /// A fitted name the model does not have.
    UnknownName { name: String, known: Vec<String> },
    /// A value fitted twice.
    FittedTwice { name: String },
    /// Bounds with the lower above the upper.
    Bounds {
        name: String,
        lower: f64,
        upper: f64,
    },
    /// A start outside its bounds.
    GuessOutside {
        name: String,
        guess: f64,
        lower: f64,
        upper: f64,
    },
    /// A weight for a column that no data file's outputs hold, or a
    /// standard deviation that is not a positive number.
    Weight {
        column: String,
        sigma: f64,
        outputs: Vec<String>,
    },
    /// A multiple-shooting segment length that is not a positive number.
    Segment { seconds: f64 },
    /// The model cannot be run at the start, with the reason.
    Start { reason: String },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Runtime(e) => e.fmt(f),
            Error::Read { path, message } => {
                write!(f, "cannot read `{}`: {message}", path.display())
            }
            Error::NoTime { path } => write!(
                f,
                "`{}` has no time column `t`; a data file holds `t` and columns named as `chassis simulate` names them",
                path.display()
            ),
            Error::TooShort { path, rows } => write!(
                f,
                "`{}` has {rows} sample(s); a fit needs at least two",
                path.display()
            ),
            Error::Duplicate { path, column } => {
                write!(f, "`{}` names column `{column}` twice", path.display())
            }
            Error::RowLength {
                path,
                row,
                expected,
                found,
            } => write!(
                f,
                "`{}` row {row}: {found} values, but the header names {expected} columns",
                path.display()
            ),
            Error::NotNumber {
                path,
                row,
                column,
                text,
            } => write!(
                f,
                "`{}` row {row}, column `{column}`: `{text}` is not a number",
                path.display()
            ),
            Error::NotFinite {
                path,
                row,
                column,
                value,
            } => write!(
                f,
                "`{}` row {row}, column `{column}`: {value} is not a finite number",
                path.display()
            ),
            Error::TimeOrder {
                path,
                row,
                before,
                after,
            } => write!(
                f,
                "`{}` row {row}: `t` must increase ({after} after {before})",
                path.display()
            ),
            Error::UnknownColumn {
                path,
                column,
                inputs,
                outputs,
            } => write!(
                f,
                "`{}`: column `{column}` is neither an input nor an output of the model; inputs: {}; outputs: {}",
                path.display(),
                or_none(inputs),
                or_none(outputs)
            ),
            Error::MissingOutput {
                path,
                column,
                input: false,
            } => write!(
                f,
                "`{}` has no column `{column}` to match",
                path.display()
            ),
            Error::MissingOutput {
                path,
                column,
                input: true,
            } => write!(
                f,
                "`{}`: `{column}` is an input of this run, not an output to match",
                path.display()
            ),
            Error::NoOutputs { path } => write!(
                f,
                "`{}` has no output to match (none of `v`, `omega`, `v_<wheel>`, `x`, `y`, `phi`)",
                path.display()
            ),
            Error::NoData => f.write_str("no data file to fit"),
            Error::Unfittable {
                parameters: 0,
                ..
            } => f.write_str("no value to fit"),
            Error::Unfittable {
                parameters,
                residuals,
            } => write!(
                f,
                "{parameters} values to fit from {residuals} measured values; a fit needs more measurements than values"
            ),
            Error::UnknownName { name, known } => write!(
                f,
                "`{name}` is not a value of the model; it has {}",
                quoted(known)
            ),
            Error::FittedTwice { name } => write!(f, "`{name}` is fitted twice"),
            Error::Bounds { name, lower, upper } => write!(
                f,
                "`{name}`: the lower bound {lower} is above the upper bound {upper}"
            ),
            Error::GuessOutside {
                name,
                guess,
                lower,
                upper,
            } => write!(
                f,
                "`{name}`: the start {guess} is outside the bounds {lower}..{upper}"
            ),
            Error::Weight {
                column,
                sigma,
                outputs,
            } => match sigma.is_finite() && *sigma > 0.0 {
                true => write!(
                    f,
                    "`{column}` is not an output the fit matches; its outputs are {}",
                    quoted(outputs)
                ),
                false => write!(
                    f,
                    "`{column}`: the standard deviation must be a number > 0, not {sigma}"
                ),
            },
            Error::Segment { seconds } => write!(
                f,
                "a multiple-shooting segment must be a number of seconds > 0, not {seconds}"
            ),
            Error::Start { reason } => {
                write!(f, "the model cannot be run at the start: {reason}")
            }
        }
    }
}

fn or_none(names: &[String]) -> String {
    match names.is_empty() {
        true => "none".to_string(),
        false => quoted(names),
    }
}

impl std::error::Error for Error {}

impl From<chassis_runtime::Error> for Error {
    fn from(e: chassis_runtime::Error) -> Error {
        Error::Runtime(e)
    }
}
