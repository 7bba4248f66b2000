//! Prints the figures quoted for the physics crate: yields, agreement with ESTAR, random-walk ranges and
//! photon counts, and the speed of the wavelength sampler.
//!
//! `cargo run --release -p cherenkov-physics --example figures`

use cherenkov_physics::rng::poisson;
use cherenkov_physics::vector::Vec3;
use cherenkov_physics::{
    csda, estar, frank_tamm, stopping_power, transport, Band, Material, Particle, SplitMix64,
    Substance, SubstanceLookup, TransportSettings, UniformSource, WavelengthSampler,
};
use std::time::Instant;

struct Pool(Material);

impl SubstanceLookup for Pool {
    fn medium_at(&self, _: Vec3) -> Option<usize> {
        Some(0)
    }
    fn distance_to_boundary_cm(&self, _: Vec3, _: Vec3) -> f64 {
        f64::INFINITY
    }
    fn material(&self, _: usize) -> &Material {
        &self.0
    }
}

fn main() {
    let water = Substance::named("water").expect("water is a named medium");
    let band = Band::new(300.0, 700.0).expect("valid band");
    let e = Particle::ELECTRON;
    let beta2 = e.beta_at(2.0);
    println!(
        "2 MeV electron in water, 300-700 nm: {:.3} photons/cm",
        frank_tamm::photons_per_cm(-1.0, beta2, &water.refractive_index, band)
    );

    let (mut col, mut tot, mut range) = (0.0f64, 0.0f64, 0.0f64);
    for r in estar::water()
        .iter()
        .filter(|r| (0.5..=10.0).contains(&r.kinetic_energy_mev))
    {
        let t = r.kinetic_energy_mev;
        col = col.max(
            (stopping_power::collision_mev_cm2_g(&water.material, &e, t) / r.collision_mev_cm2_g
                - 1.0)
                .abs(),
        );
        tot = tot.max(
            (stopping_power::total_mev_cm2_g(&water.material, &e, t) / r.total_mev_cm2_g - 1.0)
                .abs(),
        );
        range =
            range.max((csda::range_g_cm2(&water.material, &e, t) / r.csda_range_g_cm2 - 1.0).abs());
    }
    println!("ESTAR water 0.5-10 MeV, max deviation: collision {:.2} %, total {:.2} %, CSDA range {:.2} %", 100.0 * col, 100.0 * tot, 100.0 * range);

    let pool = Pool(water.material.clone());
    let settings = TransportSettings::random_walk(0.001);
    let mut rng = SplitMix64::new(42);
    let mut segments = Vec::new();
    let yield_at = |b: f64| frank_tamm::photons_per_cm(-1.0, b, &water.refractive_index, band);
    for t in [1.0, 2.0] {
        let n = 1000;
        let (mut path, mut counts) = (0.0, Vec::with_capacity(n));
        for _ in 0..n {
            if transport(
                &e,
                [0.0; 3],
                [0.0, 0.0, 1.0],
                t,
                &pool,
                &settings,
                &mut rng,
                &mut segments,
            )
            .is_err()
            {
                continue;
            }
            path += segments.iter().map(|s| s.length_cm).sum::<f64>();
            let c: u64 = segments
                .iter()
                .map(|s| {
                    poisson(
                        s.mean_photons(yield_at(s.beta_start), yield_at(s.beta_end)),
                        &mut rng,
                    )
                })
                .sum();
            counts.push(c as f64);
        }
        let mean = counts.iter().sum::<f64>() / counts.len() as f64;
        let sd = (counts.iter().map(|c| (c - mean).powi(2)).sum::<f64>()
            / (counts.len() - 1) as f64)
            .sqrt();
        let estar_range = estar::water_at(t, |r| r.csda_range_g_cm2).unwrap_or(f64::NAN);
        println!(
            "{t} MeV electron, random walk ({n} tracks): mean path {:.4} cm vs ESTAR CSDA {estar_range:.4} cm; photons to threshold {mean:.1} +- {sd:.1} (CSDA integral {:.1})",
            path / n as f64,
            csda::photons_to_threshold(&water, &e, t, band)
        );
    }

    let build = Instant::now();
    let sampler =
        WavelengthSampler::new(beta2, &water.refractive_index, band).expect("above threshold");
    let built = build.elapsed();
    let draws = 2_000_000;
    let start = Instant::now();
    let mut acc = 0.0;
    for _ in 0..draws {
        acc += sampler.sample(rng.uniform()).0;
    }
    let per = start.elapsed().as_secs_f64() / draws as f64;
    let start = Instant::now();
    let mut acc_rng = 0.0;
    for _ in 0..draws {
        acc_rng += rng.uniform();
    }
    let per_rng = start.elapsed().as_secs_f64() / draws as f64;
    println!(
        "wavelength sampler: built in {:.1} us, {:.1} ns per sample (mean {:.2} nm)",
        built.as_secs_f64() * 1e6,
        per * 1e9,
        acc / draws as f64
    );
    println!(
        "(uniform numbers alone: {:.1} ns each, mean {:.3})",
        per_rng * 1e9,
        acc_rng / draws as f64
    );
}
