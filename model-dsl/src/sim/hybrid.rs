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

use super::friction::FrictionLaw;
use super::input::PiecewiseLinear;
use super::pi_loop::{pseudo_inverse, PiLoop, PiMode};
use super::{Plant, SimError};
use crate::model::LoopKind;
use nalgebra::{DMatrix, DVector};

/// What drives the robot.
#[derive(Clone)]
pub(crate) enum Forcing {
    /// Traction forces given in time, per wheel.
    Open(Vec<PiecewiseLinear>),
    /// The internal PI loop.
    Closed(PiLoop),
    /// The ideal kinematic model: `eta` is the setpoint.
    Kinematic(Vec<f64>),
}

/// The robot with its forcing and friction, ready to be stepped.
#[derive(Clone)]
pub(crate) struct System<'a> {
    plant: &'a dyn Plant,
    pub k: usize,
    pub n: usize,
    mass: DMatrix<f64>,
    mass_inv: DMatrix<f64>,
    force_map: DMatrix<f64>,
    radius: Vec<f64>,
    friction: Option<Vec<FrictionLaw>>,
    forcing: Forcing,
}

/// The state in full coordinates.
#[derive(Clone, Debug)]
pub(crate) struct Full {
    pub pose: [f64; 3],
    pub eta: Vec<f64>,
    pub wheel_angle: Vec<f64>,
    pub integral: Vec<f64>,
}

/// One mode: stuck set, sliding directions, controller state, and the
/// matrices of the reduced dynamics.
#[derive(Clone, Debug)]
pub(crate) struct Mode {
    pub stuck: Vec<bool>,
    /// `+-1` for a slipping wheel under friction, `0` otherwise.
    pub dir: Vec<f64>,
    pub pi: Option<PiMode>,
    /// Per slipping wheel, `min(0, dir v)` when the mode began: a wheel that
    /// just broke away sits at a rim speed of rounding size (`N_S z` is
    /// orthogonal to its row only to rounding), possibly on the wrong side of
    /// zero; its event function counts from there so that it does not fire
    /// at once.
    rim_offset: Vec<f64>,
    stuck_idx: Vec<usize>,
    /// `N_S`, `k x m`.
    basis: DMatrix<f64>,
    /// `(N^T M N)^-1 N^T`, `m x k`.
    reduced: DMatrix<f64>,
    /// `pinv(C_S M^-1 C_S^T) C_S M^-1`, `|S| x k`.
    hold_map: DMatrix<f64>,
}

/// The mode a switch comes from: its stuck set, its sliding directions,
/// the reduced state in it and its controller mode (no state and no
/// controller mode at the start of a run).
pub(crate) struct Origin<'a> {
    pub stuck: &'a [bool],
    pub dir: &'a [f64],
    pub y: Option<&'a [f64]>,
    /// The controller's mode there.
    pub pi: Option<&'a PiMode>,
}

/// Everything known at one instant of a mode.
#[derive(Clone, Default)]
pub(crate) struct Point {
    pub eta: Vec<f64>,
    pub rim: Vec<f64>,
    pub force: Vec<f64>,
    pub friction: Vec<f64>,
    err: Vec<f64>,
    pub commands: Vec<f64>,
    /// The generalised force `B (F - F_fr)_free - bias`.
    general: Vec<f64>,
    /// `general` with the stuck wheels' traction added.
    with_stuck: Vec<f64>,
    /// Per wheel sliding along its limit: `(d_hold, d_int)` of
    /// `PiLoop::slide_rates`; empty when none slides.
    slide: Vec<(f64, f64)>,
    /// Per wheel: the fraction of their errors its held channels integrate
    /// while it slides.
    lambda: Vec<f64>,
    /// Scratch of the slides' rates: `z_dot`, `eta_dot`, the errors' rates.
    z_dot: Vec<f64>,
    eta_dot: Vec<f64>,
    err_rate: Vec<f64>,
}

