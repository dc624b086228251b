//! The stepping loop: RK4 or Dormand-Prince between mode switches, with the
//! switches located in time by root finding on the step size.
//!
//! A step from `t` of size `h` is taken in the current mode; if some event
//! function (`hybrid/events.rs`) is negative at its end, the earliest zero
//! of their minimum `g(tau)`, each value taken after a step of size `tau`
//! from `t` with the same method, is bracketed by the Illinois method to
//! `1e-13 h` (`Real::EVENT_TOL`); the step is redone to the bracket's far
//! end (where the switching condition holds strictly), the mode is
//! re-resolved there, and the remainder of the step follows in the new
//! mode. A mode without stuck wheels and without a wheel sliding along its
//! force limit (the common one) runs code specialised for it.

use crate::dopri::dopri_step;
use crate::drive::{Control, Drive, Inputs};
use crate::error::Error;
use crate::event::{Event, EventKind};
use crate::hybrid::{Events, Fired, Mode, Origin, Start, System};
use crate::plant::Plant;
use crate::real::Real;
use crate::rk4::{rk4_step, Rates};
use crate::robot::Robot;
use crate::state::{Full, Reduced, State};

/// Switches at one instant beyond this many mean the modes chatter.
pub const MAX_SWITCHES_AT_ONCE: usize = 64;

/// More switches than this in one run mean the modes chatter (Zeno-like
/// sequences of ever closer events).
pub const MAX_SWITCHES: usize = 1_000_000;

/// The integration method; both locate events the same way.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integrator<F = f64> {
    /// Classical RK4 with the fixed step `step` (s): each stretch the
    /// stepper is advanced by is cut into equal steps no longer than
    /// `step`, and events split a step in two.
    Rk4 { step: F },
    /// Dormand-Prince 5(4) with step-size control on the local error
    /// `|err_i| <= atol + rtol |y_i|` (RMS norm); steps end exactly where
    /// the stepper is advanced to.
    DormandPrince { rtol: F, atol: F },
}

/// How a [`Stepper`] steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config<F = f64> {
    pub integrator: Integrator<F>,
    /// Dormand-Prince's first trial step (s).
    pub first_step: F,
    /// Locate mode switches inside a step. Off, a switch happens at the
    /// end of the step that detected it, which costs the integrator its
    /// order; the switch exists to show that.
    pub locate_events: bool,
}

/// The start of a run: the pose, the mobility velocities and the angle
/// states (a coordinated wheel's is where its search for the root of its
/// condition starts); the rolling angles and the integrals start at 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Initial<F, const K: usize, const NB: usize> {
    pub pose: [F; 3],
    pub eta: [F; K],
    pub angles: [F; NB],
}

/// What a run shows at one instant. Per-wheel arrays follow the plant's
/// actuated wheels (the first [`Plant::wheels`] entries).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observation<F, const K: usize, const NA: usize, const NB: usize> {
    /// Time in s.
    pub t: F,
    /// `[x, y, phi]` in m, m, rad.
    pub pose: [F; 3],
    /// The mobility velocities.
    pub eta: [F; K],
    /// Rim speeds in m/s; exactly 0 for a stuck wheel.
    pub rim_speed: [F; NA],
    /// Traction forces in N, after saturation.
    pub force: [F; NA],
    /// Friction forces in N, signed so that a wheel's net force is
    /// `force - friction`; for a stuck wheel the force holding it.
    pub friction: [F; NA],
    /// Whether static friction holds the wheel's rim speed at exactly 0.
    pub stuck: [bool; NA],
    /// Rolling angles in rad.
    pub wheel_angle: [F; NA],
    /// The steered wheels' and castors' angles in rad.
    pub angles: [F; NB],
    /// Closed loop: each wheel's command in N before saturation; 0 in open
    /// loop.
    pub command: [F; NA],
}

/// A run of the hybrid dynamics held between steps: the robot, its drive,
/// its mode, the reduced state and the time.
#[derive(Clone, Debug)]
pub struct Stepper<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    system: System<F, P, S, K, NA, NC, NB>,
    run: Run<F, K, NA, NC, NB>,
}

