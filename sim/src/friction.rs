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
    /// One law per wheel from each wheel's coefficients `[mu_k, mu_s, mu_v,
    /// c_s]` and its normal load.
    pub fn per_wheel<const NA: usize>(
        coefficients: [[F; 4]; NA],
        normal: [F; NA],
    ) -> [FrictionLaw<F>; NA] {
        core::array::from_fn(|i| {
            let [mu_k, mu_s, mu_v, c_s] = coefficients[i];
            FrictionLaw {
                mu_k,
                mu_s,
                mu_v,
                c_s,
                normal: normal[i],
            }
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
    /// solved jointly by the hybrid modes (`hybrid/`); this form is the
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
        self.sliding_from(dir, v, &Decay::NONE)
    }

    /// [`Forces::sliding_along`] with the Stribeck factor taken from
    /// `start`'s, the factor at the step's start.
    #[inline(always)]
    pub(crate) fn sliding_from(&self, dir: F, v: F, start: &Decay<F>) -> F {
        let level = if self.drop == F::ZERO {
            self.f_k
        } else {
            self.f_k + self.drop * start.exp(self.decay_exponent(dir, v))
        };
        dir * level + self.mu_v * v
    }

    /// The exponent `-c_s |v|` of the Stribeck factor, eq. (28).
    #[inline(always)]
    fn decay_exponent(&self, dir: F, v: F) -> F {
        -self.c_s * (dir * v).abs()
    }

    /// The Stribeck factor at rim speed `v` along `dir`, at a step's start
    /// (none without a Stribeck drop).
    #[inline(always)]
    pub(crate) fn decay(&self, dir: F, v: F) -> Decay<F> {
        if self.drop == F::ZERO {
            Decay::NONE
        } else {
            Decay::at(self.decay_exponent(dir, v))
        }
    }
}

/// The Stribeck factor `exp(x)` of eq. (28) at a step's start. A stage's
/// exponent lies close to it (the rim speed moves little within a step),
/// so the stage's factor is the start's times `exp(d)` of the small
/// difference `d`, whose Taylor series is exact to rounding while
/// `|d| <= 1/32` (it leaves out `d^8 / 8! <= 2.2e-17`). Farther away, or
/// without a start (`Decay::NONE`), the factor is taken afresh.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Decay<F> {
    x: F,
    value: F,
}

impl<F: Real> Decay<F> {
    pub const NONE: Decay<F> = Decay {
        x: F::INFINITY,
        value: F::ZERO,
    };

    #[inline(always)]
    fn at(x: F) -> Self {
        Decay { x, value: x.exp() }
    }

    /// `exp(x)` for a stage's exponent `x`.
    #[inline(always)]
    fn exp(&self, x: F) -> F {
        // Exact while `x` and the start's are within a factor of 2 of each
        // other (Sterbenz); an exponent is never positive.
        let d = x - self.x;
        if d == F::ZERO {
            return self.value;
        }
        if d.abs() <= F::of(SMALL_DECAY_STEP) {
            let mut p = F::of(1.0 / 5040.0);
            for c in [1.0 / 720.0, 1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0] {
                p = p * d + F::of(c);
            }
            // `exp(d) - 1`, so that the stage adds a small correction to the
            // start's factor.
            return self.value + self.value * (p * d);
        }
        x.exp()
    }
}

/// The largest exponent difference [`Decay`] takes by its series.
const SMALL_DECAY_STEP: f64 = 1.0 / 32.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// A stage's factor against its own `exp`: within rounding of the
    /// result, near and far from the start's exponent, on both sides, and
    /// past the series' range.
    #[test]
    fn a_stage_takes_its_stribeck_factor_from_the_start() {
        for x0 in [0.0, -1e-9, -0.3, -2.0, -10.5, -40.0] {
            let start = Decay::at(x0);
            assert_eq!(start.exp(x0), f64::exp(x0));
            for d in [1e-14, -2e-9, 4e-4, -1e-3, 0.01, -0.03, 0.03125, -0.05, 0.4] {
                let x: f64 = (x0 + d).min(0.0);
                let (got, want) = (start.exp(x), x.exp());
                assert!(
                    (got - want).abs() <= 2.0 * f64::EPSILON * want,
                    "exp({x}) from {x0}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn without_a_start_the_factor_is_taken_afresh() {
        let law = FrictionLaw {
            mu_k: 0.05,
            mu_s: 0.08,
            mu_v: 0.1,
            c_s: 20.0,
            normal: 4.9,
        };
        let forces = law.forces();
        for v in [1e-6, 0.01, 0.5, -0.3] {
            let dir = v.signum();
            let from_start = forces.sliding_from(dir, v, &forces.decay(dir, v * 1.001));
            assert_eq!(forces.sliding_along(dir, v), law.sliding(v));
            assert!(
                (from_start - law.sliding(v)).abs() <= 4.0 * f64::EPSILON * law.sliding(v).abs()
            );
        }
    }
}
