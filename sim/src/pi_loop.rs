//! The internal PI loop of paper Fig. 1 and 4: velocity errors to traction
//! forces, saturated at the motor's force limit, with anti-windup.
//!
//! Anti-windup is **conditional integration**: a channel's integrator holds
//! while a wheel it drives is saturated and the channel's error would push
//! that wheel further into saturation; otherwise it integrates the error.
//! Unlike back-calculation it needs no extra tracking gain, and it keeps the
//! loop's right-hand side piecewise smooth: the saturation of each wheel and
//! the sign of each channel's error are part of the simulator's mode, and
//! their switches are events located in time (see `hybrid/events.rs`).
//!
//! **Sliding along the limit.** A saturated wheel can sit where neither
//! choice is consistent: with its channels held its command falls back
//! inside the limit, and with them integrating it climbs straight back over
//! (`d_hold < 0 < d_int`, the rates of `Loop::slide_rates`). Switching between
//! the two would chatter at one instant. The exact (Filippov) solution is a
//! third state of the wheel: its force is the limit, its command stays on
//! the limit, and the channels it holds integrate the fraction
//! `lambda = -d_hold / (d_int - d_hold)` of their errors. It ends when
//! holding alone keeps the command beyond the limit (`d_hold` reaches 0:
//! saturated) or integrating alone brings it inside (`d_int` reaches 0:
//! linear). A wheel slides only when no other saturated wheel holds one of
//! its channels, so each held channel has one fraction; where two saturated
//! wheels share a held channel, the switches are taken as before.

use crate::real::Real;

/// What the loop's channels measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measured {
    /// `loop = body`: one channel per mobility velocity `eta` (for the
    /// paper `v`, then `omega`), the wheel forces allocated from the
    /// channels' outputs by least squares.
    Body,
    /// `loop = wheels`: one channel per actuated wheel on its rim speed,
    /// giving that wheel's force.
    Wheels,
}

/// The controller, numerically: `NC` channels driving `NA` wheels.
///
/// Gains per channel: for [`Measured::Body`] `kp` in N/(m/s) and
/// N m/(rad/s), `ki` in N/m and N m/rad; for [`Measured::Wheels`] `kp` in
/// N/(m/s), `ki` in N/m. `limit` (N, > 0, may be infinite) bounds every
/// wheel's traction force. `alloc[i][c]` is channel `c`'s share of wheel
/// `i`'s force: `pinv(force_map)` for the body loop (the least-squares
/// allocation of the generalised force `[F, tau]`), the identity for the
/// wheel loop; a steered robot's body loop allocates by the least squares
/// of its force map at its angles instead. Like the plant's arrays, `NC`
/// may bound the number of
/// channels, `channels` (for a plant that is [`Plant::BOUNDED`]); the padding
/// is zero. Otherwise `channels` is `NC`.
///
/// [`Plant::BOUNDED`]: crate::Plant::BOUNDED
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller<F, const NA: usize, const NC: usize> {
    pub measured: Measured,
    pub channels: usize,
    pub kp: [F; NC],
    pub ki: [F; NC],
    pub limit: F,
    pub alloc: [[F; NC]; NA],
}

impl<F, const NA: usize, const NC: usize> Controller<F, NA, NC> {
    /// The loop on `measured` with its first `channels` channels in use,
    /// the gains `[kp, ki]` per channel, the force limit and the allocation.
    pub fn new(
        measured: Measured,
        channels: usize,
        [kp, ki]: [[F; NC]; 2],
        limit: F,
        alloc: [[F; NC]; NA],
    ) -> Self {
        Controller {
            measured,
            channels,
            kp,
            ki,
            limit,
            alloc,
        }
    }
}

