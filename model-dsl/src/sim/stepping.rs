//! [`Stepper`]: `simulate` held between steps, the stepping algorithm of
//! `chassis_sim` over the plant of a model file, with its output schedule:
//! samples at the output times, steps ending on the open-loop inputs'
//! knots and on the setpoint's jumps.

use super::evaluated::{Evaluated, EvaluatedPlant, MAX_WHEELS, MOBILITY};
use super::input::{Knots, PiecewiseLinear};
use super::simulate::{check_config, prepare, Prepared, Sample, Scenario, SimConfig};
use super::{Drive, Event, Integrator, SimError};
use crate::model::LoopKind;
use chassis_sim::Control;

/// RK4 steps one `Stepper::step` may take.
const MAX_STEPS_AT_ONCE: f64 = 1e9;

/// A simulation advanced one step at a time: the robot's state, its mode,
/// the time and the mode switches so far. [`simulate`](super::simulate)
/// runs one from `t = 0` to the duration; a caller that wants to time, or
/// drive, single steps uses it directly.
#[derive(Clone)]
pub struct Stepper<'a>(Sized<'a>);

/// `$m!` with the list of shapes `name: K, NA, NC, NB` the stepping algorithm
/// is instantiated at exactly, chosen at load time ([`Shape::exact`]): a
/// body loop's channels are its mobility velocities, and the sizes of the
/// robots one meets most, two wheels driving a differential drive (with or
/// without a castor), three or four driving an omnidirectional body, one or
/// two driving a robot steered by one or two angles. Each is one more copy
/// of the algorithm in the build (BENCHMARKS.md, issue 31); any other robot
/// runs at the smallest capacity that holds it.
macro_rules! with_shapes {
    ($m:ident) => {
        $m! {
            Diff: 2, 2, 2, 0;
            DiffCastor: 2, 2, 2, 1;
            Omni3: 3, 3, 3, 0;
            Omni4: 3, 4, 3, 0;
            Steered1: 1, 1, 1, 1;
            Steered2: 1, 2, 1, 2;
        }
    };
}

