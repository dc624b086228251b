//! The derivation of a robot's constraint matrix, mobility and kinematic
//! model from its wheels (paper section 2.1-2.2, generalised after Campion et
//! al.; `conventions.md` is the authority).
//!
//! The pipeline: each wheel's rows from the [`crate::wheel`] catalogue; the
//! constraint matrix `A(q)` (eq. 13); the independent rows of `C1*` and any
//! steering coordination; `Sigma`, a basis of the admissible robot-frame
//! velocities; then the forward and inverse kinematics and the kinematic model
//! `q_dot = S(q) u` (eq. 19).

mod coordination;
mod kinematics;
mod mobility;

pub(crate) use kinematics::rotation;
pub use mobility::{Mobility, CAMPION_CLASSES};

use crate::expr::Expr;
use crate::model::{Model, WheelKind};
use crate::sym::normal::{canonical, is_zero};
use crate::sym::SymMatrix;
use crate::wheel::{self, Constraints};
use coordination::{ChassisRow, Locked, Selection};
use proc_macro2::Span;

/// A matrix with names for its rows and columns.
#[derive(Clone, Debug)]
pub struct Labeled {
    pub rows: Vec<String>,
    pub cols: Vec<String>,
    pub matrix: SymMatrix,
}

impl Labeled {
    /// The same matrix with every entry through the e-graph pass
    /// ([`crate::sym::polish_all`]): the printed, simplified form.
    pub fn polished(self) -> Labeled {
        Labeled {
            matrix: self.matrix.polished(),
            ..self
        }
    }

    /// The entry at the named row and column.
    pub fn entry(&self, row: &str, col: &str) -> Option<&Expr> {
        let i = self.rows.iter().position(|r| r == row)?;
        let j = self.cols.iter().position(|c| c == col)?;
        Some(self.matrix.get(i, j))
    }

    /// The named row, if any.
    pub fn row(&self, name: &str) -> Option<SymMatrix> {
        let i = self.rows.iter().position(|r| r == name)?;
        Some(self.matrix.row(i))
    }
}

/// Everything derived from a model's wheels.
#[derive(Clone, Debug)]
pub struct Derivation {
    pub robot: String,
    /// `x, y, phi, theta_<w>.., beta_<w>..` in declaration order.
    pub coordinates: Vec<String>,
    pub mobility: Mobility,
    /// `A(q)`: rows `<wheel>.rolling`, `<wheel>.sliding`; columns the
    /// coordinates' rates (named as the coordinates).
    pub constraint_matrix: Labeled,
    /// Sliding rows of the fixed and steered wheels; columns `x_dot_L,
    /// y_dot_L, phi_dot`.
    pub c1_star: Labeled,
    /// A basis of `null(C1*)` in the robot frame; columns the mobility
    /// inputs `v`, `v_y`, `omega` its free coordinates name.
    pub sigma: Labeled,
    /// `S(q)`: rows `<coord>_dot`; columns the inputs.
    pub kinematic_model: Labeled,
    /// Actuated wheel speeds to `[x_dot, y_dot, phi_dot]`; only for
    /// `delta_s = 0` and `J1a*Sigma` of full column rank.
    pub forward_kinematics: Option<Labeled>,
    /// `[x_dot, y_dot, phi_dot]` to every wheel's `theta_<w>_dot` and every
    /// castor's `beta_<w>_dot`.
    pub inverse_kinematics: Labeled,
    /// The rim speed `v_<w> = r theta_dot` of each actuated wheel as a row on
    /// `xi_dot_L` (its `J1` over `cos(gamma)`).
    pub rolling_rows: Labeled,
    /// Conditions that must each equal 0 for the robot to move (Ackermann).
    pub steering_coordination: Vec<Expr>,
    /// `beta_<w>` of the independent steered wheels, in declaration order.
    pub independent_steering: Vec<String>,
    /// `beta_<w>` of the coordinated steered wheels, one per entry of
    /// `steering_coordination` (the wheel whose angle its condition fixes).
    pub coordinated_steering: Vec<String>,
    pub notes: Vec<String>,
}

/// The robot-frame velocity names, the columns of `C1*` and `rolling_rows`.
pub const BODY_RATES: [&str; 3] = ["x_dot_L", "y_dot_L", "phi_dot"];
/// The global velocity names.
pub const GLOBAL_RATES: [&str; 3] = ["x_dot", "y_dot", "phi_dot"];

/// `` `a`, `b` and `c` `` as prose, with "wheel"/"wheels" in front.
pub(crate) fn wheel_list(names: &[String]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    let list = match quoted.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    };
    let noun = if names.len() == 1 { "wheel" } else { "wheels" };
    format!("{noun} {list}")
}

