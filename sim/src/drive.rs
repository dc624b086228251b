//! What drives the robot during a stretch of steps: the inputs given in
//! time (open-loop forces, steering) and the control that closes the loop.

use crate::real::Real;

/// The inputs given in time.
pub trait Inputs<F: Real, const NA: usize, const NB: usize> {
    /// Each actuated wheel's traction force in N at time `t` (s); read in
    /// open loop only.
    fn forces(&self, t: F) -> [F; NA];

    /// The steering rates (rad/s) of the independent steered wheels at `t`,
    /// in their slots of the angle states ([`Plant::angle_kinds`]), 0 in
    /// every other slot. Steering is a prescribed kinematic input.
    ///
    /// [`Plant::angle_kinds`]: crate::Plant::angle_kinds
    fn steering(&self, _t: F) -> [F; NB] {
        [F::ZERO; NB]
    }

    /// Whether the steering rates are 0 at every time these inputs cover;
    /// `false` where that is not known.
    fn steering_holds(&self) -> bool {
        false
    }

    /// `angles` with the independent steered wheels' angles where these
    /// inputs start them; the default leaves the state's.
    #[inline(always)]
    fn start_angles(&self, angles: [F; NB]) -> [F; NB] {
        angles
    }
}

/// Forces linear in time from `start` at `t = 0` to `end` at `t = duration`:
/// one step of a piecewise-linear input whose knots fall on step ends; no
/// steering.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ramp<F, const NA: usize> {
    pub start: [F; NA],
    pub end: [F; NA],
    pub duration: F,
}

impl<F: Real, const NA: usize> Ramp<F, NA> {
    #[inline(always)]
    fn at(&self, t: F) -> [F; NA] {
        let mut force = [F::ZERO; NA];
        for i in 0..NA {
            force[i] = self.start[i] + (self.end[i] - self.start[i]) * t / self.duration;
        }
        force
    }
}

impl<F: Real, const NA: usize, const NB: usize> Inputs<F, NA, NB> for Ramp<F, NA> {
    #[inline(always)]
    fn forces(&self, t: F) -> [F; NA] {
        self.at(t)
    }

    #[inline(always)]
    fn steering_holds(&self) -> bool {
        true
    }
}

/// A [`Ramp`] of the forces with the independent steering angles linear
/// over the step too: their rates are constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteeredRamp<F, const NA: usize, const NB: usize> {
    pub forces: Ramp<F, NA>,
    /// The steering rates in the independent steered wheels' slots.
    pub steering: [F; NB],
    /// The independent steered wheels' angles at the start, in their
    /// slots; `None` in every other slot.
    pub start: [Option<F>; NB],
}

impl<F: Real, const NA: usize, const NB: usize> Inputs<F, NA, NB> for SteeredRamp<F, NA, NB> {
    #[inline(always)]
    fn forces(&self, t: F) -> [F; NA] {
        self.forces.at(t)
    }

    #[inline(always)]
    fn steering(&self, _t: F) -> [F; NB] {
        self.steering
    }

    #[inline(always)]
    fn steering_holds(&self) -> bool {
        self.steering.iter().all(|rate| *rate == F::ZERO)
    }
    #[inline(always)]
    fn start_angles(&self, mut angles: [F; NB]) -> [F; NB] {
        for (angle, start) in angles.iter_mut().zip(self.start) {
            if let Some(start) = start {
                *angle = start;
            }
        }
        angles
    }
}

/// What closes the loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Control<F, const K: usize, const NC: usize> {
    /// Open loop: the inputs' traction forces; the integrators hold.
    Open,
    /// The internal PI loop tracking a constant setpoint: the mobility
    /// velocities `eta` for a body loop, the rim speeds (m/s) of the actuated
    /// wheels for a wheel loop.
    Setpoint([F; NC]),
    /// The body loop of a robot with one mobility velocity tracking the
    /// forward speed (m/s) of the reference point: the setpoint of `eta` is
    /// this speed converted through `Sigma` at each instant
    /// ([`Plant::forward_speed`](crate::Plant::forward_speed)).
    Speed(F),
    /// The ideal kinematic model: `eta` is these velocities, no forces, no
    /// friction.
    Kinematic([F; K]),
}

