//! The hybrid stick/slip model: each actuated wheel is stuck or slipping,
//! and inside a mode the dynamics are smooth.
//!
//! # Design
//!
//! A mode fixes the set `S` of stuck wheels, the sliding direction of every
//! slipping wheel, and (closed loop) which wheels are saturated and which
//! integrators hold. Inside a mode the admissible mobility velocities are
//! parametrised as `eta = N_S z`, with `N_S` an orthonormal basis of the null
//! space of the stuck wheels' rim-speed rows `C_S = force_map[:, S]^T`. The
//! stuck rim speeds are therefore zero by construction, not by a force
//! balance that rounding would violate; a fully stuck robot has an empty
//! `z`, so its pose is carried over bit for bit. The reduced dynamics are
//! the projection of `M eta_dot + bias = B (F - F_fr)` (paper eq. 21, 24,
//! generalised; `M`, `B`, `bias` from the [`Plant`]) on the basis:
//!
//! `N^T M N z_dot = N^T (B_free (F - F_fr)_free - bias)`,
//!
//! where the stuck wheels' traction and friction drop out because
//! `N^T B_S = 0`. The friction a stuck set needs is solved jointly from the
//! full dynamics: `C_S eta_dot = 0` gives
//! `(C_S M^-1 C_S^T) F_fr,S = C_S M^-1 (B_free (F - F_fr)_free + B_S F_S - bias)`,
//! solved by least squares (pseudo-inverse) where the stuck rows are
//! redundant. A slipping wheel's friction is eq. (28) with its direction
//! fixed by the mode, so the right-hand side is smooth in the mode and a
//! Runge-Kutta method keeps its order between events.
//!
//! Each mode has event functions that are `>= 0` inside it: `dir_i v_i` for a
//! slipping wheel (its rim speed reaching zero), `F_s^2 - F_fr,i^2` for a
//! stuck one (its required force reaching `F_s`, eq. 27, 29), and the
//! controller's saturation and anti-windup switches (`pi_loop.rs`). The
//! stepper locates their zeros in time and calls `System::resolve` there,
//! which decides the next mode from the state alone: the stuck candidates
//! are the wheels stuck before plus the slipping wheels whose rim speed has
//! reached zero; while some candidate needs more than `F_s`, the one that
//! exceeds it most breaks away and slides in the direction of its required
//! force (against which friction then acts with `F_s`). A wheel that sticks
//! with zero net excitation needs zero force and stays put, so modes do not
//! chatter.
//!
//! # Steered robots
//!
//! A steered robot's `Sigma(beta_s)`, mass matrix and force map change with
//! its angles, so the matrices of a mode with a stuck wheel are worked out
//! at the angles of each evaluation. Its free modes take the plant's
//! straight-line accelerations, whose bias carries the moving basis' rate
//! term. With one mobility velocity, as for every car, tricycle and
//! bicycle, a stuck set holds the robot still (`eta = 0` exactly), however
//! it steers. A stuck set that leaves a steered robot partly free (two
//! mobility velocities, one of them stopped) has a reduced basis that turns
//! with the steering; its basis is worked out at each evaluation's angles
//! and its rate left out, which is exact only while the steering stands
//! still.
//!
//! A mode switch decides on the state its event was found on: when the
//! stuck set does not change, the reduced state is kept as it is, and the
//! new mode's event offsets are measured on the very state it starts from.
//! A round trip through full coordinates moves a force or a rim speed by
//! rounding, which at a breakaway beside a stuck wheel was enough to stick
//! and break away again at one instant.
//!
//! # Difference from the paper
//!
//! The paper's Simulink model (Fig. 6) integrates `v` and `omega` freely and
//! resets the integrators when a *Hit crossing* block sees a wheel's speed
//! cross zero, and resets `omega` only when both wheels stop. Resetting after
//! the fact leaves the state off the constraint between resets (the robot
//! creeps under stiction) and handles only the both-wheels-stopped case. The
//! reduced coordinates here keep the stuck constraint exact at every
//! instant, cover every stick/slip combination of any number of wheels
//! (one wheel pivoting about the other included), and the located events
//! keep the integration error of the smooth pieces.
use crate::drive::{Control, Drive, Inputs};
use crate::error::Error;
use crate::friction::{self, Decay, FrictionLaw};
use crate::heading::Heading;
use crate::linalg::{dot, invert, orthonormal_basis};
use crate::pi_loop::{held_rates, saturation_value, Controller, Loop, Measured, PiMode};
use crate::plant::{AngleKind, Angles, Plant};
use crate::real::Real;
use crate::state::{Full, Reduced, Sizes};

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