/// The run at its exact shape, or at the smallest capacity (2, 4,
/// [`MAX_WHEELS`]) that holds its wheels, angles and mobility velocities.
macro_rules! sized {
    ($($name:ident: $k:literal, $na:literal, $nc:literal, $nb:literal;)*) => {
        // A stepper holds one run and is moved once, where it is made: as
        // large as its largest capacity is what a single capacity was.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone)]
        enum Sized<'a> {
            $($name(Run<'a, $k, $na, $nc, $nb, false>),)*
            Two(Run<'a, MOBILITY, 2, 2, 2, true>),
            Four(Run<'a, MOBILITY, 4, 4, 4, true>),
            Eight(Run<'a, MOBILITY, MAX_WHEELS, MAX_WHEELS, MAX_WHEELS, true>),
        }

        /// `$body` with `$run` bound to the run of whichever shape `$sized` has.
        macro_rules! each {
            ($sized_:expr, $run:ident => $body:expr) => {
                match $sized_ {
                    $(Sized::$name($run) => $body,)*
                    Sized::Two($run) => $body,
                    Sized::Four($run) => $body,
                    Sized::Eight($run) => $body,
                }
            };
        }

        impl<'a> Stepper<'a> {
            /// [`Stepper::prepared`] at the shape of `plant` under `scenario`.
            fn sized(
                plant: &'a EvaluatedPlant,
                scenario: &Scenario,
                config: &SimConfig,
            ) -> Result<(Stepper<'a>, Vec<f64>), SimError> {
                let shape = Shape::of(plant, scenario);
                $(if shape.exact($k, $na, $nc, $nb) {
                    return Stepper::at(plant, scenario, config, Sized::$name);
                })*
                match shape.size() {
                    0..=2 => Stepper::at(plant, scenario, config, Sized::Two),
                    3..=4 => Stepper::at(plant, scenario, config, Sized::Four),
                    _ => Stepper::at(plant, scenario, config, Sized::Eight),
                }
            }
        }
    };
}

with_shapes!(sized);

/// A robot's sizes under a scenario: its controller's channels where it
/// runs closed loop.
struct Shape {
    k: usize,
    n: usize,
    channels: Option<usize>,
    angles: usize,
}

impl Shape {
    fn of(plant: &EvaluatedPlant, scenario: &Scenario) -> Shape {
        let (k, n) = (plant.mobility(), plant.wheels());
        let controller = match &scenario.drive {
            Drive::ClosedLoop { controller, .. }
            | Drive::ClosedLoopSchedule { controller, .. }
            | Drive::Speed { controller, .. }
            | Drive::SpeedSchedule { controller, .. } => Some(controller),
            Drive::OpenLoop(_) | Drive::Kinematic { .. } => None,
        };
        Shape {
            k,
            n,
            channels: controller.map(|c| match c.loop_kind {
                LoopKind::Body => k,
                LoopKind::Wheels => n,
            }),
            angles: plant.angle_kinds().len(),
        }
    }

    /// Whether the arrays of sizes `K`, `NA`, `NC`, `NB` are this robot's
    /// exactly (any `NC` without a controller).
    fn exact(&self, k: usize, n: usize, nc: usize, nb: usize) -> bool {
        (self.k, self.n, self.angles) == (k, n, nb) && self.channels.is_none_or(|c| c == nc)
    }

    /// The most entries any of the robot's arrays needs.
    fn size(&self) -> usize {
        self.n.max(self.angles).max(self.k)
    }
}

impl<'a> Stepper<'a> {
    /// The robot `plant` under `scenario` at `t = 0`, in the mode it starts
    /// in, stepped with `config`'s integrator and event location
    /// (`config.dt` sets only Dormand-Prince's first trial step, a tenth of
    /// it; `config.duration` is not read: the caller steps as long as it
    /// likes).
    pub fn new(
        plant: &'a EvaluatedPlant,
        scenario: &Scenario,
        config: &SimConfig,
    ) -> Result<Stepper<'a>, SimError> {
        check_config(config)?;
        Ok(Stepper::prepared(plant, scenario, config)?.0)
    }

    /// [`Stepper::new`] without checking `config`, with the open-loop
    /// inputs' breakpoints.
    pub(crate) fn prepared(
        plant: &'a EvaluatedPlant,
        scenario: &Scenario,
        config: &SimConfig,
    ) -> Result<(Stepper<'a>, Vec<f64>), SimError> {
        plant.check()?;
        Stepper::sized(plant, scenario, config)
    }

    /// [`Stepper::prepared`] at the sizes of `sized`.
    fn at<const K: usize, const NA: usize, const NC: usize, const NB: usize, const BOUNDS: bool>(
        plant: &'a EvaluatedPlant,
        scenario: &Scenario,
        config: &SimConfig,
        sized: fn(Run<'a, K, NA, NC, NB, BOUNDS>) -> Sized<'a>,
    ) -> Result<(Stepper<'a>, Vec<f64>), SimError> {
        let mut prepared = prepare(plant, scenario)?;
        let breakpoints = std::mem::take(&mut prepared.breakpoints);
        Ok((Stepper(sized(Run::start(prepared, config)?)), breakpoints))
    }

    /// Advances the simulation by `dt` seconds: RK4 in equal steps no
    /// longer than its `step` (one step for `dt <= step`), Dormand-Prince
    /// with step-size control to exactly `t + dt`; mode switches inside are
    /// located and handled as in `simulate`, and a step ends at each jump of
    /// a piecewise-constant setpoint. Errors when `dt` is not a positive
    /// finite number that advances the time, and as `simulate` does
    /// (chattering modes, a state no longer finite). An open-loop force's
    /// knots should fall on step ends, which `simulate` ensures by stopping
    /// there: RK4 across a kink loses its order.
    pub fn step(&mut self, dt: f64) -> Result<(), SimError> {
        each!(&mut self.0, run => run.step(dt))
    }

    /// The time in s.
    pub fn time(&self) -> f64 {
        each!(&self.0, run => run.inner.time())
    }

    /// The state now.
    pub fn sample(&self) -> Sample {
        let mut sample = Sample::default();
        self.sample_into(&mut sample);
        sample
    }

    /// [`Stepper::sample`] into `out`, reusing its buffers, so that
    /// sampling allocates nothing once `out` has been filled once.
    pub fn sample_into(&self, out: &mut Sample) {
        each!(&self.0, run => run.sample_into(out))
    }

    /// Every mode switch so far, in time order.
    pub fn events(&self) -> &[Event] {
        each!(&self.0, run => &run.events)
    }

    /// Holds `input` from now on, for a caller that chooses the input as it
    /// steps (a reinforcement-learning environment): a closed loop's new
    /// setpoint (one value per channel, as [`Drive::ClosedLoop`]'s, or the
    /// one forward speed of [`Drive::Speed`]), an open loop's traction
    /// force per actuated wheel in N. A setpoint schedule or force knots
    /// given at the start are dropped. Errors for a kinematic run, for more
    /// values than the drive takes, and for a value that is not finite.
    ///
    /// [`Drive::ClosedLoop`]: super::Drive::ClosedLoop
    /// [`Drive::Speed`]: super::Drive::Speed
    pub fn hold(&mut self, input: &[f64]) -> Result<(), SimError> {
        each!(&mut self.0, run => run.hold(input))
    }

    /// Steps to exactly `stop > t` (see `step`).
    pub(crate) fn advance_to(&mut self, stop: f64) -> Result<(), SimError> {
        each!(&mut self.0, run => run.advance_to(stop))
    }

    /// The events so far, taken out.
    pub(crate) fn into_events(self) -> Vec<Event> {
        each!(self.0, run => run.events)
    }
}

/// A [`Stepper`] at the sizes `K`, `NA`, `NC`, `NB` (bounds where
/// `BOUNDS`): the stepping algorithm's run over the evaluated plant, with
/// the output schedule around it.
#[derive(Clone)]
struct Run<
    'a,
    const K: usize,
    const NA: usize,
    const NC: usize,
    const NB: usize,
    const BOUNDS: bool,
> {
    inner: chassis_sim::Stepper<f64, Evaluated<'a, BOUNDS>, Knots<NA, NB>, K, NA, NC, NB>,
    /// A piecewise-constant setpoint's knots; empty for a constant one.
    setpoints: Vec<(f64, [f64; NC])>,
    /// Per angle state, its steering profile (`None`: not steered).
    steering: Vec<Option<PiecewiseLinear>>,
    closed_loop: bool,
    integrator: Integrator,
    events: Vec<Event>,
}

impl<'a, const K: usize, const NA: usize, const NC: usize, const NB: usize, const BOUNDS: bool>
    Run<'a, K, NA, NC, NB, BOUNDS>
{
    fn start(
        prepared: Prepared<'a, K, NA, NC, NB, BOUNDS>,
        config: &SimConfig,
    ) -> Result<Self, SimError> {
        let closed_loop = matches!(
            prepared.drive.control,
            Control::Setpoint(_) | Control::Speed(_)
        );
        let settings = chassis_sim::Config {
            integrator: config.integrator,
            first_step: 0.1 * config.dt,
            locate_events: config.locate_events,
        };
        let mut drive = prepared.drive;
        set_steering(&mut drive.inputs.steering, &prepared.steering, 0.0);
        if let Control::Speed(_) = drive.control {
            check_speed_conversion::<K, NA, NB, BOUNDS>(
                prepared.robot.plant,
                &prepared.initial.angles,
                (0.0, 0.0),
                &drive.inputs.steering,
            )?;
        }
        let inner = chassis_sim::Stepper::new(prepared.robot, drive, prepared.initial, settings);
        Ok(Run {
            inner,
            setpoints: prepared.setpoints,
            steering: prepared.steering,
            closed_loop,
            integrator: config.integrator,
            events: Vec::new(),
        })
    }

    /// [`Stepper::step`].
    fn step(&mut self, dt: f64) -> Result<(), SimError> {
        let t = self.inner.time();
        let stop = t + dt;
        if !(dt.is_finite() && dt > 0.0 && stop > t) {
            return Err(chassis_sim::Error::BadStep { dt, t }.into());
        }
        if let Integrator::Rk4 { step } = self.integrator {
            if dt / step > MAX_STEPS_AT_ONCE {
                return Err(SimError::new(format!(
                    "dt = {dt} s in RK4 steps of {step} s is more than {MAX_STEPS_AT_ONCE:e} steps; \
                     increase the RK4 step"
                )));
            }
        }
        self.advance_to(stop)
    }

    /// [`Stepper::sample_into`].
    fn sample_into(&self, out: &mut Sample) {
        let o = self.inner.observe();
        let k = chassis_sim::Plant::<f64, K, NA, NB>::mobility(self.inner.plant());
        let n = chassis_sim::Plant::<f64, K, NA, NB>::wheels(self.inner.plant());
        out.t = o.t;
        out.pose = o.pose;
        refill(&mut out.eta, &o.eta[..k]);
        refill(&mut out.rim_speed, &o.rim_speed[..n]);
        refill(&mut out.force, &o.force[..n]);
        refill(&mut out.friction, &o.friction[..n]);
        refill(&mut out.stuck, &o.stuck[..n]);
        refill(&mut out.wheel_angle, &o.wheel_angle[..n]);
        let nb = chassis_sim::Plant::<f64, K, NA, NB>::angles(self.inner.plant());
        refill(&mut out.angles, &o.angles[..nb]);
        let commands = if self.closed_loop { n } else { 0 };
        refill(&mut out.command, &o.command[..commands]);
    }

    /// [`Stepper::hold`].
    fn hold(&mut self, input: &[f64]) -> Result<(), SimError> {
        if let Some(bad) = input.iter().find(|v| !v.is_finite()) {
            return Err(SimError::new(format!("an input of {bad} is not finite")));
        }
        let at_most = |takes: usize| match input.len() <= takes {
            true => Ok(()),
            false => Err(SimError::new(format!(
                "the run takes at most {takes} input values, not {}",
                input.len()
            ))),
        };
        let value = |i: usize| input.get(i).copied().unwrap_or(0.0);
        match self.inner.drive().control {
            Control::Kinematic(_) => {
                return Err(SimError::new(
                    "the ideal kinematic model takes no input as it steps",
                ))
            }
            Control::Speed(_) => {
                at_most(1)?;
                self.inner.set_control(Control::Speed(value(0)));
            }
            Control::Setpoint(_) => {
                at_most(NC)?;
                self.inner
                    .set_control(Control::Setpoint(core::array::from_fn(value)));
            }
            Control::Open => {
                let t = self.inner.time();
                let n = chassis_sim::Plant::<f64, K, NA, NB>::wheels(self.inner.plant());
                at_most(n)?;
                let forces = (0..n)
                    .map(|i| PiecewiseLinear::new(vec![(t, value(i))], i))
                    .collect::<Result<_, _>>()?;
                self.inner.drive_mut().inputs.forces = forces;
            }
        }
        self.setpoints.clear();
        Ok(())
    }

    /// Steps to exactly `stop > t` (see `step`), ending a step at every
    /// jump of a piecewise-constant setpoint and every steering knot on the
    /// way.
    fn advance_to(&mut self, stop: f64) -> Result<(), SimError> {
        while self.inner.time() < stop {
            let t = self.inner.time();
            let next = self.setpoints.partition_point(|&(ti, _)| ti <= t);
            let mut end = stop;
            if let Some(&(jump, _)) = self.setpoints.get(next) {
                end = end.min(jump);
            }
            for profile in self.steering.iter().flatten() {
                if let Some(knot) = profile.breakpoints().find(|&k| k > t) {
                    end = end.min(knot);
                }
            }
            if let Some(&(_, w)) = self.setpoints.get(next.saturating_sub(1)) {
                // A forward-speed schedule's knots hold the speed first.
                let control = match self.inner.drive().control {
                    Control::Speed(_) => Control::Speed(w[0]),
                    _ => Control::Setpoint(w),
                };
                self.inner.set_control(control);
            }
            // The steering changes only where it does: a change lets angles
            // held still under the old one move again.
            let mut rates = self.inner.drive().inputs.steering;
            set_steering(&mut rates, &self.steering, t);
            if rates != self.inner.drive().inputs.steering {
                self.inner.drive_mut().inputs.steering = rates;
            }
            if let Control::Speed(_) = self.inner.drive().control {
                let angles = self.inner.state().angles;
                check_speed_conversion::<K, NA, NB, BOUNDS>(
                    *self.inner.plant(),
                    &angles,
                    (t, end),
                    &rates,
                )?;
            }
            let events = &mut self.events;
            let advanced = self.inner.advance_to(end, &mut |e| events.push(e));
            advanced.map_err(|e| named(self.inner.plant().0, e))?;
        }
        Ok(())
    }
}

/// The steering rates of the stretch that starts at `t` into `rates`.
fn set_steering<const NB: usize>(
    rates: &mut [f64; NB],
    steering: &[Option<PiecewiseLinear>],
    t: f64,
) {
    for (rate, profile) in rates.iter_mut().zip(steering) {
        *rate = profile.as_ref().map_or(0.0, |p| p.slope_after(t));
    }
}

/// The simulator's error, a coordination failure naming its wheel.
fn named(plant: &EvaluatedPlant, e: chassis_sim::Error) -> SimError {
    match e {
        chassis_sim::Error::Coordination { angle, t } => SimError::new(format!(
            "coordinated wheel `{}` loses its coordination condition at t = {t} s: Newton's method finds no root near its angle",
            angle_wheel(plant, angle)
        )),
        e => e.into(),
    }
}

/// A speed setpoint is converted to `eta` through `Sigma`'s forward speed
/// `s(beta)`: an error where `s` reaches 0 on the stretch `[t0, t1]` that
/// starts at `angles` and steers at `rates`, naming the moving wheel, its
/// angle and the time (found by bisection, the angles linear in time).
fn check_speed_conversion<const K: usize, const NA: usize, const NB: usize, const BOUNDS: bool>(
    plant: Evaluated<'_, BOUNDS>,
    angles: &[f64; NB],
    (t0, t1): (f64, f64),
    rates: &[f64; NB],
) -> Result<(), SimError> {
    let at = |t: f64| {
        let mut a = *angles;
        for (ai, r) in a.iter_mut().zip(rates) {
            *ai += r * (t - t0);
        }
        a
    };
    let speed = |t: f64| {
        chassis_sim::Plant::<f64, K, NA, NB>::forward_speed(
            &plant,
            &chassis_sim::Angles::new(at(t)),
        )
        .map_or(f64::NAN, |(s, _)| s)
    };
    let (s0, s1) = (speed(t0), speed(t1));
    let zero = if s0 == 0.0 {
        t0
    } else if s1 == 0.0 || s0.signum() != s1.signum() {
        let (mut a, mut b) = (t0, t1);
        for _ in 0..200 {
            let c = 0.5 * (a + b);
            if c <= a || c >= b {
                break;
            }
            if speed(c).signum() == s0.signum() {
                a = c;
            } else {
                b = c;
            }
        }
        b
    } else {
        return Ok(());
    };
    let slot = rates.iter().position(|&r| r != 0.0).unwrap_or(0);
    let wheel = angle_wheel(plant.0, slot);
    Err(SimError::new(format!(
        "steered wheel `{wheel}` reaches beta = {} rad at t = {zero} s, where the forward speed \
         no longer determines the motion (Sigma's x_dot_L row is 0), so the speed setpoint \
         cannot be converted",
        at(zero)[slot]
    )))
}

/// The wheel of angle state `slot`, for messages.
fn angle_wheel(plant: &EvaluatedPlant, slot: usize) -> String {
    plant
        .angle_wheels()
        .into_iter()
        .nth(slot)
        .unwrap_or_else(|| format!("angle {slot}"))
}

fn refill<T: Copy>(v: &mut Vec<T>, from: &[T]) {
    v.clear();
    v.extend_from_slice(from);
}

/// `simulate`'s loop: `stepper` from `t = 0` through every stop, each
/// sample at the output times handed to `each`; returns the events.
pub(crate) fn run(
    mut stepper: Stepper,
    config: &SimConfig,
    breakpoints: &[f64],
    each: &mut dyn FnMut(&Sample),
) -> Result<Vec<Event>, SimError> {
    let mut sample = Sample::default();
    stepper.sample_into(&mut sample);
    each(&sample);
    for (stop, output) in Schedule::new(config, breakpoints).skip(1) {
        stepper.advance_to(stop)?;
        if output {
            stepper.sample_into(&mut sample);
            each(&sample);
        }
    }
    Ok(stepper.into_events())
}

/// A run's stops in time order, each with whether it is an output time: the
/// output times `0, dt, 2 dt, .. <= duration` and the duration itself, and
/// the breakpoints inside `(0, duration)` that fall on none of them. They
/// are made as the run reaches them, so its memory does not grow with its
/// duration.
struct Schedule {
    dt: f64,
    duration: f64,
    /// Output times `i dt` for `i <= count`.
    count: usize,
    /// Whether the duration is an output time of its own after them.
    extra: bool,
    /// The breakpoints kept, sorted.
    breakpoints: Vec<f64>,
    next_output: usize,
    next_breakpoint: usize,
}

impl Schedule {
    fn new(config: &SimConfig, breakpoints: &[f64]) -> Schedule {
        let count = (config.duration / config.dt + 1e-9).floor() as usize;
        let last = count as f64 * config.dt;
        let mut schedule = Schedule {
            dt: config.dt,
            duration: config.duration,
            count,
            extra: config.duration - last > 1e-9 * config.dt,
            breakpoints: Vec::new(),
            next_output: 0,
            next_breakpoint: 0,
        };
        // A breakpoint within `merge` of an output time or of a breakpoint
        // kept before it is that stop already.
        let merge = 1e-12 * config.dt.max(config.duration);
        let outputs = schedule.outputs();
        for &b in breakpoints {
            if !(b > 0.0 && b < config.duration) {
                continue;
            }
            let near = (b / config.dt).floor() as usize;
            let on_output = [near.saturating_sub(1), near, near + 1, outputs - 1]
                .iter()
                .filter(|&&i| i < outputs)
                .any(|&i| (schedule.output(i) - b).abs() <= merge);
            let on_kept = schedule.breakpoints.iter().any(|&k| (k - b).abs() <= merge);
            if !on_output && !on_kept {
                schedule.breakpoints.push(b);
            }
        }
        schedule.breakpoints.sort_by(f64::total_cmp);
        schedule
    }

    /// How many output times there are.
    fn outputs(&self) -> usize {
        self.count + 1 + usize::from(self.extra)
    }

    /// Output time `i`: `i dt`, the last of them no later than the
    /// duration, or the duration itself.
    fn output(&self, i: usize) -> f64 {
        if i > self.count {
            return self.duration;
        }
        let t = i as f64 * self.dt;
        match i == self.count && !self.extra {
            true => t.min(self.duration),
            false => t,
        }
    }
}

impl Iterator for Schedule {
    type Item = (f64, bool);

    fn next(&mut self) -> Option<(f64, bool)> {
        let output = (self.next_output < self.outputs()).then(|| self.output(self.next_output));
        let breakpoint = self.breakpoints.get(self.next_breakpoint).copied();
        match (output, breakpoint) {
            (Some(t), Some(b)) if b.total_cmp(&t).is_lt() => {
                self.next_breakpoint += 1;
                Some((b, false))
            }
            (Some(t), _) => {
                self.next_output += 1;
                Some((t, true))
            }
            (None, Some(b)) => {
                self.next_breakpoint += 1;
                Some((b, false))
            }
            (None, None) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::runtime::Runtime;
    use crate::sim::{Drive, InitialState};
    use std::collections::BTreeMap;

    /// The schedule made as the run goes is the one of every output time and
    /// breakpoint listed, merged and sorted (the list it replaced): random
    /// durations, intervals and breakpoints, some on output times.
    #[test]
    fn the_schedule_is_the_sorted_list_of_stops() {
        let listed = |config: &SimConfig, breakpoints: &[f64]| {
            let count = (config.duration / config.dt + 1e-9).floor() as usize;
            let mut samples: Vec<f64> = (0..=count).map(|i| i as f64 * config.dt).collect();
            let last = *samples.last().unwrap();
            if config.duration - last > 1e-9 * config.dt {
                samples.push(config.duration);
            } else if let Some(l) = samples.last_mut() {
                *l = l.min(config.duration);
            }
            let mut stops: Vec<(f64, bool)> = samples.iter().map(|&t| (t, true)).collect();
            let merge = 1e-12 * config.dt.max(config.duration);
            for &b in breakpoints {
                if b > 0.0
                    && b < config.duration
                    && stops.iter().all(|&(s, _)| (s - b).abs() > merge)
                {
                    stops.push((b, false));
                }
            }
            stops.sort_by(|a, b| a.0.total_cmp(&b.0));
            stops
        };
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..500 {
            let dt = [1e-3, 0.01, 0.1, 0.3][(uniform() * 4.0) as usize];
            let duration = (uniform() * 3.0 * 1e3).round() / 1e3;
            let config = SimConfig {
                duration,
                dt,
                integrator: Integrator::Rk4 { step: dt },
                locate_events: true,
            };
            let breakpoints: Vec<f64> = (0..(uniform() * 8.0) as usize)
                .map(|_| match uniform() < 0.3 {
                    true => (uniform() * duration / dt).floor() * dt,
                    false => (uniform() * 1.2 - 0.1) * duration,
                })
                .collect();
            let made: Vec<(f64, bool)> = Schedule::new(&config, &breakpoints).collect();
            let expected = listed(&config, &breakpoints);
            assert_eq!(made.len(), expected.len(), "{config:?} {breakpoints:?}");
            for (m, e) in made.iter().zip(&expected) {
                assert_eq!(m.0.to_bits(), e.0.to_bits(), "{config:?} {breakpoints:?}");
                assert_eq!(m.1, e.1, "{config:?} {breakpoints:?}");
            }
        }
    }

    /// Padding is inert: the paper's robot, and the same with a castor (an
    /// angle state), run in closed loop from rest through the PI loop's
    /// saturation, breakaway and the castor's swing, give the same bits at
    /// their exact shapes, at the smallest capacity and at the largest.
    #[test]
    fn the_sizes_change_no_bit_of_a_run() {
        for source in [
            include_str!("../../../models/paper_diff_drive.chassis"),
            include_str!("../../../models/paper_diff_drive_castor.chassis"),
        ] {
            let model = crate::parse_str(source).unwrap();
            let rt = Runtime::new(&model, &BTreeMap::new()).unwrap();
            let scenario = Scenario {
                drive: Drive::ClosedLoop {
                    setpoint: vec![0.5, 0.5],
                    controller: rt.controller.clone().unwrap(),
                },
                friction: rt.friction.clone(),
                initial: InitialState::default(),
                angles: Default::default(),
            };
            let config = SimConfig {
                duration: 1.0,
                dt: 1e-3,
                integrator: Integrator::Rk4 { step: 1e-3 },
                locate_events: true,
            };
            let (exact, _) = Stepper::prepared(&rt.plant, &scenario, &config).unwrap();
            assert!(
                matches!(exact.0, Sized::Diff(_) | Sized::DiffCastor(_)),
                "a two-wheeled body loop runs at its exact shape"
            );
            let (small, _) = Stepper::at(&rt.plant, &scenario, &config, Sized::Two).unwrap();
            let (large, _) = Stepper::at(&rt.plant, &scenario, &config, Sized::Eight).unwrap();
            let mut runs = [exact, small, large];
            for _ in 0..1000 {
                for run in &mut runs {
                    run.step(1e-3).unwrap();
                }
                let exact = format!("{:?}", runs[0].sample());
                for run in &runs[1..] {
                    assert_eq!(format!("{:?}", run.sample()), exact);
                }
            }
            assert!(runs[0].events().len() >= 2, "{:?}", runs[0].events());
            for run in &runs[1..] {
                assert_eq!(
                    format!("{:?}", run.events()),
                    format!("{:?}", runs[0].events())
                );
            }
        }
    }
}