impl<'a> System<'a> {
    /// Checks the plant's matrices and the friction laws.
    pub fn new(
        plant: &'a dyn Plant,
        friction: Option<Vec<FrictionLaw>>,
        forcing: Forcing,
    ) -> Result<System<'a>, SimError> {
        let k = plant.mobility();
        let n = plant.wheels();
        let mass = plant.mass_matrix();
        let force_map = plant.force_map();
        if mass.shape() != (k, k) {
            return Err(SimError::new(format!(
                "the plant's mass matrix is {}x{}; expected {k}x{k}",
                mass.nrows(),
                mass.ncols()
            )));
        }
        if force_map.shape() != (k, n) {
            return Err(SimError::new(format!(
                "the plant's force map is {}x{}; expected {k}x{n}",
                force_map.nrows(),
                force_map.ncols()
            )));
        }
        let symmetric = (&mass - mass.transpose()).amax() <= 1e-12 * mass.amax();
        let mass_inv = match mass.clone().cholesky() {
            Some(ch) if symmetric && mass.iter().all(|m| m.is_finite()) => ch.inverse(),
            _ => {
                return Err(SimError::new(
                    "the plant's mass matrix is not symmetric positive definite",
                ))
            }
        };
        if !force_map.iter().all(|b| b.is_finite()) {
            return Err(SimError::new("the plant's force map is not finite"));
        }
        let radius: Vec<f64> = (0..n).map(|i| plant.wheel_radius(i)).collect();
        if let Some((i, r)) = radius
            .iter()
            .enumerate()
            .find(|(_, r)| !r.is_finite() || **r <= 0.0)
        {
            return Err(SimError::new(format!(
                "wheel {i} has radius {r}; it must be > 0"
            )));
        }
        if let Some(laws) = &friction {
            if laws.len() != n {
                return Err(SimError::new(format!(
                    "{} friction laws for {n} actuated wheels",
                    laws.len()
                )));
            }
            for law in laws {
                law.validate()?;
            }
        }
        Ok(System {
            plant,
            k,
            n,
            mass,
            mass_inv,
            force_map,
            radius,
            friction: if matches!(forcing, Forcing::Kinematic(_)) {
                None
            } else {
                friction
            },
            forcing,
        })
    }

    pub fn force_map(&self) -> &DMatrix<f64> {
        &self.force_map
    }

    /// Closed loop: sets the setpoint for the interval that starts at `t`
    /// (`PiLoop::select`) and returns the time of its next jump, if any.
    pub fn select_setpoint(&mut self, t: f64) -> Option<f64> {
        match &mut self.forcing {
            Forcing::Closed(pi) => pi.select(t),
            _ => None,
        }
    }

    pub fn channels(&self) -> usize {
        match &self.forcing {
            Forcing::Closed(pi) => pi.channels(),
            _ => 0,
        }
    }

    /// Length of the reduced state `[pose, z, wheel angles, integrals]`.
    fn offsets(&self, mode: &Mode) -> (usize, usize) {
        let m = mode.basis.ncols();
        (3 + m, 3 + m + self.n)
    }

    /// The reduced state of `full` in `mode` (`z = N^T eta`).
    pub fn reduce(&self, mode: &Mode, full: &Full) -> Vec<f64> {
        let eta = DVector::from_column_slice(&full.eta);
        let z = mode.basis.tr_mul(&eta);
        let mut y = full.pose.to_vec();
        y.extend(z.iter());
        y.extend(&full.wheel_angle);
        y.extend(&full.integral);
        y
    }

    /// The full state of the reduced `y` in `mode`.
    pub fn expand(&self, mode: &Mode, y: &[f64]) -> Full {
        let (o1, o2) = self.offsets(mode);
        Full {
            pose: [y[0], y[1], y[2]],
            eta: self.eta_of(mode, &y[3..o1]),
            wheel_angle: y[o1..o2].to_vec(),
            integral: y[o2..].to_vec(),
        }
    }

    /// The wheels' rolling angles in the reduced `y` of `mode`.
    pub fn wheel_angles<'y>(&self, mode: &Mode, y: &'y [f64]) -> &'y [f64] {
        let (o1, o2) = self.offsets(mode);
        &y[o1..o2]
    }

    fn eta_of(&self, mode: &Mode, z: &[f64]) -> Vec<f64> {
        let mut eta = Vec::new();
        self.eta_into(mode, z, &mut eta);
        eta
    }

    /// `eta = N_S z` into `out`, reusing its allocation.
    fn eta_into(&self, mode: &Mode, z: &[f64], out: &mut Vec<f64>) {
        out.clear();
        if let Forcing::Kinematic(setpoint) = &self.forcing {
            out.extend_from_slice(setpoint);
        } else if mode.stuck_idx.is_empty() {
            out.extend_from_slice(z);
        } else {
            // `+ 0.0` turns the `-0.0` of an empty sum (a fully stuck robot) into 0.
            out.extend(
                (0..self.k)
                    .map(|r| (0..z.len()).map(|c| mode.basis[(r, c)] * z[c]).sum::<f64>() + 0.0),
            );
        }
    }

    /// The rim speeds `force_map^T eta`, exactly 0 for the `stuck` wheels.
    pub fn rim_speeds(&self, eta: &[f64], stuck: &[bool]) -> Vec<f64> {
        let mut rim = Vec::new();
        self.rim_speeds_into(eta, stuck, &mut rim);
        rim
    }

    /// [`System::rim_speeds`] into `out`, reusing its allocation.
    fn rim_speeds_into(&self, eta: &[f64], stuck: &[bool], out: &mut Vec<f64>) {
        out.clear();
        out.extend((0..self.n).map(|i| {
            if stuck[i] {
                0.0
            } else {
                (0..self.k).map(|r| self.force_map[(r, i)] * eta[r]).sum()
            }
        }));
    }

    /// Builds the mode's matrices for the stuck set and directions.
    fn build_mode(
        &self,
        stuck: Vec<bool>,
        dir: Vec<f64>,
        pi: Option<PiMode>,
    ) -> Result<Mode, SimError> {
        let k = self.k;
        let stuck_idx: Vec<usize> = (0..self.n).filter(|&i| stuck[i]).collect();
        let kinematic = matches!(self.forcing, Forcing::Kinematic(_));
        if kinematic {
            return Ok(Mode {
                rim_offset: vec![0.0; stuck.len()],
                stuck,
                dir,
                pi,
                stuck_idx,
                basis: DMatrix::zeros(k, 0),
                reduced: DMatrix::zeros(0, k),
                hold_map: DMatrix::zeros(0, k),
            });
        }
        if stuck_idx.is_empty() {
            return Ok(Mode {
                rim_offset: vec![0.0; stuck.len()],
                stuck,
                dir,
                pi,
                stuck_idx,
                basis: DMatrix::identity(k, k),
                reduced: self.mass_inv.clone(),
                hold_map: DMatrix::zeros(0, k),
            });
        }
        let c_s = DMatrix::from_fn(stuck_idx.len(), k, |r, c| self.force_map[(c, stuck_idx[r])]);
        let basis = null_basis(&c_s);
        let m = basis.ncols();
        let reduced = if m == 0 {
            DMatrix::zeros(0, k)
        } else {
            let projected = basis.tr_mul(&self.mass) * &basis;
            let inv = projected
                .cholesky()
                .ok_or_else(|| SimError::new("the reduced mass matrix is not positive definite"))?
                .inverse();
            inv * basis.transpose()
        };
        let cm = &c_s * &self.mass_inv;
        let coupling = &cm * c_s.transpose();
        let hold_map = pseudo_inverse(&coupling)? * cm;
        Ok(Mode {
            rim_offset: vec![0.0; stuck.len()],
            stuck,
            dir,
            pi,
            stuck_idx,
            basis,
            reduced,
            hold_map,
        })
    }

    /// Evaluates the mode at `(t, y)`; with `rate` it also writes `y'`.
    pub fn evaluate(&self, mode: &Mode, t: f64, y: &[f64], rate: Option<&mut [f64]>) -> Point {
        let mut point = Point::default();
        self.evaluate_into(mode, t, y, &mut point, rate);
        point
    }

    /// [`System::evaluate`] into `p`, reusing its buffers: the simulator's
    /// hot path, which allocates nothing once `p` has been filled once.
    pub fn evaluate_into(
        &self,
        mode: &Mode,
        t: f64,
        y: &[f64],
        p: &mut Point,
        rate: Option<&mut [f64]>,
    ) {
        let (o1, o2) = self.offsets(mode);
        self.eta_into(mode, &y[3..o1], &mut p.eta);
        self.rim_speeds_into(&p.eta, &mode.stuck, &mut p.rim);
        let integral = &y[o2..];
        p.err.clear();
        p.commands.clear();
        p.force.clear();
        match &self.forcing {
            Forcing::Open(inputs) => p.force.extend(inputs.iter().map(|f| f.at(t))),
            Forcing::Closed(pi) => {
                pi.errors_into(&p.eta, &p.rim, &mut p.err);
                pi.commands_into(&p.err, integral, &mut p.commands);
                let pi_mode = mode.pi.as_ref().expect("closed-loop modes carry a PI mode");
                pi.forces_into(&p.commands, pi_mode, &mut p.force);
            }
            Forcing::Kinematic(_) => p.force.resize(self.n, 0.0),
        }
        p.friction.clear();
        p.friction.resize(self.n, 0.0);
        if let Some(laws) = &self.friction {
            for (i, law) in laws.iter().enumerate() {
                if !mode.stuck[i] {
                    p.friction[i] = law.sliding_along(mode.dir[i], p.rim[i]);
                }
            }
        }
        let kinematic = matches!(self.forcing, Forcing::Kinematic(_));
        let general = &mut p.general;
        general.clear();
        general.resize(self.k, 0.0);
        if !kinematic {
            self.plant.bias(&p.eta, general);
            for g in general.iter_mut() {
                *g = -*g;
            }
            for i in (0..self.n).filter(|&i| !mode.stuck[i]) {
                for (r, g) in general.iter_mut().enumerate() {
                    *g += self.force_map[(r, i)] * (p.force[i] - p.friction[i]);
                }
            }
        }
        if !mode.stuck_idx.is_empty() {
            let with_stuck = &mut p.with_stuck;
            with_stuck.clear();
            with_stuck.extend_from_slice(general);
            for &i in &mode.stuck_idx {
                for (r, g) in with_stuck.iter_mut().enumerate() {
                    *g += self.force_map[(r, i)] * p.force[i];
                }
            }
            for (s, &i) in mode.stuck_idx.iter().enumerate() {
                p.friction[i] = (0..self.k)
                    .map(|r| mode.hold_map[(s, r)] * with_stuck[r])
                    .sum();
            }
        }
        self.sliding_into(mode, p);
        if let Some(rate) = rate {
            let [vx, vy, w] = self.plant.body_velocity(&p.eta);
            let (sin, cos) = y[2].sin_cos();
            rate[0] = cos * vx - sin * vy;
            rate[1] = sin * vx + cos * vy;
            rate[2] = w;
            for j in 0..(o1 - 3) {
                rate[3 + j] = (0..self.k)
                    .map(|r| mode.reduced[(j, r)] * p.general[r])
                    .sum();
            }
            for i in 0..self.n {
                rate[o1 + i] = p.rim[i] / self.radius[i];
            }
            if let (Forcing::Closed(pi), Some(pi_mode)) = (&self.forcing, &mode.pi) {
                pi.integral_rates(&p.err, pi_mode, &p.lambda, &mut rate[o2..]);
            }
        }
    }

    /// The sliding wheels' rates (`PiLoop::slide_rates`) and integration
    /// fractions into `p`, from the generalised force already in it; empty
    /// when no wheel slides along its limit.
    fn sliding_into(&self, mode: &Mode, p: &mut Point) {
        p.slide.clear();
        p.lambda.clear();
        let (Forcing::Closed(pi), Some(pi_mode)) = (&self.forcing, &mode.pi) else {
            return;
        };
        if !pi_mode.slide.iter().any(|&s| s) {
            return;
        }
        let m = mode.basis.ncols();
        let Point {
            general,
            z_dot,
            eta_dot,
            err_rate,
            ..
        } = p;
        z_dot.clear();
        z_dot.extend((0..m).map(|j| {
            (0..self.k)
                .map(|r| mode.reduced[(j, r)] * general[r])
                .sum::<f64>()
        }));
        eta_dot.clear();
        eta_dot.extend(
            (0..self.k).map(|r| (0..m).map(|j| mode.basis[(r, j)] * z_dot[j]).sum::<f64>()),
        );
        match pi.loop_kind {
            LoopKind::Body => {
                err_rate.clear();
                err_rate.extend_from_slice(eta_dot);
            }
            LoopKind::Wheels => self.rim_speeds_into(eta_dot, &mode.stuck, err_rate),
        }
        // The setpoint is constant: the errors change as the measurements do.
        for e in err_rate.iter_mut() {
            *e = -*e;
        }
        for i in 0..self.n {
            let (d_hold, d_int) = if pi_mode.slide[i] {
                pi.slide_rates(i, &p.err, &p.err_rate, pi_mode)
            } else {
                (0.0, 0.0)
            };
            p.slide.push((d_hold, d_int));
            p.lambda.push(if d_int > d_hold {
                (-d_hold / (d_int - d_hold)).clamp(0.0, 1.0)
            } else {
                0.0
            });
        }
    }

    /// The mode's event functions at `(t, y)`, each `>= 0` inside it, into
    /// `out`; `p` is scratch for the evaluation.
    pub fn event_values(&self, mode: &Mode, t: f64, y: &[f64], p: &mut Point, out: &mut Vec<f64>) {
        out.clear();
        if matches!(self.forcing, Forcing::Kinematic(_)) {
            return;
        }
        self.evaluate_into(mode, t, y, p, None);
        if let Some(laws) = &self.friction {
            for (i, law) in laws.iter().enumerate() {
                out.push(if mode.stuck[i] {
                    law.f_s() * law.f_s() - p.friction[i] * p.friction[i]
                } else {
                    mode.dir[i] * p.rim[i] - mode.rim_offset[i]
                });
            }
        }
        if let (Forcing::Closed(pi), Some(pi_mode)) = (&self.forcing, &mode.pi) {
            pi.event_values(&p.err, &p.commands, pi_mode, &p.slide, out);
        }
    }

    /// The mode the state `full` is in at time `t`, coming from a mode with
    /// stuck set `stuck` and directions `dir` (see the module docs), and the
    /// state projected on it, reduced to the mode's coordinates. The reduced
    /// state is the one the mode's event offsets were measured at: a round
    /// trip through the full coordinates would move them by rounding, enough
    /// to fire an event at once and switch back and forth at one instant.
    pub fn resolve(
        &self,
        t: f64,
        full: &Full,
        from: &Origin,
    ) -> Result<(Mode, Vec<f64>), SimError> {
        let rim = self.rim_speeds(&full.eta, from.stuck);
        let mut pi_mode = match &self.forcing {
            Forcing::Closed(pi) => {
                let err = pi.errors(&full.eta, &rim);
                Some(pi.mode(&err, &pi.commands(&err, &full.integral)))
            }
            _ => None,
        };
        let Some(laws) = &self.friction else {
            let mut mode = self.build_mode(vec![false; self.n], vec![0.0; self.n], pi_mode)?;
            let y = match from.y {
                Some(y) => y.to_vec(),
                None => self.reduce(&mode, full),
            };
            self.settle_limits(t, &mut mode, &y, from);
            return Ok((mode, y));
        };
        let mut settled = self.settle_friction(laws, t, full, from, pi_mode.clone())?;
        for _pass in 0..2 {
            let Forcing::Closed(pi) = &self.forcing else {
                break;
            };
            let (_, _, point) = &settled;
            let next_pi = Some(pi.mode(&point.err, &point.commands));
            if next_pi == pi_mode {
                break;
            }
            pi_mode = next_pi;
            settled = self.settle_friction(laws, t, full, from, pi_mode.clone())?;
        }
        let (mut mode, y, _) = settled;
        self.settle_limits(t, &mut mode, &y, from);
        Ok((mode, y))
    }

    /// The controller part of `resolve` for the wheels on their force
    /// limit: those that were sliding along it, or whose saturation just
    /// switched. The rates of `PiLoop::slide_rates` decide, not the command
    /// itself, which sits on the limit to rounding: with the channels held
    /// the command stays beyond it (saturated), with them integrating it
    /// comes back inside (linear), or neither, and the wheel slides along
    /// the limit. A wheel that was sliding is decided on the rates of the
    /// mode it slid in, the values its events saw. A wheel slides only when
    /// no other saturated wheel holds a channel it holds, so that each held
    /// channel has one integration fraction. Then the offsets of the
    /// controller's wheel events are measured on `y`.
    fn settle_limits(&self, t: f64, mode: &mut Mode, y: &[f64], from: &Origin) {
        let (Forcing::Closed(pi), Some(prev)) = (&self.forcing, from.pi) else {
            return;
        };
        let Some(mut current) = mode.pi.clone() else {
            return;
        };
        mode.pi = Some(prev.clone());
        let before = self.evaluate(mode, t, y, None);
        let err = before.err.clone();
        for i in (0..self.n).filter(|&i| prev.slide[i]) {
            current = Self::limit_decision(pi, &err, &current, (i, prev.sat[i]), before.slide[i]);
        }
        for i in 0..self.n {
            if prev.slide[i] || prev.sat[i] == current.sat[i] {
                continue;
            }
            let s = if current.sat[i] != 0 {
                current.sat[i]
            } else {
                prev.sat[i]
            };
            let held: Vec<usize> = (0..pi.channels())
                .filter(|&c| pi.pushes(i, s, c, &err))
                .collect();
            let shared = (0..self.n).any(|j| {
                j != i
                    && current.sat[j] != 0
                    && held.iter().any(|&c| pi.pushes(j, current.sat[j], c, &err))
            });
            if held.is_empty() || shared {
                continue;
            }
            let mut sat = current.sat.clone();
            let mut slide = current.slide.clone();
            sat[i] = s;
            slide[i] = true;
            mode.pi = Some(pi.mode_with(&err, sat, slide));
            let rates = self.evaluate(mode, t, y, None).slide[i];
            current = Self::limit_decision(pi, &err, &current, (i, s), rates);
        }
        mode.pi = Some(current.clone());
        let p = self.evaluate(mode, t, y, None);
        current.sat_offset = pi
            .saturation_values(&p.commands, &current)
            .enumerate()
            .map(|(i, v)| if current.slide[i] { -p.slide[i].0 } else { v }.min(0.0))
            .collect();
        current.slide_offset = (0..self.n)
            .map(|i| {
                if current.slide[i] {
                    p.slide[i].1.min(0.0)
                } else {
                    0.0
                }
            })
            .collect();
        mode.pi = Some(current);
    }

    /// `current` with wheel `i` on its limit at `s` decided by its rates:
    /// saturated when holding keeps it beyond the limit (`d_hold >= 0`),
    /// linear when integrating brings it inside (`d_int <= 0`), sliding
    /// otherwise.
    fn limit_decision(
        pi: &PiLoop,
        err: &[f64],
        current: &PiMode,
        (i, s): (usize, i8),
        (d_hold, d_int): (f64, f64),
    ) -> PiMode {
        let mut sat = current.sat.clone();
        let mut slide = current.slide.clone();
        sat[i] = if d_hold < 0.0 && d_int <= 0.0 { 0 } else { s };
        slide[i] = d_hold < 0.0 && d_int > 0.0;
        pi.mode_with(err, sat, slide)
    }

    /// The friction part of `System::resolve` for a given controller
    /// mode: the candidates stick unless they need more than `F_s`; the one
    /// exceeding it most breaks away first, and the rest are re-solved.
    fn settle_friction(
        &self,
        laws: &[FrictionLaw],
        t: f64,
        full: &Full,
        from: &Origin,
        pi_mode: Option<PiMode>,
    ) -> Result<(Mode, Vec<f64>, Point), SimError> {
        let rim = self.rim_speeds(&full.eta, from.stuck);
        let mut set: Vec<bool> = (0..self.n)
            .map(|i| from.stuck[i] || from.dir[i] * rim[i] <= 0.0)
            .collect();
        let mut dirs: Vec<f64> = (0..self.n)
            .map(|i| if set[i] { 0.0 } else { from.dir[i] })
            .collect();
        loop {
            let mode = self.build_mode(set.clone(), dirs.clone(), pi_mode.clone())?;
            // The same stuck set has the same basis: the state an event was
            // found on is kept as it is, so that the decisions here agree
            // with that event's sign (a round trip through full coordinates
            // would move the forces by rounding, and a stuck wheel at its
            // breakaway force could then hold here and fire again at once).
            let y = match from.y {
                Some(y) if mode.stuck == from.stuck => y.to_vec(),
                _ => self.reduce(&mode, full),
            };
            let point = self.evaluate(&mode, t, &y, None);
            let worst = (0..self.n)
                .filter(|&i| set[i])
                .map(|i| (i, point.friction[i].abs() - laws[i].f_s()))
                .filter(|&(_, excess)| excess > 0.0)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            match worst {
                Some((i, _)) => {
                    set[i] = false;
                    dirs[i] = point.friction[i].signum();
                }
                None => {
                    let mut mode = mode;
                    for i in (0..self.n).filter(|&i| !set[i]) {
                        mode.rim_offset[i] = (dirs[i] * point.rim[i]).min(0.0);
                    }
                    return Ok((mode, y, point));
                }
            }
        }
    }
}

/// An orthonormal basis of the null space of `c` (`s x k`), from the right
/// singular vectors whose singular values vanish (relative tolerance).
fn null_basis(c: &DMatrix<f64>) -> DMatrix<f64> {
    let (s, k) = c.shape();
    let rows = s.max(k);
    let mut padded = DMatrix::zeros(rows, k);
    padded.rows_mut(0, s).copy_from(c);
    let svd = padded.svd(false, true);
    let v_t = svd.v_t.expect("v_t was requested");
    let largest = svd.singular_values.max();
    let tol = largest * f64::EPSILON * rows as f64;
    let columns: Vec<DVector<f64>> = (0..k)
        .filter(|&i| svd.singular_values[i] <= tol)
        .map(|i| v_t.row(i).transpose())
        .collect();
    if columns.is_empty() {
        DMatrix::zeros(k, 0)
    } else {
        DMatrix::from_columns(&columns)
    }
}
