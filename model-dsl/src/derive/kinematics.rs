//! `Sigma`, the forward and inverse kinematics and the kinematic model
//! `q_dot = S(q) u` (paper eq. 14-19, generalised as `conventions.md` says).

use super::coordination::{self, ChassisRow, Selection};
use super::{wheel_list, Labeled, Mobility, BODY_RATES, GLOBAL_RATES};
use crate::expr::{Expr, ExprKind};
use crate::model::{Model, WheelKind};
use crate::sym::normal::{canonical, is_zero};
use crate::sym::SymMatrix;
use crate::wheel::Constraints;

/// The names of the mobility inputs a free coordinate of the null space
/// gives: forward speed, lateral speed, turning rate (eq. 14's `v`, `omega`).
const ETA_NAMES: [&str; 3] = ["v", "v_y", "omega"];

/// `R(phi)`, robot-frame to global velocities (eq. 3).
pub(crate) fn rotation() -> SymMatrix {
    let phi = Expr::sym("phi");
    let (c, s) = (phi.cos(), phi.sin());
    SymMatrix::from_rows(
        vec![
            vec![c.clone(), -s.clone(), Expr::zero()],
            vec![s, c, Expr::zero()],
            vec![Expr::zero(), Expr::zero(), Expr::one()],
        ],
        3,
    )
}

/// `R(phi)^-1 = R(phi)^T`, global to robot-frame velocities (eq. 5, 7).
pub(super) fn rotation_inverse() -> SymMatrix {
    rotation().transpose()
}

/// The kinematic quantities shared by the outputs.
pub(super) struct Kinematics<'a> {
    model: &'a Model,
    wheels: &'a [Constraints],
    /// `Sigma`, `3 x k`, with its inputs' names.
    pub sigma: Labeled,
    /// `Sigma M`: robot-frame velocity per drive input, `3 x m`.
    drive: SymMatrix,
    /// `theta_<w>_dot` of the actuated wheels, or `eta_1..eta_k`.
    drive_inputs: Vec<String>,
    pub forward: Option<Labeled>,
    /// Wheel indices of the steered wheels whose rates are inputs.
    pub steering: Vec<usize>,
    /// Wheel index and condition of each coordinated steered wheel.
    coordinated: Vec<(usize, Expr)>,
    pub notes: Vec<String>,
}

impl<'a> Kinematics<'a> {
    pub(super) fn new(
        model: &'a Model,
        wheels: &'a [Constraints],
        rows: &[ChassisRow],
        sel: &Selection,
        mobility: &Mobility,
    ) -> Kinematics<'a> {
        let mut notes = Vec::new();
        let sigma = sigma(model, rows, &sel.basis);
        let k = sigma.matrix.ncols();
        let actuated: Vec<usize> = (0..model.wheels.len())
            .filter(|&i| model.wheels[i].actuated)
            .collect();
        let names: Vec<String> = actuated
            .iter()
            .map(|&i| model.wheels[i].name.clone())
            .collect();
        let j1a = SymMatrix::from_rows(
            actuated
                .iter()
                .map(|&i| rolling(wheels, i).row.to_vec())
                .collect(),
            3,
        );
        let j2a = diagonal(
            actuated
                .iter()
                .map(|&i| rolling(wheels, i).rate.clone())
                .collect(),
        );
        let j1a_sigma = j1a.mul_canonical(&sigma.matrix);
        let full_rank =
            !actuated.is_empty() && actuated.len() >= k && j1a_sigma.generic_rank() == k;

        let square = full_rank && actuated.len() == k;
        let inverse = if square { j1a_sigma.inverse() } else { None };
        let (drive, drive_inputs) = match &inverse {
            Some(inv) => {
                notes.extend(singular_factors(&j1a_sigma.determinant()));
                (
                    sigma.matrix.mul_canonical(&inv.mul_canonical(&j2a)),
                    actuated
                        .iter()
                        .map(|&i| format!("{}_dot", model.wheels[i].theta()))
                        .collect(),
                )
            }
            None => {
                let etas = if k == 1 {
                    "eta_1".to_string()
                } else {
                    format!("eta_1..eta_{k}")
                };
                notes.push(format!(
                    "the kinematic model is in the mobility coordinates {etas}: the \
                     actuated {} do not determine the {k} mobility input{} one to one",
                    if names.is_empty() {
                        "wheels (none)".to_string()
                    } else {
                        wheel_list(&names)
                    },
                    if k == 1 { "" } else { "s" }
                ));
                (
                    sigma.matrix.clone(),
                    (1..=k).map(|j| format!("eta_{j}")).collect(),
                )
            }
        };

