//! [`Stepper`]: `simulate` held between steps, the stepping algorithm of
//! `chassis_sim` over the plant of a model file, with its output schedule:
//! samples at the output times, steps ending on the open-loop inputs'
//! knots and on the setpoint's jumps.

use super::bounded::{Bounded, MAX_WHEELS, MOBILITY};
use super::input::Knots;
use super::simulate::{check_config, prepare, Prepared, Sample, Scenario, SimConfig};
use super::{Event, Integrator, Plant, SimError};

/// RK4 steps one `Stepper::step` may take.
const MAX_STEPS_AT_ONCE: f64 = 1e9;

/// A simulation advanced one step at a time: the robot's state, its mode,
/// the time and the mode switches so far. [`simulate`](super::simulate)
/// runs one from `t = 0` to the duration; a caller that wants to time, or
/// drive, single steps uses it directly.
#[derive(Clone)]
pub struct Stepper<'a> {
    inner: chassis_sim::Stepper<f64, Bounded<'a>, Knots, MOBILITY, MAX_WHEELS, MAX_WHEELS>,
    /// A piecewise-constant setpoint's knots; empty for a constant one.
    setpoints: Vec<(f64, [f64; MAX_WHEELS])>,
    closed_loop: bool,
    integrator: Integrator,
    events: Vec<Event>,
}

impl<'a> Stepper<'a> {
    /// The robot `plant` under `scenario` at `t = 0`, in the mode it starts
    /// in, stepped with `config`'s integrator and event location
    /// (`config.dt` sets only Dormand-Prince's first trial step, a tenth of
    /// it; `config.duration` is not read: the caller steps as long as it
    /// likes).
    pub fn new(
        plant: &'a dyn Plant,
        scenario: &Scenario,
        config: &SimConfig,
    ) -> Result<Stepper<'a>, SimError> {
        check_config(config)?;
        Ok(Stepper::start(prepare(plant, scenario)?, config))
    }

    pub(crate) fn start(prepared: Prepared<'a>, config: &SimConfig) -> Stepper<'a> {
        let closed_loop = matches!(prepared.drive, chassis_sim::Drive::Setpoint(_));
        let settings = chassis_sim::Config {
            integrator: config.integrator,
            first_step: 0.1 * config.dt,
            locate_events: config.locate_events,
        };
        Stepper {
            inner: chassis_sim::Stepper::new(
                prepared.robot,
                prepared.drive,
                prepared.initial,
                settings,
            ),
            setpoints: prepared.setpoints,
            closed_loop,
            integrator: config.integrator,
            events: Vec::new(),
        }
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
        let t = self.time();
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

    /// The time in s.
    pub fn time(&self) -> f64 {
        self.inner.time()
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
        let o = self.inner.observe();
        let k = chassis_sim::Plant::mobility(self.inner.plant());
        let n = chassis_sim::Plant::wheels(self.inner.plant());
        out.t = o.t;
        out.pose = o.pose;
        refill(&mut out.eta, &o.eta[..k]);
        refill(&mut out.rim_speed, &o.rim_speed[..n]);
        refill(&mut out.force, &o.force[..n]);
        refill(&mut out.friction, &o.friction[..n]);
        refill(&mut out.stuck, &o.stuck[..n]);
        refill(&mut out.wheel_angle, &o.wheel_angle[..n]);
        let commands = if self.closed_loop { n } else { 0 };
        refill(&mut out.command, &o.command[..commands]);
    }

    /// Every mode switch so far, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Steps to exactly `stop > t` (see `step`), ending a step at every
    /// jump of a piecewise-constant setpoint on the way.
    fn advance_to(&mut self, stop: f64) -> Result<(), SimError> {
        while self.time() < stop {
            let t = self.time();
            let next = self.setpoints.partition_point(|&(ti, _)| ti <= t);
            if let Some(&(_, w)) = self.setpoints.get(next.saturating_sub(1)) {
                self.inner.set_drive(chassis_sim::Drive::Setpoint(w));
            }
            let end = match self.setpoints.get(next) {
                Some(&(jump, _)) if jump < stop => jump,
                _ => stop,
            };
            let events = &mut self.events;
            self.inner.advance_to(end, &mut |e| events.push(e))?;
        }
        Ok(())
    }

    /// The events so far, taken out.
    pub(crate) fn into_events(self) -> Vec<Event> {
        self.events
    }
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
    let (sample_times, stops) = schedule(config, breakpoints);
    let mut sample = Sample::default();
    stepper.sample_into(&mut sample);
    each(&sample);
    let mut next_sample = 1;
    for &stop in &stops[1..] {
        stepper.advance_to(stop)?;
        if next_sample < sample_times.len() && sample_times[next_sample] == stop {
            stepper.sample_into(&mut sample);
            each(&sample);
            next_sample += 1;
        }
    }
    Ok(stepper.into_events())
}

/// Output times `0, dt, 2 dt, .. <= duration` plus the duration itself, and
/// the stops: those with the breakpoints inside `(0, duration)`, sorted.
fn schedule(config: &SimConfig, breakpoints: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let count = (config.duration / config.dt + 1e-9).floor() as usize;
    let mut samples: Vec<f64> = (0..=count).map(|i| i as f64 * config.dt).collect();
    let last = *samples.last().unwrap_or(&0.0);
    if config.duration - last > 1e-9 * config.dt {
        samples.push(config.duration);
    } else if let Some(l) = samples.last_mut() {
        *l = l.min(config.duration);
    }
    let mut stops = samples.clone();
    let merge = 1e-12 * config.dt.max(config.duration);
    for &b in breakpoints {
        if b > 0.0 && b < config.duration && stops.iter().all(|&s| (s - b).abs() > merge) {
            stops.push(b);
        }
    }
    stops.sort_by(f64::total_cmp);
    (samples, stops)
}