/// The saturation and anti-windup state of the loop, constant in a mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiMode<F, const NA: usize, const NC: usize> {
    /// Per wheel: `+1`/`-1` saturated at `+-limit`, `0` linear.
    pub sat: [i8; NA],
    /// Per channel: the integrator holds (conditional integration).
    pub hold: [bool; NC],
    /// Per channel: the sign of the error when the mode began, `0` if the
    /// channel cannot wind up (no saturated wheel depends on it).
    pub err_sign: [F; NC],
    /// Per wheel: saturated and sliding along its limit, the channels it
    /// holds integrating the fraction of their errors that keeps its
    /// command exactly on the limit (see the module docs).
    pub slide: [bool; NA],
    /// Per wheel: the value of its saturation event when the mode began, if
    /// negative (a command on the limit to rounding, at a switch decided by
    /// the rates of `slide_rates`); the event counts from there.
    pub sat_offset: [F; NA],
    /// Per wheel: the value of its `d_int` event when its slide began, if
    /// negative.
    pub slide_offset: [F; NA],
}

impl<F: Real, const NA: usize, const NC: usize> PiMode<F, NA, NC> {
    /// Every wheel linear, every integrator integrating.
    pub const LINEAR: PiMode<F, NA, NC> = PiMode {
        sat: [0; NA],
        hold: [false; NC],
        err_sign: [F::ZERO; NC],
        slide: [false; NA],
        sat_offset: [F::ZERO; NA],
        slide_offset: [F::ZERO; NA],
    };

    /// Whether some wheel slides along its force limit.
    #[inline(always)]
    pub fn slides(&self) -> bool {
        self.slide.iter().any(|&s| s)
    }
}

/// The controller at one evaluation: its allocation there (a steered
/// robot's changes with its angles) and the sizes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Loop<'a, F, const NA: usize, const NC: usize> {
    pub c: &'a Controller<F, NA, NC>,
    /// A channel output's share of each wheel's force here.
    pub alloc: &'a [[F; NC]; NA],
    /// Wheels and channels.
    pub n: usize,
    pub nc: usize,
}

