//! The exact sines and cosines of the multiples of `pi/12`, and the inverse:
//! the multiple of `pi/12` that a point with exact coordinates lies at. The
//! one table both the normal form ([`super::normal`]) and the e-graph
//! ([`super::egraph`]) read.
//!
//! The values lie in `Q(sqrt 2, sqrt 3)`: `a + b sqrt(2) + c sqrt(3) +
//! d sqrt(6)` with rational `a, b, c, d`, where arithmetic is exact and
//! zero tests are exact.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{ToPrimitive, Zero};

/// `a + b sqrt(2) + c sqrt(3) + d sqrt(6)`, the coefficients in the order
/// of [`RADICANDS`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Exact(pub [BigRational; 4]);

/// The radicands of the basis of `Q(sqrt 2, sqrt 3)`.
pub const RADICANDS: [u32; 4] = [1, 2, 3, 6];

fn q(p: i64, d: i64) -> BigRational {
    BigRational::new(BigInt::from(p), BigInt::from(d))
}

impl Exact {
    pub fn zero() -> Exact {
        Exact(std::array::from_fn(|_| BigRational::zero()))
    }

    /// The rational `c`.
    pub fn rational(c: BigRational) -> Exact {
        let mut out = Exact::zero();
        out.0[0] = c;
        out
    }

    pub fn is_zero(&self) -> bool {
        self.0.iter().all(Zero::is_zero)
    }

    pub fn neg(&self) -> Exact {
        Exact(std::array::from_fn(|i| -&self.0[i]))
    }

    pub fn add(&self, other: &Exact) -> Exact {
        Exact(std::array::from_fn(|i| &self.0[i] + &other.0[i]))
    }

    pub fn sub(&self, other: &Exact) -> Exact {
        Exact(std::array::from_fn(|i| &self.0[i] - &other.0[i]))
    }

    /// The product: `sqrt(m) sqrt(n) = k sqrt(r)` with `m n = k^2 r`.
    pub fn mul(&self, other: &Exact) -> Exact {
        let mut out = Exact::zero();
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in other.0.iter().enumerate() {
                let (k, r) = surd_product(RADICANDS[i], RADICANDS[j]);
                out.0[r] += a * b * BigRational::from_integer(k.into());
            }
        }
        out
    }

    /// The nearest float.
    pub fn to_f64(&self) -> f64 {
        self.0
            .iter()
            .zip(RADICANDS)
            .map(|(c, r)| c.to_f64().unwrap_or(f64::NAN) * f64::from(r).sqrt())
            .sum()
    }

    /// The single term `c sqrt(r)` the value is, if it is one (zero is `0 sqrt(1)`).
    pub fn as_single_surd(&self) -> Option<(BigRational, u32)> {
        let mut terms = self.0.iter().zip(RADICANDS).filter(|(c, _)| !c.is_zero());
        match (terms.next(), terms.next()) {
            (None, _) => Some((BigRational::zero(), 1)),
            (Some((c, r)), None) => Some((c.clone(), r)),
            _ => None,
        }
    }
}

/// `sqrt(m) sqrt(n) = k sqrt(r)` for radicands of the basis: `(k, index of r)`.
fn surd_product(m: u32, n: u32) -> (i64, usize) {
    let mut k = 1;
    let mut rest = m * n;
    for p in [2, 3] {
        if rest.is_multiple_of(p * p) {
            rest /= p * p;
            k *= i64::from(p);
        }
    }
    let index = RADICANDS.iter().position(|&r| r == rest).unwrap_or(0);
    (k, index)
}

/// `cos(j pi/12)`, exactly.
pub fn cos_twelfths(j: i64) -> Exact {
    let j = j.rem_euclid(24);
    let j = if j > 12 { 24 - j } else { j };
    let (sign, j) = if j > 6 { (-1, 12 - j) } else { (1, j) };
    let mut out = Exact::zero();
    match j {
        0 => out.0[0] = q(1, 1),
        1 => {
            out.0[1] = q(1, 4);
            out.0[3] = q(1, 4);
        }
        2 => out.0[2] = q(1, 2),
        3 => out.0[1] = q(1, 2),
        4 => out.0[0] = q(1, 2),
        5 => {
            out.0[1] = q(-1, 4);
            out.0[3] = q(1, 4);
        }
        _ => {}
    }
    if sign < 0 {
        out.neg()
    } else {
        out
    }
}

/// `sin(j pi/12)`, exactly.
pub fn sin_twelfths(j: i64) -> Exact {
    cos_twelfths(6 - j)
}

/// The `j` in `(-12, 12]` with `(x, y)` on the ray at angle `j pi/12` (so
/// that `atan2(y, x) = j pi/12`), if the point lies on one of those rays;
/// `None` for the origin.
pub fn angle_twelfths(y: &Exact, x: &Exact) -> Option<i64> {
    if x.is_zero() && y.is_zero() {
        return None;
    }
    (-11..=12).find(|&j| {
        let (c, s) = (cos_twelfths(j), sin_twelfths(j));
        // On the line through the ray (cross product zero), and on the ray's
        // side of the origin: the dot product is then +-|p|, far from zero,
        // so its float has the right sign.
        x.mul(&s).sub(&y.mul(&c)).is_zero() && x.mul(&c).add(&y.mul(&s)).to_f64() > 0.0
    })
}

/// `asin(v)` as `j pi/12` in `[-6, 6]`, if `v` is the sine of such an angle.
pub fn asin_twelfths(v: &Exact) -> Option<i64> {
    (-6..=6).find(|&j| sin_twelfths(j) == *v)
}

/// `acos(v)` as `j pi/12` in `[0, 12]`, if `v` is the cosine of such an angle.
pub fn acos_twelfths(v: &Exact) -> Option<i64> {
    (0..=12).find(|&j| cos_twelfths(j) == *v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_agrees_with_libm_at_every_twelfth() {
        for j in -24..=24 {
            let angle = j as f64 * std::f64::consts::PI / 12.0;
            assert!(
                (cos_twelfths(j).to_f64() - angle.cos()).abs() < 1e-15,
                "cos {j}"
            );
            assert!(
                (sin_twelfths(j).to_f64() - angle.sin()).abs() < 1e-15,
                "sin {j}"
            );
        }
    }

    #[test]
    fn squares_of_sines_and_cosines_add_to_one() {
        for j in 0..24 {
            let (c, s) = (cos_twelfths(j), sin_twelfths(j));
            let one = c.mul(&c).add(&s.mul(&s));
            assert_eq!(one, Exact::rational(q(1, 1)), "j = {j}");
        }
    }

    #[test]
    fn every_ray_is_found_at_any_distance() {
        let three = Exact::rational(q(3, 1));
        for j in -11..=12 {
            let (x, y) = (cos_twelfths(j).mul(&three), sin_twelfths(j).mul(&three));
            assert_eq!(angle_twelfths(&y, &x), Some(j));
        }
        assert_eq!(angle_twelfths(&Exact::zero(), &Exact::zero()), None);
        let (one, two) = (Exact::rational(q(1, 1)), Exact::rational(q(2, 1)));
        assert_eq!(angle_twelfths(&one, &two), None);
    }
}