/// The matrices of a mode's reduced dynamics.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reduction<F, const K: usize, const NA: usize> {
    /// `N_S` (`k x m`, the first `m` columns), orthonormal.
    basis: [[F; K]; K],
    pub m: usize,
    /// `(N^T M N)^-1 N^T` (`m x k`).
    reduced: [[F; K]; K],
    /// `pinv(C_S M^-1 C_S^T) C_S M^-1` (`ns x k`).
    hold_map: [[F; K]; NA],
    /// The rank of the stuck rows `C_S`.
    rank: usize,
}

/// One mode: stuck set, sliding directions, controller state, and the
/// matrices of the reduced dynamics.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mode<F, const K: usize, const NA: usize, const NC: usize> {
    pub stuck: [bool; NA],
    /// `+-1` for a slipping wheel under friction, `0` otherwise.
    pub dir: [F; NA],
    /// Per slipping wheel, `min(0, dir v)` when the mode began: a wheel that
    /// just broke away sits at a rim speed of rounding size (`N_S z` is
    /// orthogonal to its row only to rounding), possibly on the wrong side of
    /// zero; its event function counts from there so that it does not fire
    /// at once.
    pub rim_offset: [F; NA],
    pub pi: PiMode<F, NA, NC>,
    /// The stuck wheels, `ns` of them.
    stuck_idx: [usize; NA],
    pub ns: usize,
    /// The reduced coordinates `z` it integrates: `k` less the rank of the
    /// stuck rows (0 under a kinematic drive).
    pub m: usize,
    /// With stuck wheels, at the angles the mode began at (a steered
    /// robot's are worked out again at each evaluation's angles). A mode
    /// without carries none (`N = I`): the step's set-up builds and copies
    /// less.
    reduction: Option<Reduction<F, K, NA>>,
}

impl<F: Real, const K: usize, const NA: usize, const NC: usize> Mode<F, K, NA, NC> {
    /// A free mode's shell, for [`System::build_mode_in`] to fill.
    pub const EMPTY: Mode<F, K, NA, NC> = Mode {
        stuck: [false; NA],
        dir: [F::ZERO; NA],
        rim_offset: [F::ZERO; NA],
        pi: PiMode::LINEAR,
        stuck_idx: [0; NA],
        ns: 0,
        m: 0,
        reduction: None,
    };

    /// No stuck wheel and no wheel sliding along its force limit: the mode
    /// of code specialised without their branches.
    #[inline(always)]
    pub fn is_free(&self) -> bool {
        self.ns == 0 && !self.pi.slides()
    }
}

/// The mode a switch comes from: its stuck set, its sliding directions,
/// the reduced state in it and its controller mode (no state and no
/// controller mode at the start of a run).
pub(crate) struct Origin<'a, F, const K: usize, const NA: usize, const NC: usize, const NB: usize> {
    pub stuck: &'a [bool; NA],
    pub dir: &'a [F; NA],
    pub y: Option<&'a Reduced<F, K, NA, NC, NB>>,
    pub pi: Option<&'a PiMode<F, NA, NC>>,
}

/// Everything known at one instant of a mode.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Point<F, const K: usize, const NA: usize, const NC: usize> {
    pub eta: [F; K],
    pub rim: [F; NA],
    pub force: [F; NA],
    pub friction: [F; NA],
    pub err: [F; NC],
    pub commands: [F; NA],
    /// A free mode: the accelerations `eta_dot`; otherwise the generalised
    /// force `B (F - F_fr)_free - bias`.
    general: [F; K],
    /// Per wheel sliding along its limit: `(d_hold, d_int)` of
    /// `Loop::slide_rates`.
    slide: [(F, F); NA],
    /// Per wheel: the fraction of their errors its held channels integrate
    /// while it slides.
    lambda: [F; NA],
    /// Closed loop: the force limit.
    limit: F,
}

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

/// Where an evaluation is: its time, the angles there and the steering
/// rates then, and the Stribeck factors its friction is taken from.
struct At<'a, F, const NA: usize, const NB: usize> {
    t: F,
    angles: &'a Angles<F, NB>,
    steering: &'a [F; NB],
    decay: &'a [Decay<F>; NA],
}

/// What the stages of a step take from its start: the heading's sine and
/// cosine and each wheel's Stribeck factor.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Start<F, const NA: usize> {
    heading: Heading<F>,
    decay: [Decay<F>; NA],
}

