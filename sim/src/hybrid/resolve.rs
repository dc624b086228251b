//! Mode resolution at a switch: the next mode decided from the state alone.
//!
//! Where the stepper located an event, `System::resolve` decides the next
//! mode from the state alone: the stuck candidates are the wheels stuck
//! before plus the slipping wheels whose rim speed has reached zero; while some candidate needs more than `F_s`, the one that
//! exceeds it most breaks away and slides in the direction of its required
//! force (against which friction then acts with `F_s`). A wheel that sticks
//! with zero net excitation needs zero force and stays put, so modes do not
//! chatter.
//!
//! A mode switch decides on the state its event was found on: when the
//! stuck set does not change, the reduced state is kept as it is, and the
//! new mode's event offsets are measured on the very state it starts from.
//! A round trip through full coordinates moves a force or a rim speed by
//! rounding, which at a breakaway beside a stuck wheel was enough to stick
//! and break away again at one instant.

use super::dynamics::Point;
use super::{Mode, System};
use crate::drive::Inputs;
use crate::friction;
use crate::pi_loop::{saturation_value, Loop, PiMode};
use crate::plant::Plant;
use crate::real::Real;
use crate::state::{Full, Reduced};

/// The mode a switch comes from: its stuck set, its sliding directions,
/// the reduced state in it and its controller mode (no state and no
/// controller mode at the start of a run).
pub(crate) struct Origin<'a, F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    pub stuck: &'a [bool; NA],
    pub dir: &'a [F; NA],
    pub y: Option<&'a Reduced<F, K, NA, NC, NB>>,
    pub pi: Option<&'a PiMode<F, NA, NC>>,
}

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    System<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    /// The mode the state `full` is in at time `t`, coming from `from` (see
    /// the module docs), and the state reduced to the mode's coordinates:
    /// the one its event offsets were measured at.
    pub fn resolve(
        &self,
        t: F,
        full: &Full<F, K, NA, NC, NB>,
        from: &Origin<F, K, NA, NC, NB>,
    ) -> (Mode<F, K, NA, NC>, Reduced<F, K, NA, NC, NB>) {
        let mut fresh = None;
        let angles = self.angles(&full.angles, &mut fresh);
        let steering = self.steering(t);
        let mut pi_mode = PiMode::LINEAR;
        let moving = self.moving_alloc(angles);
        let closed = self
            .closed(moving.as_ref(), angles, &steering)
            .filter(|_| self.closed_loop());
        if let Some((pi, w, _)) = &closed {
            let rim = self.rim_speeds(&full.eta, angles, from.stuck);
            let err = pi.errors(w, &full.eta, &rim);
            pi_mode = pi.mode(&err, &pi.commands(&err, &full.integral));
        }
        let Some(laws) = &self.friction else {
            let mut mode = self.build_mode([false; NA], [F::ZERO; NA], pi_mode, &full.angles);
            let y = match from.y {
                Some(y) => *y,
                None => self.reduce(&mode, full),
            };
            self.settle_limits(t, &mut mode, &y, from);
            return (mode, y);
        };
        let mut settled = self.settle_friction(laws, t, full, from, pi_mode);
        if let Some((pi, _, _)) = &closed {
            for _pass in 0..2 {
                let point = &settled.2;
                let next = pi.mode(&point.err, &point.commands);
                if next == pi_mode {
                    break;
                }
                pi_mode = next;
                settled = self.settle_friction(laws, t, full, from, pi_mode);
            }
        }
        let (mut mode, y, _) = settled;
        self.settle_limits(t, &mut mode, &y, from);
        (mode, y)
    }

    /// The friction part of `resolve` for a given controller mode: the
    /// candidates stick unless they need more than `F_s`; the one exceeding
    /// it most breaks away first, and the rest are re-solved.
    fn settle_friction(
        &self,
        laws: &[friction::Forces<F>; NA],
        t: F,
        full: &Full<F, K, NA, NC, NB>,
        from: &Origin<F, K, NA, NC, NB>,
        pi_mode: PiMode<F, NA, NC>,
    ) -> (
        Mode<F, K, NA, NC>,
        Reduced<F, K, NA, NC, NB>,
        Point<F, K, NA, NC>,
    ) {
        let n = self.n();
        let angles = &full.angles;
        let rim = self.rim_speeds(&full.eta, self.angles(angles, &mut None), from.stuck);
        let mut set = [false; NA];
        let mut dirs = [F::ZERO; NA];
        for i in 0..n {
            set[i] = from.stuck[i] || from.dir[i] * rim[i] <= F::ZERO;
            dirs[i] = if set[i] { F::ZERO } else { from.dir[i] };
        }
        // The same stuck set has the same basis: the state an event was
        // found on is kept as it is, so that the decisions here agree with
        // that event's sign (a round trip through full coordinates would
        // move the forces by rounding, and a stuck wheel at its breakaway
        // force could then hold here and fire again at once).
        let reduce_from = |mode: &Mode<F, K, NA, NC>| match from.y {
            Some(y) if mode.stuck == *from.stuck => *y,
            _ => self.reduce(mode, full),
        };
        let mut mode = self.build_mode(set, dirs, pi_mode, angles);
        let mut y = reduce_from(&mode);
        let mut point = self.evaluate::<false>(&mode, t, &y, true);
        // Each pass frees one wheel, so `n` passes settle every set.
        for _pass in 0..n {
            let mut worst: Option<(usize, F)> = None;
            for i in 0..n {
                let excess = point.friction[i].abs() - laws[i].f_s;
                let beyond = match worst {
                    None => true,
                    Some((_, w)) => excess >= w,
                };
                if set[i] && excess > F::ZERO && beyond {
                    worst = Some((i, excess));
                }
            }
            let Some((i, _)) = worst else { break };
            set[i] = false;
            dirs[i] = point.friction[i].signum();
            mode = self.build_mode(set, dirs, pi_mode, angles);
            y = reduce_from(&mode);
            point = self.evaluate::<false>(&mode, t, &y, true);
        }
        for i in 0..n {
            if !set[i] {
                mode.rim_offset[i] = (dirs[i] * point.rim[i]).min(F::ZERO);
            }
        }
        (mode, y, point)
    }

    /// The controller part of `resolve` for the wheels on their force
    /// limit: those that were sliding along it, or whose saturation just
    /// switched. The rates of `Loop::slide_rates` decide, not the command
    /// itself, which sits on the limit to rounding: with the channels held
    /// the command stays beyond it (saturated), with them integrating it
    /// comes back inside (linear), or neither, and the wheel slides along
    /// the limit. A wheel that was sliding is decided on the rates of the
    /// mode it slid in, the values its events saw. A wheel slides only when
    /// no other saturated wheel holds a channel it holds, so that each held
    /// channel has one integration fraction. Then the offsets of the
    /// controller's wheel events are measured on `y`.
    fn settle_limits(
        &self,
        t: F,
        mode: &mut Mode<F, K, NA, NC>,
        y: &Reduced<F, K, NA, NC, NB>,
        from: &Origin<F, K, NA, NC, NB>,
    ) {
        let Some(prev) = from.pi else {
            return;
        };
        if !self.closed_loop() {
            return;
        }
        let mut fresh = None;
        let angles = self.angles(&y.angles, &mut fresh);
        let moving = self.moving_alloc(angles);
        let Some((pi, _, _)) = self.closed(moving.as_ref(), angles, &self.steering(t)) else {
            return;
        };
        let n = self.n();
        let mut current = mode.pi;
        mode.pi = *prev;
        let before = self.evaluate::<false>(mode, t, y, true);
        let err = before.err;
        for i in 0..n {
            if prev.slide[i] {
                current = limit_decision(&pi, &err, &current, (i, prev.sat[i]), before.slide[i]);
            }
        }
        for i in 0..n {
            if prev.slide[i] || prev.sat[i] == current.sat[i] {
                continue;
            }
            let s = if current.sat[i] != 0 {
                current.sat[i]
            } else {
                prev.sat[i]
            };
            let mut held = false;
            let mut shared = false;
            for ch in 0..pi.nc {
                if pi.pushes(i, s, ch, &err) {
                    held = true;
                    for j in 0..n {
                        if j != i && current.sat[j] != 0 && pi.pushes(j, current.sat[j], ch, &err) {
                            shared = true;
                        }
                    }
                }
            }
            if !held || shared {
                continue;
            }
            let mut sat = current.sat;
            let mut slide = current.slide;
            sat[i] = s;
            slide[i] = true;
            mode.pi = pi.mode_with(&err, sat, slide);
            let rates = self.evaluate::<false>(mode, t, y, true).slide[i];
            current = limit_decision(&pi, &err, &current, (i, s), rates);
        }
        mode.pi = current;
        let p = self.evaluate::<false>(mode, t, y, true);
        for i in 0..n {
            let v = if current.slide[i] {
                -p.slide[i].0
            } else {
                saturation_value(pi.c.limit, p.commands[i], current.sat[i])
            };
            current.sat_offset[i] = v.min(F::ZERO);
            current.slide_offset[i] = if current.slide[i] {
                p.slide[i].1.min(F::ZERO)
            } else {
                F::ZERO
            };
        }
        mode.pi = current;
    }
}

/// `current` with wheel `i` on its limit at `s` decided by its rates:
/// saturated when holding keeps it beyond the limit (`d_hold >= 0`), linear
/// when integrating brings it inside (`d_int <= 0`), sliding otherwise.
fn limit_decision<F: Real, const NA: usize, const NC: usize>(
    pi: &Loop<'_, F, NA, NC>,
    err: &[F; NC],
    current: &PiMode<F, NA, NC>,
    (i, s): (usize, i8),
    (d_hold, d_int): (F, F),
) -> PiMode<F, NA, NC> {
    let mut sat = current.sat;
    let mut slide = current.slide;
    sat[i] = if d_hold < F::ZERO && d_int <= F::ZERO {
        0
    } else {
        s
    };
    slide[i] = d_hold < F::ZERO && d_int > F::ZERO;
    pi.mode_with(err, sat, slide)
}
