//! Shared helpers of the `verify` integration tests.

/// A small deterministic generator (SplitMix64) for the random test points,
/// so that failures reproduce.
pub struct Points(u64);

impl Points {
    pub fn new(seed: u64) -> Self {
        Points(seed)
    }

    /// A uniform value in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A vector of `N` uniform values in `[-scale, scale)`.
    pub fn vector<const N: usize>(&mut self, scale: f64) -> nalgebra::SVector<f64, N> {
        nalgebra::SVector::from_fn(|_, _| self.uniform(-scale, scale))
    }
}