impl<F: Real, const NA: usize, const NC: usize> Loop<'_, F, NA, NC> {
    /// The velocity errors `e = w - q` (paper Fig. 4) for the setpoint `w`,
    /// the mobility velocities `eta` and the rim speeds `rim`.
    #[inline(always)]
    pub fn errors<const K: usize>(&self, w: &[F; NC], eta: &[F; K], rim: &[F; NA]) -> [F; NC] {
        let nc = self.nc;
        let mut err = [F::ZERO; NC];
        match self.c.measured {
            Measured::Body => {
                for c in 0..nc {
                    err[c] = w[c] - eta[c];
                }
            }
            Measured::Wheels => {
                for c in 0..nc {
                    err[c] = w[c] - rim[c];
                }
            }
        }
        err
    }

    /// The unsaturated wheel commands `alloc (kp e + ki integral)`.
    #[inline(always)]
    pub fn commands(&self, err: &[F; NC], integral: &[F; NC]) -> [F; NA] {
        let (n, nc) = (self.n, self.nc);
        let mut out = [F::ZERO; NC];
        for c in 0..nc {
            out[c] = self.c.kp[c] * err[c] + self.c.ki[c] * integral[c];
        }
        let mut commands = [F::ZERO; NA];
        for i in 0..n {
            let mut u = F::ZERO;
            for c in 0..nc {
                u += self.alloc[i][c] * out[c];
            }
            commands[i] = u;
        }
        commands
    }

    /// The traction forces the mode's saturation gives the commands.
    #[inline(always)]
    pub fn forces(&self, commands: &[F; NA], mode: &PiMode<F, NA, NC>) -> [F; NA] {
        let mut force = [F::ZERO; NA];
        for i in 0..self.n {
            force[i] = if mode.sat[i] == 0 {
                commands[i]
            } else {
                F::of_sign(mode.sat[i]) * self.c.limit
            };
        }
        force
    }

    /// The mode the state is in: a wheel is saturated when its command
    /// exceeds the limit strictly; a channel holds when some saturated wheel
    /// it drives would be pushed further by integrating its error.
    pub fn mode(&self, err: &[F; NC], commands: &[F; NA]) -> PiMode<F, NA, NC> {
        let limit = self.c.limit;
        let mut sat = [0; NA];
        for i in 0..self.n {
            let u = commands[i];
            sat[i] = if u > limit {
                1
            } else if u < -limit {
                -1
            } else {
                0
            };
        }
        self.mode_with(err, sat, [false; NA])
    }

    /// The mode with the saturation `sat` and the sliding wheels `slide`
    /// given, the holds and error signs from them and `err`.
    pub fn mode_with(&self, err: &[F; NC], sat: [i8; NA], slide: [bool; NA]) -> PiMode<F, NA, NC> {
        let mut mode = PiMode::LINEAR;
        mode.sat = sat;
        mode.slide = slide;
        for c in 0..self.nc {
            for i in 0..self.n {
                let push = F::of_sign(sat[i]) * self.alloc[i][c] * self.c.ki[c];
                if push != F::ZERO {
                    // A zero error arms the event for the error leaving zero
                    // in the direction that would hold the integrator.
                    mode.err_sign[c] = if err[c] == F::ZERO {
                        -push.sign()
                    } else {
                        err[c].sign()
                    };
                    if push * err[c] > F::ZERO {
                        mode.hold[c] = true;
                    }
                }
            }
        }
        mode
    }

    /// Whether integrating channel `c`'s error pushes wheel `i`, saturated
    /// at `s`, further into saturation (the hold rule of `mode_with`).
    #[inline(always)]
    pub fn pushes(&self, i: usize, s: i8, c: usize, err: &[F; NC]) -> bool {
        F::of_sign(s) * self.alloc[i][c] * self.c.ki[c] * err[c] > F::ZERO
    }

    /// For wheel `i` of `mode`, saturated at `s`: `(d_hold, d_int)`, the
    /// rate of `s u_i` with the channels it holds held and with them
    /// integrating their whole errors, given the errors' rates `err_rate`.
    /// On the limit, `d_hold < 0 < d_int` is the sliding mode: either
    /// choice alone would leave the limit towards the other.
    pub fn slide_rates(
        &self,
        i: usize,
        err: &[F; NC],
        err_rate: &[F; NC],
        mode: &PiMode<F, NA, NC>,
    ) -> (F, F) {
        let s = mode.sat[i];
        let mut d_hold = F::ZERO;
        let mut gain = F::ZERO;
        for c in 0..self.nc {
            let a = self.alloc[i][c];
            let rate = if mode.hold[c] { F::ZERO } else { err[c] };
            d_hold += a * (self.c.kp[c] * err_rate[c] + self.c.ki[c] * rate);
            if self.pushes(i, s, c, err) {
                gain += a * self.c.ki[c] * err[c];
            }
        }
        let s = F::of_sign(s);
        (s * d_hold, s * (d_hold + gain))
    }

    /// The integrators' rates: the error, or 0 while holding; a channel held
    /// by a sliding wheel `i` integrates `lambda[i]` of it (Filippov's
    /// combination of holding and integrating that keeps the wheel's command
    /// on the limit).
    pub fn integral_rates(
        &self,
        err: &[F; NC],
        mode: &PiMode<F, NA, NC>,
        lambda: &[F; NA],
    ) -> [F; NC] {
        let mut rate = held_rates(err, mode, self.nc);
        for i in 0..self.n {
            if mode.slide[i] {
                for c in 0..self.nc {
                    if self.pushes(i, mode.sat[i], c, err) {
                        rate[c] = lambda[i] * err[c];
                    }
                }
            }
        }
        rate
    }
}

/// The integrators' rates with no wheel sliding along its limit: the error,
/// or 0 while holding (conditional integration).
#[inline(always)]
pub(crate) fn held_rates<F: Real, const NA: usize, const NC: usize>(
    err: &[F; NC],
    mode: &PiMode<F, NA, NC>,
    nc: usize,
) -> [F; NC] {
    let mut rate = [F::ZERO; NC];
    for c in 0..nc {
        rate[c] = if mode.hold[c] { F::ZERO } else { err[c] };
    }
    rate
}

/// The saturation switch's distance of a wheel with command `u` without the
/// mode's offset: `limit^2 - u^2` while linear, `s u - limit` while
/// saturated at `s`.
#[inline(always)]
pub(crate) fn saturation_value<F: Real>(limit: F, u: F, s: i8) -> F {
    if s == 0 {
        limit * limit - u * u
    } else {
        F::of_sign(s) * u - limit
    }
}
