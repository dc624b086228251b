//! The internal PI loop of paper Fig. 1 and 4: velocity errors to traction
//! forces, saturated at the motor's force limit, with anti-windup.
//!
//! Anti-windup is **conditional integration**: a channel's integrator holds
//! while a wheel it drives is saturated and the channel's error would push
//! that wheel further into saturation; otherwise it integrates the error.
//! Unlike back-calculation it needs no extra tracking gain, and it keeps the
//! loop's right-hand side piecewise smooth: the saturation of each wheel and
//! the sign of each channel's error are part of the simulator's mode, and
//! their switches are events located in time (see `hybrid.rs`).
//!
//! **Sliding along the limit.** A saturated wheel can sit where neither
//! choice is consistent: with its channels held its command falls back
//! inside the limit, and with them integrating it climbs straight back over
//! (`d_hold < 0 < d_int`, `PiLoop::slide_rates`). Switching between the
//! two would chatter at one instant. The exact (Filippov) solution is a
//! third state of the wheel: its force is the limit, its command stays on
//! the limit, and the channels it holds integrate the fraction
//! `lambda = -d_hold / (d_int - d_hold)` of their errors. It ends when
//! holding alone keeps the command beyond the limit (`d_hold` reaches 0:
//! saturated) or integrating alone brings it inside (`d_int` reaches 0:
//! linear). A wheel slides only when no other saturated wheel holds one of
//! its channels, so each held channel has one fraction; where two saturated
//! wheels share a held channel, the switches are taken as before.

use super::SimError;
use crate::model::LoopKind;
use nalgebra::DMatrix;

/// The controller of the model file's `controller` block, numerically.
///
/// Gains per channel (one value is shared by every channel): for
/// `LoopKind::Body` the channels are the mobility velocities `eta` (for the
/// paper `v` then `omega`; `kp` in N/(m/s) and N m/(rad/s), `ki` in N/m and
/// N m/rad); for `LoopKind::Wheels` the rim speeds of the actuated wheels
/// (`kp` in N/(m/s), `ki` in N/m). `force_limit` (N, > 0, may be infinite)
/// bounds every wheel's traction force.
#[derive(Clone, Debug, PartialEq)]
pub struct PiConfig {
    pub loop_kind: LoopKind,
    pub kp: Vec<f64>,
    pub ki: Vec<f64>,
    pub force_limit: f64,
}

/// The saturation and anti-windup state of the loop, constant in a mode.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PiMode {
    /// Per wheel: `+1`/`-1` saturated at `+-force_limit`, `0` linear.
    pub sat: Vec<i8>,
    /// Per channel: the integrator holds (conditional integration).
    pub hold: Vec<bool>,
    /// Per channel: the sign of the error when the mode began, `0` if the
    /// channel cannot wind up (no saturated wheel depends on it).
    pub err_sign: Vec<f64>,
    /// Per wheel: saturated and sliding along its limit, the channels it
    /// holds integrating the fraction of their errors that keeps its
    /// command exactly on the limit (see the module docs).
    pub slide: Vec<bool>,
    /// Per wheel: the value of its saturation event when the mode began, if
    /// negative (a command on the limit to rounding, at a switch decided by
    /// the rates of `slide_rates`); the event counts from there.
    pub sat_offset: Vec<f64>,
    /// Per wheel: the value of its `d_int` event when its slide began, if
    /// negative.
    pub slide_offset: Vec<f64>,
}

/// A [`PiConfig`] checked against a plant, with its setpoint.
#[derive(Clone, Debug)]
pub(crate) struct PiLoop {
    pub loop_kind: LoopKind,
    pub kp: Vec<f64>,
    pub ki: Vec<f64>,
    pub limit: f64,
    pub setpoint: Vec<f64>,
    /// A piecewise-constant setpoint's knots `(t_i, w_i)`; empty for a
    /// constant one. `setpoint` is the value of the interval being stepped.
    schedule: Vec<(f64, Vec<f64>)>,
    /// `wheels x channels`: a channel output's share of each wheel's force.
    /// `pinv(force_map)` for the body loop (least-squares allocation of the
    /// generalised force `[F, tau]`), the identity for the wheel loop.
    pub alloc: DMatrix<f64>,
}

