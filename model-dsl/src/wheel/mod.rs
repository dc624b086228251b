//! The wheel catalogue of Campion et al.: each wheel kind's rolling and
//! sliding constraint rows on the robot-frame velocity `xi_dot_L = [x_dot_L,
//! y_dot_L, phi_dot]`, as the wheel table of `conventions.md` gives them.
//!
//! For a fixed standard wheel the rows are the paper's eq. (10) (rolling) and
//! eq. (7) (sliding) before the rotation `R(phi)^-1`; the other kinds vary
//! them: a steered wheel's `beta` is a state, a castor's sliding row gains its
//! offset `d`, a Swedish wheel's rolling row turns by its roller angle
//! `gamma`, and a spherical wheel constrains nothing.

mod castor;
mod fixed;
mod spherical;
mod steered;
mod swedish;

use crate::expr::Expr;
use crate::model::{Model, Wheel, WheelKind};

/// A rolling (no longitudinal slip) constraint, `row . xi_dot_L = rate *
/// theta_dot` (paper eq. 10 for a fixed wheel).
#[derive(Clone, Debug)]
pub struct Rolling {
    /// The row `J1` multiplying `xi_dot_L`.
    pub row: [Expr; 3],
    /// The factor of `theta_dot` on the right: `r`, or `r cos(gamma)` for a
    /// Swedish wheel.
    pub rate: Expr,
    /// `cos(gamma)` for a Swedish wheel, `1` otherwise: the rim speed
    /// `r theta_dot` is `row . xi_dot_L / roller_cos`.
    pub roller_cos: Expr,
}

/// A sliding (no lateral slip) constraint, `row . xi_dot_L + steering_rate *
/// beta_dot = 0` (paper eq. 7 for a fixed wheel).
#[derive(Clone, Debug)]
pub struct Sliding {
    /// The row `C1` multiplying `xi_dot_L`.
    pub row: [Expr; 3],
    /// A castor's offset `d`, the factor of its `beta_dot`; `None` for fixed
    /// and steered wheels, whose sliding rows restrict the chassis (`C1*`).
    pub steering_rate: Option<Expr>,
}

/// Everything one wheel says about the motion of the chassis.
#[derive(Clone, Debug)]
pub struct Constraints {
    pub rolling: Option<Rolling>,
    pub sliding: Option<Sliding>,
}

impl Constraints {
    /// The sliding row when it belongs to `C1*`: fixed and steered standard
    /// wheels only (a castor's `beta` turns to absorb its lateral velocity).
    pub fn chassis_sliding_row(&self) -> Option<&[Expr; 3]> {
        self.sliding
            .as_ref()
            .filter(|s| s.steering_rate.is_none())
            .map(|s| &s.row)
    }
}

/// The constraints of `wheel` in `model`. Angles (`alpha`, `beta`, `gamma`)
/// have the parameters inlined so that constant angles simplify exactly
/// (`cos(pi/2)` is `0`); lengths and radii stay parameter symbols, so the
/// derived model reads `r/(2*b)` (eq. 19).
pub fn constraints(model: &Model, wheel: &Wheel) -> Constraints {
    let alpha = model.inline_params(&wheel.alpha);
    let (l, r) = (&wheel.l, &wheel.radius);
    match &wheel.kind {
        WheelKind::Fixed { beta } => fixed::constraints(&alpha, &model.inline_params(beta), l, r),
        WheelKind::Steered => steered::constraints(&alpha, &wheel.beta(), l, r),
        WheelKind::Castor { d } => castor::constraints(&alpha, &wheel.beta(), l, r, d),
        WheelKind::Swedish { beta, gamma } => swedish::constraints(
            &alpha,
            &model.inline_params(beta),
            &model.inline_params(gamma),
            l,
            r,
        ),
        WheelKind::Spherical => spherical::constraints(),
    }
}

/// The coordinates the wheel adds to `q`, as the wheel table lists them:
/// `theta_<wheel>` for every wheel with a rolling angle, then `beta_<wheel>`
/// for steered wheels and castors.
pub fn states(wheel: &Wheel) -> Vec<String> {
    let mut out = Vec::new();
    if wheel.kind.has_rolling_angle() {
        out.push(wheel.theta());
    }
    if wheel.kind.has_beta_state() {
        out.push(wheel.beta_state());
    }
    out
}