/// What a run changes as it steps: the mode, the reduced state, the time,
/// the switch count and the integrator's state.
#[derive(Clone, Copy, Debug)]
struct Run<F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    mode: Mode<F, K, NA, NC>,
    y: Reduced<F, K, NA, NC, NB>,
    t: F,
    guard: SwitchGuard<F>,
    integration: Integration<F>,
    locate_events: bool,
}

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    Stepper<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    /// The robot under `drive` from `initial` at `t = 0`, in the mode it
    /// starts in: a wheel at rest sticks unless holding it needs more than
    /// static friction; a coordinated wheel starts at the root of its
    /// condition nearest its initial angle (where there is none, it stays
    /// at its initial angle, and the first step reports that).
    pub fn new(
        robot: Robot<P, F, NA, NC>,
        drive: Drive<S, F, K, NC>,
        initial: Initial<F, K, NB>,
        config: Config<F>,
    ) -> Self {
        let system = System::new(robot.plant, robot.friction, robot.controller, drive);
        let run = Run::start(&system, initial, config);
        Stepper { system, run }
    }

    /// The robot under `drive` from `state` (its mode included) at time `t`:
    /// the independent steered wheels where `drive`'s inputs start them, a
    /// coordinated wheel moved onto its condition (left where it is if its
    /// condition has no root near it, as [`Stepper::new`] does).
    pub fn resume(
        robot: Robot<P, F, NA, NC>,
        drive: Drive<S, F, K, NC>,
        state: &State<F, K, NA, NC, NB>,
        t: F,
        config: Config<F>,
    ) -> Self {
        let system = System::new(robot.plant, robot.friction, robot.controller, drive);
        let start = system.drive.inputs.start_angles(state.angles);
        let mut angles = start;
        if system.coordinate(&mut angles, t).is_err() {
            angles = start;
        }
        let mut stepper = Stepper {
            system,
            run: Run::empty(t, config),
        };
        stepper.run.take(&stepper.system, state, angles);
        stepper
    }

    /// The time in s.
    pub fn time(&self) -> F {
        self.run.t
    }

    /// The state now, mode included.
    pub fn state(&self) -> State<F, K, NA, NC, NB> {
        self.run.state(&self.system)
    }

    /// What the run shows now.
    pub fn observe(&self) -> Observation<F, K, NA, NB> {
        let run = &self.run;
        let p = self.system.observe(&run.mode, run.t, &run.y);
        Observation {
            t: run.t,
            pose: run.y.pose,
            eta: p.eta,
            rim_speed: p.rim,
            force: p.force,
            friction: p.friction,
            stuck: run.mode.stuck,
            wheel_angle: run.y.theta,
            angles: run.y.angles,
            command: p.commands,
        }
    }

    /// The drive.
    pub fn drive(&self) -> &Drive<S, F, K, NC> {
        &self.system.drive
    }

    /// Closes the loop with `control` from now on (a new setpoint): the
    /// steering stays as it was, and so do angles held still under it. The
    /// mode is resolved as after [`Stepper::drive_mut`].
    pub fn set_control(&mut self, control: Control<F, K, NC>) {
        self.system.drive.control = control;
    }

    /// The drive, to change from now on (a new setpoint, the steering of
    /// the next stretch). The mode is not resolved here: if the changed
    /// drive makes an event function negative, the next advance switches
    /// first. Angles held still under the old drive move again.
    pub fn drive_mut(&mut self) -> &mut Drive<S, F, K, NC> {
        self.system.release();
        &mut self.system.drive
    }

    /// The robot's plant.
    pub fn plant(&self) -> &P {
        &self.system.plant
    }

    /// Steps to exactly `stop > t` with the current drive, handing every
    /// mode switch to `record`. A `stop` at or before the time does nothing.
    /// Angles that the drive leaves still are held from here on, as a
    /// single [`step`] holds them.
    pub fn advance_to(
        &mut self,
        stop: F,
        record: &mut impl FnMut(Event<F>),
    ) -> Result<(), Error<F>> {
        if self.system.held().is_none() && self.system.holds_still() {
            self.run.hold(&mut self.system);
        }
        self.run.advance_to(&self.system, stop, record)
    }
}

