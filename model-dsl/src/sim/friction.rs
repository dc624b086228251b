//! The friction law of one wheel along its rolling direction: Coulomb,
//! viscous, static friction and the Stribeck effect (paper eq. 25-29).

use super::SimError;

/// Friction coefficients and normal load of one actuated wheel.
///
/// Units: `mu_k`, `mu_s` dimensionless, `mu_v` in N/(m/s), `c_s` in 1/(m/s),
/// `normal` in N. The forces below are in N and the rim speed in m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionLaw {
    /// Coulomb coefficient of eq. (25).
    pub mu_k: f64,
    /// Static coefficient of eq. (27); `mu_s >= mu_k`.
    pub mu_s: f64,
    /// Viscous coefficient of eq. (26).
    pub mu_v: f64,
    /// Stribeck decay rate of eq. (28).
    pub c_s: f64,
    /// Normal force `F_N` on the wheel (eq. 25 writes `F_N = m g`).
    pub normal: f64,
}

impl FrictionLaw {
    /// Checks the coefficients: all finite and non-negative, and
    /// `mu_s >= mu_k` as the paper states after eq. (27).
    pub fn validate(&self) -> Result<(), SimError> {
        let fields = [
            ("mu_k", self.mu_k),
            ("mu_s", self.mu_s),
            ("mu_v", self.mu_v),
            ("c_s", self.c_s),
            ("normal", self.normal),
        ];
        for (name, value) in fields {
            if !value.is_finite() || value < 0.0 {
                return Err(SimError::new(format!(
                    "friction `{name}` is {value}; it must be a finite number >= 0"
                )));
            }
        }
        if self.mu_s < self.mu_k {
            return Err(SimError::new(format!(
                "friction `mu_s = {}` is below `mu_k = {}`; static friction must be at least kinetic friction",
                self.mu_s, self.mu_k
            )));
        }
        Ok(())
    }

    /// Kinetic (Coulomb) friction magnitude `F_k = mu_k F_N`, eq. (25).
    pub fn f_k(&self) -> f64 {
        self.mu_k * self.normal
    }

    /// Breakaway force `F_s = mu_s F_N`, eq. (27).
    pub fn f_s(&self) -> f64 {
        self.mu_s * self.normal
    }

    /// Friction of a wheel sliding at rim speed `v != 0`, eq. (28) with the
    /// sign on the Stribeck term (conventions.md, the reading of Fig. 5 d):
    /// `sgn(v) (F_k + (F_s - F_k) exp(-c_s |v|)) + mu_v v`. At `v = 0` it
    /// gives the viscous term only; a wheel at rest is governed by
    /// [`FrictionLaw::holds`] instead.
    pub fn sliding(&self, v: f64) -> f64 {
        if v == 0.0 {
            return 0.0;
        }
        self.sliding_along(v.signum(), v)
    }

    /// Eq. (28) with the direction of sliding given as `dir = +-1` instead
    /// of read from `sgn(v)`. The simulator slides a wheel in a fixed
    /// direction for a whole mode, so the law is smooth inside the mode and
    /// the wheel can leave rest (`v = 0`) with the full `F_s` opposing it.
    /// Without a Stribeck drop (`F_s = F_k`) the exponential's factor is
    /// exactly 0, so it is not computed; the result is the same to the bit.
    pub fn sliding_along(&self, dir: f64, v: f64) -> f64 {
        let f_k = self.f_k();
        let drop = self.f_s() - f_k;
        let level = if drop == 0.0 {
            f_k
        } else {
            f_k + drop * (-self.c_s * (dir * v).abs()).exp()
        };
        dir * level + self.mu_v * v
    }

    /// The stuck rule of eq. (27), (29): a wheel at rest stays at rest when
    /// the friction needed to hold it, `required`, is within `F_s`
    /// (`|F_fr| <= F_s`); otherwise it breaks away with `|F_fr| = F_s`
    /// against the net excitation.
    pub fn holds(&self, required: f64) -> bool {
        required.abs() <= self.f_s()
    }

    /// Eq. (29) for one isolated wheel with excitation force `f_e`: the
    /// excitation itself while it is within `F_s` and the wheel is at rest,
    /// `F_s sgn(F_e)` beyond, and eq. (28) while moving. Coupled wheels are
    /// solved jointly by the hybrid stepper; this form is the law's
    /// reference statement.
    pub fn force(&self, v: f64, f_e: f64) -> f64 {
        if v != 0.0 {
            self.sliding(v)
        } else if self.holds(f_e) {
            f_e
        } else {
            self.f_s() * f_e.signum()
        }
    }
}
