//! The stepping loop: RK4 or Dormand-Prince between mode switches, with the
//! switches located in time by root finding on the step size.
//!
//! A step from `t` of size `h` is taken in the current mode; if some event
//! function (`hybrid.rs`) is negative at its end, the earliest zero of their
//! minimum `g(tau)`, each value taken after a step of size `tau` from `t`
//! with the same method, is bracketed by the Illinois method to
//! `1e-13 h`; the step is redone to the bracket's far end (where the
//! switching condition holds strictly), the mode is re-resolved there, and
//! the remainder of the step follows in the new mode. Output samples and
//! input breakpoints are step boundaries. [`Stepper`] holds a run between
//! steps; `simulate` drives one from stop to stop.

use super::dopri::dopri_step;
use super::hybrid::{Full, Mode, Origin, Point, System};
use super::pi_loop::sign;
use super::rk4::rk4_step;
use super::simulate::{
    check_config, prepare, Event, EventKind, Integrator, Sample, Scenario, SimConfig,
};
use super::{Plant, SimError};

/// Switches at one instant beyond this many mean the modes chatter.
const MAX_SWITCHES_AT_ONCE: usize = 64;

/// More switches than this in one run mean the modes chatter (Zeno-like
/// sequences of ever closer events).
const MAX_SWITCHES: usize = 1_000_000;

/// Relative width of a located event's bracket, in units of the step.
const EVENT_TOL: f64 = 1e-13;

/// A simulation advanced one step at a time: the robot's state, its mode,
/// the time and the mode switches so far. [`simulate`](super::simulate)
/// runs one from `t = 0` to the duration; a caller that wants to time, or
/// drive, single steps uses it directly.
#[derive(Clone)]
pub struct Stepper<'a> {
    system: System<'a>,
    mode: Mode,
    /// The reduced state `[pose, z, wheel angles, integrals]` of `mode`.
    y: Vec<f64>,
    t: f64,
    events: Vec<Event>,
    guard: SwitchGuard,
    integration: Integration,
    locate_events: bool,
    work: Work,
}