impl<F: Real, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    Run<F, K, NA, NC, NB>
{
    /// A run of `system` from `initial` at `t = 0`, in the mode it starts in.
    fn start<P, S>(
        system: &System<F, P, S, K, NA, NC, NB>,
        initial: Initial<F, K, NB>,
        config: Config<F>,
    ) -> Self
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let mut angles = initial.angles;
        if system.coordinate(&mut angles, F::ZERO).is_err() {
            angles = initial.angles;
        }
        let none = [false; NA];
        let rim = system.rim_speeds(&initial.eta, system.angles(&angles, &mut None), &none);
        let mut dir = [F::ZERO; NA];
        for i in 0..system.n() {
            dir[i] = rim[i].sign();
        }
        let full = Full {
            pose: initial.pose,
            eta: initial.eta,
            theta: [F::ZERO; NA],
            angles,
            integral: [F::ZERO; NC],
        };
        let origin = Origin {
            stuck: &none,
            dir: &dir,
            y: None,
            pi: None,
        };
        let (mode, y) = system.resolve(F::ZERO, &full, &origin);
        Run {
            mode,
            y,
            t: F::ZERO,
            guard: SwitchGuard::default(),
            integration: Integration::new(config),
            locate_events: config.locate_events,
        }
    }

    /// A run at time `t` that holds no state yet: [`Run::take`] gives it
    /// one. Its caller keeps it where it was made, and the mode and the
    /// state are built there, not copied there.
    #[inline(always)]
    fn empty(t: F, config: Config<F>) -> Self {
        Run {
            mode: Mode::EMPTY,
            y: Reduced::ZERO,
            t,
            guard: SwitchGuard::default(),
            integration: Integration::new(config),
            locate_events: config.locate_events,
        }
    }

    /// Takes `state` into the run: the mode of `state`'s stuck set,
    /// directions, offsets and controller mode at `angles`, and `y`, `state`
    /// reduced in it, both built where the run is kept.
    #[inline(always)]
    fn take<P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        state: &State<F, K, NA, NC, NB>,
        angles: [F; NB],
    ) where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        system.build_mode_in(
            &mut self.mode,
            state.stuck,
            state.slip_direction,
            state.pi,
            &angles,
        );
        self.mode.rim_offset = state.rim_offset;
        let full = Full {
            pose: state.pose,
            eta: state.eta,
            theta: state.wheel_angle,
            angles,
            integral: state.integral,
        };
        self.y = system.reduce(&self.mode, &full);
    }

    /// Holds the angles still where the drive leaves them so
    /// ([`System::coordinate_and_hold`]), the mode built again at them: a
    /// steered robot's matrices are then taken once for the stretch, not
    /// at every stage. Where the coordination fails here, nothing is held,
    /// and the step that follows reports it.
    fn hold<P, S>(&mut self, system: &mut System<F, P, S, K, NA, NC, NB>)
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let state = self.state(system);
        let mut angles = state.angles;
        if system
            .coordinate_and_hold(&mut angles, None, self.t)
            .is_ok()
        {
            self.take(system, &state, angles);
        }
    }

    /// The state now, in full coordinates, mode included.
    #[inline(always)]
    fn state<P, S>(&self, system: &System<F, P, S, K, NA, NC, NB>) -> State<F, K, NA, NC, NB>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let full = system.expand(&self.mode, &self.y);
        State {
            pose: full.pose,
            eta: full.eta,
            wheel_angle: full.theta,
            integral: full.integral,
            angles: full.angles,
            stuck: self.mode.stuck,
            slip_direction: self.mode.dir,
            rim_offset: self.mode.rim_offset,
            pi: self.mode.pi,
            settled: system.held(),
        }
    }

    /// Steps to exactly `stop > t` (see `Stepper::advance_to`). Inlined,
    /// so that a caller whose drive and robot are known where it calls
    /// (generated code) gets the loop specialised for them.
    #[inline(always)]
    fn advance_to<P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        stop: F,
        record: &mut impl FnMut(Event<F>),
    ) -> Result<(), Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let grid = self.integration.grid(self.t, stop);
        self.advance_through::<false, P, S>(system, stop, grid, record)
    }

    /// Steps to exactly `stop > t`, each RK4 step ending at the next point
    /// of `grid` (none: Dormand-Prince, or RK4 in one step). `RK4` promises
    /// the classical RK4, and the code for it leaves Dormand-Prince out (a
    /// single `step` stays small enough for the compiler to specialise).
    #[inline(always)]
    fn advance_through<const RK4: bool, P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        stop: F,
        grid: Option<Grid<F>>,
        record: &mut impl FnMut(Event<F>),
    ) -> Result<(), Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let mut grid_index = 1;
        while self.t < stop {
            let target = match &grid {
                Some(points) => {
                    while points.point(grid_index) <= self.t {
                        grid_index += 1;
                    }
                    points.point(grid_index)
                }
                None => stop,
            };
            let switch = if self.mode.is_free() {
                self.advance::<true, RK4, P, S>(system, target)?
            } else {
                self.advance_held::<RK4, P, S>(system, target)?
            };
            if switch {
                self.switch_mode(system, record)?;
            }
        }
        self.t = stop;
        check_finite(&self.y, self.t)
    }

    /// [`Run::advance`] in a mode with stuck wheels or a wheel sliding
    /// along its force limit: kept out of line, so that the free mode's loop
    /// around it stays small.
    #[inline(never)]
    fn advance_held<const RK4: bool, P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        target: F,
    ) -> Result<bool, Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        self.advance::<false, RK4, P, S>(system, target)
    }

    /// Steps from `t` in the mode towards `target`: `true` when the mode
    /// must switch at the new `t` first (an event function is negative
    /// there, or one was located inside the step, which then ends at the
    /// event). `FREE` promises a free mode (`Mode::is_free`), `RK4` the
    /// classical RK4.
    #[inline(always)]
    fn advance<const FREE: bool, const RK4: bool, P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        target: F,
    ) -> Result<bool, Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let mode = &self.mode;
        let t = self.t;
        if system.events::<FREE>(mode, t, &self.y).any_negative() {
            return Ok(true);
        }
        // What every step from `(t, y)` takes from there, event location's
        // trial steps included.
        let start = system.start::<FREE>(mode, t, &self.y);
        let (h, mut y_end) = self
            .integration
            .step::<FREE, RK4, P, S, K, NA, NC, NB>(system, mode, t, &self.y, &start, target)?;
        let end = if h == target - t { target } else { t + h };
        system.coordinate(&mut y_end.angles, end)?;
        let events = system.events::<FREE>(mode, end, &y_end);
        if !events.any_negative() {
            self.t = end;
            self.y = y_end;
            self.integration.accept();
            return Ok(false);
        }
        self.end_at_event::<FREE, RK4, P, S>(system, &start, h, end, y_end, &events)
    }

    /// The step from `(t, y)` of length `h` to `y_end` at `end`, where
    /// `events` fired: it ends at the first of them, located in time (or at
    /// `end` without event location). Out of line and cold: a step that
    /// fires nothing never comes here, and without this path (event location
    /// inlines a second RK4 step) the step that does not fire is smaller.
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn end_at_event<const FREE: bool, const RK4: bool, P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        start: &Start<F, NA>,
        h: F,
        end: F,
        y_end: Reduced<F, K, NA, NC, NB>,
        events: &Events<F, NA, NC>,
    ) -> Result<bool, Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let (mode, t) = (&self.mode, self.t);
        if self.locate_events {
            let integrator = self.integration.integrator;
            let fired = events.negative();
            let tau = locate::<FREE, RK4, _, _, _, K, NA, NC, NB>(
                system, mode, integrator, t, &self.y, start, h, &fired,
            )?;
            if tau >= h {
                self.t = end;
                self.y = y_end;
            } else {
                self.y = fixed_step::<FREE, RK4, _, _, _, K, NA, NC, NB>(
                    integrator, system, mode, t, &self.y, start, tau,
                );
                self.t = (t + tau).min(end);
                system.coordinate(&mut self.y.angles, self.t)?;
            }
        } else {
            self.t = end;
            self.y = y_end;
        }
        self.integration.accept();
        check_finite(&self.y, self.t)?;
        Ok(true)
    }

    /// Re-resolves the mode at the current time, records what changed, and
    /// counts the switch against chattering.
    fn switch_mode<P, S>(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        record: &mut impl FnMut(Event<F>),
    ) -> Result<(), Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let t = self.t;
        let full = system.expand(&self.mode, &self.y);
        let origin = Origin {
            stuck: &self.mode.stuck,
            dir: &self.mode.dir,
            y: Some(&self.y),
            pi: Some(&self.mode.pi),
        };
        let (next, reduced) = system.resolve(t, &full, &origin);
        let old = &self.mode;
        let mut push = |kind, index| record(Event { t, kind, index });
        let n = system.n();
        for i in 0..n {
            match (old.stuck[i], next.stuck[i]) {
                (false, true) => push(EventKind::Stick, i),
                (true, false) => push(EventKind::Breakaway, i),
                (false, false) if old.dir[i] * next.dir[i] < F::ZERO => push(EventKind::Reverse, i),
                _ => {}
            }
        }
        // The controller's switches: what a wheel's or a channel's state
        // became names the event.
        fn changes<T: PartialEq + Copy>(
            old: &[T],
            new: &[T],
            on: impl Fn(T) -> bool,
            (onto, off): (EventKind, EventKind),
            push: &mut impl FnMut(EventKind, usize),
        ) {
            for (i, (&a, &b)) in old.iter().zip(new).enumerate() {
                if a != b {
                    push(if on(b) { onto } else { off }, i);
                }
            }
        }
        let (p, q) = (&old.pi, &next.pi);
        let kinds = (EventKind::Saturate, EventKind::Desaturate);
        changes(&p.sat[..n], &q.sat[..n], |s| s != 0, kinds, &mut push);
        let kinds = (EventKind::Slide, EventKind::EndSlide);
        changes(&p.slide[..n], &q.slide[..n], |s| s, kinds, &mut push);
        let kinds = (EventKind::Hold, EventKind::Release);
        changes(&p.hold, &q.hold, |h| h, kinds, &mut push);
        self.y = reduced;
        self.mode = next;
        self.guard.record(t)
    }
}