        let forward = if mobility.degree_of_steerability > 0 {
            None
        } else if !full_rank {
            notes.push(format!(
                "no forward kinematics: `J1a*Sigma` of the actuated {} does not have full column rank {k}",
                if names.is_empty() { "wheels (none)".to_string() } else { wheel_list(&names) }
            ));
            None
        } else {
            let map = match &inverse {
                Some(inv) => Some(inv.mul_canonical(&j2a)),
                None => j1a_sigma.pinv().map(|p| p.mul_canonical(&j2a)),
            };
            map.map(|m| Labeled {
                rows: GLOBAL_RATES.map(String::from).to_vec(),
                cols: actuated
                    .iter()
                    .map(|&i| format!("{}_dot", model.wheels[i].theta()))
                    .collect(),
                matrix: rotation().mul_canonical(&sigma.matrix.mul_canonical(&m)),
            })
        };

        let mut steering: Vec<usize> = sel
            .independent
            .iter()
            .chain(&sel.unconstraining)
            .map(|&i| rows[i].wheel)
            .collect();
        steering.sort_unstable();
        let coordinated = sel
            .coordinated
            .iter()
            .map(|c| (rows[c.row].wheel, c.condition.clone()))
            .collect();
        Kinematics {
            model,
            wheels,
            sigma,
            drive,
            drive_inputs,
            forward,
            steering,
            coordinated,
            notes,
        }
    }

    /// `S(q)`: rows `x, y, phi` from `R(phi) Sigma M`; each `theta_<w>` from
    /// its rolling row; a castor's `beta` from its sliding row; an
    /// independent steered `beta` the identity on its rate; a coordinated one
    /// by implicit differentiation of its condition. `A(q) S(q) = 0`.
    pub(super) fn kinematic_model(&self, coordinates: &[String]) -> syn::Result<Labeled> {
        let m = self.drive.ncols();
        let s = self.steering.len();
        let mut rows: Vec<Vec<Expr>> = Vec::new();
        let global = rotation().mul_canonical(&self.drive);
        for i in 0..3 {
            rows.push(padded(
                (0..m).map(|j| global.get(i, j).clone()).collect(),
                s,
            ));
        }
        for r in self.wheels.iter().filter_map(|c| c.rolling.as_ref()) {
            let v = row_times(&r.row, &self.drive);
            rows.push(padded(
                v.into_iter().map(|e| e / r.rate.clone()).collect(),
                s,
            ));
        }
        for (i, w) in self.model.wheels.iter().enumerate() {
            match &w.kind {
                WheelKind::Castor { d } => {
                    let row = &self.wheels[i]
                        .sliding
                        .as_ref()
                        .expect("a castor has a sliding row")
                        .row;
                    let v = row_times(row, &self.drive);
                    rows.push(padded(v.into_iter().map(|e| -(e / d.clone())).collect(), s));
                }
                WheelKind::Steered => rows.push(self.steering_row(i, m)?),
                _ => {}
            }
        }
        let mut cols = self.drive_inputs.clone();
        cols.extend(
            self.steering
                .iter()
                .map(|&w| format!("{}_dot", self.model.wheels[w].beta_state())),
        );
        let n = cols.len();
        Ok(Labeled {
            rows: coordinates.iter().map(|c| format!("{c}_dot")).collect(),
            cols,
            matrix: SymMatrix::from_rows(rows, n).canonical(),
        })
    }

    /// The row of `beta_<w>` in `S`: identity on its own rate when it is an
    /// input, else `-(df/dbeta_j)/(df/dbeta_w)` on each input rate `j`.
    fn steering_row(&self, wheel: usize, m: usize) -> syn::Result<Vec<Expr>> {
        let mut row = vec![Expr::zero(); m];
        if let Some(pos) = self.steering.iter().position(|&w| w == wheel) {
            row.extend((0..self.steering.len()).map(|j| {
                if j == pos {
                    Expr::one()
                } else {
                    Expr::zero()
                }
            }));
            return Ok(row);
        }
        let w = &self.model.wheels[wheel];
        let (_, condition) = self
            .coordinated
            .iter()
            .find(|(c, _)| *c == wheel)
            .expect("every steered wheel is an input or coordinated");
        let own = canonical(&condition.diff(&w.beta_state()));
        if is_zero(&own) {
            return Err(syn::Error::new(
                w.span,
                format!(
                    "steered wheel `{}` cannot be coordinated: the condition {} = 0 does not \
                     involve its angle `{}`",
                    w.name,
                    condition,
                    w.beta_state()
                ),
            ));
        }
        row.extend(self.steering.iter().map(|&j| {
            let name = self.model.wheels[j].beta_state();
            -(condition.diff(&name) / own.clone())
        }));
        Ok(row)
    }

    /// `theta_dot_i = J1_i R(phi)^-1 xi_dot / (r_i cos(gamma_i))` for every
    /// wheel with a rolling angle, then `beta_dot = -C1 R(phi)^-1 xi_dot / d`
    /// for every castor.
    pub(super) fn inverse_kinematics(&self) -> Labeled {
        let rinv = rotation_inverse();
        let mut names = Vec::new();
        let mut rows = Vec::new();
        for (w, c) in self.model.wheels.iter().zip(self.wheels) {
            if let Some(r) = &c.rolling {
                names.push(format!("{}_dot", w.theta()));
                rows.push(
                    row_times(&r.row, &rinv)
                        .into_iter()
                        .map(|e| e / r.rate.clone())
                        .collect(),
                );
            }
        }
        for (w, c) in self.model.wheels.iter().zip(self.wheels) {
            if let (WheelKind::Castor { d }, Some(s)) = (&w.kind, &c.sliding) {
                names.push(format!("{}_dot", w.beta_state()));
                rows.push(
                    row_times(&s.row, &rinv)
                        .into_iter()
                        .map(|e| -(e / d.clone()))
                        .collect(),
                );
            }
        }
        Labeled {
            rows: names,
            cols: GLOBAL_RATES.map(String::from).to_vec(),
            matrix: SymMatrix::from_rows(rows, 3).canonical(),
        }
    }

    /// Each actuated wheel's rim speed `v_<w> = r theta_dot` as a row on
    /// `xi_dot_L`: its rolling row over `cos(gamma)`.
    pub(super) fn rolling_rows(&self) -> Labeled {
        let mut names = Vec::new();
        let mut rows = Vec::new();
        for (w, c) in self.model.wheels.iter().zip(self.wheels) {
            if let (true, Some(r)) = (w.actuated, &c.rolling) {
                names.push(format!("v_{}", w.name));
                rows.push(r.row.iter().map(|e| e / &r.roller_cos).collect());
            }
        }
        Labeled {
            rows: names,
            cols: BODY_RATES.map(String::from).to_vec(),
            matrix: SymMatrix::from_rows(rows, 3).canonical(),
        }
    }
}

