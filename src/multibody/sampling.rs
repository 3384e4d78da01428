//! Reproducible random inputs for benchmarks and property tests: a small seeded generator and
//! random joint states within a model's limits, so that no engine is timed or tested on inputs
//! anyone tuned.

use crate::multibody::model::Model;

/// SplitMix64: a small seeded generator for reproducible benchmark inputs.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..n.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// `n` values uniform in [lo, hi).
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// Random joint values within the limits, or in [-pi, pi] where there are none.
    pub fn joint_values(&mut self, model: &Model) -> Vec<f64> {
        model
            .dofs
            .iter()
            .map(|d| {
                if d.has_position_limits() {
                    self.uniform(d.lower, d.upper)
                } else {
                    self.uniform(-std::f64::consts::PI, std::f64::consts::PI)
                }
            })
            .collect()
    }
}