/// Derives the constraint matrix, mobility and kinematics of `model`.
///
/// Errors carry the spans of the wheels at fault: a zero radius, a Swedish
/// wheel with `cos(gamma) = 0`, a castor without offset, an actuated
/// spherical wheel, or wheels whose sliding rows lock the chassis.
pub fn derive(model: &Model) -> syn::Result<Derivation> {
    let wheels: Vec<Constraints> = model
        .wheels
        .iter()
        .map(|w| canonical_constraints(wheel::constraints(model, w)))
        .collect();
    check_wheels(model, &wheels)?;

    let coordinates = coordinates(model);
    let constraint_matrix = constraint_matrix(model, &wheels, &coordinates);

    let chassis_rows: Vec<ChassisRow> = wheels
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            c.chassis_sliding_row().map(|row| ChassisRow {
                wheel: i,
                steered: matches!(model.wheels[i].kind, WheelKind::Steered),
                row: row.clone(),
            })
        })
        .collect();
    let selection =
        coordination::select(&chassis_rows).map_err(|l| locked(model, &chassis_rows, &l))?;
    let c1_star = Labeled {
        rows: chassis_rows
            .iter()
            .map(|r| format!("{}.sliding", model.wheels[r.wheel].name))
            .collect(),
        cols: BODY_RATES.map(String::from).to_vec(),
        matrix: coordination::stack(&chassis_rows, &(0..chassis_rows.len()).collect::<Vec<_>>()),
    };

    let mut notes = Vec::new();
    let mobility = mobility_of(model, &chassis_rows, &selection);
    notes.extend(mobility.note.clone());
    let row_name = |i: usize| model.wheels[chassis_rows[i].wheel].name.clone();
    for &i in &selection.unconstraining {
        notes.push(format!(
            "the sliding row of steered wheel `{}` adds no constraint at any angle",
            row_name(i)
        ));
    }
    for c in &selection.coordinated {
        notes.push(format!(
            "steered wheel `{}` must be coordinated: {} = 0",
            row_name(c.row),
            c.condition
        ));
    }

    let kin = kinematics::Kinematics::new(model, &wheels, &chassis_rows, &selection, &mobility);
    notes.extend(kin.notes.iter().cloned());
    let kinematic_model = kin.kinematic_model(&coordinates)?;

    Ok(Derivation {
        robot: model.name.clone(),
        coordinates,
        mobility,
        constraint_matrix: constraint_matrix.polished(),
        c1_star,
        sigma: kin.sigma.clone(),
        kinematic_model: kinematic_model.polished(),
        forward_kinematics: kin.forward.clone().map(Labeled::polished),
        inverse_kinematics: kin.inverse_kinematics().polished(),
        rolling_rows: kin.rolling_rows(),
        steering_coordination: crate::sym::polish_all(
            &selection
                .coordinated
                .iter()
                .map(|c| c.condition.clone())
                .collect::<Vec<_>>(),
        ),
        independent_steering: kin
            .steering
            .iter()
            .map(|&w| model.wheels[w].beta_state())
            .collect(),
        coordinated_steering: selection
            .coordinated
            .iter()
            .map(|c| model.wheels[chassis_rows[c.row].wheel].beta_state())
            .collect(),
        notes,
    })
}

/// Every row of a wheel's constraints simplified, so constant angles vanish
/// exactly before any rank is taken.
fn canonical_constraints(mut c: Constraints) -> Constraints {
    if let Some(r) = &mut c.rolling {
        r.row = r.row.clone().map(|e| canonical(&e));
        r.rate = canonical(&r.rate);
        r.roller_cos = canonical(&r.roller_cos);
    }
    if let Some(s) = &mut c.sliding {
        s.row = s.row.clone().map(|e| canonical(&e));
    }
    c
}

