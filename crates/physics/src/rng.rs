//! Uniform random numbers for the random walk and the samplers.
//!
//! The physics crate does not pick a generator for its callers: everything random takes a
//! [`UniformSource`], which any `FnMut() -> f64` closure returning numbers in [0, 1) already is (a
//! caller may pass its own generator as `&mut || rng.uniform()`). [`SplitMix64`] is a small deterministic
//! generator: the tests, the command line and the renderer's random walk of Cherenkov tracks (one stream
//! per light, seeded from the light's seed and key) use it.

/// A source of independent uniform numbers in [0, 1).
pub trait UniformSource {
    /// The next uniform number in [0, 1).
    fn uniform(&mut self) -> f64;
}

impl<F: FnMut() -> f64> UniformSource for F {
    fn uniform(&mut self) -> f64 {
        self()
    }
}

/// Steele, Lea & Flood's SplitMix64 (OOPSLA 2014): a 64-bit state, one multiply-xorshift output.
#[derive(Clone, Debug)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator started from `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

impl UniformSource for SplitMix64 {
    fn uniform(&mut self) -> f64 {
        // The top 53 bits give every double in [0, 1) on a grid of 2^-53.
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// A Poisson-distributed count of mean `mean` (>= 0), by inversion of the CDF; means above 256 are split
/// into sums of smaller ones so exp(-mean) never underflows.
pub fn poisson(mean: f64, rng: &mut impl UniformSource) -> u64 {
    if !(mean > 0.0 && mean.is_finite()) {
        return 0;
    }
    if mean > 256.0 {
        let half = 0.5 * mean;
        return poisson(half, rng) + poisson(half, rng);
    }
    let u = rng.uniform();
    let mut k = 0u64;
    let mut p = (-mean).exp();
    let mut cdf = p;
    while u >= cdf && p > 0.0 {
        k += 1;
        p *= mean / k as f64;
        cdf += p;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_in_unit_interval_with_mean_half() {
        let mut g = SplitMix64::new(7);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let u = g.uniform();
            assert!((0.0..1.0).contains(&u));
            sum += u;
        }
        assert!((sum / n as f64 - 0.5).abs() < 0.005);
    }

    #[test]
    fn poisson_mean_and_variance() {
        let mut g = SplitMix64::new(11);
        for mean in [0.3, 7.0, 600.0] {
            let n = 20_000;
            let draws: Vec<f64> = (0..n).map(|_| poisson(mean, &mut g) as f64).collect();
            let m = draws.iter().sum::<f64>() / n as f64;
            let v = draws.iter().map(|d| (d - m) * (d - m)).sum::<f64>() / (n - 1) as f64;
            assert!(
                (m - mean).abs() < 5.0 * (mean / n as f64).sqrt(),
                "{mean}: {m}"
            );
            assert!((v / mean - 1.0).abs() < 0.06, "{mean}: {v}");
        }
        assert_eq!(poisson(0.0, &mut g), 0);
    }

    #[test]
    fn closures_are_sources() {
        let mut k = 0.0;
        let mut f = || {
            k += 0.25;
            k
        };
        assert_eq!(UniformSource::uniform(&mut f), 0.25);
    }
}
