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
use crate::model::{Model, Position, Wheel, WheelKind};
use crate::sym::normal;
use crate::sym::poly::AtomKind;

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
///
/// A wheel placed by `x, y` gets the rows in the position's symbols
/// (conventions.md, "Positions"): `l cos(alpha) = x`, `l sin(alpha) = y`
/// substituted in the rows themselves, so no trigonometry of the mount
/// angle is left for the simplifier to find.
pub fn constraints(model: &Model, wheel: &Wheel) -> Constraints {
    if let Some(c) = wheel
        .position
        .as_ref()
        .and_then(|p| cartesian(model, wheel, p))
    {
        return c;
    }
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

/// The constraints of a wheel at `p`; `None` for a steered wheel or castor
/// exactly at the reference point, whose mount angle `atan2(0, 0) = 0` the
/// polar rows take.
fn cartesian(model: &Model, wheel: &Wheel, p: &Position) -> Option<Constraints> {
    let (x, y, r) = (&p.x, &p.y, &wheel.radius);
    let angle = |e: &Option<Expr>| model.inline_params(e.as_ref().unwrap_or(&Expr::zero()));
    let at_origin =
        || normal::is_zero(&model.inline_params(x)) && normal::is_zero(&model.inline_params(y));
    Some(match &wheel.kind {
        WheelKind::Fixed { .. } => fixed::constraints_at(x, y, &angle(&p.yaw), r),
        WheelKind::Swedish { gamma, .. } => {
            swedish::constraints_at(x, y, &angle(&p.yaw), &model.inline_params(gamma), r)
        }
        WheelKind::Spherical => spherical::constraints(),
        WheelKind::Steered | WheelKind::Castor { .. } if at_origin() => return None,
        WheelKind::Steered => {
            steered::constraints_at(x, y, &arm_length(model, x, y), &wheel.beta(), r)
        }
        WheelKind::Castor { d } => {
            castor::constraints_at(x, y, &arm_length(model, x, y), &wheel.beta(), r, d)
        }
    })
}

/// The distance `hypot(x, y)` of a wheel from the reference point. When
/// `x^2 + y^2` is `c m^2` for a number `c` and a product `m` of parameters
/// (a car's front wheel at `(sqrt(3) w, -w)`: `4 w^2`), it is `sqrt(c) m`
/// without a root, `m` taken with the sign it has at the model's values: a
/// length, as the polar form's `l = 2*w` is.
fn arm_length(model: &Model, x: &Expr, y: &Expr) -> Expr {
    let root = x.hypot(y);
    let square = normal::rational(&(x.pow(2) + y.pow(2)));
    let terms = square.numer().display_terms();
    let (Some(d), [(m, c)]) = (square.denom().as_constant(), terms.as_slice()) else {
        return root;
    };
    let mut factor = Expr::one();
    for (atom, e) in m.iter() {
        match (&**atom, i32::try_from(e / 2)) {
            (AtomKind::Sym(s), Ok(half)) if e % 2 == 0 => {
                factor = &factor * &Expr::sym(s.clone()).pow(half);
            }
            _ => return root,
        }
    }
    let Ok(value) = model
        .values(&Default::default())
        .map_err(|_| ())
        .and_then(|v| factor.eval_map(&v).map_err(|_| ()))
    else {
        return root;
    };
    let length = &Expr::rational((*c).clone() / d).sqrt() * &factor;
    if value < 0.0 {
        -length
    } else {
        length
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