/// The mistakes that make a wheel's rows meaningless, all of them at once.
fn check_wheels(model: &Model, wheels: &[Constraints]) -> syn::Result<()> {
    let mut errors: Vec<syn::Error> = Vec::new();
    for (w, c) in model.wheels.iter().zip(wheels) {
        let name = &w.name;
        if let Some(r) = &c.rolling {
            if is_zero(&canonical(&w.radius)) {
                errors.push(syn::Error::new(
                    w.span,
                    format!("wheel `{name}` has radius 0; give it a positive `radius`"),
                ));
            } else if is_zero(&r.roller_cos) {
                errors.push(syn::Error::new(
                    w.span,
                    format!(
                        "Swedish wheel `{name}` has rollers along its axle (cos(gamma) = 0), so its \
                         rolling angle cannot move the chassis; use a `gamma` other than +-pi/2"
                    ),
                ));
            }
        }
        if let WheelKind::Castor { d } = &w.kind {
            if is_zero(&canonical(d)) {
                errors.push(syn::Error::new(
                    w.span,
                    format!(
                        "castor `{name}` has offset `d = 0`, which leaves its steering rate \
                         undetermined; give it a non-zero `d` or make it `steered`"
                    ),
                ));
            }
        }
        if w.actuated && c.rolling.is_none() {
            errors.push(syn::Error::new(
                w.span,
                format!(
                    "wheel `{name}` is {} and has no rolling angle to drive; remove `actuated`",
                    w.kind.keyword()
                ),
            ));
        }
    }
    match errors.into_iter().reduce(|mut a, b| {
        a.combine(b);
        a
    }) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// `q = [x, y, phi, theta_<w>.., beta_<w>..]`, declaration order.
fn coordinates(model: &Model) -> Vec<String> {
    let mut q: Vec<String> = ["x", "y", "phi"].map(String::from).to_vec();
    q.extend(
        model
            .wheels
            .iter()
            .filter(|w| w.kind.has_rolling_angle())
            .map(|w| w.theta()),
    );
    q.extend(
        model
            .wheels
            .iter()
            .filter(|w| w.kind.has_beta_state())
            .map(|w| w.beta_state()),
    );
    q
}

/// `A(q)`: each wheel's rolling row then its sliding row, as `row *
/// R(phi)^-1` on `[x_dot, y_dot, phi_dot]`, with `-r cos(gamma)` in the
/// wheel's theta column and a castor's `d` in its beta column (eq. 13 for
/// the paper's robot, with the second wheel's copy of eq. 6 kept).
fn constraint_matrix(model: &Model, wheels: &[Constraints], coordinates: &[String]) -> Labeled {
    let n = coordinates.len();
    let column = |name: &str| coordinates.iter().position(|c| c == name);
    let rinv = kinematics::rotation_inverse();
    let mut rows = Vec::new();
    let mut names = Vec::new();
    for (w, c) in model.wheels.iter().zip(wheels) {
        let global = |row: &[Expr; 3]| -> Vec<Expr> {
            let g = SymMatrix::from_rows(vec![row.to_vec()], 3).mul(&rinv);
            let mut out: Vec<Expr> = (0..3).map(|j| canonical(g.get(0, j))).collect();
            out.resize(n, Expr::zero());
            out
        };
        if let Some(r) = &c.rolling {
            let mut row = global(&r.row);
            if let Some(j) = column(&w.theta()) {
                row[j] = canonical(&-r.rate.clone());
            }
            rows.push(row);
            names.push(format!("{}.rolling", w.name));
        }
        if let Some(s) = &c.sliding {
            let mut row = global(&s.row);
            if let (Some(d), Some(j)) = (&s.steering_rate, column(&w.beta_state())) {
                row[j] = d.clone();
            }
            rows.push(row);
            names.push(format!("{}.sliding", w.name));
        }
    }
    Labeled {
        rows: names,
        cols: coordinates.to_vec(),
        matrix: SymMatrix::from_rows(rows, n),
    }
}

/// The no-motion error, at the first locking wheel's span joined with the
/// others'.
fn locked(model: &Model, rows: &[ChassisRow], l: &Locked) -> syn::Error {
    let wheels: Vec<&crate::model::Wheel> = l
        .rows
        .iter()
        .map(|&i| &model.wheels[rows[i].wheel])
        .collect();
    let names: Vec<String> = wheels.iter().map(|w| w.name.clone()).collect();
    let span = wheels
        .iter()
        .map(|w| w.span)
        .reduce(|a, b| a.join(b).unwrap_or(a))
        .unwrap_or_else(Span::call_site);
    syn::Error::new(
        span,
        format!(
            "robot `{}` has no admissible motion: the sliding constraints of {} lock the chassis",
            model.name,
            wheel_list(&names)
        ),
    )
}

/// `delta_m` from the independent rows, `delta_s` from the independent
/// steered rows; the note names the fixed and steered wheels of `C1*`.
fn mobility_of(model: &Model, rows: &[ChassisRow], sel: &Selection) -> Mobility {
    let steerability = coordination::rank_of(rows, &sel.independent);
    let restricting: Vec<String> = rows
        .iter()
        .map(|r| model.wheels[r.wheel].name.clone())
        .collect();
    Mobility::new(sel.basis.len(), steerability, &restricting)
}