/// What drives the robot: the inputs given in time and the control.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Drive<S, F, const K: usize, const NC: usize> {
    pub inputs: S,
    pub control: Control<F, K, NC>,
}

/// One step's input of a robot without steered wheels, as a generated
/// `step` takes it (the generated `Input` is this type).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepInput<F, const NA: usize, const NC: usize> {
    /// Open loop: each actuated wheel's traction force in N at the step's
    /// start and at its end, linear in between (a piecewise-linear force
    /// whose knots fall on step boundaries is reproduced exactly). The
    /// integrators hold.
    Forces { start: [F; NA], end: [F; NA] },
    /// Closed loop: the PI loop tracks this constant setpoint (the mobility
    /// velocities `eta` for a body loop, the rim speeds in m/s for a wheel
    /// loop).
    Setpoint([F; NC]),
}

impl<F: Real, const NA: usize, const NC: usize> StepInput<F, NA, NC> {
    /// The drive over a step of `dt` seconds.
    #[inline(always)]
    pub fn drive<const K: usize>(&self, dt: F) -> Drive<Ramp<F, NA>, F, K, NC> {
        match *self {
            StepInput::Forces { start, end } => Drive {
                inputs: Ramp {
                    start,
                    end,
                    duration: dt,
                },
                control: Control::Open,
            },
            StepInput::Setpoint(w) => Drive {
                inputs: Ramp {
                    start: [F::ZERO; NA],
                    end: [F::ZERO; NA],
                    duration: dt,
                },
                control: Control::Setpoint(w),
            },
        }
    }
}

/// The independent steering angles (rad) at a step's start and end, linear
/// in between: steering is a prescribed input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steering<F, const NS: usize> {
    pub start: [F; NS],
    pub end: [F; NS],
}

/// One step's input of a robot with `NS` independent steered wheels, as a
/// generated `step` takes it: [`StepInput`] with the steering over the step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SteeredStepInput<F, const NA: usize, const NC: usize, const NS: usize> {
    /// Open loop: the traction forces (N) at the step's start and end,
    /// linear in between; the integrators hold.
    Forces {
        start: [F; NA],
        end: [F; NA],
        steering: Steering<F, NS>,
    },
    /// Closed loop: the PI loop tracks this constant setpoint.
    Setpoint {
        setpoint: [F; NC],
        steering: Steering<F, NS>,
    },
}

impl<F: Real, const NA: usize, const NC: usize, const NS: usize> SteeredStepInput<F, NA, NC, NS> {
    /// The steering over the step.
    #[inline(always)]
    pub fn steering(&self) -> Steering<F, NS> {
        match *self {
            SteeredStepInput::Forces { steering, .. } => steering,
            SteeredStepInput::Setpoint { steering, .. } => steering,
        }
    }

    /// The forces or the setpoint without the steering.
    #[inline(always)]
    pub fn unsteered(&self) -> StepInput<F, NA, NC> {
        match *self {
            SteeredStepInput::Forces { start, end, .. } => StepInput::Forces { start, end },
            SteeredStepInput::Setpoint { setpoint, .. } => StepInput::Setpoint(setpoint),
        }
    }

    /// The drive over a step of `dt` seconds, the steering rates and the
    /// start angles in the independent wheels' `slots` of the angle states.
    #[inline(always)]
    pub fn drive<const K: usize, const NB: usize>(
        &self,
        dt: F,
        slots: &[usize; NS],
    ) -> Drive<SteeredRamp<F, NA, NB>, F, K, NC> {
        let steering = self.steering();
        let mut rates = [F::ZERO; NB];
        let mut start = [None; NB];
        for (j, &slot) in slots.iter().enumerate() {
            rates[slot] = (steering.end[j] - steering.start[j]) / dt;
            start[slot] = Some(steering.start[j]);
        }
        let Drive { inputs, control } = self.unsteered().drive::<K>(dt);
        Drive {
            inputs: SteeredRamp {
                forces: inputs,
                steering: rates,
                start,
            },
            control,
        }
    }
}
