//! A mode of the hybrid model and its reduced coordinates.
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

use super::System;
use crate::drive::{Control, Inputs};
use crate::linalg::{dot, invert, orthonormal_basis};
use crate::pi_loop::PiMode;
use crate::plant::{Angles, Plant};
use crate::real::Real;
use crate::state::{Full, Reduced, Sizes};

/// The matrices of a mode's reduced dynamics.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reduction<F, const K: usize, const NA: usize> {
    /// `N_S` (`k x m`, the first `m` columns), orthonormal.
    pub(super) basis: [[F; K]; K],
    pub m: usize,
    /// `(N^T M N)^-1 N^T` (`m x k`).
    pub(super) reduced: [[F; K]; K],
    /// `pinv(C_S M^-1 C_S^T) C_S M^-1` (`ns x k`).
    pub(super) hold_map: [[F; K]; NA],
    /// The rank of the stuck rows `C_S`.
    pub(super) rank: usize,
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
    pub(super) stuck_idx: [usize; NA],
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

impl<F, P, S, const K: usize, const NA: usize, const NC: usize, const NB: usize>
    System<F, P, S, K, NA, NC, NB>
where
    F: Real,
    P: Plant<F, K, NA, NB>,
    S: Inputs<F, NA, NB>,
{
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
    pub(super) fn eta_of<const FREE: bool>(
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
    pub(super) fn reduction_in<'a, const FREE: bool>(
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
}
