//! The iteration's wavelengths and the photons' hero slots (docs/sppm.md, "Wavelengths"), and the
//! rule that keeps one wavelength where a material or light chose one.

use crate::scene::RenderScene;
use cherenkov_core::rng::hash_key;
use cherenkov_core::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use cherenkov_core::SurfaceHit;
use cherenkov_shading::Bsdf;

/// Second word of the key of the wavelength scramble's hash, (seed, this): "SPPM" in ASCII.
const WAVELENGTH_SCRAMBLE_KEY: u64 = 0x5350_504d;

/// The iteration's wavelengths, stratified over iterations. The four wavelengths of iteration i sit a
/// quarter of the visible distribution apart (cumulative probabilities `u + k/4`). The 32 bits of `u`
/// are: on top, which quarter the first wavelength falls in (the sum of i's base-4 digits mod 4), then
/// the base-2 radical inverse of i; all XOR-scrambled by a hash of the seed (a digit scramble keeps the
/// stratification, unlike an additive shift). Over iterations 0..4^m the first wavelengths (what a path
/// that keeps one wavelength sees) hit each of 4^m equal-probability strata once, and all wavelengths
/// together each of 4^(m+1) strata once. A pure function of (seed, i): shards and resumes draw the same
/// wavelengths.
pub fn iteration_wavelengths(seed: u64, iteration: u32) -> SampledWavelengths {
    let mut digits = 0u32;
    let mut rest = iteration;
    while rest > 0 {
        digits += rest & 3;
        rest >>= 2;
    }
    let bits = ((digits & 3) << 30) | (iteration.reverse_bits() >> 2);
    let scramble = (hash_key(&[seed, WAVELENGTH_SCRAMBLE_KEY]) >> 32) as u32;
    let u = (bits ^ scramble) as f64 / 4_294_967_296.0;
    // The f32 rounding of u may reach 1.0; keep it in [0, 1).
    let u = (u as f32).min(1.0 - f32::EPSILON / 2.0);
    SampledWavelengths::sample_visible(u)
}

/// The hero slot of photon `j`: photons rotate the iteration's wavelengths so that a photon whose
/// direction depends on its wavelength (dispersion, a Cherenkov cone) keeps slot `j mod 4`, and the
/// photons of one iteration carry all four wavelengths, not one.
#[inline]
pub fn photon_hero_slot(j: u64) -> usize {
    (j % N_WAVELENGTHS as u64) as usize
}

/// Applies "keep only the first wavelength" to a throughput, once.
#[inline]
pub(super) fn keep_hero_wavelength(beta: &mut SampledSpectrum) {
    beta[0] *= N_WAVELENGTHS as f32;
    for i in 1..N_WAVELENGTHS {
        beta[i] = 0.0;
    }
}

/// Evaluates the BSDF at a hit with a private copy of the wavelengths; if the material chose one
/// wavelength (dispersion), the throughput keeps only it.
#[inline]
pub(super) fn bsdf_at(
    scene: &RenderScene,
    hit: &SurfaceHit,
    w: &SampledWavelengths,
    single: &mut bool,
    beta: &mut SampledSpectrum,
    u: f32,
) -> Bsdf {
    let mut wl = *w;
    let bsdf = scene.materials.bsdf(hit.material, hit, &mut wl, u);
    if !*single && wl.secondary_terminated() {
        *single = true;
        keep_hero_wavelength(beta);
    }
    bsdf
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cumulative probability of a wavelength under the visible distribution (inverse of its sampler).
    fn visible_cdf(lambda: f32) -> f64 {
        (0.856_910_6 - ((538.0 - lambda as f64) / 138.888_89).tanh()) / 1.827_502
    }

    fn strata_hit(values: &[f64], n: usize) -> Vec<u32> {
        let mut hit = vec![0u32; n];
        for &v in values {
            hit[((v * n as f64).floor() as usize).min(n - 1)] += 1;
        }
        hit
    }

    #[test]
    fn iteration_wavelengths_are_stratified() {
        for seed in [0u64, 7, 12345] {
            for m in 1..=3u32 {
                let iters = 4u32.pow(m);
                let ws: Vec<SampledWavelengths> =
                    (0..iters).map(|i| iteration_wavelengths(seed, i)).collect();
                // The wavelength a dispersive path keeps (slot 0): one per stratum of 4^m.
                let first: Vec<f64> = ws.iter().map(|w| visible_cdf(w.lambda[0])).collect();
                let hit = strata_hit(&first, iters as usize);
                assert!(
                    hit.iter().all(|&h| h == 1),
                    "seed {seed}, {iters} iterations: first wavelengths per stratum {hit:?}"
                );
                // All four: one per stratum of 4^(m+1).
                let all: Vec<f64> = ws
                    .iter()
                    .flat_map(|w| w.lambda.iter().map(|&l| visible_cdf(l)))
                    .collect();
                let hit = strata_hit(&all, 4 * iters as usize);
                assert!(
                    hit.iter().all(|&h| h == 1),
                    "seed {seed}, {iters} iterations: wavelengths per stratum {hit:?}"
                );
            }
        }
    }

    #[test]
    fn iteration_wavelengths_depend_only_on_seed_and_iteration() {
        assert_eq!(iteration_wavelengths(3, 17), iteration_wavelengths(3, 17));
        assert_ne!(iteration_wavelengths(3, 17), iteration_wavelengths(4, 17));
        assert_ne!(iteration_wavelengths(3, 17), iteration_wavelengths(3, 18));
    }

    #[test]
    fn photon_hero_slots_cycle_through_all_wavelengths() {
        let slots: Vec<usize> = (0..8).map(photon_hero_slot).collect();
        assert_eq!(slots, [0, 1, 2, 3, 0, 1, 2, 3]);
    }
}