/// The buffers the stepping loop reuses, so that a step allocates nothing
/// once they have been filled.
#[derive(Clone, Default)]
struct Work {
    point: Point,
    /// The integrator's stages.
    stages: Vec<f64>,
    /// The state at the end of a trial step.
    y_end: Vec<f64>,
    /// The state after a trial step of an event search.
    y_tau: Vec<f64>,
    /// The event values at a step's start or end.
    g: Vec<f64>,
    /// The event values at a trial time of an event search.
    values: Vec<f64>,
    /// The events that fired in the last trial step.
    triggered: Vec<usize>,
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
        let (system, initial, _) = prepare(plant, scenario)?;
        Stepper::start(system, initial, config)
    }

    /// The stepper of `system` from `initial` at `t = 0`.
    pub(crate) fn start(
        system: System<'a>,
        initial: Full,
        config: &SimConfig,
    ) -> Result<Stepper<'a>, SimError> {
        let rim = system.rim_speeds(&initial.eta, &vec![false; system.n]);
        let dir: Vec<f64> = rim.iter().map(|&v| sign(v)).collect();
        let origin = Origin {
            stuck: &vec![false; system.n],
            dir: &dir,
            y: None,
            pi: None,
        };
        let (mode, y) = system.resolve(0.0, &initial, &origin)?;
        let work = Work::sized(&system, &mode, &y);
        Ok(Stepper {
            system,
            mode,
            y,
            t: 0.0,
            events: Vec::new(),
            guard: SwitchGuard::default(),
            integration: Integration::new(config),
            locate_events: config.locate_events,
            work,
        })
    }

    /// Advances the simulation by `dt` seconds: RK4 in equal steps no
    /// longer than its `step` (one step for `dt <= step`), Dormand-Prince
    /// with step-size control to exactly `t + dt`; mode switches inside are
    /// located and handled as in `simulate`. Errors when `dt` is not a
    /// positive finite number that advances the time, and as `simulate`
    /// does (chattering modes, a state no longer finite). An open-loop
    /// force's knots should fall on step ends, which `simulate` ensures
    /// by stopping there: RK4 across a kink loses its order.
    pub fn step(&mut self, dt: f64) -> Result<(), SimError> {
        let stop = self.t + dt;
        if !(dt.is_finite() && dt > 0.0 && stop > self.t) {
            return Err(SimError::new(format!(
                "the step dt = {dt} must be > 0 and advance the time t = {} s",
                self.t
            )));
        }
        if let Integrator::Rk4 { step } = self.integration.integrator {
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
        self.t
    }

    /// The state now.
    pub fn sample(&self) -> Sample {
        let mut sample = Sample::default();
        let mut point = Point::default();
        self.fill(&mut sample, &mut point);
        sample
    }

    /// [`Stepper::sample`] into `out`, reusing its buffers (and the
    /// stepper's own), so that sampling allocates nothing once `out` has
    /// been filled once.
    pub fn sample_into(&mut self, out: &mut Sample) {
        let mut point = std::mem::take(&mut self.work.point);
        self.fill(out, &mut point);
        self.work.point = point;
    }

    fn fill(&self, out: &mut Sample, point: &mut Point) {
        self.system
            .evaluate_into(&self.mode, self.t, &self.y, point, None);
        out.t = self.t;
        out.pose = [self.y[0], self.y[1], self.y[2]];
        out.eta.clone_from(&point.eta);
        out.rim_speed.clone_from(&point.rim);
        out.force.clone_from(&point.force);
        out.friction.clone_from(&point.friction);
        out.stuck.clone_from(&self.mode.stuck);
        out.wheel_angle.clear();
        out.wheel_angle
            .extend_from_slice(self.system.wheel_angles(&self.mode, &self.y));
        out.command.clone_from(&point.commands);
    }

    /// Every mode switch so far, in time order.
    pub fn events(&self) -> &[Event] {
        &self.events
    }

    /// Re-resolves the mode at the current time, counting the switch
    /// against chattering.
    fn switch_mode(&mut self) -> Result<(), SimError> {
        switch(
            &self.system,
            &mut self.mode,
            &mut self.y,
            self.t,
            &mut self.events,
        )?;
        self.guard.record(self.t)
    }

    /// Steps to exactly `stop > t` (see `step`), ending a step at every
    /// jump of a piecewise-constant setpoint on the way.
    fn advance_to(&mut self, stop: f64) -> Result<(), SimError> {
        while self.t < stop {
            let end = match self.system.select_setpoint(self.t) {
                Some(jump) if jump < stop => jump,
                _ => stop,
            };
            self.advance_within(end)?;
        }
        Ok(())
    }

    /// Steps to exactly `stop > t` with the forcing of `[t, stop]`.
    fn advance_within(&mut self, stop: f64) -> Result<(), SimError> {
        let grid = self.integration.grid(self.t, stop);
        let mut grid_index = 1;
        while self.t < stop {
            let work = &mut self.work;
            self.system
                .event_values(&self.mode, self.t, &self.y, &mut work.point, &mut work.g);
            if work.g.iter().any(|&v| v < 0.0) {
                self.switch_mode()?;
                continue;
            }
            let t = self.t;
            let target = match &grid {
                Some(points) => {
                    while points.point(grid_index) <= t {
                        grid_index += 1;
                    }
                    points.point(grid_index)
                }
                None => stop,
            };
            let h = self
                .integration
                .step(&self.system, &self.mode, t, &self.y, target, work)?;
            let end = if h == target - t { target } else { t + h };
            self.system
                .event_values(&self.mode, end, &work.y_end, &mut work.point, &mut work.g);
            work.triggered.clear();
            work.triggered
                .extend((0..work.g.len()).filter(|&j| work.g[j] < 0.0));
            if work.triggered.is_empty() {
                self.t = end;
                std::mem::swap(&mut self.y, &mut work.y_end);
                self.integration.accept();
                continue;
            }
            if self.locate_events {
                let tau = locate(
                    &self.system,
                    &self.mode,
                    &self.integration,
                    t,
                    &self.y,
                    h,
                    work,
                )?;
                if tau >= h {
                    self.t = end;
                    std::mem::swap(&mut self.y, &mut work.y_end);
                } else {
                    work.fixed_step(
                        self.integration.integrator,
                        &self.system,
                        &self.mode,
                        t,
                        &self.y,
                        tau,
                    );
                    std::mem::swap(&mut self.y, &mut work.y_tau);
                    self.t = (t + tau).min(end);
                }
            } else {
                self.t = end;
                std::mem::swap(&mut self.y, &mut work.y_end);
            }
            self.integration.accept();
            check_finite(&self.y, self.t)?;
            self.switch_mode()?;
        }
        self.t = stop;
        check_finite(&self.y, self.t)
    }
}

/// RK4 steps one `Stepper::step` may take.
const MAX_STEPS_AT_ONCE: f64 = 1e9;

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
    Ok(stepper.events)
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

