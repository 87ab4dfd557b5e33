//! Reproducible Gaussian white noise: Xoshiro256++ and Marsaglia's polar method.
//!
//! - Generator: Xoshiro256++ (Blackman & Vigna, "Scrambled linear pseudorandom number
//!   generators", ACM TOMS 2021), crate `rand_xoshiro`, seeded from a 64-bit seed by
//!   SplitMix64 (`SeedableRng::seed_from_u64`). Stream `k` of a seed is the generator after
//!   `k` calls of `jump()` (2^128 outputs each), so streams never overlap.
//! - Uniform: `u = (next_u64 >> 11) * 2^-53` in [0, 1) (the top 53 bits), then `2u - 1`.
//! - Normal: Marsaglia's polar method (Marsaglia & Bray 1964): draw `(a, b)` uniform in
//!   (-1, 1)^2 until `0 < s = a^2 + b^2 < 1`; then `a f`, `b f` with `f = sqrt(-2 ln(s) / s)`
//!   are two independent standard normals.
//!
//! Every operation is IEEE-754 arithmetic, `sqrt` (correctly rounded) or `libm::log` (a pure
//! Rust port of musl's `log`, not the platform's libm), so the sequence is the same bits on
//! every platform.

use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

/// Most rejected pairs before a draw gives up. The acceptance probability is pi/4, so a
/// working generator exceeds it with probability 0.2146^64 < 1e-42; only a degenerate
/// (all-zero, tampered) generator state does, and then the draw fails instead of hanging.
const MAX_POLAR_ATTEMPTS: u32 = 64;

/// One stream of standard normal numbers; its whole state is the generator's.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct NormalStream {
    generator: Xoshiro256PlusPlus,
}

/// The generator produced no accepted pair in [`MAX_POLAR_ATTEMPTS`] tries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("degenerate noise generator state")]
pub struct DegenerateGenerator;

impl NormalStream {
    /// Stream `index` of `seed`.
    pub fn new(seed: u64, index: u32) -> Self {
        let mut generator = Xoshiro256PlusPlus::seed_from_u64(seed);
        for _ in 0..index {
            generator.jump();
        }
        Self { generator }
    }

    /// A uniform number in [-1, 1).
    fn symmetric_uniform(&mut self) -> f64 {
        const TWO_POW_MINUS_53: f64 = 1.0 / (1u64 << 53) as f64;
        2.0 * ((self.generator.next_u64() >> 11) as f64 * TWO_POW_MINUS_53) - 1.0
    }

    /// Two independent standard normal numbers (polar method).
    pub fn normal_pair(&mut self) -> Result<[f64; 2], DegenerateGenerator> {
        for _ in 0..MAX_POLAR_ATTEMPTS {
            let a = self.symmetric_uniform();
            let b = self.symmetric_uniform();
            let s = a * a + b * b;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * libm::log(s) / s).sqrt();
                return Ok([a * f, b * f]);
            }
        }
        Err(DegenerateGenerator)
    }

    /// `N` standard normal numbers; an odd count discards the last pair's second number, so
    /// every call consumes whole pairs.
    pub fn normals<const N: usize>(&mut self) -> Result<[f64; N], DegenerateGenerator> {
        let mut out = [0.0; N];
        for chunk in out.chunks_mut(2) {
            let pair = self.normal_pair()?;
            chunk.copy_from_slice(&pair[..chunk.len()]);
        }
        Ok(out)
    }

    /// Whether the stream can still draw (a restored state may be degenerate).
    pub fn is_usable(&self) -> bool {
        self.clone().normal_pair().is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first numbers of seed 1, stream 0: the documented algorithm's output (they change
    /// only if the generator, its seeding or the transform change, which would break the
    /// reproducibility of every seeded study). Checked independently in Python
    /// (tests/python/test_sensors.py reimplements SplitMix64, Xoshiro256++ and the transform).
    #[test]
    fn known_sequence() {
        let mut stream = NormalStream::new(1, 0);
        let first: [f64; 4] = stream.normals().unwrap();
        let bits = first.map(f64::to_bits);
        assert_eq!(bits, KNOWN_SEED_1, "{first:?}");
    }

    const KNOWN_SEED_1: [u64; 4] =
        [4604928606500596927, 4603530574653013534, 13824730353368830356, 4598404891539652629];

    #[test]
    fn moments_of_a_million_draws() {
        let mut stream = NormalStream::new(42, 3);
        let n = 1_000_000;
        let (mut sum, mut sum_sq, mut sum_4) = (0.0, 0.0, 0.0);
        for _ in 0..n / 2 {
            for x in stream.normal_pair().unwrap() {
                sum += x;
                sum_sq += x * x;
                sum_4 += x * x * x * x;
            }
        }
        let mean = sum / n as f64;
        let variance = sum_sq / n as f64 - mean * mean;
        // Standard errors: 1e-3 for the mean, 1.4e-3 for the variance, 1e-2 for E[x^4] = 3.
        assert!(mean.abs() < 5e-3, "mean {mean}");
        assert!((variance - 1.0).abs() < 7e-3, "variance {variance}");
        assert!((sum_4 / n as f64 - 3.0).abs() < 5e-2, "fourth moment {}", sum_4 / n as f64);
    }

    #[test]
    fn streams_differ_and_repeat() {
        let a: [f64; 6] = NormalStream::new(7, 0).normals().unwrap();
        let b: [f64; 6] = NormalStream::new(7, 1).normals().unwrap();
        let again: [f64; 6] = NormalStream::new(7, 0).normals().unwrap();
        assert_ne!(a, b);
        assert_eq!(a.map(f64::to_bits), again.map(f64::to_bits));
        // Odd counts consume whole pairs: three numbers then three more are pairs 1-2, 3-4.
        let mut stream = NormalStream::new(7, 0);
        let first: [f64; 3] = stream.normals().unwrap();
        let second: [f64; 3] = stream.normals().unwrap();
        assert_eq!(first[..2], a[..2]);
        assert_eq!(second[..2], a[4..6]);
    }

    #[test]
    fn degenerate_state_fails_instead_of_hanging() {
        // An all-zero Xoshiro state (reachable only by tampering) outputs 0 forever: a = b = -1.
        let zero: NormalStream = postcard::from_bytes(&[0u8; 4]).unwrap();
        assert!(!zero.is_usable());
        assert_eq!(zero.clone().normal_pair(), Err(DegenerateGenerator));
        assert!(NormalStream::new(0, 0).is_usable());
    }
}
