//! The runtime's errors: typed values that name what is at fault, worded
//! for any caller. A front end says which of its inputs a [`Field`] is (a
//! flag, a spec key, a keyword argument) and renders the rest.

use std::fmt;
use std::path::PathBuf;

/// Which input of a run an [`Error`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// Simulated seconds.
    Duration,
    /// The output sample interval.
    Dt,
    /// RK4's step.
    Step,
    /// Named values replacing the model's (parameters, `block.key`).
    Values,
    /// The internal loop's setpoint.
    Setpoint,
    /// The initial state.
    Initial,
    /// Open-loop traction forces.
    Force,
    /// Steering angles as `beta_<wheel>`.
    Steer,
    /// Steering angles from straight ahead, `delta_<wheel>`.
    Delta,
}

/// Why a run could not be made, or could not finish.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The model's text: each mistake with its line and column, in the
    /// source called `origin` (a path, or a name the caller chose).
    Model {
        origin: String,
        error: model_dsl::Error,
    },
    /// A file that cannot be read, created or written.
    Io {
        path: PathBuf,
        doing: &'static str,
        message: String,
    },
    /// A setting out of its range.
    Setting { field: Field, value: f64 },
    /// A name the robot does not have among the `what` that `field` takes.
    Unknown {
        field: Field,
        name: String,
        what: &'static str,
        known: Vec<String>,
    },
    /// A named value (`Field::Values`) that is not one of the model's.
    UnknownValue {
        name: String,
        robot: String,
        known: Vec<String>,
    },
    /// An actuated wheel named twice.
    Twice { field: Field, wheel: String },
    /// Knot times that do not increase.
    KnotOrder {
        field: Field,
        name: String,
        before: f64,
        after: f64,
    },
    /// Steering (or, in `field`, a `delta_<wheel>`) for a wheel that is not
    /// one of `steered`: the independent steered wheels for steering, every
    /// steered wheel for a `delta_` value.
    NotSteered {
        field: Field,
        wheel: String,
        robot: String,
        steered: Vec<String>,
    },
    /// Steering for a coordinated wheel, which follows `leaders`.
    Coordinated {
        field: Field,
        wheel: String,
        leaders: Vec<String>,
    },
    /// Steering for a castor, whose angle follows the motion.
    Castor { field: Field, wheel: String },
    /// A steered wheel's angle given both as `beta_<wheel>` and as
    /// `delta_<wheel>` (in `field`; `Field::Delta` for `steer` and `delta`).
    BothForms { field: Field, wheel: String },
    /// A setpoint for a robot without a `controller` block.
    NoController { robot: String },
    /// The forward speed `v` given with another setpoint name.
    SpeedWithOthers { name: String, eta: Vec<String> },
    /// The forward speed `v` as the setpoint of a wheel loop.
    SpeedNeedsBodyLoop { robot: String },
    /// A forward speed at a point where it does not determine the motion.
    SpeedUndetermined { speed: f64, reason: String },
    /// The initial velocity given in more than one form.
    InitialForms { speed: bool },
    /// A setpoint whose steady state needs more traction than the force
    /// limit gives.
    Unreachable {
        wheel: String,
        needed: f64,
        limit: f64,
    },
    /// The simulation could not finish.
    Simulation(model_dsl::sim::SimError),
    /// A name of a derivation's point (`report::point`) that is not a
    /// parameter, pose coordinate, steering angle or, where `inputs`, one
    /// of the caller's inputs.
    UnknownPoint {
        name: String,
        robot: String,
        known: Vec<String>,
        inputs: bool,
    },
    /// A derivation's point giving both the forward speed `v` and the
    /// mobility velocity `eta` it sets.
    SpeedOrEta { eta: String },
    /// Values (`what`: the parameters, the derived matrices) that cannot
    /// be evaluated at a point.
    Evaluate { what: &'static str, reason: String },
}

impl Error {
    pub(crate) fn model(origin: &str, error: model_dsl::Error) -> Error {
        Error::Model {
            origin: origin.to_string(),
            error,
        }
    }
}