/// Re-resolves the mode at `t` and records what changed.
fn switch(
    system: &System,
    mode: &mut Mode,
    y: &mut Vec<f64>,
    t: f64,
    events: &mut Vec<Event>,
) -> Result<(), SimError> {
    let full = system.expand(mode, y);
    let origin = Origin {
        stuck: &mode.stuck,
        dir: &mode.dir,
        y: Some(y),
        pi: mode.pi.as_ref(),
    };
    let (next, reduced) = system.resolve(t, &full, &origin)?;
    let mut push = |kind, index| events.push(Event { t, kind, index });
    for i in 0..system.n {
        match (mode.stuck[i], next.stuck[i]) {
            (false, true) => push(EventKind::Stick, i),
            (true, false) => push(EventKind::Breakaway, i),
            (false, false) if mode.dir[i] * next.dir[i] < 0.0 => push(EventKind::Reverse, i),
            _ => {}
        }
    }
    if let (Some(old), Some(new)) = (&mode.pi, &next.pi) {
        for (i, (&a, &b)) in old.sat.iter().zip(&new.sat).enumerate() {
            if a != b {
                push(
                    if b == 0 {
                        EventKind::Desaturate
                    } else {
                        EventKind::Saturate
                    },
                    i,
                );
            }
        }
        for (i, (&a, &b)) in old.slide.iter().zip(&new.slide).enumerate() {
            if a != b {
                push(
                    if b {
                        EventKind::Slide
                    } else {
                        EventKind::EndSlide
                    },
                    i,
                );
            }
        }
        for (c, (&a, &b)) in old.hold.iter().zip(&new.hold).enumerate() {
            if a != b {
                push(
                    if b {
                        EventKind::Hold
                    } else {
                        EventKind::Release
                    },
                    c,
                );
            }
        }
    }
    *y = reduced;
    *mode = next;
    Ok(())
}

/// Counts mode switches to turn chattering into an error.
#[derive(Clone, Default)]
struct SwitchGuard {
    total: usize,
    at_once: usize,
    last: Option<f64>,
}

impl SwitchGuard {
    fn record(&mut self, t: f64) -> Result<(), SimError> {
        self.total += 1;
        match self.last {
            Some(last) if t - last <= 1e-12 * (1.0 + t.abs()) => self.at_once += 1,
            _ => self.at_once = 1,
        }
        self.last = Some(t);
        if self.at_once > MAX_SWITCHES_AT_ONCE {
            return Err(SimError::new(format!(
                "the stick/slip and controller modes do not settle at t = {t} s (more than {MAX_SWITCHES_AT_ONCE} switches at one instant)"
            )));
        }
        if self.total > MAX_SWITCHES {
            return Err(SimError::new(format!(
                "more than {MAX_SWITCHES} mode switches by t = {t} s; the modes chatter"
            )));
        }
        Ok(())
    }
}

fn check_finite(y: &[f64], t: f64) -> Result<(), SimError> {
    if y.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SimError::new(format!(
            "the state is no longer finite at t = {t} s"
        )))
    }
}