/// The state after one step of `dt` seconds from `state` under `drive`:
/// the classical RK4 step of the hybrid dynamics, the mode switches inside
/// it located in time, exactly as a [`Stepper`] with RK4 of step `dt`
/// advanced by `dt`. On an error `state` is left as it was.
///
/// Inlined, so that a caller that calls it once per kind of drive (as
/// generated code does, one call per `Input` variant) gets each copy
/// specialised for its drive and robot: every check of them folds away.
#[inline(always)]
pub fn step<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>(
    robot: Robot<P, F, NA, NC>,
    state: &mut State<F, K, NA, NC, NB>,
    drive: Drive<S, F, K, NC>,
    dt: F,
) -> Result<(), Error<F>>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    if !(dt > F::ZERO && dt.is_finite()) {
        return Err(Error::BadStep { dt, t: F::ZERO });
    }
    let closed = matches!(drive.control, Control::Setpoint(_) | Control::Speed(_));
    if closed && robot.controller.is_none() {
        return Err(Error::NoController);
    }
    let config = Config {
        integrator: Integrator::Rk4 { step: dt },
        first_step: dt,
        locate_events: true,
    };
    let mut system = System::new(robot.plant, robot.friction, robot.controller, drive);
    // A coordinated wheel the last step (or the start) left off its
    // condition is moved onto it, or the step fails; angles that do not
    // move over this one step are held. The mode is then built at the
    // angles the step starts at.
    let mut angles = system.drive.inputs.start_angles(state.angles);
    system.coordinate_and_hold(&mut angles, state.settled, F::ZERO)?;
    let mut run = Run::empty(F::ZERO, config);
    run.take(&system, state, angles);
    // One RK4 step: the grid of `[0, dt]` would hold its end alone.
    run.advance_through::<true, _, _>(&system, dt, None, &mut |_| {})?;
    *state = run.state(&system);
    Ok(())
}

