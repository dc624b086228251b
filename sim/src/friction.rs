//! The friction law of one wheel along its rolling direction: Coulomb,
//! viscous, static friction and the Stribeck effect (paper eq. 25-29).

use crate::real::Real;

/// Friction coefficients and normal load of one actuated wheel.
///
/// Units: `mu_k`, `mu_s` dimensionless, `mu_v` in N/(m/s), `c_s` in 1/(m/s),
/// `normal` in N. The forces below are in N and the rim speed in m/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionLaw<F = f64> {
    /// Coulomb coefficient of eq. (25).
    pub mu_k: F,
    /// Static coefficient of eq. (27); `mu_s >= mu_k`.
    pub mu_s: F,
    /// Viscous coefficient of eq. (26).
    pub mu_v: F,
    /// Stribeck decay rate of eq. (28).
    pub c_s: F,
    /// Normal force `F_N` on the wheel (eq. 25 writes `F_N = m g`).
    pub normal: F,
}

/// Why a [`FrictionLaw`] is not a friction law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionError<F = f64> {
    /// A coefficient (named as in the model file) is negative or not finite.
    Coefficient { name: &'static str, value: F },
    /// `mu_s < mu_k`: static friction below kinetic friction.
    StaticBelowKinetic { mu_s: F, mu_k: F },
}

impl<F: Real> FrictionLaw<F> {
    /// One law per wheel: the coefficients `[mu_k, mu_s, mu_v, c_s]` shared,
    /// each wheel's own normal load.
    pub fn per_wheel<const NA: usize>(
        coefficients: [F; 4],
        normal: [F; NA],
    ) -> [FrictionLaw<F>; NA] {
        let [mu_k, mu_s, mu_v, c_s] = coefficients;
        normal.map(|normal| FrictionLaw {
            mu_k,
            mu_s,
            mu_v,
            c_s,
            normal,
        })
    }

    /// Checks the coefficients: all finite and non-negative, and
    /// `mu_s >= mu_k` as the paper states after eq. (27).
    pub fn validate(&self) -> Result<(), FrictionError<F>> {
        let fields = [
            ("mu_k", self.mu_k),
            ("mu_s", self.mu_s),
            ("mu_v", self.mu_v),
            ("c_s", self.c_s),
            ("normal", self.normal),
        ];
        for (name, value) in fields {
            if !value.is_finite() || value < F::ZERO {
                return Err(FrictionError::Coefficient { name, value });
            }
        }
        if self.mu_s < self.mu_k {
            return Err(FrictionError::StaticBelowKinetic {
                mu_s: self.mu_s,
                mu_k: self.mu_k,
            });
        }
        Ok(())
    }

    /// Kinetic (Coulomb) friction magnitude `F_k = mu_k F_N`, eq. (25).
    #[inline(always)]
    pub fn f_k(&self) -> F {
        self.mu_k * self.normal
    }

    /// Breakaway force `F_s = mu_s F_N`, eq. (27).
    #[inline(always)]
    pub fn f_s(&self) -> F {
        self.mu_s * self.normal
    }

    /// Friction of a wheel sliding at rim speed `v != 0`, eq. (28) with the
    /// sign on the Stribeck term (conventions.md, the reading of Fig. 5 d):
    /// `sgn(v) (F_k + (F_s - F_k) exp(-c_s |v|)) + mu_v v`. At `v = 0` it
    /// gives the viscous term only; a wheel at rest is governed by
    /// [`FrictionLaw::holds`] instead.
    pub fn sliding(&self, v: F) -> F {
        if v == F::ZERO {
            return F::ZERO;
        }
        self.sliding_along(v.signum(), v)
    }

    /// Eq. (28) with the direction of sliding given as `dir = +-1` instead
    /// of read from `sgn(v)`. The simulator slides a wheel in a fixed
    /// direction for a whole mode, so the law is smooth inside the mode and
    /// the wheel can leave rest (`v = 0`) with the full `F_s` opposing it.
    /// Without a Stribeck drop (`F_s = F_k`) the exponential's factor is
    /// exactly 0, so it is not computed; the result is the same to the bit.
    #[inline(always)]
    pub fn sliding_along(&self, dir: F, v: F) -> F {
        self.forces().sliding_along(dir, v)
    }

    /// The law with its forces worked out once, for evaluating it often.
    #[inline(always)]
    pub fn forces(&self) -> Forces<F> {
        let f_k = self.f_k();
        Forces {
            f_k,
            f_s: self.f_s(),
            drop: self.f_s() - f_k,
            c_s: self.c_s,
            mu_v: self.mu_v,
        }
    }

    /// The stuck rule of eq. (27), (29): a wheel at rest stays at rest when
    /// the friction needed to hold it, `required`, is within `F_s`
    /// (`|F_fr| <= F_s`); otherwise it breaks away with `|F_fr| = F_s`
    /// against the net excitation.
    pub fn holds(&self, required: F) -> bool {
        required.abs() <= self.f_s()
    }

    /// Eq. (29) for one isolated wheel with excitation force `f_e`: the
    /// excitation itself while it is within `F_s` and the wheel is at rest,
    /// `F_s sgn(F_e)` beyond, and eq. (28) while moving. Coupled wheels are
    /// solved jointly by the hybrid modes (`system.rs`); this form is the
    /// law's reference statement.
    pub fn force(&self, v: F, f_e: F) -> F {
        if v != F::ZERO {
            self.sliding(v)
        } else if self.holds(f_e) {
            f_e
        } else {
            self.f_s() * f_e.signum()
        }
    }
}

/// A [`FrictionLaw`] with its forces worked out: `F_k`, `F_s` and the
/// Stribeck drop `F_s - F_k` in N.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Forces<F = f64> {
    pub f_k: F,
    pub f_s: F,
    pub drop: F,
    pub c_s: F,
    pub mu_v: F,
}

impl<F: Real> Forces<F> {
    /// Eq. (28) along the direction `dir` ([`FrictionLaw::sliding_along`]).
    #[inline(always)]
    pub fn sliding_along(&self, dir: F, v: F) -> F {
        let level = if self.drop == F::ZERO {
            self.f_k
        } else {
            self.f_k + self.drop * (-self.c_s * (dir * v).abs()).exp()
        };
        dir * level + self.mu_v * v
    }
}