/// Newton iterations the coordination of a steered wheel may take.
const COORDINATION_ITERATIONS: usize = 32;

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

    /// `values` with their sines and cosines: the held ones over a step
    /// whose angles hold, read in place, or else taken into `fresh`.
    #[inline(always)]
    pub fn angles<'a>(
        &'a self,
        values: &[F; NB],
        fresh: &'a mut Option<Angles<F, NB>>,
    ) -> &'a Angles<F, NB> {
        match &self.held {
            Some(held) => held,
            None => fresh.insert(Angles::first(*values, self.plant.angles())),
        }
    }

    /// Holds `angles` where none moves under the drive
    /// ([`System::holds_still`]), for one step or, in a [`Stepper`], until
    /// [`System::release`]. Their sines and cosines (`known`, if taken
    /// already), a steered robot's matrices and its body loop's allocation
    /// are then taken once, and no angle rate or coordination is
    /// evaluated. `angles` must be on their coordination conditions.
    ///
    /// [`Stepper`]: crate::Stepper
    #[inline(always)]
    fn hold(&mut self, angles: &[F; NB], known: Option<Angles<F, NB>>) {
        if self.holds_still() {
            let held = known.unwrap_or_else(|| Angles::first(*angles, self.plant.angles()));
            if self.steered() {
                self.mass_inv = self.plant.mass_matrix_inverse(&held);
                self.map = self.plant.force_map(&held);
                if self.steered_body_loop() {
                    self.held_alloc = Some(least_squares(&self.map, self.k(), self.n()));
                }
                for r in 0..self.k() {
                    for i in 0..self.n() {
                        let mut g = F::ZERO;
                        for c in 0..self.k() {
                            g += self.mass_inv[r][c] * self.map[c][i];
                        }
                        self.held_gain[r][i] = g;
                    }
                }
            }
            self.held = Some(held);
        }
    }

    /// Whether no angle moves under the drive: the steering holds still and
    /// no angle is a castor's (a coordinated wheel follows steering that
    /// holds).
    #[inline(always)]
    pub fn holds_still(&self) -> bool {
        let n = self.plant.angles();
        let castor = self.kinds.iter().take(n).any(|k| *k == AngleKind::Castor);
        n > 0 && !castor && self.drive.inputs.steering_holds()
    }

    /// Lets the angles move again after [`System::hold`]: the drive may
    /// steer from now on. A robot without angles holds them always.
    #[inline(always)]
    pub fn release(&mut self) {
        if self.plant.angles() > 0 {
            self.held = None;
            self.held_alloc = None;
        }
    }

    /// The angles [`System::hold`] holds, and with them the sines and
    /// cosines a step that starts at them can take as they are.
    #[inline(always)]
    pub fn held(&self) -> Option<Angles<F, NB>> {
        self.held
    }

    /// Whether a steered robot holds its angles over this step
    /// ([`System::hold`]): its matrices are then the stored ones, as a
    /// robot's without steering are.
    #[inline(always)]
    fn frozen(&self) -> bool {
        self.steered() && self.held.is_some()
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

    /// How many entries of a reduced state `mode` integrates.
    #[inline(always)]
    pub fn sizes(&self, mode: &Mode<F, K, NA, NC>) -> Sizes {
        Sizes {
            m: mode.m,
            n: self.n(),
            angles: self.plant.angles(),
            channels: if self.closed_loop() { self.nc() } else { 0 },
        }
    }

    /// The entries an integrator's stages combine: [`System::sizes`] where
    /// the plant's sizes are bounds (the rest are 0 and stay so), every
    /// entry otherwise, so that a plant of fixed sizes keeps loops of
    /// constant length.
    #[inline(always)]
    pub fn combined(&self, mode: &Mode<F, K, NA, NC>) -> Sizes {
        if P::BOUNDED {
            self.sizes(mode)
        } else {
            Sizes {
                m: K,
                n: NA,
                angles: NB,
                channels: NC,
            }
        }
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

    /// The reduced state of `full` in `mode` (`z = N^T eta`).
    pub fn reduce(
        &self,
        mode: &Mode<F, K, NA, NC>,
        full: &Full<F, K, NA, NC, NB>,
    ) -> Reduced<F, K, NA, NC, NB> {
        let mut y = Reduced::ZERO;
        y.pose = full.pose;
        match &mode.reduction {
            _ if self.kinematic() => {}
            None => y.z = full.eta,
            Some(r) => {
                for c in 0..r.m {
                    let mut z = -F::ZERO;
                    for row in 0..self.k() {
                        z += r.basis[row][c] * full.eta[row];
                    }
                    y.z[c] = z;
                }
            }
        }
        y.theta = full.theta;
        y.angles = full.angles;
        y.integral = full.integral;
        y
    }

    /// The full state of the reduced `y` in `mode`.
    pub fn expand(
        &self,
        mode: &Mode<F, K, NA, NC>,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Full<F, K, NA, NC, NB> {
        Full {
            pose: y.pose,
            eta: self.eta_of::<false>(mode, mode.reduction.as_ref(), y),
            theta: y.theta,
            angles: y.angles,
            integral: y.integral,
        }
    }

    /// `eta = N_S z` in `mode`, `N_S` from `r` (none: `N_S = I`); `+ 0.0`
    /// turns the `-0.0` of an empty sum (a fully stuck robot) into 0. `FREE`
    /// promises a mode without stuck wheels.
    #[inline(always)]
    fn eta_of<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        r: Option<&Reduction<F, K, NA>>,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> [F; K] {
        if let Control::Kinematic(w) = &self.drive.control {
            return *w;
        }
        let Some(r) = r.filter(|_| !FREE && mode.ns > 0) else {
            return y.z;
        };
        let mut eta = [F::ZERO; K];
        for (row, e) in eta.iter_mut().enumerate().take(self.k()) {
            let mut s = -F::ZERO;
            for c in 0..r.m {
                s += r.basis[row][c] * y.z[c];
            }
            *e = s + F::ZERO;
        }
        eta
    }

    /// Builds the mode for the stuck set and directions at `angles`.
    #[inline(always)]
    pub fn build_mode(
        &self,
        stuck: [bool; NA],
        dir: [F; NA],
        pi: PiMode<F, NA, NC>,
        angles: &[F; NB],
    ) -> Mode<F, K, NA, NC> {
        let mut mode = Mode::EMPTY;
        self.build_mode_in(&mut mode, stuck, dir, pi, angles);
        mode
    }

    /// [`System::build_mode`] into `mode`, its offsets at 0: built where
    /// it is kept, the mode is not copied there (a copy that reads what
    /// was just stored field by field stalls the step's set-up).
    #[inline(always)]
    pub fn build_mode_in(
        &self,
        mode: &mut Mode<F, K, NA, NC>,
        stuck: [bool; NA],
        dir: [F; NA],
        pi: PiMode<F, NA, NC>,
        angles: &[F; NB],
    ) {
        mode.stuck = stuck;
        mode.dir = dir;
        mode.rim_offset = [F::ZERO; NA];
        mode.pi = pi;
        mode.ns = 0;
        mode.m = self.k();
        mode.reduction = None;
        for i in 0..self.n() {
            if stuck[i] {
                mode.stuck_idx[mode.ns] = i;
                mode.ns += 1;
            }
        }
        if self.kinematic() {
            mode.m = 0;
        } else if mode.ns > 0 {
            let reduction = self.reduction(mode, self.angles(angles, &mut None));
            mode.m = reduction.m;
            mode.reduction = Some(reduction);
        }
    }

    /// The reduction of a mode without stuck wheels: `N = I`.
    #[inline(always)]
    fn free_reduction(&self) -> Reduction<F, K, NA> {
        let k = self.k();
        let mut basis = [[F::ZERO; K]; K];
        for (r, row) in basis.iter_mut().enumerate().take(k) {
            row[r] = F::ONE;
        }
        Reduction {
            basis,
            m: k,
            reduced: self.mass_inv,
            hold_map: [[F::ZERO; K]; NA],
            rank: 0,
        }
    }

    /// The reduction an evaluation of `mode` at `angles` reads, taken into
    /// `slot` unless it is the mode's own. A steered robot's moves with the
    /// angles where the reduction is read (a stuck wheel, or a wheel sliding
    /// along its force limit, whose accelerations go through `reduced`); a
    /// frozen robot's modes are built at the angles it holds. A free mode
    /// reads none: `FREE` code drops it.
    #[inline(always)]
    fn reduction_in<'a, const FREE: bool>(
        &self,
        mode: &'a Mode<F, K, NA, NC>,
        angles: &Angles<F, NB>,
        slot: &'a mut Option<Reduction<F, K, NA>>,
    ) -> &'a Reduction<F, K, NA> {
        if !FREE && self.steered() && !self.frozen() {
            return slot.insert(self.reduction(mode, angles));
        }
        match &mode.reduction {
            Some(r) => r,
            None => slot.insert(self.free_reduction()),
        }
    }

    /// The reduction of `mode`'s stuck set at `angles` (at the constant
    /// matrices unless the robot is steered).
    fn reduction(&self, mode: &Mode<F, K, NA, NC>, angles: &Angles<F, NB>) -> Reduction<F, K, NA> {
        let (k, n) = (self.k(), self.n());
        let (mass, mass_inv, map) = if self.steered() {
            (
                self.plant.mass_matrix(angles),
                self.plant.mass_matrix_inverse(angles),
                self.plant.force_map(angles),
            )
        } else {
            (self.mass, self.mass_inv, self.map)
        };
        if mode.ns == 0 {
            let mut r = self.free_reduction();
            r.reduced = mass_inv;
            return r;
        }
        let mut rows = [[F::ZERO; K]; NA];
        for (s, &i) in mode.stuck_idx.iter().enumerate().take(mode.ns) {
            for r in 0..k {
                rows[s][r] = map[r][i];
            }
        }
        let mut red = Reduction {
            basis: [[F::ZERO; K]; K],
            m: 0,
            reduced: [[F::ZERO; K]; K],
            hold_map: [[F::ZERO; K]; NA],
            rank: 0,
        };
        // `q[..rank]` spans the stuck rows, `q[rank..]` their null space.
        let (q, rank) = orthonormal_basis(&rows, mode.ns, k, if k > n { k } else { n });
        let m = k - rank;
        red.m = m;
        red.rank = rank;
        for j in 0..m {
            for r in 0..k {
                red.basis[r][j] = q[rank + j][r];
            }
        }
        if m > 0 {
            let mut projected = [[F::ZERO; K]; K];
            for i in 0..m {
                for j in 0..m {
                    let mut s = F::ZERO;
                    for r in 0..k {
                        let mut mb = F::ZERO;
                        for c in 0..k {
                            mb += mass[r][c] * q[rank + j][c];
                        }
                        s += q[rank + i][r] * mb;
                    }
                    projected[i][j] = s;
                }
            }
            let inv = invert(&projected, m);
            for i in 0..m {
                for r in 0..k {
                    let mut s = F::ZERO;
                    for j in 0..m {
                        s += inv[i][j] * q[rank + j][r];
                    }
                    red.reduced[i][r] = s;
                }
            }
        }
        // With `C_S = L Q` (`L = C_S Q^T` of full column rank) and
        // `W = M^-1`: `pinv(C W C^T) C W = L (L^T L)^-1 (Q W Q^T)^-1 Q W`.
        let mut l = [[F::ZERO; K]; NA];
        for s in 0..mode.ns {
            for j in 0..rank {
                l[s][j] = dot(&rows[s], &q[j], k);
            }
        }
        let mut ltl = [[F::ZERO; K]; K];
        let mut qw = [[F::ZERO; K]; K];
        for i in 0..rank {
            for j in 0..rank {
                let mut s = F::ZERO;
                for row in l.iter().take(mode.ns) {
                    s += row[i] * row[j];
                }
                ltl[i][j] = s;
            }
            for col in 0..k {
                let mut s = F::ZERO;
                for r in 0..k {
                    s += q[i][r] * mass_inv[r][col];
                }
                qw[i][col] = s;
            }
        }
        let mut gram = [[F::ZERO; K]; K];
        for i in 0..rank {
            for j in 0..rank {
                gram[i][j] = dot(&qw[i], &q[j], k);
            }
        }
        let ltl_inv = invert(&ltl, rank);
        let gram_inv = invert(&gram, rank);
        let mut right = [[F::ZERO; K]; K];
        for i in 0..rank {
            for col in 0..k {
                let mut s = F::ZERO;
                for j in 0..rank {
                    let mut gq = F::ZERO;
                    for jj in 0..rank {
                        gq += gram_inv[j][jj] * qw[jj][col];
                    }
                    s += ltl_inv[i][j] * gq;
                }
                right[i][col] = s;
            }
        }
        for s in 0..mode.ns {
            for col in 0..k {
                let mut v = F::ZERO;
                for j in 0..rank {
                    v += l[s][j] * right[j][col];
                }
                red.hold_map[s][col] = v;
            }
        }
        red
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

    /// The mode at `(t, y)`. `FREE` promises a mode without stuck wheels
    /// and without a wheel sliding along its force limit, and the code for
    /// it drops their branches. Without `forces` the friction and the
    /// dynamics are left at 0 (the event functions of a free mode read
    /// neither).
    #[inline(always)]
    pub fn evaluate<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
        forces: bool,
    ) -> Point<F, K, NA, NC> {
        let steering = self.steering(t);
        let mut fresh = None;
        let angles = self.angles(&y.angles, &mut fresh);
        let mut slot = None;
        let reduction = self.reduction_in::<FREE>(mode, angles, &mut slot);
        let moving = self.moving_alloc(angles);
        let at = At {
            t,
            angles,
            steering: &steering,
            decay: &[Decay::NONE; NA],
        };
        let mut p = self.point::<FREE>(mode, reduction, &at, y);
        self.fill::<FREE>(&mut p, mode, reduction, moving.as_ref(), &at, y, forces);
        p
    }

    /// The point's velocities at `y`: `eta` and the rim speeds, the rest
    /// at 0 for [`System::fill`].
    #[inline(always)]
    fn point<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        r: &Reduction<F, K, NA>,
        at: &At<'_, F, NA, NB>,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Point<F, K, NA, NC> {
        let eta = self.eta_of::<FREE>(mode, Some(r), y);
        let rim = if FREE {
            self.free_rim_speeds(&eta, at.angles)
        } else {
            self.rim_speeds(&eta, at.angles, &mode.stuck)
        };
        Point {
            eta,
            rim,
            force: [F::ZERO; NA],
            friction: [F::ZERO; NA],
            err: [F::ZERO; NC],
            commands: [F::ZERO; NA],
            general: [F::ZERO; K],
            slide: [(F::ZERO, F::ZERO); NA],
            lambda: [F::ZERO; NA],
            limit: F::INFINITY,
        }
    }

    /// The controller's, the friction's and the dynamics' part of `p`
    /// (from [`System::point`]), in place: a stage reads it where it was
    /// filled, with no copy of the point on the way.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn fill<const FREE: bool>(
        &self,
        p: &mut Point<F, K, NA, NC>,
        mode: &Mode<F, K, NA, NC>,
        r: &Reduction<F, K, NA>,
        moving: Option<&[[F; NC]; NA]>,
        at: &At<'_, F, NA, NB>,
        y: &Reduced<F, K, NA, NC, NB>,
        forces: bool,
    ) {
        let n = self.n();
        let (t, angles, steering) = (at.t, at.angles, at.steering);
        let stuck = if FREE { [false; NA] } else { mode.stuck };
        match self.drive.control {
            Control::Open => {
                if !forces {
                    return;
                }
                p.force = self.drive.inputs.forces(t);
            }
            Control::Setpoint(_) | Control::Speed(_) => {
                if let Some((pi, w, _)) = self.closed(moving, angles, steering) {
                    p.err = pi.errors(&w, &p.eta, &p.rim);
                    p.commands = pi.commands(&p.err, &y.integral);
                    p.limit = pi.c.limit;
                    if !forces {
                        return;
                    }
                    p.force = pi.forces(&p.commands, &mode.pi);
                }
            }
            Control::Kinematic(_) => return,
        }
        if !forces {
            return;
        }
        if let Some(laws) = &self.friction {
            for i in 0..n {
                if !stuck[i] {
                    p.friction[i] = laws[i].sliding_from(mode.dir[i], p.rim[i], &at.decay[i]);
                }
            }
        }
        let mut net = [F::ZERO; NA];
        for i in 0..n {
            net[i] = p.force[i] - p.friction[i];
        }
        let k = self.k();
        if FREE && !self.frozen() {
            p.general = self.plant.acceleration(&p.eta, &net, angles, steering);
            return;
        }
        let bias = if self.frozen() {
            self.plant.still_bias(&p.eta, angles)
        } else {
            self.plant.bias(&p.eta, angles, steering)
        };
        if FREE {
            // `mass_matrix^-1 (force_map net - bias)` at the held angles.
            for r in 0..k {
                let mut a = F::ZERO;
                for i in 0..n {
                    a += self.held_gain[r][i] * net[i];
                }
                for c in 0..k {
                    a -= self.mass_inv[r][c] * bias[c];
                }
                p.general[r] = a;
            }
            return;
        }
        let map = self.map_at(angles);
        for r in 0..k {
            p.general[r] = -bias[r];
        }
        for i in 0..n {
            if !stuck[i] {
                for r in 0..k {
                    p.general[r] += map[r][i] * net[i];
                }
            }
        }
        if mode.ns > 0 {
            // Independent stuck rows: `hold_map B_S = I`, so each stuck
            // wheel's own traction passes into its friction exactly (a
            // wheel pushed below breakaway is held by exactly the push).
            // Redundant ones: the least-squares share of the whole.
            let independent = r.rank == mode.ns;
            let mut with_stuck = p.general;
            if !independent {
                for &i in mode.stuck_idx.iter().take(mode.ns) {
                    for row in 0..k {
                        with_stuck[row] += map[row][i] * p.force[i];
                    }
                }
            }
            for s in 0..mode.ns {
                let i = mode.stuck_idx[s];
                let mut v = -F::ZERO;
                for row in 0..k {
                    v += r.hold_map[s][row] * with_stuck[row];
                }
                p.friction[i] = if independent { p.force[i] + v } else { v };
            }
        }
        self.sliding(mode, r, moving, angles, steering, p);
    }

    /// The reduced accelerations `z_dot` at `p`.
    #[inline(always)]
    fn z_rates<const FREE: bool>(
        &self,
        r: &Reduction<F, K, NA>,
        p: &Point<F, K, NA, NC>,
    ) -> [F; K] {
        if FREE {
            return p.general;
        }
        let mut z_dot = [F::ZERO; K];
        for (j, rate) in z_dot.iter_mut().enumerate().take(r.m) {
            let mut s = -F::ZERO;
            for row in 0..self.k() {
                s += r.reduced[j][row] * p.general[row];
            }
            *rate = s;
        }
        z_dot
    }

    /// The sliding wheels' rates (`Loop::slide_rates`) and integration
    /// fractions into `p`, from the generalised force already in it.
    fn sliding(
        &self,
        mode: &Mode<F, K, NA, NC>,
        r: &Reduction<F, K, NA>,
        moving: Option<&[[F; NC]; NA]>,
        angles: &Angles<F, NB>,
        steering: &[F; NB],
        p: &mut Point<F, K, NA, NC>,
    ) {
        if !mode.pi.slides() {
            return;
        }
        let Some((pi, _, w_rate)) = self.closed(moving, angles, steering) else {
            return;
        };
        let k = self.k();
        let z_dot = self.z_rates::<false>(r, p);
        let mut eta_dot = [F::ZERO; K];
        for (row, e) in eta_dot.iter_mut().enumerate().take(k) {
            let mut s = -F::ZERO;
            for j in 0..r.m {
                s += r.basis[row][j] * z_dot[j];
            }
            *e = s;
        }
        // The errors change as the setpoint and the measurements do (a
        // steered robot's rolling directions turn too, which a wheel loop's
        // rates leave out).
        let mut measured_rate = [F::ZERO; NC];
        match pi.c.measured {
            Measured::Body => measured_rate[..k].copy_from_slice(&eta_dot[..k]),
            Measured::Wheels => {
                let rim_rate = self.rim_speeds(&eta_dot, angles, &mode.stuck);
                measured_rate[..self.n()].copy_from_slice(&rim_rate[..self.n()]);
            }
        }
        let mut err_rate = [F::ZERO; NC];
        for c in 0..NC {
            err_rate[c] = w_rate[c] - measured_rate[c];
        }
        for i in 0..self.n() {
            let (d_hold, d_int) = if mode.pi.slide[i] {
                pi.slide_rates(i, &p.err, &err_rate, &mode.pi)
            } else {
                (F::ZERO, F::ZERO)
            };
            p.slide[i] = (d_hold, d_int);
            p.lambda[i] = if d_int > d_hold {
                (-d_hold / (d_int - d_hold)).clamp(F::ZERO, F::ONE)
            } else {
                F::ZERO
            };
        }
    }

    /// What the stages of a step from `(t, y)` in `mode` take from its start
    /// (the friction's Stribeck factors where a wheel slides).
    #[inline(always)]
    pub fn start<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Start<F, NA> {
        let mut decay = [Decay::NONE; NA];
        if let Some(laws) = &self.friction {
            let p = self.evaluate::<FREE>(mode, t, y, false);
            for i in 0..self.n() {
                if FREE || !mode.stuck[i] {
                    decay[i] = laws[i].decay(mode.dir[i], p.rim[i]);
                }
            }
        }
        Start {
            heading: Heading::at(y.pose[2]),
            decay,
        }
    }

    /// `y'` in `mode` at `(t, y)`: the pose rate from `Sigma eta`, the
    /// reduced dynamics, the rolling rates, the angles' rates and the
    /// integrators, at a stage of the step that began at `start`.
    #[inline(always)]
    pub fn derivative<const FREE: bool>(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
        start: &Start<F, NA>,
    ) -> Reduced<F, K, NA, NC, NB> {
        let (sin, cos) = start.heading.sin_cos(y.pose[2]);
        let steering = &self.steering(t);
        let mut fresh = None;
        let angles = self.angles(&y.angles, &mut fresh);
        let mut slot = None;
        let reduction = self.reduction_in::<FREE>(mode, angles, &mut slot);
        // A steered body loop's allocation at the angles, once for the
        // forces and the integrators' rates.
        let moving = self.moving_alloc(angles);
        let at = At {
            t,
            angles,
            steering,
            decay: &start.decay,
        };
        let mut p = self.point::<FREE>(mode, reduction, &at, y);
        self.fill::<FREE>(&mut p, mode, reduction, moving.as_ref(), &at, y, true);
        let mut rate = Reduced::ZERO;
        let [vx, vy, w] = self.plant.body_velocity(&p.eta, angles);
        rate.pose = [cos * vx - sin * vy, sin * vx + cos * vy, w];
        if !self.kinematic() {
            rate.z = self.z_rates::<FREE>(reduction, &p);
        }
        for i in 0..self.n() {
            rate.theta[i] = p.rim[i] / self.radius[i];
        }
        // Held angles have no rates.
        if self.plant.angles() > 0 && self.held.is_none() {
            rate.angles = self.plant.angle_rates(&p.eta, angles, steering);
        }
        if self.closed_loop() {
            rate.integral = if FREE {
                held_rates(&p.err, &mode.pi, self.nc())
            } else {
                match self.closed(moving.as_ref(), angles, steering) {
                    Some((pi, _, _)) => pi.integral_rates(&p.err, &mode.pi, &p.lambda),
                    None => held_rates(&p.err, &mode.pi, self.nc()),
                }
            };
        }
        rate
    }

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

    /// What a sample shows of `(t, y)` in `mode`.
    pub fn observe(
        &self,
        mode: &Mode<F, K, NA, NC>,
        t: F,
        y: &Reduced<F, K, NA, NC, NB>,
    ) -> Point<F, K, NA, NC> {
        self.evaluate::<false>(mode, t, y, true)
    }

    /// The coordinated wheels' angles in `angles` moved onto their
    /// coordination conditions by Newton's method from where they are: the
    /// root nearest the angle they had.
    #[inline(always)]
    pub fn coordinate(&self, angles: &mut [F; NB], t: F) -> Result<(), Error<F>> {
        if self.held.is_none() && self.coordinated() {
            self.newton(angles, None, t)?;
        }
        Ok(())
    }

    #[inline(always)]
    fn coordinated(&self) -> bool {
        self.plant.angles() > 0 && self.kinds.contains(&AngleKind::Coordinated)
    }

    /// [`System::coordinate`] at a step's start, and then [`System::hold`]
    /// with the sines and cosines Newton's method took last. `settled` are
    /// the angles the last step held, with their sines and cosines: where
    /// they are `angles`, those are not taken again.
    #[inline(always)]
    pub fn coordinate_and_hold(
        &mut self,
        angles: &mut [F; NB],
        settled: Option<Angles<F, NB>>,
        t: F,
    ) -> Result<(), Error<F>> {
        let settled = settled.filter(|s| s.value == *angles);
        let known = if self.coordinated() {
            Some(self.newton(angles, settled, t)?)
        } else {
            settled
        };
        self.hold(angles, known);
        Ok(())
    }

    /// [`System::coordinate`]'s iterations from `angles` (whose sines and
    /// cosines are `known`, if taken), and the angles where they stopped
    /// with their sines and cosines. A step below rounding is not taken, so
    /// those are the angles' own.
    #[inline(always)]
    fn newton(
        &self,
        angles: &mut [F; NB],
        mut known: Option<Angles<F, NB>>,
        t: F,
    ) -> Result<Angles<F, NB>, Error<F>> {
        for _ in 0..COORDINATION_ITERATIONS {
            let at = known
                .take()
                .unwrap_or_else(|| Angles::first(*angles, self.plant.angles()));
            let (g, slope) = self.plant.coordination(&at);
            let mut done = true;
            let mut next = *angles;
            for (i, kind) in self.kinds.iter().enumerate().take(self.plant.angles()) {
                if *kind != AngleKind::Coordinated {
                    continue;
                }
                let step = g[i] / slope[i];
                if !step.is_finite() {
                    return Err(Error::Coordination { angle: i, t });
                }
                next[i] -= step;
                if step.abs() > F::of(4.0) * F::EPSILON * (F::ONE + next[i].abs()) {
                    done = false;
                }
            }
            if done {
                return Ok(at);
            }
            *angles = next;
        }
        Err(Error::Coordination {
            angle: self
                .kinds
                .iter()
                .position(|k| *k == AngleKind::Coordinated)
                .unwrap_or(0),
            t,
        })
    }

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
