//! Per-sample random streams keyed by (seed, pixel, sample index): the numbers a sample sees never
//! depend on the thread that draws them.

use cherenkov_core::math::Vec2;
use cherenkov_core::rng::Pcg32;

/// Independent uniform samples for one camera sample (or one photon path).
#[derive(Clone, Debug)]
pub struct Sampler {
    rng: Pcg32,
}

impl Sampler {
    /// The stream for sample `index` of pixel (x, y), under `seed`.
    #[inline]
    pub fn for_pixel(seed: u64, x: u32, y: u32, index: u64) -> Sampler {
        Sampler {
            rng: Pcg32::from_key(&[seed, ((y as u64) << 32) | x as u64, index]),
        }
    }

    /// A stream for an arbitrary key (photon paths, particle tracks).
    #[inline]
    pub fn for_key(key: &[u64]) -> Sampler {
        Sampler {
            rng: Pcg32::from_key(key),
        }
    }

    /// One uniform number in [0, 1).
    #[inline]
    pub fn get_1d(&mut self) -> f32 {
        self.rng.next_f32()
    }

    /// Two uniform numbers in [0, 1)^2.
    #[inline]
    pub fn get_2d(&mut self) -> Vec2 {
        let a = self.rng.next_f32();
        let b = self.rng.next_f32();
        Vec2::new(a, b)
    }
}