impl PiLoop {
    /// Checks the gains and the setpoint against a plant with the given
    /// `force_map` (`k x wheels`).
    pub fn new(
        config: &PiConfig,
        setpoint: &[f64],
        force_map: &DMatrix<f64>,
    ) -> Result<PiLoop, SimError> {
        let (k, n) = force_map.shape();
        let (channels, what) = match config.loop_kind {
            LoopKind::Body => (k, "mobility velocities"),
            LoopKind::Wheels => (n, "actuated wheels"),
        };
        check_setpoint(setpoint, channels, what)?;
        let kp = broadcast("kp", &config.kp, channels)?;
        let ki = broadcast("ki", &config.ki, channels)?;
        if config.force_limit.is_nan() || config.force_limit <= 0.0 {
            return Err(SimError::new(format!(
                "`force_limit = {}` must be > 0",
                config.force_limit
            )));
        }
        let alloc = match config.loop_kind {
            LoopKind::Body => pseudo_inverse(force_map)?,
            LoopKind::Wheels => DMatrix::identity(n, n),
        };
        Ok(PiLoop {
            loop_kind: config.loop_kind,
            kp,
            ki,
            limit: config.force_limit,
            setpoint: setpoint.to_vec(),
            schedule: Vec::new(),
            alloc,
        })
    }

    /// Makes the setpoint piecewise constant through `knots` (see
    /// `Drive::ClosedLoopSchedule`), checking each value as `new` checks a
    /// constant one and the times as strictly increasing.
    pub fn schedule(&mut self, knots: &[(f64, Vec<f64>)]) -> Result<(), SimError> {
        let what = match self.loop_kind {
            LoopKind::Body => "mobility velocities",
            LoopKind::Wheels => "actuated wheels",
        };
        for (i, (t, w)) in knots.iter().enumerate() {
            if !t.is_finite() {
                return Err(SimError::new(format!(
                    "setpoint knot {i} is at t = {t}; times must be finite"
                )));
            }
            if i > 0 && *t <= knots[i - 1].0 {
                return Err(SimError::new(format!(
                    "setpoint knots are not increasing in time: knot {i} at t = {t} follows t = {}",
                    knots[i - 1].0
                )));
            }
            check_setpoint(w, self.channels(), what)?;
        }
        self.schedule = knots.to_vec();
        self.select(0.0);
        Ok(())
    }

    /// Sets `setpoint` to the scheduled value for the interval that starts
    /// at `t`, and returns the next knot's time after `t`, if any.
    pub fn select(&mut self, t: f64) -> Option<f64> {
        let next = self.schedule.partition_point(|&(ti, _)| ti <= t);
        if let Some((_, w)) = self.schedule.get(next.saturating_sub(1)) {
            self.setpoint.clone_from(w);
        }
        self.schedule.get(next).map(|&(ti, _)| ti)
    }

    pub fn channels(&self) -> usize {
        self.setpoint.len()
    }

    /// The velocity errors `e = w - q` (paper Fig. 4).
    pub fn errors(&self, eta: &[f64], rim_speed: &[f64]) -> Vec<f64> {
        let mut err = Vec::new();
        self.errors_into(eta, rim_speed, &mut err);
        err
    }

    /// [`PiLoop::errors`] into `out`, reusing its allocation.
    pub fn errors_into(&self, eta: &[f64], rim_speed: &[f64], out: &mut Vec<f64>) {
        let measured = match self.loop_kind {
            LoopKind::Body => eta,
            LoopKind::Wheels => rim_speed,
        };
        out.clear();
        out.extend(self.setpoint.iter().zip(measured).map(|(w, q)| w - q));
    }

    /// The unsaturated wheel commands `alloc (kp e + ki integral)`.
    pub fn commands(&self, err: &[f64], integral: &[f64]) -> Vec<f64> {
        let mut commands = Vec::new();
        self.commands_into(err, integral, &mut commands);
        commands
    }

