//! The distributions a spec draws values from, and the draws themselves.
//!
//! Every draw takes 64-bit words from the trajectory's own generator and
//! turns them into a float with the `libm` crate's functions, not the
//! platform's, so a drawn value is the same on every machine.

use rand_core::Rng;

/// A value of the spec: fixed, or drawn for each trajectory.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// The same number for every trajectory; draws nothing.
    Fixed(f64),
    /// Uniform in `[lo, hi)`, `lo < hi`.
    Uniform(f64, f64),
    /// Normal with mean and standard deviation (`> 0`).
    Normal(f64, f64),
    /// One of the numbers, each as likely.
    Choice(Vec<f64>),
}

impl Distribution {
    /// One value from `rng`.
    pub fn draw(&self, rng: &mut impl Rng) -> f64 {
        match self {
            Distribution::Fixed(v) => *v,
            Distribution::Uniform(lo, hi) => lo + (hi - lo) * unit(rng),
            Distribution::Normal(mean, sd) => {
                // Box-Muller, the cosine branch only: two words per value,
                // whatever was drawn before.
                let radius = libm::sqrt(-2.0 * libm::log(1.0 - unit(rng)));
                mean + sd * radius * libm::cos(std::f64::consts::TAU * unit(rng))
            }
            Distribution::Choice(values) => {
                // The high word of a 64x64-bit product: uniform up to a bias
                // below 2^-64 per choice, and one word per draw.
                let i = (u128::from(rng.next_u64()) * values.len() as u128) >> 64;
                values[i as usize]
            }
        }
    }

    /// The spec's own form, for `dataset.json`: a number or `{kind: [..]}`.
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::json;
        match self {
            Distribution::Fixed(v) => json!(v),
            Distribution::Uniform(lo, hi) => json!({ "uniform": [lo, hi] }),
            Distribution::Normal(mean, sd) => json!({ "normal": [mean, sd] }),
            Distribution::Choice(values) => json!({ "choice": values }),
        }
    }
}

/// Uniform in `[0, 1)` from the top 53 bits of one word.
fn unit(rng: &mut impl Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}