/// The state at `pose` moving with `eta`, the rolling angles and the
/// integrals at 0, in the mode a run under `drive` starts in (see
/// [`Stepper::new`]).
pub fn initial_state<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>(
    robot: Robot<P, F, NA, NC>,
    drive: Drive<S, F, K, NC>,
    initial: Initial<F, K, NB>,
) -> State<F, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    let config = Config {
        integrator: Integrator::Rk4 { step: F::ONE },
        first_step: F::ONE,
        locate_events: true,
    };
    let system = System::new(robot.plant, robot.friction, robot.controller, drive);
    Run::start(&system, initial, config).state(&system)
}

/// Counts mode switches to turn chattering into an error.
#[derive(Clone, Copy, Debug, Default)]
struct SwitchGuard<F> {
    total: usize,
    at_once: usize,
    last: Option<F>,
}

impl<F: Real> SwitchGuard<F> {
    fn record(&mut self, t: F) -> Result<(), Error<F>> {
        self.total += 1;
        match self.last {
            Some(last) if t - last <= F::of(1e-12) * (F::ONE + t.abs()) => self.at_once += 1,
            _ => self.at_once = 1,
        }
        self.last = Some(t);
        if self.at_once > MAX_SWITCHES_AT_ONCE {
            return Err(Error::Chatter { t });
        }
        if self.total > MAX_SWITCHES {
            return Err(Error::TooManySwitches { t });
        }
        Ok(())
    }
}

