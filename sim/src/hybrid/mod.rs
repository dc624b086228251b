//! The hybrid stick/slip model: each wheel stuck or slipping, the dynamics smooth inside a mode.

pub(crate) use dynamics::Start;
pub(crate) use events::{Events, Fired};
pub(crate) use mode::Mode;
pub(crate) use resolve::Origin;

mod coordination;
mod dynamics;
mod events;
mod mode;
mod resolve;

use crate::drive::{Control, Drive, Inputs};
use crate::friction::{self, FrictionLaw};
use crate::linalg::{dot, invert};
use crate::pi_loop::{Controller, Loop, Measured};
use crate::plant::{AngleKind, Angles, Plant};
use crate::real::Real;

/// The robot with its friction, its controller and its drive, and the
/// constant matrices of its dynamics read once (a steered robot's at its
/// angles when they are needed, or once at the angles it holds).
#[derive(Clone, Debug)]
pub(crate) struct System<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
{
    pub plant: P,
    /// The mass matrix, its inverse and the force map; the last two a
    /// steered robot's at its held angles ([`System::frozen`]).
    mass: [[F; K]; K],
    mass_inv: [[F; K]; K],
    map: [[F; NA]; K],
    /// A steered robot's `mass_matrix^-1 force_map` at its held angles.
    held_gain: [[F; NA]; K],
    radius: [F; NA],
    kinds: [AngleKind; NB],
    /// The angles of a step over which none moves ([`System::hold`]).
    held: Option<Angles<F, NB>>,
    /// A steered body loop's allocation at the held angles.
    held_alloc: Option<[[F; NC]; NA]>,
    friction: Option<[friction::Forces<F>; NA]>,
    controller: Option<Controller<F, NA, NC>>,
    pub drive: Drive<S, F, K, NC>,
}

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    System<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
    /// The system of `plant` with `friction` (one law per wheel, or none),
    /// `controller`, driven by `drive`. The kinematic drive ignores the
    /// friction; a setpoint without a controller is the caller's mistake and
    /// drives nothing (the forces stay 0).
    #[inline(always)]
    pub fn new(
        plant: P,
        friction: Option<[FrictionLaw<F>; NA]>,
        controller: Option<Controller<F, NA, NC>>,
        drive: Drive<S, F, K, NC>,
    ) -> Self {
        let friction = match drive.control {
            Control::Kinematic(_) => None,
            _ => friction.map(|laws| laws.map(|law| law.forces())),
        };
        let rest = Angles::first([F::ZERO; NB], 0);
        // A robot without angles holds them always.
        let held = (plant.angles() == 0).then_some(rest);
        System {
            mass: plant.mass_matrix(&rest),
            mass_inv: plant.mass_matrix_inverse(&rest),
            map: plant.force_map(&rest),
            held_gain: [[F::ZERO; NA]; K],
            radius: plant.wheel_radii(),
            kinds: plant.angle_kinds(),
            held,
            held_alloc: None,
            plant,
            friction,
            controller,
            drive,
        }
    }

    #[inline(always)]
    pub fn k(&self) -> usize {
        self.plant.mobility()
    }

    #[inline(always)]
    pub fn n(&self) -> usize {
        self.plant.wheels()
    }

    /// The controller's channels: `NC` unless the plant's sizes are bounds.
    #[inline(always)]
    fn nc(&self) -> usize {
        match &self.controller {
            Some(c) if P::BOUNDED => c.channels,
            _ => NC,
        }
    }

    #[inline(always)]
    fn steered(&self) -> bool {
        P::STEERED && self.plant.steered()
    }

    /// The force map at `angles`.
    #[inline(always)]
    fn map_at(&self, angles: &Angles<F, NB>) -> [[F; NA]; K] {
        if self.steered() && !self.frozen() {
            self.plant.force_map(angles)
        } else {
            self.map
        }
    }

    /// A steered robot's body loop allocation at `angles` (the least
    /// squares of its force map there); `None` where the controller's own
    /// is constant.
    #[inline(always)]
    fn moving_alloc(&self, angles: &Angles<F, NB>) -> Option<[[F; NC]; NA]> {
        if !self.steered_body_loop() {
            return None;
        }
        if self.held.is_some() {
            return self.held_alloc;
        }
        Some(least_squares(
            &self.plant.force_map(angles),
            self.k(),
            self.n(),
        ))
    }

    #[inline(always)]
    fn steered_body_loop(&self) -> bool {
        self.steered()
            && self
                .controller
                .as_ref()
                .is_some_and(|c| c.measured == Measured::Body)
    }

    /// The closed loop at `angles`: the controller with its allocation
    /// there (`moving`, from [`System::moving_alloc`]), its setpoint and the
    /// setpoint's rate (a speed setpoint's conversion to `eta` changes with
    /// the angles, at `steering`).
    #[inline(always)]
    fn closed<'s>(
        &'s self,
        moving: Option<&'s [[F; NC]; NA]>,
        angles: &Angles<F, NB>,
        steering: &[F; NB],
    ) -> Option<(Loop<'s, F, NA, NC>, [F; NC], [F; NC])> {
        let c = self.controller.as_ref()?;
        let (w, w_rate) = match self.drive.control {
            Control::Setpoint(w) => (w, [F::ZERO; NC]),
            Control::Speed(v) => {
                let (s, ds) = self.plant.forward_speed(angles)?;
                let mut w = [F::ZERO; NC];
                let mut w_rate = [F::ZERO; NC];
                w[0] = v / s;
                // `Sigma` moves with the independent steering angles alone.
                w_rate[0] = -w[0] * dot(&ds, steering, NB) / s;
                (w, w_rate)
            }
            _ => return None,
        };
        let pi = Loop {
            c,
            alloc: moving.unwrap_or(&c.alloc),
            n: self.n(),
            nc: self.nc(),
        };
        Some((pi, w, w_rate))
    }

    #[inline(always)]
    fn closed_loop(&self) -> bool {
        self.controller.is_some()
            && matches!(self.drive.control, Control::Setpoint(_) | Control::Speed(_))
    }

    #[inline(always)]
    fn kinematic(&self) -> bool {
        matches!(self.drive.control, Control::Kinematic(_))
    }

    /// The rim speeds `force_map^T eta` at `angles`, exactly 0 for the
    /// `stuck` wheels.
    #[inline(always)]
    pub fn rim_speeds(&self, eta: &[F; K], angles: &Angles<F, NB>, stuck: &[bool; NA]) -> [F; NA] {
        let mut rim = self.free_rim_speeds(eta, angles);
        for i in 0..self.n() {
            if stuck[i] {
                rim[i] = F::ZERO;
            }
        }
        rim
    }

    /// The rim speeds `force_map^T eta` at `angles`: the plant's closed
    /// forms, or a frozen robot's stored map.
    #[inline(always)]
    fn free_rim_speeds(&self, eta: &[F; K], angles: &Angles<F, NB>) -> [F; NA] {
        if !self.frozen() {
            return self.plant.rim_speeds(eta, angles);
        }
        let mut rim = [F::ZERO; NA];
        for (i, v) in rim.iter_mut().enumerate().take(self.n()) {
            for r in 0..self.k() {
                *v += self.map[r][i] * eta[r];
            }
        }
        rim
    }

    /// The steering rates at `t`.
    #[inline(always)]
    fn steering(&self, t: F) -> [F; NB] {
        if self.plant.angles() == 0 {
            [F::ZERO; NB]
        } else {
            self.drive.inputs.steering(t)
        }
    }
}

/// `B^T (B B^T)^-1` for the `k x n` force map `B` of full row rank: the
/// least-squares allocation of a generalised force to the wheels.
fn least_squares<F: Real, const K: usize, const NA: usize, const NC: usize>(
    map: &[[F; NA]; K],
    k: usize,
    n: usize,
) -> [[F; NC]; NA] {
    let mut gram = [[F::ZERO; K]; K];
    for i in 0..k {
        for j in 0..k {
            let mut s = F::ZERO;
            for w in 0..n {
                s += map[i][w] * map[j][w];
            }
            gram[i][j] = s;
        }
    }
    let inv = invert(&gram, k);
    let mut alloc = [[F::ZERO; NC]; NA];
    for w in 0..n {
        for c in 0..k.min(NC) {
            let mut s = F::ZERO;
            for j in 0..k {
                s += map[j][w] * inv[j][c];
            }
            alloc[w][c] = s;
        }
    }
    alloc
}
