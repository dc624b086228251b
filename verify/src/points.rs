//! Reproducible random points at which the checks compare matrices: a small
//! seeded generator (so a failing point can be replayed from the seed in the
//! report) and configurations that satisfy a robot's steering coordination.

use model_dsl::{Derivation, Expr};
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// Parameter values by name, as [`model_dsl::Model::values`] gives them.
pub type Values = BTreeMap<String, f64>;

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number
/// generators", OOPSLA 2014): tiny, seedable and identical on every
/// platform, which is all a check's sample points need.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator whose whole sequence is fixed by `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    /// `n` values uniform in `[-1, 1)`.
    pub fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-1.0, 1.0)).collect()
    }
}

/// `values` with the configuration `q` (in `derivation.coordinates` order)
/// added, as the environment the symbolic matrices are evaluated in.
pub fn environment(derivation: &Derivation, values: &Values, q: &[f64]) -> Values {
    let mut env = values.clone();
    for (name, v) in derivation.coordinates.iter().zip(q) {
        env.insert(name.clone(), *v);
    }
    env
}

/// `count` random configurations `q` (in `derivation.coordinates` order):
/// positions in `[-1, 1)` m, angles in `[-pi, pi)`, and every coordinated
/// steering angle solved from its condition (a car's Ackermann condition)
/// by Newton's method, so that the configuration admits motion.
///
/// Configurations where a condition cannot be solved near the random start
/// are drawn again; after `100 * count` draws the points found so far are
/// returned, so a caller must not assume `count` points.
pub fn configurations(
    derivation: &Derivation,
    values: &Values,
    count: usize,
    rng: &mut Rng,
) -> Vec<Vec<f64>> {
    let coordinated = coordinated_angles(derivation);
    let mut points = Vec::with_capacity(count);
    for _ in 0..100 * count.max(1) {
        if points.len() == count {
            break;
        }
        let mut q: Vec<f64> = derivation
            .coordinates
            .iter()
            .map(|c| match c.as_str() {
                "x" | "y" => rng.uniform(-1.0, 1.0),
                _ => rng.uniform(-PI, PI),
            })
            .collect();
        let solved = derivation
            .steering_coordination
            .iter()
            .zip(&coordinated)
            .all(|(condition, angle)| solve_angle(derivation, values, condition, angle, &mut q));
        if solved {
            points.push(q);
        }
    }
    points
}

/// For each coordination condition, the coordinated angle it is solved for:
/// the last steering angle it mentions that is not an independent one.
fn coordinated_angles(derivation: &Derivation) -> Vec<String> {
    derivation
        .steering_coordination
        .iter()
        .map(|condition| {
            condition
                .symbols()
                .into_iter()
                .rfind(|s| s.starts_with("beta_") && !derivation.independent_steering.contains(s))
                .unwrap_or_default()
        })
        .collect()
}

/// Newton's method on `condition = 0` in the coordinate `angle`, starting
/// from `q`'s value; true when it converged to rounding level.
fn solve_angle(
    derivation: &Derivation,
    values: &Values,
    condition: &Expr,
    angle: &str,
    q: &mut [f64],
) -> bool {
    let Some(index) = derivation.coordinates.iter().position(|c| c == angle) else {
        return false;
    };
    let slope = condition.diff(angle);
    for _ in 0..50 {
        let env = environment(derivation, values, q);
        let get = |s: &str| env.get(s).copied();
        let (Ok(f), Ok(df)) = (condition.eval(&get), slope.eval(&get)) else {
            return false;
        };
        if f.abs() < 1e-14 {
            return true;
        }
        if df.abs() < 1e-12 || !df.is_finite() {
            return false;
        }
        q[index] -= f / df;
    }
    false
}
