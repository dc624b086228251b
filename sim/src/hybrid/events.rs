//! The event functions of a mode, each `>= 0` inside it.
//!
//! They are `dir_i v_i` for a slipping wheel (its rim speed reaching
//! zero), `F_s^2 - F_fr,i^2` for a stuck one (its required force reaching
//! `F_s`, eq. 27, 29), and the controller's saturation and anti-windup
//! switches (`pi_loop.rs`). The stepper locates their zeros in time and
//! calls `System::resolve` there (`resolve.rs`).

use super::{Mode, System};
use crate::drive::Inputs;
use crate::pi_loop::saturation_value;
use crate::plant::Plant;
use crate::real::Real;
use crate::state::Reduced;

/// The event functions of a mode, each `>= 0` inside it; `+inf` where a
/// mode has none.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Events<F, const NA: usize, const NC: usize> {
    /// Per wheel with friction: `F_s^2 - F_fr^2` while stuck, `dir v`
    /// (counted from the mode's offset) while slipping.
    pub wheel: [F; NA],
    /// Per wheel in closed loop: the saturation switch's distance, or a
    /// sliding wheel's `-d_hold`.
    pub limit: [F; NA],
    /// Per channel that can wind up: its error times the error's sign at the
    /// mode's start.
    pub hold: [F; NC],
    /// Per sliding wheel: its `d_int`.
    pub slide_end: [F; NA],
}

impl<F: Real, const NA: usize, const NC: usize> Events<F, NA, NC> {
    pub const NONE: Events<F, NA, NC> = Events {
        wheel: [F::INFINITY; NA],
        limit: [F::INFINITY; NA],
        hold: [F::INFINITY; NC],
        slide_end: [F::INFINITY; NA],
    };

    /// Whether some event fired (is negative).
    #[inline(always)]
    pub fn any_negative(&self) -> bool {
        let negative = |values: &[F]| values.iter().any(|&g| g < F::ZERO);
        negative(&self.wheel)
            || negative(&self.limit)
            || negative(&self.hold)
            || negative(&self.slide_end)
    }

    /// The negative ones: the events that fired.
    #[inline(always)]
    pub fn negative(&self) -> Fired<NA, NC> {
        Fired {
            wheel: self.wheel.map(|g| g < F::ZERO),
            limit: self.limit.map(|g| g < F::ZERO),
            hold: self.hold.map(|g| g < F::ZERO),
            slide_end: self.slide_end.map(|g| g < F::ZERO),
        }
    }

    /// The least value among the `fired` events.
    #[inline(always)]
    pub fn least(&self, fired: &Fired<NA, NC>) -> F {
        let mut least = F::INFINITY;
        let mut take = |values: &[F], mask: &[bool]| {
            for (&g, &f) in values.iter().zip(mask) {
                if f {
                    least = least.min(g);
                }
            }
        };
        take(&self.wheel, &fired.wheel);
        take(&self.limit, &fired.limit);
        take(&self.hold, &fired.hold);
        take(&self.slide_end, &fired.slide_end);
        least
    }
}

/// Which event functions are negative.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fired<const NA: usize, const NC: usize> {
    wheel: [bool; NA],
    limit: [bool; NA],
    hold: [bool; NC],
    slide_end: [bool; NA],
}

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    System<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    /// The mode's event functions at `(t, y)`.
    #[inline(always)]
    pub fn events<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Events<F, NA, NC> {
        let mut out = Events::NONE;
        if self.kinematic() {
            return out;
        }
        let p = self.evaluate::<FREE>(mode, t, y, !FREE);
        let n = self.n();
        if let Some(laws) = &self.friction {
            for i in 0..n {
                out.wheel[i] = if !FREE && mode.stuck[i] {
                    let f_s = laws[i].f_s;
                    f_s * f_s - p.friction[i] * p.friction[i]
                } else {
                    mode.dir[i] * p.rim[i] - mode.rim_offset[i]
                };
            }
        }
        if self.closed_loop() {
            for i in 0..n {
                let v = if !FREE && mode.pi.slide[i] {
                    -p.slide[i].0
                } else {
                    saturation_value(p.limit, p.commands[i], mode.pi.sat[i])
                };
                out.limit[i] = v - mode.pi.sat_offset[i];
            }
            for ch in 0..self.nc() {
                out.hold[ch] = mode.pi.err_sign[ch] * p.err[ch];
            }
            if !FREE {
                for i in 0..n {
                    if mode.pi.slide[i] {
                        out.slide_end[i] = p.slide[i].1 - mode.pi.slide_offset[i];
                    }
                }
            }
        }
        out
    }
}