    /// [`PiLoop::commands`] into `out`, reusing its allocation.
    pub fn commands_into(&self, err: &[f64], integral: &[f64], out: &mut Vec<f64>) {
        let channel = |c: usize| self.kp[c] * err[c] + self.ki[c] * integral[c];
        out.clear();
        out.extend((0..self.alloc.nrows()).map(|i| {
            (0..self.channels())
                .map(|c| self.alloc[(i, c)] * channel(c))
                .sum::<f64>()
        }));
    }

    /// The traction forces the mode's saturation gives the commands, into
    /// `out`.
    pub fn forces_into(&self, commands: &[f64], mode: &PiMode, out: &mut Vec<f64>) {
        out.clear();
        out.extend(commands.iter().zip(&mode.sat).map(|(&u, &s)| {
            if s == 0 {
                u
            } else {
                f64::from(s) * self.limit
            }
        }));
    }

    /// The mode the state is in: a wheel is saturated when its command
    /// exceeds the limit strictly; a channel holds when some saturated wheel
    /// it drives would be pushed further by integrating its error.
    pub fn mode(&self, err: &[f64], commands: &[f64]) -> PiMode {
        let sat = commands
            .iter()
            .map(|&u| {
                if u > self.limit {
                    1
                } else if u < -self.limit {
                    -1
                } else {
                    0
                }
            })
            .collect();
        self.mode_with(err, sat, vec![false; commands.len()])
    }

    /// The mode with the saturation `sat` and the sliding wheels `slide`
    /// given, the holds and error signs from them and `err`.
    pub fn mode_with(&self, err: &[f64], sat: Vec<i8>, slide: Vec<bool>) -> PiMode {
        let mut hold = vec![false; self.channels()];
        let mut err_sign = vec![0.0; self.channels()];
        for c in 0..self.channels() {
            for (i, &s) in sat.iter().enumerate() {
                let push = f64::from(s) * self.alloc[(i, c)] * self.ki[c];
                if push != 0.0 {
                    // A zero error arms the event for the error leaving zero
                    // in the direction that would hold the integrator.
                    err_sign[c] = if err[c] == 0.0 {
                        -sign(push)
                    } else {
                        sign(err[c])
                    };
                    if push * err[c] > 0.0 {
                        hold[c] = true;
                    }
                }
            }
        }
        let sat_offset = vec![0.0; sat.len()];
        let slide_offset = vec![0.0; sat.len()];
        PiMode {
            sat,
            hold,
            err_sign,
            slide,
            sat_offset,
            slide_offset,
        }
    }

    /// Whether integrating channel `c`'s error pushes wheel `i`, saturated
    /// at `s`, further into saturation (the hold rule of `mode_with`).
    pub fn pushes(&self, i: usize, s: i8, c: usize, err: &[f64]) -> bool {
        f64::from(s) * self.alloc[(i, c)] * self.ki[c] * err[c] > 0.0
    }

    /// For wheel `i` of `mode`, saturated at `s`: `(d_hold, d_int)`, the
    /// rate of `s u_i` with the channels it holds held and with them
    /// integrating their whole errors, given the errors' rates `err_rate`.
    /// On the limit, `d_hold < 0 < d_int` is the sliding mode: either
    /// choice alone would leave the limit towards the other.
    pub fn slide_rates(
        &self,
        i: usize,
        err: &[f64],
        err_rate: &[f64],
        mode: &PiMode,
    ) -> (f64, f64) {
        let s = mode.sat[i];
        let mut d_hold = 0.0;
        let mut gain = 0.0;
        for c in 0..self.channels() {
            let a = self.alloc[(i, c)];
            let rate = if mode.hold[c] { 0.0 } else { err[c] };
            d_hold += a * (self.kp[c] * err_rate[c] + self.ki[c] * rate);
            if self.pushes(i, s, c, err) {
                gain += a * self.ki[c] * err[c];
            }
        }
        let s = f64::from(s);
        (s * d_hold, s * (d_hold + gain))
    }

