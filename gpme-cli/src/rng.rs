//! The project's one seeded generator (SplitMix64): states for benchmarks and tests.

/// SplitMix64: small, seeded, good enough to draw test and benchmark states.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// `count` states `(q, qd)` with every entry uniform in `[-2, 2)`.
    pub fn states<const N: usize>(&mut self, count: usize) -> Vec<([f64; N], [f64; N])> {
        (0..count)
            .map(|_| {
                (std::array::from_fn(|_| self.uniform(-2.0, 2.0)), std::array::from_fn(|_| self.uniform(-2.0, 2.0)))
            })
            .collect()
    }
}