/// The earliest `tau` in `(0, h]` where one of the `work.triggered` event
/// functions is negative, to within `EVENT_TOL h`: the far end of an
/// Illinois (modified regula falsi) bracket on their minimum.
fn locate(
    system: &System,
    mode: &Mode,
    stepper: &Integration,
    t: f64,
    y: &[f64],
    h: f64,
    work: &mut Work,
) -> Result<f64, SimError> {
    let mut g = |tau: f64| {
        work.fixed_step(stepper.integrator, system, mode, t, y, tau);
        system.event_values(
            mode,
            t + tau,
            &work.y_tau,
            &mut work.point,
            &mut work.values,
        );
        work.triggered
            .iter()
            .map(|&j| work.values[j])
            .fold(f64::INFINITY, f64::min)
    };
    let (mut a, mut fa) = (0.0, g(0.0));
    let (mut b, mut fb) = (h, g(h));
    if fa < 0.0 {
        return Ok(0.0);
    }
    if fb >= 0.0 {
        return Ok(h);
    }
    let tol = EVENT_TOL * h;
    let mut side = 0;
    for _ in 0..200 {
        if b - a <= tol {
            break;
        }
        let mut c = if fa - fb > 0.0 {
            a + fa * (b - a) / (fa - fb)
        } else {
            0.5 * (a + b)
        };
        c = c.clamp(a + 0.25 * tol, b - 0.25 * tol);
        let fc = g(c);
        if !fc.is_finite() {
            return Err(SimError::new(format!(
                "an event function is not finite at t = {} s",
                t + c
            )));
        }
        if fc < 0.0 {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(b)
}

/// The ends of `count` equal RK4 steps from `t` to `stop`, computed as
/// they are needed (a long step holds many).
struct Grid {
    t: f64,
    h: f64,
    count: usize,
    stop: f64,
}

impl Grid {
    /// The end of the `j`-th step (`j >= 1`): `t + j h`, exactly `stop`
    /// from the last on.
    fn point(&self, j: usize) -> f64 {
        if j < self.count {
            self.t + j as f64 * self.h
        } else {
            self.stop
        }
    }
}

/// The integrator and its step-size state.
#[derive(Clone)]
struct Integration {
    integrator: Integrator,
    /// Dormand-Prince: the step size to try next.
    h: f64,
    /// Dormand-Prince: the step size to continue with after `accept`.
    next_h: f64,
}

impl Integration {
    fn new(config: &SimConfig) -> Integration {
        let h = 0.1 * config.dt;
        Integration {
            integrator: config.integrator,
            h,
            next_h: h,
        }
    }

    /// RK4: the equal sub-steps of `[t, stop]`, each at most `step`.
    /// Dormand-Prince: none (adaptive).
    fn grid(&self, t: f64, stop: f64) -> Option<Grid> {
        match self.integrator {
            Integrator::Rk4 { step } => {
                let count = ((stop - t) / step - 1e-9).ceil().max(1.0) as usize;
                Some(Grid {
                    t,
                    h: (stop - t) / count as f64,
                    count,
                    stop,
                })
            }
            Integrator::DormandPrince { .. } => None,
        }
    }

    /// One step from `t` in `mode` that ends at or before `target`: RK4
    /// exactly to `target`; Dormand-Prince with step-size control (rejected
    /// steps are retried smaller). Returns the step size; the state goes to
    /// `work.y_end`.
    fn step(
        &mut self,
        system: &System,
        mode: &Mode,
        t: f64,
        y: &[f64],
        target: f64,
        work: &mut Work,
    ) -> Result<f64, SimError> {
        let Work {
            point,
            stages,
            y_end: out,
            ..
        } = work;
        let mut f = |t: f64, y: &[f64], dy: &mut [f64]| {
            system.evaluate_into(mode, t, y, point, Some(dy));
        };
        out.resize(y.len(), 0.0);
        match self.integrator {
            Integrator::Rk4 { .. } => {
                let h = target - t;
                rk4_step(&mut f, t, y, h, out, stages);
                Ok(h)
            }
            Integrator::DormandPrince { rtol, atol } => loop {
                let remaining = target - t;
                let clamped = self.h >= remaining * (1.0 - 1e-9);
                let h = if clamped { remaining } else { self.h };
                let err = dopri_step(&mut f, t, y, h, rtol, atol, out, stages);
                let factor = if err == 0.0 {
                    5.0
                } else {
                    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
                };
                if err <= 1.0 {
                    self.next_h = if clamped {
                        self.h.max(h * factor)
                    } else {
                        h * factor
                    };
                    return Ok(h);
                }
                if !err.is_finite() {
                    self.h = 0.2 * h;
                } else {
                    self.h = h * factor;
                }
                if self.h <= 1e-15 * (1.0 + t.abs()) {
                    return Err(SimError::new(format!(
                        "the step size underflowed at t = {t} s"
                    )));
                }
            },
        }
    }

    /// Commits the step-size proposal of the last accepted step.
    fn accept(&mut self) {
        self.h = self.next_h;
    }
}

impl Work {
    /// The buffers filled to their sizes for `mode` at `y`, so that neither
    /// the stepper nor a clone of it allocates in its first step.
    fn sized(system: &System, mode: &Mode, y: &[f64]) -> Work {
        let mut work = Work::default();
        system.event_values(mode, 0.0, y, &mut work.point, &mut work.g);
        work.values = work.g.clone();
        work.stages = vec![0.0; 8 * y.len()];
        work.y_end = y.to_vec();
        work.y_tau = y.to_vec();
        work
    }

    /// One step of size `tau` without error control (for event location),
    /// into `y_tau`.
    fn fixed_step(
        &mut self,
        integrator: Integrator,
        system: &System,
        mode: &Mode,
        t: f64,
        y: &[f64],
        tau: f64,
    ) {
        let Work {
            point,
            stages,
            y_tau: out,
            ..
        } = self;
        let mut f = |t: f64, y: &[f64], dy: &mut [f64]| {
            system.evaluate_into(mode, t, y, point, Some(dy));
        };
        out.resize(y.len(), 0.0);
        match integrator {
            Integrator::Rk4 { .. } => rk4_step(&mut f, t, y, tau, out, stages),
            Integrator::DormandPrince { rtol, atol } => {
                dopri_step(&mut f, t, y, tau, rtol, atol, out, stages);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{SwitchGuard, MAX_SWITCHES_AT_ONCE};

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
        assert!(
            err.message.contains("do not settle at t = 0.25"),
            "{}",
            err.message
        );
    }
}