    /// The integrators' rates into `out`: the error, or 0 while holding; a
    /// channel held by a sliding wheel `i` integrates `lambda[i]` of it
    /// (Filippov's combination of holding and integrating that keeps the
    /// wheel's command on the limit).
    pub fn integral_rates(&self, err: &[f64], mode: &PiMode, lambda: &[f64], out: &mut [f64]) {
        for (c, rate) in out.iter_mut().enumerate() {
            *rate = if mode.hold[c] { 0.0 } else { err[c] };
        }
        for (i, &l) in lambda.iter().enumerate() {
            if mode.slide[i] {
                for (c, rate) in out.iter_mut().enumerate() {
                    if self.pushes(i, mode.sat[i], c, err) {
                        *rate = l * err[c];
                    }
                }
            }
        }
    }

    /// The saturation switch's distance for each wheel, without the mode's
    /// offset: `limit^2 - u^2` while linear, `s u - limit` while saturated
    /// at `s`.
    pub fn saturation_values<'a>(
        &'a self,
        commands: &'a [f64],
        mode: &'a PiMode,
    ) -> impl Iterator<Item = f64> + 'a {
        commands.iter().zip(&mode.sat).map(|(&u, &s)| {
            if s == 0 {
                self.limit * self.limit - u * u
            } else {
                f64::from(s) * u - self.limit
            }
        })
    }

    /// Event functions of the mode, each `>= 0` inside it: per wheel the
    /// saturation switch's distance (counted from its offset), or for a
    /// sliding wheel `-d_hold`; then per channel that can wind up its error
    /// times the error's sign at the mode's start; then per wheel `d_int`
    /// while sliding, `+inf` otherwise. `slide` holds each wheel's
    /// `slide_rates` (read for the sliding ones only).
    pub fn event_values(
        &self,
        err: &[f64],
        commands: &[f64],
        mode: &PiMode,
        slide: &[(f64, f64)],
        out: &mut Vec<f64>,
    ) {
        for (i, v) in self.saturation_values(commands, mode).enumerate() {
            let v = if mode.slide[i] { -slide[i].0 } else { v };
            out.push(v - mode.sat_offset[i]);
        }
        for (&e, &sign) in err.iter().zip(&mode.err_sign) {
            out.push(sign * e);
        }
        for (i, &sliding) in mode.slide.iter().enumerate() {
            out.push(if sliding {
                slide[i].1 - mode.slide_offset[i]
            } else {
                f64::INFINITY
            });
        }
    }
}

/// `-1`, `0` or `1` (unlike `f64::signum`, zero maps to zero).
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

fn check_setpoint(setpoint: &[f64], channels: usize, what: &str) -> Result<(), SimError> {
    if setpoint.len() != channels {
        return Err(SimError::new(format!(
            "the setpoint has {} values; the loop needs one per channel ({channels} {what})",
            setpoint.len()
        )));
    }
    if let Some(bad) = setpoint.iter().find(|s| !s.is_finite()) {
        return Err(SimError::new(format!(
            "setpoint value {bad} is not a finite number"
        )));
    }
    Ok(())
}

fn broadcast(name: &str, gains: &[f64], channels: usize) -> Result<Vec<f64>, SimError> {
    let gains = match gains.len() {
        1 => vec![gains[0]; channels],
        n if n == channels => gains.to_vec(),
        n => {
            return Err(SimError::new(format!(
                "`{name}` has {n} gains; give one, or one per channel ({channels})"
            )))
        }
    };
    if let Some(bad) = gains.iter().find(|g| !g.is_finite() || **g < 0.0) {
        return Err(SimError::new(format!(
            "`{name}` gain {bad} must be a finite number >= 0"
        )));
    }
    Ok(gains)
}

/// Moore-Penrose pseudo-inverse with a tolerance relative to the largest
/// singular value.
pub(crate) fn pseudo_inverse(a: &DMatrix<f64>) -> Result<DMatrix<f64>, SimError> {
    let (r, c) = a.shape();
    if r == 0 || c == 0 {
        return Ok(DMatrix::zeros(c, r));
    }
    let svd = a.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let tol = largest * f64::EPSILON * r.max(c) as f64;
    svd.pseudo_inverse(tol)
        .map_err(|e| SimError::new(format!("pseudo-inverse failed: {e}")))
}