impl Field {
    /// The input as a person would name it.
    pub fn describe(self) -> &'static str {
        match self {
            Field::Duration => "the duration",
            Field::Dt => "the sample interval",
            Field::Step => "the RK4 step",
            Field::Values => "the values",
            Field::Setpoint => "the setpoint",
            Field::Initial => "the initial state",
            Field::Force => "the forces",
            Field::Steer => "the steering",
            Field::Delta => "the steering from straight ahead",
        }
    }

    /// What a [`Error::Setting`] of this field must be.
    pub fn range(self) -> &'static str {
        match self {
            Field::Duration => "a number of seconds >= 0",
            _ => "a number of seconds > 0",
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Model { origin, error } => f.write_str(&error.render(origin)),
            Error::Io {
                path,
                doing,
                message,
            } => write!(f, "cannot {doing} `{}`: {message}", path.display()),
            Error::Setting { field, value } => write!(
                f,
                "{} must be {}, not {value}",
                field.describe(),
                field.range()
            ),
            Error::Unknown {
                name, what, known, ..
            } => write!(
                f,
                "`{name}` is not {} {what} of this robot; expected one of {}",
                article(what),
                quoted(known)
            ),
            Error::UnknownValue { name, robot, known } => write!(
                f,
                "`{name}` is not a value of `{robot}`; its values are {}",
                quoted(known)
            ),
            Error::Twice { field, wheel } => {
                write!(f, "{} name wheel `{wheel}` twice", field.describe())
            }
            Error::KnotOrder {
                name,
                before,
                after,
                ..
            } => write!(
                f,
                "`{name}`: knot times must increase ({after} after {before})"
            ),
            Error::NotSteered {
                field,
                wheel,
                robot,
                steered,
            } => write!(
                f,
                "`{wheel}` is not a steered wheel of `{robot}`; its {}steered wheels: {}",
                match field {
                    Field::Steer | Field::Delta => "independent ",
                    _ => "",
                },
                if steered.is_empty() {
                    "none".to_string()
                } else {
                    quoted(steered)
                }
            ),
            Error::Coordinated {
                wheel, leaders, ..
            } => write!(
                f,
                "wheel `{wheel}` is coordinated: it follows {} through the coordination condition; steer {} instead",
                quoted(leaders),
                quoted(leaders)
            ),
            Error::Castor { wheel, .. } => write!(
                f,
                "wheel `{wheel}` is a castor, whose angle follows the motion; only steered wheels are steered"
            ),
            Error::BothForms { wheel, .. } => write!(
                f,
                "wheel `{wheel}`'s steering is given both as `beta_{wheel}` and as `delta_{wheel}` (from straight ahead); give one of the two"
            ),
            Error::NoController { robot } => write!(
                f,
                "a setpoint needs the model's internal loop, but `{robot}` has no `controller` block"
            ),
            Error::SpeedWithOthers { name, eta } => write!(
                f,
                "`{name}` is not a mobility velocity of this robot; with its forward speed `v` it takes nothing else (its one mobility velocity is {})",
                quoted(eta)
            ),
            Error::SpeedNeedsBodyLoop { robot } => write!(
                f,
                "the forward speed `v` is a setpoint of a body loop; `{robot}` has `loop = wheels`"
            ),
            Error::SpeedUndetermined { speed, reason } => write!(
                f,
                "the forward speed `v = {speed}` does not determine the motion here: {reason}"
            ),
            Error::InitialForms { speed: true } => f.write_str(
                "give the initial velocity as the forward speed `v`, a mobility velocity or rim speeds, one of them",
            ),
            Error::InitialForms { speed: false } => f.write_str(
                "give the initial velocities either as mobility velocities or as rim speeds, not both",
            ),
            Error::Unreachable {
                wheel,
                needed,
                limit,
            } => write!(
                f,
                "the setpoint cannot be held: in steady state wheel `{wheel}` needs {needed:.4} N against friction, above `force_limit = {limit}`"
            ),
            Error::Simulation(e) => f.write_str(&e.message),
            Error::UnknownPoint {
                name,
                robot,
                known,
                inputs,
            } => write!(
                f,
                "`{name}` is not a parameter, pose coordinate{} or steering angle of `{robot}`; known names: {}",
                if *inputs { ", input" } else { "" },
                quoted(known)
            ),
            Error::SpeedOrEta { eta } => write!(
                f,
                "give the robot's velocity as its forward speed `v` or as `{eta}`, one of them"
            ),
            Error::Evaluate { what, reason } => write!(f, "cannot evaluate {what}: {reason}"),
        }
    }
}

impl std::error::Error for Error {}

impl From<model_dsl::sim::SimError> for Error {
    fn from(e: model_dsl::sim::SimError) -> Error {
        Error::Simulation(e)
    }
}

/// `` `a`, `b`, `c` ``.
pub fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `an` before a vowel, else `a`.
fn article(noun: &str) -> &'static str {
    if noun.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    }
}