/// `Sigma`: a basis of the null space of the independent rows of `C1*`,
/// by RREF when they are constant, fraction-free when they depend on the
/// steering angles (so `Sigma` has no poles at particular angles).
fn sigma(model: &Model, rows: &[ChassisRow], basis: &[usize]) -> Labeled {
    let (matrix, free) = if basis.is_empty() {
        (SymMatrix::identity(3), vec![0, 1, 2])
    } else {
        let c = coordination::stack(rows, basis);
        let states: Vec<String> = model
            .wheels
            .iter()
            .filter(|w| w.kind.has_beta_state())
            .map(|w| w.beta_state())
            .collect();
        let symbols = c.symbols();
        if states.iter().any(|s| symbols.contains(s)) {
            // A fraction-free column scales its free coordinate by a function
            // of the angles, so it is no longer `v` or `omega` itself.
            let ns = c.nullspace_fraction_free();
            let names = (1..=ns.free.len()).map(|j| format!("eta_{j}")).collect();
            return Labeled {
                rows: BODY_RATES.map(String::from).to_vec(),
                cols: names,
                matrix: ns.basis.canonical(),
            };
        }
        let ns = c.nullspace();
        (ns.basis.canonical(), ns.free)
    };
    Labeled {
        rows: BODY_RATES.map(String::from).to_vec(),
        cols: free.iter().map(|&f| ETA_NAMES[f].to_string()).collect(),
        matrix,
    }
}

/// The rolling constraint of a wheel known to have one.
fn rolling(wheels: &[Constraints], i: usize) -> &crate::wheel::Rolling {
    wheels[i]
        .rolling
        .as_ref()
        .expect("actuated wheels have rolling rows (checked before)")
}

fn diagonal(entries: Vec<Expr>) -> SymMatrix {
    let n = entries.len();
    let mut m = SymMatrix::zeros(n, n);
    for (i, e) in entries.into_iter().enumerate() {
        m.set(i, i, e);
    }
    m
}

/// `row * m` for a 3-entry row and a `3 x n` matrix.
fn row_times(row: &[Expr; 3], m: &SymMatrix) -> Vec<Expr> {
    let p = SymMatrix::from_rows(vec![row.to_vec()], 3).mul_canonical(m);
    (0..p.ncols()).map(|j| p.get(0, j).clone()).collect()
}

/// `entries` followed by `extra` zeros.
fn padded(mut entries: Vec<Expr>, extra: usize) -> Vec<Expr> {
    entries.extend(std::iter::repeat_n(Expr::zero(), extra));
    entries
}

/// Notes naming the factors of `det(J1a*Sigma)` that can vanish: cheap
/// factoring only, the top-level product of the simplified determinant.
fn singular_factors(det: &Expr) -> Vec<String> {
    let det = canonical(det);
    let mut factors = Vec::new();
    collect_factors(&det, &mut factors);
    factors
        .into_iter()
        .filter(|f| !f.symbols().is_empty())
        .map(|f| format!("`J1a*Sigma` is singular when {f} = 0"))
        .collect()
}

fn collect_factors(e: &Expr, out: &mut Vec<Expr>) {
    match e.kind() {
        ExprKind::Mul(a, b) => {
            collect_factors(a, out);
            collect_factors(b, out);
        }
        ExprKind::Div(a, _) | ExprKind::Neg(a) => collect_factors(a, out),
        ExprKind::Pow(a, n) if *n > 0 => collect_factors(a, out),
        _ => {
            if !out.contains(e) {
                out.push(e.clone());
            }
        }
    }
}
