//! Why a step could not be taken.

use core::fmt;

/// A step that failed, with the time it failed at (s). The state is left
/// as it was before the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Error<F = f64> {
    /// The step size is not a positive finite number that advances the time.
    BadStep { dt: F, t: F },
    /// More than [`MAX_SWITCHES_AT_ONCE`](crate::MAX_SWITCHES_AT_ONCE) mode
    /// switches at one instant: the stick/slip and controller modes chatter.
    Chatter { t: F },
    /// More than [`MAX_SWITCHES`](crate::MAX_SWITCHES) mode switches in one
    /// run (ever closer events, Zeno-like).
    TooManySwitches { t: F },
    /// The state is no longer finite.
    NotFinite { t: F },
    /// An event function is not finite during an event search.
    EventNotFinite { t: F },
    /// Dormand-Prince's step size underflowed.
    StepUnderflow { t: F },
    /// A coordinated steered wheel's condition has no root near its angle
    /// (`angle`: its slot among the angle states): Newton's method did not
    /// converge.
    Coordination { angle: usize, t: F },
    /// A setpoint for a robot without a controller.
    NoController,
}

impl<F: fmt::Display> fmt::Display for Error<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::BadStep { dt, t } => write!(
                f,
                "the step dt = {dt} must be > 0 and advance the time t = {t} s"
            ),
            Error::Chatter { t } => write!(
                f,
                "the stick/slip and controller modes do not settle at t = {t} s (more than {} switches at one instant)",
                crate::MAX_SWITCHES_AT_ONCE
            ),
            Error::TooManySwitches { t } => write!(
                f,
                "more than {} mode switches by t = {t} s; the modes chatter",
                crate::MAX_SWITCHES
            ),
            Error::NotFinite { t } => write!(f, "the state is no longer finite at t = {t} s"),
            Error::EventNotFinite { t } => {
                write!(f, "an event function is not finite at t = {t} s")
            }
            Error::StepUnderflow { t } => write!(f, "the step size underflowed at t = {t} s"),
            Error::Coordination { angle, t } => write!(
                f,
                "the coordination condition of angle {angle} has no root near its angle at t = {t} s"
            ),
            Error::NoController => {
                write!(f, "a setpoint needs the robot's controller, and it has none")
            }

        }
    }
}