fn check_finite<F: Real, const K: usize, const NA: usize, const NC: usize, const NB: usize>(
    y: &Reduced<F, K, NA, NC, NB>,
    t: F,
) -> Result<(), Error<F>> {
    if y.is_finite() {
        Ok(())
    } else {
        Err(Error::NotFinite { t })
    }
}

/// The rates of `system` in `mode` (`FREE`: a free mode) over a step that
/// began at `start`.
struct InMode<
    'a,
    const FREE: bool,
    F,
    P,
    S,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
> {
    system: &'a System<F, P, S, K, NA, NC, NB>,
    mode: &'a Mode<F, K, NA, NC>,
    start: Start<F, NA>,
}

impl<
        const FREE: bool,
        F,
        P,
        S,
        const K: usize,
        const NA: usize,
        const NC: usize,
        const NB: usize,
    > Rates<F, K, NA, NC, NB> for InMode<'_, FREE, F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    #[inline(always)]
    fn at(&self, t: F, y: &Reduced<F, K, NA, NC, NB>) -> Reduced<F, K, NA, NC, NB> {
        self.system.derivative::<FREE>(self.mode, t, y, &self.start)
    }
}

/// One step of size `tau` without error control (for event location);
/// `RK4` promises the classical RK4.
#[inline(always)]
fn fixed_step<
    const FREE: bool,
    const RK4: bool,
    F,
    P,
    S,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
>(
    integrator: Integrator<F>,
    system: &System<F, P, S, K, NA, NC, NB>,
    mode: &Mode<F, K, NA, NC>,
    t: F,
    y: &Reduced<F, K, NA, NC, NB>,
    start: &Start<F, NA>,
    tau: F,
) -> Reduced<F, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    let f = InMode::<FREE, _, _, _, K, NA, NC, NB> {
        system,
        mode,
        start: *start,
    };
    match integrator {
        Integrator::DormandPrince { rtol, atol } if !RK4 => {
            dopri_step(&f, t, y, tau, rtol, atol, system.sizes(mode)).0
        }
        _ => rk4_step(&f, t, y, tau, system.combined(mode)),
    }
}

/// The earliest `tau` in `(0, h]` where one of the `fired` event functions
/// is negative, to within `EVENT_TOL h`: the far end of an Illinois
/// (modified regula falsi) bracket on their minimum.
#[allow(clippy::too_many_arguments)]
fn locate<
    const FREE: bool,
    const RK4: bool,
    F,
    P,
    S,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
>(
    system: &System<F, P, S, K, NA, NC, NB>,
    mode: &Mode<F, K, NA, NC>,
    integrator: Integrator<F>,
    t: F,
    y: &Reduced<F, K, NA, NC, NB>,
    start: &Start<F, NA>,
    h: F,
    fired: &Fired<NA, NC>,
) -> Result<F, Error<F>>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    let g = |tau: F| {
        let y_tau = fixed_step::<FREE, RK4, _, _, _, K, NA, NC, NB>(
            integrator, system, mode, t, y, start, tau,
        );
        system.events::<FREE>(mode, t + tau, &y_tau).least(fired)
    };
    let (mut a, mut fa) = (F::ZERO, g(F::ZERO));
    let (mut b, mut fb) = (h, g(h));
    if fa < F::ZERO {
        return Ok(F::ZERO);
    }
    if fb >= F::ZERO {
        return Ok(h);
    }
    let tol = F::EVENT_TOL * h;
    let quarter = F::of(0.25) * tol;
    let mut side = 0;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut c = if fa - fb > F::ZERO {
            a + fa * (b - a) / (fa - fb)
        } else {
            F::of(0.5) * (a + b)
        };
        c = c.clamp(a + quarter, b - quarter);
        let fc = g(c);
        if !fc.is_finite() {
            return Err(Error::EventNotFinite { t: t + c });
        }
        if fc < F::ZERO {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= F::of(0.5);
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= F::of(0.5);
            }
            side = 1;
        }
    }
    Ok(b)
}

/// The ends of `count` equal RK4 steps from `t` to `stop`, computed as
/// they are needed (a long stretch holds many).
#[derive(Clone, Copy, Debug)]
struct Grid<F> {
    t: F,
    h: F,
    count: usize,
    stop: F,
}

impl<F: Real> Grid<F> {
    /// The end of the `j`-th step (`j >= 1`): `t + j h`, exactly `stop`
    /// from the last on.
    fn point(&self, j: usize) -> F {
        if j < self.count {
            self.t + F::of(j as f64) * self.h
        } else {
            self.stop
        }
    }
}

/// The integrator and its step-size state.
#[derive(Clone, Copy, Debug)]
struct Integration<F> {
    integrator: Integrator<F>,
    /// Dormand-Prince: the step size to try next.
    h: F,
    /// Dormand-Prince: the step size to continue with after `accept`.
    next_h: F,
}

impl<F: Real> Integration<F> {
    fn new(config: Config<F>) -> Self {
        Integration {
            integrator: config.integrator,
            h: config.first_step,
            next_h: config.first_step,
        }
    }

    /// RK4: the equal steps of `[t, stop]`, each at most `step`.
    /// Dormand-Prince: none (adaptive).
    fn grid(&self, t: F, stop: F) -> Option<Grid<F>> {
        match self.integrator {
            Integrator::Rk4 { step } => {
                let count = ((stop - t) / step - F::of(1e-9)).ceil().max(F::ONE);
                let count = count.to_f64() as usize;
                Some(Grid {
                    t,
                    h: (stop - t) / F::of(count as f64),
                    count,
                    stop,
                })
            }
            Integrator::DormandPrince { .. } => None,
        }
    }

    /// One step from `t` in `mode` that ends at or before `target`: RK4
    /// exactly to `target`; Dormand-Prince with step-size control (rejected
    /// steps are retried smaller). Returns the step size and the state.
    /// `RK4` promises RK4.
    #[inline(always)]
    fn step<
        const FREE: bool,
        const RK4: bool,
        P,
        S,
        const K: usize,
        const NA: usize,
        const NC: usize,
        const NB: usize,
    >(
        &mut self,
        system: &System<F, P, S, K, NA, NC, NB>,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
        start: &Start<F, NA>,
        target: F,
    ) -> Result<(F, Reduced<F, K, NA, NC, NB>), Error<F>>
    where
        P: Plant<F, K, NA, NB>,
        S: Inputs<F, NA, NB>,
    {
        let f = InMode::<FREE, _, _, _, K, NA, NC, NB> {
            system,
            mode,
            start: *start,
        };
        match self.integrator {
            Integrator::DormandPrince { rtol, atol } if !RK4 => loop {
                let remaining = target - t;
                let clamped = self.h >= remaining * (F::ONE - F::of(1e-9));
                let h = if clamped { remaining } else { self.h };
                let (out, err) = dopri_step(&f, t, y, h, rtol, atol, system.sizes(mode));
                let factor = if err == F::ZERO {
                    F::of(5.0)
                } else {
                    (F::of(0.9) * err.powf(F::of(-0.2))).clamp(F::of(0.2), F::of(5.0))
                };
                if err <= F::ONE {
                    self.next_h = if clamped {
                        self.h.max(h * factor)
                    } else {
                        h * factor
                    };
                    return Ok((h, out));
                }
                if !err.is_finite() {
                    self.h = F::of(0.2) * h;
                } else {
                    self.h = h * factor;
                }
                if self.h <= F::of(1e-15) * (F::ONE + t.abs()) {
                    return Err(Error::StepUnderflow { t });
                }
            },
            _ => {
                let h = target - t;
                Ok((h, rk4_step(&f, t, y, h, system.combined(mode))))
            }
        }
    }

    /// Commits the step-size proposal of the last accepted step.
    fn accept(&mut self) {
        self.h = self.next_h;
    }
}

#[cfg(test)]
mod tests {
    use super::{SwitchGuard, MAX_SWITCHES_AT_ONCE};
    use crate::error::Error;

    /// Runaway event iterations (mode switches that keep re-triggering at
    /// one instant) end in an error naming the time, never in a hang;
    /// switches spread over time are fine.
    #[test]
    fn switches_at_one_instant_beyond_the_limit_are_an_error() {
        let mut spread = SwitchGuard::default();
        for k in 0..10 * MAX_SWITCHES_AT_ONCE {
            spread
                .record(k as f64 * 1e-3)
                .expect("switches spread in time");
        }
        let mut stuck = SwitchGuard::default();
        for _ in 0..MAX_SWITCHES_AT_ONCE {
            stuck.record(0.25).expect("up to the limit at one instant");
        }
        let err = stuck.record(0.25 + 1e-14).expect_err("one more is chatter");
        assert_eq!(err, Error::Chatter { t: 0.25 + 1e-14 });
    }
}
